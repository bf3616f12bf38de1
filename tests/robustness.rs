//! Hostile and broken input: located errors with the documented exit codes,
//! nothing read outside --sandbox, bounded work, and mutated URDFs that
//! never panic.

use std::path::Path;

use assert_cmd::Command;
use proptest::prelude::*;
use urdf_tool::lint::{self, Context, FixOptions, LintOptions};
use urdf_tool::mesh::MeshCache;
use urdf_tool::model::{BuildOptions, Document, Model};
use urdf_tool::source::Source;
use urdf_tool::xml::{self, Element, XmlLimits};

use crate::common;

fn validate(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::cargo_bin("urdf-tool")
        .unwrap()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("validate")
        .args(["--color", "never"])
        .args(args)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        !text.contains("panicked") && !text.contains("internal error"),
        "{text}"
    );
    (out.status.code(), text)
}

#[test]
fn hostile_files_are_located_errors() {
    let cases: &[(&str, i32, &str, &str)] = &[
        (
            "billion_laughs.urdf",
            2,
            "billion_laughs.urdf:2:1",
            "<!DOCTYPE> declaration is not allowed",
        ),
        (
            "external_entity.urdf",
            2,
            "external_entity.urdf:2:1",
            "external entities are refused",
        ),
        (
            "deep_nesting.urdf",
            2,
            "deep_nesting.urdf:4:766",
            "nested more than 256 levels",
        ),
        ("non_utf8.urdf", 2, "non_utf8.urdf:3:18", "not valid UTF-8"),
        // BOM, CRLF and tabs: the column counts characters after the BOM.
        (
            "bom_crlf_tabs.urdf",
            1,
            "bom_crlf_tabs.urdf:6:39",
            "non-positive-effort",
        ),
        // In a link's <mass>: urdfdom reads mass 0 and drops the rest of
        // the link, so the file loads with the error.
        (
            "hex_number.urdf",
            1,
            "hex_number.urdf:1:55",
            "is not a number: `0x10`",
        ),
        (
            "locale_number.urdf",
            2,
            "locale_number.urdf:1:91",
            "use `.` as the decimal separator",
        ),
    ];
    for (file, code, at, what) in cases {
        let path = format!("fixtures/hostile/{file}");
        let (exit, text) = validate(&[&path, "--samples", "5"]);
        assert_eq!(exit, Some(*code), "{file}\n{text}");
        assert!(text.contains(at), "{file}: expected {at}\n{text}");
        assert!(text.contains(what), "{file}: expected {what}\n{text}");
    }
}

#[test]
fn broken_meshes_are_diagnostics_on_their_mesh_element() {
    let (exit, text) = validate(&["fixtures/hostile/bad_meshes.urdf", "--no-round-trip"]);
    assert_eq!(exit, Some(0), "{text}");
    for (line, what) in [
        (
            7,
            "binary STL declares 1000000 triangles, which need 50000084 bytes, but the file has 87 bytes",
        ),
        (11, "garbage.obj"),
        (15, "never closed"),
        (19, "declares 3000000000 array elements"),
        (23, "non-finite vertex coordinates"),
    ] {
        let at = format!("bad_meshes.urdf:{line}:42");
        assert!(text.contains(&at), "expected a finding at {at}\n{text}");
        assert!(text.contains(what), "expected {what}\n{text}");
    }
    assert!(
        text.contains("`file:///etc/passwd` is an absolute path on one machine"),
        "{text}"
    );
}

#[test]
fn the_sandbox_keeps_meshes_outside_unread() {
    let (_, text) = validate(&[
        "fixtures/hostile/bad_meshes.urdf",
        "--no-round-trip",
        "--sandbox",
        "fixtures",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&text[..text.rfind('}').unwrap() + 1]).unwrap();
    let messages: Vec<&str> = v["files"][0]["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["message"].as_str().unwrap())
        .collect();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("/etc/passwd is outside --sandbox and was not read")),
        "{messages:?}"
    );
    assert!(
        !messages
            .iter()
            .any(|m| m.contains("is not STL, OBJ or COLLADA")),
        "the file outside was looked at: {messages:?}"
    );
}

/// Every command that prints to stdout exits 2 naming the cause when the
/// output cannot be written (a full disk), and 0 when a reader closes the
/// pipe early.
#[test]
#[cfg(target_os = "linux")]
fn a_write_error_on_stdout_exits_2() {
    let arm = common::fixture("arm_6r.urdf");
    let xacro = common::fixture("repository/src/arm_description/urdf/arm.urdf.xacro");
    let arm = arm.to_str().unwrap();
    let runs: [&[&str]; 5] = [
        &["validate", arm],
        &["info", arm],
        &["fk", arm, "--q", "0,0,0,0,0,0"],
        &["xacro", xacro.to_str().unwrap()],
        &["completions", "bash"],
    ];
    for args in runs {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = std::process::Command::new(assert_cmd::cargo::cargo_bin("urdf-tool"))
            .args(args)
            .stdout(full)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("cannot write standard output: No space left on device"),
            "{args:?}: {stderr}"
        );
    }
    // A closed pipe (`| head`) is the reader's choice, not a failure: a
    // pipe whose reading end is closed before the run starts.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = std::process::Command::new(assert_cmd::cargo::cargo_bin("urdf-tool"))
        .args(["info", arm])
        .stdout(writer)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Under --sandbox (or with --no-env) a xacro input cannot copy an
/// environment variable, a CI token say, into the output or a message.
#[test]
fn environment_variables_are_refused_under_the_sandbox_and_no_env() {
    let dir = tempfile::tempdir().unwrap();
    let robot = dir.path().join("r.urdf.xacro");
    std::fs::write(
        &robot,
        "<?xml version=\"1.0\"?>\n\
         <robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n\
         \x20 <link name=\"$(optenv URDF_TOOL_TEST_SECRET base)\"/>\n\
         \x20 <link name=\"$(env URDF_TOOL_TEST_SECRET)\"/>\n\
         </robot>\n",
    )
    .unwrap();
    let robot = robot.to_str().unwrap();
    let sandbox = dir.path().to_str().unwrap();
    let run = |args: &[&str]| {
        let out = Command::cargo_bin("urdf-tool")
            .unwrap()
            .args(args)
            .env("URDF_TOOL_TEST_SECRET", "hunter2")
            .output()
            .unwrap();
        let all = format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        (out.status.code(), all)
    };
    // Without either, xacro reads the environment, as Python xacro does.
    let (code, all) = run(&["xacro", robot]);
    assert_eq!(code, Some(0), "{all}");
    assert!(all.contains("hunter2"), "{all}");
    for args in [
        &["xacro", robot, "--no-env"][..],
        &["xacro", robot, "--sandbox", sandbox],
        &[
            "validate",
            robot,
            "--sandbox",
            sandbox,
            "--format",
            "github",
        ],
        &["validate", robot, "--no-env", "--format", "sarif"],
        &["info", robot, "--sandbox", sandbox],
        &["dynamics", robot, "--no-env"],
    ] {
        let (code, all) = run(args);
        assert_eq!(code, Some(2), "{args:?}: {all}");
        assert!(!all.contains("hunter2"), "{args:?}: {all}");
        let located = ["r.urdf.xacro:3:", "line=3,", "\"startLine\": 3"];
        assert!(
            located.iter().any(|l| all.contains(l)),
            "{args:?}: located: {all}"
        );
        assert!(
            all.contains("environment variables are not read"),
            "{args:?}: {all}"
        );
    }
}

#[test]
fn inputs_that_once_crashed_stay_fixed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/regressions");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "urdf") {
            continue;
        }
        let (exit, text) = validate(&[path.to_str().unwrap(), "--samples", "5"]);
        assert!(matches!(exit, Some(0..=2)), "{}: {text}", path.display());
        assert!(!text.contains("panicked at"), "{}: {text}", path.display());
        n += 1;
    }
    assert!(n > 0, "no regression inputs under {}", dir.display());
}

#[test]
fn a_mesh_parser_panic_is_a_diagnostic_on_the_mesh() {
    let (exit, text) = validate(&[
        "fixtures/regressions/collada_index_out_of_bounds.urdf",
        "--no-round-trip",
    ]);
    assert_eq!(exit, Some(0), "{text}");
    assert!(
        text.contains("collada_index_out_of_bounds.urdf:8:42"),
        "{text}"
    );
    assert!(
        text.contains("the mesh parser (mesh-loader) failed on this file"),
        "{text}"
    );
}

#[test]
fn files_above_the_size_limit_are_refused() {
    let (exit, text) = validate(&["fixtures/arm_6r.urdf", "--max-file-size", "100"]);
    assert_eq!(exit, Some(2));
    assert!(text.contains("above the limit of 100 bytes"), "{text}");
}

#[test]
fn extreme_numbers_are_handled() {
    let (exit, text) = validate(&["fixtures/hostile/extreme_numbers.urdf", "--samples", "5"]);
    // 1e300 m of travel cannot be solved in the IK budget: a finding, not a crash.
    assert_eq!(exit, Some(1), "{text}");
    assert!(text.contains("ik-round-trip"), "{text}");
}

#[test]
fn a_ten_thousand_joint_chain_is_handled() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.urdf");
    let mut s = String::from("<robot name=\"long\">\n<link name=\"l0\"/>\n");
    for i in 1..=10_000 {
        s.push_str(&format!(
            "<link name=\"l{i}\"><inertial><mass value=\"0.1\"/><inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial></link>\n<joint name=\"j{i}\" type=\"revolute\"><origin xyz=\"0 0 0.01\"/><parent link=\"l{}\"/><child link=\"l{i}\"/><axis xyz=\"0 1 0\"/><limit lower=\"-0.1\" upper=\"0.1\" effort=\"1\" velocity=\"1\"/></joint>\n",
            i - 1
        ));
    }
    s.push_str("</robot>\n");
    std::fs::write(&path, s).unwrap();
    let (exit, text) = validate(&[
        path.to_str().unwrap(),
        "--samples",
        "2",
        "--max-restarts",
        "1",
    ]);
    assert!(exit == Some(0) || exit == Some(1), "{text}");
    assert!(text.contains("round trip l0 -> l10000"), "{text}");
}

/// Reads, builds and lints `text` in process; every diagnostic must point
/// into the text.
fn check_text(text: &str) {
    let source = Source::new(Path::new("mutated.urdf"), text.to_string());
    let doc = match Document::parse(source) {
        Ok(doc) => doc,
        Err(u) => {
            assert!(!u.diagnostics.is_empty());
            for d in &u.diagnostics {
                assert!(d.span.start <= text.len(), "{d:?}");
                let at = u.source.line_column(d.span.start);
                assert!(at.line >= 1 && at.column >= 1);
            }
            return;
        }
    };
    let (model, errors) = match Model::build(&doc, &BuildOptions::default()) {
        Ok(m) => (Some(m), Vec::new()),
        Err(e) => (None, e),
    };
    let meshes = MeshCache::default();
    let fix = FixOptions::default();
    let ctx = Context {
        doc: &doc,
        model: model.as_ref(),
        meshes: &meshes,
        fix: &fix,
    };
    for d in lint::check(&ctx, &errors, &LintOptions::default()) {
        assert!(
            d.span.start <= d.span.end && d.span.end <= text.len(),
            "{d:?}"
        );
    }
    if let Some(model) = &model
        && let Ok(chain) = urdf_tool::kinematics::Chain::select(model, None, None)
    {
        let _ = chain.forward(&chain.midpoint());
    }
}

/// The fixtures the mutation tests start from.
const FIXTURE_SEEDS: [&str; 3] = [
    "arm_6r.urdf",
    "arm_7r_prismatic_mimic.urdf",
    "fix/foreign_content.urdf",
];

fn seeds() -> Vec<String> {
    FIXTURE_SEEDS
        .iter()
        .map(|f| std::fs::read_to_string(common::fixture(f)).unwrap())
        .collect()
}

/// The shared panda's text, the largest real URDF the mutation tests use.
fn shared_panda() -> String {
    std::fs::read_to_string(common::shared_robot_file("panda/panda.urdf")).unwrap()
}

/// Byte offsets of attribute values and of numbers in `text`.
fn attribute_spans(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while let Some(q) = text[i..].find("=\"") {
        let start = i + q;
        let name_start = text[..start]
            .rfind(|c: char| c.is_whitespace())
            .map_or(start, |w| w + 1);
        if let Some(end) = text[start + 2..].find('"') {
            out.push((name_start, start + 2 + end + 1));
            i = start + 2 + end + 1;
        } else {
            break;
        }
        if i >= bytes.len() {
            break;
        }
    }
    out
}

/// Our element and roxmltree's agree: names, spans, attributes (decoded
/// values included) and namespaces, down the whole subtree.
fn assert_same_element(ours: Element<'_>, theirs: roxmltree::Node<'_, '_>, text: &str) {
    assert_eq!(ours.range(), theirs.range(), "{}", ours.name());
    let qname = &text[theirs.range().start + 1..][..ours.name().len()];
    assert_eq!(ours.name(), qname);
    assert_eq!(
        ours.namespace(),
        theirs.tag_name().namespace(),
        "{}",
        ours.name()
    );
    let attributes: Vec<_> = ours.attributes().collect();
    let expected: Vec<_> = theirs.attributes().collect();
    assert_eq!(attributes.len(), expected.len(), "{}", ours.name());
    for (a, b) in attributes.iter().zip(&expected) {
        assert_eq!(a.name, &text[b.range_qname()]);
        assert_eq!(a.value, b.value());
        assert_eq!(a.range, b.range());
        assert_eq!(a.value_range, b.range_value());
    }
    let children: Vec<_> = theirs.children().filter(|c| c.is_element()).collect();
    assert_eq!(ours.children().len(), children.len(), "{}", ours.name());
    for (a, b) in ours.children().zip(children) {
        assert_same_element(a, b, text);
    }
}

/// Our streaming parser accepts exactly what roxmltree accepts (DTDs
/// refused), builds the same tree, and refuses with roxmltree's message.
fn assert_parses_as_roxmltree(text: &str) {
    let source = Source::new(Path::new("t.urdf"), text.to_string());
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: XmlLimits::default().max_nodes,
        ..Default::default()
    };
    let theirs = roxmltree::Document::parse_with_options(text, options);
    match (xml::parse(&source, XmlLimits::default()), theirs) {
        (Ok(tree), Ok(doc)) => assert_same_element(tree.root(&source), doc.root_element(), text),
        (Err(e), Err(r)) => {
            let pos = r.pos();
            if !matches!(
                r,
                roxmltree::Error::DtdDetected | roxmltree::Error::NodesLimitReached
            ) {
                assert_eq!(
                    (e.at.line, e.at.column),
                    (pos.row as usize, pos.col as usize)
                );
            }
        }
        (Ok(_), Err(r)) => panic!("roxmltree refuses what we accept ({r}):\n{text}"),
        (Err(e), Ok(doc)) => {
            // Only our depth limit refuses more than roxmltree does.
            let depth = doc
                .descendants()
                .map(|n| n.ancestors().count())
                .max()
                .unwrap_or(0);
            assert!(
                depth > 256,
                "we refuse what roxmltree accepts ({}):\n{text}",
                e.message
            );
        }
    }
}

#[test]
fn the_xml_tree_matches_roxmltree_on_every_fixture() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![root.join("fixtures")];
    let mut n = 0;
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path
                .extension()
                .is_some_and(|e| e == "urdf" || e == "xacro" || e == "xml")
                && let Ok(text) = std::fs::read_to_string(&path)
            {
                assert_parses_as_roxmltree(&text);
                n += 1;
            }
        }
    }
    assert!(n > 20, "only {n} fixtures");
}

#[test]
#[ignore = "needs ../shared/robots"]
fn the_xml_tree_matches_roxmltree_on_the_shared_panda() {
    assert_parses_as_roxmltree(&shared_panda());
}

#[test]
fn the_xml_parser_refuses_what_roxmltree_refuses() {
    for text in [
        "<r>",
        "<r></s>",
        "<r/><r/>",
        "text<r/>",
        "<r/>text",
        "<r a='1' a='2'/>",
        "<r xmlns:p='u' xmlns:q='u' p:a='1' q:a='2'/>",
        "<r xmlns:p='u' xmlns:p='v'/>",
        "<r xmlns:xml='wrong'/>",
        "<r xmlns:x='http://www.w3.org/XML/1998/namespace'/>",
        "<xml:r/>",
        "<xmlns:r/>",
        "<p:r/>",
        "<r p:a='1'/>",
        "<r xml:lang='en'/>",
        "<r a='&unknown;'/>",
        "<r a='&#0;'/>",
        "<r a='&#xD800;'/>",
        "<r a='&#X41;'/>",
        "<r a='&amp'/>",
        "<r>&amp</r>",
        "<r>&lt;&#65;&#x42;</r>",
        "<r a='<'/>",
        "<r a=\"'\" b='\"'/>",
        "<r>\u{1}</r>",
        "<r><!-- \u{1} --></r>",
        "<r>]]></r>",
        "<?xml version='1.0'?><r/>",
        "<r/><?xml version='1.0'?>",
        "<?pi x?><r><?pi y?></r><!-- after -->",
        "<r><![CDATA[<&>]]></r>",
        "\u{feff}<r/>",
        "<r\r\n a='1\r\n2'\t/>",
        "<r xmlns='u'><s xmlns=''/></r>",
        "",
        "<!DOCTYPE r><r/>",
    ] {
        assert_parses_as_roxmltree(text);
    }
    // More than 65 536 distinct namespace declarations.
    let siblings: String = (0..300)
        .map(|i| {
            let declarations: String = (0..240).map(|j| format!(" xmlns:p{i}_{j}='u'")).collect();
            format!("<a{declarations}/>")
        })
        .collect();
    let text = format!("<r>{siblings}</r>");
    assert_parses_as_roxmltree(&text);
    let source = Source::new(Path::new("t.urdf"), text);
    let err = xml::parse(&source, XmlLimits::default()).unwrap_err();
    assert!(err.message.contains("namespaces"), "{}", err.message);
}

/// What `byte_edits_parse_as_roxmltree_does` inserts: XML's syntax
/// characters and fragments of its constructs.
const INSERTS: &[&str] = &[
    "",
    "<",
    ">",
    "&",
    ";",
    "\"",
    "'",
    "=",
    "/",
    "!",
    "?",
    "-",
    "[",
    "]",
    ":",
    " ",
    "\t",
    "\r",
    "\n",
    "é",
    "\u{1}",
    "\u{feff}",
    "&amp;",
    "&#x;",
    "&#65;",
    "&#x10FFFF;",
    "</a>",
    "<a>",
    "<a/>",
    "xmlns:x=\"u\" ",
    "xmlns=\"\" ",
    "a=\"1\" ",
    "x:",
    "xml",
    "<!--",
    "-->",
    "--",
    "<?",
    "?>",
    "<?xml ",
    "<?pi ?>",
    "<![CDATA[",
    "]]>",
    "<!DOCTYPE r>",
    "<!",
    "#x",
    ".",
];

/// `text` with each of `edits` applied: at a char boundary near the index,
/// delete up to 2 bytes and insert one of `INSERTS`.
fn edit_bytes(text: &str, edits: Vec<(prop::sample::Index, usize, usize)>) -> String {
    let mut text = text.to_string();
    for (at, insert, delete) in edits {
        let mut at = at.index(text.len());
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        let mut end = (at + delete).min(text.len());
        while !text.is_char_boundary(end) {
            end += 1;
        }
        text = format!("{}{}{}", &text[..at], INSERTS[insert], &text[end..]);
    }
    text
}

/// `text` with one mutation of `kind`: an attribute deleted, two
/// attributes' values swapped, the text truncated, or a value replaced
/// with garbage numbers; `a` and `b` pick where.
fn mutate(text: &str, kind: usize, a: prop::sample::Index, b: prop::sample::Index) -> String {
    let spans = attribute_spans(text);
    match kind {
        0 => {
            let (s, e) = spans[a.index(spans.len())];
            format!("{}{}", &text[..s], &text[e..])
        }
        1 => {
            let (s1, e1) = spans[a.index(spans.len())];
            let (s2, e2) = spans[b.index(spans.len())];
            let ((s1, e1), (s2, e2)) = if s1 <= s2 {
                ((s1, e1), (s2, e2))
            } else {
                ((s2, e2), (s1, e1))
            };
            if e1 > s2 {
                text.to_string()
            } else {
                let v1 = &text[s1..e1];
                let v2 = &text[s2..e2];
                let v1 = &v1[v1.find('=').unwrap_or(0)..];
                let v2 = &v2[v2.find('=').unwrap_or(0)..];
                let n1 = &text[s1..e1][..text[s1..e1].find('=').unwrap_or(0)];
                let n2 = &text[s2..e2][..text[s2..e2].find('=').unwrap_or(0)];
                format!(
                    "{}{n1}{v2}{}{n2}{v1}{}",
                    &text[..s1],
                    &text[e1..s2],
                    &text[e2..]
                )
            }
        }
        2 => {
            let mut cut = a.index(text.len());
            while !text.is_char_boundary(cut) {
                cut -= 1;
            }
            text[..cut].to_string()
        }
        _ => {
            let (s, e) = spans[a.index(spans.len())];
            let name = &text[s..e][..text[s..e].find('=').unwrap_or(0)];
            let garbage = [
                "nan",
                "-inf",
                "1e400",
                "-0",
                "0x1F",
                "1,5",
                "",
                "  ",
                "1 2 3 4 5",
                "${x}",
            ][b.index(10)];
            format!("{}{name}=\"{garbage}\"{}", &text[..s], &text[e..])
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn byte_edits_parse_as_roxmltree_does(which in 0..FIXTURE_SEEDS.len(), edits in prop::collection::vec((any::<prop::sample::Index>(), 0usize..INSERTS.len(), 0usize..3), 1..3)) {
        assert_parses_as_roxmltree(&edit_bytes(&seeds()[which], edits));
    }

    #[test]
    fn mutated_urdfs_never_panic(which in 0..FIXTURE_SEEDS.len(), kind in 0usize..4, a in any::<prop::sample::Index>(), b in any::<prop::sample::Index>()) {
        check_text(&mutate(&seeds()[which], kind, a, b));
    }
}

// The panda had a quarter of the cases when it was one of four seeds.
proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    #[ignore = "needs ../shared/robots"]
    fn byte_edits_of_the_shared_panda_parse_as_roxmltree_does(edits in prop::collection::vec((any::<prop::sample::Index>(), 0usize..INSERTS.len(), 0usize..3), 1..3)) {
        assert_parses_as_roxmltree(&edit_bytes(&shared_panda(), edits));
    }

    #[test]
    #[ignore = "needs ../shared/robots"]
    fn mutations_of_the_shared_panda_never_panic(kind in 0usize..4, a in any::<prop::sample::Index>(), b in any::<prop::sample::Index>()) {
        check_text(&mutate(&shared_panda(), kind, a, b));
    }
}
