//! `validate` over example-robot-data 6.0.0, the 69 real URDFs Pinocchio's
//! own examples load (humanoids, quadrupeds, hands, PR2, Baxter, UR,
//! drones), as a user runs it: no `--package-path`, the package found from
//! the files themselves.
//!
//! Locks three things: every file Pinocchio loads loads here; no
//! `package://` URI is unresolved; and every error-severity finding is one
//! of the reviewed findings in `tests/corpus/example-robot-data.errors`,
//! each under a heading that says why it is real. A finding that appears or
//! disappears fails the test with the whole current list, to review.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use urdf_tool::diagnostic::{Rule, Severity};
use urdf_tool::lint::round_trip::RoundTripOptions;
use urdf_tool::model::BuildOptions;
use urdf_tool::packages::PackageResolver;
use urdf_tool::robot_file::OpenOptions;
use urdf_tool::validate::{ValidateOptions, validate};

use crate::common;

/// What Pinocchio 4.1 (`pin` on PyPI, `buildModelFromUrdf`) refuses, and why.
const PINOCCHIO_REFUSES: &[(&str, &str)] = &[(
    "robots/ur_description/urdf/ur3.urdf",
    "an empty <robot> without a name: urdfdom's \"No name given for the robot\"",
)];

fn urdfs(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            urdfs(&p, out);
        } else if p.extension().is_some_and(|e| e == "urdf") {
            out.push(p);
        }
    }
}

/// The reviewed findings: `rule<TAB>file<TAB>message` lines under `## rule:
/// why` headings.
fn reviewed() -> (BTreeSet<String>, Vec<(String, String)>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/example-robot-data.errors");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut findings = BTreeSet::new();
    let mut headings = Vec::new();
    let mut current: Option<String> = None;
    for (n, line) in text.lines().enumerate() {
        if let Some(h) = line.strip_prefix("## ") {
            let (rule, why) = h
                .split_once(": ")
                .unwrap_or_else(|| panic!("line {}: `## rule: why`", n + 1));
            assert!(
                Rule::from_code_or_name(rule).is_some(),
                "line {}: no rule {rule}",
                n + 1
            );
            assert!(why.len() > 20, "line {}: say why these are real", n + 1);
            headings.push((rule.to_string(), why.to_string()));
            current = Some(rule.to_string());
        } else if !line.trim().is_empty() && !line.starts_with('#') {
            let rule = line.split('\t').next().unwrap();
            assert_eq!(
                Some(rule),
                current.as_deref(),
                "line {}: a {rule} finding under another heading",
                n + 1
            );
            findings.insert(line.to_string());
        }
    }
    (findings, headings)
}

#[test]
#[ignore = "needs example-robot-data: bash ../shared/tools/get-example-robot-data.sh"]
fn example_robot_data_loads_as_pinocchio_loads_it_with_only_reviewed_errors() {
    let root = common::example_robot_data();
    let mut files = Vec::new();
    urdfs(&root.join("robots"), &mut files);
    assert_eq!(files.len(), 69, "example-robot-data 6.0.0 has 69 URDFs");
    let options = ValidateOptions {
        open: OpenOptions {
            build: BuildOptions {
                packages: PackageResolver::new(&[], false),
            },
            ..OpenOptions::default()
        },
        max_file_size: urdf_tool::source::DEFAULT_MAX_FILE_SIZE,
        round_trip: Some(RoundTripOptions::default()),
        min_success: 1.0,
        ..ValidateOptions::default()
    };
    let reports = validate(&files, &options);
    let mut got = BTreeSet::new();
    let mut refused = Vec::new();
    for r in &reports {
        let rel = r.path.strip_prefix(&root).unwrap().display().to_string();
        if r.fatal {
            refused.push(rel.clone());
        }
        for d in &r.diagnostics {
            assert_ne!(d.rule, Rule::UnresolvedPackage, "{rel}: {}", d.message);
            if d.severity == Severity::Error {
                got.insert(format!("{}\t{rel}\t{}", d.rule.name(), d.message));
            }
        }
    }
    let expected_refusals: Vec<String> = PINOCCHIO_REFUSES
        .iter()
        .map(|(f, _)| f.to_string())
        .collect();
    assert_eq!(refused, expected_refusals, "files refused (exit 2)");

    let (want, headings) = reviewed();
    if got != want {
        let mut current = String::new();
        let mut listing = String::new();
        for line in &got {
            let rule = line.split('\t').next().unwrap();
            if rule != current {
                let why = headings
                    .iter()
                    .find(|(r, _)| r == rule)
                    .map_or("WHY THESE ARE REAL", |(_, w)| w.as_str());
                listing.push_str(&format!("\n## {rule}: {why}\n"));
                current = rule.to_string();
            }
            listing.push_str(line);
            listing.push('\n');
        }
        panic!(
            "error findings differ from tests/corpus/example-robot-data.errors\nnew: {:#?}\ngone: {:#?}\nthe current list, to review:\n{listing}",
            got.difference(&want).collect::<Vec<_>>(),
            want.difference(&got).collect::<Vec<_>>()
        );
    }
}

/// Kills the processes it holds when dropped (also when a test fails).
struct Busy(Vec<std::process::Child>);

impl Drop for Busy {
    fn drop(&mut self) {
        for c in &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// The same verdicts and numbers on every run while two other processes
/// keep both cores busy: the round trip is capped by restarts, not by time
/// (with a 5 ms budget, 10 runs on the panda once exited 1 1 0 0 1 1 1 0 0 0).
/// The files: the shared robots and the three real arms whose round trip
/// needed the most IK restarts.
#[test]
#[ignore = "needs ../shared/robots and example-robot-data: bash ../shared/tools/get-example-robot-data.sh"]
fn verdicts_do_not_change_under_load() {
    let robots = common::shared_robots();
    let mut files: Vec<PathBuf> = common::shared_robot_each(common::ROBOTS)
        .into_iter()
        .map(|(_, urdf, _)| urdf)
        .collect();
    let erd = common::example_robot_data();
    for f in [
        "robots/romeo_description/urdf/romeo_small.urdf",
        "robots/so_arm_description/urdf/so100.urdf",
        "robots/iris_description/robots/iris.urdf",
    ] {
        files.push(erd.join(f));
    }
    let _busy = Busy(
        (0..2)
            .map(|_| {
                std::process::Command::new("sh")
                    .args(["-c", "while :; do :; done"])
                    .spawn()
                    .unwrap()
            })
            .collect(),
    );
    let run = || {
        let out = assert_cmd::Command::cargo_bin("urdf-tool")
            .unwrap()
            .arg("validate")
            .args(&files)
            .args([
                "--package-path",
                robots.to_str().unwrap(),
                "--format",
                "json",
            ])
            .output()
            .unwrap();
        // Without --timings nothing measured is printed: whole outputs compare.
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    };
    let first = run();
    for i in 1..4 {
        let again = run();
        assert_eq!(again.0, first.0, "run {i}: exit code");
        assert_eq!(again.1, first.1, "run {i}: output");
    }
}
