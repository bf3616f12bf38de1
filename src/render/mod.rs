//! Output formats for `validate`'s reports: human text, JSON, SARIF 2.1.0
//! and GitHub workflow annotations. Each takes the same reports; none
//! computes anything.

pub mod github;
pub mod json;
pub mod sarif;
pub mod text;

use std::path::Path;

use crate::diagnostic::Diagnostic;
use crate::source::{LineColumn, Source};

/// Start and end (exclusive end, as a position) of a diagnostic.
pub(crate) fn span_positions(d: &Diagnostic, source: &Source) -> (LineColumn, LineColumn) {
    let start = source.line_column(d.span.start);
    let end = source.line_column(d.span.end.max(d.span.start));
    (start, end)
}

/// A path as the user wrote it, with `/` separators.
pub(crate) fn display_path(path: &Path) -> String {
    path.display().to_string().replace('\\', "/")
}
