//! The URDF edits fixes are made of: attributes set, inertia written, an
//! `<inertial>` block inserted; numbers written as `units::written` writes
//! them. Applying edits is `diagnostic::edit`'s.

use crate::diagnostic::Edit;
use crate::diagnostic::edit::{indent_unit, indentation_at, line_ending};
use crate::units::{written, written_xyz};
use crate::xml::Element;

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
        ("ixx", written(i[(0, 0)])),
        ("ixy", written(i[(0, 1)])),
        ("ixz", written(i[(0, 2)])),
        ("iyy", written(i[(1, 1)])),
        ("iyz", written(i[(1, 2)])),
        ("izz", written(i[(2, 2)])),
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
            written_xyz([com.x, com.y, com.z])
        ),
        format!("{indent}{unit}<mass value=\"{}\"/>", written(mass)),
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
    let xyz = written_xyz([com.x, com.y, com.z]);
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
