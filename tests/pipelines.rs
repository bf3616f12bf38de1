//! What one subcommand writes, another reads: fk -> ik, ik -> fk, plan ->
//! dynamics / collide / fk, through files and through standard input; the
//! conventions every subcommand shares (`--joint`, `-`, suggestions for
//! mistyped names, warnings for values in the wrong unit).

use std::path::{Path, PathBuf};

use assert_cmd::Command;

use crate::common;

fn tool() -> Command {
    Command::cargo_bin("urdf-tool").unwrap()
}

fn arm() -> PathBuf {
    common::fixture("arm_6r.urdf")
}

fn ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{:?}: {}",
        cmd,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Every number of a JSON value's arrays, flattened.
fn numbers(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Number(n) => vec![n.as_f64().unwrap()],
        serde_json::Value::Array(a) => a.iter().flat_map(numbers).collect(),
        _ => vec![],
    }
}

const Q: &str = "0.3,-0.6,0.9,0.2,0.5,-0.4";

#[test]
fn fk_poses_are_ik_targets_and_ik_solutions_are_fk_configurations() {
    let dir = tempfile::tempdir().unwrap();
    let fk_json = ok(tool()
        .arg("fk")
        .arg(arm())
        .args(["--q", Q, "--format", "json", "-q"]));
    let pose = numbers(&json(&fk_json)["poses"][0]["translation"]);
    for format in ["csv", "json"] {
        let fk = ok(tool()
            .arg("fk")
            .arg(arm())
            .args(["--q", Q, "--format", format, "-q"]));
        let poses = write(dir.path(), &format!("poses.{format}"), &fk);
        // fk's poses -> ik's targets.
        for ik_format in ["csv", "json"] {
            let ik = ok(tool()
                .arg("ik")
                .arg(arm())
                .arg("--input")
                .arg(&poses)
                .args(["--format", ik_format, "-q"]));
            let solutions = write(dir.path(), &format!("ik.{format}.{ik_format}"), &ik);
            // ik's solutions (with `converged`, errors, times) -> fk.
            let back = ok(tool()
                .arg("fk")
                .arg(arm())
                .arg("--input")
                .arg(&solutions)
                .args(["--format", "json", "-q"]));
            let again = numbers(&json(&back)["poses"][0]["translation"]);
            for (a, b) in pose.iter().zip(&again) {
                assert!(
                    (a - b).abs() < 1e-5,
                    "{format} -> {ik_format}: {pose:?} vs {again:?}"
                );
            }
        }
    }
}

#[test]
fn standard_input_is_the_file_named_dash() {
    let urdf = std::fs::read_to_string(arm()).unwrap();
    let out = tool()
        .args(["fk", "-", "--q", Q, "--format", "csv", "-q"])
        .write_stdin(urdf.clone())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let from_file = ok(tool()
        .arg("fk")
        .arg(arm())
        .args(["--q", Q, "--format", "csv", "-q"]));
    assert_eq!(String::from_utf8(out.stdout).unwrap(), from_file);
    // validate - locates findings in <stdin>.
    let broken = urdf.replacen("<mass value=\"", "<mass value=\"-", 1);
    let out = tool()
        .args(["validate", "-", "--no-round-trip"])
        .write_stdin(broken)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("<stdin>:"), "{text}");
    // --input - reads the configurations from stdin.
    let csv = "joint1,joint2,joint3,joint4,joint5,joint6,label\n0.3,-0.6,0.9,0.2,0.5,-0.4,start\n";
    let out = tool()
        .arg("fk")
        .arg(arm())
        .args(["--input", "-", "--format", "csv", "-q"])
        .write_stdin(csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap(), from_file);
}

#[test]
fn joint_values_by_name_and_held_joints() {
    // --joint alone: the rest held at their neutral value, said on stderr.
    let out = tool()
        .arg("fk")
        .arg(arm())
        .args(["--joint", "joint2=-0.6", "--format", "csv"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("held at the neutral value"), "{err}");
    assert!(
        err.contains("joint1 = 0") && !err.contains("joint2 = "),
        "{err}"
    );
    let named = String::from_utf8(out.stdout).unwrap();
    let listed =
        ok(tool()
            .arg("fk")
            .arg(arm())
            .args(["--q", "0,-0.6,0,0,0,0", "--format", "csv", "-q"]));
    assert_eq!(named, listed);
    // --joint on top of --q.
    let over = ok(tool().arg("fk").arg(arm()).args([
        "--q",
        "0,0,0,0,0,0",
        "--joint",
        "joint2=-0.6",
        "--format",
        "csv",
        "-q",
    ]));
    assert_eq!(over, listed);
    // A mistyped joint: the closest names.
    let out = tool()
        .arg("fk")
        .arg(arm())
        .args(["--joint", "jiont2=1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("did you mean 'joint2'?"), "{err}");
    assert_eq!(err.matches("error:").count(), 1, "{err}");
}

#[test]
fn mistyped_names_get_the_closest_ones() {
    let out = tool()
        .arg("fk")
        .arg(arm())
        .args(["--q", Q, "--tip", "link_6"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no link named 'link_6'"), "{err}");
    assert!(err.contains("did you mean 'link6'?"), "{err}");
    let out = tool().args(["rules", "missing-inertia"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("did you mean 'missing-inertial'?"), "{err}");
}

#[test]
fn values_in_the_wrong_unit_are_warned_about() {
    // Degrees where radians are expected.
    let out = tool()
        .arg("fk")
        .arg(arm())
        .args(["--q", "0,-30,0,-120,0,90", "--format", "csv"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: --q: joint 'joint2' = -30 is outside its limits"),
        "{err}"
    );
    assert!(err.contains("did you mean -30° = -0.523599 rad?"), "{err}");
    // Millimetres where metres are expected.
    let out = tool()
        .arg("ik")
        .arg(arm())
        .args([
            "--target",
            "400 0 300 0 0 0 1",
            "--position-only",
            "--max-restarts",
            "2",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("the target is 500.0000 m from the base origin"),
        "{err}"
    );
    assert!(err.contains("did you mean 500.0 mm = 0.5000 m?"), "{err}");
    // --quiet silences both.
    let out = tool()
        .arg("fk")
        .arg(arm())
        .args(["--q", "0,-30,0,-120,0,90", "-q"])
        .output()
        .unwrap();
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A short plan of the shared panda, its trajectory as CSV and JSON.
fn panda_plan(dir: &Path) -> (PathBuf, PathBuf, PathBuf) {
    let urdf = common::shared_robot_file("panda/panda.urdf");
    let waypoints = write(
        dir,
        "wp.json",
        r#"{"waypoints": [
  {"joints": {"panda_joint1": 0, "panda_joint2": -0.5, "panda_joint3": 0, "panda_joint4": -2.0, "panda_joint5": 0, "panda_joint6": 1.6, "panda_joint7": 0.8}},
  {"joints": {"panda_joint1": 0.6, "panda_joint2": 0.1, "panda_joint4": -1.5, "panda_joint6": 1.9}}
 ],
 "acceleration_limits": {"panda_joint1": 15, "panda_joint2": 7.5, "panda_joint3": 10, "panda_joint4": 12.5, "panda_joint5": 15, "panda_joint6": 20, "panda_joint7": 20}}"#,
    );
    let csv = dir.join("traj.csv");
    let traj_json = dir.join("traj.json");
    ok(tool()
        .arg("plan")
        .arg(&urdf)
        .args([
            "--tip",
            "panda_link8",
            "--workspace-samples",
            "0",
            "--dt",
            "0.05",
            "-q",
        ])
        .arg("--waypoints")
        .arg(&waypoints)
        .arg("-o")
        .arg(&csv)
        .arg("--trajectory-json")
        .arg(&traj_json));
    (urdf, csv, traj_json)
}

#[test]
#[ignore = "needs ../shared/robots"]
fn a_plan_is_read_by_dynamics_collide_and_fk() {
    let dir = tempfile::tempdir().unwrap();
    let (urdf, csv, traj_json) = panda_plan(dir.path());
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    // The plan's torques are what dynamics computes from its q, qd, qdd
    // (the fingers, not in the chain, held where the plan holds them).
    for input in [&csv, &traj_json] {
        let out = tool()
            .arg("dynamics")
            .arg(&urdf)
            .arg("--input")
            .arg(input)
            .args(["--format", "json"])
            .output()
            .unwrap();
        assert!(
            out.status.code().unwrap() <= 1,
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("panda_finger_joint1 = 0"), "{err}");
        let v = json(&String::from_utf8(out.stdout).unwrap());
        let joints: Vec<&str> = v["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_str().unwrap())
            .collect();
        let results = v["results"].as_array().unwrap();
        assert_eq!(results.len(), rows.len());
        for (row, r) in rows.iter().zip(results) {
            let tau = numbers(&r["tau"]);
            for (k, joint) in joints.iter().enumerate() {
                if let Some(col) = header.iter().position(|h| *h == format!("tau:{joint}")) {
                    assert!(
                        (row[col] - tau[k]).abs() <= 1e-9 * (1.0 + tau[k].abs()),
                        "{}: {joint}: plan {} vs dynamics {}",
                        input.display(),
                        row[col],
                        tau[k]
                    );
                }
            }
        }
    }
    // fk of the plan's q gives the plan's tip position.
    let fk = ok(tool()
        .arg("fk")
        .arg(&urdf)
        .args(["--tip", "panda_link8", "--format", "json", "-q", "--input"])
        .arg(&csv));
    let poses = json(&fk)["poses"].as_array().unwrap().clone();
    let x = header.iter().position(|h| *h == "tip_x").unwrap();
    for (row, pose) in rows.iter().zip(&poses) {
        let t = numbers(&pose["translation"]);
        for i in 0..3 {
            assert!((row[x + i] - t[i]).abs() < 1e-12, "{row:?} vs {t:?}");
        }
    }
    // collide reads both; the trajectory's own tip poses are ik targets.
    for input in [&csv, &traj_json] {
        let out = tool()
            .arg("collide")
            .arg(&urdf)
            .args(["--samples", "200", "--format", "json", "-q", "--input"])
            .arg(input)
            .output()
            .unwrap();
        assert!(
            out.status.code().unwrap() <= 1,
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v = json(&String::from_utf8(out.stdout).unwrap());
        assert_eq!(
            v["results"].as_array().map(Vec::len),
            Some(rows.len()),
            "{v}"
        );
        let ik = tool()
            .arg("ik")
            .arg(&urdf)
            .args(["--tip", "panda_link8", "--format", "csv", "-q", "--input"])
            .arg(input)
            .output()
            .unwrap();
        assert_eq!(
            ik.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&ik.stderr)
        );
    }
}

#[test]
fn old_spellings_still_work_and_say_what_replaces_them() {
    let nq = "0.3,-0.6,0.9,0.2,0.5,-0.4";
    let new = ok(tool()
        .arg("dynamics")
        .arg(arm())
        .args(["--q-all", nq, "--format", "json", "-q"]));
    let out = tool()
        .arg("dynamics")
        .arg(arm())
        .args(["--q", nq, "--format", "json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(String::from_utf8(out.stdout).unwrap(), new);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--q is now --q-all"), "{err}");
    // plan's --out and --print-json are -o/--output and --format json.
    let dir = tempfile::tempdir().unwrap();
    let wp = common::fixture("plan/arm_6r_ptp.json");
    let run = |args: &[&str]| {
        ok(tool()
            .arg("plan")
            .arg(arm())
            .arg("--waypoints")
            .arg(&wp)
            .args(["--workspace-samples", "1000", "-q"])
            .args(args))
    };
    let a = dir.path().join("a.csv");
    let b = dir.path().join("b.csv");
    let printed = run(&["--out", a.to_str().unwrap(), "--print-json"]);
    let formatted = run(&["-o", b.to_str().unwrap(), "--format", "json"]);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    let strip = |s: &str| {
        let mut v = json(s);
        v.as_object_mut().unwrap().remove("compute_time_ms");
        v.as_object_mut().unwrap().remove("step_times");
        v
    };
    assert_eq!(strip(&printed), strip(&formatted));
    // -o - puts the trajectory on stdout, the same bytes as the file.
    let piped = run(&["-o", "-"]);
    assert_eq!(piped.as_bytes(), std::fs::read(&a).unwrap());
}

#[cfg(feature = "report")]
#[test]
fn report_prints_its_json_with_format_json_and_writes_the_pdf_to_dash() {
    let dir = tempfile::tempdir().unwrap();
    let pdf = dir.path().join("r.pdf");
    let file = dir.path().join("r.json");
    let run = |args: &[&str]| {
        tool()
            .arg("report")
            .arg(arm())
            .args(["--samples", "2000", "-q"])
            .args(args)
            .env("SOURCE_DATE_EPOCH", "0")
            .output()
            .unwrap()
    };
    let out = run(&[
        "-o",
        pdf.to_str().unwrap(),
        "--json",
        file.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(
        out.status.code().unwrap() <= 1,
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stdout == std::fs::read(&file).unwrap(),
        "stdout is not the --json file"
    );
    json(&String::from_utf8(out.stdout).unwrap());
    // -o - is the PDF on stdout (not the same bytes as the file: the
    // reproducibility page quotes the command line).
    let out = run(&["-o", "-"]);
    assert!(
        out.status.code().unwrap() <= 1,
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stdout.starts_with(b"%PDF-") && out.stdout.ends_with(b"%%EOF"),
        "{} bytes on stdout",
        out.stdout.len()
    );
    // Two outputs cannot share stdout.
    let out = run(&["-o", "-", "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("only one output can go to standard output")
    );
}
