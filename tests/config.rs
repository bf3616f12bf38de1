//! `urdf-tool.toml`, inline suppressions, `validate --fix`, the concise
//! format, `urdf-tool config`, completions and man pages, end to end
//! through the binary, each in a temporary repository of its own.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

use crate::common;

fn tool() -> Command {
    Command::cargo_bin("urdf-tool").unwrap()
}

/// A link with mass and collision geometry (no finding of its own).
fn link(name: &str) -> String {
    format!(
        r#"  <link name="{name}">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
"#
    )
}

/// A revolute joint `name` from `parent` to `child` with these limits.
fn joint(name: &str, parent: &str, child: &str, lower: f64, upper: f64) -> String {
    format!(
        r#"  <joint name="{name}" type="revolute">
    <parent link="{parent}"/>
    <child link="{child}"/>
    <axis xyz="0 0 1"/>
    <limit lower="{lower}" upper="{upper}" effort="10" velocity="1"/>
  </joint>
"#
    )
}

/// Two joints whose ranges exclude 0: two zero-configuration-outside-limits
/// (U207) warnings, nothing else. `before` is put before each joint.
fn two_warnings(before: [&str; 2]) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"t\">\n{}{}{}{}{}{}{}</robot>\n",
        link("base"),
        link("l1"),
        link("l2"),
        before[0],
        joint("j1", "base", "l1", 0.5, 1.5),
        before[1],
        joint("j2", "l1", "l2", 0.5, 1.5),
    )
}

/// A temporary repository (a folder holding `.git`) with these files.
fn repo(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join(".git")).unwrap();
    write(dir.path(), files);
    dir
}

fn write(root: &Path, files: &[(&str, &str)]) {
    for (name, text) in files {
        let path = root.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
}

/// `validate ARGS` run in `dir`: exit code, stdout, stderr.
fn validate_in(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = tool()
        .current_dir(dir)
        .arg("validate")
        .args(args)
        .args(["--no-round-trip", "--color", "never"])
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn concise(dir: &Path, args: &[&str]) -> (i32, Vec<String>) {
    let mut all = args.to_vec();
    all.extend(["--format", "concise"]);
    let (code, out, err) = validate_in(dir, &all);
    assert!(code != 2, "{err}");
    (code, out.lines().map(str::to_string).collect())
}

#[test]
fn concise_format_is_one_line_per_finding_with_file_line_column_code() {
    let dir = repo(&[("arm.urdf", &two_warnings(["", ""]))]);
    let (code, lines) = concise(dir.path(), &["arm.urdf"]);
    assert_eq!(code, 0, "warnings do not fail by default");
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(lines[0].starts_with("arm.urdf:19:19: U207 "), "{lines:?}");
    assert!(lines[0].contains(": U207 joint 'j1'"), "{lines:?}");
    assert!(lines[1].contains(": U207 joint 'j2'"), "{lines:?}");
}

#[test]
fn summaries_use_singular_and_plural_forms() {
    let dir = repo(&[
        ("two.urdf", &two_warnings(["", ""])),
        (
            "one.urdf",
            &two_warnings(["", "<!-- urdf-tool: ignore U207 -->\n"]),
        ),
    ]);
    let (_, out, _) = validate_in(dir.path(), &["one.urdf"]);
    assert!(out.contains("1 warning,"), "{out}");
    assert!(out.contains("1 file"), "{out}");
    let (_, out, _) = validate_in(dir.path(), &["two.urdf", "one.urdf"]);
    assert!(out.contains("3 warnings,"), "{out}");
    assert!(out.contains("2 files"), "{out}");
}

#[test]
fn config_is_found_upward_and_not_above_the_repository_root() {
    let outer = tempfile::tempdir().unwrap();
    // Above the repository: must not be read (it would fail the run).
    write(outer.path(), &[("urdf-tool.toml", "not toml at all [[[\n")]);
    let root = outer.path().join("repo");
    std::fs::create_dir_all(root.join(".git")).unwrap();
    write(
        &root,
        &[
            ("robots/deep/arm.urdf", &two_warnings(["", ""])),
            ("urdf-tool.toml", "[lint]\nfail-on = \"warning\"\n"),
        ],
    );
    let (code, lines) = concise(&root, &["robots/deep/arm.urdf"]);
    assert_eq!(
        code, 1,
        "fail-on from the repository root's file: {lines:?}"
    );
    // From a folder below, the same file governs.
    let (code, _) = concise(&root.join("robots"), &["deep/arm.urdf"]);
    assert_eq!(code, 1);
    // A nearer file wins over the root's (no merging, as ruff).
    write(
        &root,
        &[("robots/urdf-tool.toml", "[lint]\nignore = [\"U207\"]\n")],
    );
    let (code, lines) = concise(&root, &["robots/deep/arm.urdf"]);
    assert_eq!((code, lines.len()), (0, 0), "{lines:?}");
    // Without the repository marker the walk goes on up, to the bad file.
    std::fs::remove_dir(root.join(".git")).unwrap();
    std::fs::remove_file(root.join("robots/urdf-tool.toml")).unwrap();
    std::fs::remove_file(root.join("urdf-tool.toml")).unwrap();
    let (code, _, err) = validate_in(&root, &["robots/deep/arm.urdf"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("urdf-tool.toml:1:"), "{err}");
}

#[test]
fn config_flag_names_one_file_and_isolated_reads_none() {
    let dir = repo(&[
        ("arm.urdf", &two_warnings(["", ""])),
        ("urdf-tool.toml", "[lint]\nfail-on = \"warning\"\n"),
        (
            "other.toml",
            "[lint]\nignore = [\"zero-configuration-outside-limits\"]\n",
        ),
    ]);
    assert_eq!(concise(dir.path(), &["arm.urdf"]).0, 1);
    let (code, lines) = concise(dir.path(), &["arm.urdf", "--config", "other.toml"]);
    assert_eq!((code, lines.len()), (0, 0), "{lines:?}");
    let (code, lines) = concise(dir.path(), &["arm.urdf", "--isolated"]);
    assert_eq!((code, lines.len()), (0, 2), "{lines:?}");
    // A flag wins over the file.
    let (code, _) = concise(dir.path(), &["arm.urdf", "--fail-on", "error"]);
    assert_eq!(code, 0);
    let (code, _, err) = validate_in(dir.path(), &["arm.urdf", "--config", "missing.toml"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("missing.toml: "), "{err}");
}

#[test]
fn unknown_keys_and_rules_are_located_errors() {
    let dir = repo(&[
        ("arm.urdf", &two_warnings(["", ""])),
        (
            "urdf-tool.toml",
            "[lint]\nignore = [\"U207\"]\nfail_on = \"warning\"\n",
        ),
    ]);
    let (code, out, err) = validate_in(dir.path(), &["arm.urdf"]);
    assert_eq!(code, 2, "{out}");
    assert!(
        err.starts_with("urdf-tool.toml:3:1: error: unknown field `fail_on`"),
        "{err}"
    );
    assert!(!err.contains("error: error"), "one prefix: {err}");
    write(
        dir.path(),
        &[("urdf-tool.toml", "[lint]\nignore = [\"U207\", \"U2077\"]\n")],
    );
    let (code, _, err) = validate_in(dir.path(), &["arm.urdf"]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("urdf-tool.toml:2:19: error: no rule `U2077`; did you mean 'U207'?"),
        "{err}"
    );
    let (code, _, err) = validate_in(
        dir.path(),
        &["arm.urdf", "--isolated", "--select", "missing-inertia"],
    );
    assert_eq!(code, 2);
    assert!(err.contains("did you mean 'missing-inertial'?"), "{err}");
}

#[test]
fn per_file_ignores_apply_to_the_files_their_glob_matches() {
    let dir = repo(&[
        ("sim/arm.urdf", &two_warnings(["", ""])),
        ("real/arm.urdf", &two_warnings(["", ""])),
        (
            "urdf-tool.toml",
            "[lint.per-file-ignores]\n\"sim/*.urdf\" = [\"zero-configuration-outside-limits\"]\n",
        ),
    ]);
    let (_, lines) = concise(dir.path(), &["."]);
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(
        lines.iter().all(|l| l.starts_with("./real/arm.urdf:")),
        "{lines:?}"
    );
}

#[test]
fn severity_overrides_and_fail_on_set_the_exit_code() {
    let dir = repo(&[
        ("arm.urdf", &two_warnings(["", ""])),
        ("urdf-tool.toml", "[lint.severity]\nU207 = \"error\"\n"),
    ]);
    let (code, out, _) = validate_in(dir.path(), &["arm.urdf", "--format", "json"]);
    assert_eq!(code, 1, "an error now: {out}");
    assert!(out.contains("\"severity\": \"error\""), "{out}");
    write(
        dir.path(),
        &[(
            "urdf-tool.toml",
            "[lint.severity]\nU207 = \"info\"\n[lint]\nfail-on = \"warning\"\n",
        )],
    );
    assert_eq!(
        concise(dir.path(), &["arm.urdf"]).0,
        0,
        "info is below fail-on"
    );
    write(
        dir.path(),
        &[("urdf-tool.toml", "[lint]\nfail-on = \"info\"\n")],
    );
    assert_eq!(concise(dir.path(), &["arm.urdf"]).0, 1);
}

#[test]
fn select_and_extend_select_take_codes_names_and_prefixes() {
    let dir = repo(&[
        ("arm.urdf", &two_warnings(["", ""])),
        ("urdf-tool.toml", "[lint]\nselect = [\"U1\"]\n"),
    ]);
    assert_eq!(concise(dir.path(), &["arm.urdf"]).1.len(), 0);
    write(
        dir.path(),
        &[(
            "urdf-tool.toml",
            "[lint]\nselect = [\"U1\"]\nextend-select = [\"zero-configuration-outside-limits\"]\n",
        )],
    );
    assert_eq!(concise(dir.path(), &["arm.urdf"]).1.len(), 2);
    // --select replaces the file's selection.
    assert_eq!(
        concise(dir.path(), &["arm.urdf", "--select", "U4"]).1.len(),
        0
    );
}

#[test]
fn packages_paths_are_relative_to_the_config_file_and_exclude_globs_skip() {
    let mesh_urdf = r#"<?xml version="1.0"?>
<robot name="m">
  <link name="base">
    <visual><geometry><mesh filename="package://parts/meshes/box.stl"/></geometry></visual>
  </link>
</robot>
"#;
    let dir = repo(&[
        ("robots/arm.urdf", mesh_urdf),
        ("robots/legacy/old.urdf", "<robot"),
        (
            "deps/parts/package.xml",
            "<package><name>parts</name></package>",
        ),
        ("deps/parts/meshes/box.stl", "solid b\nendsolid b\n"),
    ]);
    let (_, lines) = concise(dir.path(), &["robots/arm.urdf"]);
    assert!(lines.iter().any(|l| l.contains("U402")), "{lines:?}");
    write(
        dir.path(),
        &[(
            "robots/urdf-tool.toml",
            "exclude = [\"legacy/\"]\n[packages]\npaths = [\"../deps\"]\n",
        )],
    );
    let (code, out, err) = validate_in(dir.path(), &["robots", "--format", "concise"]);
    assert!(!out.contains("U402") && !out.contains("old.urdf"), "{out}");
    assert_eq!(code, 0, "{out}{err}");
    assert!(err.contains("legacy/ (exclude)"), "{err}");
}

#[test]
fn suppressions_cover_the_next_element_and_its_children() {
    let dir = repo(&[(
        "arm.urdf",
        &two_warnings(["<!-- urdf-tool: ignore U207 -->\n", ""]),
    )]);
    let (_, lines) = concise(dir.path(), &["arm.urdf"]);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].contains("joint 'j2'"), "{lines:?}");
    // The finding is on <limit>, a child of the joint the comment is before;
    // a name works as a code does, several separated by commas.
    let dir = repo(&[(
        "arm.urdf",
        &two_warnings([
            "<!-- urdf-tool: ignore tiny-inertia, zero-configuration-outside-limits -->\n",
            "<!-- urdf-tool: ignore U207 -->\n",
        ]),
    )]);
    let (_, lines) = concise(dir.path(), &["arm.urdf"]);
    assert_eq!(lines.len(), 1, "only the unneeded tiny-inertia: {lines:?}");
    assert!(lines[0].contains("U901 suppression of U105"), "{lines:?}");
}

#[test]
fn file_suppressions_cover_the_whole_file() {
    let text = two_warnings(["", ""]).replace(
        "<robot name=\"t\">\n",
        "<robot name=\"t\">\n  <!-- urdf-tool: ignore-file U207 -->\n",
    );
    let dir = repo(&[("arm.urdf", &text)]);
    let (code, lines) = concise(dir.path(), &["arm.urdf", "--fail-on", "info"]);
    assert_eq!((code, lines.len()), (0, 0), "{lines:?}");
}

#[test]
fn unused_suppressions_are_reported_and_fixed() {
    // j1's range now includes 0: its suppression silences nothing.
    let text = two_warnings(["<!-- urdf-tool: ignore U207 -->\n", ""]).replacen(
        "lower=\"0.5\"",
        "lower=\"-0.5\"",
        1,
    );
    let dir = repo(&[("arm.urdf", &text)]);
    let (_, lines) = concise(dir.path(), &["arm.urdf"]);
    assert_eq!(lines.len(), 2, "{lines:?}");
    assert!(
        lines[0].starts_with("arm.urdf:15:24: U901 suppression of U207"),
        "{lines:?}"
    );
    // A rule turned off is not judged.
    let (_, lines) = concise(dir.path(), &["arm.urdf", "--ignore", "U207"]);
    assert_eq!(lines.len(), 0, "{lines:?}");
    let (code, out, err) = validate_in(dir.path(), &["arm.urdf", "--fix", "--format", "concise"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("fixed 1 finding in 1 file"), "{err}");
    assert_eq!(out.lines().count(), 1, "j2's warning is left: {out}");
    let fixed = std::fs::read_to_string(dir.path().join("arm.urdf")).unwrap();
    assert_eq!(fixed, text.replace("<!-- urdf-tool: ignore U207 -->\n", ""));
}

#[test]
fn unused_names_are_removed_from_a_suppression_that_is_still_needed() {
    let text = two_warnings(["", "<!-- urdf-tool: ignore U105, U207 -->\n"]);
    let dir = repo(&[("arm.urdf", &text)]);
    let (_, out, err) = validate_in(dir.path(), &["arm.urdf", "--fix"]);
    assert!(err.contains("fixed 1 finding"), "{err}");
    assert!(!out.contains("U901"), "{out}");
    let fixed = std::fs::read_to_string(dir.path().join("arm.urdf")).unwrap();
    assert!(fixed.contains("<!-- urdf-tool: ignore U207 -->"), "{fixed}");
}

#[test]
fn validate_fix_rewrites_a_copy_and_reports_what_is_left() {
    let original = common::fixture("rules/joint-limit-inverted.urdf");
    let before = std::fs::read(&original).unwrap();
    let dir = repo(&[]);
    let copy = dir.path().join("arm.urdf");
    std::fs::copy(&original, &copy).unwrap();
    let (code, _, _) = validate_in(dir.path(), &["arm.urdf"]);
    assert_eq!(code, 1);
    let (code, out, err) = validate_in(dir.path(), &["arm.urdf", "--fix"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        err.contains("fixed 1 finding in 1 file (arm.urdf)"),
        "{err}"
    );
    let fixed = std::fs::read_to_string(&copy).unwrap();
    assert!(fixed.contains("lower=\"-1.5\" upper=\"1.5\""), "{fixed}");
    assert_eq!(
        std::fs::read(&original).unwrap(),
        before,
        "fixture untouched"
    );
    // Standard input is no file to rewrite.
    let (code, _, err) = validate_in(dir.path(), &["-", "--fix"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: --fix rewrites files"), "{err}");
    // Nothing left to fix: said so, nothing written.
    let (_, _, err) = validate_in(dir.path(), &["arm.urdf", "--fix"]);
    assert!(err.contains("fixed nothing"), "{err}");
    // Plurals, here and in `fix`'s summary.
    std::fs::copy(&original, dir.path().join("a.urdf")).unwrap();
    std::fs::copy(&original, dir.path().join("b.urdf")).unwrap();
    let (_, _, err) = validate_in(dir.path(), &["a.urdf", "b.urdf", "--fix"]);
    assert!(
        err.contains("fixed 2 findings in 2 files (a.urdf, b.urdf)"),
        "{err}"
    );
    let two = two_warnings(["", ""]).replacen("upper=\"1.5\"", "upper=\"0.1\"", 2);
    write(dir.path(), &[("two.urdf", &two)]);
    let out = tool()
        .current_dir(dir.path())
        .args(["fix", "two.urdf"])
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("2 fixes applied, 2 findings left"), "{err}");
}

fn config_of(dir: &Path, args: &[&str]) -> String {
    let out = tool()
        .current_dir(dir)
        .arg("config")
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn config_command_prints_each_setting_with_its_origin() {
    let dir = repo(&[
        ("robots/arm.urdf", &two_warnings(["", ""])),
        (
            "urdf-tool.toml",
            "[lint]\nfail-on = \"warning\"\n[round-trip]\nsamples = 7\n",
        ),
    ]);
    let text = config_of(dir.path(), &["robots/arm.urdf", "--seed", "4"]);
    assert!(text.starts_with("config: urdf-tool.toml\n"), "{text}");
    let line = |key: &str| {
        text.lines()
            .find(|l| l.starts_with(key))
            .unwrap_or_else(|| panic!("{key}: {text}"))
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    };
    assert_eq!(
        line("lint.fail-on"),
        "lint.fail-on = \"warning\" # urdf-tool.toml:2:11"
    );
    assert_eq!(
        line("round-trip.samples"),
        "round-trip.samples = 7 # urdf-tool.toml:4:11"
    );
    assert_eq!(line("round-trip.seed"), "round-trip.seed = 4 # flag --seed");
    assert_eq!(
        line("round-trip.max-restarts"),
        "round-trip.max-restarts = 200 # default"
    );
    let json: serde_json::Value =
        serde_json::from_str(&config_of(dir.path(), &["robots", "--format", "json"])).unwrap();
    assert_eq!(json["config"], "urdf-tool.toml");
    let fail_on = json["settings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["key"] == "lint.fail-on")
        .unwrap();
    assert_eq!(fail_on["value"], "warning");
    assert_eq!(fail_on["origin"]["kind"], "config");
    assert_eq!(fail_on["origin"]["at"], "urdf-tool.toml:2:11");
    let isolated = config_of(dir.path(), &["robots", "--isolated"]);
    assert!(isolated.starts_with("config: none"), "{isolated}");
}

#[test]
fn config_of_a_missing_file_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = tool()
        .current_dir(dir.path())
        .args(["config", "robts/arm.urdf"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("robts/arm.urdf: No such file"), "{stderr}");
    assert!(out.stdout.is_empty());
}

#[test]
fn completions_for_every_shell() {
    for (shell, marker) in [
        ("bash", "complete -F"),
        ("zsh", "#compdef urdf-tool"),
        ("fish", "complete -c urdf-tool"),
        ("powershell", "Register-ArgumentCompleter"),
        ("elvish", "edit:completion:arg-completer[urdf-tool]"),
    ] {
        let out = tool().args(["completions", shell]).output().unwrap();
        assert!(out.status.success(), "{shell}");
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(
            text.contains(marker),
            "{shell}: {}",
            &text[..200.min(text.len())]
        );
        assert!(
            text.contains("validate") && text.contains("fail-on"),
            "{shell}"
        );
    }
    let out = tool().args(["completions", "tcsh"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// Bash completes each subcommand's flags and their values (clap's script
/// alone never did for a hyphenated binary name, clap-rs/clap#6421): the
/// completion function called as bash calls it, with COMP_WORDS set.
#[test]
fn bash_completes_subcommand_flags_and_values() {
    if std::process::Command::new("bash")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("skipped: no bash on this machine");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("urdf-tool.bash");
    let out = tool().args(["completions", "bash"]).output().unwrap();
    std::fs::write(&script, out.stdout).unwrap();
    let complete = |words: &[&str]| {
        let quoted: Vec<String> = words.iter().map(|w| format!("'{w}'")).collect();
        let n = words.len();
        let call = format!(
            "source '{}'; COMP_WORDS=({}); COMP_CWORD={}; \
             _urdf__tool urdf-tool '{}' '{}'; printf '%s\\n' \"${{COMPREPLY[@]}}\"",
            script.display(),
            quoted.join(" "),
            n - 1,
            words[n - 1],
            words[n - 2]
        );
        let out = std::process::Command::new("bash")
            .args(["-c", &call])
            .output()
            .unwrap();
        String::from_utf8(out.stdout).unwrap()
    };
    assert_eq!(complete(&["urdf-tool", "validate", "--fo"]), "--format\n");
    assert_eq!(
        complete(&["urdf-tool", "validate", "--format", ""]),
        "text\nconcise\njson\nsarif\ngithub\n"
    );
    assert!(complete(&["urdf-tool", "report", "--temp"]).contains("--template"));
    assert_eq!(complete(&["urdf-tool", "val"]), "validate\n");
}

#[test]
fn man_pages_on_stdout_and_in_a_folder() {
    let out = tool().arg("man").output().unwrap();
    assert!(out.status.success());
    let page = String::from_utf8(out.stdout).unwrap();
    assert!(
        page.starts_with(".ie \\n(.g .ds Aq") || page.contains(".TH urdf-tool 1"),
        "{page}"
    );
    assert!(page.contains("validate"), "{page}");
    let dir = tempfile::tempdir().unwrap();
    let out_dir: PathBuf = dir.path().join("man1");
    tool().args(["man", "-o"]).arg(&out_dir).assert().success();
    let validate = std::fs::read_to_string(out_dir.join("urdf-tool-validate.1")).unwrap();
    assert!(validate.contains(".TH urdf-tool-validate 1"), "{validate}");
    assert!(validate.contains("fail\\-on"), "{validate}");
    assert!(out_dir.join("urdf-tool.1").is_file());
}

/// `git` with a fixed identity, in `dir`.
fn git(dir: &Path, args: &[&str]) {
    let ok = std::process::Command::new("git")
        .current_dir(dir)
        .args(["-c", "user.name=t", "-c", "user.email=t@example.com"])
        .args(args)
        .status()
        .unwrap()
        .success();
    assert!(ok, "git {args:?}");
}

fn ci_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/ci-validate.sh")
}

/// The GitHub Action's logic, run as the action runs it, in a temporary
/// git repository: annotations on stdout, SARIF written, validate's exit
/// code, a config file in the repository honoured.
#[test]
fn action_script_validates_a_git_repository() {
    let dir = tempfile::tempdir().unwrap();
    let root = dir.path();
    git(root, &["init", "-q"]);
    let inverted =
        std::fs::read_to_string(common::fixture("rules/joint-limit-inverted.urdf")).unwrap();
    write(
        root,
        &[
            ("urdf/arm.urdf", &two_warnings(["", ""])),
            ("urdf/broken.urdf", &inverted),
            ("build/copy.urdf", &inverted),
            (".gitignore", "build/\n"),
        ],
    );
    git(root, &["add", "."]);
    git(root, &["commit", "-q", "-m", "robots"]);
    let run = |envs: &[(&str, &str)]| {
        let out = std::process::Command::new(ci_script())
            .current_dir(root)
            .arg("run")
            .env("URDF_TOOL", assert_cmd::cargo::cargo_bin("urdf-tool"))
            .env("URDF_TOOL_ARGS", "--no-round-trip")
            .envs(envs.iter().copied())
            .output()
            .unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let (code, out, err) = run(&[("URDF_TOOL_SARIF", "urdf.sarif")]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.contains("::error file=./urdf/broken.urdf,line=35,col=19"),
        "{out}"
    );
    assert!(
        out.contains("::warning file=./urdf/arm.urdf,line=19"),
        "{out}"
    );
    assert!(!out.contains("build/"), "ignored by .gitignore: {out}");
    let sarif: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("urdf.sarif")).unwrap()).unwrap();
    assert_eq!(sarif["runs"][0]["results"].as_array().unwrap().len(), 3);
    // The repository's configuration decides what fails.
    write(
        root,
        &[(
            "urdf-tool.toml",
            "[lint.per-file-ignores]\n\"urdf/broken.urdf\" = [\"U202\"]\n",
        )],
    );
    let (code, out, err) = run(&[]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("::warning file=./urdf/arm.urdf"), "{out}");
    assert!(!out.contains("broken.urdf"), "{out}");
    // Could not run: exit 2, passed through.
    let (code, _, _) = run(&[("URDF_TOOL_ARGS", "--fail-on nonsense")]);
    assert_eq!(code, 2);
}

/// The action's install step: cargo runs once per key, then the cached
/// build is used (a stand-in cargo records its calls).
#[test]
fn action_script_installs_once_per_key() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("cargo.log");
    let cargo = dir.path().join("cargo");
    std::fs::write(
        &cargo,
        format!(
            "#!/bin/sh\necho \"$@\" >> {log}\nroot=\"\"\nwhile [ $# -gt 0 ]; do [ \"$1\" = --root ] && root=\"$2\"; shift; done\nmkdir -p \"$root/bin\" && printf '#!/bin/sh\\n' > \"$root/bin/urdf-tool\" && chmod +x \"$root/bin/urdf-tool\"\n",
            log = log.display()
        ),
    )
    .unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&cargo, std::fs::Permissions::from_mode(0o755)).unwrap();
    let install_root = dir.path().join("tools");
    let install = || {
        let out = std::process::Command::new(ci_script())
            .args(["install"])
            .arg(&install_root)
            .env("CARGO", &cargo)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    install();
    let second = install();
    assert!(
        second.starts_with("urdf-tool: cached build urdf-tool-"),
        "{second}"
    );
    let calls = std::fs::read_to_string(&log).unwrap();
    assert_eq!(calls.lines().count(), 1, "{calls}");
    let manifest = env!("CARGO_MANIFEST_DIR");
    assert!(
        calls.starts_with(&format!("install --locked --path {manifest} --root ")),
        "{calls}"
    );
    let key = || {
        let out = std::process::Command::new(ci_script())
            .arg("key")
            .output()
            .unwrap();
        String::from_utf8(out.stdout).unwrap()
    };
    let first = key();
    assert!(first.starts_with("urdf-tool-"), "{first}");
    assert_eq!(first, key(), "the key is stable");
}

/// A xacro robot: a macro whose joint range excludes 0 (U207 on each
/// instance), called twice; `before_call` goes before the second call,
/// `in_body` before the macro body's `<limit>`.
fn xacro_arm(before_call: &str, in_body: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="lower" default="0.5"/>
  <xacro:macro name="segment" params="name parent">
    <link name="${{name}}">
      <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
      <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
    </link>
    <joint name="${{name}}_joint" type="revolute">
      <parent link="${{parent}}"/>
      <child link="${{name}}"/>
      <axis xyz="0 0 1"/>
      {in_body}<limit lower="$(arg lower)" upper="1.5" effort="10" velocity="1"/>
    </joint>
  </xacro:macro>
{base}  <xacro:segment name="a" parent="base"/>
  {before_call}<xacro:segment name="b" parent="a"/>
</robot>
"#,
        base = link("base"),
    )
}

#[test]
fn suppressions_in_xacro_sources_cover_calls_and_macro_bodies() {
    let dir = repo(&[("arm.urdf.xacro", &xacro_arm("", ""))]);
    let (_, lines) = concise(dir.path(), &["arm.urdf.xacro"]);
    assert_eq!(lines.len(), 2, "one per instance: {lines:?}");
    // Before a call: that instance only.
    write(
        dir.path(),
        &[(
            "arm.urdf.xacro",
            &xacro_arm("<!-- urdf-tool: ignore U207 -->\n  ", ""),
        )],
    );
    let (_, lines) = concise(dir.path(), &["arm.urdf.xacro"]);
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(lines[0].contains("joint 'a_joint'"), "{lines:?}");
    // Before the <limit> of the macro body: every instance.
    write(
        dir.path(),
        &[(
            "arm.urdf.xacro",
            &xacro_arm("", "<!-- urdf-tool: ignore U207 -->\n      "),
        )],
    );
    let (_, lines) = concise(dir.path(), &["arm.urdf.xacro"]);
    assert_eq!(lines.len(), 0, "{lines:?}");
}

#[test]
fn xacro_args_come_from_the_config_per_file_and_flags_win() {
    let dir = repo(&[
        ("urdf/arm.urdf.xacro", &xacro_arm("", "")),
        (
            "urdf-tool.toml",
            "[xacro]\nper-file-args = { \"urdf/arm.urdf.xacro\" = { lower = -0.5 } }\n",
        ),
    ]);
    let (_, lines) = concise(dir.path(), &["urdf/arm.urdf.xacro"]);
    assert_eq!(lines.len(), 0, "the range includes 0 now: {lines:?}");
    let (_, lines) = concise(dir.path(), &["urdf/arm.urdf.xacro", "--arg", "lower:=0.25"]);
    assert_eq!(lines.len(), 2, "{lines:?}");
    // An unused suppression in a xacro source is fixed there.
    write(
        dir.path(),
        &[(
            "urdf/arm.urdf.xacro",
            &xacro_arm("<!-- urdf-tool: ignore U207 -->\n  ", ""),
        )],
    );
    let (code, out, err) = validate_in(
        dir.path(),
        &["urdf/arm.urdf.xacro", "--fix", "--format", "concise"],
    );
    assert_eq!((code, out.as_str()), (0, ""), "{err}");
    assert!(err.contains("fixed 1 finding in 1 file"), "{err}");
    let fixed = std::fs::read_to_string(dir.path().join("urdf/arm.urdf.xacro")).unwrap();
    assert_eq!(fixed, xacro_arm("", ""));
}
