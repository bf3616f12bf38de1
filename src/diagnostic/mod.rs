//! A finding about one place in one file.
//!
//! Loader errors and lint findings share this type, so every output format
//! (text, JSON, SARIF, GitHub annotations) renders both the same way.

use std::ops::Range;

mod codes;
pub mod edit;
mod located;

use crate::source::{LineColumn, Source};
pub use codes::{Rule, Severity};
pub use located::{LocatedError, Location, Place};

/// A finding: which rule, how severe, where (a byte range in one file), and
/// optionally help, a fix and notes.
#[derive(Debug, Clone)]
pub struct Diagnostic {
    /// The rule that found it.
    pub rule: Rule,
    /// How severe: the rule's default unless the configuration overrides it.
    pub severity: Severity,
    /// One line naming the element, e.g. "joint 'elbow' has lower > upper".
    pub message: String,
    /// Byte range of the offending element or attribute in the source.
    pub span: Range<usize>,
    /// What to do about it, one line.
    pub help: Option<String>,
    /// A repair as edits to the original text, when the rule has one.
    pub fix: Option<Box<Fix>>,
    /// Further places that explain the finding, innermost first: for a
    /// xacro input, the macro calls and includes it was expanded through.
    pub notes: Vec<Note>,
    /// The file `span` points into when it is not the checked file itself
    /// (a finding on a xacro input points into the .xacro sources).
    pub file: Option<std::sync::Arc<Source>>,
}

/// A note attached to a finding, with its place when it has one.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Note {
    /// "in macro 'ur_robot', called": the location follows as "at ...".
    pub message: String,
    /// Where the note points, when it has a place.
    pub at: Option<NoteLocation>,
}

/// A resolved position in some file (1-based line and column).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct NoteLocation {
    /// The file, as displayed.
    pub path: String,
    /// 1-based line of the start.
    pub line: usize,
    /// 1-based column of the start, in Unicode scalar values.
    pub column: usize,
    /// 1-based line of the end (the end of the byte range, exclusive).
    pub end_line: usize,
    /// 1-based column of the end, in Unicode scalar values.
    pub end_column: usize,
}

impl Note {
    /// `in macro 'ur_robot', called at urdf/ur.urdf.xacro:34:5`.
    pub fn render(&self) -> String {
        match &self.at {
            Some(l) => format!("{} at {}:{}:{}", self.message, l.path, l.line, l.column),
            None => self.message.clone(),
        }
    }
}

/// Whether a fix only repairs what is unambiguous (safe) or changes
/// kinematics or invents data (unsafe: applied only with `--unsafe`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Safety {
    /// Repairs only what is unambiguous; `fix` applies it without `--unsafe`.
    Safe,
    /// Changes kinematics or invents data; applied only with `--unsafe`.
    Unsafe,
}

/// Replace the bytes `range` of the original text with `content`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edit {
    /// The bytes of the original text to replace (empty to insert).
    pub range: Range<usize>,
    /// The replacement text (empty to delete).
    pub content: String,
}

impl Edit {
    /// Replace the bytes `range` with `content`.
    pub fn replace(range: Range<usize>, content: impl Into<String>) -> Self {
        Self {
            range,
            content: content.into(),
        }
    }

    /// Insert `content` at byte offset `at`.
    pub fn insert(at: usize, content: impl Into<String>) -> Self {
        Self::replace(at..at, content)
    }

    /// Delete the bytes `range`.
    pub fn delete(range: Range<usize>) -> Self {
        Self::replace(range, "")
    }
}

/// A repair: what it does, in one line, and its edits.
#[derive(Debug, Clone, PartialEq)]
pub struct Fix {
    /// What the fix does, one line.
    pub title: String,
    /// Whether it is safe to apply without `--unsafe`.
    pub safety: Safety,
    /// The edits to the original text.
    pub edits: Vec<Edit>,
}

impl Diagnostic {
    /// A finding of `rule` on the bytes `span`, at the rule's default severity,
    /// with no help, fix, notes or separate file.
    pub fn new(rule: Rule, span: Range<usize>, message: impl Into<String>) -> Self {
        Self {
            rule,
            severity: rule.default_severity(),
            message: message.into(),
            span,
            help: None,
            fix: None,
            notes: Vec::new(),
            file: None,
        }
    }

    /// The same finding with a fix of `safety` made of `edits`.
    pub fn with_fix(mut self, safety: Safety, title: impl Into<String>, edits: Vec<Edit>) -> Self {
        self.fix = Some(Box::new(Fix {
            title: title.into(),
            safety,
            edits,
        }));
        self
    }

    /// The same finding with one line of help.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The line and column where the finding starts, in `file` when it is set,
    /// otherwise in `source`.
    pub fn start(&self, source: &Source) -> LineColumn {
        self.file
            .as_deref()
            .unwrap_or(source)
            .line_column(self.span.start)
    }

    /// `file:line:col: severity[CODE name]: message`, with the help on a
    /// second line: the one-line form used for errors of commands other than
    /// `validate`.
    pub fn render_short(&self, source: &Source) -> String {
        let source = self.file.as_deref().unwrap_or(source);
        let mut s = format!(
            "{}: {}[{}/{}]: {}",
            source.locate(self.span.start),
            self.severity,
            self.rule.code(),
            self.rule.name(),
            self.message
        );
        for n in &self.notes {
            s.push_str("\n  = note: ");
            s.push_str(&n.render());
        }
        if let Some(help) = &self.help {
            s.push_str("\n  help: ");
            s.push_str(help);
        }
        s
    }
}
