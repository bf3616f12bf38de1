//! `non-positive-velocity`: a velocity limit of zero or below.

use super::prelude::*;
use super::{limit_span, moving_joints_with_limit};
use crate::units::brief;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::NonPositiveVelocity,
    summary: "A moving joint's velocity limit is zero or negative.",
    explanation: r#"`velocity` is the joint's speed limit (rad/s or m/s). Zero forbids all motion,
so trajectory generators produce nothing or divide by zero; a negative value is meaningless.
Some simulation-only models write 0 to mean "unlimited", which most planners misread."#,
    example: r#"<limit lower="-3" upper="3" effort="10" velocity="0"/>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in moving_joints_with_limit(ctx.doc, "velocity") {
        let v = joint.limit.velocity;
        if v <= 0.0 {
            let unit = if joint.joint_type == urdf_rs::JointType::Prismatic {
                "m/s"
            } else {
                "rad/s"
            };
            out.push(
                Diagnostic::new(
                    Rule::NonPositiveVelocity,
                    limit_span(ctx.doc, j, "velocity"),
                    format!(
                        "joint '{}': velocity limit {} {unit} is not positive",
                        joint.name,
                        brief(v)
                    ),
                )
                .with_help("give the joint's rated speed from its datasheet"),
            );
        }
    }
}
