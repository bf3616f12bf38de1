//! `missing-element`: A required element or attribute is absent.
//!
//! Checked when the file is read (the document checks in
//! `src/model/document.rs`, run by [`crate::model::Document::parse`], and
//! the typed reading in `src/model/typed.rs`), and for a robot without
//! links by the model builder ([`crate::model::build::links::no_links`]).
//! This file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MissingElement,
    summary: "A required element or attribute is absent.",
    explanation: r#"A joint needs `name`, `type`, `<parent link>` and `<child link>`; a link needs `name`; an
`<inertial>` needs `<mass value>` and all six `<inertia>` entries; `<limit>` of a revolute or
prismatic joint needs `effort` and `velocity`; a `<geometry>` needs one shape with its size
attributes. urdfdom refuses the file without them.

The file cannot be read, so the exit code is 2."#,
    example: r#"<joint name="j" type="fixed">
  <child link="b"/>   <!-- no <parent> -->
</joint>"#,
    check: Check::Loader,
    fix: None,
};
