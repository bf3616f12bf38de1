//! Whole-process wall times of `urdf-tool report` in the release build
//! (`cargo bench --bench report`): README's job (arm_6r, no plan), the UR5e
//! acceptance with its template, an in-process ISO cycle plan and 30 cycles
//! of measurements, and the panda with a 100-waypoint plan in the work
//! cell. Each runs RUNS times; the median and the range are printed with
//! the machine's load average, since the machine may be shared. The target
//! is a report with a plan in at most 3 s.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

const RUNS: usize = 9;

fn wall_ms(args: &[&str], out: &Path) -> Vec<f64> {
    (0..RUNS)
        .map(|_| {
            let start = Instant::now();
            let o = Command::new(env!("CARGO_BIN_EXE_urdf-tool"))
                .arg("report")
                .args(args)
                .arg("-o")
                .arg(out)
                .arg("--quiet")
                .output()
                .expect("run urdf-tool");
            let ms = start.elapsed().as_secs_f64() * 1e3;
            assert!(
                matches!(o.status.code(), Some(0 | 1)),
                "{args:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            ms
        })
        .collect()
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

fn report(name: &str, args: &[&str], out: &Path) {
    let before = load_average();
    let mut t = wall_ms(args, out);
    t.sort_by(f64::total_cmp);
    println!(
        "{name:<52} median {:>7.0} ms  (min {:.0}, max {:.0}; load {before} -> {})",
        t[RUNS / 2],
        t[0],
        t[RUNS - 1],
        load_average()
    );
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let f = |p: &str| root.join(p).display().to_string();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report.pdf");
    println!(
        "{RUNS} runs each, release build, whole process, {} threads available",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    report(
        "arm_6r (README's job, no plan)",
        &[&f("fixtures/arm_6r.urdf")],
        &out,
    );
    let shared = root.join("../shared/robots");
    if !shared.is_dir() {
        eprintln!("skipped the shared robots: {} is absent", shared.display());
        return;
    }
    let robot = |p: &str| shared.join(p).display().to_string();
    report(
        "ur5e: template, ISO cycle plan, 30 measured cycles",
        &[
            &robot("ur5e/ur5e.urdf"),
            "--template",
            &f("fixtures/report/ur5e.toml"),
            "--waypoints",
            &f("fixtures/plan/ur5e_iso_cycle.yaml"),
            "--measurements",
            &f("fixtures/report/ur5e_measured.csv"),
        ],
        &out,
    );
    report(
        "panda: 100-waypoint plan in the work cell",
        &[
            &robot("panda/panda.urdf"),
            "--tip",
            "panda_link8",
            "--waypoints",
            &f("fixtures/plan/panda_sine_100_torque.json"),
            "--scene",
            &f("fixtures/scenes/workcell.yaml"),
        ],
        &out,
    );
}
