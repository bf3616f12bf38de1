//! fix: per-fix diffs, byte-for-byte preservation outside the edits,
//! idempotence, and files never lost.

use std::path::Path;

use assert_cmd::Command;
use urdf_tool::diagnostic::Safety;
use urdf_tool::fix::{FixRun, fix};
use urdf_tool::lint::REGISTRY;
use urdf_tool::source::Source;

use crate::common;

fn tool() -> Command {
    let mut c = Command::cargo_bin("urdf-tool").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn run(unsafe_fixes: bool) -> FixRun {
    FixRun {
        unsafe_fixes,
        ..FixRun::default()
    }
}

fn fixed(path: &Path, run: &FixRun) -> urdf_tool::fix::Outcome {
    let source = Source::read(path, u64::MAX).unwrap();
    fix(&source, run).unwrap_or_else(|u| panic!("{}: {:?}", path.display(), u.diagnostics))
}

/// Applying the fix to its own output changes nothing.
fn assert_idempotent(path: &Path, outcome: &urdf_tool::fix::Outcome, run: &FixRun) {
    let again = fix(&Source::new(path, outcome.fixed.clone()), run).unwrap();
    assert_eq!(
        again.fixed,
        outcome.fixed,
        "{}: fixing the fixed file changed it",
        path.display()
    );
    assert!(
        again.applied.is_empty(),
        "{}: {:?}",
        path.display(),
        again.applied
    );
}

/// Every byte outside the first pass's edits is in the output, in order and
/// unchanged (checked segment by segment, independently of `apply`).
fn assert_only_edits_changed(original: &str, outcome: &urdf_tool::fix::Outcome) {
    let mut edits = outcome.first_pass_edits.clone();
    edits.sort_by_key(|e| e.range.start);
    let mut at_original = 0;
    let mut at_fixed = 0;
    for e in &edits {
        let keep = &original[at_original..e.range.start];
        assert_eq!(
            &outcome.fixed[at_fixed..at_fixed + keep.len()],
            keep,
            "text outside the edits changed"
        );
        at_fixed += keep.len() + e.content.len();
        at_original = e.range.end;
    }
    if outcome.passes == 1 {
        assert_eq!(
            &outcome.fixed[at_fixed..],
            &original[at_original..],
            "text after the last edit changed"
        );
    }
}

#[test]
fn every_fix_has_a_fixture_and_a_stable_diff() {
    for spec in REGISTRY.iter().filter(|s| s.fix.is_some()) {
        let rule = spec.rule;
        let file = format!("fixtures/rules/{}.urdf", rule.name());
        let mut cmd = tool();
        cmd.arg("fix").arg(&file);
        if spec.fix.is_some_and(|(s, _)| s == Safety::Unsafe) {
            cmd.arg("--unsafe");
        }
        let out = cmd.output().unwrap();
        let stdout = String::from_utf8(out.stdout).unwrap();
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(
            out.status.code(),
            Some(1),
            "{file}: a fix applies\n{stdout}{stderr}"
        );
        assert!(
            stderr.contains(&format!("[{}/{}]", rule.code(), rule.name())),
            "{file}\n{stderr}"
        );
        insta::assert_snapshot!(
            format!("fix_{}", rule.name()),
            format!("{stdout}\n{stderr}")
        );
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(&file);
        let r = run(true);
        let outcome = fixed(&path, &r);
        assert_idempotent(&path, &outcome, &r);
        assert_only_edits_changed(&outcome.original, &outcome);
    }
}

#[test]
fn unsafe_fixes_wait_for_the_flag() {
    let out = tool()
        .args(["fix", "fixtures/rules/mimic-zero-multiplier.urdf"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "nothing safe to change");
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("unsafe fix, not applied without --unsafe"),
        "{stderr}"
    );
}

#[test]
fn foreign_content_and_line_endings_survive() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/fix/foreign_content.urdf");
    let original = std::fs::read_to_string(&path).unwrap();
    let r = run(false);
    let outcome = fixed(&path, &r);
    assert_eq!(outcome.applied.len(), 3, "{:?}", outcome.applied);
    assert_only_edits_changed(&original, &outcome);
    for kept in [
        "drake:custom=\"kept\"",
        "<drake:rotor_inertia value=\"0.01\"/>",
        "<gazebo reference=\"link1\">",
        "<ros2_control",
        "<transmission name=\"t1\">",
        "<!-- link1 has no inertial",
    ] {
        assert!(outcome.fixed.contains(kept), "{kept} was lost");
    }
    assert!(
        !outcome.fixed.replace("\r\n", "").contains('\n'),
        "a bare LF was written into a CRLF file"
    );
    assert!(
        outcome.fixed.contains("\t\t<inertial>\r\n\t\t\t<origin"),
        "indentation not followed"
    );
    assert_idempotent(&path, &outcome, &r);
    // --strip removes exactly those blocks, whole lines.
    let stripped = fix(
        &Source::new(&path, original.clone()),
        &FixRun {
            strip: vec!["gazebo".into(), "ros2_control".into()],
            ..FixRun::default()
        },
    )
    .unwrap();
    assert!(!stripped.fixed.contains("<gazebo") && !stripped.fixed.contains("<ros2_control"));
    assert!(stripped.fixed.contains("<transmission"));
    assert!(
        stripped.fixed.contains("\t</transmission>\r\n</robot>"),
        "{}",
        stripped.fixed
    );
}

#[test]
#[ignore = "needs ../shared/robots"]
fn shared_robots_are_fixed_in_place_only_and_idempotently() {
    let files = [
        "ur5/ur5.urdf",
        "ur5e/ur5e.urdf",
        "panda/panda.urdf",
        "xarm7/xarm7.urdf",
        "tiago/tiago.urdf",
    ];
    for (file, path) in files.iter().zip(common::shared_robot_files(&files)) {
        let original = std::fs::read_to_string(&path).unwrap();
        let r = run(false);
        let outcome = fixed(&path, &r);
        assert_only_edits_changed(&original, &outcome);
        assert_idempotent(&path, &outcome, &r);
        // What a safe fix covers is gone from the output.
        for u in &outcome.unfixed {
            let spec = REGISTRY.iter().find(|s| s.rule.code() == u.code).unwrap();
            assert!(
                spec.fix.is_none()
                    || u.reason.starts_with("no fix")
                    || u.reason.starts_with("unsafe"),
                "{file}: {} left: {}",
                u.rule,
                u.reason
            );
        }
    }
    // TIAGo's antenna tensors are the only safe repairs on the shared robots.
    let outcome = fixed(&common::shared_robot_file("tiago/tiago.urdf"), &run(false));
    let fixed_rules: Vec<&str> = outcome.applied.iter().map(|a| a.rule).collect();
    assert_eq!(
        fixed_rules,
        [
            "inertia-not-positive-definite",
            "inertia-not-positive-definite"
        ]
    );
}

#[test]
fn writing_is_atomic_and_never_overwrites_unasked() {
    let dir = tempfile::tempdir().unwrap();
    let robot = dir.path().join("robot.urdf");
    let fixture =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/rules/joint-limit-inverted.urdf");
    let original = std::fs::read_to_string(&fixture).unwrap();
    std::fs::write(&robot, &original).unwrap();
    let out_path = dir.path().join("out.urdf");
    std::fs::write(&out_path, "existing").unwrap();
    let out = tool()
        .arg("fix")
        .arg(&robot)
        .arg("-o")
        .arg(&out_path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "an existing OUT needs --force");
    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "existing");
    let out = tool()
        .arg("fix")
        .arg(&robot)
        .arg("-o")
        .arg(&out_path)
        .arg("--force")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        std::fs::read_to_string(&out_path)
            .unwrap()
            .contains("lower=\"-1.5\" upper=\"1.5\"")
    );
    assert_eq!(
        std::fs::read_to_string(&robot).unwrap(),
        original,
        "the input is untouched without --in-place"
    );
    let out = tool()
        .arg("fix")
        .arg(&robot)
        .arg("-o")
        .arg(&out_path)
        .arg("--in-place")
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "-o and --in-place together are refused"
    );
    let out = tool()
        .arg("fix")
        .arg(&robot)
        .arg("--in-place")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(
        std::fs::read_to_string(dir.path().join("robot.urdf.bak")).unwrap(),
        original
    );
    assert!(
        std::fs::read_to_string(&robot)
            .unwrap()
            .contains("lower=\"-1.5\" upper=\"1.5\"")
    );
    // A read-only folder: the write fails, the original is intact, exit 2.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let ro = dir.path().join("ro");
        std::fs::create_dir(&ro).unwrap();
        let locked = ro.join("robot.urdf");
        std::fs::write(&locked, &original).unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
        let out = tool()
            .arg("fix")
            .arg(&locked)
            .args(["--in-place", "--no-backup"])
            .output()
            .unwrap();
        let writable = std::fs::metadata(&ro).unwrap().permissions().mode() & 0o200 != 0;
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
        // root may write anyway; then the fix simply succeeded.
        if out.status.code() == Some(2) {
            assert_eq!(std::fs::read_to_string(&locked).unwrap(), original);
            assert_eq!(
                std::fs::read_dir(&ro).unwrap().count(),
                1,
                "no temporary file left"
            );
        } else {
            assert!(writable || out.status.code() == Some(0));
        }
    }
}

#[test]
fn json_lists_applied_fixes() {
    let out = tool()
        .args([
            "fix",
            "fixtures/fix/foreign_content.urdf",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["changed"], true);
    assert_eq!(v["density_kg_m3"], 2700.0);
    let applied = v["applied"].as_array().unwrap();
    assert_eq!(applied.len(), 3);
    for a in applied {
        for key in [
            "code", "rule", "line", "element", "before", "after", "title", "safety",
        ] {
            assert!(a.get(key).is_some(), "{key}");
        }
    }
    let limit = applied
        .iter()
        .find(|a| a["rule"] == "joint-limit-inverted")
        .unwrap();
    assert_eq!(limit["element"], "joint[joint1]/limit");
    assert_eq!(limit["before"], "-2.5\" lower=\"2.5");
    assert_eq!(limit["after"], "2.5\" lower=\"-2.5");
}

/// SIGINT at any moment of `fix --in-place`: the file is the original or the
/// complete repair, never a mix, and no temporary file is left behind.
#[cfg(unix)]
#[test]
fn an_interrupted_in_place_fix_leaves_a_whole_file() {
    let dir = tempfile::tempdir().unwrap();
    let robot = dir.path().join("big.urdf");
    // Many inverted limits, so the fix has real work and a large file to write.
    let mut s = String::from("<robot name=\"big\">\n<link name=\"l0\"/>\n");
    for i in 1..=6000 {
        s.push_str(&format!(
            "<link name=\"l{i}\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><axis xyz=\"0 0 1\"/><limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        ));
    }
    s.push_str("</robot>\n");
    let mut outcomes = (0, 0);
    for delay_ms in [0u64, 20, 100, 300, 600, 900, 1100, 1300, 1600, 2500] {
        std::fs::write(&robot, &s).unwrap();
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_urdf-tool"))
            .arg("fix")
            .arg(&robot)
            .args(["--in-place", "--no-backup"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = std::process::Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status();
        let _ = child.wait();
        let now = std::fs::read_to_string(&robot).unwrap();
        // Swapping "1" and "-1" keeps the length: a whole fix has none left.
        let whole_fix = !now.contains("lower=\"1\" upper=\"-1\"")
            && now.ends_with("</robot>\n")
            && now.len() == s.len();
        assert!(
            now == s || whole_fix,
            "after SIGINT at {delay_ms} ms the file is neither the original nor the whole fix"
        );
        if now == s {
            outcomes.0 += 1;
        } else {
            outcomes.1 += 1;
        }
        let leftovers: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(leftovers.len(), 1, "left behind: {leftovers:?}");
    }
    eprintln!(
        "interrupted fix: {} runs left the original, {} the whole fix",
        outcomes.0, outcomes.1
    );
}

#[test]
fn a_latin1_file_is_validated_but_never_rewritten_as_utf8() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.urdf");
    // A fixable finding (a trailing space in `effort`) in a Latin-1 file.
    let bytes = b"<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n\
        <robot name=\"r\"><!-- Gel\xe9nk -->\
        <link name=\"a\"/><link name=\"b\"/>\
        <joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>\
        <limit lower=\"-1\" upper=\"1\" effort=\"1 \" velocity=\"1\"/></joint></robot>";
    std::fs::write(&path, bytes).unwrap();
    let validate = tool()
        .args(["validate", "--no-round-trip"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(validate.status.code(), Some(1), "{validate:?}");
    tool().arg("fix").arg(&path).assert().code(2);
    assert_eq!(std::fs::read(&path).unwrap(), bytes.to_vec());
}
