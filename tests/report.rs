//! `report`: the PDF reads back with its pages, section titles and key
//! numbers; two runs give identical bytes; AP/RP against a hand-computed
//! example and judged with 30 and with 3 cycles; INCOMPLETE without a
//! plan; the ISO cube does not move with the seed, stays above the
//! mounting plane and holds one IK branch over P1..P5 on every shared
//! robot; the template's payload reaches the plan's torques; fonts are
//! subset; the trajectory section from a constructed plan.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use nalgebra::{UnitQuaternion, Vector3};
use urdf_tool::collision::{CollisionModel, CollisionOptions, acm};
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
            point_a_m: Some([0.3, 0.1, 0.4]),
            point_b_m: Some([0.3, 0.1, 0.3877]),
        }),
        obstacle_clearance: Some(Closest {
            distance_m: 0.0123,
            t_s: 1.25,
            a: "link4".into(),
            b: "table".into(),
            point_a_m: Some([0.3, 0.1, 0.4]),
            point_b_m: Some([0.3, 0.1, 0.3877]),
        }),
        self_clearance: vec![urdf_tool::plan::PairClearance {
            a: "link2".into(),
            b: "link5".into(),
            min_distance_m: 0.031,
            structural_gap_m: Some(0.4),
            by_construction: false,
        }],
        excluded_pairs: vec![urdf_tool::plan::ExcludedPair {
            a: "link1".into(),
            b: "link2".into(),
            reason: "adjacent links (one joint apart)".into(),
        }],
        lin_segments: Vec::new(),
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
    code: Option<i32>,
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
        code: out.status.code(),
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

/// Measurements of P1..P5 offset from the commanded poses by (0, 0, 0),
/// (0, 0, 3) and (0, 4, 0) mm in turn, 3 cycles each, in the order of the
/// rows of ISO 9283 (P1, P5, P4, P3, P2).
fn write_measurements(dir: &Path, poses: &serde_json::Value) -> PathBuf {
    let offsets = [[0.0, 0.0, 0.0], [0.0, 0.0, 3e-3], [0.0, 4e-3, 0.0]];
    write_cycles(dir, "measured.csv", poses, 3, &[0, 4, 3, 2, 1], |c| {
        offsets[c % 3]
    })
}

/// `cycles` cycles of the poses in `order` (0-based), each measured at the
/// commanded position plus `offset(cycle)`.
fn write_cycles(
    dir: &Path,
    name: &str,
    poses: &serde_json::Value,
    cycles: usize,
    order: &[usize],
    offset: impl Fn(usize) -> [f64; 3],
) -> PathBuf {
    let poses = poses.as_array().unwrap();
    let mut csv = String::from("pose,cycle,x_m,y_m,z_m\n");
    for cycle in 0..cycles {
        for &k in order {
            let c = common::f64s(&poses[k]["position_m"]);
            let d = offset(cycle);
            csv.push_str(&format!(
                "P{},{},{},{},{}\n",
                k + 1,
                cycle + 1,
                c[0] + d[0],
                c[1] + d[1],
                c[2] + d[2]
            ));
        }
    }
    let path = dir.join(name);
    std::fs::write(&path, csv).unwrap();
    path
}

fn csv_source(text: &str) -> urdf_tool::source::Source {
    urdf_tool::source::Source::new(Path::new("m.csv"), text.to_string())
}

/// The summary row of criterion `key`.
fn criterion<'a>(json: &'a serde_json::Value, key: &str) -> &'a serde_json::Value {
    json["summary"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["key"] == key)
        .unwrap_or_else(|| panic!("no criterion {key}"))
}

#[test]
fn pdf_has_every_section_and_the_json_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let first = report(dir.path(), &[]);
    let poses = &first.json["iso_cube"]["poses"];
    assert_eq!(poses.as_array().unwrap().len(), 5, "arm_6r has an ISO cube");
    let measured = write_measurements(dir.path(), poses);
    let (plan, trajectory) = write_plan(dir.path());
    // A template with a work region, so constraint satisfaction runs.
    let template = dir.path().join("t.toml");
    std::fs::write(
        &template,
        "[document]\nid = \"DOC-1\"\nrevision = \"C\"\n[robot]\nserial_number = \"SN-77\"\n\
         [test]\ndate = \"2026-12-16\"\nplace = \"Hall 4, Leeds\"\n\
         [acceptance]\ncontract = \"Order 4711, specification TS-9 clause 5\"\n\
         [region]\nmin_m = [-2.0, -2.0, -2.0]\nmax_m = [2.0, 2.0, 2.0]\n",
    )
    .unwrap();
    let run = report(
        dir.path(),
        &[
            "--measurements",
            measured.to_str().unwrap(),
            "--plan-json",
            plan.to_str().unwrap(),
            "--trajectory",
            trajectory.to_str().unwrap(),
            "--template",
            template.to_str().unwrap(),
        ],
    );
    let pages = page_texts(&run.pdf);
    // Each section starts a page, in this order; the title page carries
    // the summary, and the approval block follows it (on the next page
    // when the summary fills the first).
    let titles = [
        "Robot acceptance report",
        "Test setup and conditions",
        "Model audit",
        "Workspace",
        "ISO 9283 test cube",
        "Trajectory",
        "Measured performance",
        "Reproducibility",
    ];
    let mut from = 0;
    for title in titles {
        from += pages[from..]
            .iter()
            .position(|p| p.contains(title))
            .unwrap_or_else(|| panic!("no page from {} on with {title}: {pages:#?}", from + 1));
        from += 1;
    }
    for s in [
        "Summary",
        "2026-12-16 at Hall 4, Leeds",
        "Order 4711, specification TS-9 clause 5",
    ] {
        assert!(pages[0].contains(s), "{s} on the title page: {}", pages[0]);
    }
    // The signatures and the decision together, before the setup.
    let approval = pages
        .iter()
        .position(|p| p.contains("Approval"))
        .expect("an approval block");
    assert!(approval <= 1 && !pages[approval].contains("Test setup"));
    for s in [
        "Prepared by",
        "Approved by",
        "Acceptance decision",
        "Accepted with reservations",
        "Rejected",
        "For the customer",
    ] {
        let p = &pages[approval];
        assert!(p.contains(s), "{s} with the approval: {p}");
    }
    // The model checks apart from, and after, the robot's criteria.
    let robot = pages[0].find("Acceptance criteria of the robot").unwrap();
    let checks = pages[0].find("Model checks of the description").unwrap();
    let audit_row = pages[0].find("Model audit errors").unwrap();
    assert!(robot < checks && checks < audit_row, "{}", pages[0]);
    assert!(!pages[0].contains("DRAFT"), "a dated report is no draft");
    let all = pages.join(" ");
    for (i, p) in pages.iter().enumerate() {
        assert!(
            p.contains(&format!("page {} of {}", i + 1, pages.len())),
            "page {}",
            i + 1
        );
        // The header: document id, revision and serial number.
        assert!(
            p.contains("DOC-1 rev. C") && p.contains("s/n SN-77"),
            "page {}",
            i + 1
        );
    }
    let j = &run.json;
    assert_eq!(j["title"]["robot"], "arm_6r");
    let sha = j["title"]["urdf_sha256"].as_str().unwrap();
    assert!(all.contains(sha), "URDF SHA-256 in the title block");
    assert!(all.contains("2026-12-31"), "date from SOURCE_DATE_EPOCH");
    // Nothing a customer cannot follow: no repository paths, variables or
    // options outside the command line as given.
    let command_at = all.find("Run in ").expect("the command line");
    let command_end = command_at + all[command_at..].find("Thresholds").unwrap();
    let prose = format!("{}{}", &all[..command_at], &all[command_end..]);
    assert!(all[command_at..command_end].contains("--json"));
    for s in ["docs/", "SOURCE_DATE_EPOCH", "--json", "--seed", "--"] {
        assert!(!prose.contains(s), "{s} in the PDF");
    }
    // The relative command line with the directory it ran in.
    let cwd = std::env::current_dir().unwrap().display().to_string();
    assert!(all.contains(&format!("Run in {cwd}")), "working directory");
    let w = &j["workspace"];
    for (key, digits) in [
        ("hull_volume_m3", 4),
        ("occupied_volume_m3", 4),
        ("max_reach_m", 4),
    ] {
        let v = format!("{:.digits$}", w[key].as_f64().unwrap());
        assert!(all.contains(&v), "workspace {key} = {v}");
    }
    assert!(
        all.contains("sampling result"),
        "voxels labelled as a sampling result"
    );
    let edge = format!("{:.3} mm", 1e3 * j["iso_cube"]["edge_m"].as_f64().unwrap());
    assert!(all.contains(&edge), "cube edge {edge}");
    for c in j["summary"].as_array().unwrap() {
        assert!(
            all.contains(c["name"].as_str().unwrap()),
            "criterion {}",
            c["name"]
        );
    }
    // The constructed plan's numbers, and the AP of the offsets (5/3 mm).
    for s in ["0.0123", "0.0042", "0.2000", "1.667"] {
        assert!(all.contains(s), "{s} in the PDF");
    }
    let ap = j["measured"]["poses"][0]["ap_m"].as_f64().unwrap();
    assert!((ap - 5e-3 / 3.0).abs() < 1e-9, "{ap}");
    // The TCP stays in the template's region; every violation, the
    // excluded pair and the span's joint values are on the pages.
    assert_eq!(criterion(j, "constraint_satisfaction")["value"], 1.0);
    assert_eq!(criterion(j, "constraint_satisfaction")["status"], "pass");
    assert!(all.contains("adjacent links (one joint apart)"));
    assert!(all.contains("Joints at the closest instant"));
    // Torque against the URDF effort (arm_6r's efforts), not the plan's 40.
    let torque = criterion(j, "torque");
    let efforts: Vec<f64> = j["trajectory"]["joint_torques"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["effort"].as_f64().unwrap())
        .collect();
    let expected = efforts.iter().map(|e| 10.0 / e).fold(0.0, f64::max);
    assert!(
        (torque["value"].as_f64().unwrap() - expected).abs() < 1e-12,
        "{torque}"
    );
    assert!(j["step_times_ms"]["workspace_ms"].as_f64().unwrap() > 0.0);
}

/// The PDF's document information dictionary.
fn info(pdf: &[u8]) -> lopdf::Dictionary {
    let doc = lopdf::Document::load_mem(pdf).unwrap();
    let id = doc.trailer.get(b"Info").unwrap().as_reference().unwrap();
    doc.get_dictionary(id).unwrap().clone()
}

#[test]
fn an_undated_report_is_a_draft_and_no_pdf_claims_a_standard() {
    let dir = tempfile::tempdir().unwrap();
    let pdf = dir.path().join("r.pdf");
    let run = |date: Option<&str>, template: Option<&Path>| {
        let mut c = Command::cargo_bin("urdf-tool").unwrap();
        c.env_remove("SOURCE_DATE_EPOCH");
        if let Some(d) = date {
            c.env("SOURCE_DATE_EPOCH", d);
        }
        c.arg("report")
            .arg(common::fixture("arm_6r.urdf"))
            .arg("-o")
            .arg(&pdf)
            .args(["--samples", "5000", "--quiet"]);
        if let Some(t) = template {
            c.arg("--template").arg(t);
        }
        let out = c.output().unwrap();
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read(&pdf).unwrap()
    };
    let undated = run(None, None);
    let pages = page_texts(&undated);
    assert!(pages[0].contains("not for signature"), "{}", pages[0]);
    for (k, p) in pages.iter().enumerate() {
        assert!(p.contains("DRAFT"), "page {}: {p}", k + 1);
    }
    let d = info(&undated);
    assert!(
        d.get(b"CreationDate").is_err() && d.get(b"ModDate").is_err(),
        "{d:?}"
    );
    for (pdf, expected) in [
        (undated.clone(), None),
        (run(Some("1798675200"), None), Some("D:20261231000000Z")),
    ] {
        let d = info(&pdf);
        // No standard claimed: readers took an empty GTS_PDFXVersion for
        // PDF/X; nor an output intent or XMP packet that would make one.
        for key in [
            &b"GTS_PDFXVersion"[..],
            b"Trapped",
            b"Identifier",
            b"Keywords",
        ] {
            assert!(
                d.get(key).is_err(),
                "{}: {d:?}",
                String::from_utf8_lossy(key)
            );
        }
        let doc = lopdf::Document::load_mem(&pdf).unwrap();
        let catalog = doc.catalog().unwrap();
        assert!(catalog.get(b"OutputIntents").is_err() && catalog.get(b"Metadata").is_err());
        assert!(!pdf.windows(8).any(|w| w == b"GTS_PDFX"));
        let created = d
            .get(b"CreationDate")
            .ok()
            .map(|o| String::from_utf8_lossy(o.as_str().unwrap()).to_string());
        assert_eq!(created.as_deref(), expected);
        assert!(!pdf.windows(6).any(|w| w == b"D:1970"), "no 1970 date");
    }
    // A template date dates the report without SOURCE_DATE_EPOCH.
    let t = dir.path().join("t.toml");
    std::fs::write(&t, "date = \"2026-12-18\"\n").unwrap();
    let dated = run(None, Some(&t));
    let pages = page_texts(&dated);
    assert!(!pages.iter().any(|p| p.contains("DRAFT")), "{}", pages[0]);
    assert!(pages[0].contains("2026-12-18"));
    assert_eq!(
        info(&dated).get(b"CreationDate").unwrap().as_str().unwrap(),
        b"D:20261218000000Z"
    );
}

#[test]
fn two_runs_give_identical_bytes_at_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let (plan, trajectory) = write_plan(dir.path());
    let waypoints = common::fixture("plan/arm_6r_ptp.json");
    for args in [
        vec![
            "--plan-json",
            plan.to_str().unwrap(),
            "--trajectory",
            trajectory.to_str().unwrap(),
        ],
        vec!["--waypoints", waypoints.to_str().unwrap()],
    ] {
        // The same command line (it is printed in the PDF) on one and on
        // three worker threads.
        let run = |threads: &str| {
            let pdf = dir.path().join("same.pdf");
            let out = tool()
                .env("RAYON_NUM_THREADS", threads)
                .arg("report")
                .arg(common::fixture("arm_6r.urdf"))
                .arg("-o")
                .arg(&pdf)
                .args(["--samples", "20000", "--quiet"])
                .args(&args)
                .output()
                .unwrap();
            assert!(
                matches!(out.status.code(), Some(0 | 1)),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            std::fs::read(&pdf).unwrap()
        };
        let a = run("1");
        let b = run("3");
        assert!(a.starts_with(b"%PDF-"));
        assert!(a == b, "the PDF differs between 1 and 3 threads ({args:?})");
    }
}

#[test]
fn waypoints_are_planned_in_process() {
    let dir = tempfile::tempdir().unwrap();
    let waypoints = common::fixture("plan/arm_6r_ptp.json");
    let run = report(dir.path(), &["--waypoints", waypoints.to_str().unwrap()]);
    let t = &run.json["trajectory"];
    assert!(t["trajectory_samples"].as_u64().unwrap() > 10, "{t}");
    assert!(t["duration_s"].as_f64().unwrap() > 0.0);
    let velocity = criterion(&run.json, "velocity");
    assert_eq!(velocity["name"], "Velocity utilisation");
    // A time-optimal plan runs at its limit by construction: a respected
    // limit passes.
    let v = velocity["value"].as_f64().unwrap();
    assert!(v > 0.5 && v <= 1.0, "{v}");
    assert_eq!(velocity["status"], "pass");
    // No user region: constraint satisfaction does not run.
    assert_eq!(
        criterion(&run.json, "constraint_satisfaction")["status"],
        "not_run"
    );
    let pages = page_texts(&run.pdf);
    assert!(pages.iter().any(|p| p.contains("Joint utilisation")));
}

#[test]
fn ap_and_rp_match_a_hand_computed_example() {
    // Commanded P1 at (0.5, 0, 0.3) m; three measurements offset by
    // (0, 0, 0), (0, 0, 3) and (0, 4, 0) mm.
    let c = Vector3::new(0.5, 0.0, 0.3);
    let pose = IsoPose {
        name: "P1".into(),
        position_m: [c.x, c.y, c.z],
        reached: true,
        collision: None,
        q: Some(Vec::new()),
        joint_change_from_p1: Some(0.0),
        ik_position_error_m: Some(0.0),
        ik_rotation_error_rad: Some(0.0),
        min_singular_value: Some(1.0),
        joint_limit_margin: None,
        joint_limit_joint: None,
        gravity_torque_ratio: None,
        gravity_torque_joint: None,
    };
    let csv = "pose,cycle,x_m,y_m,z_m\nP1,1,0.5,0,0.3\nP1,2,0.5,0,0.303\n1,3,0.5,0.004,0.3\n";
    let ms = measure::parse(&csv_source(csv)).unwrap();
    let r = measure::accuracy(
        &ms,
        std::slice::from_ref(&pose),
        &UnitQuaternion::identity(),
    );
    let r = &r[0];
    // Barycentre offset (0, 4/3, 1) mm: AP = sqrt(16/9 + 1) = 5/3 mm.
    assert!((r.ap_m - 5.0 / 3.0 * 1e-3).abs() < 1e-12, "{}", r.ap_m);
    assert!((r.ap_xyz_m[1] - 4.0 / 3.0 * 1e-3).abs() < 1e-12);
    // l_j = 5/3, sqrt(52)/3, sqrt(73)/3 mm; lm = (5 + sqrt 52 + sqrt 73) / 9.
    let l = [5.0 / 3.0, 52f64.sqrt() / 3.0, 73f64.sqrt() / 3.0];
    let lm = (5.0 + 52f64.sqrt() + 73f64.sqrt()) / 9.0;
    let s = (l.iter().map(|x| (x - lm).powi(2)).sum::<f64>() / 2.0).sqrt();
    assert!((r.l_mean_m * 1e3 - lm).abs() < 1e-9);
    assert!((r.s_l_m.unwrap() * 1e3 - s).abs() < 1e-9);
    // RP = lm + 3 S = 2.306122 + 3 * 0.596682 = 4.096168 mm.
    let rp = r.rp_m.unwrap();
    assert!((rp * 1e3 - 4.096168).abs() < 1e-5, "{}", rp * 1e3);
    assert!(r.ap_abc_rad.is_none());
    // One measurement gives an AP but no repeatability.
    let one = measure::parse(&csv_source("pose,cycle,x_m,y_m,z_m\nP1,1,0.5,0,0.301\n")).unwrap();
    let r = &measure::accuracy(&one, &[pose], &UnitQuaternion::identity())[0];
    assert!((r.ap_m - 1e-3).abs() < 1e-12);
    assert_eq!((r.rp_m, r.s_l_m), (None, None));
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
            "bad.csv:2:10: error: `zero` is not a finite y in m",
        ),
        (
            vec!["--trajectory", bad_json.to_str().unwrap()],
            "bad.json:2:13: error: not a trajectory JSON file",
        ),
        (
            vec!["--template", bad_template.to_str().unwrap()],
            "bad.toml:2:1: error: cube.lattice_cells must be between 2 and 64",
        ),
        (
            vec!["--waypoints", "no_such_waypoints.json"],
            "no_such_waypoints.json: error: cannot read",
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

/// The cube's options as the default template gives them.
fn default_cube(chain: &Chain) -> CubeOptions {
    CubeOptions {
        orientation_rpy_rad: [std::f64::consts::PI, 0.0, 0.0],
        lattice_cells: 14,
        payload: Some((1.0, [0.0; 3])),
        given: None,
        search_box: None,
        mounting: urdf_tool::report::template::Mounting::default(),
        reference_q: chain.midpoint(),
        reference_source: "mid-range".into(),
    }
}

#[test]
#[ignore = "needs ../shared/robots"]
fn iso_poses_are_reachable_inside_the_workspace_above_the_mounting_plane_on_one_branch() {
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
        // The hull the search uses: its own fixed sampling.
        let options = Options {
            samples: iso::SEARCH_SAMPLES,
            seed: iso::SEARCH_SEED,
            ..Options::default()
        };
        let ws = workspace::analyse(&chain, &options, &mut Silent).unwrap();
        // Checked for collision as the report checks it: a searched cube
        // has no pose in collision (and two closed gripper fingers, which
        // no chain joint moves, do not count).
        let mut cm = CollisionModel::new(&model, None, &CollisionOptions::default()).unwrap();
        cm.disable(&acm::compute(&model, &cm, 2000, 0).link_pairs(&model));
        let cube = iso::cube(&model, &chain, &default_cube(&chain), Some(&cm));
        let edge = cube
            .edge_m
            .unwrap_or_else(|| panic!("{robot}: no ISO cube ({})", cube.placement));
        eprintln!(
            "{robot}: cube edge {edge:.3} m at {:?}, {} of {} lattice points reached; {}",
            cube.centre_m, cube.lattice_reached, cube.lattice_tested, cube.branch
        );
        assert!(edge > 0.05, "{robot}: edge {edge} m");
        assert_eq!(cube.poses.len(), 5);
        assert!(
            cube.mounting_clearance_m.unwrap() >= 0.0,
            "{robot}: below the mounting plane"
        );
        let down = nalgebra::Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
        let names = chain.coordinate_names(&model);
        let p1 = cube.poses[0].q.as_ref().expect("P1 reached");
        for p in &cube.poses {
            assert!(p.reached, "{robot} {}: not reached", p.name);
            let q = p.q.as_ref().expect("a reached pose has its solution");
            let target = Vector3::from(p.position_m);
            assert!(target.z >= 0.0, "{robot} {}: below z = 0", p.name);
            assert!(
                inside(&ws.hull, &target),
                "{robot} {}: outside the hull",
                p.name
            );
            let reached = chain.forward(q);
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
            for (k, v) in q.iter().enumerate() {
                assert!(
                    !chain.bounded[k]
                        || (chain.lower[k] - 1e-12..=chain.upper[k] + 1e-12).contains(v),
                    "{robot} {}: joint {k} outside its limits",
                    p.name
                );
            }
            assert!(p.min_singular_value.unwrap() > 0.0, "{robot} {}", p.name);
            // One branch: no joint turns by half a turn or more between P1
            // and another pose, and the joints whose sign picks the IK
            // branch (elbow and wrist of a UR arm, the elbow of the
            // 7-axis arms) keep it.
            // (A redundant arm's self-motion may drift along the way.)
            for (k, (a, b)) in q.iter().zip(p1).enumerate().filter(|_| chain.dof() <= 6) {
                assert!(
                    (a - b).abs() < std::f64::consts::FRAC_PI_2,
                    "{robot} {}: {} moves {:.3} rad from P1",
                    p.name,
                    names[k],
                    a - b
                );
            }
            for joint in [
                "elbow_joint",
                "wrist_2_joint",
                "panda_joint4",
                "joint4",
                "arm_4_joint",
            ] {
                if let Some(k) = names.iter().position(|n| *n == joint) {
                    assert_eq!(
                        q[k].sin().signum() * (q[k].abs() > 1e-6) as i32 as f64,
                        p1[k].sin().signum() * (p1[k].abs() > 1e-6) as i32 as f64,
                        "{robot} {}: {joint} changes branch ({} at P1, {} here)",
                        p.name,
                        p1[k],
                        q[k]
                    );
                }
            }
        }
    }
}

#[test]
fn the_cube_does_not_move_with_the_seed() {
    let dir = tempfile::tempdir().unwrap();
    let cubes: Vec<serde_json::Value> = ["0", "1", "5"]
        .iter()
        .map(|seed| report(dir.path(), &["--seed", seed]).json["iso_cube"].clone())
        .collect();
    assert!(cubes[0]["edge_m"].as_f64().unwrap() > 0.05, "{}", cubes[0]);
    assert_eq!(cubes[0], cubes[1], "seed 0 against seed 1");
    assert_eq!(cubes[0], cubes[2], "seed 0 against seed 5");
    // Above the default mounting plane, z = 0 of the base.
    assert!(cubes[0]["mounting_clearance_m"].as_f64().unwrap() >= 0.0);
    // The template places it where it says, and searches where it says.
    let t = dir.path().join("t.toml");
    std::fs::write(&t, "[cube]\ncentre_m = [0.3, -0.3, 0.5]\nedge_m = 0.2\n").unwrap();
    let c = report(dir.path(), &["--template", t.to_str().unwrap()]).json["iso_cube"].clone();
    assert_eq!(common::f64s(&c["centre_m"]), [0.3, -0.3, 0.5]);
    assert_eq!(c["edge_m"], 0.2);
    assert!(
        c["poses"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["reached"] == true),
        "{c}"
    );
    std::fs::write(
        &t,
        "[cube]\nsearch_min_m = [0.0, 0.0, 0.3]\nsearch_max_m = [0.8, 0.8, 1.0]\n",
    )
    .unwrap();
    let c = report(dir.path(), &["--template", t.to_str().unwrap()]).json["iso_cube"].clone();
    let (centre, h) = (
        common::f64s(&c["centre_m"]),
        0.5 * c["edge_m"].as_f64().unwrap(),
    );
    for (k, (lo, hi)) in [(0.0, 0.8), (0.0, 0.8), (0.3, 1.0)].iter().enumerate() {
        assert!(
            centre[k] - h >= lo - 1e-9 && centre[k] + h <= hi + 1e-9,
            "{c}"
        );
    }
}

#[test]
fn without_a_plan_the_report_is_incomplete_and_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let pdf = dir.path().join("r.pdf");
    let run = |extra: &[&str]| {
        let out = tool()
            .arg("report")
            .arg(common::fixture("arm_6r.urdf"))
            .arg("-o")
            .arg(&pdf)
            .args(["--samples", "20000", "--json"])
            .arg(dir.path().join("r.json"))
            .args(extra)
            .output()
            .unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.path().join("r.json")).unwrap())
                .unwrap();
        (
            out.status.code(),
            json,
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let (code, json, stderr) = run(&[]);
    assert_eq!(json["overall"], "incomplete", "{stderr}");
    assert_eq!(code, Some(1), "INCOMPLETE exits 1: {stderr}");
    assert!(stderr.contains("INCOMPLETE"), "{stderr}");
    assert_eq!(criterion(&json, "velocity")["status"], "not_run");
    assert!(page_texts(&std::fs::read(&pdf).unwrap())[0].contains("INCOMPLETE"));
    // An acceptance that covers only what ran passes; the others are
    // informative.
    let t = dir.path().join("t.toml");
    std::fs::write(
        &t,
        "[acceptance]\ncriteria = [\"audit_errors\", \"round_trip\", \"gravity_torque\"]\n",
    )
    .unwrap();
    let (code, json, stderr) = run(&["--template", t.to_str().unwrap()]);
    assert_eq!(json["overall"], "pass", "{stderr}");
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(criterion(&json, "velocity")["required"], false);
}

#[test]
fn ap_and_rp_are_judged_as_measurements_of_30_cycles_by_a_fine_enough_instrument() {
    let dir = tempfile::tempdir().unwrap();
    let poses = report(dir.path(), &[]).json["iso_cube"]["poses"].clone();
    let template = |name: &str, body: &str| {
        let t = dir.path().join(name);
        std::fs::write(&t, body).unwrap();
        t.to_str().unwrap().to_string()
    };
    let fine = template("fine.toml", "[instrument]\nuncertainty_mm = 0.01\n");
    // 0.2 mm off in x, +-0.01 mm of spread: AP 0.2 mm, RP about 0.03 mm.
    let offset = |c: usize| {
        [
            2e-4 + if c.is_multiple_of(2) { 1e-5 } else { -1e-5 },
            0.0,
            0.0,
        ]
    };
    let iso = [0, 4, 3, 2, 1];
    let thirty = write_cycles(dir.path(), "30.csv", &poses, 30, &iso, offset);
    let thirty = thirty.to_str().unwrap();
    let json = report(dir.path(), &["--measurements", thirty, "--template", &fine]).json;
    let (ap, rp) = (
        criterion(&json, "pose_accuracy"),
        criterion(&json, "pose_repeatability"),
    );
    assert!((ap["value"].as_f64().unwrap() - 0.2).abs() < 1e-6, "{ap}");
    assert_eq!(ap["unit"], "mm");
    assert_eq!(ap["status"], "pass", "{ap}");
    assert_eq!(rp["status"], "pass", "{rp}");
    // 0.01 mm against the 0.1 mm RP limit: the ratio is on the row.
    assert!(
        rp["note"]
            .as_str()
            .unwrap()
            .contains("0.10 x the 0.100 mm limit"),
        "{rp}"
    );
    // Without orientations those criteria do not run.
    assert_eq!(
        criterion(&json, "pose_accuracy_orientation")["status"],
        "not_run"
    );
    // An instrument whose uncertainty is not stated cannot back a PASS.
    let json = report(dir.path(), &["--measurements", thirty]).json;
    let rp = criterion(&json, "pose_repeatability");
    assert_eq!(rp["status"], "warn", "{rp}");
    assert!(rp["note"].as_str().unwrap().contains("not stated"), "{rp}");
    // A 0.04 mm instrument is 0.4 of the 0.1 mm RP limit (more than a
    // quarter): WARN; a 0.2 mm one cannot resolve a 0.05 mm limit: NOT RUN,
    // and the acceptance is not PASS.
    let coarse = template("coarse.toml", "[instrument]\nuncertainty_mm = 0.04\n");
    let json = report(
        dir.path(),
        &["--measurements", thirty, "--template", &coarse],
    )
    .json;
    let rp = criterion(&json, "pose_repeatability");
    assert_eq!(rp["status"], "warn", "{rp}");
    assert!(
        rp["note"].as_str().unwrap().contains("more than 0.25"),
        "{rp}"
    );
    assert_eq!(criterion(&json, "pose_accuracy")["status"], "pass");
    let blunt = template(
        "blunt.toml",
        "[instrument]\nuncertainty_mm = 0.2\n[thresholds]\nrp_mm = { pass = 0.05, warn = 0.1 }\n",
    );
    let json = report(
        dir.path(),
        &["--measurements", thirty, "--template", &blunt],
    )
    .json;
    let rp = criterion(&json, "pose_repeatability");
    assert_eq!(rp["status"], "not_run", "{rp}");
    assert!(
        rp["note"]
            .as_str()
            .unwrap()
            .contains("4.00 x the 0.050 mm limit"),
        "{rp}"
    );
    assert_ne!(json["overall"], "pass");
    // 3 cycles are non-conforming (ISO 9283:1998, 6.9): NOT RUN with the
    // numbers for information, and an acceptance of AP and RP that passes
    // with 30 cycles exits 1 with 3.
    let narrow = template(
        "narrow.toml",
        "[instrument]\nuncertainty_mm = 0.01\n\
         [acceptance]\ncriteria = [\"pose_accuracy\", \"pose_repeatability\"]\n",
    );
    let three = write_cycles(dir.path(), "3.csv", &poses, 3, &iso, offset);
    let acceptance = |csv: &str| {
        let run = report(dir.path(), &["--template", &narrow, "--measurements", csv]);
        (run.code, run.json)
    };
    let (code, json) = acceptance(thirty);
    assert_eq!((code, json["overall"].as_str()), (Some(0), Some("pass")));
    let (code, json) = acceptance(three.to_str().unwrap());
    assert_eq!(code, Some(1));
    assert_eq!(json["overall"], "incomplete");
    for key in ["pose_accuracy", "pose_repeatability"] {
        let c = criterion(&json, key);
        assert_eq!(c["status"], "not_run", "{c}");
        let note = c["note"].as_str().unwrap();
        assert!(note.contains("non-conforming"), "{c}");
        assert!(note.contains("3 cycles of the 30"), "{c}");
        assert!(c["value"].as_f64().is_some(), "the value is shown: {c}");
    }
    // Another order is a warning; a missing pose is non-conforming.
    let shuffled = write_cycles(dir.path(), "o.csv", &poses, 30, &[0, 1, 2, 3], offset);
    let args = [
        "--measurements",
        shuffled.to_str().unwrap(),
        "--template",
        &fine,
    ];
    let json = report(dir.path(), &args).json;
    let ap = criterion(&json, "pose_accuracy");
    let note = ap["note"].as_str().unwrap();
    assert_eq!(ap["status"], "not_run", "{ap}");
    assert!(note.contains("1 pose missing (P5)"), "{note}");
    let reordered = write_cycles(dir.path(), "r.csv", &poses, 30, &[0, 1, 2, 3, 4], offset);
    let args = [
        "--measurements",
        reordered.to_str().unwrap(),
        "--template",
        &fine,
    ];
    let ap = criterion(&report(dir.path(), &args).json, "pose_accuracy").clone();
    assert_eq!(ap["status"], "warn", "{ap}");
    assert!(
        ap["note"]
            .as_str()
            .unwrap()
            .contains("30 of 30 cycles not in the order P1, P5, P4, P3, P2"),
        "{ap}"
    );
    // The file's leading comments are its provenance, on the page; one that
    // says it is simulated is flagged.
    let simulated = dir.path().join("sim.csv");
    let text = std::fs::read_to_string(thirty).unwrap();
    std::fs::write(&simulated, format!("# Simulated tracker run 7\n{text}")).unwrap();
    let args = [
        "--measurements",
        simulated.to_str().unwrap(),
        "--template",
        &fine,
    ];
    let run = report(dir.path(), &args);
    assert_eq!(run.json["measured"]["synthetic"], true);
    let pages = page_texts(&run.pdf).join("\n");
    assert!(pages.contains("Simulated tracker run 7"), "{pages}");
    assert!(pages.contains("says it is synthetic"), "{pages}");
    let pages = page_texts(&report(dir.path(), &["--measurements", thirty]).pdf).join("\n");
    assert!(!pages.contains("says it is synthetic"), "{pages}");
    // Too far off with 30 cycles: FAIL.
    let far = write_cycles(dir.path(), "f.csv", &poses, 30, &iso, |_| [3e-3, 0.0, 0.0]);
    let args = ["--measurements", far.to_str().unwrap(), "--template", &fine];
    let json = report(dir.path(), &args).json;
    assert_eq!(criterion(&json, "pose_accuracy")["status"], "fail");
}

#[test]
fn the_template_payload_reaches_the_plan_torques() {
    let dir = tempfile::tempdir().unwrap();
    let waypoints = common::fixture("plan/arm_6r_ptp.json");
    let peaks = |json: &serde_json::Value| -> Vec<f64> {
        json["trajectory"]["joint_margins"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["max_abs_torque"].as_f64().unwrap())
            .collect()
    };
    let unloaded = report(dir.path(), &["--waypoints", waypoints.to_str().unwrap()]).json;
    let t = dir.path().join("t.toml");
    std::fs::write(
        &t,
        "[robot]\nrated_payload_kg = 4.0\nrated_payload_com_m = [0.0, 0.0, 0.05]\n\
         [conditions]\nload_percent = 50.0\n",
    )
    .unwrap();
    let loaded = report(
        dir.path(),
        &[
            "--waypoints",
            waypoints.to_str().unwrap(),
            "--template",
            t.to_str().unwrap(),
        ],
    )
    .json;
    // The same plan as `plan --payload` with the test load: 50 % of 4 kg.
    let summary = dir.path().join("plan.json");
    tool()
        .arg("plan")
        .arg(common::fixture("arm_6r.urdf"))
        .arg("--waypoints")
        .arg(&waypoints)
        .args([
            "--payload",
            "2@0,0,0.05",
            "--workspace-samples",
            "0",
            "--quiet",
            "--json",
        ])
        .arg(&summary)
        .output()
        .unwrap();
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let expected: Vec<f64> = plan["joint_margins"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["max_abs_torque"].as_f64().unwrap())
        .collect();
    let (a, b) = (peaks(&unloaded), peaks(&loaded));
    assert!(
        a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 0.1),
        "{a:?} {b:?}"
    );
    for (got, want) in b.iter().zip(&expected) {
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{b:?} against {expected:?}"
        );
    }
    assert_eq!(
        loaded["iso_cube"]["payload_kg"], 2.0,
        "the gravity check at P1..P5 too"
    );
}

#[test]
fn the_old_cube_payload_key_is_an_error_naming_the_new_ones() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.toml");
    std::fs::write(&t, "title = \"x\"\n[cube]\npayload_kg = 4.0\n").unwrap();
    let out = tool()
        .arg("report")
        .arg(common::fixture("arm_6r.urdf"))
        .arg("--template")
        .arg(&t)
        .arg("-o")
        .arg(dir.path().join("r.pdf"))
        .args(["--samples", "2000", "--quiet"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("t.toml:3:"), "{stderr}");
    assert!(stderr.contains("robot.rated_payload_kg"), "{stderr}");
    assert!(stderr.contains("tool.mass_kg"), "{stderr}");
    assert!(!dir.path().join("r.pdf").exists());
}

#[test]
fn a_torque_over_the_urdf_effort_is_a_violation() {
    let dir = tempfile::tempdir().unwrap();
    let waypoints = common::fixture("plan/arm_6r_ptp.json");
    let t = dir.path().join("t.toml");
    // 30 kg 0.2 m out on the flange: far over joint 5's 20 N·m.
    std::fs::write(
        &t,
        "[robot]\nrated_payload_kg = 30.0\nrated_payload_com_m = [0.2, 0.0, 0.0]\n",
    )
    .unwrap();
    let args = [
        "--waypoints",
        waypoints.to_str().unwrap(),
        "--template",
        t.to_str().unwrap(),
    ];
    let run = report(dir.path(), &args);
    assert_eq!(criterion(&run.json, "torque")["status"], "fail");
    let violations = run.json["trajectory"]["violations"].as_array().unwrap();
    let torque: Vec<_> = violations
        .iter()
        .filter(|v| v["kind"] == "torque")
        .collect();
    assert!(
        torque
            .iter()
            .any(|v| v["what"].as_str().unwrap().contains("joint5")),
        "{violations:?}"
    );
    let pages = page_texts(&run.pdf).join("\n");
    assert!(!pages.contains("Violations 0"), "{pages}");
}

#[test]
fn clearance_to_obstacles_needs_a_scene_and_the_robots_own_links_are_judged_apart() {
    let dir = tempfile::tempdir().unwrap();
    let waypoints = common::fixture("plan/arm_6r_ptp.json");
    let waypoints = waypoints.to_str().unwrap();
    let alone = report(dir.path(), &["--waypoints", waypoints]).json;
    for key in ["min_distance", "cri"] {
        let c = criterion(&alone, key);
        assert_eq!(c["status"], "not_run", "{c}");
        assert!(c["note"].as_str().unwrap().contains("no obstacles"), "{c}");
    }
    assert_eq!(alone["overall"], "incomplete");
    let own = criterion(&alone, "self_clearance");
    assert_ne!(own["status"], "not_run", "{own}");
    let scene = common::fixture("scenes/arm_6r_cell.yaml");
    let args = ["--waypoints", waypoints, "--scene", scene.to_str().unwrap()];
    let cell = report(dir.path(), &args);
    let distance = criterion(&cell.json, "min_distance");
    assert_eq!(distance["status"], "pass", "{distance}");
    let closest = &cell.json["trajectory"]["obstacle_clearance"];
    assert_eq!(
        distance["value"].as_f64().unwrap(),
        closest["distance_m"].as_f64().unwrap(),
        "{closest}"
    );
    let obstacles = ["floor", "conveyor", "column"];
    assert!(
        obstacles.contains(&closest["b"].as_str().unwrap()),
        "the closest is to an obstacle: {closest}"
    );
    assert_eq!(criterion(&cell.json, "cri")["status"], "pass");
    // The robot's own closest pair is the same with and without the scene.
    assert_eq!(own, criterion(&cell.json, "self_clearance"));
}

#[test]
fn unreached_cube_poses_carry_no_numbers_and_stop_the_criteria_at_them() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.toml");
    // P1 within reach, the far corners beyond the 0.75 m from shoulder to
    // wrist.
    std::fs::write(&t, "[cube]\ncentre_m = [0.0, 0.6, 0.4]\nedge_m = 0.6\n").unwrap();
    let run = report(dir.path(), &["--template", t.to_str().unwrap()]);
    let poses = run.json["iso_cube"]["poses"].as_array().unwrap();
    assert_eq!(poses[0]["reached"], true, "{:?}", poses[0]);
    let unreached: Vec<_> = poses.iter().filter(|p| p["reached"] == false).collect();
    assert!(!unreached.is_empty(), "{poses:?}");
    for p in &unreached {
        for key in [
            "q",
            "joint_change_from_p1",
            "ik_position_error_m",
            "min_singular_value",
        ] {
            assert!(p[key].is_null(), "{key}: {p}");
        }
    }
    let gravity = criterion(&run.json, "gravity_torque");
    assert_eq!(gravity["status"], "not_run", "{gravity}");
    assert!(
        gravity["note"].as_str().unwrap().contains("not reached"),
        "{gravity}"
    );
    assert_eq!(run.json["overall"], "incomplete");
    let pages = page_texts(&run.pdf).join("\n");
    assert!(!pages.contains("1141654"), "{pages}");
}

#[test]
fn fonts_are_subset_and_the_pdf_stays_small() {
    let dir = tempfile::tempdir().unwrap();
    let first = report(dir.path(), &[]);
    let measured = write_measurements(dir.path(), &first.json["iso_cube"]["poses"]);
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
    let doc = lopdf::Document::load_mem(&run.pdf).unwrap();
    let mut fonts = 0;
    for object in doc.objects.values() {
        let Ok(dict) = object.as_dict() else { continue };
        if dict.get(b"Type").and_then(|t| t.as_name()).ok() != Some(b"FontDescriptor") {
            continue;
        }
        fonts += 1;
        // A subset's name carries a tag of six capital letters (ISO
        // 32000-1, 9.6.4), which `pdffonts` reads as "subset".
        let name =
            String::from_utf8_lossy(dict.get(b"FontName").unwrap().as_name().unwrap()).to_string();
        let (tag, rest) = name.split_once('+').unwrap_or(("", ""));
        assert!(
            tag.len() == 6
                && tag.bytes().all(|b| b.is_ascii_uppercase())
                && rest.starts_with("DejaVu"),
            "{name}"
        );
        let file = dict.get(b"FontFile2").unwrap().as_reference().unwrap();
        let stream = doc.get_object(file).unwrap().as_stream().unwrap();
        let bytes = stream
            .decompressed_content()
            .unwrap_or_else(|_| stream.content.clone());
        // DejaVu Sans is 757 kB whole; the glyphs a report uses are few.
        assert!(bytes.len() < 120_000, "{name}: {} bytes", bytes.len());
    }
    assert_eq!(fonts, 3, "regular, bold and mono");
    let pages = doc.get_pages().len();
    assert!(pages >= 7, "{pages} pages");
    assert!(
        run.pdf.len() < 600_000,
        "{pages} pages in {} bytes",
        run.pdf.len()
    );
}

/// A two-joint arm as xacro: the top file includes a macro file and loads
/// its link length from YAML.
fn write_xacro_arm(dir: &Path, include_note: &str) -> PathBuf {
    std::fs::write(
        dir.join("arm.urdf.xacro"),
        r#"<?xml version="1.0"?>
<robot name="xarm2" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="link.xacro"/>
  <xacro:property name="dims" value="${xacro.load_yaml('dims.yaml')}"/>
  <link name="base"/>
  <xacro:arm_link name="l1" parent="base" z="0.1"/>
  <xacro:arm_link name="l2" parent="l1" z="${dims['length']}"/>
  <link name="tool"/>
  <joint name="tool_joint" type="fixed">
    <parent link="l2"/><child link="tool"/><origin xyz="${dims['length']} 0 0"/>
  </joint>
</robot>
"#,
    )
    .unwrap();
    std::fs::write(
        dir.join("link.xacro"),
        format!(
            r#"<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="unused_note" value="{include_note}"/>
  <xacro:macro name="arm_link" params="name parent z">
    <link name="${{name}}">
      <inertial>
        <mass value="1"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
      </inertial>
    </link>
    <joint name="${{name}}_joint" type="revolute">
      <parent link="${{parent}}"/>
      <child link="${{name}}"/>
      <origin xyz="0 0 ${{z}}"/>
      <axis xyz="0 1 0"/>
      <limit lower="-2" upper="2" effort="10" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
"#
        ),
    )
    .unwrap();
    std::fs::write(dir.join("dims.yaml"), "length: 0.3\n").unwrap();
    dir.join("arm.urdf.xacro")
}

#[test]
fn a_xacro_input_hashes_every_file_its_expansion_read() {
    let dir = tempfile::tempdir().unwrap();
    let run = |note: &str| -> serde_json::Value {
        let robot = write_xacro_arm(dir.path(), note);
        let json = dir.path().join("report.json");
        let out = tool()
            .arg("report")
            .arg(&robot)
            .arg("-o")
            .arg(dir.path().join("report.pdf"))
            .arg("--json")
            .arg(&json)
            .args(["--samples", "2000", "--quiet"])
            .output()
            .unwrap();
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap()
    };
    let files = |j: &serde_json::Value| -> Vec<(String, String, String)> {
        j["reproducibility"]["files"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| {
                (
                    f["role"].as_str().unwrap().to_string(),
                    f["path"].as_str().unwrap().to_string(),
                    f["sha256"].as_str().unwrap().to_string(),
                )
            })
            .collect()
    };
    let a = run("first");
    let fa = files(&a);
    let sha =
        |name: &str| urdf_tool::located::sha256_hex(&std::fs::read(dir.path().join(name)).unwrap());
    let roles: Vec<&str> = fa.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(
        roles,
        ["urdf", "xacro", "xacro include", "xacro yaml"],
        "{fa:?}"
    );
    for (k, name) in [(1, "arm.urdf.xacro"), (2, "link.xacro"), (3, "dims.yaml")] {
        assert!(fa[k].1.ends_with(name), "{fa:?}");
        assert_eq!(fa[k].2, sha(name), "{name}");
    }
    assert!(fa[0].1.ends_with("arm.urdf.xacro (expanded)"), "{fa:?}");
    assert_eq!(a["title"]["urdf_sha256"], fa[0].2.as_str());
    assert_eq!(a["title"]["xacro_sources"], 3);
    // The included file changes, the expansion does not (an unused
    // property): the include's hash follows the file.
    let fb = files(&run("second"));
    assert_eq!(fb[0].2, fa[0].2, "the expansion is the same");
    assert_ne!(fb[2].2, fa[2].2, "the include's hash follows the file");
    assert_eq!(fb[1].2, fa[1].2);
}

#[test]
#[ignore = "needs ../shared/robots"]
fn the_ur5e_acceptance_runs_every_criterion_on_its_tcp() {
    let ur5e = common::shared_robot_file("ur5e/ur5e.urdf");
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("ur5e.json");
    let out = tool()
        .arg("report")
        .arg(&ur5e)
        .arg("--template")
        .arg(common::fixture("report/ur5e.toml"))
        .arg("--waypoints")
        .arg(common::fixture("plan/ur5e_iso_cycle.yaml"))
        .arg("--measurements")
        .arg(common::fixture("report/ur5e_measured.csv"))
        .arg("-o")
        .arg(dir.path().join("ur5e.pdf"))
        .arg("--json")
        .arg(&json)
        .args(["--samples", "20000", "--quiet"])
        .output()
        .unwrap();
    assert!(
        matches!(out.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    // Template, plan and measurements together leave no criterion unrun
    // but the two that need obstacles: with none, there is no obstacle
    // clearance to judge (the robot's own links are judged apart).
    for c in j["summary"].as_array().unwrap() {
        if c["key"] == "min_distance" || c["key"] == "cri" {
            assert_eq!(c["status"], "not_run", "{c}");
            assert!(c["note"].as_str().unwrap().contains("no obstacles"), "{c}");
        } else {
            assert_ne!(c["status"], "not_run", "{c}");
        }
    }
    // base_link_inertia and upper_arm_link are 17.1 mm apart at every pose
    // of a UR5e: a gap it is built with, not a risk.
    let self_clearance = criterion(&j, "self_clearance");
    assert_eq!(self_clearance["status"], "pass", "{self_clearance}");
    let pairs = j["trajectory"]["self_clearance"].as_array().unwrap();
    let built = pairs
        .iter()
        .find(|p| p["a"] == "base_link_inertia" && p["b"] == "upper_arm_link")
        .unwrap_or_else(|| panic!("{pairs:?}"));
    assert_eq!(built["by_construction"], true, "{built}");
    let gap = built["min_distance_m"].as_f64().unwrap();
    assert!((gap - 0.0171).abs() < 5e-4, "{built}");
    for p in pairs.iter().filter(|p| p["by_construction"] == false) {
        assert!(p["min_distance_m"].as_f64().unwrap() >= 0.01, "{p}");
    }
    // The cube is the template's, of the TCP 0.15 m below tool0: P1 at the
    // given centre, and the measured P1 (biased 0.04, -0.02, 0.03 mm) gives
    // AP = 0.054 mm there.
    let cube = &j["iso_cube"];
    assert_eq!(common::f64s(&cube["centre_m"]), [0.35, 0.15, 0.3]);
    let p1 = &j["measured"]["poses"][0];
    assert_eq!(p1["pose"], "P1");
    let ap_mm = 1e3 * p1["ap_m"].as_f64().unwrap();
    assert!((ap_mm - 0.054).abs() < 0.01, "{p1}");
    // Orientation: a 0.1 mrad bias about base x.
    let apa = 1e3 * common::f64s(&p1["ap_abc_rad"])[0];
    assert!((apa - 0.1).abs() < 0.03, "{p1}");
    let c = criterion(&j, "pose_accuracy_orientation");
    assert_eq!(c["status"], "pass", "{c}");
    // The test load, 100 % of the rated 5 kg (the 2 kg gripper included),
    // is in the plan's torques and at the poses.
    let gravity = criterion(&j, "gravity_torque");
    assert!(
        gravity["note"]
            .as_str()
            .unwrap()
            .contains("5.000 kg test load"),
        "{gravity}"
    );
    assert_eq!(j["conditions"]["test_load_kg"], 5.0);
    assert_eq!(j["conditions"]["tool_mass_kg"], 2.0);
}

#[test]
fn a_long_provenance_line_is_cut_with_a_mark() {
    let long = "x".repeat(250);
    let p = measure::provenance(&csv_source(&format!(
        "# Simulated run\n# {long}\npose,cycle,x_m,y_m,z_m\n"
    )));
    assert!(p.synthetic);
    assert_eq!(p.lines[0], "Simulated run");
    assert_eq!(p.lines[1], format!("{}…", "x".repeat(200)));
}
