//! The xacro 2.1.1 element language: properties (lazy, `default`,
//! `scope`, blocks), arguments, macros (defaults, `^` forwarding, `*` and
//! `**` block parameters, namespaces), includes, conditionals,
//! `xacro:element`, `xacro:attribute`, `xacro:call`, `insert_block`, and
//! the text substitution of `${...}` and `$(...)`.
//!
//! Owns the walk over the source trees, the scopes (dynamic, as Python
//! xacro's are: a macro body sees its caller's properties), the frames of
//! macro calls and includes that every output node remembers, and the
//! limits (include depth, macro depth and count, output size). Reads only
//! the files it is asked to include or load, each checked against the
//! sandbox; runs no code.
//!
//! Each step mirrors a function of Python xacro's `__init__.py` (named in
//! the comments), so behaviour can be checked against it line by line.

use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use super::eval::{self, Builtin, Env, EvalError, Evaluator};
use super::expr::{self, Expr};
use super::input::{self, Element, InputFile, Node};
use super::output::{Literal, OutAttribute, OutElement, OutNode, Seg, SegKind};
use super::value::{Value, eval_literal, parse_py_float, parse_py_int};
use super::{Frame, FrameKind, Limits, NO_FRAME, Warning, XacroOptions};
use crate::packages::normalize;
use crate::source::Source;

/// A symbol table; include namespaces are tables too, reached by name.
pub type ScopeRef = Rc<RefCell<Scope>>;

#[derive(Debug, Default)]
pub struct Scope {
    vars: HashMap<String, Entry>,
    parent: Option<ScopeRef>,
    /// Made by `<xacro:include ns=...>` (Python's NameSpace).
    namespace: bool,
}

#[derive(Debug, Clone)]
enum Entry {
    Value(Value, Option<Literal>),
    /// A property whose text is evaluated at first use (`lazy_eval`).
    Lazy(Rc<LazyText>),
    Block(Block),
}

#[derive(Debug)]
struct LazyText {
    text: String,
    origin: TextOrigin,
    frame: u32,
    name: String,
}

#[derive(Debug, Clone)]
enum Block {
    /// A block property: the children of this source element, evaluated
    /// where they are inserted.
    Source { file: u32, node: u32 },
    /// A macro's block parameter, already expanded at the call site.
    Expanded(Rc<OutElement>),
}

type MacrosRef = Rc<RefCell<Macros>>;

#[derive(Debug, Default)]
struct Macros {
    map: HashMap<String, MacroEntry>,
    parent: Option<MacrosRef>,
}

#[derive(Debug, Clone)]
enum MacroEntry {
    Macro(Rc<Macro>),
    Namespace(MacrosRef),
}

/// A parameter's forwarded name (`^`) and default text with its place.
type ParamDefault = (Option<String>, Option<(String, TextOrigin)>);

#[derive(Debug)]
struct Macro {
    name: String,
    params: Vec<String>,
    /// Per parameter: the name to forward (`^`) and the default text with
    /// its place in the file.
    defaults: HashMap<String, ParamDefault>,
    file: u32,
    node: u32,
}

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

/// The result of evaluating a text: the typed value (one token) or the
/// joined string, the pieces it is made of, and the literal it was read
/// from when it is a literal or a bare name bound to one.
struct Evaluated {
    value: Value,
    segs: Vec<Seg>,
    lit: Option<Literal>,
}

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
    /// A located error raised below an expression (in a lazy property or a
    /// YAML file), carried past the evaluator.
    pending: Option<XErr>,
    resolving: Vec<(usize, String)>,
    /// Deprecated global names already warned about.
    deprecated: Vec<String>,
    /// Nesting of the output element being built.
    depth: usize,
}

const PENDING: &str = "\u{0}pending";

/// Lazy properties evaluated through one another, at most.
const MAX_PROPERTY_CHAIN: usize = 1000;

/// Output elements nested deeper than this are refused (as the URDF
/// reader refuses them), where the expansion reaches it.
const MAX_DEPTH: usize = 256;

fn is_space(s: &str) -> bool {
    !s.is_empty() && s.chars().all(char::is_whitespace)
}

/// Python's `str.isidentifier() and not keyword` (xacro's `is_valid_name`).
fn is_valid_name(name: &str) -> bool {
    const KEYWORDS: &[&str] = &[
        "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class",
        "continue", "def", "del", "elif", "else", "except", "finally", "for", "from", "global",
        "if", "import", "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return",
        "try", "while", "with", "yield",
    ];
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c == '_' || c.is_alphabetic())
        && chars.all(|c| c == '_' || c.is_alphanumeric())
        && !KEYWORDS.contains(&name)
}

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

/// One token of a text (`QuickLexer` with xacro's four patterns).
enum Token {
    Text(Range<usize>),
    /// `$$...{` or `$$...(`: the text less one `$`.
    Escaped(Range<usize>),
    Expr(Range<usize>),
    Extension(Range<usize>),
}

fn lex(text: &str) -> Result<Vec<Token>, usize> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'$' {
            let run = b[i..].iter().take_while(|&&c| c == b'$').count();
            if run >= 2 && matches!(b.get(i + run), Some(b'{' | b'(')) {
                out.push(Token::Escaped(i + 1..i + run + 1));
                i += run + 1;
                continue;
            }
            if run == 1 {
                match b.get(i + 1) {
                    Some(b'{') => {
                        if let Some(j) = text[i + 2..].find('}') {
                            out.push(Token::Expr(i + 2..i + 2 + j));
                            i += j + 3;
                            continue;
                        }
                        return Err(i);
                    }
                    Some(b'(') => {
                        if let Some(j) = text[i + 2..].find(')') {
                            out.push(Token::Extension(i + 2..i + 2 + j));
                            i += j + 3;
                            continue;
                        }
                        return Err(i);
                    }
                    None => {
                        out.push(Token::Text(i..i + 1));
                        i += 1;
                        continue;
                    }
                    Some(_) => {
                        let len = text[i + 1..]
                            .find(['{', '(', '$'])
                            .unwrap_or(text.len() - i - 1);
                        out.push(Token::Text(i..i + 1 + len));
                        i += 1 + len;
                        continue;
                    }
                }
            }
            return Err(i);
        }
        let len = text[i..].find('$').unwrap_or(text.len() - i);
        out.push(Token::Text(i..i + len));
        i += len;
    }
    Ok(out)
}

/// Python xacro's `re_macro_arg`: the first parameter of a `params` text,
/// its forward flag and default (offsets into `s`), and the rest.
struct ParamSpec {
    name: String,
    forward: bool,
    default: Option<Range<usize>>,
    has_spec: bool,
}

fn parse_param(s: &str, start: usize) -> (ParamSpec, usize) {
    let b = s.as_bytes();
    let mut i = start;
    while i < b.len() && b[i].is_ascii_whitespace() {
        i += 1;
    }
    let name_start = i;
    while i < b.len() && !b[i].is_ascii_whitespace() && b[i] != b':' && b[i] != b'=' {
        i += 1;
    }
    let name_end = i;
    let mut j = i;
    while j < b.len() && b[j].is_ascii_whitespace() {
        j += 1;
    }
    if j < b.len() && b[j] == b':' {
        j += 1;
    }
    let has_default = name_end > name_start && j < b.len() && b[j] == b'=';
    let no_spec = |s: &str| {
        // `s.lstrip().split(None, 1)`
        let rest = s[start..].trim_start();
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let consumed = s.len() - rest.len() + end;
        (
            ParamSpec {
                name: rest[..end].to_string(),
                forward: false,
                default: None,
                has_spec: false,
            },
            consumed,
        )
    };
    if !has_default {
        return no_spec(s);
    }
    j += 1;
    while j < b.len() && b[j].is_ascii_whitespace() {
        j += 1;
    }
    let mut forward = false;
    if j < b.len() && b[j] == b'^' {
        forward = true;
        j += 1;
        if j < b.len() && b[j] == b'|' {
            j += 1;
        }
    }
    let followed = |k: usize| k == b.len() || b[k].is_ascii_whitespace();
    let d = j;
    // `\$\{.*?\}` and `\$\(.*?\)`, each only if white space or the end follows.
    let mut end = None;
    for (open, close) in [("${", '}'), ("$(", ')')] {
        if end.is_none()
            && s[d..].starts_with(open)
            && let Some(k) = s[d + 2..].find([close, '\n'])
        {
            let k = d + 2 + k;
            if b[k] as char == close && followed(k + 1) {
                end = Some(k + 1);
            }
        }
    }
    // `(?:'.*?'|".*?"|[^\s'"]+)+`
    if end.is_none() {
        let mut k = d;
        loop {
            if k < b.len() && (b[k] == b'\'' || b[k] == b'"') {
                match s[k + 1..].find([b[k] as char, '\n']) {
                    Some(m) if b[k + 1 + m] == b[k] => k += m + 2,
                    _ => break,
                }
            } else if k < b.len() && !b[k].is_ascii_whitespace() {
                while k < b.len() && !b[k].is_ascii_whitespace() && b[k] != b'\'' && b[k] != b'"' {
                    k += 1;
                }
            } else {
                break;
            }
        }
        if followed(k) {
            end = Some(k);
        }
    }
    let Some(end) = end else {
        return no_spec(s);
    };
    let mut rest = end;
    while rest < b.len() && b[rest].is_ascii_whitespace() {
        rest += 1;
    }
    (
        ParamSpec {
            name: s[name_start..name_end].to_string(),
            forward,
            default: (end > d).then_some(d..end),
            has_spec: true,
        },
        rest,
    )
}

/// A `*`/`?` wildcard match of one file name.
fn wildcard(pattern: &[u8], name: &[u8]) -> bool {
    match (pattern.first(), name.first()) {
        (None, None) => true,
        (Some(b'*'), _) => {
            wildcard(&pattern[1..], name) || (!name.is_empty() && wildcard(pattern, &name[1..]))
        }
        (Some(b'?'), Some(_)) => wildcard(&pattern[1..], &name[1..]),
        (Some(p), Some(n)) if p == n => wildcard(&pattern[1..], &name[1..]),
        _ => false,
    }
}

/// roslaunch's `convert_value(value, 'auto')`, as `$(eval)` reads arguments.
fn convert_auto(value: &str) -> Value {
    if value.contains('.') {
        if let Some(f) = parse_py_float(value) {
            return Value::Float(f);
        }
    } else if let Some(i) = parse_py_int(value) {
        return Value::Int(i);
    }
    match value.to_lowercase().as_str() {
        "true" => Value::Bool(true),
        "false" => Value::Bool(false),
        _ => Value::str(value),
    }
}

impl<'o> Expander<'o> {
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
            include_depth: 0,
            macro_calls: 0,
            output_bytes: 0,
            warnings: Vec::new(),
            exprs: HashMap::new(),
            yaml: HashMap::new(),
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

    /// xacro's `abs_filename_spec`: relative to the current file's folder.
    fn abs_filename(&self, spec: &str) -> PathBuf {
        let p = Path::new(spec);
        if p.is_absolute() {
            return normalize(p);
        }
        let current = self.files.get(self.current_file() as usize);
        let dir = current
            .and_then(|f| f.source.path().parent())
            .unwrap_or(Path::new(""));
        normalize(&dir.join(p))
    }

    /// Reads a file (within the sandbox and the size limit).
    fn read(&self, path: &Path) -> Result<Source, String> {
        if let Some(text) = self.options.overlay.get(path) {
            return Ok(Source::new(path, text.clone()));
        }
        let packages = &self.options.packages;
        if !packages.allows(path) {
            return Err(format!(
                "{} is outside the sandbox {}; not opened",
                path.display(),
                packages
                    .sandbox()
                    .map_or(String::new(), |s| s.display().to_string())
            ));
        }
        Source::read(path, self.options.max_file_size).map_err(|e| e.to_string())
    }

    /// Opens and parses a xacro file (once per path).
    pub fn open(&mut self, path: &Path) -> Result<u32, OpenError> {
        // Messages name files as the user sees them: relative to the
        // current folder when inside it.
        let path = PathBuf::from(crate::source::display_path(&normalize(path)));
        if let Some(&id) = self.file_ids.get(&path) {
            return Ok(id);
        }
        let source = self.read(&path).map_err(OpenError::Io)?;
        self.add_source(source)
    }

    /// Parses a source already read (the top file may come from memory).
    pub fn add_source(&mut self, source: Source) -> Result<u32, OpenError> {
        let path = source.path().to_path_buf();
        let id = self.files.len() as u32;
        match input::parse(source, self.limits().max_nodes) {
            Ok(f) => {
                self.files.push(Arc::new(f));
                self.file_ids.insert(path, id);
                Ok(id)
            }
            Err((source, e)) => {
                self.files.push(Arc::new(InputFile {
                    source: Arc::new(source),
                    nodes: Vec::new(),
                }));
                Err(OpenError::Xml {
                    file: id,
                    offset: e.offset,
                    message: e.message,
                })
            }
        }
    }

    fn add_text_file(&mut self, source: Source) -> u32 {
        let id = self.files.len() as u32;
        self.files.push(Arc::new(InputFile {
            source: Arc::new(source),
            nodes: Vec::new(),
        }));
        id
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

    // ---- scopes -------------------------------------------------------

    /// A name through the scope chain (lazy properties evaluated in the
    /// scope that defines them), then xacro's globals. `None`: undefined.
    fn lookup(&mut self, scope: &ScopeRef, name: &str) -> R<Option<(Value, Option<Literal>)>> {
        let mut cur = scope.clone();
        loop {
            let entry = cur.borrow().vars.get(name).cloned();
            match entry {
                Some(Entry::Value(v, lit)) => return Ok(Some((v, lit))),
                Some(Entry::Lazy(lazy)) => return self.resolve_lazy(&cur, name, &lazy).map(Some),
                Some(Entry::Block(_)) => return Ok(None),
                None => {}
            }
            let parent = cur.borrow().parent.clone();
            match parent {
                Some(p) => cur = p,
                None => {
                    let ns = match name {
                        "sorted" | "range" => Some("python"),
                        "load_yaml" | "abs_filename" | "dotify" => Some("xacro"),
                        _ => None,
                    };
                    if let Some(ns) = ns
                        && !self.deprecated.iter().any(|n| n == name)
                    {
                        self.deprecated.push(name.to_string());
                        let message = format!(
                            "using {name}() directly is deprecated; use {ns}.{name}() instead"
                        );
                        self.warn(u32::MAX, 0..0, message);
                    }
                    return Ok(eval::global(name).map(|v| (v, None)));
                }
            }
        }
    }

    /// Python's `Table._resolve_`.
    fn resolve_lazy(
        &mut self,
        table: &ScopeRef,
        name: &str,
        lazy: &LazyText,
    ) -> R<(Value, Option<Literal>)> {
        let key = (Rc::as_ptr(table) as usize, name.to_string());
        if self.resolving.contains(&key) {
            let chain: Vec<&str> = self.resolving.iter().map(|(_, n)| n.as_str()).collect();
            return Err(self.err(
                lazy.origin.file,
                lazy.origin.span.clone(),
                format!(
                    "circular property definition: {} -> {name} (consider lazy_eval=\"false\")",
                    chain.join(" -> ")
                ),
            ));
        }
        if self.resolving.len() >= MAX_PROPERTY_CHAIN {
            return Err(self.err(
                lazy.origin.file,
                lazy.origin.span.clone(),
                format!(
                    "properties defined through more than {MAX_PROPERTY_CHAIN} others; stopped here"
                ),
            ));
        }
        self.resolving.push(key);
        let saved = self.frame;
        self.frame = lazy.frame;
        let r = self.eval_text(&lazy.text, &lazy.origin, table);
        self.frame = saved;
        self.resolving.pop();
        let ev = r.map_err(|mut e| {
            e.context.push((
                format!("while evaluating property '{}'", lazy.name),
                lazy.origin.file,
                lazy.origin.span.clone(),
            ));
            e
        })?;
        let value = match ev.value {
            Value::Str(s) => eval_literal(&s),
            v => v,
        };
        let lit = ev.lit.map(|l| Literal {
            name: lazy.name.clone(),
            ..l
        });
        table
            .borrow_mut()
            .vars
            .insert(name.to_string(), Entry::Value(value.clone(), lit.clone()));
        Ok((value, lit))
    }

    fn contains(&self, scope: &ScopeRef, name: &str) -> bool {
        let mut cur = scope.clone();
        loop {
            if cur.borrow().vars.contains_key(name) {
                return true;
            }
            let parent = cur.borrow().parent.clone();
            match parent {
                Some(p) => cur = p,
                None => return eval::global(name).is_some(),
            }
        }
    }

    fn block(&self, scope: &ScopeRef, key: &str) -> Option<Block> {
        let mut cur = scope.clone();
        loop {
            if let Some(Entry::Block(b)) = cur.borrow().vars.get(key) {
                return Some(b.clone());
            }
            let parent = cur.borrow().parent.clone();
            cur = parent?;
        }
    }

    /// Python's `Table._setitem`: text read as a literal; text that stays
    /// text is evaluated at first use when `lazy`.
    fn set(
        &mut self,
        table: &ScopeRef,
        name: &str,
        value: Value,
        lit: Option<Literal>,
        lazy: Option<(TextOrigin, u32)>,
        at: (u32, Range<u32>),
    ) {
        if eval::global(name).is_some() {
            self.warn(at.0, at.1, format!("redefining global symbol: {name}"));
        }
        let entry = match value {
            Value::Str(s) => {
                let v = eval_literal(&s);
                match (v, lazy) {
                    (Value::Str(text), Some((mut origin, frame))) => {
                        if text.len() + 2 == s.len() && s.starts_with('\'') {
                            // The quotes were stripped: the text starts one later.
                            if origin.exact {
                                origin.span = origin.span.start + 1..origin.span.end - 1;
                            }
                        }
                        Entry::Lazy(Rc::new(LazyText {
                            text: text.to_string(),
                            origin,
                            frame,
                            name: name.to_string(),
                        }))
                    }
                    (v, _) => Entry::Value(v, lit),
                }
            }
            v => Entry::Value(v, lit),
        };
        table.borrow_mut().vars.insert(name.to_string(), entry);
    }

    // ---- text ---------------------------------------------------------

    fn parsed(&mut self, text: &str) -> Result<Rc<Expr>, expr::SyntaxError> {
        if let Some(e) = self.exprs.get(text) {
            return Ok(e.clone());
        }
        let e = Rc::new(expr::parse(text.trim())?);
        self.exprs.insert(text.to_string(), e.clone());
        Ok(e)
    }

    /// Python xacro's `eval_text`.
    fn eval_text(&mut self, text: &str, origin: &TextOrigin, scope: &ScopeRef) -> R<Evaluated> {
        let tokens = lex(text).map_err(|at| {
            self.err(
                origin.file,
                origin.sub(at..text.len()),
                format!("invalid expression: {}", &text[at..]),
            )
        })?;
        let single = tokens.len() == 1;
        let mut values = Vec::with_capacity(tokens.len());
        let mut segs = Vec::with_capacity(tokens.len());
        let mut lit = None;
        for t in &tokens {
            match t {
                Token::Text(r) => {
                    let piece = &text[r.clone()];
                    segs.push(Seg {
                        len: piece.len() as u32,
                        kind: SegKind::Literal {
                            file: origin.file,
                            start: origin.sub(r.clone()).start,
                            exact: origin.exact,
                        },
                    });
                    if single && origin.exact {
                        lit = Some(Literal {
                            file: origin.file,
                            span: origin.sub(r.clone()),
                            frame: self.frame,
                            name: String::new(),
                            computed: false,
                        });
                    }
                    values.push(Value::str(piece));
                }
                Token::Escaped(r) => {
                    let piece = &text[r.clone()];
                    segs.push(Seg {
                        len: piece.len() as u32,
                        kind: SegKind::Literal {
                            file: origin.file,
                            start: origin.sub(r.clone()).start,
                            exact: false,
                        },
                    });
                    values.push(Value::str(piece));
                }
                Token::Expr(r) => {
                    let span = origin.sub(r.start - 2..r.end + 1);
                    let (v, l) = self.eval_expr(&text[r.clone()], origin, r.clone(), scope)?;
                    let s = v.to_py_str();
                    segs.push(Seg {
                        len: s.len() as u32,
                        kind: SegKind::Expr {
                            file: origin.file,
                            span,
                            literal: l.clone(),
                        },
                    });
                    if single {
                        lit = l;
                    }
                    values.push(v);
                }
                Token::Extension(r) => {
                    let span = origin.sub(r.start - 2..r.end + 1);
                    let (v, l) = self.eval_extension(&text[r.clone()], origin, r.clone(), scope)?;
                    segs.push(Seg {
                        len: v.len() as u32,
                        kind: SegKind::Expr {
                            file: origin.file,
                            span,
                            literal: l.clone(),
                        },
                    });
                    if single {
                        lit = l;
                    }
                    values.push(Value::str(&v));
                }
            }
        }
        if !single && origin.exact && !tokens.is_empty() {
            // Text and expressions together: computed by the whole text.
            lit = Some(Literal {
                file: origin.file,
                span: origin.span.clone(),
                frame: self.frame,
                name: String::new(),
                computed: true,
            });
        }
        let value = if single {
            values.pop().unwrap_or(Value::str(""))
        } else {
            let mut s = String::new();
            for v in &values {
                match v {
                    Value::Str(t) => s.push_str(t),
                    other => s.push_str(&other.to_py_str()),
                }
            }
            Value::str(&s)
        };
        Ok(Evaluated { value, segs, lit })
    }

    /// `${inner}`: the inner text substituted first (it may hold `$(...)`),
    /// then parsed and evaluated in `scope`.
    fn eval_expr(
        &mut self,
        inner: &str,
        origin: &TextOrigin,
        range: Range<usize>,
        scope: &ScopeRef,
    ) -> R<(Value, Option<Literal>)> {
        let whole = origin.sub(range.start - 2..range.end + 1);
        let expression = if inner.contains('$') {
            let o = TextOrigin {
                file: origin.file,
                span: origin.sub(range.clone()),
                exact: origin.exact,
            };
            self.eval_text(inner, &o, scope)?.value.to_py_str()
        } else {
            inner.to_string()
        };
        let parsed = self.parsed(&expression).map_err(|e| {
            let exact = origin.exact && expression == inner;
            let leading = expression.len() - expression.trim_start().len();
            let at = if exact {
                let o = range.start + leading + e.at;
                origin.sub(o..(o + 1).min(range.end).max(o))
            } else {
                whole.clone()
            };
            self.err(
                origin.file,
                at,
                format!("invalid expression ${{{inner}}}: {}", e.message),
            )
        })?;
        // A bare name: its value and where that was written, looked up once
        // (an error inside a lazy property comes back located).
        if let Expr::Name(n) = &*parsed
            && !n.starts_with("__")
        {
            return match self.lookup(scope, n) {
                Ok(Some(found)) => Ok(found),
                Ok(None) => Err(self.err(
                    origin.file,
                    whole,
                    format!("cannot evaluate ${{{inner}}}: name '{n}' is not defined"),
                )),
                Err(mut p) => {
                    p.context
                        .push((format!("while evaluating ${{{inner}}}"), origin.file, whole));
                    Err(p)
                }
            };
        }
        let lit = origin.exact.then(|| Literal {
            file: origin.file,
            span: whole.clone(),
            frame: self.frame,
            name: String::new(),
            computed: true,
        });
        let mut env = ScopeEnv {
            ex: self,
            scope: scope.clone(),
        };
        let result = Evaluator::new(&mut env).eval(&parsed);
        match result {
            Ok(v) => Ok((v, lit)),
            Err(e) => {
                if let Some(mut p) = self.pending.take() {
                    p.context
                        .push((format!("while evaluating ${{{inner}}}"), origin.file, whole));
                    return Err(p);
                }
                Err(self.err(
                    origin.file,
                    whole,
                    format!("cannot evaluate ${{{inner}}}: {}", e.message),
                ))
            }
        }
    }

    /// `$(inner)`: the substitution arguments (`resolve_args`).
    fn eval_extension(
        &mut self,
        inner: &str,
        origin: &TextOrigin,
        range: Range<usize>,
        scope: &ScopeRef,
    ) -> R<(String, Option<Literal>)> {
        let whole = origin.sub(range.start - 2..range.end + 1);
        let text = if inner.contains('$') {
            let o = TextOrigin {
                file: origin.file,
                span: origin.sub(range.clone()),
                exact: origin.exact,
            };
            self.eval_text(inner, &o, scope)?.value.to_py_str()
        } else {
            inner.to_string()
        };
        let fail = |ex: &Self, m: String| ex.err(origin.file, whole.clone(), m);
        if text == "cwd" {
            let cwd = std::env::current_dir().map_err(|e| fail(self, e.to_string()))?;
            return Ok((cwd.display().to_string(), None));
        }
        if let Some(expression) = text.strip_prefix("eval ") {
            if expression.contains("__") {
                return Err(fail(
                    self,
                    "$(eval ...) may not contain double underscore expressions".into(),
                ));
            }
            let parsed = self
                .parsed(expression)
                .map_err(|e| fail(self, format!("invalid expression in $({text}): {e}")))?;
            let mut env = ExtensionEnv { ex: self };
            let result = Evaluator::new(&mut env).eval(&parsed);
            return match result {
                Ok(v) => Ok((v.to_py_str(), None)),
                Err(e) => Err(fail(
                    self,
                    format!("cannot evaluate $({text}): {}", e.message),
                )),
            };
        }
        let words: Vec<&str> = text.split(' ').filter(|w| !w.is_empty()).collect();
        let (command, args) = words.split_first().map_or(("", &[][..]), |(c, a)| (*c, a));
        let exactly_one = |ex: &Self| -> R<()> {
            if args.len() == 1 {
                Ok(())
            } else {
                Err(fail(
                    ex,
                    format!("$({command} ...) takes exactly one argument: $({text})"),
                ))
            }
        };
        match command {
            "arg" => {
                exactly_one(self)?;
                match self.args.get(args[0]) {
                    Some((v, lit)) => Ok((v.clone(), lit.clone())),
                    None => Err(fail(
                        self,
                        format!(
                            "undefined substitution argument {} (pass {}:=VALUE, or declare <xacro:arg name=\"{}\" default=\"...\"/> before its use)",
                            args[0], args[0], args[0]
                        ),
                    )),
                }
            }
            "find" => {
                exactly_one(self)?;
                self.find(args[0])
                    .map(|p| (p, None))
                    .map_err(|m| fail(self, m))
            }
            "env" => {
                exactly_one(self)?;
                std::env::var(args[0])
                    .map(|v| (v, None))
                    .map_err(|_| fail(self, format!("environment variable {} is not set", args[0])))
            }
            "optenv" => {
                if args.is_empty() {
                    return Err(fail(self, "$(optenv var) must name a variable".into()));
                }
                Ok((
                    std::env::var(args[0]).unwrap_or_else(|_| args[1..].join(" ")),
                    None,
                ))
            }
            "dirname" => {
                let file = &self.files[self.current_file() as usize];
                let dir = file.source.path().parent().unwrap_or(Path::new(""));
                Ok((absolute(dir).display().to_string(), None))
            }
            _ => Err(fail(
                self,
                format!(
                    "unknown substitution command [{text}]; valid commands are arg, find, env, optenv, dirname, eval, cwd"
                ),
            )),
        }
    }

    /// `$(find pkg)`: the package's root folder, absolute, found as
    /// `package://` URIs are (the ament index, package.xml names, folder
    /// names, and the packages enclosing the file that names it).
    fn find(&mut self, package: &str) -> Result<String, String> {
        let file = self.current_file();
        let options = self.options;
        let path = self.files[file as usize].source.path().to_path_buf();
        let resolver = self
            .resolvers
            .entry(file)
            .or_insert_with(|| options.packages.for_file(&path));
        match resolver.package(package) {
            Ok(root) => Ok(normalize(&absolute(&root)).display().to_string()),
            Err(searched) => Err(format!("package '{package}' not found: {searched}")),
        }
    }

    fn load_yaml(&mut self, spec: &str) -> Result<Value, EvalError> {
        let path = PathBuf::from(crate::source::display_path(&self.abs_filename(spec)));
        if let Some(v) = self.yaml.get(&path) {
            return Ok(v.clone());
        }
        let source = self
            .read(&path)
            .map_err(|e| EvalError::new(format!("cannot load YAML: {e}")))?;
        let text = source.text().to_string();
        let file = self.add_text_file(source);
        let mut unit = |expression: &str| -> Result<f64, String> {
            let parsed = expr::parse(expression.trim()).map_err(|e| e.message)?;
            let mut env = GlobalEnv;
            match Evaluator::new(&mut env).eval(&parsed) {
                Ok(v) => v
                    .as_number()
                    .map(|n| n.to_f64())
                    .ok_or_else(|| format!("'{expression}' is not a number")),
                Err(e) => Err(e.message),
            }
        };
        match super::yaml::parse(&text, &mut unit) {
            Ok(v) => {
                self.yaml.insert(path, v.clone());
                Ok(v)
            }
            Err(e) => {
                let at = e.offset.unwrap_or(0) as u32;
                self.pending = Some(self.err(file, at..at, format!("YAML: {}", e.message)));
                Err(EvalError::new(PENDING))
            }
        }
    }

    // ---- elements -----------------------------------------------------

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

    /// The whole expansion of the top file's root element.
    pub fn expand_root(&mut self, file: u32) -> R<OutElement> {
        let f = self.files[file as usize].clone();
        let Some(Node::Element(root)) = f.nodes.first() else {
            return Err(self.err(file, 0..0, "the file has no root element"));
        };
        self.file_stack.push(file);
        let scope: ScopeRef = Rc::new(RefCell::new(Scope::default()));
        let macros: MacrosRef = Rc::new(RefCell::new(Macros::default()));
        let mut out = self.regular(file, 0, root, &root.name, true, &scope, &macros)?;
        if let Some(ns) = root.attr("xacro:targetNamespace") {
            out.attributes.push(OutAttribute {
                name: "xmlns".into(),
                namespace: None,
                value: ns.value.to_string(),
                file,
                span: ns.span.clone(),
                value_span: ns.value_span.clone(),
                frame: NO_FRAME,
                segs: Vec::new(),
            });
        }
        self.file_stack.pop();
        Ok(out)
    }

    /// A literal element (or one renamed by `xacro:element`): attributes
    /// evaluated, `xacro:` attributes dropped, children expanded.
    #[allow(clippy::too_many_arguments)]
    fn regular(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        name: &str,
        literal_tag: bool,
        scope: &ScopeRef,
        macros: &MacrosRef,
    ) -> R<OutElement> {
        let mut attributes = Vec::with_capacity(e.attributes.len() + e.namespaces.len());
        for (prefix, uri) in &e.namespaces {
            if &**prefix == "xacro" {
                continue;
            }
            attributes.push(OutAttribute {
                name: if prefix.is_empty() {
                    "xmlns".into()
                } else {
                    format!("xmlns:{prefix}")
                },
                namespace: None,
                value: uri.to_string(),
                file,
                span: e.name_span.clone(),
                value_span: e.name_span.clone(),
                frame: self.frame,
                segs: Vec::new(),
            });
        }
        for a in &e.attributes {
            if a.name.starts_with("xacro:") {
                continue;
            }
            let ev = self.eval_attr(file, a, scope)?;
            let value = ev.value.to_py_str();
            self.count_output(a.name.len() + value.len() + 4, file, &a.span)?;
            attributes.push(OutAttribute {
                name: a.name.to_string(),
                namespace: a.namespace.clone(),
                value,
                file,
                span: a.span.clone(),
                value_span: a.value_span.clone(),
                frame: self.frame,
                segs: ev.segs,
            });
        }
        self.count_output(2 * name.len() + 5, file, &e.name_span)?;
        if self.depth >= MAX_DEPTH {
            return Err(self.err(
                file,
                e.name_span.clone(),
                format!(
                    "elements nested more than {MAX_DEPTH} deep in the expansion; stopped here"
                ),
            ));
        }
        self.depth += 1;
        let mut children = Vec::with_capacity(e.children.len());
        let r = self.children(
            file,
            &e.children,
            scope,
            macros,
            &mut children,
            &mut attributes,
        );
        self.depth -= 1;
        r?;
        Ok(OutElement {
            name: name.to_string(),
            namespace: if literal_tag {
                e.namespace.clone()
            } else {
                None
            },
            attributes,
            children,
            file,
            node,
            frame: self.frame,
            literal_tag,
        })
    }

    /// Python xacro's `eval_all` loop over the children of an element.
    fn children(
        &mut self,
        file: u32,
        children: &[u32],
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
        parent_attributes: &mut Vec<OutAttribute>,
    ) -> R<()> {
        let f = self.files[file as usize].clone();
        let mut eval_comments = false;
        for &c in children {
            match &f.nodes[c as usize] {
                Node::Element(e) => {
                    eval_comments = false;
                    self.element(file, c, e, None, scope, macros, out, parent_attributes)?;
                }
                Node::Text { text, span, exact } => {
                    let origin = TextOrigin {
                        file,
                        span: span.clone(),
                        exact: *exact,
                    };
                    let (value, segs) = if text.contains('$') {
                        let ev = self.eval_text(text, &origin, scope)?;
                        (ev.value.to_py_str(), ev.segs)
                    } else {
                        let segs = vec![Seg {
                            len: text.len() as u32,
                            kind: SegKind::Literal {
                                file,
                                start: span.start,
                                exact: *exact,
                            },
                        }];
                        (text.to_string(), segs)
                    };
                    if !value.trim().is_empty() {
                        eval_comments = false;
                    }
                    self.count_output(value.len(), file, span)?;
                    out.push(OutNode::Text {
                        text: value,
                        segs,
                        frame: self.frame,
                    });
                }
                Node::Comment(text) => {
                    if text.contains("xacro:eval-comments") {
                        eval_comments = !text.contains("xacro:eval-comments:off");
                    } else if eval_comments {
                        let origin = TextOrigin {
                            file,
                            span: 0..0,
                            exact: false,
                        };
                        let v = self.eval_text(text, &origin, scope)?.value.to_py_str();
                        out.push(OutNode::Comment(v));
                    } else {
                        out.push(OutNode::Comment(text.to_string()));
                    }
                }
            }
        }
        Ok(())
    }

    /// `remove_previous_comments`: comments just before a xacro element
    /// describe it, and go with it.
    fn remove_previous_comments(out: &mut Vec<OutNode>) {
        let mut i = out.len();
        loop {
            let mut j = i;
            if j > 0
                && matches!(&out[j - 1], OutNode::Text { text, .. } if is_space(text) && text.matches('\n').count() <= 1)
            {
                j -= 1;
            }
            if j > 0 && matches!(out[j - 1], OutNode::Comment(_)) {
                out.remove(j - 1);
                i = j - 1;
            } else {
                return;
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn element(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        renamed: Option<&str>,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
        parent_attributes: &mut Vec<OutAttribute>,
    ) -> R<()> {
        let name = renamed.unwrap_or(&e.name);
        match name {
            "xacro:insert_block" => self.insert_block(file, e, scope, macros, out),
            "xacro:include" => self.include(file, e, scope, macros, out),
            "xacro:property" => self.property(file, node, e, scope, out),
            "xacro:macro" => self.define_macro(file, node, e, macros, out),
            "xacro:arg" => {
                Self::remove_previous_comments(out);
                self.check_attrs(file, e, &["name", "default"]);
                let name = self.required(file, e, "name")?;
                let default = self.required(file, e, "default")?;
                if !self.args.contains_key(&*name.value) {
                    let ev = self.eval_attr(file, default, scope)?;
                    let lit = ev.lit.map(|l| Literal {
                        name: format!("xacro:arg '{}'", name.value),
                        ..l
                    });
                    self.args
                        .insert(name.value.to_string(), (ev.value.to_py_str(), lit));
                }
                Ok(())
            }
            "xacro:element" => {
                let Some(a) = e.attr("xacro:name").filter(|_| renamed.is_none()) else {
                    return Err(self.err(
                        file,
                        e.name_span.clone(),
                        "xacro:element: missing attribute 'xacro:name'",
                    ));
                };
                let new_name = self.eval_attr(file, a, scope)?.value.to_py_str();
                if new_name.is_empty() {
                    return Err(self.err(file, a.value_span.clone(), "xacro:element: empty name"));
                }
                if new_name.starts_with("xacro:") {
                    return self.element(
                        file,
                        node,
                        e,
                        Some(&new_name),
                        scope,
                        macros,
                        out,
                        parent_attributes,
                    );
                }
                let el = self.regular(file, node, e, &new_name, false, scope, macros)?;
                out.push(OutNode::Element(Box::new(el)));
                Ok(())
            }
            "xacro:attribute" => {
                let name_attr = self.required(file, e, "name")?;
                let value_attr = self.required(file, e, "value")?;
                let name = self.eval_attr(file, name_attr, scope)?.value.to_py_str();
                if name.is_empty() {
                    return Err(self.err(
                        file,
                        name_attr.value_span.clone(),
                        "xacro:attribute: empty name",
                    ));
                }
                let ev = self.eval_attr(file, value_attr, scope)?;
                let attribute = OutAttribute {
                    name: name.clone(),
                    namespace: None,
                    value: ev.value.to_py_str(),
                    file,
                    span: value_attr.span.clone(),
                    value_span: value_attr.value_span.clone(),
                    frame: self.frame,
                    segs: ev.segs,
                };
                match parent_attributes.iter_mut().find(|a| a.name == name) {
                    Some(existing) => *existing = attribute,
                    None => parent_attributes.push(attribute),
                }
                Ok(())
            }
            "xacro:if" | "xacro:unless" => {
                Self::remove_previous_comments(out);
                self.check_attrs(file, e, &["value"]);
                let cond = self.required(file, e, "value")?;
                let v = self.eval_attr(file, cond, scope)?.value;
                let keep = boolean(&v, &cond.value)
                    .map_err(|m| self.err(file, cond.value_span.clone(), m))?;
                if keep == (name == "xacro:if") {
                    let mut inner = Vec::new();
                    let mut ignored = Vec::new();
                    self.children(file, &e.children, scope, macros, &mut inner, &mut ignored)?;
                    out.extend(inner);
                }
                Ok(())
            }
            n if n.starts_with("xacro:") => {
                self.call(file, e, n, renamed.is_some(), scope, macros, out)
            }
            _ => {
                let el = self.regular(file, node, e, name, true, scope, macros)?;
                out.push(OutNode::Element(Box::new(el)));
                Ok(())
            }
        }
    }

    fn insert_block(
        &mut self,
        file: u32,
        e: &Element,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        self.check_attrs(file, e, &["name"]);
        let name = self.required(file, e, "name")?.value.to_string();
        let (block, content_only) = match self.block(scope, &format!("**{name}")) {
            Some(b) => (b, true),
            None => match self.block(scope, &format!("*{name}")) {
                Some(b) => (b, false),
                None => {
                    return Err(self.err(
                        file,
                        e.name_span.clone(),
                        format!("undefined block \"{name}\""),
                    ));
                }
            },
        };
        match block {
            Block::Source { file: bf, node } => {
                let saved = self.push_frame(FrameKind::Block(name), file, e.name_span.clone());
                let bfile = self.files[bf as usize].clone();
                let r = match &bfile.nodes[node as usize] {
                    Node::Element(be) => {
                        let mut inner = Vec::new();
                        let mut ignored = Vec::new();
                        self.children(bf, &be.children, scope, macros, &mut inner, &mut ignored)
                            .map(|()| inner)
                    }
                    _ => Ok(Vec::new()),
                };
                self.frame = saved;
                out.extend(r?);
            }
            Block::Expanded(el) => {
                if content_only {
                    out.extend(el.children.iter().cloned());
                } else {
                    out.push(OutNode::Element(Box::new((*el).clone())));
                }
            }
        }
        Ok(())
    }

    fn include(
        &mut self,
        file: u32,
        e: &Element,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        self.check_attrs(file, e, &["filename", "ns", "optional"]);
        let filename = self.required(file, e, "filename")?;
        let (ns_scope, ns_macros) = match e.attr("ns") {
            Some(ns) => {
                let ns_name = self.eval_attr(file, ns, scope)?.value.to_py_str();
                let ns_macros: MacrosRef = Rc::new(RefCell::new(Macros::default()));
                macros
                    .borrow_mut()
                    .map
                    .insert(ns_name.clone(), MacroEntry::Namespace(ns_macros.clone()));
                let ns_scope: ScopeRef = Rc::new(RefCell::new(Scope {
                    vars: HashMap::new(),
                    parent: Some(scope.clone()),
                    namespace: true,
                }));
                scope
                    .borrow_mut()
                    .vars
                    .insert(ns_name, Entry::Value(Value::Scope(ns_scope.clone()), None));
                (ns_scope, ns_macros)
            }
            None => (scope.clone(), macros.clone()),
        };
        let optional = match e.attr("optional") {
            Some(o) => {
                let v = self.eval_attr(file, o, scope)?.value;
                boolean(&v, &o.value).map_err(|m| self.err(file, o.value_span.clone(), m))?
            }
            None => false,
        };
        let f = self.files[file as usize].clone();
        if e.children
            .iter()
            .any(|&c| matches!(f.nodes[c as usize], Node::Element(_)))
        {
            self.warn(
                file,
                e.name_span.clone(),
                "child elements of a <xacro:include> are ignored",
            );
        }
        let spec = self.eval_attr(file, filename, scope)?.value.to_py_str();
        let path = self.abs_filename(&spec);
        let paths = if spec.contains(['*', '?', '[']) {
            let dir = path.parent().unwrap_or(Path::new("."));
            let pattern = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
                .map(|entries| {
                    entries
                        .filter_map(|e| e.ok())
                        .filter(|e| wildcard(pattern.as_bytes(), e.file_name().as_encoded_bytes()))
                        .map(|e| normalize(&e.path()))
                        .collect()
                })
                .unwrap_or_default();
            found.sort();
            if found.is_empty() {
                self.warn(
                    file,
                    filename.value_span.clone(),
                    format!("include tag's filename spec \"{spec}\" matched no files"),
                );
            }
            found
        } else {
            vec![path]
        };
        let mut included = Vec::new();
        for path in paths {
            if self.include_depth >= self.limits().max_include_depth {
                return Err(self.err(
                    file,
                    e.name_span.clone(),
                    format!(
                        "includes nested more than {} deep (an include cycle?)",
                        self.limits().max_include_depth
                    ),
                ));
            }
            let id = match self.open(&path) {
                Ok(id) => id,
                Err(OpenError::Io(_)) if optional => continue,
                Err(OpenError::Io(m)) => {
                    return Err(self.err(
                        file,
                        filename.value_span.clone(),
                        format!("cannot include: {m}"),
                    ));
                }
                Err(OpenError::Xml {
                    file: bad,
                    offset,
                    message,
                }) => {
                    let at = offset as u32;
                    let mut err = self.err(bad, at..at, format!("XML: {message}"));
                    err.context.push((
                        "in the file included here".into(),
                        file,
                        e.name_span.clone(),
                    ));
                    return Err(err);
                }
            };
            let saved = self.push_frame(FrameKind::Include, file, e.name_span.clone());
            self.file_stack.push(id);
            self.include_depth += 1;
            let r = self.include_root(id, &ns_scope, &ns_macros);
            self.include_depth -= 1;
            self.file_stack.pop();
            self.frame = saved;
            included.extend(r?);
        }
        Self::remove_previous_comments(out);
        out.extend(included);
        Ok(())
    }

    fn include_root(&mut self, id: u32, scope: &ScopeRef, macros: &MacrosRef) -> R<Vec<OutNode>> {
        let f = self.files[id as usize].clone();
        let Some(Node::Element(root)) = f.nodes.first() else {
            return Ok(Vec::new());
        };
        // The root's attributes are evaluated (and dropped), as eval_all does.
        for a in &root.attributes {
            if !a.name.starts_with("xacro:") {
                self.eval_attr(id, a, scope)?;
            }
        }
        let mut inner = Vec::new();
        let mut ignored = Vec::new();
        self.children(id, &root.children, scope, macros, &mut inner, &mut ignored)?;
        Ok(inner)
    }

    fn property(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        scope: &ScopeRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        Self::remove_previous_comments(out);
        self.check_attrs(
            file,
            e,
            &["name", "value", "default", "remove", "scope", "lazy_eval"],
        );
        let name_attr = self.required(file, e, "name")?;
        let name = self.eval_attr(file, name_attr, scope)?.value.to_py_str();
        let bad_name = |ex: &Self, m: String| ex.err(file, name_attr.value_span.clone(), m);
        if !is_valid_name(&name) {
            return Err(bad_name(
                self,
                format!("property names must be valid Python identifiers: {name}"),
            ));
        }
        if name.starts_with("__") {
            return Err(bad_name(
                self,
                format!("property names must not start with a double underscore: {name}"),
            ));
        }
        let remove = match e.attr("remove") {
            Some(r) => {
                let v = self.eval_attr(file, r, scope)?.value;
                boolean(&v, &r.value).map_err(|m| self.err(file, r.value_span.clone(), m))?
            }
            None => false,
        };
        let value_attr = e.attr("value");
        let default_attr = e.attr("default");
        if usize::from(value_attr.is_some())
            + usize::from(default_attr.is_some())
            + usize::from(remove)
            > 1
        {
            return Err(bad_name(
                self,
                format!(
                    "property attributes default, value and remove are mutually exclusive: {name}"
                ),
            ));
        }
        if remove {
            if self.contains(scope, &name) {
                let mut cur = Some(scope.clone());
                while let Some(t) = cur {
                    t.borrow_mut().vars.remove(&name);
                    cur = t.borrow().parent.clone();
                }
            }
            return Ok(());
        }
        let scope_attr = e.attr("scope").map(|s| s.value.to_string());
        let mut text_attr = value_attr;
        if let Some(d) = default_attr {
            if scope_attr.is_some() {
                self.warn(
                    file,
                    d.span.clone(),
                    format!(
                        "{name}: a default property value can only be defined in the local scope"
                    ),
                );
            }
            if self.contains(scope, &name) {
                return Ok(());
            }
            text_attr = Some(d);
        }
        let mut lazy = match e.attr("lazy_eval") {
            Some(l) => {
                let v = self.eval_attr(file, l, scope)?.value;
                boolean(&v, &l.value).map_err(|m| self.err(file, l.value_span.clone(), m))?
            }
            None => true,
        };
        let target = match scope_attr.as_deref() {
            Some("global") => {
                lazy = false;
                let mut t = scope.clone();
                loop {
                    let p = t.borrow().parent.clone();
                    match p {
                        Some(p) => t = p,
                        None => break t,
                    }
                }
            }
            Some("parent") => {
                lazy = false;
                let parent = scope.borrow().parent.clone();
                let Some(mut t) = parent else {
                    self.warn(
                        file,
                        e.name_span.clone(),
                        format!("{name}: no parent scope at global scope"),
                    );
                    return Ok(());
                };
                if !scope.borrow().namespace {
                    loop {
                        let next = if t.borrow().namespace {
                            t.borrow().parent.clone()
                        } else {
                            None
                        };
                        match next {
                            Some(p) => t = p,
                            None => break,
                        }
                    }
                }
                t
            }
            _ => scope.clone(),
        };
        let at = (file, name_attr.value_span.clone());
        let Some(text_attr) = text_attr else {
            // A block property: its content, evaluated where inserted.
            self.set_block(&target, &format!("**{name}"), Block::Source { file, node });
            return Ok(());
        };
        let origin = self.attr_origin(file, text_attr);
        let literal = |ex: &Self, span: Range<u32>| {
            origin.exact.then(|| Literal {
                file,
                span,
                frame: ex.frame,
                name: format!("property '{name}'"),
                computed: false,
            })
        };
        if lazy {
            let lit = literal(self, text_attr.value_span.clone());
            let frame = self.frame;
            self.set(
                &target,
                &name,
                Value::str(&text_attr.value),
                lit,
                Some((origin, frame)),
                at,
            );
        } else {
            let ev = self.eval_text(&text_attr.value, &origin, scope)?;
            let lit = ev.lit.map(|l| Literal {
                name: format!("property '{name}'"),
                ..l
            });
            self.set(&target, &name, ev.value, lit, None, at);
        }
        Ok(())
    }

    fn set_block(&mut self, table: &ScopeRef, key: &str, block: Block) {
        table
            .borrow_mut()
            .vars
            .insert(key.to_string(), Entry::Block(block));
    }

    fn define_macro(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        Self::remove_previous_comments(out);
        self.check_attrs(file, e, &["name", "params"]);
        let name_attr = self.required(file, e, "name")?;
        let mut name = name_attr.value.to_string();
        if name == "call" {
            return Err(self.err(
                file,
                name_attr.value_span.clone(),
                "invalid use of macro name 'call'",
            ));
        }
        if name.contains('.') {
            return Err(self.err(
                file,
                name_attr.value_span.clone(),
                format!("macro names must not contain '.' (reserved for namespaces): {name}"),
            ));
        }
        if let Some(stripped) = name.strip_prefix("xacro:") {
            self.warn(
                file,
                name_attr.value_span.clone(),
                format!("macro names must not contain the prefix 'xacro:': {name}"),
            );
            name = stripped.to_string();
        }
        let mut params = Vec::new();
        let mut defaults = HashMap::new();
        if let Some(p) = e.attr("params") {
            let text = &*p.value;
            let mut at = 0;
            while at < text.len() && !text[at..].trim().is_empty() {
                let (spec, next) = parse_param(text, at);
                if spec.name.is_empty() {
                    break;
                }
                if spec.has_spec {
                    let default = spec.default.clone().map(|r| {
                        let origin = TextOrigin {
                            file,
                            span: if p.exact {
                                p.value_span.start + r.start as u32
                                    ..p.value_span.start + r.end as u32
                            } else {
                                p.value_span.clone()
                            },
                            exact: p.exact,
                        };
                        (text[r].to_string(), origin)
                    });
                    defaults.insert(
                        spec.name.clone(),
                        (spec.forward.then(|| spec.name.clone()), default),
                    );
                }
                params.push(spec.name);
                at = next.max(at + 1);
            }
        }
        macros.borrow_mut().map.insert(
            name.clone(),
            MacroEntry::Macro(Rc::new(Macro {
                name,
                params,
                defaults,
                file,
                node,
            })),
        );
        Ok(())
    }

    /// `resolve_macro`: the macro, and the macro table and scope of the
    /// namespace it was found in (the caller's, for a plain name).
    fn resolve_macro(
        &mut self,
        full: &str,
        macros: &MacrosRef,
        scope: &ScopeRef,
    ) -> R<Option<(MacrosRef, ScopeRef, Rc<Macro>)>> {
        fn find(table: &MacrosRef, name: &str) -> Option<MacroEntry> {
            let mut cur = table.clone();
            loop {
                if let Some(e) = cur.borrow().map.get(name) {
                    return Some(e.clone());
                }
                let parent = cur.borrow().parent.clone();
                cur = parent?;
            }
        }
        if let Some(MacroEntry::Macro(m)) = find(macros, full) {
            return Ok(Some((macros.clone(), scope.clone(), m)));
        }
        let mut parts: Vec<&str> = full.split('.').collect();
        let Some(name) = parts.pop() else {
            return Ok(None);
        };
        if parts.is_empty() {
            return Ok(None);
        }
        let (mut m, mut s) = (macros.clone(), scope.clone());
        for ns in parts {
            let Some(MacroEntry::Namespace(next)) = find(&m, ns) else {
                return Ok(None);
            };
            m = next;
            match self.lookup(&s, ns)? {
                Some((Value::Scope(next), _)) => s = next,
                _ => return Ok(None),
            }
        }
        match find(&m, name) {
            Some(MacroEntry::Macro(mac)) => Ok(Some((m, s, mac))),
            _ => Ok(None),
        }
    }

    /// `handle_macro_call` (and `handle_dynamic_macro_call`).
    #[allow(clippy::too_many_arguments)]
    fn call(
        &mut self,
        file: u32,
        e: &Element,
        tag: &str,
        renamed: bool,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        let mut skip: Vec<&str> = Vec::new();
        if renamed {
            skip.push("xacro:name");
        }
        let name = if tag == "xacro:call" {
            let m = self.required(file, e, "macro")?;
            skip.push("macro");
            let n = self.eval_attr(file, m, scope)?.value.to_py_str();
            if n.is_empty() {
                return Err(self.err(
                    file,
                    m.value_span.clone(),
                    "xacro:call is missing the 'macro' attribute",
                ));
            }
            n
        } else {
            tag["xacro:".len()..].to_string()
        };
        let Some((m_macros, m_scope, m)) = self.resolve_macro(&name, macros, scope)? else {
            return Err(self.err(
                file,
                e.name_span.clone(),
                format!("unknown macro name: xacro:{name}"),
            ));
        };
        self.macro_calls += 1;
        if self.macro_calls > self.limits().max_macro_calls {
            return Err(self.err(
                file,
                e.name_span.clone(),
                format!(
                    "more than {} macro calls (a macro that multiplies without end?); stopped here",
                    self.limits().max_macro_calls
                ),
            ));
        }
        if self.macro_depth >= self.limits().max_macro_depth {
            return Err(self.err(
                file,
                e.name_span.clone(),
                format!(
                    "macros nested more than {} deep (a macro that calls itself without end?); stopped here",
                    self.limits().max_macro_depth
                ),
            ));
        }
        let local: ScopeRef = Rc::new(RefCell::new(Scope {
            vars: HashMap::new(),
            parent: Some(m_scope),
            namespace: false,
        }));
        let local_macros: MacrosRef = Rc::new(RefCell::new(Macros {
            map: HashMap::new(),
            parent: Some(m_macros),
        }));
        let mut params = m.params.clone();
        let in_macro = |ex: &Self, span: Range<u32>, msg: String| {
            let mut err = ex.err(file, span, msg);
            err.context.push((
                format!("macro '{}' is defined here", m.name),
                m.file,
                match &ex.files[m.file as usize].nodes[m.node as usize] {
                    Node::Element(d) => d.name_span.clone(),
                    _ => 0..0,
                },
            ));
            err
        };
        for a in &e.attributes {
            if skip.contains(&&*a.name) {
                continue;
            }
            let Some(i) = params.iter().position(|p| **p == *a.name) else {
                return Err(in_macro(
                    self,
                    a.span.clone(),
                    format!(
                        "invalid parameter \"{}\" (macro '{}' takes {})",
                        a.name,
                        m.name,
                        m.params.join(", ")
                    ),
                ));
            };
            params.remove(i);
            let ev = self.eval_attr(file, a, scope)?;
            let lit = ev.lit.map(|l| Literal {
                name: format!("parameter '{}' of macro '{}'", a.name, m.name),
                ..l
            });
            self.set(&local, &a.name, ev.value, lit, None, (file, a.span.clone()));
        }
        // Block parameters: the call's children, expanded in the caller's scope.
        let mut blocks = Vec::new();
        let mut ignored = Vec::new();
        self.children(file, &e.children, scope, macros, &mut blocks, &mut ignored)?;
        let mut block_elements = blocks.into_iter().filter_map(|n| match n {
            OutNode::Element(el) => Some(el),
            _ => None,
        });
        for p in params.clone() {
            if p.starts_with('*') {
                let Some(block) = block_elements.next() else {
                    return Err(in_macro(
                        self,
                        e.name_span.clone(),
                        format!("not enough blocks for macro '{}' (missing {p})", m.name),
                    ));
                };
                params.retain(|q| *q != p);
                self.set_block(&local, &p, Block::Expanded(Rc::new(*block)));
            }
        }
        if let Some(extra) = block_elements.next() {
            return Err(in_macro(
                self,
                e.name_span.clone(),
                format!(
                    "unused block \"{}\" in the call of macro '{}'",
                    extra.name, m.name
                ),
            ));
        }
        for p in params.clone() {
            if p.starts_with('*') {
                continue;
            }
            let Some((forward, default)) = m.defaults.get(&p) else {
                continue;
            };
            let value = match forward {
                Some(f) => self.lookup(scope, f)?,
                None => None,
            };
            let (v, lit) = match (value, default) {
                (Some(found), _) => found,
                (None, Some((text, origin))) => {
                    let ev = self.eval_text(text, origin, scope)?;
                    (ev.value, ev.lit)
                }
                (None, None) if forward.is_some() => {
                    return Err(in_macro(
                        self,
                        e.name_span.clone(),
                        format!("undefined property to forward: {p}"),
                    ));
                }
                (None, None) => (Value::str(""), None),
            };
            let lit = lit.map(|l| Literal {
                name: format!("parameter '{p}' of macro '{}'", m.name),
                ..l
            });
            self.set(&local, &p, v, lit, None, (file, e.name_span.clone()));
            params.retain(|q| *q != p);
        }
        if !params.is_empty() {
            return Err(in_macro(
                self,
                e.name_span.clone(),
                format!(
                    "undefined parameters [{}] in the call of macro '{}'",
                    params.join(","),
                    m.name
                ),
            ));
        }
        let saved = self.push_frame(FrameKind::Macro(m.name.clone()), file, e.name_span.clone());
        self.macro_depth += 1;
        let body = self.files[m.file as usize].clone();
        let r = match &body.nodes[m.node as usize] {
            Node::Element(def) => {
                let mut inner = Vec::new();
                let mut ignored = Vec::new();
                self.children(
                    m.file,
                    &def.children,
                    &local,
                    &local_macros,
                    &mut inner,
                    &mut ignored,
                )
                .map(|()| inner)
            }
            _ => Ok(Vec::new()),
        };
        self.macro_depth -= 1;
        self.frame = saved;
        let inner = r?;
        Self::remove_previous_comments(out);
        out.extend(inner);
        Ok(())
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

fn absolute(path: &Path) -> PathBuf {
    if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().map_or_else(|_| path.to_path_buf(), |d| d.join(path))
    }
}

/// Names in `${...}`: the scope chain of the expansion.
struct ScopeEnv<'x, 'o> {
    ex: &'x mut Expander<'o>,
    scope: ScopeRef,
}

fn undefined(name: &str) -> EvalError {
    EvalError::new(format!("name '{name}' is not defined"))
}

impl ScopeEnv<'_, '_> {
    fn get(&mut self, scope: &ScopeRef, name: &str) -> Result<Value, EvalError> {
        if name.starts_with("__") {
            return Err(EvalError::new(format!("use of invalid name '{name}'")));
        }
        match self.ex.lookup(scope, name) {
            Ok(Some((v, _))) => Ok(v),
            Ok(None) => Err(undefined(name)),
            Err(e) => {
                self.ex.pending = Some(e);
                Err(EvalError::new(PENDING))
            }
        }
    }
}

impl Env for ScopeEnv<'_, '_> {
    fn lookup(&mut self, name: &str) -> Result<Value, EvalError> {
        let scope = self.scope.clone();
        self.get(&scope, name)
    }

    fn scope_lookup(&mut self, scope: &ScopeRef, name: &str) -> Result<Value, EvalError> {
        self.get(scope, name)
    }

    fn load_yaml(&mut self, path: &str) -> Result<Value, EvalError> {
        self.ex.load_yaml(path)
    }

    fn arg(&mut self, name: &str) -> Result<Value, EvalError> {
        self.ex
            .args
            .get(name)
            .map(|(v, _)| Value::str(v))
            .ok_or_else(|| EvalError::new(format!("KeyError: '{name}' (no such xacro argument)")))
    }

    fn abs_filename(&mut self, path: &str) -> String {
        self.ex.abs_filename(path).display().to_string()
    }

    fn message(&mut self, kind: &str, text: &str) {
        let file = self.ex.current_file();
        self.ex.warnings.push(Warning {
            message: format!("{kind}: {text}"),
            file,
            span: 0..0,
            frame: self.ex.frame,
        });
    }

    fn extension(&mut self, _: Builtin, _: &[Value]) -> Result<Value, EvalError> {
        Err(EvalError::new("only available in $(eval ...)"))
    }
}

/// Names in `$(eval ...)`: the arguments, read as numbers or booleans where
/// they are ones, and roslaunch's functions.
struct ExtensionEnv<'x, 'o> {
    ex: &'x mut Expander<'o>,
}

impl Env for ExtensionEnv<'_, '_> {
    fn lookup(&mut self, name: &str) -> Result<Value, EvalError> {
        let f = match name {
            "arg" => Some(Builtin::ExtArg),
            "dirname" => Some(Builtin::ExtDirname),
            "env" => Some(Builtin::ExtEnv),
            "optenv" => Some(Builtin::ExtOptenv),
            "find" => Some(Builtin::ExtFind),
            _ => None,
        };
        if let Some(f) = f {
            return Ok(Value::Builtin(f));
        }
        if let Some(v) = eval::eval_extension_global(name) {
            return Ok(v);
        }
        if let Some((v, _)) = self.ex.args.get(name) {
            return Ok(convert_auto(v));
        }
        eval::python_builtin(name).ok_or_else(|| undefined(name))
    }

    fn scope_lookup(&mut self, _: &ScopeRef, name: &str) -> Result<Value, EvalError> {
        Err(undefined(name))
    }

    fn load_yaml(&mut self, _: &str) -> Result<Value, EvalError> {
        Err(undefined("load_yaml"))
    }

    fn arg(&mut self, name: &str) -> Result<Value, EvalError> {
        Err(undefined(name))
    }

    fn abs_filename(&mut self, path: &str) -> String {
        path.to_string()
    }

    fn message(&mut self, _: &str, _: &str) {}

    fn extension(&mut self, f: Builtin, args: &[Value]) -> Result<Value, EvalError> {
        let text = |i: usize| -> Result<String, EvalError> {
            match args.get(i) {
                Some(Value::Str(s)) => Ok(s.to_string()),
                Some(other) => Ok(other.to_py_str()),
                None => Err(EvalError::new(format!("{}() needs an argument", f.name()))),
            }
        };
        match f {
            Builtin::ExtArg => {
                let name = text(0)?;
                self.ex
                    .args
                    .get(&name)
                    .map(|(v, _)| convert_auto(v))
                    .ok_or_else(|| {
                        EvalError::new(format!("undefined substitution argument {name}"))
                    })
            }
            Builtin::ExtDirname => {
                let file = &self.ex.files[self.ex.current_file() as usize];
                let dir = file.source.path().parent().unwrap_or(Path::new(""));
                Ok(Value::str(&absolute(dir).display().to_string()))
            }
            Builtin::ExtEnv => {
                let name = text(0)?;
                std::env::var(&name)
                    .map(|v| Value::str(&v))
                    .map_err(|_| EvalError::new(format!("environment variable {name} is not set")))
            }
            Builtin::ExtOptenv => {
                let name = text(0)?;
                let default = if args.len() > 1 {
                    text(1)?
                } else {
                    String::new()
                };
                Ok(Value::str(&std::env::var(&name).unwrap_or(default)))
            }
            _ => {
                let name = text(0)?;
                self.ex
                    .find(&name)
                    .map(|p| Value::str(&p))
                    .map_err(EvalError::new)
            }
        }
    }
}

/// Only xacro's globals (the expressions of YAML unit tags).
struct GlobalEnv;

impl Env for GlobalEnv {
    fn lookup(&mut self, name: &str) -> Result<Value, EvalError> {
        eval::global(name).ok_or_else(|| undefined(name))
    }
    fn scope_lookup(&mut self, _: &ScopeRef, name: &str) -> Result<Value, EvalError> {
        Err(undefined(name))
    }
    fn load_yaml(&mut self, _: &str) -> Result<Value, EvalError> {
        Err(undefined("load_yaml"))
    }
    fn arg(&mut self, name: &str) -> Result<Value, EvalError> {
        Err(undefined(name))
    }
    fn abs_filename(&mut self, path: &str) -> String {
        path.to_string()
    }
    fn message(&mut self, _: &str, _: &str) {}
    fn extension(&mut self, _: Builtin, _: &[Value]) -> Result<Value, EvalError> {
        Err(EvalError::new("only available in $(eval ...)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn macro_parameters_parse_as_xacro_reads_them() {
        let all = |s: &str| {
            let mut out = Vec::new();
            let mut at = 0;
            while at < s.len() && !s[at..].trim().is_empty() {
                let (p, next) = parse_param(s, at);
                out.push((
                    p.name.clone(),
                    p.forward,
                    p.default.map(|r| s[r].to_string()),
                    p.has_spec,
                ));
                at = next.max(at + 1);
            }
            out
        };
        let got = all("a b:=1 *origin c:=^ d:=^|x e:='a b' f:=${x*2} **blk g=\"q\" h:=");
        let names: Vec<&str> = got.iter().map(|g| g.0.as_str()).collect();
        assert_eq!(
            names,
            ["a", "b", "*origin", "c", "d", "e", "f", "**blk", "g", "h"]
        );
        assert_eq!(got[1].2.as_deref(), Some("1"));
        assert!(got[3].1 && got[3].2.is_none());
        assert!(got[4].1 && got[4].2.as_deref() == Some("x"));
        assert_eq!(got[5].2.as_deref(), Some("'a b'"));
        assert_eq!(got[6].2.as_deref(), Some("${x*2}"));
        assert_eq!(got[8].2.as_deref(), Some("\"q\""));
        assert!(got[9].3 && got[9].2.is_none());
    }

    #[test]
    fn text_tokens_follow_xacro_lexer() {
        let kinds = |s: &str| -> Vec<String> {
            match lex(s) {
                Ok(t) => t
                    .iter()
                    .map(|t| match t {
                        Token::Text(r) => format!("T{}", &s[r.clone()]),
                        Token::Escaped(r) => format!("E{}", &s[r.clone()]),
                        Token::Expr(r) => format!("X{}", &s[r.clone()]),
                        Token::Extension(r) => format!("A{}", &s[r.clone()]),
                    })
                    .collect(),
                Err(at) => vec![format!("err@{at}")],
            }
        };
        assert_eq!(kinds("a ${b} $(c d)"), ["Ta ", "Xb", "T ", "Ac d"]);
        assert_eq!(kinds("$${x}"), ["E${", "Tx}"]);
        assert_eq!(kinds("5$"), ["T5", "T$"]);
        assert_eq!(kinds("$a"), ["T$a"]);
        assert_eq!(kinds("${x"), ["err@0"]);
        assert_eq!(kinds("$$a"), ["err@0"]);
    }
}
