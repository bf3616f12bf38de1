//! `zero-configuration-outside-limits`: the all-zero pose violates a limit.

use super::prelude::*;
use super::{limit_attr, limit_span};
use crate::units::brief;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::ZeroConfigurationOutsideLimits,
    summary: "A joint's range excludes 0, so the all-zero configuration is outside the limits.",
    explanation: r#"Many tools start from q = 0: RViz's joint state publisher, simulators at
spawn, IK seeds, collision-matrix sampling. When a range excludes zero (Franka's joint 4:
[-3.07, -0.07] rad) the robot starts in an invalid state, and controllers may fault at once.
Often it is intended; then this warning documents it. Otherwise check the zero reference."#,
    example: r#"<limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        if !matches!(
            joint.joint_type,
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
        ) || limit_attr(ctx.doc, j, "lower").is_none()
            || limit_attr(ctx.doc, j, "upper").is_none()
        {
            continue;
        }
        let (lower, upper) = (joint.limit.lower, joint.limit.upper);
        if lower <= upper && !(lower..=upper).contains(&0.0) {
            out.push(
                Diagnostic::new(
                    Rule::ZeroConfigurationOutsideLimits,
                    limit_span(ctx.doc, j, if lower > 0.0 { "lower" } else { "upper" }),
                    format!("joint '{}': 0 is outside its range [{}, {}]", joint.name, brief(lower), brief(upper)),
                )
                .with_help("start tools from a configuration inside the limits, or check the joint's zero reference"),
            );
        }
    }
}
