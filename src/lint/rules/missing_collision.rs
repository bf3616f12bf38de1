//! `missing-collision`: a moving link that can be seen but not hit.

use super::name_span;
use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MissingCollision,
    summary: "A link moved by a joint has visual geometry but no collision geometry.",
    explanation: r#"Collision checking (MoveIt, simulators, urdf-tool's own checks) uses only
`<collision>`; a moving link with a visual but no collision passes through obstacles and
through the robot itself. Add a collision shape (the visual mesh, its convex hull, or a
primitive that encloses it)."#,
    example: r#"<link name="gripper">
  <visual><geometry><mesh filename="gripper.dae"/></geometry></visual>
</link>"#,
    check: Check::Model(check),
    fix: None,
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    for (l, link) in model.links.iter().enumerate() {
        let moving = model.link_in_body[l].is_some_and(|(b, _)| b > 0);
        if moving && !link.visuals.is_empty() && link.collisions.is_empty() {
            out.push(
                Diagnostic::new(
                    Rule::MissingCollision,
                    name_span(ctx.doc.link(l)),
                    format!("link '{}' moves and has visual geometry but no <collision>", link.name),
                )
                .with_help("add a <collision> with the visual mesh, its convex hull or an enclosing primitive"),
            );
        }
    }
}
