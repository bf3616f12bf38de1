//! Real repositories as they are laid out: which files are robots, which
//! folders a walk leaves out (fixtures/repository is a synthetic colcon
//! workspace: a description package with robots, macro libraries, and a
//! `build/` folder under COLCON_IGNORE).

use assert_cmd::Command;

use crate::common;

fn tool() -> Command {
    Command::cargo_bin("urdf-tool").unwrap()
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = tool().args(args).output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn a_folder_walk_checks_robots_of_any_xacro_name_and_counts_libraries_apart() {
    let root = common::fixture("repository");
    let (code, out, err) = run(&[
        "validate",
        root.to_str().unwrap(),
        "--no-round-trip",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let paths = |key: &str| -> Vec<String> {
        v[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| {
                let p = f["path"].as_str().unwrap();
                p[p.find("repository/").unwrap()..].to_string()
            })
            .collect()
    };
    // A robot named *.xacro (not *.urdf.xacro) is checked.
    assert_eq!(
        paths("files"),
        [
            "repository/src/arm_description/robots/arm_left.xacro",
            "repository/src/arm_description/urdf/arm.urdf.xacro",
        ]
    );
    // Libraries get no finding, whatever their name or root element.
    assert_eq!(
        paths("libraries"),
        [
            "repository/src/arm_description/urdf/arm_macro.xacro",
            "repository/src/arm_description/urdf/common.urdf.xacro",
            "repository/src/arm_description/urdf/materials.xacro",
        ]
    );
    assert!(
        v["libraries"][2]["why"]
            .as_str()
            .unwrap()
            .contains("root element is <root>"),
        "{}",
        v["libraries"]
    );
    assert_eq!(v["summary"]["files"], 2);
    assert_eq!(v["summary"]["libraries"], 3);
    // build/ holds COLCON_IGNORE (and a broken copy that would be an error).
    assert!(err.contains("build/ (COLCON_IGNORE)"), "{err}");
}

#[test]
fn the_text_summary_counts_libraries_and_verbose_lists_them() {
    let root = common::fixture("repository");
    let (code, out, err) = run(&["validate", root.to_str().unwrap(), "--no-round-trip"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.ends_with(
            "in 2 files (3 macro libraries skipped: not a robot, --verbose lists them)\n"
        ),
        "{out}"
    );
    assert!(!err.contains("not a robot"), "{err}");
    let (_, _, err) = run(&[
        "validate",
        root.to_str().unwrap(),
        "--no-round-trip",
        "--verbose",
    ]);
    assert_eq!(err.matches(": not a robot: ").count(), 3, "{err}");
    assert!(err.contains("arm_macro.xacro: not a robot: its expansion has no <link>"));
}

#[test]
fn a_library_given_by_name_passes_validate_and_other_commands_say_it_is_no_robot() {
    let lib = common::fixture("repository/src/arm_description/urdf/arm_macro.xacro");
    let lib = lib.to_str().unwrap();
    // As the pre-commit hook passes staged files: no error for a library.
    let (code, out, err) = run(&["validate", lib, "--no-round-trip"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("in 0 files (1 macro library skipped"), "{out}");
    let (code, _, err) = run(&["fk", lib, "--q", "0"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("arm_macro.xacro: not a robot: its expansion has no <link>"),
        "{err}"
    );
}

#[test]
fn a_robot_that_needs_an_argument_nobody_gave_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("arm.xacro");
    std::fs::write(
        &path,
        "<robot name=\"arm\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
         <link name=\"$(arg arm_type)_base\"/>\n</robot>\n",
    )
    .unwrap();
    let (code, out, err) = run(&["validate", dir.path().to_str().unwrap(), "--no-round-trip"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        out.contains("undefined substitution argument arm_type"),
        "{out}"
    );
    assert!(out.contains("arm_type:=VALUE"), "{out}");
    assert!(!out.contains("macro librar"), "{out}");
}

#[test]
fn every_ignore_marker_of_colcon_ament_and_catkin_leaves_its_folder_out() {
    for marker in ["COLCON_IGNORE", "AMENT_IGNORE", "CATKIN_IGNORE"] {
        let dir = tempfile::tempdir().unwrap();
        let arm = std::fs::read(common::fixture("arm_6r.urdf")).unwrap();
        for sub in ["src", "install"] {
            std::fs::create_dir(dir.path().join(sub)).unwrap();
            std::fs::write(dir.path().join(sub).join("arm.urdf"), &arm).unwrap();
        }
        std::fs::write(dir.path().join("install").join(marker), "").unwrap();
        let (code, out, err) = run(&["validate", dir.path().to_str().unwrap(), "--no-round-trip"]);
        assert_eq!(code, 0, "{out}{err}");
        assert!(out.ends_with("in 1 file\n"), "{marker}: {out}");
        assert!(err.contains(&format!("install/ ({marker})")), "{err}");
    }
}

/// An arm with a parallel gripper and a TCP, written as Franka writes
/// theirs: the fingers are the longest chain, the TCP is the tool frame.
fn gripper_arm(tcp_z_m: f64) -> String {
    let joint = |name: &str, kind: &str, parent: &str, child: &str, xyz: &str, extra: &str| {
        format!(
            "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"{xyz}\"/><axis xyz=\"0 1 0\"/>\
             <limit lower=\"-2\" upper=\"2\" effort=\"10\" velocity=\"1\"/>{extra}</joint>\n"
        )
    };
    let link = |name: &str| {
        format!(
            "<link name=\"{name}\"><inertial><mass value=\"1\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n"
        )
    };
    let mut s = String::from("<robot name=\"gripper_arm\">\n");
    for l in [
        "base",
        "l1",
        "l2",
        "hand",
        "leftfinger",
        "rightfinger",
        "hand_tcp",
    ] {
        s += &link(l);
    }
    s += &joint("j1", "revolute", "base", "l1", "0 0 0.3", "");
    s += &joint("j2", "revolute", "l1", "l2", "0 0 0.4", "");
    s += &joint("hand_joint", "fixed", "l2", "hand", "0 0 0.1", "");
    s += &joint(
        "finger_joint1",
        "prismatic",
        "hand",
        "leftfinger",
        "0 0 0.05",
        "",
    );
    s += &joint(
        "finger_joint2",
        "prismatic",
        "hand",
        "rightfinger",
        "0 0 0.05",
        "<mimic joint=\"finger_joint1\"/>",
    );
    s += &joint(
        "tcp_joint",
        "fixed",
        "hand",
        "hand_tcp",
        &format!("0 0 {tcp_z_m}"),
        "",
    );
    s + "</robot>\n"
}

#[test]
fn the_default_chain_ends_at_the_tool_frame_not_a_finger() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("arm.urdf");
    std::fs::write(&path, gripper_arm(0.1034)).unwrap();
    let (code, _, err) = run(&["fk", path.to_str().unwrap(), "--q", "0,0"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.starts_with(
            "chain: base -> hand_tcp (2 coordinates: j1, j2; base default, tip default = tool frame"
        ),
        "{err}"
    );
}

#[test]
fn diff_fails_the_documented_gate_on_a_10_mm_tcp_change() {
    let dir = tempfile::tempdir().unwrap();
    let (old, new) = (dir.path().join("old.urdf"), dir.path().join("new.urdf"));
    std::fs::write(&old, gripper_arm(0.1034)).unwrap();
    std::fs::write(&new, gripper_arm(0.1134)).unwrap();
    // As docs/ci.md gates a pull request.
    let (code, out, err) = run(&[
        "diff",
        old.to_str().unwrap(),
        new.to_str().unwrap(),
        "--fail-above",
        "1mm,0.1deg,5%",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("hand_tcp"), "{out}");
}

/// A xacro robot whose link name needs the `n` argument (no default).
fn needs_arg(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("arm.urdf.xacro");
    std::fs::write(
        &path,
        "<robot name=\"arm\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
         <link name=\"$(arg n)\"/><link name=\"tool0\"><inertial><mass value=\"1\"/>\
         <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n\
         <joint name=\"j\" type=\"revolute\"><parent link=\"$(arg n)\"/><child link=\"tool0\"/>\
         <axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>\n",
    )
    .unwrap();
    path
}

#[test]
fn every_command_takes_both_spellings_of_a_xacro_argument() {
    let dir = tempfile::tempdir().unwrap();
    let path = needs_arg(dir.path());
    let p = path.to_str().unwrap();
    let commands: [&[&str]; 9] = [
        &["validate", p, "--no-round-trip"],
        &["info", p],
        &["fk", p, "--q", "0"],
        &["ik", p, "--target", "0 0 0 0 0 0 1"],
        &["dynamics", p, "--q", "0"],
        &["xacro", p],
        &["workspace", p, "--samples", "50"],
        &["fix", p, "-o", "-"],
        &["collide", p, "--q", "0"],
    ];
    for command in commands {
        let (code, out, err) = run(command);
        assert_eq!(code, 2, "{command:?} without the argument: {out}{err}");
        assert!(
            format!("{out}{err}").contains("n:=VALUE"),
            "{command:?}: {out}{err}"
        );
        for spelling in [["n:=base"].as_slice(), ["--arg", "n:=base"].as_slice()] {
            let mut args: Vec<&str> = command.to_vec();
            // After the file, as xacro and ROS write it.
            args.splice(2..2, spelling.iter().copied());
            let out = tool().current_dir(dir.path()).args(&args).output().unwrap();
            let code = out.status.code().unwrap();
            assert!(
                code == 0 || code == 1,
                "{args:?}: {}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
        }
    }
    let (code, out, err) = run(&["diff", p, p, "n:=base"]);
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn the_configurations_per_file_args_apply_to_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let path = needs_arg(dir.path());
    std::fs::write(
        dir.path().join("urdf-tool.toml"),
        "[xacro]\nper-file-args = { \"arm.urdf.xacro\" = { n = \"base\" } }\n",
    )
    .unwrap();
    let p = path.to_str().unwrap();
    for command in [
        vec!["info", p],
        vec!["fk", p, "--q", "0"],
        vec!["xacro", p],
        vec!["validate", p, "--no-round-trip"],
    ] {
        let (code, out, err) = run(&command);
        assert_eq!(code, 0, "{command:?}: {out}{err}");
    }
    let (_, urdf, _) = run(&["xacro", p]);
    assert!(urdf.contains("<link name=\"base\"/>"), "{urdf}");
    // The command line wins over the file.
    let (_, urdf, _) = run(&["xacro", p, "n:=other"]);
    assert!(urdf.contains("<link name=\"other\"/>"), "{urdf}");
}

#[test]
fn rules_lists_every_rule_as_json() {
    let (code, out, _) = run(&["rules", "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let codes: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["code"].as_str().unwrap())
        .collect();
    let all: Vec<&str> = urdf_tool::diagnostic::Rule::ALL
        .iter()
        .map(|r| r.code())
        .collect();
    assert_eq!(codes, all);
    let (_, one, _) = run(&["rules", "missing-inertial", "--format", "json"]);
    let one: serde_json::Value = serde_json::from_str(&one).unwrap();
    assert_eq!(one["code"], "U101");
    assert_eq!(one["fix"], "safe");
    assert!(one["example"].as_str().unwrap().contains("<link"));
}

/// An arm whose inertials live in a YAML file named by a xacro argument, as
/// UR, Franka and xArm keep theirs.
fn yaml_arm(dir: &std::path::Path, mass: &str) -> std::path::PathBuf {
    let inertia = "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>";
    std::fs::write(
        dir.join("inertia.yaml"),
        format!("# inertials, kg\nlink1:\n  mass: {mass}   # from CAD\nlink2: {{mass: 2.0}}\n"),
    )
    .unwrap();
    let top = dir.join("arm.urdf.xacro");
    std::fs::write(
        &top,
        format!(
            "<robot name=\"arm\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
             <xacro:property name=\"inertials\" value=\"${{xacro.load_yaml('$(arg config)')}}\"/>\n\
             <xacro:macro name=\"arm_link\" params=\"name\">\n\
             <link name=\"${{name}}\"><inertial><mass value=\"${{inertials[name]['mass']}}\"/>{inertia}</inertial></link>\n\
             </xacro:macro>\n<xacro:arm_link name=\"link1\"/>\n<xacro:arm_link name=\"link2\"/>\n\
             <joint name=\"j\" type=\"revolute\"><parent link=\"link1\"/><child link=\"link2\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</robot>\n"
        ),
    )
    .unwrap();
    top
}

#[test]
fn a_value_from_yaml_is_located_in_the_yaml_with_either_argument_spelling() {
    let dir = tempfile::tempdir().unwrap();
    let top = yaml_arm(dir.path(), "-1.5");
    let top = top.to_str().unwrap();
    for spelling in [
        ["config:=inertia.yaml"].as_slice(),
        ["--arg", "config:=inertia.yaml"].as_slice(),
    ] {
        let mut args = vec!["validate", top];
        args.extend_from_slice(spelling);
        args.extend(["--no-round-trip", "--format", "concise"]);
        let out = tool().current_dir(dir.path()).args(&args).output().unwrap();
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(
            text.contains("inertia.yaml:3:9: U102"),
            "{spelling:?}: {text}"
        );
    }
}

#[test]
fn fix_edits_the_yaml_scalar_and_keeps_the_rest_of_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let top = yaml_arm(dir.path(), "1.5");
    // Inverted limits, written in a second YAML file.
    std::fs::write(
        dir.path().join("limits.yaml"),
        "j:\n  lower: 1.0  # rad\n  upper: -1.0\n",
    )
    .unwrap();
    let text = std::fs::read_to_string(&top).unwrap().replace(
        "lower=\"-1\" upper=\"1\"",
        "lower=\"${xacro.load_yaml('limits.yaml').j.lower}\" upper=\"${xacro.load_yaml('limits.yaml')['j']['upper']}\"",
    );
    std::fs::write(&top, text).unwrap();
    let out = tool()
        .current_dir(dir.path())
        .args([
            "fix",
            top.to_str().unwrap(),
            "config:=inertia.yaml",
            "--in-place",
            "--no-backup",
        ])
        .output()
        .unwrap();
    let said = format!(
        "{}{}",
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap()
    );
    assert!(said.contains("wrote limits.yaml"), "{said}");
    assert!(
        said.contains("fixed limits.yaml:2:10 [U202/joint-limit-inverted]"),
        "{said}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("limits.yaml")).unwrap(),
        "j:\n  lower: -1.0  # rad\n  upper: 1.0\n"
    );
}

#[test]
fn a_diff_of_a_yaml_value_points_at_the_yaml_lines() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let (old, new) = (yaml_arm(a.path(), "1.5"), yaml_arm(b.path(), "1.8"));
    let out = tool()
        .args([
            "diff",
            old.to_str().unwrap(),
            new.to_str().unwrap(),
            "--arg",
        ])
        .arg(format!("config:={}", "inertia.yaml"))
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        text.contains(&format!("{}/inertia.yaml:3:9", a.path().display()))
            && text.contains(&format!("{}/inertia.yaml:3:9", b.path().display())),
        "{text}{stderr}"
    );
}

#[test]
fn json_paths_are_all_relative_to_the_working_folder_under_it() {
    let dir = tempfile::tempdir().unwrap();
    let top = yaml_arm(dir.path(), "-1.5");
    // Given absolute, with the working folder above it.
    let out = tool()
        .current_dir(dir.path())
        .args([
            "validate",
            top.to_str().unwrap(),
            "config:=inertia.yaml",
            "--no-round-trip",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = &v["files"][0];
    assert_eq!(f["path"], "arm.urdf.xacro");
    let d = &f["diagnostics"][0];
    assert_eq!(d["file"], "inertia.yaml", "{d}");
    for n in d["notes"].as_array().unwrap() {
        assert_eq!(n["at"]["path"], "arm.urdf.xacro", "{n}");
    }
}

/// The pre-commit hooks hand validate the files its folder walk would take.
#[test]
fn the_pre_commit_pattern_matches_what_validate_walks() {
    let hooks = std::fs::read_to_string(common::fixture("../.pre-commit-hooks.yaml")).unwrap();
    let hooks: Vec<&str> = hooks.split("- id: ").skip(1).collect();
    assert_eq!(hooks.len(), 2);
    for hook in hooks {
        assert!(hook.contains("\n  files: \\.(urdf|xacro)$\n"), "{hook}");
        assert!(hook.contains("\n  exclude: \\.srdf\\.xacro$"), "{hook}");
    }
    // The same rule as the patterns, name by name.
    let by_pattern =
        |n: &str| (n.ends_with(".urdf") || n.ends_with(".xacro")) && !n.ends_with(".srdf.xacro");
    for name in [
        "arm.urdf",
        "arm.urdf.xacro",
        "kr10.xacro",
        "arm_macro.xacro",
        "arm.srdf.xacro",
        "arm.srdf",
        "robot.xml",
        "arm.urdf.bak",
    ] {
        assert_eq!(
            urdf_tool::validate::is_description_file(std::path::Path::new(name)),
            by_pattern(name),
            "{name}"
        );
    }
}

#[test]
fn an_item_of_a_yaml_list_is_located_in_the_yaml() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("seq.yaml"),
        "masses: [1.0, -2.0]\nmore:\n  - 3.0\n  - -4.0\n",
    )
    .unwrap();
    let inertia = "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/>";
    std::fs::write(
        dir.path().join("r.urdf.xacro"),
        format!(
            "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
             <xacro:property name=\"p\" value=\"${{xacro.load_yaml('seq.yaml')}}\"/>\n\
             <link name=\"a\"><inertial><mass value=\"${{p['masses'][1]}}\"/>{inertia}</inertial></link>\n\
             <link name=\"b\"><inertial><mass value=\"${{p.more[-1]}}\"/>{inertia}</inertial></link>\n\
             <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>\n"
        ),
    )
    .unwrap();
    let out = tool()
        .current_dir(dir.path())
        .args([
            "validate",
            "r.urdf.xacro",
            "--no-round-trip",
            "--format",
            "concise",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("seq.yaml:1:15: U102 link 'a'"), "{text}");
    assert!(text.contains("seq.yaml:4:5: U102 link 'b'"), "{text}");
}
