//! `non-finite-value`: a number is `nan` or infinite.
//!
//! The check below covers every numeric attribute. The model builder also
//! reports a joint `<origin>` that is not finite
//! ([`crate::model::build::joints::read_joints`]), as an error of the build,
//! so the commands that compute with the model refuse the file.

use super::prelude::*;
use crate::xml::Element;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::NonFiniteValue,
    summary: "A numeric attribute holds nan or inf.",
    explanation: r#"`nan`, `inf` and `-inf` parse as numbers, so most loaders accept them, and
then every pose, torque and distance computed from them is NaN. No URDF quantity is
meaningfully infinite: an unlimited joint is `continuous` (or has no `<limit>` bounds), not
`upper="inf"`."#,
    example: r#"<mass value="nan"/>"#,
    check: Check::Document(check),
    fix: None,
};

/// Numeric attributes of URDF elements, by element name.
const NUMERIC: &[(&str, &[&str])] = &[
    ("origin", &["xyz", "rpy"]),
    ("mass", &["value"]),
    ("inertia", &["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]),
    ("box", &["size"]),
    ("cylinder", &["radius", "length"]),
    ("capsule", &["radius", "length"]),
    ("sphere", &["radius"]),
    ("mesh", &["scale"]),
    ("axis", &["xyz"]),
    ("limit", &["lower", "upper", "effort", "velocity"]),
    ("mimic", &["multiplier", "offset"]),
    ("dynamics", &["damping", "friction"]),
    (
        "safety_controller",
        &[
            "soft_lower_limit",
            "soft_upper_limit",
            "k_position",
            "k_velocity",
        ],
    ),
    ("calibration", &["rising", "falling"]),
    ("color", &["rgba"]),
];

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for e in ctx.doc.root().children() {
        if e.name() == "link" || e.name() == "joint" {
            e.walk(&mut |el: Element<'_>| visit(e, el, out));
        }
    }
}

fn visit(owner: Element<'_>, el: Element<'_>, out: &mut Vec<Diagnostic>) {
    let Some((_, attrs)) = NUMERIC.iter().find(|(name, _)| *name == el.name()) else {
        return;
    };
    for a in el.attributes().filter(|a| attrs.contains(&a.name)) {
        let bad = a
            .value
            .split_whitespace()
            .filter_map(|t| t.parse::<f64>().ok())
            .find(|v| !v.is_finite());
        if let Some(v) = bad {
            out.push(
                Diagnostic::new(
                    Rule::NonFiniteValue,
                    a.value_range.clone(),
                    format!(
                        "{} '{}': <{} {}> holds {v}",
                        owner.name(),
                        owner.attr_value("name").unwrap_or("?"),
                        el.name(),
                        a.name
                    ),
                )
                .with_help("write a finite number; leave out bounds that do not exist"),
            );
        }
    }
}
