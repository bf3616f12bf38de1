//! Human-readable diagnostics, as rustc and ruff print them.

use std::fmt::Write;

use crate::diagnostic::{Diagnostic, Severity};
use crate::lint::count;
use crate::render::{display_path, placed, span_positions};
use crate::source::Source;
use crate::validate::FileReport;

/// ANSI styling, or none.
#[derive(Debug, Clone, Copy)]
pub struct Style {
    /// Whether to colour the output with ANSI escapes.
    pub color: bool,
    /// Whether to print measured times (IK solves), which differ from run
    /// to run; without, the output depends only on the inputs.
    pub timings: bool,
}

impl Style {
    fn paint(&self, code: &str, text: &str) -> String {
        if self.color {
            format!("\x1b[{code}m{text}\x1b[0m")
        } else {
            text.to_string()
        }
    }

    fn severity(&self, s: Severity) -> String {
        let code = match s {
            Severity::Error => "1;31",
            Severity::Warning => "1;33",
            Severity::Info => "1;36",
        };
        self.paint(code, s.as_str())
    }
}

/// One diagnostic as a block: header, location, source line with carets, help.
pub fn render_diagnostic(out: &mut String, d: &Diagnostic, source: &Source, style: Style) {
    let (start, end) = span_positions(d, source);
    let _ = writeln!(
        out,
        "{}{}: {}",
        style.severity(d.severity),
        style.paint("1", &format!("[{}/{}]", d.rule.code(), d.rule.name())),
        style.paint("1", &d.message)
    );
    let gutter = start.line.to_string().len();
    let pad = " ".repeat(gutter);
    let _ = writeln!(
        out,
        "{pad}{} {}:{start}",
        style.paint("1;34", "-->"),
        display_path(source.path())
    );
    let line = source.line_text(start.line);
    // Tabs are shown as four spaces; carets follow.
    let shown: String = line.replace('\t', "    ");
    let width = |s: &str| {
        s.chars()
            .map(|c| if c == '\t' { 4 } else { 1 })
            .sum::<usize>()
    };
    let before: String = line.chars().take(start.column.saturating_sub(1)).collect();
    let caret_len = if d.span.is_empty() {
        1
    } else if end.line == start.line && end.column > start.column {
        let inside: String = line
            .chars()
            .skip(start.column - 1)
            .take(end.column - start.column)
            .collect();
        width(&inside).max(1)
    } else {
        (width(
            &line
                .chars()
                .skip(start.column.saturating_sub(1))
                .collect::<String>(),
        ))
        .max(1)
    };
    let bar = style.paint("1;34", "|");
    let _ = writeln!(out, "{pad} {bar}");
    let _ = writeln!(
        out,
        "{} {bar} {}",
        style.paint("1;34", &start.line.to_string()),
        shown.trim_end()
    );
    let _ = writeln!(
        out,
        "{pad} {bar} {}{}",
        " ".repeat(width(&before)),
        style.paint(
            if d.severity == Severity::Error {
                "1;31"
            } else {
                "1;33"
            },
            &"^".repeat(caret_len)
        )
    );
    for n in &d.notes {
        let _ = writeln!(
            out,
            "{pad} {} {}: {}",
            style.paint("1;34", "="),
            style.paint("1", "note"),
            n.render()
        );
    }
    if let Some(help) = &d.help {
        let _ = writeln!(
            out,
            "{pad} {} {}: {help}",
            style.paint("1;34", "="),
            style.paint("1", "help")
        );
    }
    out.push('\n');
}

fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
}

/// Every report, then one summary line.
pub fn render(reports: &[FileReport], style: Style) -> String {
    let mut out = String::new();
    let (mut errors, mut warnings, mut infos) = (0, 0, 0);
    let mut libraries = 0;
    for r in reports {
        if r.library.is_some() {
            libraries += 1;
            continue;
        }
        if let Some(e) = &r.error {
            let path = display_path(&r.path);
            // I/O errors already name the file.
            let place = if e.starts_with(&path) {
                String::new()
            } else {
                format!("{path}: ")
            };
            let _ = writeln!(out, "{}: {place}{e}\n", style.severity(Severity::Error));
        }
        for (source, d) in placed(r) {
            render_diagnostic(&mut out, d, source, style);
        }
        let (e, w, i) = count(&r.diagnostics);
        errors += e + usize::from(r.error.is_some());
        warnings += w;
        infos += i;
        for rt in &r.round_trips {
            let _ = write!(
                out,
                "{}: round trip {} -> {}: {}/{} passed; position error max {:.2e} m (median {:.2e}), rotation error max {:.2e} rad (median {:.2e})",
                display_path(&r.path),
                rt.base,
                rt.tip,
                rt.passed,
                rt.samples,
                rt.max_position_error_m,
                rt.median_position_error_m,
                rt.max_rotation_error_rad,
                rt.median_rotation_error_rad,
            );
            if rt.retried > 0 {
                let _ = write!(out, "; {} passed on a retry", rt.retried);
            }
            if style.timings {
                let _ = write!(
                    out,
                    "; IK time median {:.0} us, max {:.0} us",
                    rt.median_ik_time_us, rt.max_ik_time_us
                );
            }
            out.push('\n');
        }
    }
    let _ = writeln!(
        out,
        "{}: {}, {}, {} in {}",
        style.paint("1", "summary"),
        plural(errors, "error"),
        plural(warnings, "warning"),
        plural(infos, "info"),
        plural(reports.len() - libraries, "file")
    );
    if libraries > 0 {
        out.pop();
        let noun = if libraries == 1 {
            "library"
        } else {
            "libraries"
        };
        let _ = writeln!(
            out,
            " ({libraries} macro {noun} skipped: not a robot, --verbose lists them)"
        );
    }
    out
}
