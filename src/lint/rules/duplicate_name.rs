//! `duplicate-name`: Two links or two joints share a name.
//!
//! Checked by the model builder, not here (`model` sits below `lint`):
//! [`crate::model::build::names::register`], which
//! [`crate::model::build::links::read_links`] and
//! [`crate::model::build::joints::read_joints`] call for each name. The
//! file's first definition is kept; this file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::DuplicateName,
    summary: "Two links or two joints share a name.",
    explanation: r#"Names identify links and joints everywhere (TF frames, controllers, SRDF files). urdfdom
refuses duplicates; tools that accept them silently keep one of the two definitions."#,
    example: r#"<link name="arm"/>
<link name="arm"/>"#,
    check: Check::Loader,
    fix: None,
};
