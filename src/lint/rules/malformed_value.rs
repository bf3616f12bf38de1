//! `malformed-value`: A numeric attribute does not hold the right count of numbers.
//!
//! Checked when the file is read, before any model is built: the document
//! checks in `src/model/document.rs` (run by
//! [`crate::model::Document::parse`]) and the typed reading behind them in
//! `src/model/typed.rs`. This file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MalformedValue,
    summary: "A numeric attribute does not hold the right count of numbers.",
    explanation: r#"`xyz`, `rpy`, `size`, `scale` and `axis` take three numbers separated by spaces; `mass`,
`radius`, limits and inertia entries take one. A wrong count, a comma as a decimal
separator (`1,5`), a hex literal or a unit suffix is silently misread by some parsers (urdf-rs
drops unparsable components) and refused by others.

In a joint the file cannot be read reliably, so the exit code is 2. In a link urdfdom drops
the part the value is in (an `<inertial>` keeps a zero tensor, a `<visual>` or `<collision>`
is dropped with the link's later ones), and a malformed `rgba` is read as opaque black or no
colour: urdf-tool reads it the same way, says so, and checks the rest."#,
    example: r#"<origin xyz="0 0 0.1" rpy="1 0"/>   <!-- rpy needs three numbers -->"#,
    check: Check::Loader,
    fix: None,
};
