//! `duplicate-name`: Two links or two joints share a name.
//!
//! Reported while the file is read or the model is built; this file holds its
//! documentation.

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
