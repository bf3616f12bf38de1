//! `unknown-joint-type`: A joint has a type URDF does not define.
//!
//! Reported while the file is read or the model is built; this file holds its
//! documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::UnknownJointType,
    summary: "A joint has a type URDF does not define.",
    explanation: r#"URDF joint types are `revolute`, `continuous`, `prismatic`, `fixed`, `floating` and
`planar`. Anything else (`hinge`, `slider`, `Revolute`) is refused by urdfdom.

The file cannot be read, so the exit code is 2."#,
    example: r#"<joint name="j" type="hinge">...</joint>"#,
    check: Check::Loader,
    fix: None,
};
