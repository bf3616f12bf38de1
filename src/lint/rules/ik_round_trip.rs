//! `ik-round-trip`: FK -> IK -> FK fails on too many samples.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::IkRoundTrip,
    summary: "The FK/IK round trip over random configurations succeeds on fewer samples than --min-success.",
    explanation: r#"`validate` samples configurations uniformly in the chain's limits (continuous
joints in [-pi, pi]), computes the tip pose, solves IK for it from a random start, and checks
that the solution reaches the pose (1e-5 m, 1e-5 rad by default) within the limits. Every
reachable pose has a solution, so a failure points at the model: limits so tight the solver
cannot move, a near-singular design, mimic joints fighting their leaders, or axes that do not
do what their names suggest. The report gives the worst sample's configuration to try in
`urdf-tool ik`."#,
    example: r#"urdf-tool validate robot.urdf --samples 100 --min-success 1.0"#,
    check: Check::RoundTrip,
    fix: None,
};
