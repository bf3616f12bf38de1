//! `xml-syntax`: The file is not well-formed XML, or its root element is not `<robot>`.
//!
//! Checked when the file is read, before any model is built:
//! [`crate::model::Document::parse`]. This file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::XmlSyntax,
    summary: "The file is not well-formed XML, or its root element is not `<robot>`.",
    explanation: r#"urdfdom, urdf-rs and every other consumer refuse a file that is not well-formed XML. The
diagnostic points at the first place the XML parser stopped. A `<!DOCTYPE>` is refused too:
URDF never needs one, and refusing it means no external entity is ever resolved.

The file cannot be read at all, so nothing else is checked and the exit code is 2."#,
    example: r#"<robot name="r">
  <link name="a">
</robot>   <!-- <link> is never closed -->"#,
    check: Check::Loader,
    fix: None,
};
