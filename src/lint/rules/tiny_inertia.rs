//! `tiny-inertia`: point masses and moments too small for solvers.

use super::prelude::*;
use super::{inertial_span, principal_moments};
use crate::units::brief;

/// Principal moments below this (kg·m²) on a moving body trouble solvers.
const TINY: f64 = 1e-9;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::TinyInertia,
    summary: "A point mass on a rigidly attached link, or a moving body whose principal moments are tiny.",
    explanation: r#"A link with mass but an all-zero inertia tensor is a point mass. Fixed to a
heavier body it is harmless for lumped dynamics (Pinocchio, urdf-tool), but simulators that
keep fixed links apart (Gazebo with `preserveFixedJoint`, Drake) see a body that cannot
rotate, and it is often a placeholder nobody filled in.

A moving body (a link a joint moves plus everything fixed to it) whose smallest principal
moment is below 1e-9 kg·m² makes the mass matrix badly conditioned: integrators need tiny
steps and inverse dynamics amplifies noise. Give such bodies the inertia of their real shape."#,
    example: r#"<link name="wrist_ft_link">
  <inertial><mass value="0.2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
</link>"#,
    check: Check::Model(check),
    fix: None,
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    for (l, link) in model.links.iter().enumerate() {
        let Some(inertial) = link.inertial else {
            continue;
        };
        let Some((b, _)) = model.link_in_body[l] else {
            continue;
        };
        let direct = b > 0 && model.bodies[b].link == l;
        let m = principal_moments(&inertial.inertia);
        if inertial.mass > 0.0 && m[2].abs().max(m[0].abs()) == 0.0 && !direct {
            out.push(
                Diagnostic::new(
                    Rule::TinyInertia,
                    inertial_span(ctx.doc, l, "inertia"),
                    format!(
                        "link '{}' is a point mass ({} kg, all-zero inertia) rigidly attached to '{}'",
                        link.name,
                        brief(inertial.mass),
                        model.links[model.bodies[b].link].name
                    ),
                )
                .with_help("give the inertia of the link's shape, or fold its mass into the link it is fixed to"),
            );
        }
    }
    for body in model.bodies.iter().skip(1) {
        if body.mass <= 0.0 {
            continue; // missing-inertial / non-positive-mass speak for it
        }
        let m = principal_moments(&body.inertia);
        if m[0] >= -1e-9 * m[2] && m[0] < TINY && m[2] > 0.0 {
            let l = body.link;
            out.push(
                Diagnostic::new(
                    Rule::TinyInertia,
                    inertial_span(ctx.doc, l, "inertia"),
                    format!(
                        "the body moved by joint '{}' (link '{}' and the links fixed to it, {} kg) has principal moments {}, {}, {} kg·m²",
                        body.joint.map_or("?", |j| model.joints[j].name.as_str()),
                        model.links[l].name,
                        brief(body.mass),
                        brief(m[0]),
                        brief(m[1]),
                        brief(m[2])
                    ),
                )
                .with_help("moments below 1e-9 kg·m² make the dynamics stiff; use the inertia of the real shape"),
            );
        }
    }
}
