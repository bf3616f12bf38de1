//! `inertia-triangle-inequality`: principal moments no rigid body can have.

use super::prelude::*;
use super::with_nearest_valid_inertia;
use super::{inertial_span, principal_moments};
use crate::diagnostic::Safety;
use crate::units::brief;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::InertiaTriangleInequality,
    summary: "The principal moments violate the triangle inequality (one exceeds the sum of the other two).",
    explanation: r#"For any real mass distribution the principal moments satisfy
I1 + I2 >= I3 for every ordering (equality only for a flat body). A tensor that breaks it is
physically impossible even though it is positive definite; Drake and MuJoCo reject it, and it
usually means one entry was typed with the wrong exponent, or a tensor of rank one (all six
entries equal, as placeholder tensors often are). The check allows a relative rounding slack
of 1e-6 of the largest moment, and reads moments rounded below zero (above -1e-9 of the
largest) as zero."#,
    example: r#"<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.1"/>"#,
    check: Check::Model(check),
    fix: Some((
        Safety::Safe,
        "the nearest valid tensor with the same principal axes",
    )),
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    for (l, link) in model.links.iter().enumerate() {
        let Some(inertial) = link.inertial else {
            continue;
        };
        let mut m = principal_moments(&inertial.inertia);
        if m[0] < -1e-9 * m[2].abs().max(m[0].abs()) {
            continue; // inertia-not-positive-definite speaks for it
        }
        // Rounding below zero (the eigenvalues of a rank-one tensor, all
        // six entries equal, come out near -1e-19) is zero.
        for v in &mut m {
            *v = v.max(0.0);
        }
        if m[0] + m[1] >= m[2] * (1.0 - 1e-6) {
            continue;
        }
        let mut d = Diagnostic::new(
            Rule::InertiaTriangleInequality,
            inertial_span(ctx.doc, l, "inertia"),
            format!(
                "link '{}': principal moments {} + {} < {} kg·m², which no rigid body has",
                link.name,
                brief(m[0]),
                brief(m[1]),
                brief(m[2])
            ),
        )
        .with_help("check the exponents of the entries; the two smaller moments must add up to at least the largest");
        d = with_nearest_valid_inertia(d, ctx.doc, l, &inertial.inertia);
        out.push(d);
    }
}
