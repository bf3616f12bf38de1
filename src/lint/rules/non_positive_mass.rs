//! `non-positive-mass`: a negative mass, or a zero mass that leaves a moving body massless.

use super::inertial_span;
use super::prelude::*;
use crate::units::brief;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::NonPositiveMass,
    summary: "A mass is negative, or zero where it leaves a moving body without mass.",
    explanation: r#"A negative mass is never physical. A zero mass is normal on frames fixed to
something heavier (`tool0`, `flange`, sensor frames), but when it is the only mass of a body
that a joint moves, that body is massless and the dynamics are singular."#,
    example: r#"<inertial><mass value="-1.2"/>...</inertial>"#,
    check: Check::Model(check),
    fix: None,
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    for (l, link) in model.links.iter().enumerate() {
        let Some(inertial) = link.inertial else {
            continue;
        };
        let span = ctx
            .doc
            .link(l)
            .child("inertial")
            .and_then(|i| i.child("mass"))
            .and_then(|m| m.attr("value"))
            .map_or_else(
                || inertial_span(ctx.doc, l, "mass"),
                |a| a.value_range.clone(),
            );
        if inertial.mass < 0.0 {
            out.push(
                Diagnostic::new(
                    Rule::NonPositiveMass,
                    span,
                    format!(
                        "link '{}' has negative mass {} kg",
                        link.name,
                        brief(inertial.mass)
                    ),
                )
                .with_help("masses are positive; check the sign and the units (kg)"),
            );
            continue;
        }
        let moving_massless =
            model.link_in_body[l].is_some_and(|(b, _)| b > 0 && model.bodies[b].mass == 0.0);
        if inertial.mass == 0.0 && moving_massless {
            out.push(
                Diagnostic::new(
                    Rule::NonPositiveMass,
                    span,
                    format!("link '{}' has mass 0 kg and the body it belongs to has no other mass, yet a joint moves it", link.name),
                )
                .with_help("give the moving body its real mass (kg)"),
            );
        }
    }
}
