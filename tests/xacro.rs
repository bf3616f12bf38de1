//! xacro: the 18 shared cases against Python xacro 2.1.1's output (the
//! comparison rules of ../shared/xacro/README.md), source locations
//! through includes, macros, blocks and properties, limits, and the CLI.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use urdf_tool::fix::{FixRun, fix_xacro};
use urdf_tool::model::BuildOptions;
use urdf_tool::packages::PackageResolver;
use urdf_tool::robot_file::OpenOptions;
use urdf_tool::source::Source;
use urdf_tool::xacro::{self, XacroOptions};

use crate::common;

pub struct Case {
    pub name: String,
    pub dir: PathBuf,
    pub top: PathBuf,
    pub options: XacroOptions,
    /// The package roots, for `--package-path`.
    pub package_dirs: Vec<PathBuf>,
}

/// The cases of `../shared/xacro` in the order of its `cases.json`; panics
/// naming the folder, or every case whose `case.json` is missing.
pub fn cases() -> Vec<Case> {
    let root = common::shared_dir("xacro").canonicalize().unwrap();
    let index_path = root.join("cases.json");
    let index: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&index_path)
            .unwrap_or_else(|e| panic!("{}: {e}", index_path.display())),
    )
    .unwrap();
    let names: Vec<&str> = index["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    let missing: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| !root.join(n).join("case.json").is_file())
        .collect();
    assert!(!names.is_empty(), "{}: no cases", index_path.display());
    assert!(
        missing.is_empty(),
        "{}: cases without case.json: {missing:?}",
        root.display()
    );
    index["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let name = c["name"].as_str().unwrap().to_string();
            let dir = root.join(&name);
            let case: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(dir.join("case.json")).unwrap())
                    .unwrap();
            let args = case["args"]
                .as_object()
                .unwrap()
                .iter()
                .map(|(k, v)| (k.clone(), v.as_str().unwrap().to_string()))
                .collect();
            let package_dirs: Vec<PathBuf> = case["packages"]
                .as_object()
                .unwrap()
                .values()
                .map(|v| dir.join(v.as_str().unwrap()))
                .collect();
            let options = XacroOptions {
                args,
                packages: PackageResolver::new(&package_dirs, false),
                ..XacroOptions::default()
            };
            Case {
                top: dir.join(case["top"].as_str().unwrap()),
                name,
                dir,
                options,
                package_dirs,
            }
        })
        .collect()
}

fn collapse(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn numbers(s: &str) -> Option<Vec<f64>> {
    s.split_whitespace()
        .map(|p| p.parse::<f64>().ok())
        .collect()
}

fn same_value(a: &str, b: &str) -> bool {
    let (a, b) = (collapse(a), collapse(b));
    if a == b {
        return true;
    }
    match (numbers(&a), numbers(&b)) {
        (Some(x), Some(y)) if x.len() == y.len() && !x.is_empty() => x
            .iter()
            .zip(&y)
            .all(|(p, q)| p == q || (p - q).abs() <= 1e-12 * p.abs().max(q.abs())),
        _ => false,
    }
}

fn own_text(n: roxmltree::Node<'_, '_>) -> String {
    n.children()
        .filter(|c| c.is_text())
        .filter_map(|c| c.text())
        .collect::<String>()
}

/// The README's canonical comparison; the first difference, if any.
pub fn compare(
    ours: roxmltree::Node<'_, '_>,
    theirs: roxmltree::Node<'_, '_>,
    path: &str,
) -> Result<(), String> {
    let name = |n: roxmltree::Node<'_, '_>| {
        format!(
            "{}{}",
            n.tag_name()
                .namespace()
                .map(|u| format!("{{{u}}}"))
                .unwrap_or_default(),
            n.tag_name().name()
        )
    };
    let here = format!(
        "{path}/{}{}",
        name(theirs),
        theirs
            .attribute("name")
            .map(|n| format!("[{n}]"))
            .unwrap_or_default()
    );
    if name(ours) != name(theirs) {
        return Err(format!("{here}: element {} instead", name(ours)));
    }
    let attrs = |n: roxmltree::Node<'_, '_>| {
        let mut v: Vec<(String, String)> = n
            .attributes()
            .map(|a| {
                (
                    format!(
                        "{}{}",
                        a.namespace()
                            .map(|u| format!("{{{u}}}"))
                            .unwrap_or_default(),
                        a.name()
                    ),
                    a.value().to_string(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let (a, b) = (attrs(ours), attrs(theirs));
    let keys = |v: &[(String, String)]| v.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>();
    if keys(&a) != keys(&b) {
        return Err(format!(
            "{here}: attributes {:?}, expected {:?}",
            keys(&a),
            keys(&b)
        ));
    }
    for ((k, x), (_, y)) in a.iter().zip(&b) {
        if !same_value(x, y) {
            return Err(format!("{here}: @{k} = {x:?}, expected {y:?}"));
        }
    }
    let (t, u) = (own_text(ours), own_text(theirs));
    if !same_value(&t, &u) {
        return Err(format!(
            "{here}: text {:?}, expected {:?}",
            collapse(&t),
            collapse(&u)
        ));
    }
    let ka: Vec<_> = ours.children().filter(|c| c.is_element()).collect();
    let kb: Vec<_> = theirs.children().filter(|c| c.is_element()).collect();
    for (i, (x, y)) in ka.iter().zip(&kb).enumerate() {
        compare(*x, *y, &format!("{here}[{i}]"))?;
    }
    if ka.len() != kb.len() {
        return Err(format!(
            "{here}: {} child elements, expected {}",
            ka.len(),
            kb.len()
        ));
    }
    Ok(())
}

#[test]
#[ignore = "needs ../shared/xacro"]
fn every_shared_case_expands_as_python_xacro_does() {
    let cases = cases();
    let mut failures = Vec::new();
    for case in &cases {
        let expected = std::fs::read_to_string(case.dir.join("expected.urdf")).unwrap();
        let (source, _) = match xacro::expand(&case.top, &case.options) {
            Ok(r) => r,
            Err(e) => {
                failures.push(format!("{}: {e}", case.name));
                continue;
            }
        };
        let prefix = format!("{}/", case.dir.display());
        let ours = source.text().replace(&prefix, "");
        let ours_doc = roxmltree::Document::parse(&ours)
            .unwrap_or_else(|e| panic!("{}: our output is not XML: {e}", case.name));
        let theirs_doc = roxmltree::Document::parse(&expected).unwrap();
        if let Err(d) = compare(ours_doc.root_element(), theirs_doc.root_element(), "") {
            failures.push(format!("{}: {d}", case.name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!("{} xacro cases equal to Python xacro 2.1.1", cases.len());
}

fn options() -> XacroOptions {
    XacroOptions {
        packages: PackageResolver::new(&[], false),
        ..XacroOptions::default()
    }
}

fn expand_text(text: &str) -> Result<String, String> {
    let source = Source::new(Path::new("/nonexistent/t.urdf.xacro"), text.to_string());
    xacro::expand_source(source, &options())
        .map(|(s, _)| s.text().to_string())
        .map_err(|e| e.to_string())
}

#[test]
fn a_macro_bomb_is_a_located_error() {
    let text = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="b0"><link name="x"/><link name="y"/></xacro:macro>
  <xacro:macro name="b1"><xacro:b0/><xacro:b0/><xacro:b0/><xacro:b0/></xacro:macro>
  <xacro:macro name="b2"><xacro:b1/><xacro:b1/><xacro:b1/><xacro:b1/></xacro:macro>
  <xacro:macro name="b3"><xacro:b2/><xacro:b2/><xacro:b2/><xacro:b2/></xacro:macro>
  <xacro:macro name="b4"><xacro:b3/><xacro:b3/><xacro:b3/><xacro:b3/></xacro:macro>
  <xacro:macro name="b5"><xacro:b4/><xacro:b4/><xacro:b4/><xacro:b4/></xacro:macro>
  <xacro:macro name="b6"><xacro:b5/><xacro:b5/><xacro:b5/><xacro:b5/></xacro:macro>
  <xacro:macro name="b7"><xacro:b6/><xacro:b6/><xacro:b6/><xacro:b6/></xacro:macro>
  <xacro:macro name="b8"><xacro:b7/><xacro:b7/><xacro:b7/><xacro:b7/></xacro:macro>
  <xacro:macro name="b9"><xacro:b8/><xacro:b8/><xacro:b8/><xacro:b8/></xacro:macro>
  <xacro:macro name="b10"><xacro:b9/><xacro:b9/><xacro:b9/><xacro:b9/></xacro:macro>
  <xacro:macro name="b11"><xacro:b10/><xacro:b10/><xacro:b10/><xacro:b10/></xacro:macro>
  <xacro:b11/>
</robot>"#;
    let err = expand_text(text).unwrap_err();
    assert!(err.starts_with("/nonexistent/t.urdf.xacro:"), "{err}");
    assert!(err.contains("more than"), "{err}");
    assert!(err.contains("in macro 'b10', called at"), "{err}");
    let recursive = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="loop"><xacro:loop/></xacro:macro>
  <xacro:loop/>
</robot>"#;
    let err = expand_text(recursive).unwrap_err();
    assert!(err.contains("nested more than 200 deep"), "{err}");
    assert!(err.starts_with("/nonexistent/t.urdf.xacro:2:"), "{err}");
}

/// Inputs built to exhaust the stack get a located error instead.
#[test]
fn deep_nesting_and_long_property_chains_are_bounded() {
    let ns = r#"xmlns:xacro="http://www.ros.org/wiki/xacro""#;
    let chain: String = (0..3000)
        .map(|i| {
            format!(
                "<xacro:property name=\"p{i}\" value=\"${{p{}}}\"/>\n",
                i + 1
            )
        })
        .collect();
    let text = format!(
        "<robot name=\"r\" {ns}>\n{chain}<xacro:property name=\"p3000\" value=\"1\"/><link name=\"${{p0}}\"/></robot>"
    );
    let err = expand_text(&text).unwrap_err();
    assert!(err.contains("more than 1000 others"), "{err}");
    let deep = format!(
        "<robot name=\"r\" {ns}>{}{}</robot>",
        "<a>".repeat(400),
        "</a>".repeat(400)
    );
    let err = expand_text(&deep).unwrap_err();
    assert!(err.contains("nested more than 256 deep"), "{err}");
    // Nesting made by macros is bounded as well.
    let nested = format!(
        "<robot name=\"r\" {ns}><xacro:macro name=\"m\" params=\"n\"><a><b><xacro:if value=\"${{n > 0}}\"><xacro:m n=\"${{n - 1}}\"/></xacro:if></b></a></xacro:macro><xacro:m n=\"150\"/></robot>"
    );
    let err = expand_text(&nested).unwrap_err();
    assert!(
        err.contains("elements nested more than 256 deep in the expansion"),
        "{err}"
    );
}

fn constructs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/xacro/constructs")
}

fn demo_options() -> XacroOptions {
    XacroOptions {
        args: vec![("count".into(), "3".into())],
        packages: PackageResolver::new(&[constructs().join("demo_pkg")], false),
        ..XacroOptions::default()
    }
}

/// Every construct of the language in one file, against Python xacro
/// 2.1.1's output for it (fixtures/xacro/constructs/README.md).
#[test]
fn every_construct_expands_as_python_xacro_does() {
    let dir = constructs();
    let (source, expansion) =
        xacro::expand(&dir.join("demo_pkg/urdf/demo.urdf.xacro"), &demo_options()).unwrap();
    let ours = roxmltree::Document::parse(source.text()).unwrap();
    let expected = std::fs::read_to_string(dir.join("demo.expected.urdf")).unwrap();
    let theirs = roxmltree::Document::parse(&expected).unwrap();
    compare(ours.root_element(), theirs.root_element(), "").unwrap();
    // The include inside the false condition was never opened.
    assert!(
        expansion
            .paths()
            .iter()
            .all(|p| !p.ends_with("never.xacro")),
        "{:?}",
        expansion.paths()
    );
    // Python warns about range() and sorted() used without python.
    let warnings = expansion.warning_lines().join("\n");
    assert!(warnings.contains("range()"), "{warnings}");
    // Comments before xacro elements go with them; evaluated comments stay.
    assert!(source.text().contains("<!-- the arm is 0.5 m long -->"));
    assert!(!source.text().contains("a link with a cylinder"));
}

fn tool() -> Command {
    Command::cargo_bin("urdf-tool").unwrap()
}

fn locations() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/xacro/locations")
}

/// `validate --format json` on the locations fixture: (file, line, column,
/// rule, notes) of each finding.
fn located_findings() -> Vec<(String, usize, usize, String, Vec<String>)> {
    let out = tool()
        .current_dir(locations())
        .args([
            "validate",
            "robot.urdf.xacro",
            "--no-round-trip",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    json["files"][0]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            let notes = d["notes"]
                .as_array()
                .map(|n| {
                    n.iter()
                        .map(|n| {
                            let at = &n["at"];
                            if at.is_null() {
                                n["message"].as_str().unwrap().to_string()
                            } else {
                                format!(
                                    "{} at {}:{}:{}",
                                    n["message"].as_str().unwrap(),
                                    at["path"].as_str().unwrap(),
                                    at["line"],
                                    at["column"]
                                )
                            }
                        })
                        .collect()
                })
                .unwrap_or_default();
            (
                d["file"].as_str().unwrap_or("robot.urdf.xacro").to_string(),
                d["line"].as_u64().unwrap() as usize,
                d["column"].as_u64().unwrap() as usize,
                d["rule"].as_str().unwrap().to_string(),
                notes,
            )
        })
        .collect()
}

/// Findings point where the value is written: a property's literal, a
/// call-site argument, a block passed to a macro, an attribute of a macro
/// body in an included file; computed values at their expression.
#[test]
fn findings_on_a_xacro_input_point_into_the_xacro_sources() {
    let found = located_findings();
    let find = |rule: &str, file: &str, line: usize| {
        found
            .iter()
            .find(|f| f.3 == rule && f.0 == file && f.1 == line)
            .unwrap_or_else(|| panic!("no {rule} at {file}:{line} in {found:#?}"))
    };
    // A property: the literal of its definition, noting the use.
    let mass = find("non-positive-mass", "robot.urdf.xacro", 4);
    assert_eq!(mass.2, 43);
    assert_eq!(
        mass.4,
        [
            "the value of property 'base_mass' (written here), used by `${base_mass}` at robot.urdf.xacro:7:20"
        ]
    );
    // A literal of a macro body in an included file, with the call site.
    let limit = find("joint-limit-inverted", "arm.xacro", 15);
    assert_eq!(limit.2, 21);
    assert_eq!(
        limit.4,
        ["in macro 'arm_link', called at robot.urdf.xacro:11:4"]
    );
    // A call-site argument, through the parameter.
    let effort = find("non-positive-effort", "robot.urdf.xacro", 11);
    assert_eq!(effort.2, 51);
    assert!(
        effort.4[0].contains("parameter 'effort' of macro 'arm_link' (written here)"),
        "{:?}",
        effort.4
    );
    assert!(effort.4[0].ends_with("arm.xacro:15:57"), "{:?}", effort.4);
    // A computed argument: the expression that computes it.
    let computed = find("non-positive-effort", "robot.urdf.xacro", 14);
    assert_eq!(computed.2, 49);
    assert!(
        computed.4[0].contains("(computed here)"),
        "{:?}",
        computed.4
    );
    // A block parameter: where the block was written, at the call site.
    let axis = find("non-unit-joint-axis", "robot.urdf.xacro", 12);
    assert_eq!(axis.2, 16);
}

#[test]
fn sarif_and_github_annotations_carry_the_macro_chain() {
    let out = tool()
        .current_dir(locations())
        .args([
            "validate",
            "robot.urdf.xacro",
            "--no-round-trip",
            "--format",
            "sarif",
        ])
        .output()
        .unwrap();
    let sarif: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let results = sarif["runs"][0]["results"].as_array().unwrap();
    let limit = results.iter().find(|r| r["ruleId"] == "U202").unwrap();
    assert_eq!(
        limit["locations"][0]["physicalLocation"]["artifactLocation"]["uri"],
        "arm.xacro"
    );
    let related = &limit["relatedLocations"][0];
    assert_eq!(related["message"]["text"], "in macro 'arm_link', called");
    assert_eq!(
        related["physicalLocation"]["artifactLocation"]["uri"],
        "robot.urdf.xacro"
    );
    assert_eq!(related["physicalLocation"]["region"]["startLine"], 11);
    let out = tool()
        .current_dir(locations())
        .args([
            "validate",
            "robot.urdf.xacro",
            "--no-round-trip",
            "--format",
            "github",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("::error file=arm.xacro,line=15,col=21,")
            && text.contains("note: in macro 'arm_link', called at robot.urdf.xacro:11:4"),
        "{text}"
    );
}

/// fix edits the literal where the value is written (once for every
/// instance of a macro), and names the expression where it is computed.
#[test]
fn fix_on_a_xacro_input_edits_the_source_literals() {
    let dir = locations();
    let top = Source::read(&dir.join("robot.urdf.xacro"), u64::MAX).unwrap();
    let run = FixRun {
        open: OpenOptions {
            build: BuildOptions {
                packages: PackageResolver::new(&[], false),
            },
            ..OpenOptions::default()
        },
        ..FixRun::default()
    };
    let outcome = fix_xacro(&top, &run, u64::MAX).unwrap();
    let text = |name: &str| {
        outcome
            .files
            .iter()
            .find(|f| f.path.ends_with(name))
            .map(|f| f.fixed.clone())
            .unwrap_or_else(|| panic!("{name} unchanged"))
    };
    let robot = text("robot.urdf.xacro");
    assert!(
        robot.contains(r#"<xacro:arm_link name="l1" parent="base" effort="5">"#),
        "{robot}"
    );
    assert!(
        robot.contains(r#"<axis xyz="0 0 1"/>"#) && !robot.contains(r#"xyz="0 0 2""#),
        "{robot}"
    );
    assert!(
        robot.contains(r#"effort="${-2 * 3}""#),
        "the computed value is left: {robot}"
    );
    let arm = text("arm.xacro");
    assert!(
        arm.contains(r#"<xacro:property name="upper_limit" value="1.0"/>"#),
        "{arm}"
    );
    assert!(
        arm.contains(r#"<limit lower="-1.0" upper="${upper_limit}""#),
        "{arm}"
    );
    // Everything else byte for byte.
    let original = std::fs::read_to_string(dir.join("arm.xacro")).unwrap();
    assert_eq!(arm.len(), original.len());
    let left = outcome
        .unfixed
        .iter()
        .find(|u| u.rule == "non-positive-effort")
        .unwrap();
    assert_eq!((left.line, left.column), (14, 49));
    assert!(
        left.reason.contains("computed by `${-2 * 3}` at ")
            && left.reason.contains("robot.urdf.xacro:14:49"),
        "{}",
        left.reason
    );
}

#[test]
fn located_xacro_errors_exit_2_with_their_chain() {
    let dir = locations();
    let bad = tempfile::tempdir().unwrap();
    std::fs::copy(dir.join("arm.xacro"), bad.path().join("arm.xacro")).unwrap();
    let top = std::fs::read_to_string(dir.join("robot.urdf.xacro"))
        .unwrap()
        .replace(r#"effort="-5""#, r#"effort="-5" bogus="1""#);
    std::fs::write(bad.path().join("robot.urdf.xacro"), top).unwrap();
    for command in ["validate", "info"] {
        let out = tool()
            .current_dir(bad.path())
            .args([command, "robot.urdf.xacro"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let all = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(all.contains("robot.urdf.xacro:11:55"), "{command}: {all}");
        assert!(
            all.contains("invalid parameter \"bogus\""),
            "{command}: {all}"
        );
        assert!(
            all.contains("macro 'arm_link' is defined here at arm.xacro:4:"),
            "{command}: {all}"
        );
    }
    // An undefined property inside a macro: located in the body, with the call.
    let undefined = tempfile::tempdir().unwrap();
    std::fs::write(
        undefined.path().join("arm.xacro"),
        std::fs::read_to_string(dir.join("arm.xacro"))
            .unwrap()
            .replace("${upper_limit}", "${upper_limti}"),
    )
    .unwrap();
    std::fs::copy(
        dir.join("robot.urdf.xacro"),
        undefined.path().join("robot.urdf.xacro"),
    )
    .unwrap();
    let out = tool()
        .current_dir(undefined.path())
        .args(["xacro", "robot.urdf.xacro"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.starts_with("arm.xacro:15:33: error: cannot evaluate ${upper_limti}: name 'upper_limti' is not defined"), "{err}");
    assert!(
        err.contains("= note: in macro 'arm_link', called at robot.urdf.xacro:11:4"),
        "{err}"
    );
    // A missing argument.
    let out = tool()
        .current_dir(constructs())
        .args(["xacro", "-"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// The URDF and its source map are one output: when the map cannot be
/// written, neither is (nor is the URDF printed), and the run exits 2.
#[test]
fn the_urdf_and_its_source_map_are_written_together_or_not_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let out_urdf = dir.path().join("demo.urdf");
    let map = dir.path().join("no-such-folder/demo.map.json");
    for to_file in [true, false] {
        let mut c = tool();
        c.current_dir(constructs()).args([
            "xacro",
            "demo_pkg/urdf/demo.urdf.xacro",
            "count:=1",
            "--package-path",
            "demo_pkg",
            "--source-map",
        ]);
        c.arg(&map);
        if to_file {
            c.arg("-o").arg(&out_urdf);
        }
        let out = c.output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("cannot write"), "{stderr}");
        assert!(out.stdout.is_empty(), "no URDF printed");
        assert!(!out_urdf.exists(), "no URDF written");
    }
}

#[test]
fn the_xacro_command_writes_the_urdf_and_its_source_map() {
    let dir = tempfile::tempdir().unwrap();
    let out_urdf = dir.path().join("demo.urdf");
    let map = dir.path().join("demo.map.json");
    let out = tool()
        .current_dir(constructs())
        .args([
            "xacro",
            "demo_pkg/urdf/demo.urdf.xacro",
            "count:=1",
            "--package-path",
            "demo_pkg",
            "-o",
        ])
        .arg(&out_urdf)
        .arg("--source-map")
        .arg(&map)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let urdf = std::fs::read_to_string(&out_urdf).unwrap();
    assert!(urdf.contains(r#"<link name="chain_1"/>"#) && !urdf.contains("chain_2"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
    let files: Vec<&str> = json["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(files[0], "demo_pkg/urdf/demo.urdf.xacro");
    assert!(files.contains(&"demo_pkg/urdf/parts.xacro"), "{files:?}");
    // The link "upper" comes from the macro in parts.xacro, called in demo.urdf.xacro.
    let line = urdf
        .lines()
        .position(|l| l.contains(r#"<link name="upper">"#))
        .unwrap()
        + 1;
    let entry = json["entries"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["kind"] == "element" && e["output"]["line"] == line)
        .unwrap();
    let parts = files
        .iter()
        .position(|f| *f == "demo_pkg/urdf/parts.xacro")
        .unwrap();
    assert_eq!(entry["source"]["file"], parts);
    assert_eq!(entry["source"]["line"], 5);
    let frame = &json["frames"][entry["frame"].as_u64().unwrap() as usize];
    assert_eq!(frame["kind"], "macro");
    assert_eq!(frame["name"], "rod");
    // And the expansion is what `validate` and `info` read.
    let out = tool()
        .current_dir(constructs())
        .args([
            "info",
            "demo_pkg/urdf/demo.urdf.xacro",
            "--arg",
            "count:=1",
            "--package-path",
            "demo_pkg",
        ])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("robot: demo"));
}

/// `validate` on every shared case's top file runs, its findings in the
/// .xacro files (the meshes are not shipped, so mesh-not-found is expected).
#[test]
#[ignore = "needs ../shared/xacro"]
fn validate_runs_on_every_shared_case() {
    for case in cases() {
        let mut cmd = tool();
        cmd.current_dir(&case.dir)
            .arg("validate")
            .arg(&case.top)
            .args(["--no-round-trip", "--format", "json"]);
        for (k, v) in &case.options.args {
            cmd.arg("--arg").arg(format!("{k}:={v}"));
        }
        for p in &case.package_dirs {
            cmd.arg("--package-path").arg(p);
        }
        let out = cmd.output().unwrap();
        assert_ne!(
            out.status.code(),
            Some(2),
            "{}: {}{}",
            case.name,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        for d in json["files"][0]["diagnostics"].as_array().unwrap() {
            let file = d["file"].as_str().unwrap_or_else(|| {
                panic!("{}: a finding located in the expanded text: {d}", case.name)
            });
            // In the .xacro sources, or in the YAML file a value was read from.
            assert!(
                file.ends_with(".xacro") || file.ends_with(".yaml"),
                "{}: {file}",
                case.name
            );
            assert!(d["line"].as_u64().unwrap() >= 1);
        }
    }
}

/// Writes `files` (name, text) into a fresh folder and runs urdf-tool there
/// with `args`: the folder, the exit code, stdout and stderr.
fn run_in(
    files: &[(&str, &str)],
    args: &[&str],
) -> (tempfile::TempDir, Option<i32>, String, String) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        let path = dir.path().join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let out = tool().current_dir(dir.path()).args(args).output().unwrap();
    let code = out.status.code();
    let (stdout, stderr) = (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    );
    (dir, code, stdout, stderr)
}

/// Include globs as Python's glob reads them: `*`, `?` and `[seq]`, from a
/// top file named without a folder, with dot files left out.
#[test]
fn include_globs_match_classes_and_work_from_a_top_file_without_a_folder() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "include1.xml",
        "include2.xml",
        "include3.xml",
        ".include4.xml",
    ] {
        let link = name.trim_start_matches('.').trim_end_matches(".xml");
        std::fs::write(
            dir.path().join(name),
            format!("<a xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><link name=\"{link}\"/></a>"),
        )
        .unwrap();
    }
    let expand = |spec: &str| {
        std::fs::write(
            dir.path().join("top.xacro"),
            format!(
                "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><xacro:include filename=\"{spec}\"/></robot>"
            ),
        )
        .unwrap();
        let out = tool()
            .current_dir(dir.path())
            .args(["xacro", "top.xacro"])
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{spec}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let names: Vec<String> = text
            .split("<link name=\"")
            .skip(1)
            .map(|s| s[..s.find('"').unwrap()].to_string())
            .collect();
        names
    };
    assert_eq!(expand("include*.xml"), ["include1", "include2", "include3"]);
    assert_eq!(expand("include?.xml"), ["include1", "include2", "include3"]);
    assert_eq!(expand("include[1-2].xml"), ["include1", "include2"]);
    assert_eq!(expand("include[!1].xml"), ["include2", "include3"]);
    assert_eq!(expand(".include*.xml"), ["include4"]);
}

/// `xmlns:*` declared on an included file's root move to the element
/// holding the include (xacro's `import_xml_namespaces`); a clash keeps the
/// first URI with a warning.
#[test]
fn namespaces_of_an_included_root_move_to_the_includer() {
    let (_, _, text, stderr) = run_in(
        &[
            (
                "sensor.xacro",
                "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" xmlns:sensor=\"urn:sensor\" xmlns:a=\"urn:other\"><link name=\"s\"/></robot>",
            ),
            (
                "top.xacro",
                "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\" xmlns:a=\"urn:a\"><xacro:include filename=\"sensor.xacro\"/></robot>",
            ),
        ],
        &["xacro", "top.xacro"],
    );
    let root = &text[text.find("<robot").unwrap()..];
    let root = &root[..root.find('>').unwrap()];
    assert!(root.contains(" xmlns:sensor=\"urn:sensor\""), "{root}");
    assert!(root.contains(" xmlns:a=\"urn:a\""), "{root}");
    assert!(!root.contains("urn:other"), "{root}");
    assert!(
        stderr
            .contains("inconsistent namespace redefinitions for xmlns:a: old urn:a, new urn:other"),
        "{stderr}"
    );
}

/// `xacro.print_location()` says where expansion is: the macro call, then
/// the files, as xacro prints them.
#[test]
fn print_location_names_the_macro_call_and_the_file_stack() {
    let (_, _, _, stderr) = run_in(
        &[
            (
                "inner.xacro",
                "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n<xacro:macro name=\"m\">\
                 <link name=\"a${xacro.print_location()}\"/></xacro:macro>\n<xacro:m/>\n</robot>",
            ),
            (
                "top.xacro",
                "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n<xacro:include filename=\"inner.xacro\"/>\n</robot>",
            ),
        ],
        &["xacro", "top.xacro"],
    );
    assert!(
        stderr.contains(
            "print_location: when instantiating macro: m (inner.xacro:3:2); in file: inner.xacro; included from: top.xacro"
        ),
        "{stderr}"
    );
}

/// `-o` into a folder that does not exist makes it, as xacro does.
#[test]
fn xacro_output_into_a_missing_folder_makes_it() {
    let (dir, code, _, stderr) = run_in(
        &[(
            "top.xacro",
            "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><link name=\"a\"/></robot>",
        )],
        &["xacro", "top.xacro", "-o", "build/urdf/robot.urdf"],
    );
    assert_eq!(code, Some(0), "{stderr}");
    let text = std::fs::read_to_string(dir.path().join("build/urdf/robot.urdf")).unwrap();
    assert!(text.contains("<link name=\"a\"/>"), "{text}");
}

/// A comment an `<xacro:if>` body ends with is the body's, not a
/// description of the xacro element after the `if` (Python xacro 2.1.1
/// keeps it: its empty-text marker stops the removal); a comment right
/// before a xacro element goes with it.
#[test]
fn a_comment_ending_an_if_body_stays_and_one_before_a_property_goes() {
    let (_, _, text, _) = run_in(
        &[(
            "t.xacro",
            "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n  <link name=\"a\"/>\n  \
             <xacro:if value=\"1\"><link name=\"b\"/><!-- kept --></xacro:if><xacro:property name=\"p\" value=\"1\"/>\n  \
             <!-- dropped --><xacro:property name=\"q\" value=\"2\"/>\n  <link name=\"c\"/>\n</robot>\n",
        )],
        &["xacro", "t.xacro"],
    );
    assert!(text.contains("<link name=\"b\"/><!-- kept -->"), "{text}");
    assert!(!text.contains("dropped"), "{text}");
}

/// A finding whose value comes from a dotted or subscript access of a
/// property names the property and the key in its note.
#[test]
fn notes_name_the_property_a_dotted_or_subscript_access_reads() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.urdf.xacro");
    let inertia = "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>";
    std::fs::write(
        &path,
        format!(
            "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
             <xacro:property name=\"arm\" value=\"${{xacro.dotify(dict(mass=-1.0))}}\"/>\n\
             <xacro:property name=\"masses\" value=\"${{[-2.0, 3.0]}}\"/>\n\
             <link name=\"a\"><inertial><mass value=\"${{arm.mass}}\"/>{inertia}</inertial></link>\n\
             <link name=\"b\"><inertial><mass value=\"${{masses[0]}}\"/>{inertia}</inertial></link>\n\
             <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>\n"
        ),
    )
    .unwrap();
    let out = tool()
        .args([
            "validate",
            path.to_str().unwrap(),
            "--no-round-trip",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains(
            "the value of key 'mass' of property 'arm' (computed here), used by `${arm.mass}`"
        ),
        "{text}"
    );
    assert!(
        text.contains(
            "the value of item 0 of property 'masses' (computed here), used by `${masses[0]}`"
        ),
        "{text}"
    );
}

/// `$(find pkg)` resolved only by a folder's name (no package.xml) says so:
/// ROS would not find it.
#[test]
fn find_by_folder_name_only_says_ros_would_not_find_it() {
    let dir = tempfile::tempdir().unwrap();
    let pkg = dir.path().join("mypkg");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    std::fs::write(
        pkg.join("urdf/parts.xacro"),
        "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><link name=\"a\"/></robot>",
    )
    .unwrap();
    std::fs::write(
        pkg.join("urdf/top.urdf.xacro"),
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\
         <xacro:include filename=\"$(find mypkg)/urdf/parts.xacro\"/>\
         <xacro:include filename=\"$(find mypkg)/urdf/parts.xacro\" ns=\"again\"/></robot>",
    )
    .unwrap();
    let run = || {
        let out = tool()
            .args(["xacro", pkg.join("urdf/top.urdf.xacro").to_str().unwrap()])
            .output()
            .unwrap();
        String::from_utf8(out.stderr).unwrap()
    };
    let stderr = run();
    assert_eq!(
        stderr
            .matches("found by its folder name only: no package.xml names it there")
            .count(),
        1,
        "once per package: {stderr}"
    );
    std::fs::write(
        pkg.join("package.xml"),
        "<package format=\"3\"><name>mypkg</name></package>",
    )
    .unwrap();
    assert!(!run().contains("folder name only"));
}

/// Namespaces an include in a macro body declares go up to the element
/// holding the call, as xacro's handle_macro_call lifts them.
#[test]
fn namespaces_lift_out_of_a_macro_body() {
    let (_, code, text, stderr) = run_in(
        &[
            (
                "namespace.xml",
                "<a xmlns:xacro=\"http://www.ros.org/xacro\" xmlns:b=\"http://www.ros.org/b\"/>",
            ),
            (
                "top.xacro",
                "<a xmlns:xacro=\"http://www.ros.org/wiki/xacro\" xmlns:a=\"http://www.ros.org/a\">\
                 <xacro:macro name=\"test\"><xacro:include filename=\"namespace.xml\"/></xacro:macro>\
                 <xacro:test/></a>",
            ),
        ],
        &["xacro", "top.xacro"],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(text.contains("xmlns:b=\"http://www.ros.org/b\""), "{text}");
}

/// `--root-dir DIR`: a relative TOP and `$(cwd)` are read against DIR, as
/// xacro's --root-dir does.
#[test]
fn root_dir_resolves_the_top_file_and_cwd() {
    let (dir, _, _, _) = run_in(
        &[
            (
                "elsewhere/foo.xml.xacro",
                "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><xacro:include filename=\"bar.xml.xacro\"/>\
                 <link name=\"c\"><visual><geometry><mesh filename=\"$(cwd)/m.stl\"/></geometry></visual></link></robot>",
            ),
            (
                "elsewhere/bar.xml.xacro",
                "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><link name=\"my_link\"/></robot>",
            ),
        ],
        &[],
    );
    let run = |args: &[&str]| {
        let out = tool().current_dir(dir.path()).args(args).output().unwrap();
        (out.status.code(), String::from_utf8(out.stdout).unwrap())
    };
    assert_eq!(run(&["xacro", "foo.xml.xacro"]).0, Some(2));
    let (code, text) = run(&["xacro", "foo.xml.xacro", "--root-dir", "elsewhere"]);
    assert_eq!(code, Some(0));
    assert!(text.contains("<link name=\"my_link\"/>"), "{text}");
    let root = std::fs::canonicalize(dir.path().join("elsewhere")).unwrap();
    assert!(
        text.contains(&format!("{}/m.stl", root.display()))
            || text.contains(&format!("{}/m.stl", dir.path().join("elsewhere").display())),
        "{text}"
    );
}

/// The tests of Python xacro 2.1.1's suite (tools/xacro-suite) that cannot
/// pass through any other expander: two read xacro's module state after a
/// failure (`filestack`, `print_location()` called afterwards), and
/// print_location's exact lines name "string" for a source that has no file
/// where ours names the file the harness writes.
const SUITE_MODULE_STATE: &[&str] = &[
    "test_error_reporting",
    "test_broken_include_error_reporting",
    "test_print_location",
];
/// Those that compare Python's exact message text; the same facts are
/// checked in `python_wordings_are_the_same_facts_in_ours`.
const SUITE_WORDING: &[&str] = &[
    "test_double_underscore_property_name_raises",
    "test_invalid_property_definitions",
    "test_recursive_definition",
];

#[test]
#[ignore = "needs python3 and xacro 2.1.1 from PyPI: bash tools/xacro-suite/run.sh target/debug/urdf-tool"]
fn python_xacros_own_suite_passes_but_module_state_and_wording() {
    let out = std::process::Command::new("bash")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("tools/xacro-suite/run.sh")
        .arg(env!("CARGO_BIN_EXE_urdf-tool"))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    if out.status.code() == Some(3) {
        // The one skip: PyPI out of reach (CI fetches example-robot-data the same way).
        eprintln!("skipped: {}", String::from_utf8_lossy(&out.stderr));
        return;
    }
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ran: usize = stdout
        .lines()
        .find_map(|l| l.strip_prefix("ran ")?.split(' ').next()?.parse().ok())
        .unwrap_or_else(|| panic!("no summary line: {stdout}"));
    assert!(ran >= 120, "{stdout}");
    let unexpected: Vec<&str> = stdout
        .lines()
        .filter_map(|l| l.strip_prefix("FAIL "))
        .filter(|l| {
            let name = l.split(' ').next().unwrap_or("");
            !SUITE_MODULE_STATE.contains(&name) && !SUITE_WORDING.contains(&name)
        })
        .collect();
    assert!(unexpected.is_empty(), "{}", unexpected.join("\n"));
}

/// The facts of the suite's wording tests, in our words: each is an error
/// naming what is wrong.
#[test]
fn python_wordings_are_the_same_facts_in_ours() {
    let cases = [
        (
            "<a xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><xacro:property name=\"__hidden\"/></a>",
            "__hidden",
        ),
        (
            "<a xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><xacro:property name=\"p\" value=\"\" default=\"\"/>${p}</a>",
            "mutually exclusive",
        ),
        (
            "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><xacro:property name=\"a\" value=\"${a2}\"/>\
             <xacro:property name=\"a2\" value=\"${2*a}\"/><a doubled=\"${a2}\"/></robot>",
            "a2 -> a -> a2",
        ),
    ];
    for (source, fact) in cases {
        let (_, code, _, stderr) = run_in(&[("t.xacro", source)], &["xacro", "t.xacro"]);
        assert_eq!(code, Some(2), "{source}: {stderr}");
        assert!(stderr.contains(fact), "{source}: {stderr}");
    }
}

/// An include that names no file says how its path was computed: each
/// substitution's value (an empty one makes `arms//dof`).
#[test]
fn a_missing_include_shows_how_its_path_was_computed() {
    let (_, code, _, stderr) = run_in(
        &[(
            "top.xacro",
            "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\
             <xacro:property name=\"arm\" value=\"\"/><xacro:property name=\"dof\" value=\"7\"/>\
             <xacro:include filename=\"arms/${arm}/${dof}dof/${arm}macro.xacro\"/></robot>",
        )],
        &["xacro", "top.xacro"],
    );
    assert_eq!(code, Some(2));
    assert!(
        stderr.contains("the filename `arms/${arm}/${dof}dof/${arm}macro.xacro` is `arms//7dof/macro.xacro` (${arm} = '', ${dof} = 7)"),
        "{stderr}"
    );
}
