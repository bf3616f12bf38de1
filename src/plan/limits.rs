//! The limits a plan is held to: velocity, acceleration, jerk and effort of
//! each chain coordinate, from the waypoint file, a MoveIt
//! joint_limits.yaml and the URDF, in that order of precedence.

use super::topp::Limits;
use super::{MoveitLimits, PlanError, Waypoints};
use crate::diagnostic::LocatedError;
use crate::kinematics::Chain;
use crate::model::Model;

/// The limits used for each chain coordinate, before scaling by the
/// feasibility loop.
pub fn resolve_limits(
    model: &Model,
    chain: &Chain,
    waypoints: &Waypoints,
    moveit: Option<&MoveitLimits>,
) -> Result<Limits, PlanError> {
    let f = &waypoints.file;
    let names = chain.coordinate_names(model);
    for name in f
        .acceleration_limits
        .keys()
        .chain(f.velocity_limits.keys())
        .chain(f.jerk_limits.keys())
    {
        if !names.contains(&name.as_str()) {
            return Err(LocatedError::new(
                waypoints.at_text(None, name),
                format!(
                    "'{name}' is not a joint of the chain (its joints: {})",
                    names.join(", ")
                ),
            )
            .into());
        }
    }
    let mut velocity = Vec::new();
    let mut acceleration = Vec::new();
    let mut effort = Vec::new();
    let mut jerk = Vec::new();
    let mut missing = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let joint = &model.joints[chain.coordinate_joints[k]];
        let v = f
            .velocity_limits
            .get(*name)
            .copied()
            .or_else(|| moveit.and_then(|m| m.velocity.get(*name).copied()))
            .or(joint.usable_velocity());
        let Some(v) = v else {
            return Err(PlanError::Limits(format!(
                "joint '{name}' has no positive velocity limit in the URDF; give one in the waypoint file (velocity_limits) or --limits"
            )));
        };
        velocity.push(v * f.velocity_scale);
        match f
            .acceleration_limits
            .get(*name)
            .copied()
            .or_else(|| moveit.and_then(|m| m.acceleration.get(*name).copied()))
        {
            Some(a) => acceleration.push(a * f.acceleration_scale),
            None => missing.push(*name),
        }
        jerk.push(
            f.jerk_limits
                .get(*name)
                .copied()
                .or_else(|| moveit.and_then(|m| m.jerk.get(*name).copied()))
                .map_or(f64::INFINITY, |v| v * f.jerk_scale.unwrap_or(1.0)),
        );
        if let Some(scale) = f.effort_scale {
            match joint.usable_effort() {
                Some(e) => effort.push(e * scale),
                None => {
                    return Err(PlanError::Limits(format!(
                        "effort_scale is set but joint '{name}' has no positive effort limit in the URDF"
                    )));
                }
            }
        }
    }
    if !missing.is_empty() {
        return Err(PlanError::Limits(format!(
            "no acceleration limit for {} (URDF has none): give acceleration_limits in the waypoint file or a MoveIt joint_limits.yaml with --limits",
            missing
                .iter()
                .map(|n| format!("'{n}'"))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let jerk_limited = jerk.iter().any(|v| v.is_finite());
    if f.jerk_scale.is_some() && !jerk_limited {
        return Err(LocatedError::new(waypoints.at_text(None, "jerk_scale"), "jerk_scale is set but no joint of the chain has a jerk limit (jerk_limits, or max_jerk in --limits)")
        .into());
    }
    Ok(Limits {
        velocity,
        acceleration,
        effort: f.effort_scale.map(|_| effort),
        jerk: jerk_limited.then_some(jerk),
    })
}
