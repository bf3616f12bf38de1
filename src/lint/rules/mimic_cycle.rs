//! `mimic-cycle`: Mimic joints follow each other in a loop.
//!
//! Checked by the model builder, not here (`model` sits below `lint`):
//! [`crate::model::build::mimic::resolve_coordinates`], which drops the
//! mimics of each cycle. This file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MimicCycle,
    summary: "Mimic joints follow each other in a loop.",
    explanation: r#"A chain of `<mimic>` joints must end at an independent joint (one without `<mimic>`). In a
loop no joint is independent, so no value can be given to any of them. `validate` checks the
rest of the file with the mimics of the loop ignored."#,
    example: r#"<joint name="a">...<mimic joint="b"/></joint>
<joint name="b">...<mimic joint="a"/></joint>"#,
    check: Check::Loader,
    fix: None,
};
