//! The FK/IK round trip: random configurations in the chain's limits, FK to
//! a target pose, IK from a random start, and an independent FK check of the
//! answer.
//!
//! Sample `i` draws all its numbers from `Rng::stream(seed, i)`, so the
//! samples and verdicts are the same at any thread count and machine load:
//! IK stops on a restart cap, never on a clock (only the measured times
//! differ from run to run).
//!
//! A sample IK misses is retried before it counts ([`RETRIES`] more
//! attempts, each from its own random stream with [`RETRY_RESTART_FACTOR`]
//! times the restarts). One that still fails is then solved from next to
//! its own configuration ([`NEAR_START_OFFSET`] away): when that reaches the
//! target, the solver missed a reachable pose (a search failure, not the
//! model's); when even that does not, or FK overflowed on the way (a
//! non-finite error), the model's kinematics cannot be resolved to the
//! tolerances there, and the failure points at the model.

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
    /// Median time a sample's IK solves took (with its retries), µs (0
    /// with no samples).
    pub median_ik_time_us: f64,
    /// Longest time an IK solve took, µs (0 with no samples).
    pub max_ik_time_us: f64,
    /// The configuration whose target was worst reached (rad or m, chain order).
    pub worst_q: Vec<f64>,
    /// Samples that passed only on a retry.
    pub retried: usize,
    /// Failed samples whose target IK reached when started next to the
    /// sampled configuration: the search missed, the model is not at fault.
    pub search_failures: usize,
    /// Failed samples whose target IK did not reach even when started next
    /// to the sampled configuration: the failure points at the model.
    pub model_failures: usize,
    /// Of the model failures, the largest position and rotation errors
    /// left by the start next to the configuration, m and rad (0 without;
    /// not finite where FK overflowed).
    pub near_start_error: (f64, f64),
    /// The seed the samples were drawn from.
    pub seed: u64,
}

/// Extra attempts a failed sample gets before it counts.
pub const RETRIES: u64 = 3;
/// Restarts of a retry, as a multiple of `max_restarts` (at least 1).
pub const RETRY_RESTART_FACTOR: usize = 4;
/// How far from the sampled configuration the last check starts, in each
/// coordinate (rad or m, alternating sign, kept in the limits).
pub const NEAR_START_OFFSET: f64 = 1e-3;

/// Why a sample failed, after its retries.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Failure {
    /// Reached from next to the sampled configuration.
    Search,
    /// Not reached even from there, or FK overflowed (a non-finite error):
    /// position and rotation error left.
    Model(f64, f64),
}

struct Sample {
    q: Vec<f64>,
    passed: bool,
    retried: bool,
    failure: Option<Failure>,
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
    let retry_ik = IkOptions {
        max_restarts: options.max_restarts.max(1) * RETRY_RESTART_FACTOR,
        ..ik.clone()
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
                let mut attempt =
                    check(chain, solver, &target, &start, rng.next_u64(), &ik, options);
                let mut retried = false;
                let mut time_us = attempt.time_us;
                for k in 1..=RETRIES {
                    if attempt.passed {
                        break;
                    }
                    // Its own stream: indices above any sample count.
                    let mut rng = Rng::stream(options.seed, (k << 48) | i as u64);
                    let start = chain.random_q(&mut rng);
                    attempt = check(
                        chain,
                        solver,
                        &target,
                        &start,
                        rng.next_u64(),
                        &retry_ik,
                        options,
                    );
                    time_us += attempt.time_us;
                    retried = true;
                }
                let failure = (!attempt.passed).then(|| {
                    // FK that overflows is the model's numbers, wherever IK starts.
                    if !(attempt.position_error.is_finite() && attempt.rotation_error.is_finite()) {
                        return Failure::Model(attempt.position_error, attempt.rotation_error);
                    }
                    let near = near_start(chain, &q);
                    let local = check(chain, solver, &target, &near, 0, &retry_ik, options);
                    if local.passed {
                        Failure::Search
                    } else {
                        Failure::Model(local.position_error, local.rotation_error)
                    }
                });
                Sample {
                    passed: attempt.passed,
                    retried: retried && attempt.passed,
                    failure,
                    q,
                    position_error: attempt.position_error,
                    rotation_error: attempt.rotation_error,
                    time_us,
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
        retried: samples.iter().filter(|s| s.retried).count(),
        search_failures: samples
            .iter()
            .filter(|s| s.failure == Some(Failure::Search))
            .count(),
        model_failures: samples
            .iter()
            .filter(|s| matches!(s.failure, Some(Failure::Model(..))))
            .count(),
        near_start_error: samples
            .iter()
            .fold((0.0, 0.0), |(p, r), s| match s.failure {
                Some(Failure::Model(sp, sr)) => (f64::max(p, sp), f64::max(r, sr)),
                _ => (p, r),
            }),
        seed: options.seed,
    }
}

/// One IK attempt on `target` from `start`, checked by an independent FK
/// of the answer.
fn check(
    chain: &Chain,
    solver: &mut IkSolver<'_>,
    target: &crate::model::Transform,
    start: &[f64],
    seed: u64,
    ik: &IkOptions,
    options: &RoundTripOptions,
) -> Attempt {
    let r = solver.solve(target, start, seed, ik);
    let reached = chain.forward(&r.q);
    let position_error = (reached.translation.vector - target.translation.vector).norm();
    let rotation_error = rotation_angle((reached.rotation.inverse() * target.rotation).matrix());
    let within =
        r.q.iter()
            .enumerate()
            .all(|(k, v)| !chain.bounded[k] || (chain.lower[k] <= *v && *v <= chain.upper[k]));
    Attempt {
        passed: r.converged
            && within
            && position_error <= options.position_tolerance
            && rotation_error <= options.rotation_tolerance,
        position_error,
        rotation_error,
        time_us: r.time_us,
    }
}

struct Attempt {
    passed: bool,
    position_error: f64,
    rotation_error: f64,
    time_us: f64,
}

/// `q` moved [`NEAR_START_OFFSET`] in each coordinate, alternating in sign,
/// and kept in the limits.
fn near_start(chain: &Chain, q: &[f64]) -> Vec<f64> {
    q.iter()
        .enumerate()
        .map(|(k, &v)| {
            let step = if k % 2 == 0 {
                NEAR_START_OFFSET
            } else {
                -NEAR_START_OFFSET
            };
            let moved = v + step;
            if chain.bounded[k] {
                // max/min, not clamp: an inverted range (an error of its own)
                // must not panic here.
                moved.max(chain.lower[k]).min(chain.upper[k])
            } else {
                moved
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{BuildOptions, Document, Model};
    use crate::source::Source;

    /// A first joint (`kind`, axis x for a prismatic one and z for a
    /// revolute one, range 0..`range`) then a revolute one whose origin is
    /// `reach_m` out along x.
    fn chain(kind: &str, range: f64, reach_m: f64) -> (Model, Chain) {
        let axis = if kind == "prismatic" {
            "1 0 0"
        } else {
            "0 0 1"
        };
        let text = format!(
            "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>\
             <joint name=\"slide\" type=\"{kind}\"><parent link=\"a\"/><child link=\"b\"/>\
             <axis xyz=\"{axis}\"/><limit lower=\"0\" upper=\"{range}\" effort=\"1\" velocity=\"1\"/></joint>\
             <joint name=\"turn\" type=\"revolute\"><origin xyz=\"{reach_m} 0 0.2\"/><parent link=\"b\"/><child link=\"c\"/>\
             <axis xyz=\"0 0 1\"/><limit lower=\"-1.5\" upper=\"1.5\" effort=\"1\" velocity=\"1\"/></joint></robot>"
        );
        let doc = Document::parse(Source::new(std::path::Path::new("r.urdf"), text)).unwrap();
        let model = Model::build(&doc, &BuildOptions::default()).unwrap();
        let chain = Chain::select(&model, None, None).unwrap();
        (model, chain)
    }

    fn report(chain: &Chain, max_restarts: usize) -> RoundTripReport {
        let options = RoundTripOptions {
            samples: 8,
            max_restarts,
            ..RoundTripOptions::default()
        };
        run(
            chain,
            vec!["slide".into(), "turn".into()],
            "a",
            "c",
            &options,
        )
    }

    #[test]
    fn a_sample_reachable_from_next_to_its_configuration_is_the_searchs_failure() {
        // 100 km of stroke: random starts are far from the answer, yet the
        // pose is reachable, so the model is not at fault.
        let (_, chain) = chain("prismatic", 1e5, 0.3);
        let r = report(&chain, 0);
        let failed = r.samples - r.passed;
        assert!(failed > 0, "the search must miss some: {r:?}");
        assert_eq!((r.search_failures, r.model_failures), (failed, 0), "{r:?}");
    }

    #[test]
    fn a_scale_float_arithmetic_cannot_resolve_is_the_models_failure() {
        // A 1e12 m lever: one ulp of the first angle moves the far joint
        // 2e-4 m, beyond the 1e-5 m tolerance, from any start.
        let (_, chain) = chain("revolute", 1.5, 1e12);
        let r = report(&chain, 0);
        assert!(r.model_failures > 0, "{r:?}");
        assert!(
            r.near_start_error.0 > 0.0 || r.near_start_error.1 > 0.0,
            "{r:?}"
        );
    }

    #[test]
    fn retries_rescue_what_one_attempt_misses_and_a_sound_arm_passes() {
        let (_, chain) = chain("prismatic", 0.5, 0.3);
        let r = report(&chain, 0);
        assert_eq!(r.passed, r.samples, "{r:?}");
        assert_eq!((r.search_failures, r.model_failures), (0, 0));
        // The same seed gives the same verdicts and counts.
        let again = report(&chain, 0);
        assert_eq!((again.passed, again.retried), (r.passed, r.retried));
    }
}
