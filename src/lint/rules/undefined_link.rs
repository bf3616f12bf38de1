//! `undefined-link`: A joint names a parent or child link that is not defined.
//!
//! Checked by the model builder, not here (`model` sits below `lint`):
//! [`crate::model::build::joints::read_joints`], for each joint's
//! `<parent>` and `<child>`. This file holds the documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::UndefinedLink,
    summary: "A joint names a parent or child link that is not defined.",
    explanation: r#"Every `<parent link>` and `<child link>` must name a `<link>` of the file. A typo or a
link removed by a xacro argument leaves the tree disconnected. The model cannot be built, so
kinematic checks and the round trip are skipped."#,
    example: r#"<joint name="j" type="fixed">
  <parent link="base"/>
  <child link="tol0"/>   <!-- typo -->
</joint>"#,
    check: Check::Loader,
    fix: None,
};
