//! Our typed robot (read from the XML tree, `model/typed.rs`) against
//! urdf-rs's own parser, which the tool no longer calls at run time.
//!
//! Values are compared through their `Debug` text, item by item: Rust prints
//! an `f64` with the shortest digits that read back to the same bits (and
//! `-0.0` apart from `0.0`), so equal text is equal values.

use std::path::{Path, PathBuf};

use urdf_tool::model::Document;
use urdf_tool::source::Source;

use crate::common;

fn ours(text: &str) -> Result<urdf_rs::Robot, String> {
    Document::parse(Source::new(Path::new("t.urdf"), text.to_string()))
        .map(|doc| doc.robot)
        .map_err(|u| format!("{:?}", u.diagnostics))
}

/// Asserts both readers accept `text` and read the same robot.
fn assert_same(what: &str, text: &str) {
    let theirs = urdf_rs::read_from_string(text)
        .unwrap_or_else(|e| panic!("{what}: urdf-rs refuses it: {e}"));
    let ours = ours(text).unwrap_or_else(|e| panic!("{what}: we refuse it: {e}"));
    let debug = |v: &dyn std::fmt::Debug| format!("{v:#?}");
    assert_eq!(ours.name, theirs.name, "{what}: name");
    assert_eq!(ours.version, theirs.version, "{what}: version");
    assert_eq!(ours.links.len(), theirs.links.len(), "{what}: links");
    for (a, b) in ours.links.iter().zip(&theirs.links) {
        assert_eq!(debug(a), debug(b), "{what}: link {}", b.name);
    }
    assert_eq!(ours.joints.len(), theirs.joints.len(), "{what}: joints");
    for (a, b) in ours.joints.iter().zip(&theirs.joints) {
        assert_eq!(debug(a), debug(b), "{what}: joint {}", b.name);
    }
    assert_eq!(
        debug(&ours.materials),
        debug(&theirs.materials),
        "{what}: materials"
    );
}

fn urdf_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            urdf_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "urdf") {
            out.push(path);
        }
    }
}

#[test]
fn typed_robot_matches_urdf_rs_on_every_fixture_that_loads() {
    let mut files = Vec::new();
    urdf_files(&common::fixture(""), &mut files);
    let mut compared = 0;
    for path in &files {
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(_) => continue, // not UTF-8: refused before any XML
        };
        // urdf-rs refuses a <texture/> without filename, which urdfdom
        // reads (see typed_robot_differs_from_urdf_rs_only_where_urdf_rs_has_a_bug).
        if path.ends_with("rules/texture-without-filename.urdf") {
            continue;
        }
        // A file read with findings holds a part urdfdom reads past and
        // urdf-rs refuses (typed_robot_reads_past_what_urdfdom_reads_past).
        let clean = Document::parse(Source::new(path, text.clone()))
            .is_ok_and(|doc| doc.findings.is_empty());
        if clean {
            assert_same(&path.display().to_string(), &text);
            compared += 1;
        }
    }
    assert!(compared >= 40, "only {compared} fixtures loaded");
}

#[test]
#[ignore = "needs ../shared/robots"]
fn typed_robot_matches_urdf_rs_on_the_shared_robots() {
    let mut compared = 0;
    for (_, urdf, _) in common::shared_robot_each(common::ROBOTS) {
        let mut files = Vec::new();
        urdf_files(urdf.parent().unwrap(), &mut files);
        for path in files {
            assert_same(
                &path.display().to_string(),
                &std::fs::read_to_string(&path).unwrap(),
            );
            compared += 1;
        }
    }
    assert!(compared >= common::ROBOTS.len(), "only {compared} files");
}

const LINKS: &str = r#"<link name="a"/><link name="b"/>"#;

fn robot(attrs: &str, body: &str) -> String {
    format!(r#"<robot name="r"{attrs}>{LINKS}{body}</robot>"#)
}

fn joint(kind: &str, body: &str) -> String {
    format!(r#"<joint name="j" type="{kind}"><parent link="a"/><child link="b"/>{body}</joint>"#)
}

/// Defaults and version rules both readers must agree on.
#[test]
fn typed_robot_matches_urdf_rs_on_defaults_and_versions() {
    let geometry = r#"<link name="g"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
        <visual name="v"><origin xyz="1 2 3"/><geometry><mesh filename="package://p/m.stl"/></geometry><material name="red"/></visual>
        <visual><origin rpy="0.1 0.2 0.3"/><geometry><cylinder radius="0.1" length="0.5"/></geometry>
            <material name="tex"><color rgba="0.1 0.2 0.3 1"/><texture filename="t.png"/></material></visual>
        <collision name="c"><geometry><mesh filename="m.dae" scale="1 -0 2e-3"/></geometry></collision>
        <collision><geometry><sphere radius="0.2"/></geometry></collision>
        <collision><geometry><cylinder radius="0.2" length="1"/></geometry></collision></link>
        <material name="red"><color rgba="1 0 0 1"/></material><material name="plain"/>"#;
    let joints = [
        joint("fixed", ""),
        joint("revolute", r#"<limit effort="1" velocity="2"/>"#),
        joint(
            "prismatic",
            r#"<limit lower="-0.5" upper=" 0.5 " effort="1" velocity="2" acceleration="3" jerk="4"/>"#,
        ),
        joint("continuous", r#"<limit velocity="2"/><axis xyz="0 0 1"/>"#),
        joint(
            "revolute",
            r#"<limit effort="1" velocity="2"/><mimic joint="k"/>"#,
        ),
        joint(
            "revolute",
            r#"<limit effort="1" velocity="2"/><mimic joint="k" multiplier="-2" offset="0.5"/>"#,
        ),
        joint("continuous", r#"<dynamics damping="0.5"/><calibration rising="0.1"/>"#),
        joint("continuous", r#"<dynamics/><calibration falling="-1"/>"#),
        joint(
            "revolute",
            r#"<limit effort="1" velocity="2"/><safety_controller k_velocity="10"/>"#,
        ),
        joint(
            "revolute",
            r#"<limit effort="1" velocity="2"/><safety_controller soft_lower_limit="-1" soft_upper_limit="1" k_position="5" k_velocity="10"/>"#,
        ),
        joint("floating", r#"<origin xyz="1e300 -1e-300 -0"/>"#),
        joint("planar", r#"<axis xyz="0 0 2"/>"#),
        // quat_xyzw: ignored before 1.1, read from 1.1 on (also the
        // degenerate pitch of +-90 degrees and a zero quaternion).
        joint("fixed", r#"<origin quat_xyzw="0 0 0.3 0.9"/>"#),
        joint("fixed", r#"<origin xyz="1 0 0" quat_xyzw="0 0.7071068 0 0.7071068"/>"#),
        joint("fixed", r#"<origin quat_xyzw="0 -0.7071068 0 0.7071068"/>"#),
        joint("fixed", r#"<origin quat_xyzw="0 0 0 0"/>"#),
    ]
    .concat();
    for version in [
        "",
        r#" version="1.0""#,
        r#" version="1.1""#,
        r#" version="1.2""#,
        r#" version=" 1.1 ""#,
        r#" version="1.2.3""#,
        r#" version="2.0""#,
    ] {
        assert_same(version, &robot(version, &format!("{geometry}{joints}")));
    }
    // A capsule is a shape from 1.1 on (in 1.0 urdfdom drops the visual:
    // typed_robot_reads_past_what_urdfdom_reads_past).
    for version in [r#" version="1.1""#, r#" version="1.2""#] {
        let capsule = r#"<link name="c"><visual><geometry><capsule radius="0.1" length="0.5"/></geometry></visual></link>"#;
        assert_same(version, &robot(version, capsule));
    }
    // Version 1.0 reads positions and effort as 0 when absent, 1.2 as unbounded.
    for version in ["", r#" version="1.2""#] {
        assert_same(
            version,
            &robot(
                version,
                &joint("continuous", r#"<limit velocity="1" deceleration="2"/>"#),
            ),
        );
    }
}

/// Files urdf-rs refuses that the document checks let through: we refuse
/// them too, at the offending element or value.
#[test]
fn typed_robot_refuses_what_urdf_rs_refuses() {
    let cases = [
        ("velocity missing before 1.2", robot("", &joint("continuous", r#"<limit effort="1"/>"#))),
        ("two origins", robot("", &joint("fixed", r#"<origin/><origin xyz="1 0 0"/>"#))),
        ("two limits", robot("", &joint("revolute", r#"<limit effort="1" velocity="1"/><limit effort="1" velocity="1"/>"#))),
        ("two inertials", r#"<robot name="r"><link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#.to_string()),
        ("two shapes", r#"<robot name="r"><link name="a"><visual><geometry><box size="1 1 1"/><sphere radius="1"/></geometry></visual></link></robot>"#.to_string()),
        ("calibration not a number", robot("", &joint("continuous", r#"<calibration rising="x"/>"#))),
        ("rpy and quat_xyzw from 1.1", robot(r#" version="1.1""#, &joint("fixed", r#"<origin rpy="0 0 0" quat_xyzw="0 0 0 1"/>"#))),
        ("quat_xyzw not four numbers", robot(r#" version="1.1""#, &joint("fixed", r#"<origin quat_xyzw="0 0 1"/>"#))),
        ("negative effort from 1.2", robot(r#" version="1.2""#, &joint("revolute", r#"<limit effort="-1" velocity="1"/>"#))),
        ("negative jerk from 1.2", robot(r#" version="1.2""#, &joint("revolute", r#"<limit effort="1" velocity="1" jerk="-1"/>"#))),
        ("NaN acceleration from 1.2", robot(r#" version="1.2""#, &joint("revolute", r#"<limit effort="1" velocity="1" acceleration="nan"/>"#))),
        ("upper below lower from 1.2", robot(r#" version="1.2""#, &joint("revolute", r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#))),
    ];
    for (what, text) in cases {
        assert!(
            urdf_rs::read_from_string(&text).is_err(),
            "{what}: urdf-rs reads it"
        );
        assert!(ours(&text).is_err(), "{what}: we read it");
    }
    // The same values are fine before 1.2 (the lint rules report them).
    let text = robot(
        "",
        &joint(
            "revolute",
            r#"<limit lower="1" upper="-1" effort="-1" velocity="1"/>"#,
        ),
    );
    assert_same("inverted limits and negative effort in 1.0", &text);
}

/// A part of a link urdfdom cannot read ends its reading of the link (the
/// link keeps what came before); urdf-rs refuses the file or reads the part.
/// We read what urdfdom reads, each stop a finding.
#[test]
fn typed_robot_reads_past_what_urdfdom_reads_past() {
    let box_visual = r#"<visual><geometry><box size="1 1 1"/></geometry></visual>"#;
    let cases = [
        (
            "visual material without a name",
            format!(
                r#"<robot name="r"><link name="a">{box_visual}<visual><geometry><box size="1 1 1"/></geometry><material/></visual></link></robot>"#
            ),
            true,
        ),
        (
            "mass in hex",
            format!(
                r#"<robot name="r"><link name="a"><inertial><mass value="0x10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>{box_visual}</link></robot>"#
            ),
            true,
        ),
        (
            "zero radius from 1.2",
            format!(
                r#"<robot name="r" version="1.2"><link name="a">{box_visual}<collision><geometry><sphere radius="0"/></geometry></collision></link></robot>"#
            ),
            true,
        ),
        (
            "capsule in 1.0",
            format!(
                r#"<robot name="r"><link name="a">{box_visual}<visual><geometry><capsule radius="0.1" length="0.5"/></geometry></visual></link></robot>"#
            ),
            false,
        ),
    ];
    for (what, text, urdf_rs_refuses) in cases {
        assert_eq!(
            urdf_rs::read_from_string(&text).is_err(),
            urdf_rs_refuses,
            "{what}: urdf-rs"
        );
        let doc = Document::parse(Source::new(Path::new("t.urdf"), text))
            .unwrap_or_else(|u| panic!("{what}: we refuse it: {:?}", u.diagnostics));
        assert_eq!(doc.findings.len(), 1, "{what}: {:?}", doc.findings);
        let link = &doc.robot.links[0];
        // The hex mass stops the link before its visual; the others after
        // the first, good visual.
        let visuals = usize::from(what != "mass in hex");
        assert_eq!(link.visual.len(), visuals, "{what}");
    }
}

/// Where urdf-rs departs from urdfdom (ROS's parser) through how it is
/// built, not by a choice of URDF semantics, we read what urdfdom reads.
#[test]
fn typed_robot_differs_from_urdf_rs_only_where_urdf_rs_has_a_bug() {
    let box_visual = r#"<visual><geometry><box size="1 1 1"/></geometry></visual>"#;
    let inertial = r#"<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;
    // urdf-rs re-sorts a link's children as visual and inertial first (in
    // their order), then collision: an <inertial> between two <visual>s
    // splits them, and serde-xml-rs then reports "duplicate field `visual`".
    let text = format!(
        r#"<robot name="r"><link name="a">{box_visual}{inertial}{box_visual}</link></robot>"#
    );
    assert!(urdf_rs::read_from_string(&text).is_err());
    let robot = ours(&text).unwrap();
    assert_eq!(robot.links[0].visual.len(), 2);
    assert_eq!(robot.links[0].inertial.mass.value, 1.0);

    // serde-xml-rs matches local names, dropping namespace prefixes: a
    // `drake:name` attribute collides with `name`, and a `<drake:joint>` is
    // read as a joint. urdfdom compares qualified names, as we do.
    let ns = r#" xmlns:drake="http://drake.mit.edu""#;
    let text = format!(r#"<robot name="r"{ns}><link name="a" drake:name="x"/></robot>"#);
    assert!(urdf_rs::read_from_string(&text).is_err());
    assert_eq!(ours(&text).unwrap().links[0].name, "a");
    let text = format!(
        r#"<robot name="r"{ns}>{LINKS}<drake:joint name="d" type="fixed"><parent link="a"/><child link="b"/></drake:joint></robot>"#
    );
    assert_eq!(urdf_rs::read_from_string(&text).unwrap().joints.len(), 1);
    assert!(ours(&text).unwrap().joints.is_empty());

    // A <texture/> without `filename` (iCub, Romeo): urdfdom reads no
    // texture, urdf-rs refuses the file.
    let text = r#"<robot name="r"><link name="a"><visual><geometry><box size="1 1 1"/></geometry><material name="m"><texture/><color rgba="0 0 0 1"/></material></visual></link></robot>"#;
    assert!(urdf_rs::read_from_string(text).is_err());
    let robot = ours(text).unwrap();
    let material = robot.links[0].visual[0].material.as_ref().unwrap();
    assert!(material.texture.is_none());
    assert_eq!(
        material.color.as_ref().unwrap().rgba.0,
        [0.0, 0.0, 0.0, 1.0]
    );

    // Text inside <geometry> is read by serde-xml-rs as the shape's name.
    let text = r#"<robot name="r"><link name="a"><visual><geometry>x<box size="1 1 1"/></geometry></visual></link></robot>"#;
    assert!(urdf_rs::read_from_string(text).is_err());
    assert!(ours(text).is_ok());

    // urdf-rs checks quat_xyzw on every <origin>, even inside a <gazebo>
    // block no URDF reader interprets.
    let text = r#"<robot name="r" version="1.1"><link name="a"/><gazebo><origin quat_xyzw="x"/></gazebo></robot>"#;
    assert!(urdf_rs::read_from_string(text).is_err());
    assert!(ours(text).is_ok());

    // XML normalises a line break inside an attribute value to a space;
    // RustyXML keeps it.
    let text = "<robot name=\"r\"><link name=\"a\"><visual name=\"x\ny\"><geometry><box size=\"1 1 1\"/></geometry></visual></link></robot>";
    let name = |r: urdf_rs::Robot| r.links[0].visual[0].name.clone().unwrap();
    assert_eq!(name(urdf_rs::read_from_string(text).unwrap()), "x\ny");
    assert_eq!(name(ours(text).unwrap()), "x y");
}
