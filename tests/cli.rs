//! The binary end to end: exit codes, located errors, output shapes.

use assert_cmd::Command;

use crate::common;

fn tool() -> Command {
    Command::cargo_bin("urdf-tool").unwrap()
}

/// Every loader error is located, names its rule and carries a hint; `info`
/// exits 2 where no model can be read or built (as urdfdom refuses the file
/// or there is no root), and 1 where it loads what `validate` loads.
#[test]
fn loader_errors_are_located_with_exit_code_2_where_nothing_loads() {
    let cases = [
        ("not_xml.urdf", "1:1", "xml-syntax", 2),
        ("not_robot.urdf", "2:2", "xml-syntax", 2),
        ("unclosed_tag.urdf", "3:1", "xml-syntax", 2),
        ("malformed_rpy.urdf", "5:32", "malformed-value", 2),
        // urdfdom keeps the link with mass 0 and drops its visuals.
        ("non_numeric_mass.urdf", "4:20", "malformed-value", 1),
        ("unknown_joint_type.urdf", "4:25", "unknown-joint-type", 2),
        ("undefined_link.urdf", "5:18", "undefined-link", 1),
        ("duplicate_name.urdf", "4:15", "duplicate-name", 1),
        ("cycle.urdf", "4:3", "multiple-parents", 2),
        ("missing_parent.urdf", "4:4", "missing-element", 2),
        ("mimic_unknown.urdf", "8:19", "mimic-unknown-joint", 1),
        ("xacro.urdf.xacro", "7:22", "xacro-not-expanded", 2),
    ];
    for (file, at, rule, code) in cases {
        let path = common::fixture(&format!("load_errors/{file}"));
        let out = tool().arg("info").arg(&path).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{file}: {stderr}");
        let location = format!("{}:{at}:", path.display());
        assert!(
            stderr.contains(&location),
            "{file}: expected {location} in\n{stderr}"
        );
        assert!(
            stderr.contains(rule),
            "{file}: expected {rule} in\n{stderr}"
        );
        assert!(
            stderr.contains("help: "),
            "{file}: every loader error carries a hint\n{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{file}: {stderr}");
    }
}

#[test]
fn missing_file_is_exit_code_2() {
    let out = tool()
        .args(["info", "no/such/robot.urdf"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("error: no/such/robot.urdf: cannot read file"),
        "{stderr}"
    );
    assert_eq!(stderr.matches("error:").count(), 1, "{stderr}");
    assert_eq!(stderr.matches("os error 2").count(), 1, "{stderr}");
}

#[test]
fn fk_json_has_the_documented_shape() {
    let out = tool()
        .args([
            "fk",
            "--q",
            "0.1,0.2,0.3,0.4,0.5,0.6",
            "--jacobian",
            "--format",
            "json",
        ])
        .arg(common::fixture("arm_6r.urdf"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["base"], "base_link");
    assert_eq!(v["tip"], "tool0");
    assert_eq!(v["joints"].as_array().unwrap().len(), 6);
    let pose = &v["poses"][0];
    assert_eq!(pose["translation"].as_array().unwrap().len(), 3);
    assert_eq!(pose["rotation"].as_array().unwrap().len(), 3);
    assert_eq!(pose["quaternion_xyzw"].as_array().unwrap().len(), 4);
    let jac = pose["jacobian"].as_array().unwrap();
    assert_eq!(jac.len(), 6);
    assert!(jac.iter().all(|r| r.as_array().unwrap().len() == 6));
    // The chain chosen is said on stderr.
    assert!(String::from_utf8_lossy(&out.stderr).contains("chain: base_link -> tool0"));
}

#[test]
fn fk_csv_input_checks_names_and_mimic_consistency() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = common::fixture("arm_7r_prismatic_mimic.urdf");
    let good = dir.path().join("good.csv");
    // Order free, extra columns ignored, the mimic column consistent.
    std::fs::write(
        &good,
        "extra,j8,j7,j6,j5,slide,j3,j2,j1\n9,0.1,0.2,-0.05,0.3,0.1,0.5,0.6,0.7\n",
    )
    .unwrap();
    let out = tool()
        .arg("fk")
        .arg(&urdf)
        .arg("--input")
        .arg(&good)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bad = dir.path().join("bad.csv");
    std::fs::write(
        &bad,
        "j8,j7,j6,j5,slide,j3,j2,j1\n0.1,0.2,0.3,0.3,0.1,0.5,0.6,0.7\n",
    )
    .unwrap();
    let out = tool()
        .arg("fk")
        .arg(&urdf)
        .arg("--input")
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("mimic joint 'j6'"));
    // Joints without a column are held at their neutral value, and stderr
    // names them; a `q:` column naming no joint is a located error.
    let missing = dir.path().join("missing.csv");
    std::fs::write(&missing, "j1,j2\n0,0\n").unwrap();
    let out = tool()
        .arg("fk")
        .arg(&urdf)
        .arg("--input")
        .arg(&missing)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("held at the neutral value") && stderr.contains("j3 = 0"),
        "{stderr}"
    );
    let typo = dir.path().join("typo.csv");
    std::fs::write(&typo, "j1,q:j33\n0,0\n").unwrap();
    let out = tool()
        .arg("fk")
        .arg(&urdf)
        .arg("--input")
        .arg(&typo)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("typo.csv:2:3") && stderr.contains("did you mean 'j3'?"),
        "{stderr}"
    );
}

#[test]
fn ik_json_and_exit_codes() {
    let urdf = common::fixture("arm_6r.urdf");
    let fk = tool()
        .arg("fk")
        .arg(&urdf)
        .args(["--q", "0.3,-0.4,0.9,0.2,0.7,-0.3", "--format", "csv", "-q"])
        .output()
        .unwrap();
    let csv = String::from_utf8(fk.stdout).unwrap();
    let target: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let out = tool()
        .arg("ik")
        .arg(&urdf)
        .args(["--target", &target.join(" "), "--format", "json"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &v["results"][0];
    assert_eq!(r["converged"], true);
    assert!(r["position_error_m"].as_f64().unwrap() <= 1e-5);
    assert!(r["rotation_error_rad"].as_f64().unwrap() <= 1e-5);
    for key in ["q", "iterations", "restarts", "time_us"] {
        assert!(r.get(key).is_some(), "{key}");
    }
    // Out of reach: exit 1, not converged.
    let out = tool()
        .arg("ik")
        .arg(&urdf)
        .args([
            "--target",
            "5 0 0 0 0 0 1",
            "--format",
            "json",
            "--max-restarts",
            "3",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["results"][0]["converged"], false);
}

#[test]
fn ik_lock_freezes_a_joint() {
    let urdf = common::fixture("arm_7r_prismatic_mimic.urdf");
    let fk = tool()
        .arg("fk")
        .arg(&urdf)
        .args([
            "--q",
            "0.3,-0.4,0.9,0.1,0.7,-0.3,0.25",
            "--format",
            "csv",
            "-q",
        ])
        .output()
        .unwrap();
    let csv = String::from_utf8(fk.stdout).unwrap();
    let target: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let out = tool()
        .arg("ik")
        .arg(&urdf)
        .args([
            "--target",
            &target.join(" "),
            "--lock",
            "j8=0.25",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let q = v["results"][0]["q"].as_array().unwrap();
    assert_eq!(q[6].as_f64().unwrap(), 0.25);
}

#[test]
#[ignore = "needs ../shared/robots"]
fn package_uris_resolve_through_package_path() {
    let robots = common::shared_robots();
    let ur5e = common::shared_robot_file("ur5e/ur5e.package.urdf");
    let out = tool()
        .arg("info")
        .arg(&ur5e)
        .arg("--package-path")
        .arg(&robots)
        .args(["--format", "json"])
        .env_remove("ROS_PACKAGE_PATH")
        .env_remove("AMENT_PREFIX_PATH")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let meshes = v["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), 14);
    assert!(meshes.iter().all(|m| m["status"] == "found"), "{meshes:?}");
    // Through ROS_PACKAGE_PATH too.
    let out = tool()
        .arg("info")
        .arg(&ur5e)
        .args(["--format", "json"])
        .env("ROS_PACKAGE_PATH", &robots)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["meshes"]
            .as_array()
            .unwrap()
            .iter()
            .all(|m| m["status"] == "found")
    );
}

#[test]
#[ignore = "needs ../shared/robots"]
fn tiago_branching_tree_default_and_explicit_chains() {
    let tiago = common::shared_robot_file("tiago/tiago.urdf");
    let out = tool()
        .arg("info")
        .arg(&tiago)
        .args(["--tip", "arm_tool_link", "--format", "json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["base"], "base_footprint");
    assert_eq!(v["dof"], 8);
    assert_eq!(v["independent_joints"].as_array().unwrap().len(), 12);
    let out = tool()
        .arg("fk")
        .arg(&tiago)
        .args([
            "--base",
            "arm_tool_link",
            "--tip",
            "base_footprint",
            "--q",
            "",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not an ancestor"));
}

#[test]
fn a_robot_without_masses_weighs_zero_not_minus_zero() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("massless.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="m"><link name="a"/><link name="b"/>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    )
    .unwrap();
    let out = tool().arg("info").arg(&urdf).arg("-q").output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("total mass: 0.000000 kg"), "{text}");
}

#[test]
fn the_library_validate_defaults_are_the_command_defaults() {
    let options = urdf_tool::validate::ValidateOptions::default();
    assert_eq!(
        options.max_file_size,
        urdf_tool::source::DEFAULT_MAX_FILE_SIZE
    );
    assert_eq!(options.min_success, 1.0);
    let report = urdf_tool::validate::validate_file(&common::fixture("arm_6r.urdf"), &options);
    assert!(report.error.is_none(), "{:?}", report.error);
    assert_eq!(report.round_trips.len(), 1);
}

#[test]
fn validate_counts_per_rule_checks_the_current_folder_and_can_exit_zero() {
    let dir = tempfile::tempdir().unwrap();
    let fixture = common::fixture("rules/duplicate-material.urdf");
    std::fs::copy(&fixture, dir.path().join("a.urdf")).unwrap();
    std::fs::copy(&fixture, dir.path().join("b.urdf")).unwrap();
    let run = |args: &[&str]| {
        let out = tool()
            .current_dir(dir.path())
            .arg("validate")
            .args(["--no-round-trip", "--quiet"])
            .args(args)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).to_string(),
        )
    };
    // No path: the current folder, both files.
    let (code, stdout) = run(&["--statistics"]);
    assert_eq!(code, Some(1), "{stdout}");
    assert_eq!(stdout, "2  U014  duplicate-material [fixable]\n");
    let (_, stdout) = run(&["--statistics", "--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(
        json,
        serde_json::json!([{"code": "U014", "name": "duplicate-material", "count": 2, "fixable": true}])
    );
    let (code, stdout) = run(&["--exit-zero"]);
    assert_eq!(code, Some(0));
    assert!(
        stdout.contains("U014"),
        "the findings still print: {stdout}"
    );
    // A file that cannot be read still exits 2.
    std::fs::write(dir.path().join("c.urdf"), "<robot").unwrap();
    assert_eq!(run(&["--exit-zero"]).0, Some(2));
}
