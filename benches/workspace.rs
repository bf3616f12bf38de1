//! Whole-process wall time of `urdf-tool workspace` on the panda
//! (panda_link0 -> panda_link8): hull + binary STL + voxel grid + JSON,
//! the release binary run as a user runs it. Prints medians over repeated
//! runs, the time split the tool reports on stderr, the scaling in the
//! sample count and the speed-up from one to two threads.
//!
//! Run with `cargo bench --bench workspace` (release profile). Needs
//! `../shared/robots`; says so and stops when it is absent.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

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
}

fn run(tool: &Path, urdf: &Path, out: &Path, samples: u64, threads: usize) -> Run {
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
    Run {
        wall_s,
        split: split(&String::from_utf8_lossy(&output.stderr)),
    }
}

fn series(
    tool: &Path,
    urdf: &Path,
    out: &Path,
    samples: u64,
    threads: usize,
    runs: usize,
) -> Vec<Run> {
    // One unmeasured run warms the page cache.
    run(tool, urdf, out, samples, threads);
    (0..runs)
        .map(|_| run(tool, urdf, out, samples, threads))
        .collect()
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

    let runs = series(&tool, &urdf, dir.path(), 1_000_000, cores, RUNS);
    let walls: Vec<f64> = runs.iter().map(|r| r.wall_s).collect();
    println!(
        "1e6 samples, {cores} threads: median {:.4} s wall over {RUNS} runs (min {:.4}, max {:.4})",
        median(walls.clone()),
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

    println!("scaling in the sample count ({cores} threads, medians of 5):");
    for samples in [250_000u64, 500_000, 1_000_000, 2_000_000] {
        let walls: Vec<f64> = series(&tool, &urdf, dir.path(), samples, cores, 5)
            .iter()
            .map(|r| r.wall_s)
            .collect();
        let t = median(walls);
        println!(
            "  {samples:>9} samples: {t:.4} s wall, {:.3} us per sample",
            t * 1e6 / samples as f64
        );
    }

    let one: Vec<f64> = series(&tool, &urdf, dir.path(), 1_000_000, 1, 5)
        .iter()
        .map(|r| r.wall_s)
        .collect();
    let (t1, tn) = (median(one), median(walls));
    println!(
        "1e6 samples, 1 thread: median {t1:.4} s wall; speed-up with {cores} threads: {:.2}x",
        t1 / tn
    );
}
