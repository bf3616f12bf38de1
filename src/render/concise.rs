//! `--format concise`: one line per finding, `file:line:col: CODE message`,
//! for editors' error lists and `grep`.

use std::fmt::Write;

use crate::render::{display_path, placed};
use crate::validate::FileReport;

/// Every finding on its own line; a file that could not be checked is one
/// `file: error: message` line. No summary: an empty output is a clean run.
pub fn render(reports: &[FileReport]) -> String {
    let mut out = String::new();
    for r in reports {
        if let Some(e) = &r.error {
            let path = display_path(&r.path);
            // I/O errors already name the file.
            let message = e
                .strip_prefix(&path)
                .and_then(|m| m.strip_prefix(": "))
                .unwrap_or(e);
            let _ = writeln!(out, "{path}: error: {message}");
        }
        for (source, d) in placed(r) {
            let at = source.line_column(d.span.start);
            let _ = writeln!(
                out,
                "{}:{}:{}: {} {}",
                display_path(source.path()),
                at.line,
                at.column,
                d.rule.code(),
                d.message
            );
        }
    }
    out
}
