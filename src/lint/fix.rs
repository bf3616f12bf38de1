//! Applying fixes: byte-range edits on the original text, sorted and
//! non-overlapping, and the number format fixes write.
//!
//! Everything outside the edited ranges is kept byte for byte: comments,
//! vendor namespaces, attribute order, indentation and line endings.

use std::ops::Range;

use crate::diagnostic::{Diagnostic, Edit};
use crate::xml::Element;

/// The shortest text that parses back to exactly `v`, in plain notation for
/// ordinary magnitudes and exponent notation for very small or large ones
/// (both are Rust's shortest round-trip digits).
pub fn format_number(v: f64) -> String {
    let v = if v == 0.0 { 0.0 } else { v }; // no "-0"
    if v == 0.0 || (1e-4..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Three numbers separated by spaces.
pub fn format_vector(v: [f64; 3]) -> String {
    v.map(format_number).join(" ")
}

fn overlaps(a: &Range<usize>, b: &Range<usize>) -> bool {
    // Two insertions at one point, or an insertion inside a replaced range,
    // have no defined order: treat them as overlapping too.
    a.start < b.end && b.start < a.end || a.start == b.start
}

/// Picks the diagnostics whose fixes can be applied together: in order, a
/// fix is taken when none of its edits overlaps an edit already taken.
/// The rest wait for the next pass, after re-linting.
pub fn compatible<'a>(diagnostics: impl IntoIterator<Item = &'a Diagnostic>) -> Vec<&'a Diagnostic> {
    let mut taken: Vec<Range<usize>> = Vec::new();
    let mut out = Vec::new();
    for d in diagnostics {
        let Some(fix) = &d.fix else { continue };
        let clash = fix
            .edits
            .iter()
            .any(|e| taken.iter().any(|t| overlaps(t, &e.range)))
            || fix.edits.iter().enumerate().any(|(i, a)| {
                fix.edits[i + 1..].iter().any(|b| overlaps(&a.range, &b.range))
            });
        if clash {
            continue;
        }
        taken.extend(fix.edits.iter().map(|e| e.range.clone()));
        out.push(d);
    }
    out
}

/// Applies non-overlapping `edits` to `text`.
pub fn apply(text: &str, edits: &[&Edit]) -> String {
    let mut sorted: Vec<&&Edit> = edits.iter().collect();
    sorted.sort_by_key(|e| (e.range.start, e.range.end));
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for e in sorted {
        out.push_str(&text[at..e.range.start]);
        out.push_str(&e.content);
        at = e.range.end;
    }
    out.push_str(&text[at..]);
    out
}

/// A path to the innermost element containing `offset`, naming elements by
/// their `name` attribute where they have one: `joint[elbow]/limit`.
pub fn element_path(root: &Element, offset: usize) -> String {
    let mut parts = Vec::new();
    let mut e = root;
    loop {
        let Some(child) = e.children.iter().find(|c| c.range.start <= offset && offset < c.range.end) else {
            break;
        };
        parts.push(match child.attr_value("name") {
            Some(n) => format!("{}[{n}]", child.name),
            None => child.name.clone(),
        });
        e = child;
    }
    if parts.is_empty() {
        root.name.clone()
    } else {
        parts.join("/")
    }
}

/// The line's leading whitespace at `offset` in `text`.
pub fn indentation_at(text: &str, offset: usize) -> &str {
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = &text[start..];
    &line[..line.len() - line.trim_start_matches([' ', '\t']).len()]
}

/// The file's indentation step: the smallest positive indentation
/// difference between consecutive lines (two spaces if none).
pub fn indent_unit(text: &str) -> String {
    let mut best: Option<&str> = None;
    let mut previous = 0usize;
    for line in text.lines() {
        let trimmed = line.trim_start_matches([' ', '\t']);
        if trimmed.is_empty() {
            continue;
        }
        let indent = &line[..line.len() - trimmed.len()];
        if indent.len() > previous {
            let step = &indent[previous..];
            if best.is_none_or(|b| step.len() < b.len()) {
                best = Some(step);
            }
        }
        previous = indent.len();
    }
    best.unwrap_or("  ").to_string()
}

/// The line ending the file uses (`\r\n` if its first line ends so).
pub fn line_ending(text: &str) -> &'static str {
    match text.find('\n') {
        Some(i) if i > 0 && text.as_bytes()[i - 1] == b'\r' => "\r\n",
        _ => "\n",
    }
}

/// The range that removes an element together with the whitespace that
/// opens its line and its line ending, when it stands alone on its lines.
pub fn removal_range(text: &str, range: Range<usize>) -> Range<usize> {
    let line_start = text[..range.start].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[line_start..range.start];
    let rest = &text[range.end..];
    let after_len = rest.len() - rest.trim_start_matches([' ', '\t']).len();
    let after = &rest[after_len..];
    let alone_before = before.chars().all(|c| c == ' ' || c == '\t');
    let newline = if after.starts_with("\r\n") {
        2
    } else if after.starts_with('\n') {
        1
    } else {
        0
    };
    if alone_before && newline > 0 {
        line_start..range.end + after_len + newline
    } else {
        range
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_shortest_round_trip() {
        for v in [0.1, 1.0 / 3.0, 2700.0, 1e-9, 3.5e-8, 12345678.9, -0.0, 0.001] {
            let s = format_number(v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
        }
        assert_eq!(format_number(0.1), "0.1");
        assert_eq!(format_number(1e-9), "1e-9");
        assert_eq!(format_number(-0.0), "0");
        assert_eq!(format_number(1.0), "1");
    }

    #[test]
    fn edits_apply_in_order_and_keep_the_rest() {
        let text = "<a x=\"1\" y=\"2\"/>";
        let e1 = Edit::replace(6..7, "10");
        let e2 = Edit::replace(12..13, "20");
        assert_eq!(apply(text, &[&e2, &e1]), "<a x=\"10\" y=\"20\"/>");
    }

    #[test]
    fn removal_takes_the_whole_line_when_alone() {
        let text = "<r>\r\n  <gazebo/>\r\n  <x/>\r\n</r>";
        let start = text.find("<gazebo").unwrap();
        let r = removal_range(text, start..start + 9);
        let e = Edit::delete(r);
        assert_eq!(apply(text, &[&e]), "<r>\r\n  <x/>\r\n</r>");
        assert_eq!(line_ending(text), "\r\n");
        assert_eq!(indent_unit(text), "  ");
    }
}
