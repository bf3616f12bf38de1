//! `mimic-zero-multiplier`: a mimic joint that never moves.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MimicZeroMultiplier,
    summary: "A <mimic> has multiplier 0, so the joint never moves.",
    explanation: r#"`q = multiplier * q_leader + offset` with multiplier 0 is the constant
`offset`: the joint is fixed in disguise. Controllers still expect to command it, and tools
that invert the relation divide by zero. Make it a fixed joint at its offset (with the offset
folded into its origin), or give the real multiplier."#,
    example: r#"<mimic joint="finger_joint1" multiplier="0" offset="0"/>"#,
    check: Check::Document(check),
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        let Some(m) = &joint.mimic else { continue };
        if m.multiplier == Some(0.0) {
            let span = ctx
                .doc
                .joint(j)
                .child("mimic")
                .and_then(|e| e.attr("multiplier"))
                .map_or_else(
                    || super::name_span(ctx.doc.joint(j)),
                    |a| a.value_range.clone(),
                );
            out.push(
                Diagnostic::new(
                    Rule::MimicZeroMultiplier,
                    span,
                    format!(
                        "joint '{}' mimics '{}' with multiplier 0: it never moves",
                        joint.name, m.joint
                    ),
                )
                .with_help("make it a fixed joint at its offset, or give the real multiplier"),
            );
        }
    }
}
