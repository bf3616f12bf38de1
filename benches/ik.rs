//! IK success and time over 1000 random reachable targets per shared robot.
//!
//! Targets: q uniform in the chain's limits -> FK. Two seed modes: a random
//! configuration, and the joint-range midpoint. Tolerance 1e-5 m / 1e-5 rad,
//! the default restart cap (`IK_BENCH_MAX_RESTARTS` overrides it), solutions
//! within limits. The largest restart count any converged target needed is
//! what the default cap is chosen from. Run with `cargo bench --bench ik`.

use std::path::Path;

use urdf_tool::kinematics::Chain;
use urdf_tool::kinematics::ik::{IkOptions, IkSolver};
use urdf_tool::rng::Rng;
use urdf_tool::robot_file::{self, OpenOptions};

const ROBOTS: &[(&str, &str, &str, &str)] = &[
    ("ur5", "ur5.urdf", "base_link", "tool0"),
    ("ur5e", "ur5e.urdf", "base_link", "tool0"),
    ("panda", "panda.urdf", "panda_link0", "panda_link8"),
    ("xarm7", "xarm7.urdf", "link_base", "link_eef"),
    ("tiago", "tiago.urdf", "torso_lift_link", "arm_tool_link"),
];

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[i]
}

fn main() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots");
    if !shared.is_dir() {
        eprintln!("skipped: {} is absent", shared.display());
        return;
    }
    let n: usize = std::env::var("IK_BENCH_TARGETS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    let mut options = IkOptions::default();
    if let Some(cap) = std::env::var("IK_BENCH_MAX_RESTARTS")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        options.max_restarts = cap;
    }
    println!("restart cap {}", options.max_restarts);
    println!(
        "robot  seed      targets  success   median_us  mean_us  p99_us  max_us  mean_iterations  mean_restarts  max_restarts_converged"
    );
    let only = std::env::var("IK_BENCH_ROBOT").ok();
    for (name, file, base, tip) in ROBOTS {
        if only.as_deref().is_some_and(|o| o != *name) {
            continue;
        }
        let path = shared.join(name).join(file);
        let (_, model) = robot_file::load(&path, u64::MAX, &OpenOptions::default()).unwrap();
        let chain = Chain::select(&model, Some(base), Some(tip)).unwrap();
        let mut solver = IkSolver::new(&chain);
        for mode in ["random", "midpoint"] {
            let mut times = Vec::with_capacity(n);
            let mut ok = 0;
            let (mut iterations, mut restarts, mut most_restarts) = (0usize, 0usize, 0usize);
            for i in 0..n {
                let mut rng = Rng::stream(20261214, i as u64);
                let q: Vec<f64> = (0..chain.dof())
                    .map(|k| rng.uniform(chain.lower[k], chain.upper[k]))
                    .collect();
                let target = chain.forward(&q);
                let seed_q: Vec<f64> = if mode == "random" {
                    (0..chain.dof())
                        .map(|k| rng.uniform(chain.lower[k], chain.upper[k]))
                        .collect()
                } else {
                    chain.midpoint()
                };
                let r = solver.solve(&target, &seed_q, rng.next_u64(), &options);
                let within = r.q.iter().enumerate().all(|(k, v)| {
                    !chain.bounded[k] || (chain.lower[k] <= *v && *v <= chain.upper[k])
                });
                // Independent check of the result with FK.
                let reached = chain.forward(&r.q);
                let dp = (reached.translation.vector - target.translation.vector).norm();
                let dr = urdf_tool::kinematics::rotation_angle(
                    (reached.rotation.inverse() * target.rotation).matrix(),
                );
                if r.converged && within && dp <= 1e-5 && dr <= 1e-5 {
                    ok += 1;
                    most_restarts = most_restarts.max(r.restarts);
                }
                times.push(r.time_us);
                iterations += r.iterations;
                restarts += r.restarts;
            }
            let mean = times.iter().sum::<f64>() / n as f64;
            times.sort_by(f64::total_cmp);
            println!(
                "{name:<6} {mode:<9} {n:>7}  {:>6.2} %  {:>9.1}  {:>7.1}  {:>6.0}  {:>6.0}  {:>15.1}  {:>13.2}  {most_restarts:>22}",
                100.0 * ok as f64 / n as f64,
                percentile(&times, 0.5),
                mean,
                percentile(&times, 0.99),
                times[n - 1],
                iterations as f64 / n as f64,
                restarts as f64 / n as f64
            );
        }
    }
}
