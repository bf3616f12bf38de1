//! `non-positive-effort`: an effort limit of zero or below.

use super::prelude::*;
use super::{limit_span, moving_joints_with_limit};
use crate::diagnostic::{Edit, Safety};
use crate::units::brief;
use crate::units::written;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::NonPositiveEffort,
    summary: "A moving joint's effort limit is zero or negative.",
    explanation: r#"`effort` is the largest torque (N·m) or force (N) the actuator gives. Zero
means the joint cannot hold itself against gravity; a negative value is meaningless (the AR4
driver ships `effort="-1"` as "unknown", which Pinocchio refuses). Torque margins, time-optimal
planning and controllers all divide by it."#,
    example: r#"<limit lower="-3" upper="3" effort="-1" velocity="1"/>"#,
    check: Check::Document(check),
    fix: Some((
        Safety::Safe,
        "negative: its magnitude; zero: --default-effort (unsafe)",
    )),
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in moving_joints_with_limit(ctx.doc, "effort") {
        let effort = joint.limit.effort;
        if effort > 0.0 {
            continue;
        }
        let unit = if joint.joint_type == urdf_rs::JointType::Prismatic {
            "N"
        } else {
            "N·m"
        };
        let span = limit_span(ctx.doc, j, "effort");
        let mut d = Diagnostic::new(
            Rule::NonPositiveEffort,
            span.clone(),
            format!(
                "joint '{}': effort limit {} {unit} is not positive",
                joint.name,
                brief(effort)
            ),
        )
        .with_help("give the actuator's rated torque or force from its datasheet");
        let text = ctx.doc.source.slice(span.clone()).trim();
        if effort < 0.0 {
            let positive = text
                .strip_prefix('-')
                .map_or_else(|| written(-effort), str::to_string);
            d = d.with_fix(
                Safety::Safe,
                format!("write the magnitude {positive}"),
                vec![Edit::replace(span, positive)],
            );
        } else if let Some(default) = ctx.fix.default_effort {
            let value = written(default);
            d = d.with_fix(
                Safety::Unsafe,
                format!("write --default-effort {value} {unit}"),
                vec![Edit::replace(span, value)],
            );
        }
        out.push(d);
    }
}
