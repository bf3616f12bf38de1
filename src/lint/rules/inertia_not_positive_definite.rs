//! `inertia-not-positive-definite`: a negative principal moment, or an all-zero tensor where it matters.

use super::prelude::*;
use super::with_nearest_valid_inertia;
use super::{inertial_span, principal_moments};
use crate::diagnostic::Safety;
use crate::inertia;
use crate::lint::fix::inertial_edits;
use crate::units::brief;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::InertiaNotPositiveDefinite,
    summary: "An inertia tensor has a negative principal moment, or is all zero on a link a joint moves directly.",
    explanation: r#"The rotational inertia of a body is a symmetric positive-definite matrix: its
eigenvalues (principal moments) are positive. A negative one (beyond rounding) comes from a
sign error in an off-diagonal term or from copying a tensor about another point; physics
engines reject it or explode. An all-zero tensor with positive mass on a link moved directly
by a joint makes the body a point mass about that joint: the mass matrix can become singular.

The check uses the eigenvalues of the tensor as written (in the `<inertial>` frame); a
principal moment below -1e-9 times the largest is a finding."#,
    example: r#"<inertia ixx="1e-4" ixy="2e-4" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>"#,
    check: Check::Model(check),
    fix: Some((
        Safety::Safe,
        "negative moment: the nearest valid tensor with the same principal axes; all-zero tensor: the inertia and centre of mass of the collision geometry for the written mass",
    )),
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    for (l, link) in model.links.iter().enumerate() {
        let Some(inertial) = link.inertial else {
            continue;
        };
        let m = principal_moments(&inertial.inertia);
        let largest = m[2].abs().max(m[0].abs());
        let span = inertial_span(ctx.doc, l, "inertia");
        if m[0] < -1e-9 * largest {
            let mut d = Diagnostic::new(
                Rule::InertiaNotPositiveDefinite,
                span,
                format!(
                    "link '{}': inertia has a negative principal moment (principal moments {}, {}, {} kg·m²)",
                    link.name,
                    brief(m[0]),
                    brief(m[1]),
                    brief(m[2])
                ),
            )
            .with_help("recompute the tensor about the centre of mass; principal moments must be positive");
            d = with_nearest_valid_inertia(d, ctx.doc, l, &inertial.inertia);
            out.push(d);
            continue;
        }
        let direct = model.link_in_body[l].is_some_and(|(b, _)| b > 0 && model.bodies[b].link == l);
        if inertial.mass > 0.0 && largest == 0.0 && direct {
            let mut d = Diagnostic::new(
                Rule::InertiaNotPositiveDefinite,
                span,
                format!(
                    "link '{}' has mass {} kg but an all-zero inertia tensor, and joint '{}' moves it directly",
                    link.name,
                    brief(inertial.mass),
                    model.parent_joint[l].map_or("?", |j| model.joints[j].name.as_str())
                ),
            )
            .with_help("give the inertia of the link's shape (urdf-tool fix can compute it from the collision geometry)");
            let inertial_el = ctx.doc.link(l).child("inertial");
            match (inertia::from_collisions(link, ctx.meshes, 1.0), inertial_el) {
                (Ok(unit), Some(e)) => {
                    // Keep the written mass: the shape gives the distribution.
                    let tensor = unit.inertia * (inertial.mass / unit.mass);
                    let mut title = format!(
                        "inertia and centre of mass of the collision geometry for the written {} kg",
                        brief(inertial.mass)
                    );
                    for n in &unit.notes {
                        title.push_str("; ");
                        title.push_str(n);
                    }
                    d = d.with_fix(
                        Safety::Safe,
                        title,
                        inertial_edits(ctx.doc.source.text(), e, &unit.com, &tensor),
                    );
                }
                (Err(e), _) => {
                    d.help = Some(format!("no fix: {e}; give the inertia of the link's shape"))
                }
                _ => {}
            }
            out.push(d);
        }
    }
}
