//! `missing-joint-limit`: a revolute or prismatic joint without position bounds.

use super::name_span;
use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MissingJointLimit,
    summary: "A revolute or prismatic joint has no <limit>, or its <limit> lacks lower or upper.",
    explanation: r#"Revolute and prismatic joints are bounded by definition; urdfdom requires
`<limit>` and reads a missing `lower`/`upper` as 0, which pins the joint at zero for every
planner, sampler and IK solver. If the joint really turns without end, make it `continuous`."#,
    example: r#"<joint name="elbow" type="revolute">
  ...
  <limit effort="30" velocity="2"/>   <!-- no lower/upper: the range is [0, 0] -->
</joint>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        if !matches!(
            joint.joint_type,
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic
        ) {
            continue;
        }
        let e = ctx.doc.joint(j);
        let Some(limit) = e.child("limit") else {
            out.push(
                Diagnostic::new(Rule::MissingJointLimit, name_span(e), format!("joint '{}' has no <limit>", joint.name))
                    .with_help("add <limit lower=\"..\" upper=\"..\" effort=\"..\" velocity=\"..\"/>, or make the joint continuous"),
            );
            continue;
        };
        let missing: Vec<&str> = ["lower", "upper"]
            .into_iter()
            .filter(|a| limit.attr(a).is_none())
            .collect();
        if !missing.is_empty() {
            out.push(
                Diagnostic::new(
                    Rule::MissingJointLimit,
                    limit.name_range(),
                    format!(
                        "joint '{}': <limit> has no {} (read as 0)",
                        joint.name,
                        missing.join(" or ")
                    ),
                )
                .with_help("give both lower and upper (rad or m), or make the joint continuous"),
            );
        }
    }
}
