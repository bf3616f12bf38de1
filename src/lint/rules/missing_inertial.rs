//! `missing-inertial`: a moving body without any mass.

use super::name_span;
use super::prelude::*;
use crate::diagnostic::Safety;
use crate::inertia;
use crate::lint::DEFAULT_DENSITY;
use crate::lint::fix::insert_inertial;
use crate::units::brief;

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
    fix: Some((
        Safety::Safe,
        "adds <inertial> computed from the collision geometry at --density (default 2700 kg/m³); open meshes use their convex hull",
    )),
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    // Links of each body, in declaration order.
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); model.bodies.len()];
    for (l, placed) in model.link_in_body.iter().enumerate() {
        if let Some((b, _)) = placed {
            members[*b].push(l);
        }
    }
    for (b, body) in model.bodies.iter().enumerate().skip(1) {
        let members = &members[b];
        let any_inertial = members.iter().any(|&l| model.links[l].inertial.is_some());
        if body.mass > 0.0 || any_inertial {
            continue;
        }
        let joint = body.joint.map_or("?", |j| model.joints[j].name.as_str());
        let link = &model.links[body.link].name;
        let mut d = Diagnostic::new(
            Rule::MissingInertial,
            name_span(ctx.doc.link(body.link)),
            format!("link '{link}' is moved by joint '{joint}' but it and the links fixed to it have no <inertial>"),
        )
        .with_help("add <inertial> with the mass, centre of mass and inertia (urdf-tool fix can compute them from the collision geometry)");
        // The moved link itself, else the first link fixed to it with geometry.
        let target = std::iter::once(body.link)
            .chain(members.iter().copied())
            .find(|&l| !model.links[l].collisions.is_empty())
            .unwrap_or(body.link);
        let density = ctx.fix.density;
        match inertia::from_collisions(&model.links[target], ctx.meshes, density) {
            Ok(e) => {
                let mut title = format!(
                    "add <inertial> to '{}' from its collision geometry at {} kg/m³{}: {} kg",
                    model.links[target].name,
                    brief(density),
                    if density == DEFAULT_DENSITY {
                        " (aluminium, --density to change)"
                    } else {
                        ""
                    },
                    brief(e.mass)
                );
                for n in &e.notes {
                    title.push_str("; ");
                    title.push_str(n);
                }
                let edit = insert_inertial(
                    ctx.doc.source.text(),
                    ctx.doc.link(target),
                    &e.com,
                    e.mass,
                    &e.inertia,
                );
                d = d.with_fix(Safety::Safe, title, vec![edit]);
            }
            Err(e) => d.help = Some(format!("no fix: {e}; add <inertial> from the CAD model")),
        }
        out.push(d);
    }
}
