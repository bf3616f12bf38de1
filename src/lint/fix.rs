//! Applying fixes: byte-range edits on the original text, sorted and
//! non-overlapping, and the number format fixes write.
//!
//! Everything outside the edited ranges is kept byte for byte: comments,
//! vendor namespaces, attribute order, indentation and line endings.

use std::ops::Range;

use crate::diagnostic::{Diagnostic, Edit};
use crate::xml::Element;

/// Significant digits kept in computed numbers: far below any physical
/// uncertainty of a URDF value, and enough to drop the rounding noise of the
/// computation (0.0014999999999999998 is written 0.0015).
const SIGNIFICANT_DIGITS: usize = 12;

/// A computed number as fixes write it: rounded to 12 significant digits,
/// then the shortest text that parses back to that value (Rust's shortest
/// round-trip digits), plain for ordinary magnitudes and with an exponent
/// for very small or large ones.
pub fn format_number(v: f64) -> String {
    let rounded: f64 = format!("{v:.prec$e}", prec = SIGNIFICANT_DIGITS - 1)
        .parse()
        .unwrap_or(v);
    let v = if rounded == 0.0 { 0.0 } else { rounded }; // no "-0"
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

/// Sets attribute `name` of element `e` to `value`: replaces the value if
/// the attribute exists, else adds it after the last attribute.
pub fn set_attr(e: Element<'_>, name: &str, value: &str) -> Edit {
    match e.attr(name) {
        Some(a) => Edit::replace(a.value_range.clone(), value),
        None => {
            let at = e
                .attributes()
                .last()
                .map_or(e.name_range().end, |a| a.range.end);
            Edit::insert(at, format!(" {name}=\"{value}\""))
        }
    }
}

/// Byte offset just past the `>` that closes `e`'s start tag, and whether
/// the element is self-closing (`/>`).
pub fn start_tag_end(text: &str, e: Element<'_>) -> (usize, bool) {
    let mut quote = None;
    for (i, c) in text[e.range()].char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '>') => {
                let end = e.range().start + i + 1;
                return (end, text[..end - 1].ends_with('/'));
            }
            _ => {}
        }
    }
    (e.range().end, true)
}

/// The six `<inertia>` attribute values of a symmetric tensor.
pub fn inertia_values(i: &nalgebra::Matrix3<f64>) -> [(&'static str, String); 6] {
    // Products of inertia below 1e-12 of the largest moment are rounding
    // noise of the rotations that produced them (cos(pi/2) != 0).
    let largest = i.diagonal().abs().max();
    let i = i.map(|v| if v.abs() <= 1e-12 * largest { 0.0 } else { v });
    [
        ("ixx", format_number(i[(0, 0)])),
        ("ixy", format_number(i[(0, 1)])),
        ("ixz", format_number(i[(0, 2)])),
        ("iyy", format_number(i[(1, 1)])),
        ("iyz", format_number(i[(1, 2)])),
        ("izz", format_number(i[(2, 2)])),
    ]
}

/// Edits that set an `<inertia>` element's six values.
pub fn inertia_edits(e: Element<'_>, i: &nalgebra::Matrix3<f64>) -> Vec<Edit> {
    inertia_values(i)
        .iter()
        .map(|(name, value)| set_attr(e, name, value))
        .collect()
}

/// A complete `<inertial>` element, its lines indented by `indent` (the
/// element) and `unit` (its children), joined by `newline`, without a
/// leading or trailing line break.
pub fn inertial_block(
    com: &nalgebra::Vector3<f64>,
    mass: f64,
    inertia: &nalgebra::Matrix3<f64>,
    indent: &str,
    unit: &str,
    newline: &str,
) -> String {
    let attrs: Vec<String> = inertia_values(inertia)
        .iter()
        .map(|(n, v)| format!("{n}=\"{v}\""))
        .collect();
    [
        format!("{indent}<inertial>"),
        format!(
            "{indent}{unit}<origin xyz=\"{}\" rpy=\"0 0 0\"/>",
            format_vector([com.x, com.y, com.z])
        ),
        format!("{indent}{unit}<mass value=\"{}\"/>", format_number(mass)),
        format!("{indent}{unit}<inertia {}/>", attrs.join(" ")),
        format!("{indent}</inertial>"),
    ]
    .join(newline)
}

/// The nearest valid inertia tensor with the same principal axes: negative
/// principal moments clamped to zero, then, if the largest exceeds the sum
/// of the other two, the moments projected onto the triangle-inequality
/// boundary (the Euclidean projection onto I1 + I2 = I3).
pub fn nearest_valid_inertia(i: &nalgebra::Matrix3<f64>) -> nalgebra::Matrix3<f64> {
    let eigen = nalgebra::SymmetricEigen::new(*i);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let mut m = order.map(|k| eigen.eigenvalues[k].max(0.0));
    let excess = m[2] - m[0] - m[1];
    if excess > 0.0 {
        m[0] += excess / 3.0;
        m[1] += excess / 3.0;
        m[2] -= excess / 3.0;
    }
    let mut out = nalgebra::Matrix3::zeros();
    for (slot, &k) in order.iter().enumerate() {
        let v = eigen.eigenvectors.column(k);
        out += v * v.transpose() * m[slot];
    }
    (out + out.transpose()) * 0.5
}

/// Edits that give the `<inertial>` element `inertial` the centre of mass
/// `com` (origin xyz, rpy zeroed: the tensor is written in link axes) and
/// the tensor `inertia`, keeping its mass.
pub fn inertial_edits(
    text: &str,
    inertial: Element<'_>,
    com: &nalgebra::Vector3<f64>,
    inertia: &nalgebra::Matrix3<f64>,
) -> Vec<Edit> {
    let xyz = format_vector([com.x, com.y, com.z]);
    let mut edits = Vec::new();
    match inertial.child("origin") {
        Some(o) => {
            edits.push(set_attr(o, "xyz", &xyz));
            edits.push(set_attr(o, "rpy", "0 0 0"));
        }
        None => {
            let (at, _) = start_tag_end(text, inertial);
            let indent = inertial.children().next().map_or_else(
                || {
                    format!(
                        "{}{}",
                        indentation_at(text, inertial.range().start),
                        indent_unit(text)
                    )
                },
                |c| indentation_at(text, c.range().start).to_string(),
            );
            edits.push(Edit::insert(
                at,
                format!(
                    "{}{indent}<origin xyz=\"{xyz}\" rpy=\"0 0 0\"/>",
                    line_ending(text)
                ),
            ));
        }
    }
    if let Some(i) = inertial.child("inertia") {
        edits.extend(inertia_edits(i, inertia));
    }
    edits
}

/// An edit that adds a new `<inertial>` as the first child of `link`.
pub fn insert_inertial(
    text: &str,
    link: Element<'_>,
    com: &nalgebra::Vector3<f64>,
    mass: f64,
    inertia: &nalgebra::Matrix3<f64>,
) -> Edit {
    let newline = line_ending(text);
    let unit = indent_unit(text);
    let indent = indentation_at(text, link.range().start);
    let child = format!("{indent}{unit}");
    let block = inertial_block(com, mass, inertia, &child, &unit, newline);
    let (end, self_closing) = start_tag_end(text, link);
    if self_closing {
        // `<link name="x"/>` becomes `<link name="x">` block `</link>`.
        Edit::replace(
            end - 2..end,
            format!(">{newline}{block}{newline}{indent}</{}>", link.name()),
        )
    } else {
        Edit::insert(end, format!("{newline}{block}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_within_rounding() {
        for v in [
            0.1,
            1.0 / 3.0,
            2700.0,
            1e-9,
            3.5e-8,
            12345678.9,
            -0.0,
            0.001,
            0.0014999999999999998,
        ] {
            let s = format_number(v);
            let back: f64 = s.parse().unwrap();
            assert!((back - v).abs() <= 1e-12 * v.abs(), "{v} -> {s}");
            assert!(s.len() <= 18, "{s}");
        }
        assert_eq!(format_number(0.0014999999999999998), "0.0015");
        assert_eq!(format_number(1.3500000000000003), "1.35");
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
