//! A finding about one place in one file.
//!
//! Loader errors and lint findings share this type, so every output format
//! (text, JSON, SARIF, GitHub annotations) renders both the same way.

use std::ops::Range;

mod codes;

use crate::source::{LineColumn, Source};
pub use codes::{Rule, Severity};

#[derive(Debug, Clone)]
pub struct Diagnostic {
    pub rule: Rule,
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
    pub at: Option<NoteLocation>,
}

/// A resolved position in some file (1-based line and column).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct NoteLocation {
    pub path: String,
    pub line: usize,
    pub column: usize,
    pub end_line: usize,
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
    Safe,
    Unsafe,
}

/// Replace the bytes `range` of the original text with `content`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edit {
    pub range: Range<usize>,
    pub content: String,
}

impl Edit {
    pub fn replace(range: Range<usize>, content: impl Into<String>) -> Self {
        Self {
            range,
            content: content.into(),
        }
    }

    pub fn insert(at: usize, content: impl Into<String>) -> Self {
        Self::replace(at..at, content)
    }

    pub fn delete(range: Range<usize>) -> Self {
        Self::replace(range, "")
    }
}

/// A repair: what it does, in one line, and its edits.
#[derive(Debug, Clone, PartialEq)]
pub struct Fix {
    pub title: String,
    pub safety: Safety,
    pub edits: Vec<Edit>,
}

impl Diagnostic {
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

    pub fn with_fix(mut self, safety: Safety, title: impl Into<String>, edits: Vec<Edit>) -> Self {
        self.fix = Some(Box::new(Fix {
            title: title.into(),
            safety,
            edits,
        }));
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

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
