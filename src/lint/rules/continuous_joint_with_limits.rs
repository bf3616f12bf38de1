//! `continuous-joint-with-limits`: position bounds on a joint that has none.

use super::limit_span;
use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::ContinuousJointWithLimits,
    summary: "A continuous joint has lower/upper limits, which URDF ignores for continuous joints.",
    explanation: r#"A continuous joint turns without end; urdfdom ignores `lower` and `upper` on
it, and so do urdf-tool and Pinocchio. If the range matters (a cable wrap), make the joint
revolute; otherwise drop the bounds and keep `effort` and `velocity` (Kinova's Jaco writes
them on continuous joints)."#,
    example: r#"<joint name="wrist" type="continuous">
  <limit lower="-6.28" upper="6.28" effort="10" velocity="1"/>
</joint>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        if joint.joint_type != urdf_rs::JointType::Continuous {
            continue;
        }
        let Some(limit) = ctx.doc.joint(j).child("limit") else {
            continue;
        };
        let present: Vec<&str> = ["lower", "upper"]
            .into_iter()
            .filter(|a| limit.attr(a).is_some())
            .collect();
        if !present.is_empty() {
            out.push(
                Diagnostic::new(
                    Rule::ContinuousJointWithLimits,
                    limit_span(ctx.doc, j, present[0]),
                    format!(
                        "joint '{}' is continuous but has {}; they are ignored",
                        joint.name,
                        present.join(" and ")
                    ),
                )
                .with_help("make the joint revolute if the range matters, else remove lower/upper"),
            );
        }
    }
}
