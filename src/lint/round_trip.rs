//! The FK/IK round trip: random configurations in the chain's limits, FK to
//! a target pose, IK from a random start, and an independent FK check of the
//! answer.
//!
//! Sample `i` draws all its numbers from `Rng::stream(seed, i)`, so the
//! samples and verdicts are the same at any thread count and machine load:
//! IK stops on a restart cap, never on a clock (only the measured times
//! differ from run to run).

use rayon::prelude::*;
use serde::Serialize;

use crate::kinematics::ik::{DEFAULT_MAX_RESTARTS, IkOptions, IkSolver};
use crate::kinematics::{Chain, rotation_angle};
use crate::rng::Rng;

/// How to run the round trip.
#[derive(Debug, Clone)]
pub struct RoundTripOptions {
    /// How many random configurations to try.
    pub samples: usize,
    /// The seed every sample's random stream is drawn from.
    pub seed: u64,
    /// Largest position error a sample may have and pass (also the IK
    /// tolerance), m.
    pub position_tolerance: f64,
    /// Largest rotation error a sample may have and pass (also the IK
    /// tolerance), rad.
    pub rotation_tolerance: f64,
    /// Most IK restarts per sample (see [`IkOptions::max_restarts`]).
    pub max_restarts: usize,
}

impl Default for RoundTripOptions {
    fn default() -> Self {
        Self {
            samples: 100,
            seed: 0,
            position_tolerance: 1e-5,
            rotation_tolerance: 1e-5,
            max_restarts: DEFAULT_MAX_RESTARTS,
        }
    }
}

/// Results of one chain's round trip.
#[derive(Debug, Clone, Serialize)]
pub struct RoundTripReport {
    /// The chain's base link.
    pub base: String,
    /// The chain's tip link.
    pub tip: String,
    /// The joints of the chain's coordinates, by name, in chain order.
    pub joints: Vec<String>,
    /// How many samples were run.
    pub samples: usize,
    /// How many passed: IK converged, within the joint limits, and the tip
    /// reached the target within both tolerances.
    pub passed: usize,
    /// Largest distance between the reached and target tip positions, m (0 with
    /// no samples).
    pub max_position_error_m: f64,
    /// Median of those distances, m (0 with no samples).
    pub median_position_error_m: f64,
    /// Largest angle between the reached and target tip orientations, rad (0
    /// with no samples).
    pub max_rotation_error_rad: f64,
    /// Median of those angles, rad (0 with no samples).
    pub median_rotation_error_rad: f64,
    /// Median time an IK solve took, µs (0 with no samples).
    pub median_ik_time_us: f64,
    /// Longest time an IK solve took, µs (0 with no samples).
    pub max_ik_time_us: f64,
    /// The configuration whose target was worst reached (rad or m, chain order).
    pub worst_q: Vec<f64>,
    /// The seed the samples were drawn from.
    pub seed: u64,
}

struct Sample {
    q: Vec<f64>,
    passed: bool,
    position_error: f64,
    rotation_error: f64,
    time_us: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Runs the round trip on `chain`; `joints` names its coordinates.
pub fn run(
    chain: &Chain,
    joints: Vec<String>,
    base: &str,
    tip: &str,
    options: &RoundTripOptions,
) -> RoundTripReport {
    let ik = IkOptions {
        position_tolerance: options.position_tolerance,
        rotation_tolerance: options.rotation_tolerance,
        max_restarts: options.max_restarts,
        ..IkOptions::default()
    };
    let samples: Vec<Sample> = (0..options.samples)
        .into_par_iter()
        .map_init(
            || IkSolver::new(chain),
            |solver, i| {
                let mut rng = Rng::stream(options.seed, i as u64);
                let q = chain.random_q(&mut rng);
                let target = chain.forward(&q);
                let start = chain.random_q(&mut rng);
                let r = solver.solve(&target, &start, rng.next_u64(), &ik);
                let reached = chain.forward(&r.q);
                let position_error =
                    (reached.translation.vector - target.translation.vector).norm();
                let rotation_error =
                    rotation_angle((reached.rotation.inverse() * target.rotation).matrix());
                let within = r.q.iter().enumerate().all(|(k, v)| {
                    !chain.bounded[k] || (chain.lower[k] <= *v && *v <= chain.upper[k])
                });
                Sample {
                    passed: r.converged
                        && within
                        && position_error <= options.position_tolerance
                        && rotation_error <= options.rotation_tolerance,
                    q,
                    position_error,
                    rotation_error,
                    time_us: r.time_us,
                }
            },
        )
        .collect();
    // Worst: a failed sample first, then the largest error relative to its tolerance.
    let badness = |s: &Sample| {
        (
            !s.passed,
            (s.position_error / options.position_tolerance)
                .max(s.rotation_error / options.rotation_tolerance),
        )
    };
    let worst = samples
        .iter()
        .max_by(|a, b| {
            let (fa, ea) = badness(a);
            let (fb, eb) = badness(b);
            fa.cmp(&fb).then(ea.total_cmp(&eb))
        })
        .map(|s| s.q.clone())
        .unwrap_or_default();
    let max = |f: fn(&Sample) -> f64| samples.iter().map(f).fold(0.0, f64::max);
    RoundTripReport {
        base: base.to_string(),
        tip: tip.to_string(),
        joints,
        samples: samples.len(),
        passed: samples.iter().filter(|s| s.passed).count(),
        max_position_error_m: max(|s| s.position_error),
        median_position_error_m: median(samples.iter().map(|s| s.position_error).collect()),
        max_rotation_error_rad: max(|s| s.rotation_error),
        median_rotation_error_rad: median(samples.iter().map(|s| s.rotation_error).collect()),
        median_ik_time_us: median(samples.iter().map(|s| s.time_us).collect()),
        max_ik_time_us: max(|s| s.time_us),
        worst_q: worst,
        seed: options.seed,
    }
}
