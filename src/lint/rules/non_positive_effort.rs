//! `non-positive-effort`: an effort limit of zero or below.

use super::prelude::*;
use super::{limit_attr, limit_span, num};

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::NonPositiveEffort,
    summary: "A moving joint's effort limit is zero or negative.",
    explanation: r#"`effort` is the largest torque (N·m) or force (N) the actuator gives. Zero
means the joint cannot hold itself against gravity; a negative value is meaningless (the AR4
driver ships `effort="-1"` as "unknown", which Pinocchio refuses). Torque margins, time-optimal
planning and controllers all divide by it."#,
    example: r#"<limit lower="-3" upper="3" effort="-1" velocity="1"/>"#,
    check: Check::Document(check),
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        if !matches!(
            joint.joint_type,
            urdf_rs::JointType::Revolute
                | urdf_rs::JointType::Continuous
                | urdf_rs::JointType::Prismatic
        ) || limit_attr(ctx.doc, j, "effort").is_none()
        {
            continue;
        }
        let effort = joint.limit.effort;
        if effort <= 0.0 {
            let unit = if joint.joint_type == urdf_rs::JointType::Prismatic {
                "N"
            } else {
                "N·m"
            };
            out.push(
                Diagnostic::new(
                    Rule::NonPositiveEffort,
                    limit_span(ctx.doc, j, "effort"),
                    format!(
                        "joint '{}': effort limit {} {unit} is not positive",
                        joint.name,
                        num(effort)
                    ),
                )
                .with_help("give the actuator's rated torque or force from its datasheet"),
            );
        }
    }
}
