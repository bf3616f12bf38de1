//! `workspace`: analytic robots, the hull against the hull of every sample,
//! determinism across thread counts, the STL read back, the JSON summary
//! against its documentation, the shared robots against their references.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::Path;

use assert_cmd::Command;
use urdf_tool::kinematics::Chain;
use urdf_tool::workspace::{self, Hull, Observer, Options, Point, Silent, Workspace};

use crate::common;

fn tool() -> Command {
    Command::cargo_bin("urdf-tool").unwrap()
}

fn chain_of(path: &Path, base: Option<&str>, tip: Option<&str>) -> Chain {
    let (_, model) = common::load(path);
    Chain::select(&model, base, tip).unwrap()
}

fn analyse(file: &str, samples: u64, voxel_edge_m: f64) -> Workspace {
    let chain = chain_of(&common::fixture(file), None, None);
    let options = Options {
        samples,
        voxel_edge_m,
        ..Options::default()
    };
    workspace::analyse(&chain, &options, &mut Silent).unwrap()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn planar_2r_reaches_the_disk_of_radius_2() {
    let ws = analyse("planar_2r.urdf", 100_000, 0.02);
    let h = &ws.hull;
    assert_eq!(h.dimension, 2, "a planar arm has a flat hull");
    assert_eq!(h.volume_m3, 0.0);
    assert_eq!(h.plane_normal, Some(nalgebra::Vector3::z()));
    // The sampled hull is inscribed in the disk: below 4 pi, and close.
    let disk = 4.0 * PI;
    assert!(
        h.area_m2 <= disk && relative(h.area_m2, disk) < 2e-3,
        "hull area {} vs {disk}",
        h.area_m2
    );
    assert!(ws.reach.max_from_base_m <= 2.0 + 1e-12 && ws.reach.max_from_base_m > 1.999);
    assert!(
        ws.reach.min_from_base_m < 0.01,
        "the base itself is reachable"
    );
    let z = (ws.reach.bbox_min_m.z, ws.reach.bbox_max_m.z);
    assert_eq!(z, (0.0, 0.0));
    let areas: Vec<f64> = ws.convergence.iter().map(|c| c.hull_area_m2).collect();
    assert!(areas.windows(2).all(|w| w[0] <= w[1]), "{areas:?}");
}

#[test]
fn prismatic_revolute_sweeps_the_annulus() {
    let edge = 0.01;
    let ws = analyse("annulus_rp.urdf", 200_000, edge);
    let h = &ws.hull;
    assert_eq!(h.dimension, 2);
    // The hull covers the void: the disk of radius 1.
    assert!(
        h.area_m2 <= PI && relative(h.area_m2, PI) < 2e-3,
        "{}",
        h.area_m2
    );
    // The void shows in the reach and in the voxels.
    let r = &ws.reach;
    assert!(r.min_from_base_m >= 0.5 - 1e-12 && r.min_from_base_m < 0.5 + 1e-3);
    assert!(r.max_from_base_m <= 1.0 + 1e-12 && r.max_from_base_m > 1.0 - 1e-3);
    assert!((r.min_from_first_axis_m - r.min_from_base_m).abs() < 1e-12);
    let annulus = PI * (1.0 - 0.25);
    let boundary = 2.0 * PI * (1.0 + 0.5);
    let xy = ws.voxels.projections[0].area_m2();
    assert!(
        (xy - annulus).abs() <= 1.5 * boundary * edge,
        "XY projection {xy} m² vs annulus {annulus} m²"
    );
    // One layer of voxels.
    assert_eq!(
        ws.voxels.projections[0].occupied_cells() as u64,
        ws.voxels.occupied
    );
}

#[test]
fn prismatic_2r_fills_a_cylinder() {
    let ws = analyse("cylinder_prr.urdf", 100_000, 0.05);
    let h = &ws.hull;
    assert_eq!(h.dimension, 3);
    let cylinder = 2.0 * PI;
    assert!(
        h.volume_m3 <= cylinder && relative(h.volume_m3, cylinder) < 5e-3,
        "{}",
        h.volume_m3
    );
    let side_and_caps = 2.0 * PI * 2.0 * 0.5 + 2.0 * PI * 4.0;
    // Area converges more slowly than volume (the rim is thinly sampled).
    assert!(
        h.area_m2 <= side_and_caps && relative(h.area_m2, side_and_caps) < 1e-2,
        "{}",
        h.area_m2
    );
    assert!(ws.reach.bbox_min_m.z >= 0.0 && ws.reach.bbox_max_m.z <= 0.5);
    assert!(ws.reach.max_from_first_axis_m <= 2.0 + 1e-12);
    assert!(ws.reach.min_from_first_axis_m < 0.01);
    let v: Vec<f64> = ws.convergence.iter().map(|c| c.hull_volume_m3).collect();
    assert_eq!(
        ws.convergence.iter().map(|c| c.samples).collect::<Vec<_>>(),
        [10_000, 25_000, 50_000, 100_000]
    );
    assert!(v.windows(2).all(|w| w[0] <= w[1]), "{v:?}");
    assert_eq!(v[3], h.volume_m3);
}

/// Collects every sampled position.
struct Collect(Vec<Point>);

impl Observer for Collect {
    fn wants_points(&self) -> bool {
        true
    }

    fn points(&mut self, first: u64, points: &[Point]) -> std::io::Result<()> {
        assert_eq!(first as usize, self.0.len(), "points arrive in index order");
        self.0.extend_from_slice(points);
        Ok(())
    }
}

fn vertex_set(h: &Hull) -> Vec<[u64; 3]> {
    let mut v: Vec<[u64; 3]> = h
        .vertices
        .iter()
        .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
        .collect();
    v.sort_unstable();
    v
}

#[test]
fn hull_from_candidates_equals_the_hull_of_every_sample() {
    assert_hull_from_candidates_is_the_hull_of_every_sample(
        &common::fixture("cylinder_prr.urdf"),
        None,
        None,
        60_000,
    );
}

#[test]
#[ignore = "needs ../shared/robots"]
fn hull_from_candidates_equals_the_hull_of_every_sample_on_the_shared_panda() {
    assert_hull_from_candidates_is_the_hull_of_every_sample(
        &common::shared_robot_file("panda/panda.urdf"),
        Some("panda_link0"),
        Some("panda_link8"),
        150_000,
    );
}

/// The checks of the two tests above, on one chain sampled `samples` times.
fn assert_hull_from_candidates_is_the_hull_of_every_sample(
    path: &Path,
    base: Option<&str>,
    tip: Option<&str>,
    samples: u64,
) {
    let chain = chain_of(path, base, tip);
    let options = Options {
        samples,
        seed: 7,
        ..Options::default()
    };
    let mut all = Collect(Vec::new());
    let ws = workspace::analyse(&chain, &options, &mut all).unwrap();
    assert_eq!(all.0.len() as u64, samples);
    let direct = Hull::of(&all.0).unwrap();
    assert_eq!(
        vertex_set(&ws.hull),
        vertex_set(&direct),
        "{}",
        path.display()
    );
    assert!(relative(ws.hull.volume_m3, direct.volume_m3) < 1e-12);
    assert!(relative(ws.hull.area_m2, direct.area_m2) < 1e-12);
    // The reach numbers are over every sample too.
    let max = all.0.iter().map(|p| p.norm()).fold(0.0, f64::max);
    assert_eq!(ws.reach.max_from_base_m, max);
}

#[test]
fn tip_position_matches_forward_kinematics() {
    for f in [
        "planar_2r.urdf",
        "arm_6r.urdf",
        "arm_7r_prismatic_mimic.urdf",
        "annulus_rp.urdf",
        "cylinder_prr.urdf",
    ] {
        assert_tip_position_matches_forward_kinematics(&common::fixture(f), None, None);
    }
}

#[test]
#[ignore = "needs ../shared/robots"]
fn tip_position_matches_forward_kinematics_on_shared_robots() {
    let [tiago, ur5] = [
        common::shared_robot_file("tiago/tiago.urdf"),
        common::shared_robot_file("ur5/ur5.urdf"),
    ];
    assert_tip_position_matches_forward_kinematics(
        &tiago,
        Some("base_footprint"),
        Some("arm_tool_link"),
    );
    assert_tip_position_matches_forward_kinematics(&ur5, None, None);
}

/// The checks of the two tests above, on one chain.
fn assert_tip_position_matches_forward_kinematics(
    path: &Path,
    base: Option<&str>,
    tip: Option<&str>,
) {
    let chain = chain_of(path, base, tip);
    let bound = chain.reach_bound();
    let mut rng = urdf_tool::rng::Rng::new(11);
    for _ in 0..500 {
        let q: Vec<f64> = (0..chain.dof())
            .map(|k| rng.uniform(chain.lower[k], chain.upper[k]))
            .collect();
        let p = chain.tip_position(&q);
        let expected = chain.forward(&q).translation.vector;
        assert!(
            (p - expected).norm() < 1e-13,
            "{}: {p:?} vs {expected:?}",
            path.display()
        );
        assert!(
            p.norm() <= bound,
            "{}: the reach bound holds",
            path.display()
        );
    }
}

/// Runs the binary; returns stdout.
fn run_cli(args: &[&str]) -> Vec<u8> {
    let out = tool().args(args).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

#[test]
fn same_json_stl_and_points_at_any_thread_count() {
    assert_same_outputs_at_any_thread_count(&common::fixture("cylinder_prr.urdf"), &[]);
}

#[test]
#[ignore = "needs ../shared/robots"]
fn same_json_stl_and_points_at_any_thread_count_on_the_shared_panda() {
    assert_same_outputs_at_any_thread_count(
        &common::shared_robot_file("panda/panda.urdf"),
        &["--base", "panda_link0", "--tip", "panda_link8"],
    );
}

/// The checks of the two tests above: `workspace ROBOT CHAIN...` with 1 and
/// 2 threads.
fn assert_same_outputs_at_any_thread_count(robot: &Path, chain: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let outputs: Vec<Vec<Vec<u8>>> = ["1", "2"]
        .iter()
        .map(|threads| {
            let file = |name: &str| dir.path().join(format!("{threads}-{name}"));
            let (json, stl, ascii, points) =
                (file("s.json"), file("h.stl"), file("a.stl"), file("p.csv"));
            let mut args = vec![
                "workspace".to_string(),
                robot.display().to_string(),
                "--samples".into(),
                "120000".into(),
                "--seed".into(),
                "42".into(),
                "--threads".into(),
                threads.to_string(),
                "--format".into(),
                "json".into(),
                "--quiet".into(),
                "--json".into(),
                json.display().to_string(),
                "--stl".into(),
                stl.display().to_string(),
                "--points".into(),
                points.display().to_string(),
            ];
            args.extend(chain.iter().map(|s| s.to_string()));
            let argv: Vec<&str> = args.iter().map(String::as_str).collect();
            let stdout = run_cli(&argv);
            let mut ascii_args = argv.clone();
            let at = ascii_args.iter().position(|a| *a == "--stl").unwrap();
            let ascii_path = ascii.display().to_string();
            ascii_args[at + 1] = &ascii_path;
            ascii_args.push("--ascii");
            run_cli(&ascii_args);
            [json, stl, ascii, points]
                .iter()
                .map(|p| std::fs::read(p).unwrap())
                .chain([stdout])
                .collect()
        })
        .collect();
    for (k, name) in ["JSON", "binary STL", "ASCII STL", "points CSV", "stdout"]
        .iter()
        .enumerate()
    {
        assert!(
            outputs[0][k] == outputs[1][k],
            "{}: {name} differs between --threads 1 and 2",
            robot.display()
        );
    }
    assert_eq!(
        outputs[0][0], outputs[0][4],
        "--json and --format json agree"
    );
}

/// Triangles of an STL as (normal, vertices), f64.
fn parse_stl(bytes: &[u8]) -> Vec<([f64; 3], [[f64; 3]; 3])> {
    if bytes.starts_with(b"solid") {
        let text = std::str::from_utf8(bytes).unwrap();
        let mut out = Vec::new();
        let mut normal = [0.0; 3];
        let mut vertices = Vec::new();
        for line in text.lines() {
            let words: Vec<&str> = line.split_whitespace().collect();
            let nums = |w: &[&str]| -> [f64; 3] { [0, 1, 2].map(|i| w[i].parse().unwrap()) };
            match words.first() {
                Some(&"facet") => normal = nums(&words[2..]),
                Some(&"vertex") => vertices.push(nums(&words[1..])),
                Some(&"endfacet") => {
                    out.push((normal, [vertices[0], vertices[1], vertices[2]]));
                    vertices.clear();
                }
                _ => {}
            }
        }
        return out;
    }
    let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), 84 + 50 * count);
    (0..count)
        .map(|t| {
            let at = 84 + 50 * t;
            let f = |k: usize| {
                f32::from_le_bytes(bytes[at + 4 * k..at + 4 * k + 4].try_into().unwrap()) as f64
            };
            let v = |i: usize| [f(3 * i), f(3 * i + 1), f(3 * i + 2)];
            (v(0), [v(1), v(2), v(3)])
        })
        .collect()
}

/// Checks closedness and normals; returns the enclosed volume.
fn check_stl(bytes: &[u8], what: &str) -> f64 {
    let triangles = parse_stl(bytes);
    assert!(!triangles.is_empty(), "{what}: no triangles");
    let key = |p: &[f64; 3]| p.map(f64::to_bits);
    let mut edges: HashMap<([u64; 3], [u64; 3]), usize> = HashMap::new();
    let mut volume = 0.0;
    for (normal, v) in &triangles {
        let [a, b, c] = v.map(nalgebra::Vector3::from);
        let n = (b - a).cross(&(c - a));
        assert!(n.norm() > 0.0, "{what}: a degenerate triangle");
        let n = n.normalize();
        assert!(
            n.dot(&nalgebra::Vector3::from(*normal)) > 0.999,
            "{what}: the normal does not match the winding"
        );
        volume += a.dot(&b.cross(&c)) / 6.0;
        for k in 0..3 {
            *edges.entry((key(&v[k]), key(&v[(k + 1) % 3]))).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &edges {
        assert_eq!(
            n, 1,
            "{what}: a directed edge used twice (inconsistent winding)"
        );
        assert_eq!(
            edges.get(&(b, a)),
            Some(&1),
            "{what}: an edge without its opposite (not watertight)"
        );
    }
    volume
}

#[test]
fn stl_is_watertight_with_outward_normals_and_the_hull_volume() {
    let dir = tempfile::tempdir().unwrap();
    for (fixture, solid) in [("cylinder_prr.urdf", true), ("planar_2r.urdf", false)] {
        for ascii in [false, true] {
            let stl = dir.path().join(format!("{fixture}-{ascii}.stl"));
            let mut args = vec![
                "workspace".to_string(),
                common::fixture(fixture).display().to_string(),
                "--samples".into(),
                "50000".into(),
                "--format".into(),
                "json".into(),
                "-q".into(),
                "--stl".into(),
                stl.display().to_string(),
            ];
            if ascii {
                args.push("--ascii".into());
            }
            let argv: Vec<&str> = args.iter().map(String::as_str).collect();
            let summary: serde_json::Value = serde_json::from_slice(&run_cli(&argv)).unwrap();
            let what = format!("{fixture} (ascii: {ascii})");
            let bytes = std::fs::read(&stl).unwrap();
            let volume = check_stl(&bytes, &what);
            let reported = summary["hull"]["volume_m3"].as_f64().unwrap();
            let triangles = summary["hull"]["triangles"].as_u64().unwrap();
            assert_eq!(parse_stl(&bytes).len() as u64, triangles, "{what}");
            if solid {
                assert!(volume > 0.0, "{what}: the normals point inwards");
                // f32 coordinates in the binary file, f64 in ASCII.
                let tol = if ascii { 1e-12 } else { 1e-6 };
                assert!(
                    relative(volume, reported) < tol,
                    "{what}: {volume} vs {reported}"
                );
            } else {
                assert_eq!(reported, 0.0);
                assert!(volume.abs() < 1e-9, "{what}: a flat sheet encloses nothing");
            }
        }
    }
}

#[test]
fn points_csv_holds_every_sample() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("points.csv");
    let stdout = run_cli(&[
        "workspace",
        common::fixture("arm_6r.urdf").to_str().unwrap(),
        "--samples",
        "5000",
        "--format",
        "json",
        "-q",
        "--points",
        csv.to_str().unwrap(),
    ]);
    let summary: serde_json::Value = serde_json::from_slice(&stdout).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("sample,x_m,y_m,z_m"));
    let mut max: f64 = 0.0;
    let mut n = 0;
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[0], i.to_string());
        let p: Vec<f64> = cells[1..].iter().map(|c| c.parse().unwrap()).collect();
        max = max.max((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt());
        n += 1;
    }
    assert_eq!(n, 5000);
    let reported = summary["reach"]["max_reach_m"].as_f64().unwrap();
    assert!((max - reported).abs() < 1e-15, "{max} vs {reported}");
    // Nothing but the target is left in the folder (no temporary files).
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

/// Every leaf of the JSON, as dotted paths (array elements as `[]`).
fn leaf_paths(v: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Object(map) => {
            for (k, child) in map {
                let path = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaf_paths(child, &path, out);
            }
        }
        serde_json::Value::Array(items) if items.iter().any(|i| i.is_object()) => {
            for item in items {
                leaf_paths(item, &format!("{prefix}[]"), out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
}

#[test]
fn json_summary_fields_are_documented_and_identify_the_run() {
    let robot = common::fixture("arm_6r.urdf");
    let stdout = run_cli(&[
        "workspace",
        robot.to_str().unwrap(),
        "--samples",
        "3000",
        "--seed",
        "9",
        "--format",
        "json",
        "-q",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&stdout).unwrap();
    assert_eq!(v["tool_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(v["samples"], 3000);
    assert_eq!(v["seed"], 9);
    let sha = urdf_tool::located::sha256_hex(&std::fs::read(&robot).unwrap());
    assert_eq!(v["urdf_sha256"], sha.as_str());
    assert_eq!(sha.len(), 64);
    assert_eq!(v["chain"].as_array().unwrap().len(), 6);
    let docs =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/workspace.md"))
            .unwrap();
    let mut paths = Vec::new();
    leaf_paths(&v, "", &mut paths);
    paths.sort();
    paths.dedup();
    for p in &paths {
        assert!(
            docs.contains(&format!("`{p}`")),
            "docs/workspace.md does not document `{p}`"
        );
    }
    // Dimensioned numbers say their unit.
    for p in paths
        .iter()
        .filter(|p| p.contains("volume") || p.contains("reach") || p.contains("area"))
    {
        assert!(
            p.ends_with("_m3")
                || p.ends_with("_m2")
                || p.ends_with("_m")
                || p.ends_with("direction"),
            "{p} has no unit in its name"
        );
    }
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let slider = dir.path().join("slider.urdf");
    std::fs::write(
        &slider,
        r#"<robot name="slider"><link name="a"/><link name="b"/>
<joint name="j" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
<limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>"#,
    )
    .unwrap();
    let arm = common::fixture("arm_6r.urdf");
    let stl = dir.path().join("out.stl");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec![arm.to_str().unwrap(), "--voxel", "0"], "voxel edge"),
        (vec![arm.to_str().unwrap(), "--voxel", "-1"], "voxel edge"),
        (vec![arm.to_str().unwrap(), "--voxel", "1e-5"], "--voxel"),
        (vec![arm.to_str().unwrap(), "--samples", "0"], "at least 1"),
        (
            vec![arm.to_str().unwrap(), "--singular-threshold", "2"],
            "[0, 1]",
        ),
        (
            vec![arm.to_str().unwrap(), "--dexterity-samples", "0"],
            "at least 1",
        ),
        (vec![arm.to_str().unwrap(), "--threads", "0"], "threads"),
        (
            vec![arm.to_str().unwrap(), "--tip", "no_such_link"],
            "no_such_link",
        ),
        (
            vec![arm.to_str().unwrap(), "--tip", "base_link"],
            "no moving joint",
        ),
        (
            vec![slider.to_str().unwrap(), "--stl", stl.to_str().unwrap()],
            "segment",
        ),
        (
            vec![arm.to_str().unwrap(), "--json", "/no/such/folder/s.json"],
            "/no/such/folder/s.json",
        ),
    ];
    for (args, expected) in cases {
        let mut command = tool();
        command.arg("workspace").args(&args);
        if !args.contains(&"--samples") {
            command.args(["--samples", "1000"]);
        }
        let out = command.output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(expected),
            "{args:?}: expected {expected:?} in\n{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    assert!(!stl.exists(), "no STL for a workspace without a surface");
    // A target that cannot be replaced (a folder): exit 2, no temporary file left.
    let folder = dir.path().join("taken.stl");
    std::fs::create_dir(&folder).unwrap();
    let out = tool()
        .arg("workspace")
        .arg(&arm)
        .args(["--samples", "1000", "-q", "--stl"])
        .arg(&folder)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let mut left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["slider.urdf", "taken.stl"]);
    // The slider's workspace is a segment: reported, not an error.
    let out = run_cli(&[
        "workspace",
        slider.to_str().unwrap(),
        "--samples",
        "1000",
        "-q",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["hull"]["dimension"], 1);
}

#[test]
fn quiet_means_nothing_on_stderr() {
    let out = tool()
        .args(["workspace", "--samples", "2000", "--quiet"])
        .arg(common::fixture("arm_6r.urdf"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Without --quiet and off a terminal: the chain and the time split, no bar.
    let out = tool()
        .args(["workspace", "--samples", "2000"])
        .arg(common::fixture("arm_6r.urdf"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.starts_with("chain: "), "{stderr}");
    assert!(
        stderr.contains("time: ") && !stderr.contains('\r'),
        "{stderr}"
    );
}

#[test]
#[ignore = "needs ../shared/robots"]
fn shared_robots_match_their_hull_reference_and_converge() {
    for (robot, (urdf, reference)) in common::ROBOTS
        .iter()
        .zip(common::shared_robot_references(common::ROBOTS))
    {
        let (_, model) = common::load(&urdf);
        let chain = Chain::select(
            &model,
            reference["base"].as_str(),
            reference["tip"].as_str(),
        )
        .unwrap();
        let names: Vec<&str> = reference["chain"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_str().unwrap())
            .collect();
        assert_eq!(
            chain.coordinate_names(&model),
            names,
            "{robot}: the reference's chain"
        );
        let options = Options {
            samples: reference["samples"].as_u64().unwrap(),
            seed: reference["seed"].as_u64().unwrap(),
            ..Options::default()
        };
        let ws = workspace::analyse(&chain, &options, &mut Silent).unwrap();
        let expected = reference["hull_volume_m3"].as_f64().unwrap();
        let v: Vec<f64> = ws.convergence.iter().map(|c| c.hull_volume_m3).collect();
        eprintln!(
            "{robot}: hull {:.6} m³ (reference {expected:.6}, {:+.3} %), convergence 10/25/50/100 %: {v:.6?}",
            ws.hull.volume_m3,
            100.0 * (ws.hull.volume_m3 - expected) / expected
        );
        // Both are inscribed hulls of 1e6 samples (different random
        // numbers): they agree far better than either approaches the true
        // workspace.
        assert!(relative(ws.hull.volume_m3, expected) < 5e-3, "{robot}");
        let area = reference["hull_area_m2"].as_f64().unwrap();
        assert!(relative(ws.hull.area_m2, area) < 5e-3, "{robot}");
        let reach = reference["max_reach_m"].as_f64().unwrap();
        assert!(relative(ws.reach.max_from_base_m, reach) < 5e-3, "{robot}");
        for k in 0..3 {
            let lo = reference["bbox_min"][k].as_f64().unwrap();
            let hi = reference["bbox_max"][k].as_f64().unwrap();
            assert!(
                (ws.reach.bbox_min_m[k] - lo).abs() < 0.01,
                "{robot}: bbox min {k}"
            );
            assert!(
                (ws.reach.bbox_max_m[k] - hi).abs() < 0.01,
                "{robot}: bbox max {k}"
            );
        }
        assert!(v.windows(2).all(|w| w[0] <= w[1]), "{robot}: {v:?}");
        assert!(
            (v[3] - v[0]) / v[3] < 0.05,
            "{robot}: 10 % -> 100 % within 5 %: {v:?}"
        );
        assert!(
            (v[3] - v[2]) / v[3] < 0.015,
            "{robot}: 50 % -> 100 % within 1.5 %: {v:?}"
        );
    }
}

#[test]
fn json_to_stdout_is_all_that_goes_there() {
    let out = tool()
        .arg("workspace")
        .arg(common::fixture("arm_6r.urdf"))
        .args(["--samples", "2000", "--json", "-"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("only JSON on stdout");
    assert!(json["hull"]["volume_m3"].as_f64().unwrap() > 0.0);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("hull:"),
        "the summary moves to stderr"
    );
    let out = tool()
        .arg("workspace")
        .arg(common::fixture("arm_6r.urdf"))
        .args(["--json", "-", "--stl", "-"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("only one output can go to stdout"));
}
