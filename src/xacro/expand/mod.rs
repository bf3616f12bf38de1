//! The xacro 2.1.1 element language: properties (lazy, `default`,
//! `scope`, blocks), arguments, macros (defaults, `^` forwarding, `*` and
//! `**` block parameters, namespaces), includes, conditionals,
//! `xacro:element`, `xacro:attribute`, `xacro:call`, `insert_block`, and
//! the text substitution of `${...}` and `$(...)`.
//!
//! Owns the expander's state: the files read, the frames of macro calls
//! and includes that every output node remembers, the limits (include
//! depth, macro depth and count, output size), and the located errors and
//! warnings. Its children own the parts of the language: the scopes
//! (`scope`, dynamic as Python xacro's are: a macro body sees its caller's
//! properties), the lexing of texts (`lex`) and their substitution
//! (`substitute`), the sandboxed reads (`files`), the [`Env`]s expressions
//! see (`env`), and the element walk (`walk`) with the elements it hands
//! to `include`, `property`, `macro_def` and `macro_call`. Reads only the
//! files it is asked to include or load, each checked against the sandbox;
//! runs no code.
//!
//! Each step mirrors a function of Python xacro's `__init__.py` (named in
//! the comments), so behaviour can be checked against it line by line.
//!
//! [`Env`]: super::eval::Env

mod env;
mod files;
mod include;
mod lex;
mod macro_call;
mod macro_def;
mod property;
mod scope;
mod substitute;
mod walk;

use std::collections::HashMap;
use std::ops::Range;
use std::path::PathBuf;
use std::rc::Rc;
use std::sync::Arc;

use super::expr::Expr;
use super::input::{self, Element, InputFile};
use super::output::Literal;
use super::value::{Value, parse_py_int};
use super::{Frame, FrameKind, Limits, NO_FRAME, Warning, XacroOptions};
pub use scope::ScopeRef;
use substitute::Evaluated;

/// Where a text being evaluated lies in its file.
#[derive(Debug, Clone)]
pub struct TextOrigin {
    pub file: u32,
    pub span: Range<u32>,
    /// The text is the file's bytes at `span` unchanged.
    pub exact: bool,
}

impl TextOrigin {
    fn sub(&self, range: Range<usize>) -> Range<u32> {
        if self.exact {
            self.span.start + range.start as u32..self.span.start + range.end as u32
        } else {
            self.span.clone()
        }
    }
}

/// An error inside the expander, before it is rendered for the user.
#[derive(Debug)]
pub struct XErr {
    pub message: String,
    pub file: u32,
    pub span: Range<u32>,
    pub frame: u32,
    /// Further context, innermost first (e.g. the property being evaluated).
    pub context: Vec<(String, u32, Range<u32>)>,
}

type R<T> = Result<T, XErr>;

/// The expansion under way: what has been read and made so far.
pub struct Expander<'o> {
    options: &'o XacroOptions,
    /// `$(find)` as seen from each file (its enclosing packages).
    resolvers: HashMap<u32, crate::packages::FileResolver<'o>>,
    pub files: Vec<Arc<InputFile>>,
    file_ids: HashMap<PathBuf, u32>,
    pub frames: Vec<Frame>,
    frame: u32,
    /// Python's filestack: the file whose folder relative names are read
    /// against (the including file, also inside macros it calls).
    file_stack: Vec<u32>,
    args: HashMap<String, (String, Option<Literal>)>,
    macro_depth: usize,
    include_depth: usize,
    macro_calls: u64,
    output_bytes: usize,
    pub warnings: Vec<Warning>,
    exprs: HashMap<String, Rc<Expr>>,
    yaml: HashMap<PathBuf, Value>,
    /// Where the items of the loaded YAML sequences are written, by the
    /// address of their items (kept alive by `yaml`): (file, span, tagged).
    yaml_lists: HashMap<usize, YamlList>,
    /// A located error raised below an expression (in a lazy property or a
    /// YAML file), carried past the evaluator.
    pending: Option<XErr>,
    resolving: Vec<(usize, String)>,
    /// Deprecated global names already warned about.
    deprecated: Vec<String>,
    /// Packages `$(find)` found by folder name only, already noted.
    folder_named: Vec<String>,
    /// Nesting of the output element being built.
    depth: usize,
    /// Python's `_empty_text_node`, the one marker that stops comment
    /// removal: the [`OutNode::Barrier`] with this id is where it is now
    /// (0: nowhere yet); a barrier with another id has moved away.
    barrier: u64,
    /// Whether the element being handled has a next sibling (Python moves
    /// the marker only then).
    has_next: bool,
}

/// A YAML sequence's file and, per index, its item's span and whether a
/// unit tag converted it.
pub(super) type YamlList = (u32, Vec<Option<(Range<u32>, bool)>>);

/// Python xacro's `get_boolean_value`.
fn boolean(value: &Value, condition: &str) -> Result<bool, String> {
    let ok = match value {
        Value::Str(s) => match &**s {
            "true" | "True" => Some(true),
            "false" | "False" => Some(false),
            other => parse_py_int(other).map(|i| i != 0),
        },
        other => Some(other.truthy()),
    };
    ok.ok_or_else(|| {
        format!(
            "xacro conditional \"{condition}\" evaluated to \"{}\", which is not a boolean expression",
            value.to_py_str()
        )
    })
}

impl<'o> Expander<'o> {
    /// An expansion with `options`, before any file is read.
    pub fn new(options: &'o XacroOptions) -> Self {
        Self {
            options,
            resolvers: HashMap::new(),
            files: Vec::new(),
            file_ids: HashMap::new(),
            frames: Vec::new(),
            frame: NO_FRAME,
            file_stack: Vec::new(),
            args: options
                .args
                .iter()
                .map(|(k, v)| (k.clone(), (v.clone(), None)))
                .collect(),
            macro_depth: 0,
            barrier: 0,
            folder_named: Vec::new(),
            has_next: false,
            include_depth: 0,
            macro_calls: 0,
            output_bytes: 0,
            warnings: Vec::new(),
            exprs: HashMap::new(),
            yaml: HashMap::new(),
            yaml_lists: HashMap::new(),
            pending: None,
            resolving: Vec::new(),
            deprecated: Vec::new(),
            depth: 0,
        }
    }

    fn limits(&self) -> &Limits {
        &self.options.limits
    }

    fn err(&self, file: u32, span: Range<u32>, message: impl Into<String>) -> XErr {
        XErr {
            message: message.into(),
            file,
            span,
            frame: self.frame,
            context: Vec::new(),
        }
    }

    fn warn(&mut self, file: u32, span: Range<u32>, message: impl Into<String>) {
        self.warnings.push(Warning {
            message: message.into(),
            file,
            span,
            frame: self.frame,
        });
    }

    fn current_file(&self) -> u32 {
        self.file_stack.last().copied().unwrap_or(0)
    }

    /// Where expansion is, as `xacro.print_location()` says it: the macro
    /// calls innermost first (each with its call site), then the files
    /// being processed, the current one first.
    fn location_lines(&self) -> String {
        let path = |file: u32| {
            self.files.get(file as usize).map_or_else(String::new, |f| {
                crate::source::display_path(f.source.path())
            })
        };
        let mut lines = Vec::new();
        let mut frame = self.frame;
        while let Some(f) = self.frames.get(frame as usize) {
            if let FrameKind::Macro(name) = &f.kind {
                let at = self
                    .files
                    .get(f.file as usize)
                    .map_or_else(String::new, |s| {
                        format!(":{}", s.source.line_column(f.span.start as usize))
                    });
                let lead = if lines.is_empty() {
                    "when instantiating macro:"
                } else {
                    "instantiated from:"
                };
                lines.push(format!("{lead} {name} ({}{at})", path(f.file)));
            }
            frame = f.parent;
        }
        let mut lead = if lines.is_empty() {
            "when processing file:"
        } else {
            "in file:"
        };
        for &file in self.file_stack.iter().rev() {
            lines.push(format!("{lead} {}", path(file)));
            lead = "included from:";
        }
        if self.file_stack.is_empty() {
            lines.push(format!("{lead} {}", path(0)));
        }
        format!("print_location: {}", lines.join("; "))
    }

    fn push_frame(&mut self, kind: FrameKind, file: u32, span: Range<u32>) -> u32 {
        let saved = self.frame;
        self.frames.push(Frame {
            parent: saved,
            kind,
            file,
            span,
        });
        self.frame = self.frames.len() as u32 - 1;
        saved
    }

    fn count_output(&mut self, bytes: usize, file: u32, span: &Range<u32>) -> R<()> {
        self.output_bytes += bytes;
        if self.output_bytes > self.limits().max_output_bytes {
            return Err(self.err(
                file,
                span.clone(),
                format!(
                    "the expansion exceeds {} bytes of output (a macro that multiplies without end?); stopped here",
                    self.limits().max_output_bytes
                ),
            ));
        }
        Ok(())
    }

    fn attr_origin(&self, file: u32, a: &input::Attribute) -> TextOrigin {
        TextOrigin {
            file,
            span: a.value_span.clone(),
            exact: a.exact,
        }
    }

    fn eval_attr(&mut self, file: u32, a: &input::Attribute, scope: &ScopeRef) -> R<Evaluated> {
        let origin = self.attr_origin(file, a);
        self.eval_text(&a.value, &origin, scope)
    }

    fn required<'a>(&self, file: u32, e: &'a Element, name: &str) -> R<&'a input::Attribute> {
        e.attr(name).ok_or_else(|| {
            self.err(
                file,
                e.name_span.clone(),
                format!("<{}> has no '{name}' attribute", e.name),
            )
        })
    }

    /// The boolean attribute `name` of `e` (`remove`, `lazy_eval`,
    /// `optional`), `default` when absent.
    fn flag(
        &mut self,
        file: u32,
        e: &Element,
        name: &str,
        default: bool,
        scope: &ScopeRef,
    ) -> R<bool> {
        match e.attr(name) {
            Some(a) => {
                let v = self.eval_attr(file, a, scope)?.value;
                boolean(&v, &a.value).map_err(|m| self.err(file, a.value_span.clone(), m))
            }
            None => Ok(default),
        }
    }

    /// `check_attrs`: warn about attributes the element does not take.
    fn check_attrs(&mut self, file: u32, e: &Element, allowed: &[&str]) {
        for a in &e.attributes {
            if !allowed.contains(&&*a.name) {
                self.warn(
                    file,
                    a.span.clone(),
                    format!("{}: unknown attribute '{}'", e.name, a.name),
                );
            }
        }
    }
}

/// Why a file could not be opened as xacro.
#[derive(Debug)]
pub enum OpenError {
    Io(String),
    Xml {
        file: u32,
        offset: usize,
        message: String,
    },
}
