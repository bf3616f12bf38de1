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
         <xacro:arg name=\"arm_type\"/>\n<link name=\"$(arg arm_type)_base\"/>\n</robot>\n",
    )
    .unwrap();
    let (code, out, err) = run(&["validate", dir.path().to_str().unwrap(), "--no-round-trip"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(out.contains("arm_type"), "{out}");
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
