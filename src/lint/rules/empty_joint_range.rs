//! `empty-joint-range`: a revolute or prismatic joint whose lower equals its upper limit.

use super::limit_span;
use super::prelude::*;
use crate::units::brief;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::EmptyJointRange,
    summary: "A revolute or prismatic joint has lower = upper: by its limits it cannot move.",
    explanation: r#"A revolute or prismatic joint moves between `lower` and `upper`. When the two
are equal the joint is fixed in all but name: planners, IK and the round trip can only hold
it at that one value, while a simulator or a controller that ignores limits moves it freely.
Exporters write `lower="0" upper="0"` when no range was entered (and urdfdom reads absent
bounds as 0).

If the joint turns without end, make it continuous; if it never moves, make it fixed;
otherwise give its real range."#,
    example: r#"<joint name="elbow" type="revolute">
  <limit lower="0" upper="0" effort="10" velocity="1"/>
</joint>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        let unit = match joint.joint_type {
            urdf_rs::JointType::Revolute => "rad",
            urdf_rs::JointType::Prismatic => "m",
            _ => continue,
        };
        let Some(limit) = ctx.doc.joint(j).child("limit") else {
            continue; // missing-joint-limit speaks for it
        };
        if limit.attr("lower").is_none() || limit.attr("upper").is_none() {
            continue; // missing-joint-limit speaks for it
        }
        let (lower, upper) = (joint.limit.lower, joint.limit.upper);
        if lower == upper && lower.is_finite() {
            let kind = if unit == "rad" {
                "revolute"
            } else {
                "prismatic"
            };
            out.push(
                Diagnostic::new(
                    Rule::EmptyJointRange,
                    limit_span(ctx.doc, j, "upper"),
                    format!(
                        "joint '{}' is {kind} with lower = upper = {} {unit}: it cannot move",
                        joint.name,
                        brief(lower)
                    ),
                )
                .with_help("make it continuous if it turns without end, fixed if it never moves, else give its range"),
            );
        }
    }
}
