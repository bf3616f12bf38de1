//! How every command writes files: a new file honours the umask, a
//! replaced file keeps its mode, a symbolic link is written through to its
//! target, and an interrupted run leaves no temporary file behind.

use std::path::Path;
use std::process::Command;

use crate::common;

fn tool() -> String {
    assert_cmd::cargo::cargo_bin("urdf-tool")
        .display()
        .to_string()
}

/// Runs `urdf-tool ARGS` under `umask` through the shell.
fn under_umask(umask: &str, args: &[&str]) -> std::process::Output {
    let quoted: Vec<String> = args.iter().map(|a| format!("'{a}'")).collect();
    Command::new("sh")
        .args([
            "-c",
            &format!("umask {umask}; exec '{}' {}", tool(), quoted.join(" ")),
        ])
        .output()
        .unwrap()
}

#[cfg(unix)]
fn mode(path: &Path) -> u32 {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path).unwrap().permissions().mode() & 0o777
}

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

#[cfg(unix)]
#[test]
fn outputs_honour_the_umask_and_replaced_files_keep_their_mode() {
    let dir = tempfile::tempdir().unwrap();
    let robot = common::fixture("arm_6r.urdf");
    let robot = robot.to_str().unwrap();
    let json = dir.path().join("ws.json");
    let stl = dir.path().join("ws.stl");
    for (umask, want) in [("022", 0o644), ("077", 0o600), ("002", 0o664)] {
        let _ = std::fs::remove_file(&json);
        let _ = std::fs::remove_file(&stl);
        let out = under_umask(
            umask,
            &[
                "workspace",
                robot,
                "--samples",
                "2000",
                "--quiet",
                "--json",
                json.to_str().unwrap(),
                "--stl",
                stl.to_str().unwrap(),
            ],
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(mode(&json), want, "umask {umask}: workspace --json");
        assert_eq!(mode(&stl), want, "umask {umask}: workspace --stl");
    }
    // A file that exists keeps its mode whatever the umask.
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&json, std::fs::Permissions::from_mode(0o640)).unwrap();
    let out = under_umask(
        "077",
        &[
            "workspace",
            robot,
            "--samples",
            "2000",
            "--quiet",
            "--json",
            json.to_str().unwrap(),
        ],
    );
    assert!(out.status.success());
    assert_eq!(mode(&json), 0o640);
    // fix -o writes a new file with the umask's mode.
    let fixed = dir.path().join("fixed.urdf");
    let out = under_umask(
        "022",
        &[
            "fix",
            common::fixture("rules/non-unit-joint-axis.urdf")
                .to_str()
                .unwrap(),
            "-o",
            fixed.to_str().unwrap(),
        ],
    );
    assert!(fixed.is_file(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(mode(&fixed), 0o644);
    assert!(leftovers(dir.path()).is_empty());
}

/// `fix --in-place` on a link of a ROS symlink-install tree fixes the file
/// in the source tree and leaves the link a link.
#[cfg(unix)]
#[test]
fn fix_in_place_writes_through_a_symlink() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("src/arm_description/urdf");
    let install = dir
        .path()
        .join("install/arm_description/share/arm_description/urdf");
    std::fs::create_dir_all(&src).unwrap();
    std::fs::create_dir_all(&install).unwrap();
    let real = src.join("arm.urdf");
    std::fs::copy(common::fixture("rules/non-unit-joint-axis.urdf"), &real).unwrap();
    let link = install.join("arm.urdf");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let before = std::fs::read_to_string(&real).unwrap();
    let out = Command::new(tool())
        .args(["fix", link.to_str().unwrap(), "--in-place", "--no-backup"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let after = std::fs::read_to_string(&real).unwrap();
    assert_ne!(before, after, "the real file was fixed");
    assert!(leftovers(&src).is_empty() && leftovers(&install).is_empty());
}

/// SIGINT or SIGTERM while `workspace --points` streams a large CSV: exit
/// 130 (the interrupt handler's code for both), no temporary file, no target.
#[cfg(unix)]
#[test]
fn an_interrupted_write_leaves_no_temporary_file() {
    for signal in ["INT", "TERM"] {
        let dir = tempfile::tempdir().unwrap();
        let points = dir.path().join("points.csv");
        let mut child = Command::new(tool())
            .args([
                "workspace",
                common::fixture("arm_6r.urdf").to_str().unwrap(),
                "--samples",
                "200000000",
                "--quiet",
                "--points",
                points.to_str().unwrap(),
            ])
            .spawn()
            .unwrap();
        // Wait until the temporary file exists (the sampling is under way).
        let started = std::time::Instant::now();
        while leftovers(dir.path()).is_empty() {
            assert!(
                started.elapsed().as_secs() < 60,
                "no temporary file appeared"
            );
            assert!(
                child.try_wait().unwrap().is_none(),
                "finished before the signal"
            );
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let status = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let exit = child.wait().unwrap();
        assert_eq!(exit.code(), Some(130), "SIG{signal}");
        assert!(
            leftovers(dir.path()).is_empty(),
            "SIG{signal}: {:?}",
            leftovers(dir.path())
        );
        assert!(!points.exists());
    }
}

/// `validate DIR` walks as ripgrep does: .gitignore'd folders (build/,
/// install/), hidden ones and --exclude globs are left out, and a note on
/// stderr says which and why.
#[test]
fn folders_are_walked_as_ripgrep_walks_them() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    for d in [".git", "build", "install", "robots/arm", ".cache"] {
        std::fs::create_dir_all(root.join(d)).unwrap();
    }
    std::fs::write(root.join(".gitignore"), "build/\ninstall/\n").unwrap();
    for f in [
        "build/a.urdf",
        "install/b.urdf",
        ".cache/c.urdf",
        "robots/arm/arm.urdf",
        "robots/old.urdf",
    ] {
        std::fs::copy(common::fixture("arm_6r.urdf"), root.join(f)).unwrap();
    }
    let out = Command::new(tool())
        .current_dir(root)
        .args([
            "validate",
            ".",
            "--exclude",
            "old*",
            "--no-round-trip",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let checked: Vec<&str> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["path"].as_str().unwrap())
        .collect();
    assert_eq!(checked, ["./robots/arm/arm.urdf"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("note: skipped .cache/ (hidden); build/, install/ (.gitignore); robots/old.urdf (--exclude old*)"),
        "{stderr}"
    );
    // A file named explicitly is checked even where a walk would skip it;
    // --quiet says nothing about skipping.
    let out = Command::new(tool())
        .current_dir(root)
        .args(["validate", "build/a.urdf", ".", "--no-round-trip", "-q"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("in 3 files"), "{stdout}");
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
