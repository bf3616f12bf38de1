//! The one located error: what went wrong, where (a file and a place in it),
//! and the notes that explain it (macro calls, includes).
//!
//! Every input reader of the crate (scenes, waypoints, limits, templates,
//! measurements, configuration, xacro) returns it or a type that wraps it;
//! lint findings are [`Diagnostic`](super::Diagnostic)s, which add a rule, a
//! severity and a fix.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};

use super::Note;
use crate::source::{LineColumn, Source};

/// Where in a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Place {
    /// The file as a whole.
    File,
    /// A 1-based line (a record of a table).
    Line(usize),
    /// A position: its 1-based line and column, and the byte range when the
    /// reader knows it.
    Span {
        /// 1-based line and column of the start.
        start: LineColumn,
        /// The bytes at fault, when known.
        span: Option<Range<usize>>,
    },
    /// A place in a structured document that has no line of its own
    /// (`results[0]`).
    Key(String),
}

/// A place in one file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file, as messages name it.
    pub file: PathBuf,
    /// Where in the file.
    pub place: Place,
}

impl Location {
    /// The file `path` as a whole.
    pub fn file(path: &Path) -> Self {
        Self {
            file: path.to_path_buf(),
            place: Place::File,
        }
    }

    /// Byte `offset` of `source`.
    pub fn offset(source: &Source, offset: usize) -> Self {
        Self::span(source, offset..offset)
    }

    /// The bytes `span` of `source`.
    pub fn span(source: &Source, span: Range<usize>) -> Self {
        Self {
            file: source.path().to_path_buf(),
            place: Place::Span {
                start: source.line_column(span.start),
                span: Some(span),
            },
        }
    }

    /// A 1-based `line` and `column` of `source`, as a parser reported them.
    pub fn line_column(source: &Source, line: usize, column: usize) -> Self {
        Self {
            file: source.path().to_path_buf(),
            place: Place::Span {
                start: LineColumn { line, column },
                span: None,
            },
        }
    }

    /// The 1-based `line` of `source`.
    pub fn line(source: &Source, line: usize) -> Self {
        Self {
            file: source.path().to_path_buf(),
            place: Place::Line(line),
        }
    }

    /// A place `key` in the structured document `path`.
    pub fn key(path: &Path, key: impl Into<String>) -> Self {
        Self {
            file: path.to_path_buf(),
            place: Place::Key(key.into()),
        }
    }

    /// The same place without its column: the line of a position, the
    /// location itself otherwise.
    pub fn whole_line(&self) -> Self {
        match &self.place {
            Place::Span { start, .. } => Self {
                file: self.file.clone(),
                place: Place::Line(start.line),
            },
            _ => self.clone(),
        }
    }
}

/// `file`, `file:line`, `file:line:column` or `file: key`.
impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = self.file.display();
        match &self.place {
            Place::File => write!(f, "{file}"),
            Place::Line(line) => write!(f, "{file}:{line}"),
            Place::Span { start, .. } => write!(f, "{file}:{start}"),
            Place::Key(key) => write!(f, "{file}: {key}"),
        }
    }
}

/// A problem in an input file, located: `file:line:column: error: message`,
/// then a `= note:` line per note.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LocatedError {
    /// Where; `None` when no file was read yet.
    pub location: Option<Location>,
    /// What is wrong, without the place or an `error:` prefix.
    pub message: String,
    /// What explains it, innermost first (macro calls, includes).
    pub notes: Vec<Note>,
}

impl LocatedError {
    /// An error at `location`.
    pub fn new(location: Location, message: impl Into<String>) -> Self {
        Self {
            location: Some(location),
            message: message.into(),
            notes: Vec::new(),
        }
    }

    /// An error at byte `offset` of `source`.
    pub fn at(source: &Source, offset: usize, message: impl Into<String>) -> Self {
        Self::new(Location::offset(source, offset), message)
    }

    /// An error at a 1-based `line` and `column` of `source`.
    pub fn at_line(
        source: &Source,
        line: usize,
        column: usize,
        message: impl Into<String>,
    ) -> Self {
        Self::new(Location::line_column(source, line, column), message)
    }

    /// An error about the file as a whole.
    pub fn file(path: &Path, message: impl Into<String>) -> Self {
        Self::new(Location::file(path), message)
    }

    /// Where, as printed: `file:line:column`, `file:line`, `file: key`, the
    /// file alone, or empty when there is no place.
    pub fn place(&self) -> String {
        self.location
            .as_ref()
            .map_or_else(String::new, ToString::to_string)
    }
}

impl fmt::Display for LocatedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Some(at) => write!(f, "{at}: error: {}", self.message)?,
            None => write!(f, "error: {}", self.message)?,
        }
        for n in &self.notes {
            write!(f, "\n  = note: {}", n.render())?;
        }
        Ok(())
    }
}

impl std::error::Error for LocatedError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_place_prints_as_messages_write_it() {
        let s = Source::new(Path::new("w.yaml"), "a: 1\nb: x\n".into());
        assert_eq!(
            LocatedError::at(&s, 8, "bad").to_string(),
            "w.yaml:2:4: error: bad"
        );
        assert_eq!(Location::offset(&s, 8).whole_line().to_string(), "w.yaml:2");
        assert_eq!(LocatedError::at_line(&s, 1, 3, "m").place(), "w.yaml:1:3");
        assert_eq!(
            LocatedError::file(Path::new("f.csv"), "m").to_string(),
            "f.csv: error: m"
        );
        assert_eq!(
            Location::key(Path::new("ik.json"), "results[0]").to_string(),
            "ik.json: results[0]"
        );
        let e = LocatedError {
            location: None,
            message: "no file".into(),
            notes: vec![Note {
                message: "included".into(),
                at: None,
            }],
        };
        assert_eq!(e.to_string(), "error: no file\n  = note: included");
    }
}
