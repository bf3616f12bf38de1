//! `floating-or-planar-joint`: a joint type the model cannot move.
//!
//! `validate` reports it from the check below. The model builder also
//! records it as a note on the model
//! ([`crate::model::build::joints::read_joints`]), which the commands that
//! compute with the model print.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::FloatingOrPlanarJoint,
    summary: "A floating or planar joint, which urdf-tool (like KDL and MoveIt's chains) treats as fixed.",
    explanation: r#"`floating` (6 DOF) and `planar` (3 DOF) joints have no single axis and no limits
in URDF; urdfdom reads them, but most kinematics libraries either refuse them or silently
freeze them. urdf-tool treats them as fixed and says so. If the motion matters (a mobile base
in a workspace study), model it with prismatic and revolute joints that have limits."#,
    example: r#"<joint name="world_to_base" type="floating">
  <parent link="world"/><child link="base_link"/>
</joint>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for j in 0..ctx.doc.joint_count() {
        let e = ctx.doc.joint(j);
        let Some(t) = e.attr("type") else { continue };
        if t.value == "floating" || t.value == "planar" {
            out.push(
                Diagnostic::new(
                    Rule::FloatingOrPlanarJoint,
                    t.value_range.clone(),
                    format!(
                        "joint '{}' is {}; it is treated as fixed",
                        ctx.doc.robot.joints[j].name, t.value
                    ),
                )
                .with_help(
                    "model the motion with prismatic and revolute joints with limits if it matters",
                ),
            );
        }
    }
}
