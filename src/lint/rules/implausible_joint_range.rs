//! `implausible-joint-range`: joint limits far beyond any mechanism's travel.

use super::limit_span;
use super::prelude::*;
use crate::units::brief;

/// Limits beyond this many rad (about 1 600 turns) or m are stand-ins for
/// "unlimited", not a range.
pub(crate) const IMPLAUSIBLE: f64 = 1e4;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::ImplausibleJointRange,
    summary: "A revolute or prismatic limit beyond ±1e4 rad or m: a stand-in for \"unlimited\", not a range.",
    explanation: r#"Limits such as `lower="-1e16" upper="1e16"` (drone rotors, wheels) are written
to mean "unlimited". As numbers they break what reads them: near 1e16 neighbouring doubles
are 2 rad apart, so sampled, interpolated or integrated joint values lose all precision, and
a velocity or position limit check against them never triggers.

urdf-tool samples a revolute range wider than one turn as one turn, so its own round trip
and workspace are not affected; other tools are. A joint that turns without end is a
continuous joint; a prismatic joint has a real travel."#,
    example: r#"<joint name="rotor_0_joint" type="revolute">
  <limit lower="-1e16" upper="1e16" effort="10" velocity="100"/>
</joint>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        let (unit, help) = match joint.joint_type {
            urdf_rs::JointType::Revolute => (
                "rad",
                "make the joint continuous if it turns without end, else give its real range",
            ),
            urdf_rs::JointType::Prismatic => ("m", "give the joint's real travel"),
            _ => continue,
        };
        let (lower, upper) = (joint.limit.lower, joint.limit.upper);
        let attr = if upper.abs() >= IMPLAUSIBLE {
            "upper"
        } else if lower.abs() >= IMPLAUSIBLE {
            "lower"
        } else {
            continue;
        };
        if !(lower.is_finite() && upper.is_finite()) {
            continue; // non-finite-value speaks for it
        }
        if ctx
            .doc
            .joint(j)
            .child("limit")
            .and_then(|l| l.attr(attr))
            .is_none()
        {
            continue;
        }
        out.push(
            Diagnostic::new(
                Rule::ImplausibleJointRange,
                limit_span(ctx.doc, j, attr),
                format!(
                    "joint '{}' has limits {} .. {} {unit}, beyond ±{} {unit}: not a physical range",
                    joint.name,
                    brief(lower),
                    brief(upper),
                    brief(IMPLAUSIBLE),
                ),
            )
            .with_help(help),
        );
    }
}
