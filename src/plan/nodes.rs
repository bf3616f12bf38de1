//! Waypoints to joint configurations (IK for poses, dense IK along `lin`
//! segments with branch-flip checks) and the rest-to-rest spline pieces
//! through them.

use nalgebra::{Quaternion, Translation3, UnitQuaternion};

use super::path::{self, Path, Spline};
use super::{Motion, PlanError, Waypoints, input};
use crate::diagnostic::LocatedError;
use crate::kinematics::Chain;
use crate::kinematics::ik::{IkOptions, IkSolver};
use crate::model::{Model, Transform};

/// A waypoint turned into joint values, with how the path reaches it.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Node {
    q: Vec<f64>,
    motion: Motion,
    stop: bool,
    /// Dense joint samples of a `lin` segment ending here (start excluded).
    lin: Vec<Vec<f64>>,
}

fn target_of(pose: &input::PoseIn) -> Transform {
    let [x, y, z, w] = pose.quat_xyzw;
    let r = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
    Transform::from_parts(
        Translation3::new(pose.xyz[0], pose.xyz[1], pose.xyz[2]),
        r.to_rotation_matrix(),
    )
}

fn continuity_options() -> IkOptions {
    IkOptions {
        position_tolerance: 1e-7,
        rotation_tolerance: 1e-7,
        max_restarts: 0,
        max_iterations: 200,
        ..IkOptions::default()
    }
}

/// Largest joint step between consecutive `lin` samples that is not a
/// branch flip, rad or m: steps are about 5 mm / 1 degree of tip motion.
const FLIP_STEP: f64 = 0.25;

pub(super) fn nodes(
    model: &Model,
    chain: &Chain,
    waypoints: &Waypoints,
    seed: u64,
) -> Result<Vec<Node>, PlanError> {
    let names = chain.coordinate_names(model);
    let mut solver = IkSolver::new(chain);
    let mut out: Vec<Node> = Vec::new();
    for (k, w) in waypoints.file.waypoints.iter().enumerate() {
        let previous = out.last().map(|n| n.q.clone());
        let q = match (&w.joints, &w.pose) {
            (Some(joints), _) => {
                // Coordinates, and the chain's mimic joints (checked
                // against their leaders).
                let known: Vec<&str> = chain
                    .path_joints
                    .iter()
                    .filter(|&&j| {
                        !matches!(model.joints[j].coordinate, crate::model::Coordinate::None)
                    })
                    .map(|&j| model.joints[j].name.as_str())
                    .collect();
                for name in joints.keys() {
                    if !known.contains(&name.as_str()) {
                        return Err(LocatedError::new(
                            waypoints.at_text(Some(k), name),
                            format!(
                                "waypoint {}: '{name}' is not a joint of the chain {} -> {}{}",
                                k + 1,
                                model.links[chain.base_link].name,
                                model.links[chain.tip_link].name,
                                crate::names::hint(name, "chain's joints", names.iter().copied())
                            ),
                        )
                        .into());
                    }
                }
                let value = |name: &str| {
                    joints.get(name).copied().or_else(|| {
                        let j = names.iter().position(|n| *n == name)?;
                        previous.as_ref().map(|p| p[j])
                    })
                };
                let (q, held) = chain
                    .q_from_names(model, value)
                    .map_err(|e| waypoints.error(k, format!("waypoint {}: {e}", k + 1)))?;
                if let Some(&j) = held.first() {
                    return Err(waypoints
                        .error(
                            k,
                            format!(
                                "the first waypoint must give every joint; '{}' is missing",
                                names[j]
                            ),
                        )
                        .into());
                }
                for (j, &v) in q.iter().enumerate() {
                    if chain.bounded[j]
                        && (v < chain.lower[j] - 1e-12 || v > chain.upper[j] + 1e-12)
                    {
                        return Err(LocatedError::new(
                            waypoints.at_text(Some(k), names[j]),
                            format!(
                                "waypoint {}: '{}' = {v} is outside its limits [{}, {}]",
                                k + 1,
                                names[j],
                                chain.lower[j],
                                chain.upper[j]
                            ),
                        )
                        .into());
                    }
                }
                q
            }
            (None, Some(pose)) => {
                let target = target_of(pose);
                let from = previous.clone().unwrap_or_else(|| chain.midpoint());
                let mut r = solver.solve(&target, &from, seed, &continuity_options());
                if !r.converged {
                    let options = IkOptions {
                        max_restarts: 200,
                        ..continuity_options()
                    };
                    r = solver.solve(&target, &from, seed.wrapping_add(k as u64), &options);
                }
                if !r.converged {
                    return Err(waypoints
                        .error(
                            k,
                            format!(
                                "the pose is unreachable (closest: {:.3e} m, {:.3e} rad away)",
                                r.position_error_m, r.rotation_error_rad
                            ),
                        )
                        .into());
                }
                r.q
            }
            (None, None) => unreachable!("checked when the file was read"),
        };
        let mut lin = Vec::new();
        if w.motion == Motion::Lin {
            let start = previous.expect("the first waypoint is never lin (checked)");
            lin = lin_samples(chain, &mut solver, &start, &q, waypoints, k)?;
        }
        out.push(Node {
            q,
            motion: w.motion,
            stop: w.stop,
            lin,
        });
    }
    Ok(out)
}

/// Joint samples of the straight tip line (orientation slerp) from FK(start)
/// to FK(end), each IK seeded by the previous one; the last sample is `end`
/// when IK lands on it, otherwise the segment's own solution.
fn lin_samples(
    chain: &Chain,
    solver: &mut IkSolver,
    start: &[f64],
    end: &[f64],
    waypoints: &Waypoints,
    k: usize,
) -> Result<Vec<Vec<f64>>, PlanError> {
    let a = chain.forward(start);
    let b = chain.forward(end);
    let ra = UnitQuaternion::from_rotation_matrix(&a.rotation);
    let rb = UnitQuaternion::from_rotation_matrix(&b.rotation);
    let length = (b.translation.vector - a.translation.vector).norm();
    let angle = ra.angle_to(&rb);
    let steps = ((length / 0.005).max(angle / 1f64.to_radians()).ceil() as usize).max(2);
    let mut out = Vec::with_capacity(steps);
    let mut q = start.to_vec();
    for i in 1..=steps {
        let f = i as f64 / steps as f64;
        let p = a.translation.vector.lerp(&b.translation.vector, f);
        let r = ra.slerp(&rb, f);
        let target = Transform::from_parts(Translation3::from(p), r.to_rotation_matrix());
        let res = solver.solve(&target, &q, 0, &continuity_options());
        if !res.converged {
            return Err(waypoints
                .error(
                    k,
                    format!(
                        "the lin segment leaves the reachable set at {:.1} % of its length ({:.3e} m from the line)",
                        100.0 * f,
                        res.position_error_m
                    ),
                )
                .into());
        }
        let jump = res
            .q
            .iter()
            .zip(&q)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        if jump > FLIP_STEP {
            return Err(waypoints
                .error(
                    k,
                    format!(
                        "the lin segment needs a branch flip at {:.1} % of its length (a joint jumps {jump:.3} rad in one 5 mm step)",
                        100.0 * f
                    ),
                )
                .into());
        }
        q = res.q;
        out.push(q.clone());
    }
    let end_gap = path::distance(&q, end);
    if end_gap > 1e-3 {
        return Err(waypoints
            .error(
                k,
                format!(
                    "the lin segment arrives in another IK branch than the waypoint's joint values ({end_gap:.3} rad apart)"
                ),
            )
            .into());
    }
    Ok(out)
}

/// Splits the nodes into rest-to-rest pieces: at stops, and around every
/// `lin` segment; with (piece, waypoint) of each `lin` piece.
pub(super) fn pieces(nodes: &[Node]) -> (Path, Vec<(usize, usize)>) {
    let mut lin_pieces = Vec::new();
    let mut pieces = Vec::new();
    let mut run: Vec<Vec<f64>> = vec![nodes[0].q.clone()];
    let close = |run: &mut Vec<Vec<f64>>, pieces: &mut Vec<Spline>| {
        let points = path::dedup(std::mem::take(run), 1e-9);
        if points.len() >= 2 {
            pieces.push(Spline::through(points));
        }
    };
    for (k, node) in nodes.iter().enumerate().skip(1) {
        match node.motion {
            Motion::Ptp => {
                run.push(node.q.clone());
                if node.stop {
                    close(&mut run, &mut pieces);
                    run.push(node.q.clone());
                }
            }
            Motion::Lin => {
                let start = run.last().expect("a run is never empty").clone();
                close(&mut run, &mut pieces);
                let mut points = vec![start];
                points.extend(node.lin.iter().cloned());
                let points = path::dedup(points, 1e-9);
                if points.len() >= 2 {
                    lin_pieces.push((pieces.len(), k));
                    pieces.push(Spline::through(points));
                }
                run.push(node.lin.last().cloned().unwrap_or_else(|| node.q.clone()));
            }
        }
    }
    close(&mut run, &mut pieces);
    (Path { pieces }, lin_pieces)
}
