//! `zero-joint-axis`: A moving joint has the zero vector (or a non-finite one) as its axis.
//!
//! Checked by the model builder, not here (`model` sits below `lint`):
//! [`crate::model::build::joints::read_joints`], for each moving joint.
//! This file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::ZeroJointAxis,
    summary: "A moving joint has the zero vector (or a non-finite one) as its axis.",
    explanation: r#"The axis gives the direction of rotation or translation; `0 0 0` has none, so the joint
cannot move. The model cannot be built."#,
    example: r#"<axis xyz="0 0 0"/>"#,
    check: Check::Loader,
    fix: None,
};
