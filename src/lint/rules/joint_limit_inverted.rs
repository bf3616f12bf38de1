//! `joint-limit-inverted`: lower above upper.

use super::prelude::*;
use super::{limit_attr, limit_span};
use crate::diagnostic::{Edit, Safety};
use crate::units::brief;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::JointLimitInverted,
    summary: "A joint's lower limit is above its upper limit.",
    explanation: r#"With lower > upper no value satisfies the limits: samplers, planners and IK
solvers either fail or clamp to an arbitrary end, and openrr/k panics. It is almost always the
two values written in the wrong order."#,
    example: r#"<limit lower="1.57" upper="-1.57" effort="10" velocity="1"/>"#,
    check: Check::Document(check),
    fix: Some((Safety::Safe, "swaps lower and upper")),
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        if joint.joint_type == urdf_rs::JointType::Fixed {
            continue;
        }
        let (Some(lo), Some(hi)) = (
            limit_attr(ctx.doc, j, "lower"),
            limit_attr(ctx.doc, j, "upper"),
        ) else {
            continue;
        };
        let (lower, upper) = (joint.limit.lower, joint.limit.upper);
        if lower > upper {
            let text = |a: &crate::xml::Attribute<'_>| {
                ctx.doc.source.slice(a.value_range.clone()).to_string()
            };
            out.push(
                Diagnostic::new(
                    Rule::JointLimitInverted,
                    limit_span(ctx.doc, j, "lower"),
                    format!(
                        "joint '{}': lower {} is above upper {}",
                        joint.name,
                        brief(lower),
                        brief(upper)
                    ),
                )
                .with_help("swap lower and upper")
                .with_fix(
                    Safety::Safe,
                    "swap lower and upper",
                    vec![
                        Edit::replace(lo.value_range.clone(), text(&hi)),
                        Edit::replace(hi.value_range.clone(), text(&lo)),
                    ],
                ),
            );
        }
    }
}
