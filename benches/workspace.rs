//! Whole-process wall time of `urdf-tool workspace` on the panda
//! (panda_link0 -> panda_link8): hull + binary STL + voxel grid + JSON,
//! the release binary run as a user runs it. Prints medians over repeated
//! runs, the time split the tool reports on stderr, the scaling in the
//! sample count and the speed-up from one to two threads.
//!
//! The machine may be shared (builds, other benchmarks): each run waits
//! for idle processors, and a run during which other processes used the
//! processor (from `/proc/stat`, less the tool's own time) is dropped and
//! counted, so the medians are of runs that had the machine to themselves.
//!
//! Run with `cargo bench --bench workspace` (release profile). Needs
//! `../shared/robots`; says so and stops when it is absent.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

mod common;
use common::{children_jiffies, cpu_jiffies, wait_for_idle};

const RUNS: usize = 11;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The numbers of the tool's "time: ..." stderr line, by label.
fn split(stderr: &str) -> Vec<(String, f64)> {
    let Some(line) = stderr.lines().find(|l| l.starts_with("time: ")) else {
        return Vec::new();
    };
    let labels = [
        ("s wall", "tool total"),
        ("load", "load"),
        ("sampling pass", "sampling pass (wall)"),
        ("hull builds", "hull builds"),
        ("finish", "finish"),
        ("write", "write"),
        ("thread-seconds: sampling", "sampling (thread-s)"),
        ("dexterity", "dexterity (thread-s)"),
        ("voxels", "voxels (thread-s)"),
        ("hull filter", "hull filter (thread-s)"),
    ];
    let mut out = Vec::new();
    for (key, name) in labels {
        let value = if key == "s wall" {
            line["time: ".len()..].split_whitespace().next()
        } else {
            line.find(&format!("{key} "))
                .and_then(|at| line[at + key.len() + 1..].split_whitespace().next())
        };
        if let Some(v) = value.and_then(|v| v.trim_end_matches([',', ';']).parse().ok()) {
            out.push((name.to_string(), v));
        }
    }
    out
}

struct Run {
    wall_s: f64,
    split: Vec<(String, f64)>,
    /// Other processes used the processor during the run.
    contended: bool,
}

fn run(tool: &Path, urdf: &Path, out: &Path, samples: u64, threads: usize) -> Run {
    wait_for_idle();
    let before = cpu_jiffies().zip(children_jiffies());
    let started = Instant::now();
    let output = Command::new(tool)
        .arg("workspace")
        .arg(urdf)
        .args(["--base", "panda_link0", "--tip", "panda_link8"])
        .args(["--samples", &samples.to_string(), "--seed", "12345"])
        .args(["--threads", &threads.to_string(), "--format", "json"])
        .arg("--stl")
        .arg(out.join("hull.stl"))
        .arg("--json")
        .arg(out.join("summary.json"))
        .output()
        .expect("run urdf-tool");
    let wall_s = started.elapsed().as_secs_f64();
    assert!(
        output.status.success(),
        "urdf-tool failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    // Busy time that was not the tool's: above 3 jiffies (30 ms at the
    // usual 100 Hz) or 5 % of the window, the run shared the machine.
    let contended = match (before, cpu_jiffies().zip(children_jiffies())) {
        (Some(((b0, t0), c0)), Some(((b1, t1), c1))) => {
            let others = (b1 - b0).saturating_sub(c1 - c0);
            others > 3 && others * 20 > t1 - t0
        }
        _ => false,
    };
    Run {
        wall_s,
        split: split(&String::from_utf8_lossy(&output.stderr)),
        contended,
    }
}

/// `runs` runs that had the machine to themselves (at most 3 x `runs`
/// attempts; contended runs are counted and dropped).
fn series(
    tool: &Path,
    urdf: &Path,
    out: &Path,
    samples: u64,
    threads: usize,
    runs: usize,
) -> (Vec<Run>, usize) {
    // One unmeasured run warms the page cache.
    run(tool, urdf, out, samples, threads);
    let mut kept = Vec::new();
    let mut dropped = 0;
    for _ in 0..3 * runs {
        let r = run(tool, urdf, out, samples, threads);
        if r.contended {
            dropped += 1;
        } else {
            kept.push(r);
        }
        if kept.len() == runs {
            break;
        }
    }
    if kept.is_empty() {
        eprintln!(
            "every run shared the machine with other processes: timings are not representative"
        );
    }
    (kept, dropped)
}

fn main() {
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots/panda/panda.urdf");
    if !urdf.is_file() {
        eprintln!("skipped: {} is absent", urdf.display());
        return;
    }
    // A private copy of the binary: a build in a shared target folder
    // cannot swap it mid-benchmark.
    let dir = tempfile::tempdir().expect("temporary folder");
    let tool: PathBuf = dir.path().join("urdf-tool");
    std::fs::copy(env!("CARGO_BIN_EXE_urdf-tool"), &tool).expect("copy the binary");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("panda, hull + binary STL + voxels (2 cm) + JSON, whole process, {cores} cores");

    let (runs, dropped) = series(&tool, &urdf, dir.path(), 1_000_000, cores, RUNS);
    if runs.is_empty() {
        return;
    }
    let walls: Vec<f64> = runs.iter().map(|r| r.wall_s).collect();
    println!(
        "1e6 samples, {cores} threads: median {:.4} s wall over {} runs (min {:.4}, max {:.4}; runs dropped because other processes were busy: {dropped})",
        median(walls.clone()),
        runs.len(),
        walls.iter().copied().fold(f64::INFINITY, f64::min),
        walls.iter().copied().fold(0.0, f64::max)
    );
    println!("  time split reported by the tool (medians):");
    for (k, (name, _)) in runs[0].split.iter().enumerate() {
        let values: Vec<f64> = runs
            .iter()
            .filter_map(|r| r.split.get(k).map(|s| s.1))
            .collect();
        println!("    {name:<24} {:.4} s", median(values));
    }

    println!("scaling in the sample count ({cores} threads, medians of up to 5):");
    for samples in [250_000u64, 500_000, 1_000_000, 2_000_000] {
        let (runs, _) = series(&tool, &urdf, dir.path(), samples, cores, 5);
        if runs.is_empty() {
            continue;
        }
        let t = median(runs.iter().map(|r| r.wall_s).collect());
        println!(
            "  {samples:>9} samples: {t:.4} s wall, {:.3} us per sample",
            t * 1e6 / samples as f64
        );
    }

    let (one, _) = series(&tool, &urdf, dir.path(), 1_000_000, 1, 5);
    if !one.is_empty() {
        let (t1, tn) = (
            median(one.iter().map(|r| r.wall_s).collect()),
            median(walls),
        );
        println!(
            "1e6 samples, 1 thread: median {t1:.4} s wall; speed-up with {cores} threads: {:.2}x",
            t1 / tn
        );
    }
}
