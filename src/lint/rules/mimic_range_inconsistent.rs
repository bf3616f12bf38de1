//! `mimic-range-inconsistent`: a leader's range drives its follower past the follower's limits.

use super::limit_span;
use super::prelude::*;
use crate::units::brief;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MimicRangeInconsistent,
    summary: "The leader's range, through multiplier and offset, leaves the follower's own limits.",
    explanation: r#"A mimic follower takes `multiplier * q_leader + offset`. If that sweeps outside
the follower's `[lower, upper]` for some leader values, the model is inconsistent: planners
that respect the leader's limits produce follower values that violate the follower's, and
simulators either clamp (breaking the coupling) or fault."#,
    example: r#"<joint name="finger2" type="prismatic">
  <limit lower="0" upper="0.04" .../>
  <mimic joint="finger1" multiplier="2"/>   <!-- finger1 goes to 0.04, finger2 to 0.08 -->
</joint>"#,
    check: Check::Model(check),
    fix: None,
};

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    for (j, joint) in model.joints.iter().enumerate() {
        let Some((leader_name, m, o)) = &joint.mimic else {
            continue;
        };
        let Some(leader) = model.joint_index(leader_name) else {
            continue;
        };
        let leader = &model.joints[leader];
        let (Some(fl), Some(ll)) = (joint.limits, leader.limits) else {
            continue;
        };
        if !joint.is_bounded() || !leader.is_bounded() {
            continue;
        }
        let (a, b) = (m * ll.lower + o, m * ll.upper + o);
        let (lo, hi) = (a.min(b), a.max(b));
        let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
        if lo < fl.lower - slack || hi > fl.upper + slack {
            out.push(
                Diagnostic::new(
                    Rule::MimicRangeInconsistent,
                    limit_span(ctx.doc, j, "upper"),
                    format!(
                        "joint '{}' follows '{}' over [{}, {}], outside its own limits [{}, {}]",
                        joint.name,
                        leader.name,
                        brief(lo),
                        brief(hi),
                        brief(fl.lower),
                        brief(fl.upper)
                    ),
                )
                .with_help("make the follower's limits contain multiplier * leader range + offset"),
            );
        }
    }
}
