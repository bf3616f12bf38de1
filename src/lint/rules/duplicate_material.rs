//! `duplicate-material`: two global `<material>` elements with one name.

use std::collections::HashMap;

use super::prelude::*;
use crate::diagnostic::edit::removal_range;
use crate::diagnostic::{Edit, Safety};
use crate::xml::Element;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::DuplicateMaterial,
    summary: "Two <material> elements under <robot> have the same name: urdfdom refuses the file.",
    explanation: r#"A `<material name="...">` directly under `<robot>` defines a colour or texture that
visuals name. urdfdom (and so robot_state_publisher, RViz, MoveIt and Pinocchio) refuses
the whole file when a name is defined twice ("material 'black' is not unique"), even when
the two definitions are identical. That is the usual result of two included xacro files
each defining the same colour: define each material once (in one shared file), or give
the second another name.

A material defined inside a `<visual>` is not global and is not checked here. The fix
removes a later definition that is identical to the first one (same colour and texture,
written alike); a definition that differs is left for you to rename or remove."#,
    example: r#"<material name="black"><color rgba="0 0 0 1"/></material>
<material name="black"><color rgba="0 0 0 1"/></material>"#,
    check: Check::Document(check),
    fix: Some((
        Safety::Safe,
        "removes a later definition identical to the first",
    )),
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    let text = ctx.doc.source.text();
    let mut first: HashMap<&str, Element<'_>> = HashMap::new();
    for e in ctx.doc.root().children_named("material") {
        let Some(name) = e.attr("name") else {
            continue;
        };
        let Some(earlier) = first.get(name.value).copied() else {
            first.insert(name.value, e);
            continue;
        };
        let written = |m: Element<'_>| text[m.range()].split_whitespace().collect::<Vec<_>>();
        let identical = written(earlier) == written(e);
        let at = ctx.doc.source.locate(earlier.range().start);
        let d = Diagnostic::new(
            Rule::DuplicateMaterial,
            name.value_range.clone(),
            format!(
                "material '{}' is defined twice{}: urdfdom refuses the file (\"material '{}' is not unique\")",
                name.value,
                if identical { ", identically" } else { "" },
                name.value
            ),
        );
        out.push(if identical {
            d.with_help(format!(
                "the first definition is at {at}; remove this one (define shared materials in one file)"
            ))
            .with_fix(
                Safety::Safe,
                format!("remove the second, identical definition of '{}'", name.value),
                vec![Edit::delete(removal_range(text, e.range()))],
            )
        } else {
            d.with_help(format!(
                "the first definition is at {at}, with another colour or texture: rename one and the visuals that use it"
            ))
        });
    }
}
