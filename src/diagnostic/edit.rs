//! Text edits on the original bytes: which fixes can be applied together,
//! applying them, and the ranges and indentation they need.
//!
//! Everything outside the edited ranges is kept byte for byte: comments,
//! vendor namespaces, attribute order, indentation and line endings.

use std::ops::Range;

use super::{Diagnostic, Edit};
use crate::xml::Element;

fn overlaps(a: &Range<usize>, b: &Range<usize>) -> bool {
    // Two insertions at one point, or an insertion inside a replaced range,
    // have no defined order: treat them as overlapping too.
    a.start < b.end && b.start < a.end || a.start == b.start
}

/// Picks the diagnostics whose fixes can be applied together: in order, a
/// fix is taken when none of its edits overlaps an edit already taken.
/// The rest wait for the next pass, after re-linting.
pub fn compatible<'a>(
    diagnostics: impl IntoIterator<Item = &'a Diagnostic>,
) -> Vec<&'a Diagnostic> {
    // Taken ranges by start: a new range can only meet its neighbours.
    let mut taken: std::collections::BTreeMap<usize, usize> = std::collections::BTreeMap::new();
    let clashes = |taken: &std::collections::BTreeMap<usize, usize>, r: &Range<usize>| {
        let before = taken.range(..=r.start).next_back().map(|(&s, &e)| s..e);
        let after = taken.range(r.start..).next().map(|(&s, &e)| s..e);
        before.is_some_and(|b| overlaps(&b, r)) || after.is_some_and(|a| overlaps(&a, r))
    };
    let mut out = Vec::new();
    for d in diagnostics {
        let Some(fix) = &d.fix else { continue };
        let mut own: Vec<&Range<usize>> = fix.edits.iter().map(|e| &e.range).collect();
        own.sort_by_key(|r| (r.start, r.end));
        let self_clash = own.windows(2).any(|w| overlaps(w[0], w[1]));
        if self_clash || own.iter().any(|r| clashes(&taken, r)) {
            continue;
        }
        for r in own {
            taken.insert(r.start, r.end);
        }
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
pub fn element_path(root: Element<'_>, offset: usize) -> String {
    let mut parts = Vec::new();
    let mut e = root;
    while let Some(child) = e
        .children()
        .find(|c| c.range().start <= offset && offset < c.range().end)
    {
        parts.push(match child.attr_value("name") {
            Some(n) => format!("{}[{n}]", child.name()),
            None => child.name().to_string(),
        });
        e = child;
    }
    if parts.is_empty() {
        root.name().to_string()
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
