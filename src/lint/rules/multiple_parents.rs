//! `multiple-parents`: A link is the child of two joints, or the joints form a closed loop.
//!
//! Checked by the model builder, not here (`model` sits below `lint`): a
//! second parent in [`crate::model::build::tree::Tree::attach`], a tree
//! without a root in [`crate::model::build::tree::choose_root`], a loop
//! hanging from no root in
//! [`crate::model::build::tree::report_closed_loops`]. This file holds the
//! documentation.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MultipleParents,
    summary: "A link is the child of two joints, or the joints form a closed loop.",
    explanation: r#"URDF describes a tree: every link but the root has exactly one parent joint. A second
joint into the same link, or a loop of joints, cannot be represented; model closed chains
with one joint cut and a constraint in the controller or simulator instead."#,
    example: r#"<joint name="a_b" type="fixed"><parent link="a"/><child link="b"/></joint>
<joint name="c_b" type="fixed"><parent link="c"/><child link="b"/></joint>"#,
    check: Check::Loader,
    fix: None,
};
