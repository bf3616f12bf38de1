//! `multiple-roots`: links not connected to the tree.
//!
//! `validate` reports it from the check below. The model builder, which
//! picks the root, also records it as a note on the model
//! ([`crate::model::build::tree::choose_root`]), which the commands that
//! compute with the model print.

use super::name_span;
use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MultipleRoots,
    summary: "More than one link has no parent joint: part of the robot is not connected.",
    explanation: r#"A URDF is one tree with a single root link. A second parentless link is a
separate robot in the same file (often a forgotten joint to `world` or a link left behind
when a joint was deleted); urdfdom refuses the file. urdf-tool keeps the largest tree (ties
to the link declared first) and reports the others."#,
    example: r#"<link name="base_link"/>
<link name="camera_link"/>   <!-- no joint attaches it -->"#,
    check: Check::Model(check),
    fix: None,
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    let root = &model.links[model.root_link].name;
    // A link some joint names as its child, left out of the tree (its parent
    // is undefined, or it has another parent), is that joint's error.
    let named_child = |name: &str| ctx.doc.robot.joints.iter().any(|j| j.child.link == name);
    for (l, link) in model.links.iter().enumerate() {
        if l != model.root_link && model.parent_joint[l].is_none() && !named_child(&link.name) {
            out.push(
                Diagnostic::new(
                    Rule::MultipleRoots,
                    name_span(ctx.doc.link(l)),
                    format!(
                        "link '{}' has no parent joint; the root is '{root}'",
                        link.name
                    ),
                )
                .with_help(format!(
                    "attach it with a joint, or remove it (the model ignores the tree below '{}')",
                    link.name
                )),
            );
        }
    }
}
