//! `report`: the PDF reads back with its pages, section titles and key
//! numbers; two runs give identical bytes; AP/RP against a hand-computed
//! example; the ISO cube's poses are reachable and inside the workspace of
//! every shared robot; the trajectory section from a constructed plan.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use nalgebra::{UnitQuaternion, Vector3};
use urdf_tool::kinematics::Chain;
use urdf_tool::plan::{
    Binding, Closest, JointMargin, RiskSpan, Sample, StepTimes, Summary, Trajectory,
};
use urdf_tool::report::iso::{self, CubeOptions};
use urdf_tool::report::measure;
use urdf_tool::report::model::IsoPose;
use urdf_tool::workspace::{self, Hull, Options, Point, Silent};

use crate::common;

fn tool() -> Command {
    let mut c = Command::cargo_bin("urdf-tool").unwrap();
    c.env("SOURCE_DATE_EPOCH", "1798675200");
    c
}

/// Text of every page, one string per page, whitespace collapsed.
fn page_texts(pdf: &[u8]) -> Vec<String> {
    let doc = lopdf::Document::load_mem(pdf).expect("the PDF parses");
    let pages: Vec<u32> = doc.get_pages().keys().copied().collect();
    pages
        .iter()
        .map(|&p| {
            let t = doc.extract_text(&[p]).expect("text of a page");
            t.split_whitespace().collect::<Vec<_>>().join(" ")
        })
        .collect()
}

const JOINTS: [&str; 6] = ["joint1", "joint2", "joint3", "joint4", "joint5", "joint6"];

/// A plan of arm_6r moving its joints along sines, as `plan` would write it.
fn constructed_plan(chain: &Chain) -> (Summary, Trajectory) {
    let dt = 0.01;
    let samples: Vec<Sample> = (0..=200)
        .map(|i| {
            let t = i as f64 * dt;
            let w = std::f64::consts::PI;
            let q: Vec<f64> = (0..6).map(|k| 0.3 * (w * t + k as f64).sin()).collect();
            let qd: Vec<f64> = (0..6).map(|k| 0.3 * w * (w * t + k as f64).cos()).collect();
            let qdd: Vec<f64> = (0..6)
                .map(|k| -0.3 * w * w * (w * t + k as f64).sin())
                .collect();
            let tau: Vec<f64> = (0..6).map(|k| 10.0 * (w * t + k as f64).cos()).collect();
            let p = chain.tip_position(&q);
            Sample {
                t_s: t,
                q,
                qd,
                qdd,
                qddd: Vec::new(),
                tau,
                tip_xyz_m: [p.x, p.y, p.z],
                tip_quat_xyzw: [0.0, 0.0, 0.0, 1.0],
                min_distance_m: Some(0.05),
            }
        })
        .collect();
    let margins = JOINTS
        .iter()
        .map(|j| JointMargin {
            joint: j.to_string(),
            velocity_limit: 2.0,
            acceleration_limit: 5.0,
            effort_limit: Some(40.0),
            max_abs_velocity: 0.942,
            max_abs_acceleration: 2.961,
            max_abs_torque: 10.0,
            velocity_ratio: 0.471,
            acceleration_ratio: 0.5922,
            torque_ratio: Some(0.25),
            binding: Binding::Acceleration,
            jerk_limit: None,
            max_abs_jerk: None,
            jerk_ratio: None,
        })
        .collect();
    let summary = Summary {
        tool_version: "0.1.0".into(),
        robot: "arm_6r".into(),
        urdf_sha256: String::new(),
        waypoints_sha256: String::new(),
        scene_sha256: None,
        limits_sha256: None,
        base_link: "base_link".into(),
        tip_link: "tool0".into(),
        joints: JOINTS.iter().map(|s| s.to_string()).collect(),
        waypoints: 100,
        duration_s: 2.0,
        compute_time_ms: 12.0,
        step_times: StepTimes::default(),
        dt_s: dt,
        grid_points: 500,
        feasibility: "exact".into(),
        velocity_scale: 1.0,
        effort_scale: Some(1.0),
        jerk_scale: None,
        joint_margins: margins,
        constraint_satisfaction_rate: Some(0.995),
        workspace_region: Some("hull of 200000 samples, seed 0".into()),
        safety_margin_m: 0.01,
        min_distance: Some(Closest {
            distance_m: 0.0123,
            t_s: 1.25,
            a: "link4".into(),
            b: "table".into(),
        }),
        repaired: false,
        cri_distance_m: 0.05,
        cri_s_per_mm: 0.0042,
        high_risk_spans: vec![RiskSpan {
            start_s: 1.2,
            end_s: 1.35,
            min_distance_m: 0.0041,
            a: "link4".into(),
            b: "table".into(),
            q: vec![0.0; 6],
        }],
        takt_target_s: Some(2.5),
        takt_margin: Some(0.2),
        violations: Vec::new(),
    };
    let trajectory = Trajectory {
        joints: JOINTS.iter().map(|s| s.to_string()).collect(),
        dt_s: dt,
        samples,
    };
    (summary, trajectory)
}

struct Run {
    pdf: Vec<u8>,
    json: serde_json::Value,
}

fn report(dir: &Path, extra: &[&str]) -> Run {
    let pdf = dir.join("report.pdf");
    let json = dir.join("report.json");
    let mut c = tool();
    c.arg("report")
        .arg(common::fixture("arm_6r.urdf"))
        .arg("-o")
        .arg(&pdf)
        .arg("--json")
        .arg(&json)
        .args(["--samples", "20000", "--quiet"])
        .args(extra);
    let out = c.output().unwrap();
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Run {
        pdf: std::fs::read(&pdf).unwrap(),
        json: serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap(),
    }
}

fn write_plan(dir: &Path) -> (PathBuf, PathBuf) {
    let (_, model) = common::load(&common::fixture("arm_6r.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    let (summary, trajectory) = constructed_plan(&chain);
    let s = dir.join("plan.json");
    let t = dir.join("trajectory.json");
    std::fs::write(&s, serde_json::to_string(&summary).unwrap()).unwrap();
    std::fs::write(&t, serde_json::to_string(&trajectory).unwrap()).unwrap();
    (s, t)
}

/// Measurements of P1..P5 offset from the commanded poses (3 cycles each).
fn write_measurements(dir: &Path, poses: &serde_json::Value) -> PathBuf {
    let mut csv = String::from("pose,cycle,x_m,y_m,z_m\n");
    for p in poses.as_array().unwrap() {
        let name = p["name"].as_str().unwrap();
        let c = common::f64s(&p["position_m"]);
        for (cycle, d) in [[0.0, 0.0, 0.0], [0.0, 0.0, 3e-3], [0.0, 4e-3, 0.0]]
            .iter()
            .enumerate()
        {
            csv.push_str(&format!(
                "{name},{cycle},{},{},{}\n",
                c[0] + d[0],
                c[1] + d[1],
                c[2] + d[2]
            ));
        }
    }
    let path = dir.join("measured.csv");
    std::fs::write(&path, csv).unwrap();
    path
}

#[test]
fn pdf_has_every_section_and_the_json_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let first = report(dir.path(), &[]);
    let poses = &first.json["iso_cube"]["poses"];
    assert_eq!(poses.as_array().unwrap().len(), 5, "arm_6r has an ISO cube");
    let measured = write_measurements(dir.path(), poses);
    let (plan, trajectory) = write_plan(dir.path());
    let run = report(
        dir.path(),
        &[
            "--measurements",
            measured.to_str().unwrap(),
            "--plan-json",
            plan.to_str().unwrap(),
            "--trajectory",
            trajectory.to_str().unwrap(),
        ],
    );
    let pages = page_texts(&run.pdf);
    // Title and summary, audit, workspace, ISO cube, trajectory (figures,
    // then path, margins and spans), measured, reproducibility.
    assert_eq!(pages.len(), 8, "{pages:#?}");
    for (page, title) in [
        (0, "Robot acceptance report"),
        (0, "Summary"),
        (1, "Model audit"),
        (2, "Workspace"),
        (3, "ISO 9283 test cube"),
        (4, "Trajectory"),
        (6, "Measured performance"),
        (7, "Reproducibility"),
    ] {
        assert!(
            pages[page].contains(title),
            "page {}: {title}: {}",
            page + 1,
            pages[page]
        );
    }
    let all = pages.join(" ");
    for (i, p) in pages.iter().enumerate() {
        assert!(
            p.contains(&format!("page {} of {}", i + 1, pages.len())),
            "page {}",
            i + 1
        );
    }
    let j = &run.json;
    assert_eq!(j["title"]["robot"], "arm_6r");
    let sha = j["title"]["urdf_sha256"].as_str().unwrap();
    assert!(all.contains(sha), "URDF SHA-256 in the title block");
    assert!(all.contains("2026-12-31"), "date from SOURCE_DATE_EPOCH");
    let w = &j["workspace"];
    for (key, digits) in [
        ("hull_volume_m3", 4),
        ("occupied_volume_m3", 4),
        ("max_reach_m", 4),
    ] {
        let v = format!("{:.digits$}", w[key].as_f64().unwrap());
        assert!(all.contains(&v), "workspace {key} = {v}");
    }
    let edge = format!("{:.4} m", j["iso_cube"]["edge_m"].as_f64().unwrap());
    assert!(all.contains(&edge), "cube edge {edge}");
    for c in j["summary"].as_array().unwrap() {
        assert!(
            all.contains(c["name"].as_str().unwrap()),
            "criterion {}",
            c["name"]
        );
    }
    // The constructed plan's numbers, and the AP of the offsets (5/3 mm).
    for s in ["0.9950", "0.0123", "0.0042", "0.2000", "1.6667"] {
        assert!(all.contains(s), "{s} in the PDF");
    }
    let ap = j["measured"]["poses"][0]["ap_m"].as_f64().unwrap();
    assert!((ap - 5e-3 / 3.0).abs() < 1e-9, "{ap}");
    assert_eq!(
        j["summary"][2]["status"], "warn",
        "CSR 0.995 is between warn and pass"
    );
    assert!(j["step_times_ms"]["workspace_ms"].as_f64().unwrap() > 0.0);
}

#[test]
fn two_runs_give_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (plan, trajectory) = write_plan(dir.path());
    let args = [
        "--plan-json",
        plan.to_str().unwrap(),
        "--trajectory",
        trajectory.to_str().unwrap(),
    ];
    let a = report(dir.path(), &args);
    let b = report(dir.path(), &args);
    assert!(a.pdf == b.pdf, "the PDF differs between two runs");
    assert!(a.pdf.starts_with(b"%PDF-"));
}

#[test]
fn waypoints_are_planned_in_process() {
    let dir = tempfile::tempdir().unwrap();
    let waypoints = common::fixture("plan/arm_6r_ptp.json");
    let run = report(dir.path(), &["--waypoints", waypoints.to_str().unwrap()]);
    let t = &run.json["trajectory"];
    assert!(t["trajectory_samples"].as_u64().unwrap() > 10, "{t}");
    assert!(t["duration_s"].as_f64().unwrap() > 0.0);
    assert_eq!(run.json["summary"][4]["name"], "Velocity margin");
    assert!(run.json["summary"][4]["value"].as_f64().is_some());
    let pages = page_texts(&run.pdf);
    assert!(
        pages
            .iter()
            .any(|p| p.contains("joint margins") || p.contains("Joint margins"))
    );
}

#[test]
fn ap_and_rp_match_a_hand_computed_example() {
    // Commanded P1 at (0.5, 0, 0.3) m; three measurements offset by
    // (0, 0, 0), (0, 0, 3) and (0, 4, 0) mm.
    let c = Vector3::new(0.5, 0.0, 0.3);
    let pose = IsoPose {
        name: "P1".into(),
        position_m: [c.x, c.y, c.z],
        q: Vec::new(),
        ik_position_error_m: 0.0,
        ik_rotation_error_rad: 0.0,
        min_singular_value: 1.0,
        joint_limit_margin: None,
        joint_limit_joint: None,
        gravity_torque_ratio: None,
        gravity_torque_joint: None,
    };
    let csv = "pose,cycle,x_m,y_m,z_m\nP1,1,0.5,0,0.3\nP1,2,0.5,0,0.303\n1,3,0.5,0.004,0.3\n";
    let ms = measure::parse(csv, "m.csv").unwrap();
    let r = measure::accuracy(&ms, &[pose], &UnitQuaternion::identity());
    let r = &r[0];
    // Barycentre offset (0, 4/3, 1) mm: AP = sqrt(16/9 + 1) = 5/3 mm.
    assert!((r.ap_m - 5.0 / 3.0 * 1e-3).abs() < 1e-12, "{}", r.ap_m);
    assert!((r.ap_xyz_m[1] - 4.0 / 3.0 * 1e-3).abs() < 1e-12);
    // l_j = 5/3, sqrt(52)/3, sqrt(73)/3 mm; lm = (5 + sqrt 52 + sqrt 73) / 9.
    let l = [5.0 / 3.0, 52f64.sqrt() / 3.0, 73f64.sqrt() / 3.0];
    let lm = (5.0 + 52f64.sqrt() + 73f64.sqrt()) / 9.0;
    let s = (l.iter().map(|x| (x - lm).powi(2)).sum::<f64>() / 2.0).sqrt();
    assert!((r.l_mean_m * 1e3 - lm).abs() < 1e-9);
    assert!((r.s_l_m * 1e3 - s).abs() < 1e-9);
    // RP = lm + 3 S = 2.306122 + 3 * 0.596682 = 4.096168 mm.
    assert!((r.rp_m * 1e3 - 4.096168).abs() < 1e-5, "{}", r.rp_m * 1e3);
    assert!(r.ap_abc_rad.is_none());
}

#[test]
fn bad_measurements_and_plan_files_are_located_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let bad_csv = dir.path().join("bad.csv");
    std::fs::write(&bad_csv, "pose,cycle,x_m,y_m,z_m\nP1,1,0.5,zero,0.3\n").unwrap();
    let bad_json = dir.path().join("bad.json");
    std::fs::write(&bad_json, "{\n  \"joints\": 3\n}\n").unwrap();
    let bad_template = dir.path().join("bad.toml");
    std::fs::write(&bad_template, "[cube]\nlattice_cells = 1\n").unwrap();
    let arm = common::fixture("arm_6r.urdf");
    let out = dir.path().join("r.pdf");
    for (args, expected) in [
        (
            vec!["--measurements", bad_csv.to_str().unwrap()],
            "bad.csv:2:10: `zero` is not a finite y in m",
        ),
        (
            vec!["--trajectory", bad_json.to_str().unwrap()],
            "bad.json:2:13",
        ),
        (
            vec!["--template", bad_template.to_str().unwrap()],
            "lattice_cells must be between 2 and 64",
        ),
        (
            vec!["--waypoints", "no_such_waypoints.json"],
            "cannot read no_such_waypoints.json",
        ),
    ] {
        let o = tool()
            .arg("report")
            .arg(&arm)
            .arg("-o")
            .arg(&out)
            .args(&args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(!out.exists(), "nothing written on bad input");
    }
}

/// Inside the hull: on the inner side of every triangle's plane (parry's
/// triangles wind counter-clockwise seen from outside).
fn inside(hull: &Hull, p: &Point) -> bool {
    hull.triangles.iter().all(|t| {
        let [a, b, c] = t.map(|i| hull.vertices[i as usize]);
        let n = (b - a).cross(&(c - a));
        n.dot(&(p - a)) <= 1e-9 * n.norm()
    })
}

#[test]
fn iso_poses_are_reachable_and_inside_the_workspace_of_every_shared_robot() {
    let Some(dir) = common::shared_robots() else {
        return;
    };
    for robot in common::ROBOTS {
        let folder = dir.join(robot);
        let reference: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(folder.join("workspace_ref.json")).unwrap(),
        )
        .unwrap();
        let (_, model) = common::load(&folder.join(format!("{robot}.urdf")));
        let chain = Chain::select(
            &model,
            reference["base"].as_str(),
            reference["tip"].as_str(),
        )
        .unwrap();
        let options = Options {
            samples: 50_000,
            ..Options::default()
        };
        let ws = workspace::analyse(&chain, &options, &mut Silent).unwrap();
        let cube = iso::cube(
            &model,
            &chain,
            &ws,
            &CubeOptions {
                orientation_rpy_rad: [std::f64::consts::PI, 0.0, 0.0],
                lattice_cells: 14,
                payload_kg: 1.0,
                payload_com_m: [0.0; 3],
                seed: 0,
            },
        );
        let edge = cube
            .edge_m
            .unwrap_or_else(|| panic!("{robot}: no ISO cube"));
        eprintln!(
            "{robot}: cube edge {edge:.3} m at {:?}, {} of {} lattice points reached",
            cube.centre_m, cube.lattice_reached, cube.lattice_tested
        );
        assert!(edge > 0.05, "{robot}: edge {edge} m");
        assert_eq!(cube.poses.len(), 5);
        let down = nalgebra::Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
        for p in &cube.poses {
            let target = Vector3::from(p.position_m);
            assert!(
                inside(&ws.hull, &target),
                "{robot} {}: outside the hull",
                p.name
            );
            let reached = chain.forward(&p.q);
            assert!(
                (reached.translation.vector - target).norm() < 1e-5,
                "{robot} {}: FK of the IK solution is {:?}",
                p.name,
                reached.translation.vector
            );
            let angle =
                urdf_tool::kinematics::rotation_angle((reached.rotation.inverse() * down).matrix());
            assert!(
                angle < 1e-5,
                "{robot} {}: orientation off by {angle} rad",
                p.name
            );
            for (k, v) in p.q.iter().enumerate() {
                assert!(
                    !chain.bounded[k]
                        || (chain.lower[k] - 1e-12..=chain.upper[k] + 1e-12).contains(v),
                    "{robot} {}: joint {k} outside its limits",
                    p.name
                );
            }
            assert!(p.min_singular_value > 0.0, "{robot} {}", p.name);
        }
    }
}
