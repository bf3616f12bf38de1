//! Whole-process wall times of the release binary (`cargo bench --bench cli`):
//! validate on panda with meshes and the 100-sample round trip, validate on
//! 20 robot files in one call (with CPU time, to show both cores working),
//! and fix on every shared robot. Each command runs RUNS times; the median
//! is printed. `/usr/bin/time` supplies the CPU times where present.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const RUNS: usize = 21;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median wall time in ms, and median user+system CPU time in ms when
/// `/usr/bin/time` is available.
fn measure(args: &[&str]) -> (f64, Option<f64>) {
    let exe = env!("CARGO_BIN_EXE_urdf-tool");
    let timer = Path::new("/usr/bin/time").is_file();
    let mut walls = Vec::new();
    let mut cpus = Vec::new();
    for _ in 0..RUNS {
        let mut cmd = if timer {
            let mut c = Command::new("/usr/bin/time");
            c.args(["-f", "%U %S", exe]);
            c
        } else {
            Command::new(exe)
        };
        cmd.args(args);
        let start = Instant::now();
        let out = cmd.output().expect("run urdf-tool");
        walls.push(start.elapsed().as_secs_f64() * 1e3);
        assert!(
            out.status.code().is_some_and(|c| c <= 1),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        if timer {
            let stderr = String::from_utf8_lossy(&out.stderr);
            if let Some(last) = stderr.lines().last() {
                let t: Vec<f64> = last
                    .split_whitespace()
                    .filter_map(|x| x.parse().ok())
                    .collect();
                if t.len() == 2 {
                    cpus.push((t[0] + t[1]) * 1e3);
                }
            }
        }
    }
    let cpu = (cpus.len() == RUNS).then(|| median(cpus));
    (median(walls), cpu)
}

/// Median peak resident memory in KiB (`/usr/bin/time -f %M`).
fn peak_memory_kib(args: &[&str]) -> Option<u64> {
    let mut peaks: Vec<u64> = (0..5)
        .filter_map(|_| {
            let out = Command::new("/usr/bin/time")
                .args(["-f", "%M", env!("CARGO_BIN_EXE_urdf-tool")])
                .args(args)
                .output()
                .ok()?;
            String::from_utf8_lossy(&out.stderr)
                .lines()
                .last()?
                .trim()
                .parse()
                .ok()
        })
        .collect();
    peaks.sort_unstable();
    peaks.get(peaks.len() / 2).copied()
}

/// A synthetic robot of `links` links (a binary tree of revolute joints,
/// each link with inertia and a cylinder collision).
fn synthetic_urdf(links: usize) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"synthetic\">\n");
    for i in 0..links {
        s.push_str(&format!(
            "  <link name=\"link_{i}\">\n    <inertial>\n      <origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/>\n      <mass value=\"0.5\"/>\n      <inertia ixx=\"0.0004\" ixy=\"0\" ixz=\"0\" iyy=\"0.0004\" iyz=\"0\" izz=\"0.0002\"/>\n    </inertial>\n    <collision>\n      <origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/>\n      <geometry><cylinder radius=\"0.02\" length=\"0.1\"/></geometry>\n    </collision>\n  </link>\n"
        ));
        if i > 0 {
            s.push_str(&format!(
                "  <joint name=\"joint_{i}\" type=\"revolute\">\n    <origin xyz=\"0 0.01 0.1\" rpy=\"0 0 0.3\"/>\n    <parent link=\"link_{}\"/>\n    <child link=\"link_{i}\"/>\n    <axis xyz=\"0 1 0\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/>\n    <dynamics damping=\"0.1\" friction=\"0\"/>\n  </joint>\n",
                (i - 1) / 2
            ));
        }
    }
    s.push_str("</robot>\n");
    s
}

fn report(name: &str, args: &[&str]) {
    let (wall, cpu) = measure(args);
    match cpu {
        Some(cpu) => println!(
            "{name:<44} median wall {wall:>8.1} ms   cpu {cpu:>8.1} ms   cpu/wall {:.2}",
            cpu / wall
        ),
        None => println!("{name:<44} median wall {wall:>8.1} ms"),
    }
}

fn main() {
    let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots");
    if !shared.is_dir() {
        eprintln!("skipped: {} is absent", shared.display());
        return;
    }
    println!("{RUNS} runs each, release build, whole process");
    let panda = shared.join("panda/panda.urdf");
    let panda = panda.to_str().unwrap();
    report(
        "validate panda (meshes, 100-sample round trip)",
        &["validate", panda, "--format", "json"],
    );
    let ur5e = shared.join("ur5e/ur5e.urdf");
    report(
        "validate ur5e (6 DOF, 100-sample round trip)",
        &["validate", ur5e.to_str().unwrap(), "--format", "json"],
    );
    report(
        "validate panda --no-round-trip",
        &["validate", panda, "--no-round-trip", "--format", "json"],
    );
    // 20 robot files: the five shared robots, four times each, in their own folders
    // (the same files under different names keep the work identical).
    let dir = tempfile::tempdir().unwrap();
    let mut files: Vec<PathBuf> = Vec::new();
    for copy in 0..4 {
        for (name, file) in [
            ("ur5", "ur5.urdf"),
            ("ur5e", "ur5e.urdf"),
            ("panda", "panda.urdf"),
            ("xarm7", "xarm7.urdf"),
            ("tiago", "tiago.urdf"),
        ] {
            // shared/ is read-only: copy the text beside a link to the meshes.
            let folder = dir.path().join(format!("{name}{copy}"));
            std::fs::create_dir_all(&folder).unwrap();
            let text = std::fs::read_to_string(shared.join(name).join(file)).unwrap();
            std::os::unix::fs::symlink(shared.join(name).join("meshes"), folder.join("meshes"))
                .unwrap();
            let path = folder.join(file);
            std::fs::write(&path, text).unwrap();
            files.push(path);
        }
    }
    let mut args = vec!["validate", "--format", "json"];
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    args.extend(names.iter().map(String::as_str));
    report("validate 20 robot files in one call", &args);
    let big = dir.path().join("synthetic_2000.urdf");
    let text = synthetic_urdf(2000);
    std::fs::write(&big, &text).unwrap();
    let big = big.to_str().unwrap();
    let args = ["validate", big, "--no-round-trip", "--format", "json"];
    report(
        &format!("validate --no-round-trip, 2000 links, {} bytes", text.len()),
        &args,
    );
    if let Some(kib) = peak_memory_kib(&args) {
        println!(
            "{:<44} median peak RSS {kib} KiB ({:.1}x the file)",
            "  peak memory of that run",
            kib as f64 * 1024.0 / text.len() as f64
        );
    }
    corpus();
    for name in [
        "ur5/ur5.urdf",
        "ur5e/ur5e.urdf",
        "panda/panda.urdf",
        "xarm7/xarm7.urdf",
        "tiago/tiago.urdf",
    ] {
        let path = shared.join(name);
        report(
            &format!("fix {name}"),
            &["fix", path.to_str().unwrap(), "--format", "json"],
        );
    }
}

/// `validate` (round trip on, no flags) on each of the 69 URDFs of
/// example-robot-data 6.0.0, when ../shared/tools/get-example-robot-data.sh
/// has cached it: the median and the largest of the per-file medians.
fn corpus() {
    let Some(home) = std::env::var_os("HOME") else {
        return;
    };
    let root = std::env::var_os("URDF_TOOL_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            Path::new(&home).join(
                ".cache/urdf-tool-corpus/example-robot-data-6.0.0/cmeel.prefix/share/example-robot-data",
            )
        });
    if !root.join("package.xml").is_file() {
        eprintln!("corpus skipped: {} is absent", root.display());
        return;
    }
    fn urdfs(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                urdfs(&p, out);
            } else if p.extension().is_some_and(|x| x == "urdf") {
                out.push(p);
            }
        }
    }
    let mut files = Vec::new();
    urdfs(&root.join("robots"), &mut files);
    files.sort();
    let runs = 5;
    let mut medians: Vec<(f64, String)> = files
        .iter()
        .map(|f| {
            let mut walls: Vec<f64> = (0..runs)
                .map(|_| {
                    let start = Instant::now();
                    let out = Command::new(env!("CARGO_BIN_EXE_urdf-tool"))
                        .args(["validate", f.to_str().unwrap(), "--format", "json"])
                        .output()
                        .expect("run urdf-tool");
                    assert!(out.status.code().is_some_and(|c| c <= 2));
                    start.elapsed().as_secs_f64() * 1e3
                })
                .collect();
            walls.sort_by(f64::total_cmp);
            let name = f.strip_prefix(&root).unwrap().display().to_string();
            (walls[runs / 2], name)
        })
        .collect();
    medians.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (max, slowest) = medians.last().unwrap();
    println!(
        "{:<44} median {:>6.1} ms, max {max:.1} ms ({slowest}), {} files x {runs} runs",
        "validate each example-robot-data file",
        medians[medians.len() / 2].0,
        medians.len()
    );
}
