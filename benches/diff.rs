//! `diff` of two versions of the shared panda with 10 000 configurations
//! (the default): the library pipeline in-process (read both files, match,
//! compare, sample FK and gravity in both models, render markdown and
//! JSON) and the release binary as CI runs it. The target is a median of at
//! most 50 ms.
//!
//! The new version: joint 4's origin 1 mm further out, 0.5 kg on link 5,
//! the flange renamed, and the whole text re-indented.
//!
//! The machine may be shared: each run waits (a few seconds at most) for
//! idle processors, and a run during which other processes used the
//! processor (more than one jiffy, from `/proc/stat`, less our own time)
//! counts as contended. Wall medians are of the uncontended runs when there
//! are at least five, else of all runs (said so). Processor time is printed
//! beside (in-process: all threads, from schedstat; processes: the mean of
//! their jiffies, assuming 100 Hz): it hardly depends on the load.
//!
//! Run with `cargo bench --bench diff` (release profile). Needs
//! `../shared/robots`; says so and stops when it is absent.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use urdf_tool::diff::{self, Side, Spec};
use urdf_tool::model::BuildOptions;
use urdf_tool::packages::PackageResolver;
use urdf_tool::robot_file::OpenOptions;

mod common;
use common::{Window, children_jiffies, process_cpu_s, wait_for_idle_up_to};

const RUNS: usize = 31;
const TARGET_MS: f64 = 50.0;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The two files, in a temp folder beside a link to the meshes.
fn versions(dir: &Path, panda: &Path) -> (PathBuf, PathBuf) {
    std::os::unix::fs::symlink(panda.parent().unwrap().join("meshes"), dir.join("meshes")).unwrap();
    let text = std::fs::read_to_string(panda).unwrap();
    let old = dir.join("panda_old.urdf");
    std::fs::write(&old, &text).unwrap();
    let edited = text
        .replacen(
            "<origin rpy=\"1.5707963267948966 0 0\" xyz=\"0.0825 0 0\"/>",
            "<origin rpy=\"1.5707963267948966 0 0\" xyz=\"0.0835 0 0\"/>",
            1,
        )
        .replacen(
            "<mass value=\"1.225946\"/>",
            "<mass value=\"1.725946\"/>",
            1,
        )
        .replace("panda_link8", "panda_flange")
        .replace("    ", "  ");
    assert_ne!(edited, text);
    let new = dir.join("panda_new.urdf");
    std::fs::write(&new, edited).unwrap();
    (old, new)
}

/// One in-process run's times, ms.
struct Times {
    wall: f64,
    load: f64,
    compare: f64,
    cpu: f64,
}

fn library(old: &Path, new: &Path) -> Times {
    let cpu0 = process_cpu_s().unwrap_or(0.0);
    let start = Instant::now();
    let options = OpenOptions {
        build: BuildOptions {
            packages: PackageResolver::new(&[], false),
        },
        ..OpenOptions::default()
    };
    let a = Side::load(&Spec::File(old.to_path_buf()), u64::MAX, &options).unwrap();
    let b = Side::load(&Spec::File(new.to_path_buf()), u64::MAX, &options).unwrap();
    let loaded = start.elapsed().as_secs_f64();
    let d = diff::compare(&a, &b, &diff::Options::default()).unwrap();
    let compared = start.elapsed().as_secs_f64();
    let report = diff::render::Report {
        diff: &d,
        old: &a,
        new: &b,
        gate: None,
    };
    std::hint::black_box(diff::render::markdown(&report));
    std::hint::black_box(diff::json::to_json(&report).unwrap());
    let wall = start.elapsed().as_secs_f64();
    assert_eq!(d.impact.as_ref().unwrap().samples, 10_000);
    Times {
        wall: wall * 1e3,
        load: loaded * 1e3,
        compare: (compared - loaded) * 1e3,
        cpu: (process_cpu_s().unwrap_or(0.0) - cpu0) * 1e3,
    }
}

fn process(args: &[&str]) -> f64 {
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_urdf-tool"))
        .args(args)
        .output()
        .expect("run urdf-tool");
    let ms = start.elapsed().as_secs_f64() * 1e3;
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    ms
}

/// RUNS results of `f`, each with whether the machine was shared.
fn series<T>(mut f: impl FnMut() -> T) -> Vec<(T, bool)> {
    (0..RUNS)
        .map(|_| {
            wait_for_idle_up_to(Duration::from_secs(3));
            let window = Window::open();
            let r = f();
            (r, window.others().is_some_and(|j| j > 1))
        })
        .collect()
}

/// The median wall time and how it was taken.
fn wall_median(runs: &[(f64, bool)]) -> (f64, String) {
    let quiet: Vec<f64> = runs.iter().filter(|r| !r.1).map(|r| r.0).collect();
    if quiet.len() >= 5 {
        let n = quiet.len();
        (median(quiet), format!("{n} uncontended runs of {RUNS}"))
    } else {
        (
            median(runs.iter().map(|r| r.0).collect()),
            format!(
                "all {RUNS} runs: {} shared the machine with other processes",
                RUNS - quiet.len()
            ),
        )
    }
}

fn verdict(ms: f64) -> &'static str {
    if ms <= TARGET_MS {
        "within the 50 ms target"
    } else {
        "ABOVE the 50 ms target"
    }
}

fn main() {
    let panda = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots/panda/panda.urdf");
    if !panda.is_file() {
        eprintln!("skipped: {} is absent", panda.display());
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (old, new) = versions(dir.path(), &panda);
    println!(
        "diff of two panda versions, 10 000 configurations, {RUNS} runs each, release build, {} threads",
        rayon::current_num_threads()
    );
    library(&old, &new); // warm the page cache and the thread pool
    let runs = series(|| library(&old, &new));
    let walls: Vec<(f64, bool)> = runs.iter().map(|(t, c)| (t.wall, *c)).collect();
    let (wall, how) = wall_median(&walls);
    // The split from the same runs as the wall median.
    let quiet = runs.iter().filter(|r| !r.1).count() >= 5;
    let used: Vec<&Times> = runs
        .iter()
        .filter(|r| !quiet || !r.1)
        .map(|r| &r.0)
        .collect();
    let of = |f: fn(&Times) -> f64| median(used.iter().map(|t| f(t)).collect());
    println!("library: load both files, compare, sample, render markdown and JSON");
    println!(
        "  median {wall:.2} ms wall ({how}): {}; load {:.2} ms, compare and sample {:.2} ms; processor time {:.2} ms (all threads)",
        verdict(wall),
        of(|t| t.load),
        of(|t| t.compare),
        of(|t| t.cpu),
    );
    let (o, n) = (old.to_str().unwrap(), new.to_str().unwrap());
    for (name, args) in [
        (
            "process: urdf-tool diff OLD NEW --format markdown",
            vec!["diff", o, n, "--format", "markdown", "-q"],
        ),
        (
            "process: the same with --threads 1",
            vec!["diff", o, n, "--format", "markdown", "-q", "--threads", "1"],
        ),
    ] {
        process(&args);
        let before = children_jiffies();
        let runs = series(|| process(&args));
        let (ms, how) = wall_median(&runs);
        // Jiffies are 10 ms: summed over the runs, their mean is close.
        let cpu = before
            .zip(children_jiffies())
            .map(|(a, b)| (b - a) as f64 * 10.0 / RUNS as f64);
        println!(
            "{name}\n  median {ms:.2} ms wall ({how}): {}; processor time {} (mean over the runs)",
            verdict(ms),
            cpu.map_or("unknown".to_string(), |c| format!("{c:.1} ms"))
        );
    }
}
