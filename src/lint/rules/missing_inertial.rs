//! `missing-inertial`: a moving body without any mass.

use super::name_span;
use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MissingInertial,
    summary: "A body moved by a joint has no mass at all: neither its link nor any link fixed to it has <inertial>.",
    explanation: r#"Dynamics (gravity compensation, simulation, torque checks) needs mass on every
body a joint moves; a massless body gives a singular mass matrix and simulators reject it or
drop the link. A body is the link a joint moves plus every link rigidly attached to it through
fixed joints, so massless frames such as `tool0`, `flange` or `ee_link` fixed to a link with
mass are normal and not findings, and neither is a massless root.

Fix: add an `<inertial>` computed from the geometry (`urdf-tool fix` can, from the collision
shapes) or from the CAD model."#,
    example: r#"<link name="link3"/>   <!-- moved by joint3, nothing attached -->"#,
    check: Check::Model(check),
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    for body in model.bodies.iter().skip(1) {
        let members: Vec<usize> = (0..model.links.len())
            .filter(|&l| {
                model.link_in_body[l].is_some_and(|(b, _)| model.bodies[b].link == body.link)
            })
            .collect();
        let any_inertial = members.iter().any(|&l| model.links[l].inertial.is_some());
        if body.mass > 0.0 || any_inertial {
            continue;
        }
        let joint = body.joint.map_or("?", |j| model.joints[j].name.as_str());
        let link = &model.links[body.link].name;
        out.push(
            Diagnostic::new(
                Rule::MissingInertial,
                name_span(ctx.doc.link(body.link)),
                format!("link '{link}' is moved by joint '{joint}' but it and the links fixed to it have no <inertial>"),
            )
            .with_help("add <inertial> with the mass, centre of mass and inertia (urdf-tool fix can compute them from the collision geometry)"),
        );
    }
}
