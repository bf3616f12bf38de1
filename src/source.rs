//! The text of one input file and the mapping from byte offsets to
//! `line:column` positions.
//!
//! Owns reading the file (once), UTF-8 decoding with a located error (and
//! ISO-8859-1 decoding where the XML declaration names it), and
//! the byte-offset arithmetic every diagnostic uses. It knows nothing about
//! XML or URDF.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A 1-based line and column. The column counts Unicode scalar values, so a
/// tab or a multi-byte character is one column, as rustc and ruff count.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct LineColumn {
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in Unicode scalar values.
    pub column: usize,
}

impl fmt::Display for LineColumn {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// Why a file could not be read as text.
#[derive(Debug, thiserror::Error)]
pub enum SourceError {
    /// The file could not be read.
    #[error("{path}: cannot read file: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        error: std::io::Error,
    },
    /// The file is larger than the size limit.
    #[error(
        "{path}: file is {size} bytes, above the limit of {limit} bytes (raise it with --max-file-size)"
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size, bytes.
        size: u64,
        /// The `--max-file-size` limit, bytes.
        limit: u64,
    },
    /// The file is not valid UTF-8.
    #[error(
        "{path}:{at}: file is not valid UTF-8 (invalid byte sequence here); URDF files must be UTF-8"
    )]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// Where the first invalid byte sequence starts.
        at: LineColumn,
    },
}

/// Whether `bytes` open with an XML declaration whose `encoding` names
/// ISO-8859-1 (any case, and its aliases `latin1`, `latin-1`, `l1`).
fn declares_latin1(bytes: &[u8]) -> bool {
    let Some(rest) = bytes.strip_prefix(b"<?xml") else {
        return false;
    };
    let end = rest
        .windows(2)
        .position(|w| w == b"?>")
        .unwrap_or(rest.len());
    let declaration = String::from_utf8_lossy(&rest[..end]).to_ascii_lowercase();
    let Some((_, after)) = declaration.split_once("encoding") else {
        return false;
    };
    let value = after
        .trim_start()
        .trim_start_matches('=')
        .trim_start()
        .trim_start_matches(['"', '\''])
        .split(['"', '\''])
        .next()
        .unwrap_or_default();
    matches!(
        value,
        "iso-8859-1" | "iso8859-1" | "iso_8859-1" | "latin1" | "latin-1" | "l1"
    )
}

/// What standard input (the file name `-`) is called in messages.
pub const STDIN_NAME: &str = "<stdin>";

/// One input file's text, read once.
#[derive(Debug, Clone)]
pub struct Source {
    path: PathBuf,
    text: String,
    /// The file's bytes were ISO-8859-1, as its XML declaration says, and
    /// `text` is their decoding: byte offsets into `text` are not offsets
    /// into the file, and writing `text` back would change its encoding.
    latin1: bool,
    /// Byte offset of the first character of each line, built when a
    /// position is first asked for (a clean file never needs it).
    line_starts: OnceLock<Vec<usize>>,
}

/// Default limit on input size (64 MiB).
pub const DEFAULT_MAX_FILE_SIZE: u64 = 64 * 1024 * 1024;

impl Source {
    /// Reads `path` (`-`: standard input), refusing files above `max_size`
    /// bytes.
    pub fn read(path: &Path, max_size: u64) -> Result<Self, SourceError> {
        let io = |error| SourceError::Io {
            path: path.to_path_buf(),
            error,
        };
        if path.as_os_str() == "-" {
            return Self::read_stdin(max_size);
        }
        let size = std::fs::metadata(path).map_err(io)?.len();
        if size > max_size {
            return Err(SourceError::TooLarge {
                path: path.to_path_buf(),
                size,
                limit: max_size,
            });
        }
        let bytes = std::fs::read(path).map_err(io)?;
        Self::from_bytes(path, bytes)
    }

    /// Reads standard input (at most `max_size` bytes), named
    /// [`STDIN_NAME`] in messages.
    fn read_stdin(max_size: u64) -> Result<Self, SourceError> {
        use std::io::Read;
        let path = Path::new(STDIN_NAME);
        let mut bytes = Vec::new();
        std::io::stdin()
            .lock()
            .take(max_size.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(|error| SourceError::Io {
                path: path.to_path_buf(),
                error,
            })?;
        if bytes.len() as u64 > max_size {
            return Err(SourceError::TooLarge {
                path: path.to_path_buf(),
                size: bytes.len() as u64,
                limit: max_size,
            });
        }
        Self::from_bytes(path, bytes)
    }

    /// Builds a source from raw bytes, checking that they are UTF-8; bytes
    /// that are not, under an XML declaration naming ISO-8859-1 (Latin-1),
    /// are decoded as that (as TinyXML2 reads any bytes, urdfdom loads
    /// such files).
    pub fn from_bytes(path: &Path, bytes: Vec<u8>) -> Result<Self, SourceError> {
        match String::from_utf8(bytes) {
            Ok(text) => Ok(Self::new(path, text)),
            Err(err) => {
                let valid = err.utf8_error().valid_up_to();
                let bytes = err.into_bytes();
                if declares_latin1(&bytes) {
                    return Ok(Self {
                        latin1: true,
                        ..Self::new(path, bytes.iter().map(|&b| char::from(b)).collect())
                    });
                }
                // The prefix up to `valid` is UTF-8 by definition.
                let prefix = String::from_utf8_lossy(&bytes[..valid]).into_owned();
                let at = Self::new(path, prefix).line_column(valid);
                Err(SourceError::NotUtf8 {
                    path: path.to_path_buf(),
                    at,
                })
            }
        }
    }

    /// A source with `text` already read, named `path` in messages.
    pub fn new(path: &Path, text: String) -> Self {
        Self {
            path: path.to_path_buf(),
            text,
            latin1: false,
            line_starts: OnceLock::new(),
        }
    }

    /// Whether the file was ISO-8859-1 and [`Source::text`] its decoding
    /// (see [`Source::from_bytes`]): nothing may write the text back.
    pub fn is_latin1(&self) -> bool {
        self.latin1
    }

    fn line_starts(&self) -> &[usize] {
        self.line_starts.get_or_init(|| {
            let newlines = self.text.bytes().filter(|&b| b == b'\n').count();
            let mut starts = Vec::with_capacity(newlines + 1);
            starts.push(0);
            starts.extend(self.text.match_indices('\n').map(|(i, _)| i + 1));
            starts
        })
    }

    /// The file's path as given ([`STDIN_NAME`] when [`Source::read`] read
    /// standard input).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The whole text.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The 1-based line and column of byte offset `offset` (clamped to the
    /// text; an offset inside a multi-byte character maps to that character).
    pub fn line_column(&self, offset: usize) -> LineColumn {
        let offset = offset.min(self.text.len());
        let line_starts = self.line_starts();
        let line_index = line_starts.partition_point(|&s| s <= offset) - 1;
        let start = line_starts[line_index];
        let mut column = 1;
        for (i, _) in self.text[start..].char_indices() {
            if start + i >= offset {
                break;
            }
            column += 1;
        }
        // A leading byte-order mark is not a column a user can see.
        if line_index == 0 && self.text.starts_with('\u{feff}') && offset > 0 {
            column -= 1;
        }
        LineColumn {
            line: line_index + 1,
            column,
        }
    }

    /// The text of the 1-based line `line`, without its line terminator.
    pub fn line_text(&self, line: usize) -> &str {
        let line_starts = self.line_starts();
        let Some(&start) = line_starts.get(line.wrapping_sub(1)) else {
            return "";
        };
        let end = line_starts
            .get(line)
            .map_or(self.text.len(), |&next| next - 1);
        let s = &self.text[start..end.max(start)];
        let s = s.strip_suffix('\r').unwrap_or(s);
        if line == 1 {
            s.strip_prefix('\u{feff}').unwrap_or(s)
        } else {
            s
        }
    }

    /// `path:line:column` of a byte offset, as diagnostics print it.
    pub fn locate(&self, offset: usize) -> String {
        format!("{}:{}", self.path.display(), self.line_column(offset))
    }

    /// The text of a byte range (clamped).
    pub fn slice(&self, range: Range<usize>) -> &str {
        let end = range.end.min(self.text.len());
        self.text.get(range.start.min(end)..end).unwrap_or("")
    }
}

/// A path as messages show it: relative to the current folder when inside it.
pub fn display_path(path: &Path) -> String {
    if path.is_absolute()
        && let Ok(cwd) = std::env::current_dir()
        && let Ok(rel) = path.strip_prefix(&cwd)
    {
        return rel.display().to_string();
    }
    path.display().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn src(text: &str) -> Source {
        Source::new(Path::new("t.urdf"), text.to_string())
    }

    #[test]
    fn positions_count_characters_from_one() {
        let s = src("ab\n\tcé\r\nxyz");
        assert_eq!(s.line_column(0), LineColumn { line: 1, column: 1 });
        assert_eq!(s.line_column(3), LineColumn { line: 2, column: 1 });
        // tab is one column
        assert_eq!(s.line_column(4), LineColumn { line: 2, column: 2 });
        // after the two-byte é
        assert_eq!(s.line_column(7), LineColumn { line: 2, column: 4 });
        assert_eq!(s.line_column(9), LineColumn { line: 3, column: 1 });
        assert_eq!(s.line_text(2), "\tcé");
    }

    #[test]
    fn byte_order_mark_is_not_a_column() {
        let s = src("\u{feff}<robot/>");
        assert_eq!(s.line_column(3), LineColumn { line: 1, column: 1 });
        assert_eq!(s.line_text(1), "<robot/>");
    }

    #[test]
    fn invalid_utf8_is_located() {
        let err =
            Source::from_bytes(Path::new("x.urdf"), b"<robot>\n  <a\xff/>".to_vec()).unwrap_err();
        match err {
            SourceError::NotUtf8 { at, .. } => assert_eq!(at, LineColumn { line: 2, column: 5 }),
            other => panic!("unexpected {other}"),
        }
    }

    #[test]
    fn latin1_bytes_under_a_latin1_declaration_are_decoded_as_latin1() {
        let bytes = b"<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n<robot name=\"r\xe9\"/>";
        let s = Source::from_bytes(Path::new("x.urdf"), bytes.to_vec()).unwrap();
        assert!(s.is_latin1());
        assert!(
            s.text().ends_with("<robot name=\"r\u{e9}\"/>"),
            "{}",
            s.text()
        );
        // Valid UTF-8 stays UTF-8 whatever the declaration says, as TinyXML2
        // passes the bytes through.
        let utf8 = "<?xml version='1.0' encoding='latin1'?><robot name=\"r\u{e9}\"/>";
        let s = Source::from_bytes(Path::new("x.urdf"), utf8.as_bytes().to_vec()).unwrap();
        assert!(!s.is_latin1());
        assert_eq!(s.text(), utf8);
        // Another declared encoding, or none, is still checked as UTF-8.
        for bytes in [
            &b"<?xml version=\"1.0\" encoding=\"windows-1252\"?><robot name=\"r\xe9\"/>"[..],
            &b"<robot name=\"r\xe9\"/>"[..],
        ] {
            assert!(Source::from_bytes(Path::new("x.urdf"), bytes.to_vec()).is_err());
        }
    }
}
