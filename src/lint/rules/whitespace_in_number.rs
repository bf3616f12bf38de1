//! `whitespace-in-number`: a number followed by whitespace other than the
//! single spaces between a vector's components.

use super::prelude::*;
use crate::diagnostic::{Edit, Safety};
use crate::xml::Element;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::WhitespaceInNumber,
    summary: "A number is followed by whitespace urdfdom does not skip (a trailing space, a tab or a newline).",
    explanation: r#"urdfdom reads a single number (`effort`, `mass value`, `radius`, ...) with C++'s stream
extraction and refuses it unless the number ends the attribute: `effort="10 "` is not a
number to urdfdom. It splits vectors (`xyz`, `rpy`, `size`, `rgba`, ...) on spaces only, so a
tab or a newline between components (`xyz="0\t0 1"`), or after the last one, makes a
component it cannot read. Leading whitespace is skipped.

What urdfdom then does depends on where the number is: in a `<joint>` it refuses the
whole file; in a link's `<inertial>`, `<visual>` or `<collision>` it drops that part and
the rest of the link (urdf-tool reads the number as written); in a `<color>` it reads
no colour. urdf-rs, urdf_parser_py and urdf-tool read all of these as numbers, which is
why such files look fine until robot_state_publisher loads them. The fix writes the
components separated by single spaces."#,
    example: r#"<limit lower="-1" upper="1" effort="10 " velocity="1"/>"#,
    check: Check::Document(check),
    fix: Some((
        Safety::Safe,
        "writes the numbers separated by single spaces",
    )),
};

/// The numeric attributes urdfdom reads, by element: single numbers, and
/// vectors split on spaces.
const NUMBERS: &[(&str, &[&str], &[&str])] = &[
    ("origin", &[], &["xyz", "rpy", "quat_xyzw"]),
    ("mass", &["value"], &[]),
    ("inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"], &[]),
    ("axis", &[], &["xyz"]),
    (
        "limit",
        &[
            "lower",
            "upper",
            "effort",
            "velocity",
            "acceleration",
            "deceleration",
            "jerk",
        ],
        &[],
    ),
    ("dynamics", &["damping", "friction"], &[]),
    ("mimic", &["multiplier", "offset"], &[]),
    (
        "safety_controller",
        &[
            "soft_lower_limit",
            "soft_upper_limit",
            "k_position",
            "k_velocity",
        ],
        &[],
    ),
    ("calibration", &["rising", "falling"], &[]),
    ("box", &[], &["size"]),
    ("cylinder", &["radius", "length"], &[]),
    ("capsule", &["radius", "length"], &[]),
    ("sphere", &["radius"], &[]),
    ("mesh", &[], &["scale"]),
    ("color", &[], &["rgba"]),
];

/// Whether urdfdom fails on `raw` where a whitespace-separated reading
/// finds numbers: a single number must end the value; a vector's
/// components are split on spaces only, each of which must end its piece.
fn urdfdom_misreads(raw: &str, vector: bool) -> bool {
    let parts: Vec<&str> = raw.split_whitespace().collect();
    if parts.is_empty() || parts.iter().any(|p| p.parse::<f64>().is_err()) {
        // Not numbers at all: `malformed-value`'s business.
        return false;
    }
    let ends_number = |piece: &str| {
        let body = piece.trim_start();
        !body.contains(char::is_whitespace)
    };
    if vector {
        !raw.split(' ').filter(|p| !p.is_empty()).all(ends_number)
    } else {
        parts.len() == 1 && !ends_number(raw)
    }
}

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    let text = ctx.doc.source.text();
    for top in ctx.doc.root().children() {
        let consequence = match top.name() {
            "joint" => "urdfdom refuses the joint, and so the file",
            "link" => "urdfdom drops the part of the link it is in, and the rest of the link",
            "material" => "urdfdom reads no colour",
            _ => continue,
        };
        top.walk(&mut |e: Element<'_>| {
            let Some((_, singles, vectors)) = NUMBERS.iter().find(|(n, _, _)| *n == e.name())
            else {
                return;
            };
            let attrs = singles
                .iter()
                .map(|a| (a, false))
                .chain(vectors.iter().map(|a| (a, true)));
            for (attr, vector) in attrs {
                let Some(a) = e.attr(attr) else {
                    continue;
                };
                let raw = &text[a.value_range.clone()];
                // An entity (`&#9;`) is decoded before urdfdom reads the value.
                let read = if raw.contains('&') { a.value } else { raw };
                if !urdfdom_misreads(read, vector) {
                    continue;
                }
                let fixed = read.split_whitespace().collect::<Vec<_>>().join(" ");
                out.push(
                    Diagnostic::new(
                        Rule::WhitespaceInNumber,
                        a.value_range.clone(),
                        format!(
                            "<{} {attr}={:?}>: whitespace other than single spaces between numbers; {consequence}",
                            e.name(),
                            read
                        ),
                    )
                    .with_help(format!("write {attr}=\"{fixed}\""))
                    .with_fix(
                        Safety::Safe,
                        format!("write {attr}=\"{fixed}\""),
                        vec![Edit::replace(a.value_range.clone(), fixed.clone())],
                    ),
                );
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::urdfdom_misreads;

    #[test]
    fn urdfdom_skips_leading_whitespace_and_splits_vectors_on_spaces_only() {
        for (raw, vector) in [
            ("10", false),
            (" 10", false),
            ("\t10", false),
            ("0 0  1", true),
            ("\t0 0 1", true),
            (" 0 0 1 ", true),
            ("abc ", false),
        ] {
            assert!(!urdfdom_misreads(raw, vector), "{raw:?}");
        }
        for (raw, vector) in [
            ("10 ", false),
            ("10\n", false),
            ("0\t0 1", true),
            ("0 0 1\n", true),
            ("0 0\n1", true),
        ] {
            assert!(urdfdom_misreads(raw, vector), "{raw:?}");
        }
    }
}
