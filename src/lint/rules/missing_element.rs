//! `missing-element`: A required element or attribute is absent.
//!
//! Checked when the file is read (the document checks in
//! `src/model/document.rs`, run by [`crate::model::Document::parse`], and
//! the typed reading in `src/model/typed.rs`, which reports the parts of a
//! link urdfdom reads past in `Document::findings`), and for a robot without
//! links by the model builder ([`crate::model::build::links::no_links`]).
//! This file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MissingElement,
    summary: "A required element or attribute is absent.",
    explanation: r#"A joint needs `name`, `type`, `<parent link>` and `<child link>`; a link needs `name`; an
`<inertial>` needs `<mass value>` and all six `<inertia>` entries; `<limit>` of a revolute or
prismatic joint needs `effort` and `velocity`; a `<geometry>` needs one shape with its size
attributes. urdfdom refuses the file without a joint's, and the file cannot be read (exit 2).

Inside a link urdfdom reads on: it stops reading the link at the first part it cannot read
and keeps what came before (a nameless `<link/>` is a link named "" with nothing in it; an
`<inertial>` without `<inertia>` keeps its mass with a zero tensor and drops the link's
visuals and collisions; a `<visual>` without `<geometry>` is dropped with the link's later
visuals and collisions). urdf-tool reads it the same way, reports what was dropped, and
checks the rest. An empty `<dynamics/>`, and a `<limit>` without `effort` or `velocity` on a
fixed or continuous joint, are refused by urdfdom but leave a model: reported, checked on."#,
    example: r#"<joint name="j" type="fixed">
  <child link="b"/>   <!-- no <parent> -->
</joint>"#,
    check: Check::Loader,
    fix: None,
};
