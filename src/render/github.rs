//! `--format github`: workflow commands that annotate the pull request.

use std::fmt::Write;

use crate::diagnostic::Severity;
use crate::render::{display_path, placed, span_positions};
use crate::validate::FileReport;

/// Escapes a message (data) of a workflow command.
fn escape_data(s: &str) -> String {
    s.replace('%', "%25")
        .replace('\r', "%0D")
        .replace('\n', "%0A")
}

/// Escapes a property value of a workflow command.
fn escape_property(s: &str) -> String {
    escape_data(s).replace(':', "%3A").replace(',', "%2C")
}

/// The reports as workflow commands (`::error`, `::warning`, `::notice`), one
/// line each, with a file that could not be checked as an `::error`.
pub fn render(reports: &[FileReport]) -> String {
    let mut out = String::new();
    for r in reports {
        let file = escape_property(&display_path(&r.path));
        if let Some(e) = &r.error {
            let _ = writeln!(
                out,
                "::error file={file},title=urdf-tool::{}",
                escape_data(e)
            );
        }
        for (source, d) in placed(r) {
            let (start, end) = span_positions(d, source);
            let file = escape_property(&display_path(source.path()));
            let command = match d.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
                Severity::Info => "notice",
            };
            let mut message = d.message.clone();
            // An annotation has one place: the chain of macro calls goes
            // into its text.
            for n in &d.notes {
                message.push_str("\nnote: ");
                message.push_str(&n.render());
            }
            if let Some(help) = &d.help {
                message.push_str("\nhelp: ");
                message.push_str(help);
            }
            let _ = writeln!(
                out,
                "::{command} file={file},line={},col={},endLine={},endColumn={},title={}::{}",
                start.line,
                start.column,
                end.line,
                end.column,
                escape_property(&format!("{} {}", d.rule.code(), d.rule.name())),
                escape_data(&message)
            );
        }
    }
    out
}
