//! Output formats for `validate`'s reports: human text, JSON, SARIF 2.1.0
//! and GitHub workflow annotations. Each takes the same reports; none
//! computes anything.

pub mod concise;
pub mod github;
pub mod json;
pub mod sarif;
pub mod text;

use std::path::Path;

use crate::diagnostic::Diagnostic;
use crate::source::{LineColumn, Source};

/// Each diagnostic of a report with the file its span points into (the
/// report's own text, or a .xacro source for a finding on a xacro input);
/// diagnostics of a file that could not be read at all are skipped.
pub(crate) fn placed(
    r: &crate::validate::FileReport,
) -> impl Iterator<Item = (&Source, &Diagnostic)> {
    r.diagnostics
        .iter()
        .filter_map(move |d| d.file.as_deref().or(r.source.as_ref()).map(|s| (s, d)))
}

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
