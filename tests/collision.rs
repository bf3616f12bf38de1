//! The collision model: distances against closed forms, meshes against
//! primitives, the disabled-pair matrix, the shared robots at their zero
//! configuration, scene-file errors.

use std::path::{Path, PathBuf};

use urdf_tool::collision::acm::{self, Reason};
use urdf_tool::collision::scene::Scene;
use urdf_tool::collision::{
    CollisionData, CollisionModel, CollisionOptions, MeshMode, Owner, Pairs,
};
use urdf_tool::model::Model;
use urdf_tool::source::Source;

use crate::common;

/// A robot with one link `probe` moved along x by a prismatic joint, the
/// probe's geometry given as URDF `<geometry>` content.
fn probe_robot(dir: &Path, geometry: &str, origin: &str) -> PathBuf {
    let path = dir.join("probe.urdf");
    std::fs::write(
        &path,
        format!(
            r#"<robot name="probe">
  <link name="base"/>
  <link name="probe">
    <collision><origin {origin}/><geometry>{geometry}</geometry></collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="probe"/>
    <axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/>
  </joint>
</robot>"#
        ),
    )
    .unwrap();
    path
}

fn scene(dir: &Path, yaml: &str) -> Scene {
    let path = dir.join("scene.yaml");
    std::fs::write(&path, yaml).unwrap();
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Signed distance between the probe at slide = x and the scene's one obstacle.
fn distances(model: &Model, scene: &Scene, mode: MeshMode, xs: &[f64]) -> Vec<f64> {
    let cm = CollisionModel::new(model, Some(scene), &CollisionOptions { meshes: mode }).unwrap();
    let mut data = CollisionData::new(model, &cm);
    xs.iter()
        .map(|&x| {
            cm.update(model, &mut data, &[x]);
            let p = cm.min_distance(&mut data, Pairs::SceneOnly).unwrap();
            assert_eq!(p.a, Owner::Link(model.link_index("probe").unwrap()));
            assert_eq!(p.b, Owner::Obstacle(0));
            // Witness points are as far apart as the distance when apart.
            if p.distance > 1e-9 {
                assert!(
                    ((p.point_a - p.point_b).norm() - p.distance).abs() < 1e-6,
                    "{mode:?} x={x}: {p:?}"
                );
            }
            p.distance
        })
        .collect()
}

fn check(name: &str, got: &[f64], expected: &[f64], tolerance: f64) {
    for (g, e) in got.iter().zip(expected) {
        assert!((g - e).abs() <= tolerance, "{name}: {g} vs closed form {e}");
    }
}

#[test]
fn primitive_distances_match_closed_forms() {
    let dir = tempfile::tempdir().unwrap();
    let xs = [-3.0, -1.0, 0.5, 1.0, 1.4, 2.0];
    // Sphere r=0.5 against sphere r=0.25 at x=2: |x-2| - 0.75.
    let (_, model) = common::load(&probe_robot(
        dir.path(),
        r#"<sphere radius="0.5"/>"#,
        r#"xyz="0 0 0""#,
    ));
    let s = scene(
        dir.path(),
        "obstacles:\n  - name: ball\n    sphere: {radius: 0.25}\n    pose: {xyz: [2, 0, 0]}\n",
    );
    let expected: Vec<f64> = xs.iter().map(|x| (x - 2.0f64).abs() - 0.75).collect();
    check(
        "sphere-sphere",
        &distances(&model, &s, MeshMode::ConvexHull, &xs),
        &expected,
        1e-9,
    );

    // Sphere r=0.5 against an axis-aligned box 1 x 2 x 2 at x=2, offset in y
    // by 1.5 so the closest feature is an edge for small x.
    let s = scene(
        dir.path(),
        "obstacles:\n  - name: crate\n    box: {size: [1, 2, 2]}\n    pose: {xyz: [2, 1.5, 0]}\n",
    );
    let expected: Vec<f64> = xs
        .iter()
        .map(|&x| {
            let dx = ((x - 2.0f64).abs() - 0.5).max(0.0);
            let dy = (1.5f64 - 1.0).max(0.0);
            (dx * dx + dy * dy).sqrt() - 0.5
        })
        .collect();
    check(
        "sphere-box",
        &distances(&model, &s, MeshMode::ConvexHull, &xs),
        &expected,
        1e-7,
    );

    // A URDF cylinder lies along z: radius 0.2, length 1 at x=2. A sphere
    // beside it (z = 0) sees the curved side; one above it the end cap.
    let s = scene(
        dir.path(),
        "obstacles:\n  - name: post\n    cylinder: {radius: 0.2, length: 1.0}\n    pose: {xyz: [2, 0, 0]}\n",
    );
    let expected: Vec<f64> = xs.iter().map(|x| (x - 2.0f64).abs() - 0.2 - 0.5).collect();
    check(
        "sphere-cylinder side",
        &distances(&model, &s, MeshMode::ConvexHull, &xs[..3]),
        &expected[..3],
        1e-7,
    );
    let (_, above) = common::load(&probe_robot(
        dir.path(),
        r#"<sphere radius="0.1"/>"#,
        r#"xyz="2 0 1.5""#,
    ));
    // Probe centre at (2 + x, 0, 1.5): the cap at z = 0.5 when |x| <= 0.2.
    let near = [-0.15, 0.0, 0.1];
    check(
        "sphere-cylinder cap",
        &distances(&above, &s, MeshMode::ConvexHull, &near),
        &[0.9, 0.9, 0.9],
        1e-7,
    );

    // Box probe 0.4 x 0.4 x 0.4 against the box obstacle: face to face.
    let (_, cube) = common::load(&probe_robot(
        dir.path(),
        r#"<box size="0.4 0.4 0.4"/>"#,
        r#"xyz="0 0 0""#,
    ));
    let s = scene(
        dir.path(),
        "obstacles:\n  - name: crate\n    box: {size: [1, 2, 2]}\n    pose: {xyz: [2, 0, 0]}\n",
    );
    let xs_far = [-3.0, 0.0, 1.0];
    let expected: Vec<f64> = xs_far.iter().map(|x| 2.0 - x - 0.5 - 0.2).collect();
    check(
        "box-box",
        &distances(&cube, &s, MeshMode::ConvexHull, &xs_far),
        &expected,
        1e-7,
    );
    // Overlapping by 0.1 along x: penetration depth 0.1.
    check(
        "box-box penetration",
        &distances(&cube, &s, MeshMode::ConvexHull, &[1.4]),
        &[-0.1],
        1e-7,
    );
}

/// A cube mesh (STL) of edge 1 m, centred on its frame.
fn cube_stl(path: &Path) {
    let quads = [
        [[0., 0., 0.], [0., 1., 0.], [1., 1., 0.], [1., 0., 0.]],
        [[0., 0., 1.], [1., 0., 1.], [1., 1., 1.], [0., 1., 1.]],
        [[0., 0., 0.], [1., 0., 0.], [1., 0., 1.], [0., 0., 1.]],
        [[0., 1., 0.], [0., 1., 1.], [1., 1., 1.], [1., 1., 0.]],
        [[0., 0., 0.], [0., 0., 1.], [0., 1., 1.], [0., 1., 0.]],
        [[1., 0., 0.], [1., 1., 0.], [1., 1., 1.], [1., 0., 1.]],
    ];
    let mut s = String::from("solid cube\n");
    for q in quads {
        for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            s.push_str("facet normal 0 0 0\nouter loop\n");
            for v in t {
                s.push_str(&format!(
                    "vertex {} {} {}\n",
                    v[0] - 0.5,
                    v[1] - 0.5,
                    v[2] - 0.5
                ));
            }
            s.push_str("endloop\nendfacet\n");
        }
    }
    s.push_str("endsolid cube\n");
    std::fs::write(path, s).unwrap();
}

#[test]
fn mesh_cube_matches_a_box() {
    let dir = tempfile::tempdir().unwrap();
    cube_stl(&dir.path().join("cube.stl"));
    // The mesh scaled to 0.4 x 0.4 x 0.4 behaves as the 0.4 box.
    let (_, model) = common::load(&probe_robot(
        dir.path(),
        r#"<mesh filename="cube.stl" scale="0.4 0.4 0.4"/>"#,
        r#"xyz="0 0 0""#,
    ));
    let s = scene(
        dir.path(),
        "obstacles:\n  - name: crate\n    box: {size: [1, 2, 2]}\n    pose: {xyz: [2, 0, 0], rpy: [0, 0, 0.3]}\n",
    );
    let (_, reference) = common::load(&probe_robot(
        dir.path(),
        r#"<box size="0.4 0.4 0.4"/>"#,
        r#"xyz="0 0 0""#,
    ));
    let xs = [-2.0, 0.0, 0.5, 0.9];
    let expected = distances(&reference, &s, MeshMode::ConvexHull, &xs);
    // Closed form at x = -2: the crate's corner (2, 0) + R(0.3) (-0.5, 1)
    // against the probe's edge at (-1.8, 0.2). parry's own cuboid-cuboid
    // distance gets this wrong (3.189 m); the model must not.
    let (s3, c3) = 0.3f64.sin_cos();
    let corner = (2.0 - 0.5 * c3 - s3, -0.5 * s3 + c3);
    let closed = ((corner.0 + 1.8f64).powi(2) + (corner.1 - 0.2f64).powi(2)).sqrt();
    check("rotated boxes", &expected[..1], &[closed], 1e-9);
    for mode in [MeshMode::ConvexHull, MeshMode::TriangleMesh] {
        check(
            &format!("mesh cube ({mode:?})"),
            &distances(&model, &s, mode, &xs),
            &expected,
            1e-7,
        );
    }
    // A mesh obstacle in the scene, relative to the scene file.
    let s = scene(
        dir.path(),
        "obstacles:\n  - name: part\n    mesh: {file: cube.stl, scale: [1, 2, 2]}\n    pose: {xyz: [2, 0, 0], rpy: [0, 0, 0.3]}\n",
    );
    check(
        "mesh obstacle",
        &distances(&reference, &s, MeshMode::ConvexHull, &xs),
        &expected,
        1e-7,
    );
}

fn shared_collision_model(urdf: &Path, name: &str) -> (Model, CollisionModel) {
    let (_, model) = common::load(urdf);
    let cm = CollisionModel::new(&model, None, &CollisionOptions::default())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    (model, cm)
}

#[test]
#[ignore = "needs ../shared/robots"]
fn disabled_pairs_of_panda_and_ur5e_include_every_adjacent_pair() {
    for (name, urdf, _) in common::shared_robot_each(&["panda", "ur5e"]) {
        let (model, cm) = shared_collision_model(&urdf, name);
        let matrix = acm::compute(&model, &cm, 1000, 1);
        let disabled = matrix.link_pairs(&model);
        let is_disabled =
            |a: usize, b: usize| disabled.contains(&(a, b)) || disabled.contains(&(b, a));
        let has_geometry = |l: usize| cm.links_with_geometry.contains(&l);
        let mut adjacent = 0;
        for j in &model.joints {
            // Walk up past links without geometry to the nearest one with some.
            let mut parent = j.parent_link;
            while !has_geometry(parent) {
                match model.parent_joint[parent] {
                    Some(pj) => parent = model.joints[pj].parent_link,
                    None => break,
                }
            }
            if has_geometry(parent) && has_geometry(j.child_link) {
                adjacent += 1;
                assert!(
                    is_disabled(parent, j.child_link),
                    "{name}: adjacent {} - {} is checked",
                    model.links[parent].name,
                    model.links[j.child_link].name
                );
            }
        }
        assert!(adjacent >= 6, "{name}: {adjacent} adjacent pairs");
        let counts = |r: Reason| matrix.disabled.iter().filter(|p| p.reason == r).count();
        eprintln!(
            "{name}: {} link pairs, {} disabled ({} adjacent, {} never, {} always) from {} samples",
            cm.link_pairs().len(),
            matrix.disabled.len(),
            counts(Reason::Adjacent),
            counts(Reason::Never),
            counts(Reason::Always),
            matrix.samples
        );
        // Round trip through JSON.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("acm.json");
        std::fs::write(&path, matrix.to_json()).unwrap();
        assert_eq!(acm::Acm::load(&path, &model).unwrap(), matrix);
    }
}

/// Link pairs in contact (signed distance <= 0) at q = 0, as "a-b" names.
fn contacts_at_zero(urdf: &Path, name: &str, mode: MeshMode) -> Vec<String> {
    let (_, model) = common::load(urdf);
    let mut cm = CollisionModel::new(&model, None, &CollisionOptions { meshes: mode }).unwrap();
    let hull = CollisionModel::new(&model, None, &CollisionOptions::default()).unwrap();
    let matrix = acm::compute(&model, &hull, 2000, 1);
    cm.disable(&matrix.link_pairs(&model));
    let mut data = CollisionData::new(&model, &cm);
    cm.update(&model, &mut data, &vec![0.0; model.nq()]);
    let touching = cm.within(&mut data, Pairs::SelfOnly, 0.0);
    assert_eq!(
        cm.in_collision(&mut data, Pairs::SelfOnly),
        !touching.is_empty(),
        "{name}"
    );
    let min = cm.min_distance(&mut data, Pairs::SelfOnly).unwrap();
    let names: Vec<String> = touching
        .iter()
        .map(|p| {
            format!(
                "{}-{}",
                cm.owner_name(&model, p.a),
                cm.owner_name(&model, p.b)
            )
        })
        .collect();
    eprintln!(
        "{name} ({mode:?}): {} object pairs checked; minimum {:.5} m ({}-{}); in contact: {:?}",
        cm.pair_count(Pairs::SelfOnly),
        min.distance,
        cm.owner_name(&model, min.a),
        cm.owner_name(&model, min.b),
        touching
            .iter()
            .map(|p| format!(
                "{}-{} {:.5} m",
                cm.owner_name(&model, p.a),
                cm.owner_name(&model, p.b),
                p.distance
            ))
            .collect::<Vec<_>>()
    );
    names
}

/// The zero configuration is collision-free except where the URDF's own
/// geometry overlaps there, confirmed with the exact triangle meshes:
/// - panda: q = 0 puts joint 4 outside its limits [-3.07, -0.07] with the
///   wrist (joint 6 = 0) folded back, so the hand and link 7 sit inside
///   link 5; closed fingers (q = 0) overlap by 0.04 mm, as the fingertip
///   boxes are written (y = 7.58 mm, half-width 7.6 mm).
/// - tiago: with the torso fully down the arm's first link dips into the
///   coarse 0.23 x 0.23 x 0.55 m box of `torso_fixed_column_link`.
///
/// Convex hulls add one contact on tiago (torso_lift_link-arm_2_link), 3.9 mm
/// apart with the real meshes.
#[test]
#[ignore = "needs ../shared/robots"]
fn zero_configuration_of_the_shared_robots() {
    let expected: &[(&str, &[&str], &[&str])] = &[
        ("ur5", &[], &[]),
        ("ur5e", &[], &[]),
        (
            "panda",
            &[
                "panda_link5-panda_hand",
                "panda_link5-panda_link7",
                "panda_leftfinger-panda_rightfinger",
            ],
            &[],
        ),
        ("xarm7", &[], &[]),
        (
            "tiago",
            &["torso_fixed_column_link-arm_1_link"],
            &["torso_lift_link-arm_2_link"],
        ),
    ];
    let names: Vec<&str> = expected.iter().map(|e| e.0).collect();
    let robots = common::shared_robot_each(&names);
    for ((name, real, hull_only), (_, urdf, _)) in expected.iter().zip(robots) {
        let exact = contacts_at_zero(&urdf, name, MeshMode::TriangleMesh);
        let hull = contacts_at_zero(&urdf, name, MeshMode::ConvexHull);
        let sorted = |v: &[String]| {
            let mut v = v.to_vec();
            v.sort();
            v
        };
        let owned = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(sorted(&exact), sorted(&owned(real)), "{name}: exact meshes");
        let mut with_hulls = owned(real);
        with_hulls.extend(owned(hull_only));
        assert_eq!(sorted(&hull), sorted(&with_hulls), "{name}: convex hulls");
    }
}

#[test]
fn scene_errors_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "unknown.yaml",
            "obstacles:\n  - name: a\n    cone: {radius: 1}\n",
            ":3:5:",
            "unknown field `cone`",
        ),
        (
            "pose.yaml",
            "obstacles:\n  - name: a\n    sphere: {radius: 1}\n    pose: {xyz: [1, 2]}\n",
            ":4:",
            "invalid length 2",
        ),
        (
            "pose.json",
            "{\"obstacles\": [\n  {\"name\": \"a\", \"sphere\": {\"radius\": 1},\n   \"pose\": {\"rpy\": [0, \"x\", 0]}}]}\n",
            ":3:",
            "invalid type",
        ),
        (
            "radius.yaml",
            "obstacles:\n  - name: a\n    sphere: {radius: -1}\n",
            ":2:",
            "sphere radius must be positive",
        ),
        (
            "two.yaml",
            "obstacles:\n  - name: a\n    sphere: {radius: 1}\n    box: {size: [1, 1, 1]}\n",
            ":2:",
            "has 2 shapes",
        ),
        (
            "dup.yaml",
            "obstacles:\n  - name: wall\n    sphere: {radius: 1}\n  - name: wall\n    sphere: {radius: 1}\n",
            ":4:11:",
            "used twice",
        ),
        (
            "mesh.yaml",
            "obstacles:\n  - name: a\n    mesh: {file: missing.stl}\n",
            ":3:18:",
            "does not exist",
        ),
    ];
    for (file, text, at, message) in cases {
        let path = dir.path().join(file);
        std::fs::write(&path, text).unwrap();
        let err = Scene::load(&path).unwrap_err().to_string();
        let location = format!("{}{at}", path.display());
        assert!(
            err.starts_with(&location),
            "{file}: expected {location} in {err}"
        );
        assert!(
            err.contains(message),
            "{file}: expected '{message}' in {err}"
        );
    }
    // The documented example parses.
    let example = common::fixture("scenes/workcell.yaml");
    let source = Source::new(&example, std::fs::read_to_string(&example).unwrap());
    assert!(Scene::parse(&source).unwrap().obstacles.len() >= 4);
}

fn tool() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("urdf-tool").unwrap()
}

/// Scene-file errors through the binary: located on stderr, exit 2.
#[test]
fn collide_scene_errors_exit_2_with_a_location() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "cone.yaml",
            "obstacles:\n  - name: a\n    cone: {radius: 1}\n",
            ":3:5: error: ",
        ),
        (
            "pose.json",
            "{\"obstacles\": [{\"name\": \"a\", \"box\": {\"size\": [1, 1, 1]},\n  \"pose\": {\"xyz\": [0, 0]}}]}",
            ":2:",
        ),
    ];
    for (file, text, at) in cases {
        let path = dir.path().join(file);
        std::fs::write(&path, text).unwrap();
        let out = tool()
            .arg("collide")
            .arg(common::fixture("arm_6r.urdf"))
            .args(["--q-all", "0,0,0,0,0,0", "--scene"])
            .arg(&path)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {stderr}");
        let location = format!("{}{at}", path.display());
        assert!(
            stderr.contains(&location),
            "{file}: expected {location} in {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

/// A sphere robot next to a scene: JSON shape, exit 0 when clear and 1 in
/// contact, the ACM written and read back, CSV input.
#[test]
fn collide_reports_distances_and_exits_1_on_contact() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = probe_robot(dir.path(), r#"<sphere radius="0.5"/>"#, r#"xyz="0 0 0""#);
    let scene = dir.path().join("scene.json");
    std::fs::write(
        &scene,
        r#"{"obstacles": [{"name": "wall", "box": {"size": [0.2, 4, 4]}, "pose": {"xyz": [2, 0, 0]}}]}"#,
    )
    .unwrap();
    let acm = dir.path().join("acm.json");
    let run = |q: &str| {
        tool()
            .arg("collide")
            .arg(&urdf)
            .arg("--scene")
            .arg(&scene)
            .args([
                "--q-all",
                q,
                "--margin",
                "0.5",
                "--format",
                "json",
                "--write-acm",
            ])
            .arg(&acm)
            .output()
            .unwrap()
    };
    let out = run("1.0");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let r = &v["results"][0];
    assert_eq!(r["in_collision"], false);
    assert_eq!(r["min_distance"]["a"], "probe");
    assert_eq!(r["min_distance"]["b"], "wall");
    assert_eq!(r["min_distance"]["kind"], "scene");
    let d = r["min_distance"]["distance"].as_f64().unwrap();
    assert!((d - 0.4).abs() < 1e-9, "{d}");
    assert_eq!(r["within_margin"].as_array().unwrap().len(), 1);
    let out = run("1.6");
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let depth = v["results"][0]["min_distance"]["penetration_depth"]
        .as_f64()
        .unwrap();
    assert!((depth - 0.2).abs() < 1e-7, "{depth}");
    // The written matrix loads back; CSV input with a plain joint column.
    let input = dir.path().join("q.csv");
    std::fs::write(&input, "slide\n0\n1.6\n").unwrap();
    let out = tool()
        .arg("collide")
        .arg(&urdf)
        .arg("--scene")
        .arg(&scene)
        .arg("--acm")
        .arg(&acm)
        .arg("--input")
        .arg(&input)
        .args(["--format", "csv"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let csv = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 3, "{csv}");
    assert!(rows[1].starts_with("false,"), "{csv}");
    assert!(rows[2].starts_with("true,"), "{csv}");
}

/// SRDF `<disable_collisions>`: read, and an unknown link is a located error.
#[test]
#[ignore = "needs ../shared/robots"]
fn srdf_disable_collisions_are_read_and_checked() {
    let (urdf, _) = common::shared_robot("panda");
    let (model, cm) = shared_collision_model(&urdf, "panda");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("panda.srdf");
    std::fs::write(
        &path,
        "<robot name=\"panda\">\n  <disable_collisions link1=\"panda_link0\" link2=\"panda_link1\" reason=\"Adjacent\"/>\n  <disable_collisions link1=\"panda_link5\" link2=\"panda_hand\" reason=\"Never\"/>\n</robot>\n",
    )
    .unwrap();
    let matrix = acm::Acm::load(&path, &model).unwrap();
    assert_eq!(matrix.disabled.len(), 2);
    assert_eq!(matrix.disabled[1].reason, Reason::Never);
    assert_eq!(matrix.link_pairs(&model).len(), 2);
    assert!(cm.link_pairs().len() > 2);
    std::fs::write(
        &path,
        "<robot name=\"panda\">\n  <disable_collisions link1=\"panda_link0\" link2=\"panda_link99\"/>\n</robot>\n",
    )
    .unwrap();
    let err = acm::Acm::load(&path, &model).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{}:2:50:", path.display())),
        "{err}"
    );
}

/// The lowest point of a link's collision geometry along `normal` (world
/// frame), written out from the URDF without the collision module: mesh
/// vertices (the hull's lowest point is a vertex), box corners, sphere,
/// cylinder and capsule formulas.
fn lowest_along(
    model: &Model,
    tree: &urdf_tool::kinematics::TreeData,
    normal: &nalgebra::Vector3<f64>,
) -> f64 {
    use nalgebra::{Point3, Vector3};
    use urdf_tool::model::Shape;
    use urdf_tool::packages::MeshResolution;
    let mut lowest = f64::INFINITY;
    for (l, link) in model.links.iter().enumerate() {
        let Some((b, body_from_link)) = model.link_in_body[l] else {
            continue;
        };
        let world_from_link = tree.world_from_body[b] * body_from_link;
        for g in &link.collisions {
            let pose = world_from_link * g.link_from_geometry;
            let height = |p: Point3<f64>| (pose * p).coords.dot(normal);
            let axis = pose.rotation * Vector3::z();
            let sideways = (1.0 - axis.dot(normal).powi(2)).max(0.0).sqrt();
            let h = match &g.shape {
                Shape::Box(size) => {
                    let mut m = f64::INFINITY;
                    for sx in [-0.5, 0.5] {
                        for sy in [-0.5, 0.5] {
                            for sz in [-0.5, 0.5] {
                                m = m.min(height(Point3::new(
                                    sx * size.x,
                                    sy * size.y,
                                    sz * size.z,
                                )));
                            }
                        }
                    }
                    m
                }
                Shape::Sphere { radius } => height(Point3::origin()) - radius,
                Shape::Cylinder { radius, length } => {
                    let end = |s: f64| height(Point3::new(0.0, 0.0, s * length / 2.0));
                    end(-1.0).min(end(1.0)) - radius * sideways
                }
                Shape::Capsule { radius, length } => {
                    let end = |s: f64| height(Point3::new(0.0, 0.0, s * length / 2.0));
                    end(-1.0).min(end(1.0)) - radius
                }
                Shape::Mesh {
                    scale,
                    resolution: MeshResolution::Found(path),
                    ..
                } => {
                    let mesh = urdf_tool::mesh::TriMesh::load(path).unwrap();
                    mesh.vertices
                        .iter()
                        .map(|v| height(Point3::from(v.component_mul(scale))))
                        .fold(f64::INFINITY, f64::min)
                }
                Shape::Mesh { .. } => continue,
            };
            lowest = lowest.min(h);
        }
    }
    lowest
}

/// A half-space gives the same signed distances as the equivalent thick
/// slab (a 20 m box whose top face is the plane) and as the lowest point of
/// the robot's hulls along the normal, at random configurations: a floor
/// and a tilted plane, on four robots. (parry 0.31 got the shape/half-space
/// order wrong: a base 2 mm above the floor was 2 mm deep.)
#[test]
#[ignore = "needs ../shared/robots"]
fn half_spaces_match_a_slab_and_the_lowest_hull_point() {
    use nalgebra::Vector3;
    let dir = tempfile::tempdir().unwrap();
    for (name, urdf, _) in common::shared_robot_each(&["panda", "ur5e", "xarm7", "tiago"]) {
        let (_, model) = common::load(&urdf);
        let tilt: f64 = 0.4;
        for (normal_yaml, rpy, normal, offset) in [
            ("[0, 0, 1]", "[0, 0, 0]", Vector3::new(0.0, 0.0, 1.0), 0.05),
            (
                "[0, -0.3894183423086505, 0.9210609940028851]",
                "[0.4, 0, 0]",
                Vector3::new(0.0, -tilt.sin(), tilt.cos()),
                -0.1,
            ),
        ] {
            let point = normal * offset;
            let slab_centre = point - normal * 10.0;
            let half = scene(
                dir.path(),
                &format!(
                    "obstacles:\n  - name: plane\n    half_space: {{normal: {normal_yaml}}}\n    pose: {{xyz: [{}, {}, {}]}}\n",
                    point.x, point.y, point.z
                ),
            );
            let slab = scene(
                dir.path(),
                &format!(
                    "obstacles:\n  - name: slab\n    box: {{size: [20, 20, 20]}}\n    pose: {{xyz: [{}, {}, {}], rpy: {rpy}}}\n",
                    slab_centre.x, slab_centre.y, slab_centre.z
                ),
            );
            let options = CollisionOptions::default();
            let cm_half = CollisionModel::new(&model, Some(&half), &options).unwrap();
            let cm_slab = CollisionModel::new(&model, Some(&slab), &options).unwrap();
            let mut data_half = CollisionData::new(&model, &cm_half);
            let mut data_slab = CollisionData::new(&model, &cm_slab);
            let mut tree = urdf_tool::kinematics::TreeData::new(&model);
            for i in 0..40 {
                let mut rng = urdf_tool::rng::Rng::stream(7, i);
                let q: Vec<f64> = model
                    .coordinates
                    .iter()
                    .map(|&j| {
                        let (lo, hi) = model.joints[j].sampling_range();
                        rng.uniform(lo, hi)
                    })
                    .collect();
                cm_half.update(&model, &mut data_half, &q);
                cm_slab.update(&model, &mut data_slab, &q);
                urdf_tool::kinematics::forward_kinematics(&model, &mut tree, &q);
                let h = cm_half
                    .min_distance(&mut data_half, Pairs::SceneOnly)
                    .unwrap();
                let s = cm_slab
                    .min_distance(&mut data_slab, Pairs::SceneOnly)
                    .unwrap();
                let analytic = lowest_along(&model, &tree, &normal) - offset;
                assert!(
                    (h.distance - analytic).abs() < 1e-9,
                    "{name} {normal_yaml} q#{i}: half-space {} vs lowest hull point {analytic}",
                    h.distance
                );
                assert!(
                    (h.distance - s.distance).abs() < 1e-6,
                    "{name} {normal_yaml} q#{i}: half-space {} vs slab {}",
                    h.distance,
                    s.distance
                );
                // Witnesses: on the plane, and the deepest point above it by the distance.
                assert!((h.point_b.dot(&normal) - offset).abs() < 1e-9);
                assert!(((h.point_a - h.point_b).dot(&normal) - h.distance).abs() < 1e-9);
            }
        }
    }
}
