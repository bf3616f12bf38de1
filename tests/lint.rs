//! validate's rules: one fixture per rule with a snapshot of its rendered
//! diagnostic, the shared robots' real findings, and the output formats.

use std::path::Path;

use assert_cmd::Command;
use urdf_tool::diagnostic::{Rule, Severity};

use crate::common;

/// Rules whose fixtures cannot be read at all (exit 2).
const FATAL: &[Rule] = &[
    Rule::XmlSyntax,
    Rule::MalformedValue,
    Rule::UnknownJointType,
    Rule::MissingElement,
];

fn validate(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::cargo_bin("urdf-tool")
        .unwrap()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        // Package findings say where they looked: the same places on every machine.
        .env_remove("AMENT_PREFIX_PATH")
        .env_remove("ROS_PACKAGE_PATH")
        .arg("validate")
        .args(["--color", "never"])
        .args(args)
        .output()
        .unwrap();
    let here = |b: Vec<u8>| {
        String::from_utf8(b)
            .unwrap()
            .replace(env!("CARGO_MANIFEST_DIR"), "<repo>")
    };
    (out.status.code(), here(out.stdout), here(out.stderr))
}

#[test]
fn every_rule_has_a_fixture_that_triggers_it_with_a_stable_rendering() {
    for &rule in Rule::ALL {
        let file = format!("fixtures/rules/{}.urdf", rule.name());
        assert!(
            Path::new(env!("CARGO_MANIFEST_DIR")).join(&file).is_file(),
            "{file} is missing: every rule needs a fixture"
        );
        let (code, stdout, stderr) = if rule == Rule::IkRoundTrip {
            validate(&[&file, "--samples", "3", "--max-restarts", "0"])
        } else {
            validate(&[&file, "--no-round-trip"])
        };
        let tag = format!("[{}/{}]", rule.code(), rule.name());
        assert!(
            stdout.contains(&tag),
            "{file}: expected {tag}\n{stdout}{stderr}"
        );
        // A fixture may trip other rules too (a mesh outside the repository
        // is also not found): the exit code follows the worst finding.
        let expected = if FATAL.contains(&rule) {
            2
        } else if rule.default_severity() == Severity::Error
            || stdout.contains("\nerror[")
            || stdout.starts_with("error[")
        {
            1
        } else {
            0
        };
        assert_eq!(code, Some(expected), "{file}\n{stdout}{stderr}");
        // Without --timings nothing measured is printed: the output is stable.
        insta::assert_snapshot!(format!("rule_{}", rule.name()), stdout);
    }
}

/// Every finding on the shared robots, with why it is real (see the notes in
/// the test names and messages).
#[test]
#[ignore = "needs ../shared/robots"]
fn shared_robots_have_only_their_real_findings_and_a_full_round_trip() {
    let expected: &[(&str, &[(&str, &str)])] = &[
        ("ur5/ur5.urdf", &[]),
        ("ur5e/ur5e.urdf", &[]),
        // Franka's joint 4 range [-3.0718, -0.0698] excludes 0 by design.
        (
            "panda/panda.urdf",
            &[("zero-configuration-outside-limits", "panda_joint4")],
        ),
        ("xarm7/xarm7.urdf", &[]),
        (
            "tiago/tiago.urdf",
            &[
                // 1 mg placeholder masses on antennas with 13 cm^3 collision meshes,
                // and tensors with a negative principal moment (-3.5e-8 kg m^2).
                ("inertia-implausible", "base_antenna_left_link"),
                ("inertia-not-positive-definite", "base_antenna_left_link"),
                ("inertia-implausible", "base_antenna_right_link"),
                ("inertia-not-positive-definite", "base_antenna_right_link"),
                // 10 g for the whole fixed torso column (0.029 m^3 of collision mesh).
                ("inertia-implausible", "torso_fixed_column_link"),
                // 100 g in a 0.4 cm^3 collision cylinder, as a point mass.
                ("inertia-implausible", "arm_tool_link"),
                ("tiny-inertia", "arm_tool_link"),
                // F/T sensor frames: 100 g point masses fixed to arm_7_link.
                ("tiny-inertia", "wrist_ft_link"),
                ("tiny-inertia", "wrist_ft_tool_link"),
            ],
        ),
    ];
    let files: Vec<&str> = expected.iter().map(|e| e.0).collect();
    let paths = common::shared_robot_files(&files);
    for ((file, findings), path) in expected.iter().zip(paths) {
        let (_, stdout, stderr) = validate(&[path.to_str().unwrap(), "--format", "json"]);
        let v: serde_json::Value =
            serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{file}: {e}\n{stderr}"));
        let f = &v["files"][0];
        let got: Vec<(String, String)> = f["diagnostics"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| {
                let msg = d["message"].as_str().unwrap();
                let link = msg.split('\'').nth(1).unwrap_or("").to_string();
                (d["rule"].as_str().unwrap().to_string(), link)
            })
            .collect();
        let want: Vec<(String, String)> = findings
            .iter()
            .map(|(r, l)| (r.to_string(), l.to_string()))
            .collect();
        assert_eq!(got, want, "{file}");
        let rt = &f["round_trip"];
        assert_eq!(rt["passed"], rt["samples"], "{file}: round trip {rt}");
        assert_eq!(rt["samples"], 100);
    }
}

#[test]
fn json_output_has_the_documented_schema() {
    let (code, stdout, _) = validate(&[
        "fixtures/rules/non-positive-effort.urdf",
        "fixtures/arm_6r.urdf",
        "--format",
        "json",
        "--samples",
        "10",
    ]);
    assert_eq!(code, Some(1));
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let files = v["files"].as_array().unwrap();
    assert_eq!(files.len(), 2);
    for f in files {
        for key in ["path", "robot", "diagnostics", "round_trip"] {
            assert!(f.get(key).is_some(), "file lacks {key}");
        }
        let rt = &f["round_trip"];
        for key in [
            "samples",
            "passed",
            "max_position_error_m",
            "max_rotation_error_rad",
        ] {
            assert!(rt.get(key).is_some(), "round_trip lacks {key}");
        }
        // Measured times only when asked for: they differ run to run.
        assert!(rt.get("median_ik_time_us").is_none(), "{rt}");
    }
    assert_eq!(v["summary"]["libraries"], 0);
    assert_eq!(v["libraries"], serde_json::json!([]));
    let (_, timed, _) = validate(&[
        "fixtures/arm_6r.urdf",
        "--format",
        "json",
        "--samples",
        "10",
        "--timings",
    ]);
    let timed: serde_json::Value = serde_json::from_str(&timed).unwrap();
    let rt = &timed["files"][0]["round_trip"];
    for key in ["median_ik_time_us", "max_ik_time_us"] {
        assert!(rt[key].as_f64().is_some_and(|t| t >= 0.0), "{key} in {rt}");
    }
    let d = &files[0]["diagnostics"][0];
    for key in [
        "code", "rule", "severity", "message", "line", "column", "fixable",
    ] {
        assert!(d.get(key).is_some(), "diagnostic lacks {key}");
    }
    assert_eq!(d["code"], "U203");
    assert_eq!(d["rule"], "non-positive-effort");
    assert_eq!(d["severity"], "error");
    assert!(d["line"].as_u64().unwrap() > 0 && d["column"].as_u64().unwrap() > 0);
    assert_eq!(v["summary"]["errors"], 1);
    assert_eq!(v["summary"]["warnings"], 0);
    assert_eq!(v["summary"]["infos"], 0);
    assert!(files[1]["diagnostics"].as_array().unwrap().is_empty());
}

#[test]
fn sarif_output_has_the_required_fields() {
    let (_, stdout, _) = validate(&["fixtures/rules", "--format", "sarif", "--no-round-trip"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["version"], "2.1.0");
    assert!(v["$schema"].as_str().unwrap().contains("sarif-2.1.0"));
    let run = &v["runs"][0];
    let driver = &run["tool"]["driver"];
    assert_eq!(driver["name"], "urdf-tool");
    let rules = driver["rules"].as_array().unwrap();
    assert_eq!(rules.len(), Rule::ALL.len());
    let results = run["results"].as_array().unwrap();
    assert!(results.len() >= Rule::ALL.len() - 1);
    for r in results {
        let id = r["ruleId"].as_str().unwrap();
        let index = r["ruleIndex"].as_u64().unwrap() as usize;
        assert_eq!(rules[index]["id"], id);
        assert!(["error", "warning", "note"].contains(&r["level"].as_str().unwrap()));
        assert!(!r["message"]["text"].as_str().unwrap().is_empty());
        let loc = &r["locations"][0]["physicalLocation"];
        assert!(
            loc["artifactLocation"]["uri"]
                .as_str()
                .unwrap()
                .ends_with(".urdf")
        );
        let region = &loc["region"];
        assert!(region["startLine"].as_u64().unwrap() >= 1);
        assert!(region["startColumn"].as_u64().unwrap() >= 1);
        assert!(region["endLine"].as_u64() >= region["startLine"].as_u64());
    }
}

#[test]
fn github_annotations_and_fail_on() {
    let (code, stdout, _) = validate(&[
        "fixtures/rules/non-unit-joint-axis.urdf",
        "--format",
        "github",
        "--no-round-trip",
    ]);
    assert_eq!(code, Some(0), "a warning does not fail by default");
    assert!(
        stdout.starts_with("::warning file=fixtures/rules/non-unit-joint-axis.urdf,line="),
        "{stdout}"
    );
    assert!(stdout.contains("title=U206 non-unit-joint-axis::"));
    let (code, _, _) = validate(&[
        "fixtures/rules/non-unit-joint-axis.urdf",
        "--fail-on",
        "warning",
        "--no-round-trip",
    ]);
    assert_eq!(code, Some(1));
    let (code, _, _) = validate(&[
        "fixtures/rules/non-unit-joint-axis.urdf",
        "--ignore",
        "U206",
        "--fail-on",
        "info",
        "--no-round-trip",
    ]);
    assert_eq!(code, Some(0));
}

#[test]
fn folders_are_searched_and_summarised_once() {
    let (code, stdout, _) = validate(&["fixtures/rules", "--no-round-trip"]);
    assert_eq!(code, Some(2), "the folder holds unreadable fixtures");
    let summary = stdout.lines().last().unwrap();
    let files = std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/rules"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "urdf")
        })
        .count();
    assert!(summary.ends_with(&format!("in {files} files")), "{summary}");
}

#[test]
fn rules_command_lists_and_explains() {
    let out = Command::cargo_bin("urdf-tool")
        .unwrap()
        .arg("rules")
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), Rule::ALL.len());
    for name in ["U101", "missing-inertial"] {
        let out = Command::cargo_bin("urdf-tool")
            .unwrap()
            .args(["rules", name])
            .output()
            .unwrap();
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.starts_with("U101 missing-inertial (error)"), "{text}");
        assert!(text.contains("Example:"));
    }
    let out = Command::cargo_bin("urdf-tool")
        .unwrap()
        .args(["rules", "nope"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn quat_xyzw_in_a_1_0_file_is_a_warning_and_is_read_from_1_1_on() {
    let dir = tempfile::tempdir().unwrap();
    let robot = |version: &str| {
        format!(
            "<robot name=\"r\"{version}><link name=\"a\"/><link name=\"b\"/>\n\
             <joint name=\"j\" type=\"fixed\"><origin quat_xyzw=\"0 0 0 1\"/>\
             <parent link=\"a\"/><child link=\"b\"/></joint></robot>"
        )
    };
    for (version, warned) in [
        ("", true),
        (" version=\"1.0\"", true),
        (" version=\"1.1\"", false),
    ] {
        let path = dir.path().join("r.urdf");
        std::fs::write(&path, robot(version)).unwrap();
        let (_, stdout, _) = validate(&[path.to_str().unwrap(), "--no-round-trip"]);
        assert_eq!(
            stdout.contains("warning[U013/invalid-urdf-version]: `quat_xyzw` is URDF 1.1"),
            warned,
            "{version}: {stdout}"
        );
        if warned {
            assert!(stdout.contains("r.urdf:2:"), "{stdout}");
        }
    }
}
