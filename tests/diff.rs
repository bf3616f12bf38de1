//! `diff`: semantic comparison, renames, mesh contents, the impact on the
//! robot checked against FK and dynamics of both files, outputs, git.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use urdf_tool::diff::{self, ElementKind, Side, Spec, Status};
use urdf_tool::dynamics::{Dynamics, DynamicsData, DynamicsOptions};
use urdf_tool::kinematics::{self, TreeData};
use urdf_tool::model::BuildOptions;
use urdf_tool::packages::PackageResolver;
use urdf_tool::robot_file::OpenOptions;

use crate::common;

fn tool() -> Command {
    Command::cargo_bin("urdf-tool").unwrap()
}

fn side(path: &Path) -> Side {
    Side::load(
        &Spec::File(path.to_path_buf()),
        u64::MAX,
        &OpenOptions {
            build: BuildOptions {
                packages: PackageResolver::new(&[], false),
            },
            ..OpenOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn compare(old: &Path, new: &Path) -> (Side, Side, diff::Diff) {
    let (a, b) = (side(old), side(new));
    let d = diff::compare(&a, &b, &diff::Options::default()).unwrap();
    (a, b, d)
}

/// A copy of `robot`'s text in a temp folder beside a link to its meshes,
/// with `edit` applied (shared/ is read-only).
fn copy_with(dir: &Path, robot: &Path, name: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    let meshes = robot.parent().unwrap().join("meshes");
    let link = dir.join("meshes");
    if meshes.is_dir() && !link.exists() {
        std::os::unix::fs::symlink(&meshes, &link).unwrap();
    }
    let text = std::fs::read_to_string(robot).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, edit(&text)).unwrap();
    path
}

/// Replaces exactly one occurrence of `from`.
fn replace_once(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    text.replacen(from, to, 1)
}

/// 1-based line of the first occurrence of `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text[..text.find(needle).unwrap()].matches('\n').count() + 1
}

/// Writes every number differently (`0.333` as `3.33e-1`), every element's
/// children and attributes in reverse order, tabs for indentation, and
/// comments between elements: the same robot, not the same text.
fn reformat(text: &str) -> String {
    fn escape(s: &str) -> String {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('"', "&quot;")
    }
    fn respell(name: &str, value: &str) -> String {
        if matches!(name, "name" | "link" | "joint" | "type") {
            return value.to_string();
        }
        let numbers: Option<Vec<f64>> = value
            .split_whitespace()
            .map(|t| t.parse::<f64>().ok())
            .collect();
        match numbers {
            Some(v) if !v.is_empty() => v
                .iter()
                .map(|x| format!("{x:e}"))
                .collect::<Vec<_>>()
                .join("  "),
            _ => value.to_string(),
        }
    }
    fn write(node: roxmltree::Node<'_, '_>, depth: usize, out: &mut String) {
        let indent = "\t".repeat(depth);
        out.push_str(&format!("{indent}<{}", node.tag_name().name()));
        if depth == 0 {
            for ns in node.namespaces() {
                if let Some(prefix) = ns.name() {
                    out.push_str(&format!(" xmlns:{prefix}=\"{}\"", escape(ns.uri())));
                }
            }
        }
        let attributes: Vec<_> = node.attributes().collect();
        for a in attributes.iter().rev() {
            let name = match a.namespace().and_then(|uri| node.lookup_prefix(uri)) {
                Some(prefix) => format!("{prefix}:{}", a.name()),
                None => a.name().to_string(),
            };
            out.push_str(&format!(
                "\n{indent}    {name}=\"{}\"",
                escape(&respell(a.name(), a.value()))
            ));
        }
        let children: Vec<_> = node.children().filter(|c| c.is_element()).collect();
        let text: String = node
            .children()
            .filter(|c| c.is_text())
            .filter_map(|c| c.text())
            .collect();
        if children.is_empty() && text.trim().is_empty() {
            out.push_str(" />\n");
            return;
        }
        out.push('>');
        if children.is_empty() {
            out.push_str(&escape(text.trim()));
        } else {
            out.push('\n');
            for (i, c) in children.iter().rev().enumerate() {
                if i % 2 == 1 {
                    out.push_str(&format!("{indent}\t<!-- element {i}, reordered -->\n"));
                }
                write(*c, depth + 1, out);
            }
            out.push_str(&indent);
        }
        out.push_str(&format!("</{}>\n", node.tag_name().name()));
    }
    let doc = roxmltree::Document::parse(text).unwrap();
    let mut out =
        String::from("<?xml version='1.0' encoding='UTF-8'?>\n<!-- reformatted copy -->\n");
    write(doc.root_element(), 0, &mut out);
    out
}

/// `robot` against itself and against a reformatted copy written to
/// `dir/STEM/reformatted.urdf`: no change either way.
fn assert_reformatted_copy_is_no_change(dir: &Path, robot: &Path) {
    let name = robot.file_stem().unwrap().to_str().unwrap();
    let folder = dir.join(name);
    std::fs::create_dir_all(&folder).unwrap();
    let copy = copy_with(&folder, robot, "reformatted.urdf", reformat);
    // The copy really is another text: numbers re-spelled, order reversed.
    let (original, copied) = (
        std::fs::read_to_string(robot).unwrap(),
        std::fs::read_to_string(&copy).unwrap(),
    );
    assert!(copied.contains("e-1") && copied.contains("<!-- element 1, reordered -->"));
    let first_link = |t: &str| t.find("<link").unwrap() as f64 / t.len() as f64;
    assert!(
        (first_link(&original) - first_link(&copied)).abs() > 0.01,
        "{name}: order"
    );
    let (_, _, same) = compare(robot, robot);
    assert!(
        !same.changed(),
        "{name}: identical files differ: {:?}",
        same.elements
    );
    let (_, _, d) = compare(robot, &copy);
    assert!(
        !d.changed(),
        "{name}: the reformatted copy differs: {:#?}",
        d.elements
    );
    assert!(d.impact.is_none());
}

#[test]
fn identical_files_and_reformatted_copies_are_no_change() {
    let dir = tempfile::tempdir().unwrap();
    let robots: Vec<PathBuf> = [
        "arm_6r.urdf",
        "arm_7r_prismatic_mimic.urdf",
        "planar_2r.urdf",
    ]
    .iter()
    .map(|f| common::fixture(f))
    .collect();
    for robot in &robots {
        assert_reformatted_copy_is_no_change(dir.path(), robot);
    }
    // The binary: exit 0 and says so.
    let robot = &robots[0];
    let copy = dir.path().join("arm_6r/reformatted.urdf");
    let out = tool().arg("diff").arg(robot).arg(&copy).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("no semantic change"));
}

#[test]
#[ignore = "needs ../shared/robots"]
fn identical_shared_robots_and_reformatted_copies_are_no_change() {
    let dir = tempfile::tempdir().unwrap();
    for (_, robot, _) in common::shared_robot_each(common::ROBOTS) {
        assert_reformatted_copy_is_no_change(dir.path(), &robot);
    }
}

/// The tip poses of both models at the same joint values, through the
/// whole-tree FK (not the chain code the diff uses).
fn tip_poses(
    old: &Side,
    new: &Side,
    tip: &str,
    values: &[(String, f64)],
) -> (urdf_tool::model::Transform, urdf_tool::model::Transform) {
    let pose = |s: &Side| {
        let m = &s.model;
        let q: Vec<f64> = m
            .coordinates
            .iter()
            .map(|&j| {
                values
                    .iter()
                    .find(|(n, _)| *n == m.joints[j].name)
                    .map_or(0.0, |v| v.1)
            })
            .collect();
        let mut data = TreeData::new(m);
        kinematics::forward_kinematics(m, &mut data, &q);
        kinematics::world_from_link(m, &data, m.link_index(tip).unwrap()).unwrap()
    };
    (pose(old), pose(new))
}

fn json(out: &std::process::Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

fn configuration(v: &serde_json::Value) -> Vec<(String, f64)> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["joint"].as_str().unwrap().to_string(),
                e["value"].as_f64().unwrap(),
            )
        })
        .collect()
}

#[test]
#[ignore = "needs ../shared/robots"]
fn a_millimetre_on_one_joint_origin_moves_the_tip_by_at_most_that_plus_the_lever_arm() {
    let (panda, _) = common::shared_robot("panda");
    let dir = tempfile::tempdir().unwrap();
    let old_line = "<origin rpy=\"1.5707963267948966 0 0\" xyz=\"0.0825 0 0\"/>";
    let new_line = "<origin rpy=\"1.5707963267948966 0 0\" xyz=\"0.0835 0 0\"/>";
    let new = copy_with(dir.path(), &panda, "panda_1mm.urdf", |t| {
        replace_once(t, old_line, new_line)
    });
    let text = std::fs::read_to_string(&panda).unwrap();
    let line = line_of(&text, old_line);

    let out = tool()
        .arg("diff")
        .arg(&panda)
        .arg(&new)
        .args(["--tip", "panda_link8", "--format", "json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v = json(&out);
    let elements = v["elements"].as_array().unwrap();
    assert_eq!(elements.len(), 1, "{elements:#?}");
    let e = &elements[0];
    assert_eq!(
        (e["kind"].as_str(), e["status"].as_str()),
        (Some("joint"), Some("changed"))
    );
    assert_eq!(e["new_name"], "panda_joint4");
    let c = &e["changes"][0];
    assert_eq!(c["field"], "origin xyz");
    assert_eq!(c["unit"], "m");
    let at = |key: &str, file: &Path| {
        let s = c[key].as_str().unwrap();
        assert!(s.starts_with(&file.display().to_string()), "{s}");
        s.rsplit(':').nth(1).unwrap().parse::<usize>().unwrap()
    };
    assert_eq!(at("old_at", &panda), line);
    assert_eq!(at("new_at", &new), line);

    // A pure translation of joint 4's frame moves everything after it by the
    // same vector: 1 mm at every configuration.
    let chain = &v["impact"]["chains"][0];
    let reported = chain["max_tip_displacement_m"].as_f64().unwrap();
    assert!(reported > 0.0 && reported <= 1e-3 + 1e-12, "{reported}");
    assert!((reported - 1e-3).abs() < 1e-12, "{reported}");
    let (a, b) = (side(&panda), side(&new));
    let q = configuration(&chain["max_tip_displacement_configuration"]);
    let (pa, pb) = tip_poses(&a, &b, "panda_link8", &q);
    let fk = (pb.translation.vector - pa.translation.vector).norm();
    assert!(
        (fk - reported).abs() < 1e-12,
        "FK {fk} vs reported {reported}"
    );
    assert!(chain["max_tip_rotation_rad"].as_f64().unwrap() < 1e-12);

    // A 1 mrad turn of the same origin: the tip moves by at most the angle
    // times its distance from joint 4's origin (the lever arm), and exactly
    // what FK of both files says at the reported configuration.
    let turned = copy_with(dir.path(), &panda, "panda_1mrad.urdf", |t| {
        replace_once(
            t,
            old_line,
            "<origin rpy=\"1.5717963267948966 0 0\" xyz=\"0.0825 0 0\"/>",
        )
    });
    let (a, b, d) = compare(&panda, &turned);
    let impact = d.impact.as_ref().unwrap();
    let chain = &impact.chains[0];
    let q: Vec<(String, f64)> = impact
        .named_configuration(chain.displacement.sample, &chain.coordinates)
        .into_iter()
        .map(|(n, v, _)| (n, v))
        .collect();
    let tip = chain.new_tip.clone();
    let (pa, pb) = tip_poses(&a, &b, &tip, &q);
    let fk = (pb.translation.vector - pa.translation.vector).norm();
    assert!((fk - chain.displacement.value).abs() < 1e-12);
    assert!(
        (chain.rotation.value - 1e-3).abs() < 1e-9,
        "{}",
        chain.rotation.value
    );
    // Lever arm: the largest distance from joint 4's origin to the tip over
    // the same samples bounds the displacement.
    let m = &a.model;
    let j4 = m.joint_index("panda_joint4").unwrap();
    let mut lever: f64 = 0.0;
    for sample in 0..impact.samples {
        let q: Vec<(String, f64)> = impact
            .named_configuration(sample, &chain.coordinates)
            .into_iter()
            .map(|(n, v, _)| (n, v))
            .collect();
        let qm: Vec<f64> = m
            .coordinates
            .iter()
            .map(|&j| {
                q.iter()
                    .find(|(n, _)| *n == m.joints[j].name)
                    .map_or(0.0, |v| v.1)
            })
            .collect();
        let mut data = TreeData::new(m);
        kinematics::forward_kinematics(m, &mut data, &qm);
        let parent = kinematics::world_from_link(m, &data, m.joints[j4].parent_link).unwrap();
        let joint_origin = parent * m.joints[j4].parent_from_joint;
        let tip_pose = kinematics::world_from_link(m, &data, m.link_index(&tip).unwrap()).unwrap();
        lever = lever.max((tip_pose.translation.vector - joint_origin.translation.vector).norm());
    }
    assert!(
        chain.displacement.value > 0.0 && chain.displacement.value <= 1e-3 * lever + 1e-12,
        "{} vs lever arm {lever}",
        chain.displacement.value
    );
}

#[test]
fn a_renamed_link_and_joint_are_renames() {
    let robot = common::fixture("arm_6r.urdf");
    let dir = tempfile::tempdir().unwrap();
    let new = copy_with(dir.path(), &robot, "renamed.urdf", |t| {
        t.replace("\"link3\"", "\"forearm\"")
            .replace("\"joint5\"", "\"wrist_2\"")
    });
    let (_, _, d) = compare(&robot, &new);
    let renamed: Vec<(ElementKind, &str, &str, bool)> = d
        .elements
        .iter()
        .map(|e| {
            assert_eq!(e.status, Status::Renamed, "{e:#?}");
            (
                e.kind,
                e.old_name.as_deref().unwrap(),
                e.new_name.as_deref().unwrap(),
                e.changes.is_empty(),
            )
        })
        .collect();
    assert_eq!(
        renamed,
        vec![
            (ElementKind::Joint, "joint5", "wrist_2", true),
            (ElementKind::Link, "link3", "forearm", true)
        ]
    );
    // Same robot under other names: nothing moves.
    let impact = d.impact.unwrap();
    assert_eq!(impact.max_displacement_m(), Some(0.0));
    assert!(impact.chains[0].same_coordinates());
    let out = tool().arg("diff").arg(&robot).arg(&new).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("link 'link3' renamed to 'forearm' (same values)"),
        "{stdout}"
    );
}

#[test]
fn a_renamed_tip_is_found_through_its_parent_joint() {
    let robot = common::fixture("arm_6r.urdf");
    let dir = tempfile::tempdir().unwrap();
    let new = copy_with(dir.path(), &robot, "renamed.urdf", |t| {
        t.replace("\"tool0\"", "\"flange\"")
    });
    let text = std::fs::read_to_string(&robot).unwrap();
    assert!(text.contains("\"tool0\""));
    let (_, _, d) = compare(&robot, &new);
    assert_eq!(d.elements.len(), 1, "{:#?}", d.elements);
    assert_eq!(d.elements[0].status, Status::Renamed);
    // The default chain ends at the renamed tip in both files.
    let chain = &d.impact.unwrap().chains[0];
    assert_eq!(
        (chain.old_tip.as_str(), chain.new_tip.as_str()),
        ("tool0", "flange")
    );
}

const MESH_ROBOT: &str = r#"<robot name="meshy">
  <link name="base"/>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><mesh filename="meshes/arm.stl"/></geometry></collision>
  </link>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
"#;

fn stl(size: f32) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&1u32.to_le_bytes());
    for v in [
        0.0f32, 0.0, 1.0, 0.0, 0.0, 0.0, size, 0.0, 0.0, 0.0, size, 0.0,
    ] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    b.extend_from_slice(&[0, 0]);
    b
}

fn sha256(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn a_changed_mesh_file_is_found_by_its_content() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, mesh: &[u8]| {
        let folder = dir.path().join(name);
        std::fs::create_dir_all(folder.join("meshes")).unwrap();
        std::fs::write(folder.join("meshes/arm.stl"), mesh).unwrap();
        std::fs::write(folder.join("robot.urdf"), MESH_ROBOT).unwrap();
        folder.join("robot.urdf")
    };
    let a = write("a", &stl(0.1));
    let same = write("same", &stl(0.1));
    let b = write("b", &stl(0.2));
    assert!(!compare(&a, &same).2.changed());
    let (_, _, d) = compare(&a, &b);
    assert_eq!(d.elements.len(), 1, "{:#?}", d.elements);
    let change = &d.elements[0].changes[0];
    assert_eq!(change.field, "collision[0] mesh content");
    assert_eq!(
        change.old.to_string(),
        format!("sha256 {}", sha256(&stl(0.1)))
    );
    assert_eq!(
        change.new.to_string(),
        format!("sha256 {}", sha256(&stl(0.2)))
    );
    // A mesh that cannot be read is a note, not a change.
    std::fs::remove_file(dir.path().join("same/meshes/arm.stl")).unwrap();
    let (_, _, d) = compare(&a, &same);
    assert!(!d.changed());
    assert!(
        d.notes.iter().any(|n| n.contains("not compared")),
        "{:?}",
        d.notes
    );
}

#[test]
#[ignore = "needs ../shared/robots"]
fn a_mass_change_shows_the_gravity_torque_change_that_dynamics_computes() {
    let (panda, _) = common::shared_robot("panda");
    let dir = tempfile::tempdir().unwrap();
    let new = copy_with(dir.path(), &panda, "heavier.urdf", |t| {
        replace_once(
            t,
            "<mass value=\"1.225946\"/>",
            "<mass value=\"1.725946\"/>",
        )
    });
    let out = tool()
        .arg("diff")
        .arg(&panda)
        .arg(&new)
        .args(["--format", "json", "--samples", "2000"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v = json(&out);
    let change = &v["elements"][0]["changes"][0];
    assert_eq!(change["field"], "mass");
    assert_eq!(
        (change["old"].as_f64(), change["new"].as_f64()),
        (Some(1.225946), Some(1.725946))
    );
    let robot = &v["impact"]["robot"];
    let mass = |k: &str| robot[k].as_f64().unwrap();
    assert!((mass("new_total_mass_kg") - mass("old_total_mass_kg") - 0.5).abs() < 1e-12);

    // The `dynamics` command on both files at the reported configuration.
    let (a, _) = (side(&panda), side(&new));
    let gravity_at = |file: &Path, q: &[(String, f64)]| -> Vec<f64> {
        let values: Vec<String> = a
            .model
            .coordinates
            .iter()
            .map(|&j| {
                let name = &a.model.joints[j].name;
                q.iter().find(|(n, _)| n == name).unwrap().1.to_string()
            })
            .collect();
        let out = tool()
            .arg("dynamics")
            .arg(file)
            .args(["--format", "json", "--q", &values.join(",")])
            .output()
            .unwrap();
        let d = json(&out);
        d["results"][0]["tau"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let mut checked = 0;
    let mut largest: f64 = 0.0;
    for (k, g) in robot["gravity"].as_array().unwrap().iter().enumerate() {
        let reported = g["max_change"].as_f64().unwrap();
        largest = largest.max(reported);
        if reported < 1e-9 {
            continue;
        }
        let q = configuration(&g["max_change_configuration"]);
        let (ta, tb) = (gravity_at(&panda, &q), gravity_at(&new, &q));
        let fk = (tb[k] - ta[k]).abs();
        assert!(
            (fk - reported).abs() < 1e-9,
            "{}: dynamics says {fk}, diff {reported}",
            g["new_joint"]
        );
        let share = g["max_change_of_effort"].as_f64().unwrap();
        assert!((share - reported / g["new_effort"].as_f64().unwrap()).abs() < 1e-15);
        checked += 1;
    }
    // 0.5 kg on a link after joint 5: joints 2, 3 and 4 feel it.
    assert!(checked >= 3, "{checked} joints checked");
    assert!(largest > 0.1, "{largest}");
    // And the largest over the samples is the largest over those samples:
    // every sample's change, from the library, stays below it.
    let (a, b) = (side(&panda), side(&new));
    let (da, db) = (
        Dynamics::new(&a.model, &DynamicsOptions::default()).unwrap(),
        Dynamics::new(&b.model, &DynamicsOptions::default()).unwrap(),
    );
    let (mut xa, mut xb) = (DynamicsData::new(&da), DynamicsData::new(&db));
    let d = diff::compare(
        &a,
        &b,
        &diff::Options {
            impact: diff::impact::Options {
                samples: 300,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap();
    let impact = d.impact.unwrap();
    for sample in 0..300 {
        let q = impact.configuration(sample);
        let ga = da.gravity(&mut xa, &q).to_vec();
        let gb = db.gravity(&mut xb, &q).to_vec();
        for g in &impact.robot.gravity {
            let k = g.coordinate;
            assert!((gb[k] - ga[k]).abs() <= g.change.unwrap().value);
        }
    }
}

#[test]
fn markdown_output_snapshot() {
    // fixtures/diff: a longer upper arm, a heavier link, a rename and a
    // narrower range, among re-spelled numbers, comments and reordering.
    let out = tool()
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "diff",
            "fixtures/diff/arm_v1.urdf",
            "fixtures/diff/arm_v2.urdf",
        ])
        .args(["--format", "markdown", "--fail-above", "1mm,0.1deg,1%"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    insta::assert_snapshot!(String::from_utf8_lossy(&out.stdout));
}

#[test]
fn thresholds_decide_the_exit_code_and_threads_do_not_change_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let robot = common::fixture("arm_6r.urdf");
    let moved = copy_with(dir.path(), &robot, "moved.urdf", |t| {
        replace_once(
            t,
            "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"0 0 0.3005\" rpy=\"0 0 0\"/>",
        )
    });
    let run = |extra: &[&str]| {
        tool()
            .arg("diff")
            .arg(&robot)
            .arg(&moved)
            .args(extra)
            .output()
            .unwrap()
    };
    assert_eq!(run(&[]).status.code(), Some(1));
    assert_eq!(run(&["--fail-above", "1mm"]).status.code(), Some(0));
    assert_eq!(run(&["--fail-above", "0.4mm,1deg"]).status.code(), Some(1));
    let bad = run(&["--fail-above", "1 furlong"]);
    assert_eq!(bad.status.code(), Some(2));
    let one = run(&["--format", "json", "--threads", "1", "--samples", "3000"]);
    let two = run(&["--format", "json", "--threads", "2", "--samples", "3000"]);
    assert_eq!(one.stdout, two.stdout);
    let v = json(&one);
    assert!(v["gate"].is_null());
    let d = v["impact"]["chains"][0]["max_tip_displacement_m"]
        .as_f64()
        .unwrap();
    assert!((d - 5e-4).abs() < 1e-12, "{d}");
}

#[test]
fn a_joint_made_fixed_is_held_and_fails_every_gate() {
    let dir = tempfile::tempdir().unwrap();
    let robot = common::fixture("arm_6r.urdf");
    let fixed = copy_with(dir.path(), &robot, "fixed.urdf", |t| {
        replace_once(
            t,
            "<joint name=\"joint6\" type=\"revolute\"",
            "<joint name=\"joint6\" type=\"fixed\"",
        )
    });
    let (_, _, d) = compare(&robot, &fixed);
    let impact = d.impact.as_ref().unwrap();
    let chain = &impact.chains[0];
    assert_eq!(chain.only_old, vec!["joint6".to_string()]);
    assert!(
        impact
            .notes
            .iter()
            .any(|n| n.contains("joint6") && n.contains("held at 0"))
    );
    // Held at 0 in the old file, fixed in the new: the same tip pose.
    assert!(chain.displacement.value < 1e-12 && chain.rotation.value < 1e-12);
    let out = tool()
        .arg("diff")
        .arg(&robot)
        .arg(&fixed)
        .args(["--fail-above", "1m,180deg"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("its coordinates differ"));
}

#[test]
fn unreadable_inputs_exit_2_with_a_location() {
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken.urdf");
    std::fs::write(
        &broken,
        "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n",
    )
    .unwrap();
    let robot = common::fixture("arm_6r.urdf");
    let out = tool()
        .arg("diff")
        .arg(&robot)
        .arg(&broken)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(&format!("{}:3:", broken.display())),
        "{stderr}"
    );
    let out = tool()
        .args(["diff", "no/such.urdf"])
        .arg(&robot)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no/such.urdf"));
}

fn git(dir: &Path, args: &[&str]) {
    let out = std::process::Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(["-c", "user.name=test", "-c", "user.email=test@example.com"])
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "git {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn git_revisions_are_read_with_their_meshes() {
    let dir = tempfile::tempdir().unwrap();
    let repo = dir.path();
    git(repo, &["init", "-q"]);
    std::fs::create_dir_all(repo.join("urdf/meshes")).unwrap();
    std::fs::write(repo.join("urdf/meshes/arm.stl"), stl(0.1)).unwrap();
    std::fs::write(repo.join("urdf/robot.urdf"), MESH_ROBOT).unwrap();
    git(repo, &["add", "."]);
    git(repo, &["commit", "-qm", "robot"]);
    // The pull request: a wider joint range and a new mesh.
    std::fs::write(
        repo.join("urdf/robot.urdf"),
        MESH_ROBOT.replace("upper=\"1\"", "upper=\"1.5\""),
    )
    .unwrap();
    std::fs::write(repo.join("urdf/meshes/arm.stl"), stl(0.3)).unwrap();

    for args in [
        vec![
            "diff",
            "--git",
            "HEAD",
            "urdf/robot.urdf",
            "--format",
            "json",
        ],
        vec![
            "diff",
            "git:HEAD:urdf/robot.urdf",
            "urdf/robot.urdf",
            "--format",
            "json",
        ],
    ] {
        let out = tool().current_dir(repo).args(&args).output().unwrap();
        assert_eq!(
            out.status.code(),
            Some(1),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v = json(&out);
        assert_eq!(v["old"]["file"], "HEAD:urdf/robot.urdf");
        let fields: Vec<&str> = v["elements"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|e| e["changes"].as_array().unwrap())
            .map(|c| c["field"].as_str().unwrap())
            .collect();
        assert_eq!(
            fields,
            vec!["limit upper", "collision[0] mesh content"],
            "{args:?}"
        );
        let mesh = &v["elements"][1]["changes"][0];
        assert_eq!(mesh["old"], format!("sha256 {}", sha256(&stl(0.1))));
        assert_eq!(mesh["new"], format!("sha256 {}", sha256(&stl(0.3))));
        let line = line_of(MESH_ROBOT, "upper=");
        let column = MESH_ROBOT
            .lines()
            .nth(line - 1)
            .unwrap()
            .find("upper=")
            .unwrap()
            + 8;
        assert_eq!(
            v["elements"][0]["changes"][0]["old_at"],
            format!("HEAD:urdf/robot.urdf:{line}:{column}")
        );
    }
    // Unchanged at HEAD: exit 0, from a subfolder too.
    git(repo, &["commit", "-qam", "wider"]);
    let out = tool()
        .current_dir(repo.join("urdf"))
        .args(["diff", "--git", "HEAD", "robot.urdf"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Two revisions, no working tree involved.
    let out = tool()
        .current_dir(repo)
        .args([
            "diff",
            "git:HEAD~1:urdf/robot.urdf",
            "git:HEAD:urdf/robot.urdf",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    // Unknown revision, and a file that is not at the revision: exit 2.
    for (args, expect) in [
        (
            vec!["diff", "--git", "no-such-branch", "urdf/robot.urdf"],
            "no-such-branch",
        ),
        (
            vec!["diff", "git:HEAD:urdf/other.urdf", "urdf/robot.urdf"],
            "no such file at HEAD",
        ),
    ] {
        let out = tool().current_dir(repo).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(expect), "{stderr}");
    }
    // A broken file at a revision is located there.
    std::fs::write(
        repo.join("urdf/robot.urdf"),
        "<robot name=\"x\">\n<link>\n</robot>\n",
    )
    .unwrap();
    git(repo, &["commit", "-qam", "broken"]);
    std::fs::write(repo.join("urdf/robot.urdf"), MESH_ROBOT).unwrap();
    let out = tool()
        .current_dir(repo)
        .args(["diff", "--git", "HEAD", "urdf/robot.urdf"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("HEAD:urdf/robot.urdf:3:"), "{stderr}");
}

/// Writes `text` as `name` in `dir` and loads it.
fn inline(dir: &Path, name: &str, text: &str) -> Side {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    side(&path)
}

const TWO_FRAMES: &str = r#"<robot name="r">
  <link name="base"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="arm">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry><material name="red"/></visual>
  </link>
  <link name="cam_a"/>
  <link name="cam_b"/>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
  <joint name="fa" type="fixed"><parent link="arm"/><child link="cam_a"/></joint>
  <joint name="fb" type="fixed"><parent link="arm"/><child link="cam_b"/></joint>
  <material name="red"><color rgba="1 0 0 1"/></material>
</robot>
"#;

#[test]
fn renames_found_through_the_tree_and_ambiguous_ones_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let old = inline(dir.path(), "old.urdf", TWO_FRAMES);
    // A joint and its child link renamed at once: a rename of both.
    let both = inline(
        dir.path(),
        "both.urdf",
        &TWO_FRAMES
            .replace("\"arm\"", "\"upper_arm\"")
            .replace("name=\"j\"", "name=\"shoulder\""),
    );
    let d = diff::compare(&old, &both, &diff::Options::default()).unwrap();
    let statuses: Vec<(ElementKind, Status, &str)> = d
        .elements
        .iter()
        .map(|e| (e.kind, e.status, e.name()))
        .collect();
    assert_eq!(
        statuses,
        vec![
            (ElementKind::Joint, Status::Renamed, "shoulder"),
            (ElementKind::Link, Status::Renamed, "upper_arm")
        ]
    );
    // Two identical frames and their identical fixed joints all renamed:
    // nothing says which is which, so they are removed and added.
    let frames = inline(
        dir.path(),
        "frames.urdf",
        &TWO_FRAMES
            .replace("cam_a", "camera_1")
            .replace("cam_b", "camera_2")
            .replace("\"fa\"", "\"f1\"")
            .replace("\"fb\"", "\"f2\""),
    );
    let d = diff::compare(&old, &frames, &diff::Options::default()).unwrap();
    let count = |s: Status| d.elements.iter().filter(|e| e.status == s).count();
    assert_eq!(
        (count(Status::Added), count(Status::Removed)),
        (4, 4),
        "{:#?}",
        d.elements
    );
    assert_eq!(count(Status::Renamed), 0);
    // Neither default tip is in the other file: the longest chain both
    // files have is measured, and a note says so.
    let impact = d.impact.unwrap();
    assert_eq!(impact.chains.len(), 1);
    assert_eq!(impact.chains[0].new_tip, "arm");
    assert!(
        impact
            .notes
            .iter()
            .any(|n| n.contains("longest chain in both")),
        "{:?}",
        impact.notes
    );
}

#[test]
fn inertia_is_compared_in_the_link_frame_and_materials_only_when_asked() {
    let dir = tempfile::tempdir().unwrap();
    let old = inline(dir.path(), "old.urdf", TWO_FRAMES);
    // The inertial frame turned a quarter about z with the tensor turned
    // back: the same body.
    let turned = inline(
        dir.path(),
        "turned.urdf",
        &TWO_FRAMES.replace(
            "<origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"1\"/>\n      <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\"",
            "<origin xyz=\"0.1 0 0\" rpy=\"0 0 1.5707963267948966\"/>\n      <mass value=\"1\"/>\n      <inertia ixx=\"0.02\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\"",
        ),
    );
    let d = diff::compare(&old, &turned, &diff::Options::default()).unwrap();
    assert!(!d.changed(), "{:#?}", d.elements);
    // A changed tensor: the principal moments, ascending.
    let heavier = inline(
        dir.path(),
        "heavier.urdf",
        &TWO_FRAMES.replace("izz=\"0.03\"", "izz=\"0.04\""),
    );
    let d = diff::compare(&old, &heavier, &diff::Options::default()).unwrap();
    let c = &d.elements[0].changes[0];
    assert_eq!(c.field, "inertia");
    let moments = |v: &diff::Value| match v {
        diff::Value::Numbers(n, "kg·m²") => n.clone(),
        other => panic!("{other:?}"),
    };
    let (a, b) = (moments(&c.old), moments(&c.new));
    for (x, y) in a.iter().zip([0.01, 0.02, 0.03]) {
        assert!((x - y).abs() < 1e-15);
    }
    assert!((b[2] - 0.04).abs() < 1e-15);
    // A colour change: not a change unless asked; a renamed material with
    // the same colour is no change even then.
    let blue = inline(
        dir.path(),
        "blue.urdf",
        &TWO_FRAMES.replace("rgba=\"1 0 0 1\"", "rgba=\"0 0 1 1\""),
    );
    assert!(
        !diff::compare(&old, &blue, &diff::Options::default())
            .unwrap()
            .changed()
    );
    let materials = diff::Options {
        materials: true,
        ..Default::default()
    };
    let d = diff::compare(&old, &blue, &materials).unwrap();
    assert_eq!(d.elements[0].changes[0].field, "visual[0] material");
    let renamed = inline(
        dir.path(),
        "renamed_material.urdf",
        &TWO_FRAMES.replace("\"red\"", "\"crimson\""),
    );
    assert!(!diff::compare(&old, &renamed, &materials).unwrap().changed());
}

#[test]
fn xacro_inputs_are_expanded_and_located_in_their_source_at_both_revisions() {
    let dir = tempfile::tempdir().unwrap();
    let repo = dir.path();
    git(repo, &["init", "-q"]);
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/xacro/locations");
    let arm = std::fs::read_to_string(fixture.join("arm.xacro")).unwrap();
    std::fs::create_dir_all(repo.join("urdf")).unwrap();
    std::fs::copy(
        fixture.join("robot.urdf.xacro"),
        repo.join("urdf/robot.urdf.xacro"),
    )
    .unwrap();
    std::fs::write(repo.join("urdf/arm.xacro"), &arm).unwrap();
    git(repo, &["add", "."]);
    git(repo, &["commit", "-qm", "robot"]);
    // The change is in the included macro library, not in the top file.
    let changed = arm.replace("<mass value=\"1\"/>", "<mass value=\"1.5\"/>");
    std::fs::write(repo.join("urdf/arm.xacro"), &changed).unwrap();

    let out = tool()
        .current_dir(repo)
        .args([
            "diff",
            "--git",
            "HEAD",
            "urdf/robot.urdf.xacro",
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
    let v = json(&out);
    let changes: Vec<&serde_json::Value> = v["elements"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|e| e["changes"].as_array().unwrap())
        .filter(|c| c["field"] == "mass")
        .collect();
    // Both links made by the macro change mass, each located at the one
    // line of the macro that made it, in the revision's file and in the
    // working tree's.
    assert_eq!(changes.len(), 2, "{v:#}");
    let line = line_of(&arm, "<mass value");
    for c in changes {
        let old_at = c["old_at"].as_str().unwrap();
        let new_at = c["new_at"].as_str().unwrap();
        assert!(
            old_at.starts_with(&format!("HEAD:urdf/arm.xacro:{line}:")),
            "{old_at}"
        );
        assert!(
            new_at.starts_with(&format!("urdf/arm.xacro:{line}:")),
            "{new_at}"
        );
    }
    // Committed: no change between the revision and the working tree.
    git(repo, &["commit", "-qam", "heavier"]);
    let out = tool()
        .current_dir(repo)
        .args(["diff", "--git", "HEAD", "urdf/robot.urdf.xacro"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A xacro robot reading its link's mass from a YAML file and its arm
/// from a macro library.
const XACRO_TOP: &str = r#"<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="p" value="${xacro.load_yaml('params.yaml')}"/>
  <xacro:include filename="arm.xacro"/>
  <link name="base"/>
  <xacro:arm parent="base" mass="${p['mass']}"/>
</robot>
"#;

const XACRO_ARM: &str = r#"<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="arm" params="parent mass">
    <link name="arm">
      <inertial><mass value="${mass}"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    </link>
    <joint name="j" type="revolute">
      <parent link="${parent}"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="10" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
"#;

#[test]
fn a_xacro_input_at_a_revision_reads_nothing_from_the_working_tree() {
    let dir = tempfile::tempdir().unwrap();
    let repo = dir.path();
    git(repo, &["init", "-q"]);
    std::fs::create_dir_all(repo.join("urdf")).unwrap();
    std::fs::write(repo.join("urdf/robot.urdf.xacro"), XACRO_TOP).unwrap();
    std::fs::write(repo.join("urdf/arm.xacro"), XACRO_ARM).unwrap();
    std::fs::write(repo.join("urdf/params.yaml"), "mass: 1\n").unwrap();
    git(repo, &["add", "."]);
    git(repo, &["commit", "-qm", "robot"]);
    let run = |args: &[&str]| tool().current_dir(repo).args(args).output().unwrap();
    let both = [
        "diff",
        "git:HEAD:urdf/robot.urdf.xacro",
        "git:HEAD:urdf/robot.urdf.xacro",
    ];

    // Edits on disk that were never committed are not the revision's.
    std::fs::write(repo.join("urdf/params.yaml"), "mass: 2\n").unwrap();
    std::fs::write(repo.join("urdf/arm.xacro"), XACRO_ARM.replace("0.1", "0.2")).unwrap();
    let out = run(&both);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = run(&[
        "diff",
        "--git",
        "HEAD",
        "urdf/robot.urdf.xacro",
        "--format",
        "json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let fields: Vec<String> = json(&out)["elements"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|e| e["changes"].as_array().unwrap().clone())
        .map(|c| c["field"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(fields, ["origin xyz", "mass"]);

    // An include and a YAML file that are not at the revision: exit 2,
    // never read from the working tree, where they are.
    for (committed, missing) in [("arm.xacro", "params.yaml"), ("params.yaml", "arm.xacro")] {
        git(repo, &["rm", "-q", "--cached", &format!("urdf/{missing}")]);
        git(repo, &["add", &format!("urdf/{committed}")]);
        git(repo, &["commit", "-qm", &format!("without {missing}")]);
        let out = run(&both);
        assert_eq!(out.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains(&format!("HEAD:urdf/{missing} is not at HEAD")),
            "{stderr}"
        );
        assert!(stderr.contains("HEAD:urdf/robot.urdf.xacro:"), "{stderr}");
        git(repo, &["add", &format!("urdf/{missing}")]);
        git(repo, &["commit", "-qm", &format!("with {missing}")]);
    }

    // A wildcard include matches the revision's files, not the disk's.
    std::fs::write(
        repo.join("urdf/robot.urdf.xacro"),
        XACRO_TOP.replace("arm.xacro", "ar*.xacro"),
    )
    .unwrap();
    git(repo, &["commit", "-qam", "wildcard"]);
    std::fs::write(
        repo.join("urdf/art.xacro"),
        "<robot><link name=\"extra\"/></robot>",
    )
    .unwrap();
    let out = run(&[
        "diff",
        "git:HEAD~1:urdf/robot.urdf.xacro",
        "git:HEAD:urdf/robot.urdf.xacro",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn a_mesh_not_in_the_object_store_says_so_once() {
    let dir = tempfile::tempdir().unwrap();
    let repo = dir.path();
    git(repo, &["init", "-q"]);
    std::fs::create_dir_all(repo.join("urdf/meshes")).unwrap();
    std::fs::write(repo.join("urdf/meshes/arm.stl"), stl(0.1)).unwrap();
    // What Git LFS commits in place of a mesh (the real one is on disk).
    let pointer = "version https://git-lfs.github.com/spec/v1\noid sha256:0b1e\nsize 134\n";
    std::fs::write(repo.join("urdf/meshes/hand.stl"), pointer).unwrap();
    // Each mesh used twice: by the visual and by the collision.
    let robot = MESH_ROBOT.replace(
        "<collision><geometry><mesh filename=\"meshes/arm.stl\"/></geometry></collision>",
        "<visual><geometry><mesh filename=\"meshes/arm.stl\"/></geometry></visual>\n    \
         <collision><geometry><mesh filename=\"meshes/arm.stl\"/></geometry></collision>\n    \
         <visual><geometry><mesh filename=\"meshes/hand.stl\"/></geometry></visual>\n    \
         <collision><geometry><mesh filename=\"meshes/hand.stl\"/></geometry></collision>",
    );
    std::fs::write(repo.join("urdf/robot.urdf"), &robot).unwrap();
    git(repo, &["add", "."]);
    git(repo, &["commit", "-qm", "robot"]);
    std::fs::write(repo.join("urdf/meshes/hand.stl"), stl(0.2)).unwrap();
    std::fs::write(
        repo.join("urdf/robot.urdf"),
        robot.replace("upper=\"1\"", "upper=\"1.5\""),
    )
    .unwrap();
    // arm.stl's blob gone from the object store, as in a partial clone.
    let out = std::process::Command::new("git")
        .arg("-C")
        .arg(repo)
        .args(["rev-parse", "HEAD:urdf/meshes/arm.stl"])
        .output()
        .unwrap();
    let oid = String::from_utf8(out.stdout).unwrap().trim().to_string();
    std::fs::remove_file(repo.join(".git/objects").join(&oid[..2]).join(&oid[2..])).unwrap();

    let out = tool()
        .current_dir(repo)
        .args([
            "diff",
            "--git",
            "HEAD",
            "urdf/robot.urdf",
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
    let v = json(&out);
    let fields: Vec<&str> = v["elements"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|e| e["changes"].as_array().unwrap())
        .map(|c| c["field"].as_str().unwrap())
        .collect();
    assert_eq!(fields, ["limit upper"], "{v:#}");
    let notes: Vec<&str> = v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    assert_eq!(notes.len(), 2, "{notes:#?}");
    for (mesh, why) in [
        ("arm.stl", "a blob this clone has not fetched"),
        ("hand.stl", "a Git LFS pointer"),
    ] {
        let note = notes.iter().find(|n| n.contains(mesh)).unwrap();
        assert!(
            note.contains(&format!("not in the object store ({why})")),
            "{note}"
        );
        assert!(!note.contains("no file"), "{note}");
    }
}

#[test]
fn a_continuous_joints_lower_and_upper_limits_are_not_compared() {
    let dir = tempfile::tempdir().unwrap();
    let wheel = TWO_FRAMES.replace("type=\"revolute\"", "type=\"continuous\"");
    let old = inline(dir.path(), "old.urdf", &wheel);
    // Lower and upper mean nothing on a continuous joint.
    let ranged = inline(
        dir.path(),
        "ranged.urdf",
        &wheel.replace("lower=\"-1\" upper=\"1\"", "lower=\"-3\" upper=\"3\""),
    );
    let d = diff::compare(&old, &ranged, &diff::Options::default()).unwrap();
    assert!(!d.changed(), "{:#?}", d.elements);
    // Effort and velocity still do.
    let stronger = inline(
        dir.path(),
        "stronger.urdf",
        &wheel.replace(
            "lower=\"-1\" upper=\"1\" effort=\"10\"",
            "lower=\"-2\" upper=\"2\" effort=\"12\"",
        ),
    );
    let d = diff::compare(&old, &stronger, &diff::Options::default()).unwrap();
    let fields: Vec<&str> = d.elements[0]
        .changes
        .iter()
        .map(|c| c.field.as_str())
        .collect();
    assert_eq!(fields, ["limit effort"]);
    // Made revolute: the type changes, and the range is the impact's.
    let revolute = inline(dir.path(), "revolute.urdf", TWO_FRAMES);
    let d = diff::compare(&old, &revolute, &diff::Options::default()).unwrap();
    let fields: Vec<&str> = d.elements[0]
        .changes
        .iter()
        .map(|c| c.field.as_str())
        .collect();
    assert_eq!(fields, ["type"]);
    let ranges = &d.impact.unwrap().chains[0].ranges;
    assert_eq!(ranges.len(), 1, "{ranges:#?}");
    // A limit added to a continuous joint says no range.
    let bare = inline(
        dir.path(),
        "bare.urdf",
        &wheel.replace(
            "    <limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/>\n",
            "",
        ),
    );
    let d = diff::compare(&bare, &old, &diff::Options::default()).unwrap();
    let c = &d.elements[0].changes[0];
    assert_eq!(c.field, "limit");
    assert_eq!(c.new.to_string(), "effort 10 N·m, velocity 1 rad/s");
}

#[test]
fn a_chain_missing_from_one_file_is_not_measured_rather_than_0_m() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("old.urdf"), TWO_FRAMES).unwrap();
    // The joint turned around: 'arm' is the new root, 'base' below it, so
    // no chain from base to the old tip exists in the new file.
    std::fs::write(
        dir.path().join("new.urdf"),
        TWO_FRAMES.replace(
            "<parent link=\"base\"/><child link=\"arm\"/>",
            "<parent link=\"arm\"/><child link=\"base\"/>",
        ),
    )
    .unwrap();
    let run = |format: &str| {
        let out = tool()
            .current_dir(dir.path())
            .args(["diff", "old.urdf", "new.urdf", "--format", format])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        String::from_utf8(out.stdout).unwrap()
    };
    let markdown = run("markdown");
    assert!(
        markdown.contains("Tip displacement and rotation **not measured**"),
        "{markdown}"
    );
    assert!(
        markdown.contains("**Not measured**: chain base -> "),
        "{markdown}"
    );
    assert!(
        !markdown.contains("**0 m**") && !markdown.contains("| chain |"),
        "{markdown}"
    );
    let text = run("text");
    assert!(text.contains("not measured: chain base -> "), "{text}");
    assert!(!text.contains("tip displacement"), "{text}");
}

#[test]
fn a_file_that_loads_with_an_error_fails_the_gate() {
    let dir = tempfile::tempdir().unwrap();
    let stray = TWO_FRAMES.replace(
        "<link name=\"cam_a\"/>",
        "<link name=\"cam_a\"/>\n  <link name=\"stray\"/>",
    );
    std::fs::write(dir.path().join("clean.urdf"), TWO_FRAMES).unwrap();
    std::fs::write(dir.path().join("stray.urdf"), &stray).unwrap();
    std::fs::write(dir.path().join("stray2.urdf"), &stray).unwrap();
    let run = |args: &[&str]| {
        tool()
            .current_dir(dir.path())
            .arg("diff")
            .args(args)
            .output()
            .unwrap()
    };
    let line = line_of(&stray, "\"stray\"");
    let why = format!(
        "the new file loads with an error: stray.urdf:{line}:15: error[U007/multiple-roots]: link 'stray' is not connected"
    );
    // A second root link added: a change that moves nothing, yet the gate fails.
    let out = run(&["clean.urdf", "stray.urdf", "--fail-above", "1m,90deg"]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("--fail-above 1m,90deg: exceeded"), "{text}");
    assert!(text.contains(&why), "{text}");
    // The same error in both files and no change: the gate still fails,
    // for both files, in every format; without a gate, no change is exit 0.
    let out = run(&[
        "stray2.urdf",
        "stray.urdf",
        "--fail-above",
        "1mm",
        "--format",
        "markdown",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let markdown = String::from_utf8_lossy(&out.stdout);
    assert!(markdown.contains("no semantic change"), "{markdown}");
    assert!(
        markdown.contains("**Gate** `--fail-above 1mm`: **exceeded**"),
        "{markdown}"
    );
    assert!(markdown.contains(&why), "{markdown}");
    assert!(
        markdown.contains("the old file loads with an error: stray2.urdf:"),
        "{markdown}"
    );
    let out = run(&[
        "stray2.urdf",
        "stray.urdf",
        "--fail-above",
        "1mm",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(json(&out)["gate"]["exceeded"].as_array().unwrap().len(), 2);
    assert_eq!(run(&["stray2.urdf", "stray.urdf"]).status.code(), Some(0));
    let out = run(&["clean.urdf", "clean.urdf", "--fail-above", "1mm"]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn numbers_print_to_their_precision() {
    let dir = tempfile::tempdir().unwrap();
    // An inertial frame turned about z: the link-frame tensor and its
    // principal moments are computed, with rounding.
    let turned = TWO_FRAMES
        .replace(
            "<origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"0.1 0 0\" rpy=\"0.3 0.2 0.1\"/>",
        )
        .replace(
            "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\"",
            "ixx=\"0.00666\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\"",
        )
        .replace("<mass value=\"1\"/>", "<mass value=\"1.2\"/>");
    let old = inline(dir.path(), "old.urdf", &turned);
    let new = inline(
        dir.path(),
        "new.urdf",
        &turned
            .replace("<mass value=\"1.2\"/>", "<mass value=\"1.200053\"/>")
            .replace("izz=\"0.03\"", "izz=\"0.0301\"")
            .replace("effort=\"10\"", "effort=\"10.3\""),
    );
    let d = diff::compare(&old, &new, &diff::Options::default()).unwrap();
    let shown: Vec<String> = d
        .elements
        .iter()
        .flat_map(|e| &e.changes)
        .map(|c| {
            format!(
                "{}: {} -> {} ({})",
                c.field,
                c.old,
                c.new,
                c.detail.as_deref().unwrap_or("")
            )
        })
        .collect();
    assert_eq!(
        shown,
        [
            "limit effort: 10 N·m -> 10.3 N·m (+0.3 N·m)",
            "mass: 1.2 kg -> 1.200053 kg (+5.3e-5 kg)",
            "inertia: 0.00666 0.02 0.03 kg·m² -> 0.00666 0.02 0.0301 kg·m² (principal moments 0, 0, +0.0001 kg·m²)",
        ]
    );
    // A difference has the digits of the numbers as written, no more.
    let fine = inline(
        dir.path(),
        "fine.urdf",
        &turned.replace("effort=\"10\"", "effort=\"10.000000000000002\""),
    );
    let d = diff::compare(&old, &fine, &diff::Options::default()).unwrap();
    assert_eq!(
        d.elements[0].changes[0].detail.as_deref(),
        Some("+2e-15 N·m")
    );
}
