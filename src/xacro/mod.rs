//! xacro, natively: expands `*.urdf.xacro` files as Python xacro 2.1.1
//! (ROS 2's) does, and keeps a source map from every element, attribute
//! and value of the expanded URDF back to the xacro text it came from,
//! with the macro calls and includes it was expanded through.
//!
//! Owns the expansion ([`expand`]), its limits and its errors (located in
//! the xacro files, with the chain of calls that led there), and the
//! mapping of positions and edits in the expanded text back to the sources
//! (`map`). It never executes code: expressions are evaluated by our own
//! Python-subset interpreter (`expr`, `eval`), and only the files a
//! document includes or loads are read, each inside `--sandbox`.
//! `docs/xacro.md` lists what is supported and what differs from Python.

mod eval;
mod expand;
mod expr;
mod input;
pub mod map;
mod output;
mod value;
mod yaml;

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::diagnostic::{LocatedError, Location, Note, NoteLocation, Place};
use crate::packages::PackageResolver;
use crate::source::{DEFAULT_MAX_FILE_SIZE, Source, display_path};

pub use expand::ScopeRef;
pub use input::InputFile;
pub use map::{Mapped, SourceEdit};
pub use output::Layout;

/// Bounds on what an expansion may do (a macro bomb stops at one of them,
/// located where it happened).
#[derive(Debug, Clone)]
pub struct Limits {
    /// Deepest nesting of `xacro:include`.
    pub max_include_depth: usize,
    /// Deepest nesting of macro calls.
    pub max_macro_depth: usize,
    /// Most macro calls in one expansion.
    pub max_macro_calls: u64,
    /// Largest expanded text, bytes.
    pub max_output_bytes: usize,
    /// XML nodes per source file.
    pub max_nodes: u32,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_include_depth: 64,
            max_macro_depth: 200,
            max_macro_calls: 100_000,
            max_output_bytes: DEFAULT_MAX_FILE_SIZE as usize,
            max_nodes: 4_000_000,
        }
    }
}

/// What an expansion reads.
#[derive(Debug, Clone)]
pub struct XacroOptions {
    /// `NAME:=VALUE` mappings, in order (a later one wins).
    pub args: Vec<(String, String)>,
    /// `$(find pkg)` resolves here; its sandbox bounds every file opened.
    pub packages: PackageResolver,
    /// Bounds on the expansion.
    pub limits: Limits,
    /// Largest file read, bytes.
    pub max_file_size: u64,
    /// Texts to read instead of the files at these paths (as the expansion
    /// names them): `fix` expands its edited sources before writing them.
    pub overlay: Arc<std::collections::HashMap<PathBuf, String>>,
    /// A folder whose files are read from `overlay` only, never from disk.
    pub snapshot: Option<Arc<Snapshot>>,
    /// xacro's `--root-dir`: what `$(cwd)` names (None: the current
    /// folder). The caller resolves the top file against it.
    pub root_dir: Option<PathBuf>,
    /// Refuse `$(env NAME)` and `$(optenv NAME ...)` (`--no-env`, implied
    /// by `--sandbox`): an untrusted file must not copy the environment,
    /// CI secrets included, into the output or its messages.
    pub no_env: bool,
}

/// The files under a folder as they are somewhere else than on disk (a
/// commit): [`XacroOptions::overlay`] holds every text of it, so a file
/// under `root` that the overlay lacks is an error, not a read from disk,
/// and wildcard includes there match the snapshot's files.
#[derive(Debug, Clone, Default)]
pub struct Snapshot {
    /// The folder, absolute.
    pub root: PathBuf,
    /// What messages call the snapshot: a file it lacks is
    /// "NAME:PATH is not at NAME", PATH relative to `root`.
    pub name: String,
    /// Files of the snapshot the overlay does not hold (named as the
    /// overlay names files), each with why it is not read.
    pub withheld: std::collections::HashMap<PathBuf, String>,
}

impl Default for XacroOptions {
    fn default() -> Self {
        Self {
            args: Vec::new(),
            packages: PackageResolver::default(),
            limits: Limits::default(),
            max_file_size: DEFAULT_MAX_FILE_SIZE,
            overlay: Arc::default(),
            snapshot: None,
            root_dir: None,
            no_env: false,
        }
    }
}

/// Why `$(env)` and `$(optenv)` fail under `--no-env` or `--sandbox`.
pub const NO_ENV: &str = "environment variables are not read (--no-env, implied by --sandbox)";

/// No enclosing frame (the top file).
pub const NO_FRAME: u32 = u32::MAX;

/// One step of the chain an output node was expanded through.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Index in [`Expansion::frames`] of the enclosing frame ([`NO_FRAME`]
    /// for the top file).
    pub parent: u32,
    /// What was expanded.
    pub kind: FrameKind,
    /// The call, include or insert_block element (its name).
    pub file: u32,
    /// Byte span of that element's name in file `file`.
    pub span: Range<u32>,
}

/// What a [`Frame`] expanded.
#[derive(Debug, Clone, PartialEq)]
pub enum FrameKind {
    /// A call of the macro with this name.
    Macro(String),
    /// An `xacro:include`.
    Include,
    /// An `xacro:insert_block` of the block parameter with this name.
    Block(String),
}

/// Something xacro warns about (an unknown attribute, a redefined global),
/// or an `xacro.message`.
#[derive(Debug, Clone)]
pub struct Warning {
    /// What xacro says, without a place.
    pub message: String,
    /// Index in [`Expansion::files`] of the file it is about.
    pub file: u32,
    /// Byte span in that file.
    pub span: Range<u32>,
    /// Index in [`Expansion::frames`] of the frame it happened in.
    pub frame: u32,
}

/// A finished expansion: every file read, the frames, and the layout of
/// the expanded text (which the caller holds as a [`Source`]).
#[derive(Debug)]
pub struct Expansion {
    /// Every xacro and YAML file read; file 0 is the top file.
    pub files: Vec<Arc<InputFile>>,
    /// Every macro call, include and block insertion made, in order.
    pub frames: Vec<Frame>,
    /// Where each part of the expanded text came from.
    pub layout: Layout,
    /// Warnings and `xacro.message` output, in the order they arose.
    pub warnings: Vec<Warning>,
}

/// Why a xacro file could not be expanded: the crate's located error (its
/// file named as messages show it, relative to the working folder), and the
/// text of the file at fault, for diagnostics that point into it.
#[derive(Debug, Clone)]
pub struct XacroError {
    /// What went wrong, where, and the chain of macro calls and includes
    /// (innermost first).
    pub error: LocatedError,
    /// The file at fault (None: before any file was read).
    pub source: Option<Arc<Source>>,
}

impl XacroError {
    /// An error at the bytes `span` of `source` (or at no place when there
    /// is no source), with `notes`.
    fn new(
        message: String,
        source: Option<Arc<Source>>,
        span: Range<usize>,
        notes: Vec<Note>,
    ) -> Self {
        let location = source.as_deref().map(|s| Location {
            file: PathBuf::from(display_path(s.path())),
            place: Place::Span {
                start: s.line_column(span.start),
                span: Some(span),
            },
        });
        Self {
            error: LocatedError {
                location,
                message,
                notes,
            },
            source,
        }
    }

    /// The bytes at fault in [`XacroError::source`] (empty without one).
    pub fn span(&self) -> Range<usize> {
        match &self.error.location {
            Some(Location {
                place: Place::Span {
                    span: Some(span), ..
                },
                ..
            }) => span.clone(),
            _ => 0..0,
        }
    }
}

impl std::fmt::Display for XacroError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl std::error::Error for XacroError {}

/// Whether `text` read from `path` is xacro: a `.xacro` file, or one that
/// declares the xacro namespace and uses it (`<xacro:` or `${`/`$(`). A
/// URDF that xacro wrote keeps the declaration and nothing else: it is
/// read as it is.
pub fn is_xacro(path: &Path, text: &str) -> bool {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
    {
        return true;
    }
    let declares = text.contains("http://www.ros.org/wiki/xacro")
        || text.contains("http://ros.org/wiki/xacro");
    // Outside comments: an expanded URDF often keeps the namespace, and its
    // comments the `${side}` of the macro that wrote it (TIAGo's does).
    declares
        && outside_comments(text)
            .any(|t| t.contains("<xacro:") || t.contains("${") || t.contains("$("))
}

/// The stretches of `text` between XML comments.
fn outside_comments(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = Some(text);
    std::iter::from_fn(move || {
        let t = rest?;
        match t.find("<!--") {
            None => {
                rest = None;
                Some(t)
            }
            Some(open) => {
                rest = t[open..].find("-->").map(|close| &t[open + close + 3..]);
                Some(&t[..open])
            }
        }
    })
}

/// Expands the file at `top` (named by the user, so not checked against
/// the sandbox; every file it includes or loads is).
pub fn expand(top: &Path, options: &XacroOptions) -> Result<(Source, Expansion), XacroError> {
    let source = Source::read(top, options.max_file_size)
        .map_err(|e| XacroError::new(e.to_string(), None, 0..0, Vec::new()))?;
    expand_source(source, options)
}

/// Expands a top file already read (its path still anchors relative names).
///
/// Runs on a thread of its own with a large stack: expansion recurses once
/// per nested element and macro call (both bounded by [`Limits`]), and the
/// caller may be a worker thread with a small one.
pub fn expand_source(
    source: Source,
    options: &XacroOptions,
) -> Result<(Source, Expansion), XacroError> {
    const STACK: usize = 256 << 20;
    std::thread::scope(|scope| {
        let for_worker = source.clone();
        let worker = std::thread::Builder::new()
            .name("xacro".into())
            .stack_size(STACK)
            .spawn_scoped(scope, move || expand_here(for_worker, options));
        match worker {
            Ok(handle) => handle
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            Err(_) => expand_here(source, options),
        }
    })
}

fn expand_here(source: Source, options: &XacroOptions) -> Result<(Source, Expansion), XacroError> {
    let top_path = source.path().to_path_buf();
    let mut ex = expand::Expander::new(options);
    let top = match ex.add_source(source) {
        Ok(id) => id,
        Err(e) => return Err(open_error(&ex.files, &ex.frames, e)),
    };
    let root = ex
        .expand_root(top)
        .map_err(|e| render_error(&ex.files, &ex.frames, e))?;
    let banner = format!(
        "generated by urdf-tool xacro from {}: edit the xacro sources, not this file",
        display_path(&top_path)
    );
    let (text, layout) = output::write(&root, &banner);
    let expansion = Expansion {
        files: ex.files,
        frames: ex.frames,
        layout,
        warnings: ex.warnings,
    };
    Ok((Source::new(&top_path, text), expansion))
}

fn open_error(files: &[Arc<InputFile>], frames: &[Frame], e: expand::OpenError) -> XacroError {
    match e {
        expand::OpenError::Io(message) => XacroError::new(message, None, 0..0, Vec::new()),
        expand::OpenError::Xml {
            file,
            offset,
            message,
        } => render_error(
            files,
            frames,
            expand::XErr {
                message: format!("XML: {message}"),
                file,
                span: offset as u32..offset as u32,
                frame: NO_FRAME,
                context: Vec::new(),
            },
        ),
    }
}

/// A location in a file as a note shows it.
pub(crate) fn note_location(
    files: &[Arc<InputFile>],
    file: u32,
    span: &Range<u32>,
) -> Option<NoteLocation> {
    let f = files.get(file as usize)?;
    let start = f.source.line_column(span.start as usize);
    let end = f.source.line_column(span.end.max(span.start) as usize);
    Some(NoteLocation {
        path: display_path(f.source.path()),
        line: start.line,
        column: start.column,
        end_line: end.line,
        end_column: end.column,
    })
}

/// The notes of a frame chain, innermost first.
pub(crate) fn frame_notes(files: &[Arc<InputFile>], frames: &[Frame], mut frame: u32) -> Vec<Note> {
    let mut notes = Vec::new();
    while let Some(f) = frames.get(frame as usize) {
        let message = match &f.kind {
            FrameKind::Macro(name) => format!("in macro '{name}', called"),
            FrameKind::Include => "in a file included".to_string(),
            FrameKind::Block(name) => format!("in block '{name}', inserted"),
        };
        notes.push(Note {
            message,
            at: note_location(files, f.file, &f.span),
        });
        frame = f.parent;
    }
    notes
}

fn render_error(files: &[Arc<InputFile>], frames: &[Frame], e: expand::XErr) -> XacroError {
    let mut notes: Vec<Note> = e
        .context
        .iter()
        .map(|(message, file, span)| Note {
            message: message.clone(),
            at: note_location(files, *file, span),
        })
        .collect();
    notes.extend(frame_notes(files, frames, e.frame));
    XacroError::new(
        e.message,
        files.get(e.file as usize).map(|f| f.source.clone()),
        e.span.start as usize..e.span.end as usize,
        notes,
    )
}

impl Expansion {
    /// The warnings as `file:line:column: warning: message` lines.
    pub fn warning_lines(&self) -> Vec<String> {
        self.warnings
            .iter()
            .map(|w| {
                let place = note_location(&self.files, w.file, &w.span)
                    .map_or_else(String::new, |l| {
                        format!("{}:{}:{}: ", l.path, l.line, l.column)
                    });
                format!("{place}warning: {}", w.message)
            })
            .collect()
    }

    /// The source of file `file` (0 is the top file).
    pub fn source(&self, file: u32) -> Option<&Arc<Source>> {
        self.files.get(file as usize).map(|f| &f.source)
    }

    /// `d` (located in the expanded text) located in the xacro source it
    /// came from, with the macro calls and includes as notes. Its fix, in
    /// expanded-text offsets, is dropped (`fix` maps edits itself).
    pub fn relocate(&self, mut d: crate::diagnostic::Diagnostic) -> crate::diagnostic::Diagnostic {
        if let Some(m) = self.locate(&d.span) {
            d.span = m.span;
            d.file = self.source(m.file).cloned();
            d.notes.extend(m.notes);
            d.fix = None;
        }
        d
    }

    /// Every file read, as paths.
    pub fn paths(&self) -> Vec<PathBuf> {
        self.files
            .iter()
            .map(|f| f.source.path().to_path_buf())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xacro_is_told_by_extension_or_by_constructs_outside_comments() {
        let ns = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">"#;
        let urdf = Path::new("r.urdf");
        assert!(is_xacro(Path::new("r.urdf.xacro"), "<robot/>"));
        // An expanded file keeping the namespace and, in a comment, the
        // macro parameter that made it (TIAGo's arm).
        let expanded =
            format!("{ns}<!-- ${{side}} arm, from <xacro:arm> --><link name=\"a\"/></robot>");
        assert!(!is_xacro(urdf, &expanded));
        assert!(is_xacro(
            urdf,
            &format!("{ns}<link name=\"${{n}}\"/></robot>")
        ));
        assert!(is_xacro(
            urdf,
            &format!("{ns}<!-- c --><xacro:property name=\"n\" value=\"1\"/></robot>")
        ));
        // An unterminated comment hides the rest.
        assert!(!is_xacro(urdf, &format!("{ns}<!-- <xacro:x/>")));
        // No namespace: a URDF, whatever it holds.
        assert!(!is_xacro(
            urdf,
            "<robot name=\"r\"><link name=\"${n}\"/></robot>"
        ));
    }
}
