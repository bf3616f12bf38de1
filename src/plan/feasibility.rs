//! The time parameterisation of every piece and the feasibility loop: TOPP-RA
//! (or its jerk-limited refinement) per piece, then a sampling pass at `dt`
//! that checks every limit at every sample, bisecting (then tightening) the
//! grid intervals where a sample between grid points overshoots.

use std::time::Instant;

use nalgebra::UnitQuaternion;

use super::path::{Path, PathPoint, Spline};
use super::topp::{self, Limits, Profile, Station, Torques};
use super::{Binding, FEASIBILITY_TOLERANCE, LP_MARGIN, Options, PlanError, Sample, jerk};
use crate::kinematics::Chain;

/// One piece's time parameterisation.
#[derive(Debug, Clone, PartialEq)]
pub enum PieceProfile {
    /// Second order (TOPP-RA): s̈ constant on each grid interval.
    Second(Profile),
    /// Jerk-limited: s̈ runs from its value at one grid point to the next
    /// with the time elapsed across the interval (see `jerk::Basis`), so it
    /// is continuous in time.
    Third(jerk::Profile),
}

impl PieceProfile {
    /// Time the piece takes, s.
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
    /// The profile of each piece, in path order.
    pub profiles: Vec<PieceProfile>,
    /// Start time of each piece, s.
    pub offsets: Vec<f64>,
    /// Total duration, s.
    pub duration: f64,
    /// Path grid points over all pieces.
    pub grid_points: usize,
    /// How feasibility between grid points was reached, in words.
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
