//! `diff` of two versions of the shared panda with 10 000 configurations
//! (the default): the library pipeline in-process (read both files, match,
//! compare, sample FK, gravity and centre of mass in both models, render
//! markdown and JSON) and the release binary as CI runs it. Prints medians
//! over RUNS runs, on all cores and on one; the target is a median of at
//! most 50 ms.
//!
//! The new version: joint 4's origin 1 mm further out, 0.5 kg on link 5,
//! the flange renamed, and the whole text re-indented.
//!
//! Each run waits for idle processors; a run during which other processes
//! used the processor (more than one jiffy, from `/proc/stat`, less our
//! own time) is dropped and counted, so the medians are of runs that had
//! the machine to themselves.
//!
//! Run with `cargo bench --bench diff` (release profile). Needs
//! `../shared/robots`; says so and stops when it is absent.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use urdf_tool::diff::{self, Side, Spec};
use urdf_tool::model::PackageResolver;

mod common;
use common::{Window, wait_for_idle};

const RUNS: usize = 31;
const TARGET_MS: f64 = 50.0;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// RUNS uncontended results of `f` (at most 3 x RUNS attempts), and how
/// many were dropped.
fn series<T>(mut f: impl FnMut() -> T) -> (Vec<T>, usize) {
    let mut kept = Vec::new();
    let mut dropped = 0;
    for _ in 0..3 * RUNS {
        wait_for_idle();
        let window = Window::open();
        let r = f();
        if window.others().is_some_and(|j| j > 1) {
            dropped += 1;
        } else {
            kept.push(r);
        }
        if kept.len() == RUNS {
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

/// One in-process run: (total, load, compare) in ms.
fn library(old: &Path, new: &Path) -> (f64, f64, f64) {
    let start = Instant::now();
    let packages = PackageResolver::new(&[], false);
    let a = Side::load(&Spec::File(old.to_path_buf()), u64::MAX, &packages).unwrap();
    let b = Side::load(&Spec::File(new.to_path_buf()), u64::MAX, &packages).unwrap();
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
    let total = start.elapsed().as_secs_f64();
    assert_eq!(d.impact.as_ref().unwrap().samples, 10_000);
    (total * 1e3, loaded * 1e3, (compared - loaded) * 1e3)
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
    let (runs, dropped) = series(|| library(&old, &new));
    if runs.is_empty() {
        return;
    }
    let total = median(runs.iter().map(|r| r.0).collect());
    println!(
        "{:<46} median {total:>7.2} ms (load both {:.2} ms, compare and sample {:.2} ms; {} runs, {dropped} dropped): {}",
        "library: load, compare, markdown + JSON",
        median(runs.iter().map(|r| r.1).collect()),
        median(runs.iter().map(|r| r.2).collect()),
        runs.len(),
        verdict(total)
    );
    let (o, n) = (old.to_str().unwrap(), new.to_str().unwrap());
    for (name, args) in [
        (
            "process: diff --format markdown",
            vec!["diff", o, n, "--format", "markdown", "-q"],
        ),
        (
            "process: diff --format markdown --threads 1",
            vec!["diff", o, n, "--format", "markdown", "-q", "--threads", "1"],
        ),
    ] {
        process(&args);
        let (runs, dropped) = series(|| process(&args));
        if runs.is_empty() {
            return;
        }
        let n = runs.len();
        let ms = median(runs);
        println!(
            "{name:<46} median {ms:>7.2} ms wall ({n} runs, {dropped} dropped): {}",
            verdict(ms)
        );
    }
}
