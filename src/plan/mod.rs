//! `plan`: time-optimal trajectories along a geometric path under joint
//! velocity, acceleration and torque limits (TOPP-RA), checked against the
//! scene and the workspace.
//!
//! Steps: waypoints -> joint configurations (IK for poses, dense IK for
//! `lin` segments) -> rest-to-rest spline pieces ([`path`]) -> TOPP-RA per
//! piece ([`topp`]), or with jerk limits its third-order refinement
//! ([`jerk`]) -> resampling at `dt` with an exact check of every
//! limit at every sample, refining the grid (then tightening it locally)
//! where a sample between grid points overshoots -> collision, workspace,
//! collision risk index and takt ([`check`]).

pub mod check;
pub mod input;
pub mod ipm;
pub mod jerk;
pub mod lp2;
pub mod output;
pub mod path;
pub mod repair;
pub mod topp;

use std::time::Instant;

use nalgebra::{Quaternion, Translation3, UnitQuaternion};

use crate::dynamics::{Dynamics, DynamicsError, DynamicsOptions, Payload};
use crate::kinematics::Chain;
use crate::kinematics::ik::{IkOptions, IkSolver};
use crate::located::LocatedError;
use crate::model::{Model, Transform, values};
pub use input::{Motion, MoveitLimits, Waypoints};
pub use output::{
    Binding, Closest, JointMargin, RiskSpan, Sample, StepTimes, Summary, Trajectory, Violation,
};
use path::{Path, PathPoint, Spline};
use topp::{Limits, Profile, Station, Torques};

/// A sample may exceed its limit by this fraction at most (rounding).
pub const FEASIBILITY_TOLERANCE: f64 = 1e-9;

/// The LPs use the limits times (1 - this), so that what the trajectory
/// does between grid points (a relative overshoot of order Δ², below 1e-4
/// on the grids chosen here) stays within the limits themselves without
/// refining the grid.
pub const LP_MARGIN: f64 = 1e-4;

/// Why a plan could not be made (exit 2), or could not be made feasible
/// (exit 1, [`PlanError::Infeasible`]).
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    #[error(transparent)]
    Input(#[from] LocatedError),
    #[error("{0}")]
    Limits(String),
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    #[error("{0}")]
    Infeasible(String),
}

/// What shapes the time parameterisation besides the waypoint file.
#[derive(Debug, Clone)]
pub struct Options {
    /// Resampling step, s.
    pub dt: f64,
    /// Grid: intervals at most this long (path parameter units) ...
    pub max_step: f64,
    /// ... and with a chord error |q''| Δ²/8 at most this (rad or m).
    pub chord_error: f64,
    /// Overrides the waypoint file's payload.
    pub payload: Option<Payload>,
    /// Seed of the IK restarts.
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            dt: 0.004,
            max_step: 0.05,
            chord_error: 1e-4,
            payload: None,
            seed: 0,
        }
    }
}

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
            return Err(LocatedError {
                at: waypoints.at_text(None, name),
                message: format!(
                    "'{name}' is not a joint of the chain (its joints: {})",
                    names.join(", ")
                ),
            }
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
        return Err(LocatedError {
            at: waypoints.at_text(None, "jerk_scale"),
            message: "jerk_scale is set but no joint of the chain has a jerk limit (jerk_limits, or max_jerk in --limits)".into(),
        }
        .into());
    }
    Ok(Limits {
        velocity,
        acceleration,
        effort: f.effort_scale.map(|_| effort),
        jerk: jerk_limited.then_some(jerk),
    })
}

/// A waypoint turned into joint values, with how the path reaches it.
#[derive(Debug, Clone, PartialEq)]
struct Node {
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

fn nodes(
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
                    .map(|&j| model.joints[j].name.as_str())
                    .filter(|n| {
                        names.contains(n)
                            || model.joint_index(n).is_some_and(|j| {
                                matches!(
                                    model.joints[j].coordinate,
                                    crate::model::Coordinate::Mimic { .. }
                                )
                            })
                    })
                    .collect();
                for name in joints.keys() {
                    if !known.contains(&name.as_str()) {
                        return Err(LocatedError {
                            at: waypoints.at_text(Some(k), name),
                            message: format!(
                                "waypoint {}: '{name}' is not a joint of the chain {} -> {}{}",
                                k + 1,
                                model.links[chain.base_link].name,
                                model.links[chain.tip_link].name,
                                crate::names::hint(name, "chain's joints", names.iter().copied())
                            ),
                        }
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
                        return Err(LocatedError {
                            at: waypoints.at_text(Some(k), names[j]),
                            message: format!(
                                "waypoint {}: '{}' = {v} is outside its limits [{}, {}]",
                                k + 1,
                                names[j],
                                chain.lower[j],
                                chain.upper[j]
                            ),
                        }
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
/// `lin` segment.
fn pieces(nodes: &[Node]) -> Path {
    let mut pieces = Vec::new();
    let mut run: Vec<Vec<f64>> = vec![nodes[0].q.clone()];
    let close = |run: &mut Vec<Vec<f64>>, pieces: &mut Vec<Spline>| {
        let points = path::dedup(std::mem::take(run), 1e-9);
        if points.len() >= 2 {
            pieces.push(Spline::through(points));
        }
    };
    for node in &nodes[1..] {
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
                    pieces.push(Spline::through(points));
                }
                run.push(node.lin.last().cloned().unwrap_or_else(|| node.q.clone()));
            }
        }
    }
    close(&mut run, &mut pieces);
    Path { pieces }
}

/// One piece's time parameterisation.
#[derive(Debug, Clone, PartialEq)]
pub enum PieceProfile {
    /// Second order (TOPP-RA): s̈ constant on each grid interval.
    Second(Profile),
    /// Jerk-limited: s̈ linear in s on each grid interval.
    Third(jerk::Profile),
}

impl PieceProfile {
    pub fn duration(&self) -> f64 {
        match self {
            PieceProfile::Second(p) => p.duration(),
            PieceProfile::Third(p) => p.duration(),
        }
    }

    /// (s, ṡ, s̈, s⃛, grid interval) at time `t` of the piece.
    pub fn at(&self, t: f64) -> (f64, f64, f64, f64, usize) {
        match self {
            PieceProfile::Second(p) => {
                let (s, sd, sdd, i) = p.at(t);
                (s, sd, sdd, 0.0, i)
            }
            PieceProfile::Third(p) => p.at(t),
        }
    }
}

/// The parameterisation of one piece on its grid: TOPP-RA, or the
/// jerk-limited one when the limits have jerk.
fn solve_piece(
    piece: &Spline,
    stations: &[Station],
    mids: &[Station],
    limits: &Limits,
    scale: &[f64],
    previous: Option<&PieceProfile>,
) -> Result<PieceProfile, topp::ToppError> {
    if limits.jerk.is_some() {
        let warm = match previous {
            Some(PieceProfile::Third(p)) => Some(p),
            _ => None,
        };
        jerk::solve(piece, stations, mids, limits, scale, warm).map(PieceProfile::Third)
    } else {
        topp::solve(stations, mids, limits, scale).map(PieceProfile::Second)
    }
}

/// One piece's grid, stations and limit scales while the feasibility loop
/// runs.
struct PieceState {
    stations: Vec<Station>,
    mids: Vec<Station>,
    scale: Vec<f64>,
    profile: PieceProfile,
}

/// Fills `sample` with the state of `piece` at path state (s, ṡ, s̈, s⃛);
/// the jerk q⃛ = q' s⃛ + 3 q'' ṡ s̈ + q''' ṡ³ only when `sample.qddd` has
/// room for it (jerk-limited plans).
fn evaluate(
    piece: &Spline,
    torques: &Torques,
    td: &mut topp::TorqueData,
    (p, third): (&mut PathPoint, &mut [f64]),
    (s, sd, sdd, sddd): (f64, f64, f64, f64),
    sample: &mut Sample,
) {
    piece.eval(s, p);
    for j in 0..piece.dof() {
        sample.q[j] = p.q[j];
        sample.qd[j] = p.dq[j] * sd;
        sample.qdd[j] = p.dq[j] * sdd + p.ddq[j] * sd * sd;
    }
    if !sample.qddd.is_empty() {
        piece.third(s, third);
        for (j, v) in sample.qddd.iter_mut().enumerate() {
            *v = p.dq[j] * sddd + 3.0 * p.ddq[j] * sd * sdd + third[j] * sd * sd * sd;
        }
    }
    torques.rnea(td, &sample.q, &sample.qd, &sample.qdd, &mut sample.tau);
}

/// Largest limit ratio of a sample and which limit it is.
fn worst_ratio(sample: &Sample, limits: &Limits) -> (f64, Binding, usize) {
    let mut worst = (0.0, Binding::None, 0);
    for j in 0..sample.q.len() {
        let mut consider = |r: f64, b: Binding| {
            if r > worst.0 {
                worst = (r, b, j);
            }
        };
        consider(sample.qd[j].abs() / limits.velocity[j], Binding::Velocity);
        consider(
            sample.qdd[j].abs() / limits.acceleration[j],
            Binding::Acceleration,
        );
        if let Some(e) = &limits.effort {
            consider(sample.tau[j].abs() / e[j], Binding::Torque);
        }
        if let (Some(jerk), Some(v)) = (&limits.jerk, sample.qddd.get(j)) {
            consider(v.abs() / jerk[j], Binding::Jerk);
        }
    }
    worst
}

fn empty_sample(n: usize, jerk: bool) -> Sample {
    Sample {
        t_s: 0.0,
        q: vec![0.0; n],
        qd: vec![0.0; n],
        qdd: vec![0.0; n],
        qddd: if jerk { vec![0.0; n] } else { Vec::new() },
        tau: vec![0.0; n],
        tip_xyz_m: [0.0; 3],
        tip_quat_xyzw: [0.0, 0.0, 0.0, 1.0],
        min_distance_m: None,
    }
}

/// The time parameterisation of every piece, with how feasibility at the
/// sample times was reached.
pub struct Timing {
    pub profiles: Vec<PieceProfile>,
    /// Start time of each piece, s.
    pub offsets: Vec<f64>,
    pub duration: f64,
    pub grid_points: usize,
    pub feasibility: String,
    /// Largest limit ratio over the samples (<= 1 + FEASIBILITY_TOLERANCE
    /// unless the loop gave up).
    pub worst_ratio: f64,
    /// The samples of the last check: the trajectory.
    pub samples: Vec<Sample>,
    /// Wall time of that last sampling pass, ms.
    pub last_pass_ms: f64,
}

/// Sample times over `duration`: 0, dt, 2 dt, ... and the end.
pub fn sample_times(duration: f64, dt: f64) -> Vec<f64> {
    let n = (duration / dt).floor() as usize;
    let mut t: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
    if duration - t[n] > 1e-9 * dt.max(duration) {
        t.push(duration);
    } else {
        t[n] = duration;
    }
    t
}

/// Rounds in which violating intervals are bisected before limits are
/// tightened locally.
const BISECT_ROUNDS: usize = 4;
const MAX_ROUNDS: usize = 40;

/// TOPP-RA on every piece, then refinement until every sample at `dt`
/// meets every limit.
pub fn time_parameterise(
    chain: &Chain,
    path: &Path,
    limits: &Limits,
    torques: &Torques,
    options: &Options,
) -> Result<Timing, PlanError> {
    let effort = limits.effort.is_some();
    let mut states: Vec<PieceState> = Vec::with_capacity(path.pieces.len());
    let mut offset_s = 0.0;
    for piece in &path.pieces {
        let mut grid = topp::initial_grid(piece, options.max_step, options.chord_error);
        if limits.jerk.is_some() {
            grid = jerk::refine_ends(&grid);
        }
        let stations = topp::stations(piece, &grid, effort.then_some(torques));
        let scale = vec![1.0 - LP_MARGIN; stations.len()];
        let mids = topp::midpoints(piece, &stations);
        let profile = solve_piece(piece, &stations, &mids, limits, &scale, None)
            .map_err(|e| infeasible(e, offset_s))?;
        states.push(PieceState {
            stations,
            mids,
            scale,
            profile,
        });
        offset_s += piece.length();
    }
    let mut splits = 0usize;
    let mut tightened = 0usize;
    let mut rounds = 0usize;
    loop {
        // Check every sample; collect the intervals that overshoot.
        let offsets = piece_offsets(&states);
        let duration = offsets[offsets.len() - 1];
        let times = sample_times(duration, options.dt);
        let pass = Instant::now();
        let (samples, bad) = sample_pass(
            chain,
            path,
            &states,
            &offsets[..states.len()],
            &times,
            limits,
            torques,
        );
        let pass_ms = pass.elapsed().as_secs_f64() * 1e3;
        let worst_seen = samples
            .iter()
            .map(|s| worst_ratio(s, limits).0)
            .fold(0.0, f64::max);
        if bad.is_empty() || rounds >= MAX_ROUNDS {
            let what = if rounds == 0 {
                "no sample overshoots between grid points".to_string()
            } else {
                format!(
                    "{rounds} refinement round{}: {splits} interval{} bisected, {tightened} grid point limit{} tightened",
                    plural(rounds),
                    plural(splits),
                    plural(tightened)
                )
            };
            let timing = Timing {
                grid_points: states.iter().map(|s| s.stations.len()).sum(),
                profiles: states.into_iter().map(|s| s.profile).collect(),
                offsets,
                duration,
                feasibility: format!(
                    "{what}; largest limit ratio over the samples {worst_seen:.6}"
                ),
                worst_ratio: worst_seen,
                samples,
                last_pass_ms: pass_ms,
            };
            return Ok(timing);
        }
        rounds += 1;
        let bisect = rounds <= BISECT_ROUNDS;
        let mut by_piece: Vec<Vec<(usize, f64)>> = vec![Vec::new(); states.len()];
        for (piece, interval, ratio) in bad {
            by_piece[piece].push((interval, ratio));
        }
        let mut offset_s = 0.0;
        for (k, list) in by_piece.into_iter().enumerate() {
            let piece = &path.pieces[k];
            if !list.is_empty() {
                let st = &mut states[k];
                let mut intervals: Vec<(usize, f64)> = list;
                intervals.sort_by(|a, b| a.0.cmp(&b.0).then(b.1.total_cmp(&a.1)));
                intervals.dedup_by_key(|v| v.0);
                if bisect {
                    let mids: Vec<f64> = intervals
                        .iter()
                        .map(|&(i, _)| 0.5 * (st.stations[i].s + st.stations[i + 1].s))
                        .collect();
                    let new = topp::stations(piece, &mids, effort.then_some(torques));
                    // Insert from the back so indices stay valid.
                    for (&(i, _), station) in intervals.iter().zip(new).rev() {
                        let sc = st.scale[i].min(st.scale[i + 1]);
                        st.stations.insert(i + 1, station);
                        st.scale.insert(i + 1, sc);
                    }
                    splits += intervals.len();
                    st.mids = topp::midpoints(piece, &st.stations);
                } else {
                    for &(i, ratio) in &intervals {
                        let f = (1.0 - 1e-7) / ratio.max(1.0 + 1e-12);
                        for g in [i, i + 1] {
                            st.scale[g] *= f;
                        }
                        tightened += 2;
                    }
                }
                st.profile = solve_piece(
                    piece,
                    &st.stations,
                    &st.mids,
                    limits,
                    &st.scale,
                    Some(&st.profile),
                )
                .map_err(|e| infeasible(e, offset_s))?;
            }
            offset_s += piece.length();
        }
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}

fn infeasible(e: topp::ToppError, offset_s: f64) -> PlanError {
    let topp::ToppError::Infeasible { s } = e;
    PlanError::Infeasible(format!(
        "no motion along the path meets the limits at path parameter s = {:.4} (typically a torque limit below what gravity needs there; raise effort_scale)",
        offset_s + s
    ))
}

fn piece_offsets(states: &[PieceState]) -> Vec<f64> {
    let mut offsets = Vec::with_capacity(states.len() + 1);
    let mut t = 0.0;
    offsets.push(t);
    for s in states {
        t += s.profile.duration();
        offsets.push(t);
    }
    offsets
}

/// (piece, interval, limit ratio) of a sample above its limits.
type Overshoot = (usize, usize, f64);

/// Every sample at `times` (tip pose included), and (piece, interval,
/// ratio) of those above their limits.
#[allow(clippy::too_many_arguments)]
fn sample_pass(
    chain: &Chain,
    path: &Path,
    states: &[PieceState],
    offsets: &[f64],
    times: &[f64],
    limits: &Limits,
    torques: &Torques,
) -> (Vec<Sample>, Vec<Overshoot>) {
    use rayon::prelude::*;
    let n = path.pieces[0].dof();
    let jerk = limits.jerk.is_some();
    let (samples, bad): (Vec<Sample>, Vec<Option<Overshoot>>) = times
        .par_iter()
        .map_init(
            || (torques.data(), PathPoint::zeros(n), vec![0.0; n]),
            |(td, p, third), &t| {
                let k = piece_at(offsets, t);
                let state = states[k].profile.at(t - offsets[k]);
                let i = state.4;
                let mut sample = empty_sample(n, jerk);
                evaluate(
                    &path.pieces[k],
                    torques,
                    td,
                    (p, third),
                    (state.0, state.1, state.2, state.3),
                    &mut sample,
                );
                sample.t_s = t;
                let pose = chain.forward(&sample.q);
                sample.tip_xyz_m = pose.translation.vector.into();
                let c = UnitQuaternion::from_rotation_matrix(&pose.rotation)
                    .as_ref()
                    .coords;
                sample.tip_quat_xyzw = [c.x, c.y, c.z, c.w];
                let (r, _, _) = worst_ratio(&sample, limits);
                let bad = (r > 1.0 + FEASIBILITY_TOLERANCE).then_some((k, i, r));
                (sample, bad)
            },
        )
        .unzip();
    (samples, bad.into_iter().flatten().collect())
}

fn piece_at(offsets: &[f64], t: f64) -> usize {
    let last = offsets.len() - 1;
    match offsets.binary_search_by(|v| v.total_cmp(&t)) {
        Ok(i) => i.min(last),
        Err(i) => i.saturating_sub(1).min(last),
    }
}

/// Everything `plan` computed, ready to be written.
pub struct Plan {
    pub path: Path,
    pub timing: Timing,
    pub trajectory: Trajectory,
    pub limits: Limits,
    pub step_times: StepTimes,
}

/// Plans `waypoints` on `chain`: path, time parameterisation and the
/// resampled trajectory with torques and tip poses (no collision or
/// workspace checks: [`check`] adds those).
pub fn plan(
    model: &Model,
    chain: &Chain,
    waypoints: &Waypoints,
    moveit: Option<&MoveitLimits>,
    options: &Options,
) -> Result<Plan, PlanError> {
    if !(options.dt > 0.0 && options.dt.is_finite()) {
        return Err(PlanError::Limits(format!(
            "--dt must be a positive time step in s, not {}",
            options.dt
        )));
    }
    let start = Instant::now();
    let limits = resolve_limits(model, chain, waypoints, moveit)?;
    let dynamics = dynamics_of(model, chain, waypoints, options)?;
    let nodes = nodes(model, chain, waypoints, options.seed)?;
    let path = pieces(&nodes);
    if path.pieces.is_empty() {
        return Err(waypoints
            .error(
                0,
                "every waypoint is the same configuration: there is no path".into(),
            )
            .into());
    }
    let path_ms = start.elapsed().as_secs_f64() * 1e3;
    let mut plan = parameterise(model, chain, path, limits, &dynamics, options)?;
    plan.step_times.path_ms = path_ms;
    Ok(plan)
}

/// The dynamics with the payload of the options (or else the waypoint file).
fn dynamics_of(
    model: &Model,
    chain: &Chain,
    waypoints: &Waypoints,
    options: &Options,
) -> Result<Dynamics, PlanError> {
    let payload = options.payload.or_else(|| {
        waypoints.file.payload.as_ref().map(|p| Payload {
            link: chain.tip_link,
            mass: p.mass_kg,
            com: p.com_m.into(),
            inertia: nalgebra::Matrix3::zeros(),
        })
    });
    Ok(Dynamics::new(
        model,
        &DynamicsOptions {
            payload,
            ..DynamicsOptions::default()
        },
    )?)
}

/// Time parameterisation and sampling of a given path.
fn parameterise(
    model: &Model,
    chain: &Chain,
    path: Path,
    limits: Limits,
    dynamics: &Dynamics,
    options: &Options,
) -> Result<Plan, PlanError> {
    let q_rest = rest_configuration(model);
    let torques = Torques {
        dynamics,
        coordinates: &chain.coordinates,
        q_rest: &q_rest,
    };
    let t1 = Instant::now();
    let mut timing = time_parameterise(chain, &path, &limits, &torques, options)?;
    let resample_ms = timing.last_pass_ms;
    let parameterisation_ms = t1.elapsed().as_secs_f64() * 1e3 - resample_ms;
    let trajectory = Trajectory {
        joints: chain
            .coordinate_names(model)
            .into_iter()
            .map(String::from)
            .collect(),
        dt_s: options.dt,
        samples: std::mem::take(&mut timing.samples),
    };
    Ok(Plan {
        path,
        timing,
        trajectory,
        limits,
        step_times: StepTimes {
            path_ms: 0.0,
            parameterisation_ms,
            resample_ms,
            collision_ms: 0.0,
            workspace_ms: 0.0,
        },
    })
}

/// The configuration the coordinates outside the chain are held at: each
/// coordinate's [`values::neutral`] value, as every command holds a joint
/// given no value.
pub fn rest_configuration(model: &Model) -> Vec<f64> {
    (0..model.nq()).map(|k| values::neutral(model, k)).collect()
}

/// The workspace region a plan's tip samples are checked against.
#[derive(Debug, Clone)]
pub enum RegionSpec {
    /// Not checked.
    None,
    /// The hull of this many workspace samples (seeded): `workspace`'s
    /// hull, computed in-process.
    Sampled {
        samples: u64,
        seed: u64,
    },
    Given(check::Region),
}

/// How the collision pairs are chosen.
#[derive(Debug, Clone)]
pub enum PairSpec {
    /// Adjacent pairs off, plus pairs always or never in contact over this
    /// many random configurations (as `collide` does).
    Sampled { samples: usize, seed: u64 },
    /// Link pairs to disable (indices), adjacent ones added.
    Given(Vec<(usize, usize)>),
}

/// Everything besides the robot and the waypoints that a full plan needs.
pub struct Checks<'a> {
    pub scene: Option<&'a crate::collision::scene::Scene>,
    pub pairs: PairSpec,
    pub region: RegionSpec,
    pub cri_distance_m: f64,
    /// Filled in by the caller: robot name, SHA-256 of the URDF, scene and
    /// limits files. The rest is filled here.
    pub provenance: check::Provenance,
}

/// A plan with its checks.
pub struct Outcome {
    pub plan: Plan,
    pub summary: Summary,
    /// Notes worth printing (e.g. no collision geometry).
    pub notes: Vec<String>,
}

/// The whole `plan` command as a library call: [`plan`], then clearance,
/// workspace region, collision risk index and takt.
pub fn run(
    model: &Model,
    chain: &Chain,
    waypoints: &Waypoints,
    moveit: Option<&MoveitLimits>,
    options: &Options,
    checks: &Checks,
) -> Result<Outcome, PlanError> {
    use crate::collision::{CollisionModel, CollisionOptions, acm};
    let mut plan = plan(model, chain, waypoints, moveit, options)?;
    let mut notes = Vec::new();
    let t = Instant::now();
    let q_rest = rest_configuration(model);
    let cm = match CollisionModel::new(model, checks.scene, &CollisionOptions::default()) {
        Ok(mut cm) => {
            let disabled = match &checks.pairs {
                PairSpec::Sampled { samples, seed } => {
                    acm::compute(model, &cm, *samples, *seed).link_pairs(model)
                }
                PairSpec::Given(pairs) => {
                    let mut p = pairs.clone();
                    p.extend(acm::adjacent_pairs(model, &cm));
                    p
                }
            };
            cm.disable(&disabled);
            notes.extend(cm.notes.iter().cloned());
            // Link pairs already overlapping at the start (where the robot
            // stands) overlap because of their collision geometry, not the
            // motion: MoveIt's setup assistant disables them as "default".
            let mut data = crate::collision::CollisionData::new(model, &cm);
            let mut q = q_rest.clone();
            for (k, &c) in chain.coordinates.iter().enumerate() {
                q[c] = plan.trajectory.samples[0].q[k];
            }
            cm.update(model, &mut data, &q);
            let overlapping: Vec<(usize, usize)> = cm
                .within(&mut data, crate::collision::Pairs::SelfOnly, 0.0)
                .iter()
                .filter_map(|p| match (p.a, p.b) {
                    (crate::collision::Owner::Link(a), crate::collision::Owner::Link(b)) => {
                        Some((a, b))
                    }
                    _ => None,
                })
                .collect();
            if !overlapping.is_empty() {
                let names: Vec<String> = overlapping
                    .iter()
                    .map(|&(a, b)| format!("{} - {}", model.links[a].name, model.links[b].name))
                    .collect();
                notes.push(format!(
                    "not checked: link pairs already in contact at the first waypoint (their collision geometry overlaps): {}",
                    names.join(", ")
                ));
                let mut all = disabled;
                all.extend(overlapping);
                cm.disable(&all);
            }
            Some(cm)
        }
        Err(e) => {
            notes.push(format!("no clearance check: {e}"));
            None
        }
    };
    let clearance_of = |plan: &mut Plan| match &cm {
        Some(cm) => check::clearance(model, chain, cm, &q_rest, &mut plan.trajectory),
        None => vec![None; plan.trajectory.samples.len()],
    };
    let mut proximity = clearance_of(&mut plan);
    let margin = waypoints.file.safety_margin_m;
    let too_close =
        |p: &[Option<crate::collision::Proximity>]| p.iter().flatten().any(|p| p.distance < margin);
    let mut repaired = false;
    if let Some(cm_ref) = cm.as_ref().filter(|_| too_close(&proximity)) {
        if chain.dof() > 6 {
            let outcome = match repair::repair(model, chain, cm_ref, &q_rest, &plan.path, margin) {
                Some(path) => {
                    let dynamics = dynamics_of(model, chain, waypoints, options)?;
                    let mut fixed =
                        parameterise(model, chain, path, plan.limits.clone(), &dynamics, options)?;
                    fixed.step_times.path_ms = plan.step_times.path_ms;
                    let p = clearance_of(&mut fixed);
                    if too_close(&p) {
                        Err("the repaired path still comes too close")
                    } else {
                        Ok((fixed, p))
                    }
                }
                None => Err("some configuration cannot reach the margin in the null space"),
            };
            match outcome {
                Ok((fixed, p)) => {
                    plan = fixed;
                    proximity = p;
                    repaired = true;
                    notes.push(format!(
                        "clearance repaired: the path was moved in the null space of the tip task to keep {margin} m"
                    ));
                }
                Err(why) => notes.push(format!("clearance not repaired: {why}")),
            }
        } else {
            notes.push(format!(
                "clearance not repaired: the chain has {} coordinates, no null space for a 6-D tip task",
                chain.dof()
            ));
        }
    }
    plan.step_times.collision_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let cell = checks.scene.and_then(|s| s.cell).map(|c| {
        let mut tree = crate::kinematics::TreeData::new(model);
        crate::kinematics::forward_kinematics(model, &mut tree, &q_rest);
        let root_from_base = crate::kinematics::world_from_link(model, &tree, chain.base_link)
            .unwrap_or_else(Transform::identity);
        check::Region::Cell {
            min: c.min,
            max: c.max,
            root_from_base,
            name: "scene's work cell".into(),
        }
    });
    let region = match &checks.region {
        _ if cell.is_some() => cell,
        RegionSpec::None => None,
        RegionSpec::Given(r) => Some(r.clone()),
        RegionSpec::Sampled { samples, seed } => {
            let ws_options = crate::workspace::Options {
                samples: *samples,
                seed: *seed,
                ..crate::workspace::Options::default()
            };
            match crate::workspace::analyse(chain, &ws_options, &mut crate::workspace::Silent) {
                Ok(ws) => {
                    let r = check::Region::from_hull(
                        &ws.hull,
                        format!("workspace hull of {samples} samples (seed {seed})"),
                    );
                    if r.is_none() {
                        notes.push("the workspace is flat: no workspace region check".into());
                    }
                    r
                }
                Err(e) => {
                    notes.push(format!("no workspace region check: {e}"));
                    None
                }
            }
        }
    };
    plan.step_times.workspace_ms = t.elapsed().as_secs_f64() * 1e3;
    let f = &waypoints.file;
    let provenance = check::Provenance {
        waypoints_sha256: crate::located::sha256_hex(waypoints.source.text().as_bytes()),
        waypoints: f.waypoints.len(),
        velocity_scale: f.velocity_scale,
        effort_scale: f.effort_scale,
        jerk_scale: f.jerk_scale,
        safety_margin_m: f.safety_margin_m,
        cri_distance_m: checks.cri_distance_m,
        takt_s: f.takt_s,
        ..checks.provenance.clone()
    };
    let mut summary = check::summarize(
        model,
        chain,
        cm.as_ref(),
        &plan.trajectory,
        &proximity,
        &plan.timing,
        &plan.limits,
        region.as_ref(),
        &provenance,
    );
    summary.repaired = repaired;
    let st = plan.step_times;
    summary.step_times = st;
    summary.compute_time_ms = st.path_ms + st.parameterisation_ms + st.resample_ms;
    Ok(Outcome {
        plan,
        summary,
        notes,
    })
}
