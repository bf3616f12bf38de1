//! `mimic-unknown-joint`: A `<mimic>` names a joint that does not exist or does not move.
//!
//! Checked by the model builder, not here (`model` sits below `lint`):
//! [`crate::model::build::mimic::resolve_coordinates`], once the tree says
//! which joints move. This file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MimicUnknownJoint,
    summary: "A `<mimic>` names a joint that does not exist or does not move.",
    explanation: r#"`<mimic joint="leader">` makes this joint follow `multiplier * leader + offset`. The leader
must be a revolute, continuous or prismatic joint of the same robot, connected to the root.

`validate` reports every such tag and checks the rest of the file with the `<mimic>`
ignored (the joint independent, as Pinocchio reads it by default); the commands that compute
with the model (`fk`, `ik`, `dynamics`, ...) refuse the file until it is fixed."#,
    example: r#"<mimic joint="finger_joint_1"/>   <!-- the joint is called finger_joint1 -->"#,
    check: Check::Loader,
    fix: None,
};
