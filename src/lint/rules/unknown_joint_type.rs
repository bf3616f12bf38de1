//! `unknown-joint-type`: A joint has a type URDF does not define.
//!
//! Checked when the file is read, before any model is built: the document
//! checks in `src/model/document.rs` (run by
//! [`crate::model::Document::parse`]). This file holds the documentation.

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
