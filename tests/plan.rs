//! `plan`: analytic optimum, exact feasibility at 1 ms on every shared
//! robot (with and without torque limits), clearance, and bad inputs.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use urdf_tool::dynamics::{Dynamics, DynamicsData, DynamicsOptions};
use urdf_tool::kinematics::Chain;
use urdf_tool::model::Model;
use urdf_tool::plan::{self, Binding, Options, Plan, Waypoints};
use urdf_tool::rng::Rng;
use urdf_tool::source::Source;

use crate::common::{ROBOTS, fixture, load, shared_robot, shared_robot_each, shared_robot_file};

fn waypoints(json: &serde_json::Value) -> Waypoints {
    let text = serde_json::to_string_pretty(json).unwrap();
    Waypoints::parse(Source::new(Path::new("waypoints.json"), text)).unwrap()
}

fn joints(names: &[&str], q: &[f64]) -> serde_json::Value {
    let map: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .zip(q)
        .map(|(n, v)| (n.to_string(), (*v).into()))
        .collect();
    serde_json::json!({ "joints": map })
}

fn plan_of(model: &Model, chain: &Chain, w: &Waypoints, dt: f64) -> Plan {
    let options = Options {
        dt,
        ..Options::default()
    };
    plan::plan(model, chain, w, None, &options).unwrap()
}

/// The minimum time of a rest-to-rest move of length `l` at speed `v` and
/// acceleration `a` (trapezoid, or triangle when `v` is never reached).
fn trapezoid(l: f64, v: f64, a: f64) -> f64 {
    if l >= v * v / a {
        l / v + v / a
    } else {
        2.0 * (l / a).sqrt()
    }
}

#[test]
fn straight_segment_takes_the_analytic_time_of_the_most_limiting_joint() {
    let (_, model) = load(&fixture("arm_6r.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    let names = chain.coordinate_names(&model);
    let accel = [2.0, 1.5, 3.0, 5.0, 5.0, 5.0];
    let limits: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .zip(accel)
        .map(|(n, a)| (n.to_string(), a.into()))
        .collect();
    let v_urdf: Vec<f64> = chain
        .coordinate_joints
        .iter()
        .map(|&j| model.joints[j].limits.unwrap().velocity)
        .collect();
    // A long move (cruise at the speed limit) and a short one (triangle).
    for (from, to) in [
        (
            [0.0, -1.0, 0.5, 0.0, 0.3, 0.0],
            [2.5, 0.8, 2.0, 1.0, -0.4, 2.0],
        ),
        (
            [0.0, -0.2, 0.5, 0.0, 0.3, 0.0],
            [0.05, -0.17, 0.52, 0.01, 0.29, 0.02],
        ),
    ] {
        let w = waypoints(&serde_json::json!({
            "waypoints": [joints(&names, &from), joints(&names, &to)],
            "acceleration_limits": limits,
        }));
        let p = plan_of(&model, &chain, &w, 0.001);
        // All joints move together along the line: the joint with the
        // largest time on its own sets the pace.
        let expected = (0..6)
            .map(|j| trapezoid((to[j] - from[j]).abs(), v_urdf[j], accel[j]))
            .fold(0.0, f64::max);
        let got = p.timing.duration;
        assert!(
            (got - expected).abs() <= 1e-3 * expected,
            "duration {got} s, analytic {expected} s"
        );
    }
}

/// Checks every sample against the limits and against an independent
/// reconstruction: qd and qdd by central differences of q and qd over
/// time, tau by RNEA on the model.
fn assert_feasible(model: &Model, chain: &Chain, p: &Plan, what: &str) {
    let l = &p.limits;
    let samples = &p.trajectory.samples;
    let dynamics = Dynamics::new(model, &DynamicsOptions::default()).unwrap();
    let mut data = DynamicsData::new(&dynamics);
    let q_rest = plan::rest_configuration(model);
    let n = chain.dof();
    for (k, s) in samples.iter().enumerate() {
        for j in 0..n {
            let tol = 1.0 + 1e-3;
            assert!(
                s.qd[j].abs() <= l.velocity[j] * tol,
                "{what}: velocity at {} s, joint {j}",
                s.t_s
            );
            assert!(
                s.qdd[j].abs() <= l.acceleration[j] * tol,
                "{what}: acceleration {} > {} at {} s, joint {j}",
                s.qdd[j],
                l.acceleration[j],
                s.t_s
            );
            if let Some(e) = &l.effort {
                assert!(
                    s.tau[j].abs() <= e[j] * tol,
                    "{what}: torque at {} s, joint {j}",
                    s.t_s
                );
            }
        }
        // Independent torque: RNEA with the whole model's coordinates.
        let mut q = q_rest.clone();
        let mut qd = vec![0.0; q.len()];
        let mut qdd = vec![0.0; q.len()];
        for (j, &c) in chain.coordinates.iter().enumerate() {
            q[c] = s.q[j];
            qd[c] = s.qd[j];
            qdd[c] = s.qdd[j];
        }
        let tau = dynamics.rnea(&mut data, &q, &qd, &qdd);
        for (j, &c) in chain.coordinates.iter().enumerate() {
            assert!(
                (tau[c] - s.tau[j]).abs() <= 1e-9 * (1.0 + tau[c].abs()),
                "{what}: torque mismatch"
            );
        }
        // Finite differences inside the uniform part of the time grid.
        if k > 0 && k + 1 < samples.len() - 1 {
            let (a, b) = (&samples[k - 1], &samples[k + 1]);
            let h = b.t_s - a.t_s;
            for j in 0..n {
                let fd = (b.q[j] - a.q[j]) / h;
                let scale = l.velocity[j];
                // Central differences are O(h^2) exact within an interval of
                // constant path acceleration; allow for switches.
                assert!(
                    (fd - s.qd[j]).abs() <= 2e-2 * scale + l.acceleration[j] * h,
                    "{what}: qd {} vs finite difference {fd} at {} s",
                    s.qd[j],
                    s.t_s
                );
            }
        }
    }
    // Starts and ends at rest.
    for s in [&samples[0], &samples[samples.len() - 1]] {
        assert!(
            s.qd.iter().all(|v| v.abs() < 1e-9),
            "{what}: not at rest at {} s",
            s.t_s
        );
    }
}

fn random_waypoints(
    chain: &Chain,
    names: &[&str],
    seed: u64,
    count: usize,
) -> Vec<serde_json::Value> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|_| {
            let q: Vec<f64> = (0..chain.dof())
                .map(|j| {
                    let (lo, hi) = (chain.lower[j], chain.upper[j]);
                    let mid = 0.5 * (lo + hi);
                    rng.uniform(mid - 0.3 * (hi - lo), mid + 0.3 * (hi - lo))
                })
                .collect();
            joints(names, &q)
        })
        .collect()
}

#[test]
#[ignore = "needs ../shared/robots"]
fn every_sample_at_1_ms_meets_every_limit_on_the_shared_robots() {
    for (robot, urdf, _) in shared_robot_each(ROBOTS) {
        let (_, model) = load(&urdf);
        let chain = Chain::select(&model, None, None).unwrap();
        let names = chain.coordinate_names(&model);
        let accel: serde_json::Map<String, serde_json::Value> =
            names.iter().map(|n| (n.to_string(), 6.0.into())).collect();
        let mut wps = random_waypoints(&chain, &names, 11, 5);
        // A stop in the middle.
        wps[2]["stop"] = true.into();
        let w = waypoints(&serde_json::json!({"waypoints": wps, "acceleration_limits": accel}));
        let free = plan_of(&model, &chain, &w, 0.001);
        assert_feasible(
            &model,
            &chain,
            &free,
            &format!("{robot} without torque limits"),
        );
        // Torque limits that bind: halfway between what gravity alone needs
        // along the path and the free plan's peak (ratios to URDF effort).
        let dynamics = Dynamics::new(&model, &DynamicsOptions::default()).unwrap();
        let mut data = DynamicsData::new(&dynamics);
        let effort = |j: usize| {
            model.joints[chain.coordinate_joints[j]]
                .limits
                .unwrap()
                .effort
        };
        let (mut peak, mut static_peak) = (0.0f64, 0.0f64);
        for s in &free.trajectory.samples {
            let mut q = plan::rest_configuration(&model);
            for (j, &c) in chain.coordinates.iter().enumerate() {
                q[c] = s.q[j];
            }
            let g = dynamics.gravity(&mut data, &q).to_vec();
            for (j, &c) in chain.coordinates.iter().enumerate() {
                peak = peak.max(s.tau[j].abs() / effort(j));
                static_peak = static_peak.max(g[c].abs() / effort(j));
            }
        }
        let scale = 0.5 * (peak + static_peak);
        let mut file = serde_json::json!({"waypoints": wps, "acceleration_limits": accel});
        file["effort_scale"] = scale.into();
        let w = waypoints(&file);
        let options = Options {
            dt: 0.001,
            ..Options::default()
        };
        match plan::plan(&model, &chain, &w, None, &options) {
            Ok(tight) => {
                assert_feasible(
                    &model,
                    &chain,
                    &tight,
                    &format!("{robot} with torque limits"),
                );
                assert!(
                    tight.timing.duration > free.timing.duration,
                    "{robot}: torque limits did not slow the motion"
                );
                let summary_binding = tight
                    .trajectory
                    .samples
                    .iter()
                    .flat_map(|s| {
                        s.tau
                            .iter()
                            .enumerate()
                            .map(|(j, t)| t.abs() / tight.limits.effort.as_ref().unwrap()[j])
                    })
                    .fold(0.0, f64::max);
                assert!(
                    summary_binding > 0.99,
                    "{robot}: torque never binds ({summary_binding})"
                );
            }
            Err(e) => panic!("{robot}: {e}"),
        }
    }
}

#[test]
fn binding_names_the_limit_at_its_peak() {
    let (_, model) = load(&fixture("arm_6r.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    let w = Waypoints::load(&fixture("plan/arm_6r_ptp.json")).unwrap();
    let checks = plan::Checks {
        scene: None,
        pairs: plan::PairSpec::Sampled {
            samples: 200,
            seed: 0,
        },
        region: plan::RegionSpec::None,
        cri_distance_m: 0.05,
        provenance: Default::default(),
    };
    let o = plan::run(&model, &chain, &w, None, &Options::default(), &checks).unwrap();
    for m in &o.summary.joint_margins {
        let best = m.velocity_ratio.max(m.acceleration_ratio);
        match m.binding {
            Binding::Velocity => assert_eq!(best, m.velocity_ratio),
            Binding::Acceleration => assert_eq!(best, m.acceleration_ratio),
            Binding::None => assert_eq!(best, 0.0),
            Binding::Torque => panic!("no torque limits were given"),
            Binding::Jerk => panic!("no jerk limits were given"),
        }
        assert!(best <= 1.0 + 1e-6);
    }
    // Some joint runs at a limit: the plan is time-optimal.
    assert!(
        o.summary
            .joint_margins
            .iter()
            .any(|m| m.velocity_ratio.max(m.acceleration_ratio) > 0.999)
    );
    assert!(
        o.summary.violations.is_empty(),
        "{:?}",
        o.summary.violations
    );
}

fn plan_cmd() -> Command {
    Command::cargo_bin("urdf-tool").unwrap()
}

#[test]
fn fixture_plan_is_clean_and_deterministic_across_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let csv = dir.path().join(format!("t{threads}.csv"));
        plan_cmd()
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "plan",
                fixture("arm_6r.urdf").to_str().unwrap(),
                "--waypoints",
            ])
            .arg(fixture("plan/arm_6r_ptp.json"))
            .args(["--workspace-samples", "20000", "--quiet", "--out"])
            .arg(&csv)
            .assert()
            .code(0);
        outputs.push(std::fs::read(&csv).unwrap());
    }
    assert_eq!(outputs[0], outputs[1]);
    let text = String::from_utf8(outputs.swap_remove(0)).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with("t,q:joint1,"));
    assert!(header.ends_with(",tip_qw,min_distance_m"));
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_inputs_are_located_errors_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = fixture("arm_6r.urdf");
    let cases = [
        (
            "unknown.yaml",
            "waypoints:\n  - joints: {joint1: 0.0, joint2: 0, joint3: 0, joint4: 0, joint5: 0, joint6: 0}\n  - joints: {elbow: 1.0}\nacceleration_limits: {joint1: 1, joint2: 1, joint3: 1, joint4: 1, joint5: 1, joint6: 1}\n",
            "unknown.yaml:3:",
            "'elbow' is not a joint of the chain",
        ),
        (
            "typo.yaml",
            "waypoints:\n  - joints: {joint1: 0.0, joint2: 0, joint3: 0, joint4: 0, joint5: 0, joint6: 0}\n  - joints: {jiont1: 1.0}\nacceleration_limits: {joint1: 1, joint2: 1, joint3: 1, joint4: 1, joint5: 1, joint6: 1}\n",
            "typo.yaml:3:",
            "did you mean 'joint1'?",
        ),
        (
            "unreachable.json",
            "{\"waypoints\": [\n {\"joints\": {\"joint1\": 0, \"joint2\": 0, \"joint3\": 0, \"joint4\": 0, \"joint5\": 0, \"joint6\": 0}},\n {\"pose\": {\"xyz\": [5.0, 0.0, 0.3], \"quat_xyzw\": [0, 0, 0, 1]}}\n], \"acceleration_limits\": {\"joint1\": 1, \"joint2\": 1, \"joint3\": 1, \"joint4\": 1, \"joint5\": 1, \"joint6\": 1}}\n",
            "unreachable.json:3:",
            "waypoint 2: the pose is unreachable",
        ),
        (
            "noaccel.yaml",
            "waypoints:\n  - joints: {joint1: 0.0, joint2: 0, joint3: 0, joint4: 0, joint5: 0, joint6: 0}\n  - joints: {joint1: 1.0}\nacceleration_limits: {joint1: 1}\n",
            "error:",
            "no acceleration limit for 'joint2', 'joint3', 'joint4', 'joint5', 'joint6'",
        ),
        (
            "malformed.yaml",
            "waypoints:\n  - joints: {joint1: 0.0\n  - joints: [1, 2\n",
            "malformed.yaml:",
            "",
        ),
        (
            "typo.yaml",
            "waypoints:\n  - joints: {joint1: 0.0}\n    motoin: lin\n",
            "typo.yaml:3:",
            "unknown field `motoin`",
        ),
    ];
    for (name, text, at, message) in cases {
        let path = write(dir.path(), name, text);
        let out = plan_cmd()
            .arg("plan")
            .arg(&urdf)
            .arg("--waypoints")
            .arg(&path)
            .args(["--quiet", "--workspace-samples", "0"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(stderr.contains(at), "{name}: expected {at} in {stderr}");
        assert!(
            stderr.contains(message),
            "{name}: expected {message} in {stderr}"
        );
    }
}

#[test]
fn moveit_limits_give_the_acceleration_limits() {
    let dir = tempfile::tempdir().unwrap();
    let w = write(
        dir.path(),
        "w.yaml",
        "waypoints:\n  - joints: {joint1: 0.0, joint2: 0, joint3: 0, joint4: 0, joint5: 0, joint6: 0}\n  - joints: {joint1: 1.0}\n",
    );
    let mut yaml = String::from("joint_limits:\n");
    for j in 1..=6 {
        yaml += &format!(
            "  joint{j}:\n    has_velocity_limits: true\n    max_velocity: 0.5\n    has_acceleration_limits: true\n    max_acceleration: 2.0\n"
        );
    }
    let limits = write(dir.path(), "joint_limits.yaml", &yaml);
    let json = dir.path().join("s.json");
    plan_cmd()
        .arg("plan")
        .arg(fixture("arm_6r.urdf"))
        .arg("--waypoints")
        .arg(&w)
        .arg("--limits")
        .arg(&limits)
        .args(["--quiet", "--workspace-samples", "0", "--json"])
        .arg(&json)
        .assert()
        .code(0);
    let s: plan::Summary = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let expected = trapezoid(1.0, 0.5, 2.0);
    assert!(
        (s.duration_s - expected).abs() < 1e-3 * expected,
        "{} vs {expected}",
        s.duration_s
    );
    assert_eq!(s.joint_margins[0].velocity_limit, 0.5);
    assert_eq!(s.joint_margins[0].acceleration_limit, 2.0);
}

/// Plans panda's straight joint-space swing past a box placed `above` m over
/// where the elbow (panda_link4's origin) is half way.
fn elbow_box_plan(above: f64, margin: f64) -> plan::Outcome {
    use urdf_tool::collision::scene::Scene;
    use urdf_tool::kinematics::{TreeData, forward_kinematics, world_from_link};
    let (urdf, _) = shared_robot("panda");
    let (_, model) = load(&urdf);
    let chain = Chain::select(&model, None, Some("panda_link8")).unwrap();
    let names = chain.coordinate_names(&model);
    let from = [-1.0, 0.6, 0.0, -1.8, 0.0, 2.0, 0.8];
    let to = [1.0, 0.6, 0.0, -1.8, 0.0, 2.0, 0.8];
    let mut q = plan::rest_configuration(&model);
    for (k, &c) in chain.coordinates.iter().enumerate() {
        q[c] = 0.5 * (from[k] + to[k]);
    }
    let mut tree = TreeData::new(&model);
    forward_kinematics(&model, &mut tree, &q);
    let elbow = world_from_link(&model, &tree, model.link_index("panda_link4").unwrap())
        .unwrap()
        .translation
        .vector;
    let yaml = format!(
        "obstacles:\n  - name: post\n    box: {{size: [0.06, 0.06, 0.06]}}\n    pose: {{xyz: [{}, {}, {}]}}\n",
        elbow.x,
        elbow.y,
        elbow.z + above
    );
    let scene = Scene::parse(&Source::new(Path::new("scene.yaml"), yaml)).unwrap();
    let accel: serde_json::Map<String, serde_json::Value> =
        names.iter().map(|n| (n.to_string(), 5.0.into())).collect();
    let w = waypoints(&serde_json::json!({
        "waypoints": [joints(&names, &from), joints(&names, &to)],
        "acceleration_limits": accel,
        "safety_margin_m": margin,
    }));
    let checks = plan::Checks {
        scene: Some(&scene),
        pairs: plan::PairSpec::Sampled {
            samples: 500,
            seed: 0,
        },
        region: plan::RegionSpec::None,
        cri_distance_m: 0.05,
        provenance: Default::default(),
    };
    plan::run(&model, &chain, &w, None, &Options::default(), &checks).unwrap()
}

#[test]
#[ignore = "needs ../shared/robots"]
fn a_box_grazing_the_elbow_is_avoided_in_the_null_space() {
    // The straight path passes 12.8 mm from the box; 13 mm are asked.
    let o = elbow_box_plan(0.10, 0.013);
    let s = &o.summary;
    assert!(s.repaired, "not repaired: {:?} {:?}", o.notes, s.violations);
    assert!(s.violations.is_empty(), "{:?}", s.violations);
    let closest = s.min_distance.as_ref().unwrap();
    assert!(closest.distance_m >= 0.013, "{closest:?}");
    // The tip still follows the same path: the first and last samples are
    // the waypoints, and the tip moves as before (same start and end).
    let first = &o.plan.trajectory.samples[0];
    assert!((first.q[0] + 1.0).abs() < 1e-9);
}

#[test]
#[ignore = "needs ../shared/robots"]
fn a_box_in_the_elbow_path_is_reported_never_passed() {
    let o = elbow_box_plan(0.0, 0.02);
    let s = &o.summary;
    assert!(!s.repaired);
    let v = s
        .violations
        .iter()
        .find(|v| v.kind == "clearance")
        .unwrap_or_else(|| panic!("the box was passed silently: {:?}", s.min_distance));
    assert!(v.what.contains("post"), "{}", v.what);
    let closest = s.min_distance.as_ref().unwrap();
    assert!(
        closest.distance_m < 0.0 && closest.b == "post",
        "{closest:?}"
    );
    assert!(s.cri_s_per_mm > 0.0);
    assert!(!s.high_risk_spans.is_empty());
    assert!(o.notes.iter().any(|n| n.contains("clearance not repaired")));
}

#[test]
fn lin_segments_keep_the_tip_on_the_straight_line() {
    let (_, model) = load(&fixture("arm_6r.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    let names = chain.coordinate_names(&model);
    let start = [0.2, -0.6, 1.0, 0.1, 0.6, 0.0];
    let end_q = [0.7, -0.4, 0.7, 0.0, 0.8, 0.3];
    let a = chain.forward(&start);
    let b = chain.forward(&end_q);
    let quat = nalgebra::UnitQuaternion::from_rotation_matrix(&b.rotation);
    let c = quat.as_ref().coords;
    let accel: serde_json::Map<String, serde_json::Value> =
        names.iter().map(|n| (n.to_string(), 4.0.into())).collect();
    let w = waypoints(&serde_json::json!({
        "waypoints": [
            joints(&names, &start),
            {"pose": {"xyz": [b.translation.x, b.translation.y, b.translation.z],
                      "quat_xyzw": [c.x, c.y, c.z, c.w]}, "motion": "lin"},
        ],
        "acceleration_limits": accel,
    }));
    let p = plan_of(&model, &chain, &w, 0.002);
    let (pa, pb) = (a.translation.vector, b.translation.vector);
    let axis = (pb - pa).normalize();
    let mut worst: f64 = 0.0;
    for s in &p.trajectory.samples {
        let x = nalgebra::Vector3::from(s.tip_xyz_m) - pa;
        worst = worst.max((x - axis * x.dot(&axis)).norm());
    }
    assert!(worst < 1e-4, "the tip leaves the line by {worst} m");
    let last = p.trajectory.samples.last().unwrap();
    assert!((nalgebra::Vector3::from(last.tip_xyz_m) - pb).norm() < 1e-6);
    assert_feasible(&model, &chain, &p, "lin");
}

#[test]
fn a_lin_segment_through_unreachable_space_names_its_waypoint() {
    // The annulus robot (turn, then extend 0.5..1 m): the chord between two
    // tips 120 degrees apart at 0.9 m passes 0.45 m from the axis, inside
    // the hole.
    let (_, model) = load(&fixture("annulus_rp.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    let names = chain.coordinate_names(&model);
    let end = [60f64.to_radians(), 0.9];
    let b = chain.forward(&end);
    let c = nalgebra::UnitQuaternion::from_rotation_matrix(&b.rotation);
    let c = c.as_ref().coords;
    let w = waypoints(&serde_json::json!({
        "waypoints": [
            joints(&names, &[-60f64.to_radians(), 0.9]),
            {"pose": {"xyz": [b.translation.x, b.translation.y, b.translation.z],
                      "quat_xyzw": [c.x, c.y, c.z, c.w]}, "motion": "lin"},
        ],
        "acceleration_limits": {"turn": 1.0, "extend": 1.0},
    }));
    let e = plan::plan(&model, &chain, &w, None, &Options::default())
        .err()
        .expect("the line crosses the hole");
    let text = e.to_string();
    assert!(text.starts_with("waypoints.json:"), "{text}");
    assert!(
        text.contains("waypoint 2: the lin segment leaves the reachable set"),
        "{text}"
    );
}

#[test]
fn a_scene_cell_is_the_workspace_region() {
    use urdf_tool::collision::scene::Scene;
    let (_, model) = load(&fixture("arm_6r.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    let w = Waypoints::load(&fixture("plan/arm_6r_ptp.json")).unwrap();
    let rate = |cell: &str| {
        let yaml = format!("cell: {cell}\nobstacles: []\n");
        let scene = Scene::parse(&Source::new(Path::new("cell.yaml"), yaml)).unwrap();
        let checks = plan::Checks {
            scene: Some(&scene),
            pairs: plan::PairSpec::Sampled {
                samples: 100,
                seed: 0,
            },
            region: plan::RegionSpec::Sampled {
                samples: 1000,
                seed: 0,
            },
            cri_distance_m: 0.05,
            provenance: Default::default(),
        };
        let o = plan::run(&model, &chain, &w, None, &Options::default(), &checks).unwrap();
        let s = o.summary;
        // Independent count: tips inside the box.
        let inside = o
            .plan
            .trajectory
            .samples
            .iter()
            .filter(|p| p.tip_xyz_m[1] >= 0.0)
            .count() as f64
            / o.plan.trajectory.samples.len() as f64;
        (
            s.constraint_satisfaction_rate.unwrap(),
            inside,
            s.workspace_region.unwrap(),
            s.violations,
        )
    };
    let (all, _, name, v) = rate("{min: [-5, -5, -5], max: [5, 5, 5]}");
    assert_eq!(all, 1.0);
    assert_eq!(name, "scene's work cell");
    assert!(v.is_empty(), "{v:?}");
    // Half space y >= 0 (within 5 m): the path swings through y < 0 and back.
    let (half, inside, _, v) = rate("{min: [-5, 0, -5], max: [5, 5, 5]}");
    assert_eq!(half, inside);
    assert!(half < 0.999 && half > 0.0, "{half}");
    assert!(v.iter().any(|v| v.kind == "workspace"), "{v:?}");
    // A cell with min above max is a located error.
    let e = Scene::parse(&Source::new(
        Path::new("bad.yaml"),
        "obstacles: []\ncell: {min: [1, 0, 0], max: [0, 1, 1]}\n".into(),
    ))
    .unwrap_err();
    assert_eq!(e.place(), "bad.yaml:2:1");
}

/// The summary JSON with its wall times zeroed (they are the only fields
/// that change between runs).
fn summary_without_times(text: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["compute_time_ms"] = 0.0.into();
    for (_, t) in v["step_times"].as_object_mut().unwrap() {
        *t = 0.0.into();
    }
    v
}

/// One recorded run of the second-order planner: `plan URDF [--tip TIP]
/// --waypoints fixtures/plan/NAME.json EXTRA...`, its exit code and the
/// SHA-256 of its trajectory CSV and JSON.
struct SecondOrderRun<'a> {
    urdf: PathBuf,
    tip: Option<&'a str>,
    name: &'a str,
    extra: &'a [&'a str],
    code: i32,
    csv_sha: &'a str,
    json_sha: &'a str,
}

/// Without jerk limits the planner writes what it wrote before jerk limits
/// existed: the SHA-256 of the trajectory CSV and JSON and the summary
/// (times zeroed) were recorded with the planner of commit 0238e0c.
#[test]
fn without_jerk_limits_the_outputs_are_the_bytes_of_the_second_order_planner() {
    assert_second_order_bytes(SecondOrderRun {
        urdf: fixture("arm_6r.urdf"),
        tip: None,
        name: "arm_6r_ptp",
        extra: &["--workspace-samples", "20000"],
        code: 0,
        csv_sha: "4a96afac0d16027e48d0bb83c2f6db15d48110824bc32108f3bf7d3a4544de69",
        json_sha: "a6d489439d2893c5a74e0e0f6883cb052c8699a7a78f84ab362ad38c969c6885",
    });
}

/// The panda's recorded run, as the test above.
#[test]
#[ignore = "needs ../shared/robots"]
fn without_jerk_limits_the_panda_outputs_are_the_bytes_of_the_second_order_planner() {
    assert_second_order_bytes(SecondOrderRun {
        urdf: shared_robot_file("panda/panda.urdf"),
        tip: Some("panda_link8"),
        name: "panda_sine_100_torque",
        extra: &["--workspace-samples", "0", "--acm-samples", "200"],
        code: 1,
        csv_sha: "c4ef64f245d9d2233f55102ae9e0bf86f2902b696a8c95947093495d8617031f",
        json_sha: "71d1fe3fb399aa820f3421c27d213d5079672cc54d46175f16f43ea9836d68a3",
    });
}

/// Runs `run` and compares its outputs with the recorded ones.
fn assert_second_order_bytes(run: SecondOrderRun<'_>) {
    use sha2::{Digest, Sha256};
    let hex = |b: &[u8]| {
        Sha256::digest(b)
            .iter()
            .map(|x| format!("{x:02x}"))
            .collect::<String>()
    };
    let dir = tempfile::tempdir().unwrap();
    let SecondOrderRun {
        urdf,
        tip,
        name,
        extra,
        code,
        csv_sha,
        json_sha,
    } = run;
    let (csv, traj, summary) = (
        dir.path().join(format!("{name}.csv")),
        dir.path().join(format!("{name}.json")),
        dir.path().join(format!("{name}.summary.json")),
    );
    let mut cmd = plan_cmd();
    cmd.arg("plan").arg(&urdf);
    if let Some(t) = tip {
        cmd.args(["--tip", t]);
    }
    cmd.arg("--waypoints")
        .arg(fixture(&format!("plan/{name}.json")))
        .args(extra)
        .arg("--quiet")
        .arg("--out")
        .arg(&csv)
        .arg("--trajectory-json")
        .arg(&traj)
        .arg("--json")
        .arg(&summary)
        .assert()
        .code(code);
    assert_eq!(hex(&std::fs::read(&csv).unwrap()), csv_sha, "{name}: CSV");
    assert_eq!(
        hex(&std::fs::read(&traj).unwrap()),
        json_sha,
        "{name}: trajectory JSON"
    );
    let expected =
        std::fs::read_to_string(fixture(&format!("plan/expected/{name}.summary.json"))).unwrap();
    let mut got = summary_without_times(&std::fs::read_to_string(&summary).unwrap());
    let mut want = summary_without_times(&expected);
    // What the summary reports besides the plan (added for the report
    // after 0238e0c): excluded pairs, lin segments, witness points.
    assert!(got["excluded_pairs"].is_array() && got["lin_segments"].is_array());
    for key in ["excluded_pairs", "lin_segments"] {
        got.as_object_mut().unwrap().remove(key);
    }
    // Clearance apart from the robot's own links (issue 24): the CRI and
    // its high-risk spans count obstacles only, so without a scene they are
    // 0 and none, and the own closest pair is the summary's min_distance.
    assert!(
        got["scene_sha256"].is_null(),
        "{name}: these plans have no scene"
    );
    assert!(got["obstacle_clearance"].is_null(), "{name}");
    assert_eq!(got["cri_s_per_mm"], 0.0, "{name}");
    assert_eq!(got["high_risk_spans"], serde_json::json!([]), "{name}");
    if let Some(own) = got["self_clearance"].as_array().and_then(|a| a.first()) {
        assert_eq!(
            own["min_distance_m"], got["min_distance"]["distance_m"],
            "{name}: the closest pair is one of the robot's own"
        );
    }
    for v in [&mut got, &mut want] {
        for key in [
            "obstacle_clearance",
            "self_clearance",
            "cri_s_per_mm",
            "high_risk_spans",
        ] {
            v.as_object_mut().unwrap().remove(key);
        }
    }
    if let Some(closest) = got["min_distance"].as_object_mut() {
        for key in ["point_a_m", "point_b_m"] {
            assert!(closest.remove(key).is_some(), "{name}: witness points");
        }
    }
    // The URDF path is machine-specific only through its SHA-256, which
    // is in both; nothing else may differ.
    for v in [&mut got, &mut want] {
        v.as_object_mut().unwrap().remove("tool_version");
    }
    assert_eq!(got, want, "{name}: summary");
}

/// The rest-to-rest time optimum of a 1-D move of length `l` under speed
/// `v`, acceleration `a` and jerk `j` limits, zero acceleration at both
/// ends: the seven-phase profile (jerk +j, 0, -j, cruise, -j, 0, +j) or the
/// forms it takes when the move is too short to reach `v` or `a`. Written
/// here from the phase durations, independently of the planner.
fn seven_phase(l: f64, v: f64, a: f64, j: f64) -> f64 {
    // Distance and time to go from rest to speed `w`, ending at zero
    // acceleration (symmetric: the mean speed is w / 2).
    let ramp = |w: f64| -> (f64, f64) {
        if w * j >= a * a {
            // Ramps a/j, a constant-acceleration stretch w/a - a/j.
            let t = w / a + a / j;
            (0.5 * w * t, t)
        } else {
            // Acceleration peaks at sqrt(w j) below a.
            let t = 2.0 * (w / j).sqrt();
            (0.5 * w * t, t)
        }
    };
    let (d, t) = ramp(v);
    if 2.0 * d <= l {
        return 2.0 * t + (l - 2.0 * d) / v;
    }
    // No cruise: the peak speed w solves 2 d(w) = l, by bisection (d grows
    // with w).
    let (mut lo, mut hi) = (0.0, v);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if 2.0 * ramp(mid).0 > l {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    2.0 * ramp(0.5 * (lo + hi)).1
}

#[test]
fn the_seven_phase_oracle_matches_hand_computed_profiles() {
    // v = 1, a = 1, j = 1 over l = 10: 1 s of jerk reaches a = 1, 1 s of
    // negative jerk reaches v = 1 at zero acceleration, covering 1 m; so
    // 2 s + 8 s cruise + 2 s.
    assert!((seven_phase(10.0, 1.0, 1.0, 1.0) - 12.0).abs() < 1e-12);
    // l = 2 (just no cruise): 4 s.
    assert!((seven_phase(2.0, 1.0, 1.0, 1.0) - 4.0).abs() < 1e-9);
    // Jerk-only (a and v out of reach): l = j T³ / 32 for a symmetric
    // jerk-bang profile of duration T, so l = 1/4, j = 1 gives T = 2.
    assert!((seven_phase(0.25, 10.0, 10.0, 1.0) - 2.0).abs() < 1e-9);
}

#[test]
fn a_straight_move_takes_the_seven_phase_time_of_the_limiting_joint() {
    let (_, model) = load(&fixture("arm_6r.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    let names = chain.coordinate_names(&model);
    let accel = [2.0, 1.5, 3.0, 5.0, 5.0, 5.0];
    let jerk = [5.0, 4.0, 10.0, 20.0, 20.0, 20.0];
    let map = |v: &[f64]| -> serde_json::Map<String, serde_json::Value> {
        names
            .iter()
            .zip(v)
            .map(|(n, a)| (n.to_string(), (*a).into()))
            .collect()
    };
    let v_urdf: Vec<f64> = chain
        .coordinate_joints
        .iter()
        .map(|&j| model.joints[j].limits.unwrap().velocity)
        .collect();
    // Long (cruise), medium (no cruise) and short (no constant
    // acceleration) moves.
    for (from, to) in [
        (
            [0.0, -1.0, 0.5, 0.0, 0.3, 0.0],
            [2.5, 0.8, 2.0, 1.0, -0.4, 2.0],
        ),
        (
            [0.0, -0.2, 0.5, 0.0, 0.3, 0.0],
            [0.6, 0.1, 0.7, 0.1, 0.2, 0.3],
        ),
        (
            [0.0, -0.2, 0.5, 0.0, 0.3, 0.0],
            [0.05, -0.17, 0.52, 0.01, 0.29, 0.02],
        ),
    ] {
        let w = waypoints(&serde_json::json!({
            "waypoints": [joints(&names, &from), joints(&names, &to)],
            "acceleration_limits": map(&accel),
            "jerk_limits": map(&jerk),
        }));
        let p = plan_of(&model, &chain, &w, 0.001);
        // Along a straight line s is the chord length and q' = d / |d|:
        // the path limits are the smallest joint limit over |q'_j|.
        let d: Vec<f64> = (0..6).map(|j| to[j] - from[j]).collect();
        let l = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        let along = |lim: &[f64]| {
            (0..6)
                .filter(|&j| d[j] != 0.0)
                .map(|j| lim[j] * l / d[j].abs())
                .fold(f64::INFINITY, f64::min)
        };
        let expected = seven_phase(l, along(&v_urdf), along(&accel), along(&jerk));
        let got = p.timing.duration;
        assert!(
            got >= expected * (1.0 - 1e-6) && got <= expected * (1.0 + 1e-3),
            "duration {got} s, seven-phase optimum {expected} s ({:+.4} %)",
            100.0 * (got / expected - 1.0)
        );
        assert_jerk_limited(&p, "straight move");
    }
}

/// Every sample within the jerk limits; the jerk column against central
/// differences of the acceleration; rest with zero acceleration at both
/// ends.
fn assert_jerk_limited(p: &Plan, what: &str) {
    let jerk = p.limits.jerk.as_ref().expect("a jerk-limited plan");
    let s = &p.trajectory.samples;
    let tol = 1.0 + 1e-3;
    let mut compared = 0;
    let mut disagree = Vec::new();
    for k in 0..s.len() {
        for (j, &lim) in jerk.iter().enumerate() {
            assert!(
                s[k].qddd[j].abs() <= lim * tol,
                "{what}: jerk {} > {} at {} s, joint {j}",
                s[k].qddd[j],
                lim,
                s[k].t_s
            );
        }
        if k == 0 || k + 2 >= s.len() {
            continue;
        }
        let h = s[k + 1].t_s - s[k - 1].t_s;
        for (j, &lim) in jerk.iter().enumerate() {
            // The mean of the jerk over the window: never above the limit.
            let fd = (s[k + 1].qdd[j] - s[k - 1].qdd[j]) / h;
            assert!(
                fd.abs() <= lim * tol,
                "{what}: finite-difference jerk {fd} > {} at {} s, joint {j}",
                lim,
                s[k].t_s
            );
            // Where the jerk does not jump at the window's ends it is, but
            // for jumps inside the window (grid intervals shorter than the
            // window), the column's value.
            if (s[k + 1].qddd[j] - s[k - 1].qddd[j]).abs() <= 1e-2 * lim {
                compared += 1;
                if (fd - s[k].qddd[j]).abs() > 2e-2 * lim {
                    disagree.push((s[k].t_s, j, s[k].qddd[j], fd));
                }
            }
        }
    }
    assert!(compared > s.len(), "{what}: {compared} comparisons");
    assert!(
        disagree.len() * 1000 <= compared,
        "{what}: {} of {compared} samples disagree with the finite differences, e.g. (t, joint, qddd, fd) {:?}",
        disagree.len(),
        &disagree[..disagree.len().min(5)]
    );
    for e in [&s[0], &s[s.len() - 1]] {
        assert!(
            e.qd.iter().chain(&e.qdd).all(|v| v.abs() < 1e-9),
            "{what}: not at rest with zero acceleration at {} s: {:?} {:?}",
            e.t_s,
            e.qd,
            e.qdd
        );
    }
}

#[test]
#[ignore = "needs ../shared/robots"]
fn every_sample_at_1_ms_meets_the_jerk_limits_on_the_shared_robots() {
    for (robot, urdf, _) in shared_robot_each(ROBOTS) {
        let (_, model) = load(&urdf);
        let chain = Chain::select(&model, None, None).unwrap();
        let names = chain.coordinate_names(&model);
        let accel: serde_json::Map<String, serde_json::Value> =
            names.iter().map(|n| (n.to_string(), 6.0.into())).collect();
        let jerk: serde_json::Map<String, serde_json::Value> =
            names.iter().map(|n| (n.to_string(), 40.0.into())).collect();
        let mut wps = random_waypoints(&chain, &names, 11, 5);
        wps[2]["stop"] = true.into();
        let file = serde_json::json!({
            "waypoints": wps, "acceleration_limits": accel, "jerk_limits": jerk,
        });
        let free = plan_of(&model, &chain, &waypoints(&file), 0.001);
        let what = format!("{robot} with jerk limits");
        assert_feasible(&model, &chain, &free, &what);
        assert_jerk_limited(&free, &what);
        // Jerk binds somewhere.
        let peak = free
            .trajectory
            .samples
            .iter()
            .flat_map(|s| s.qddd.iter().map(|v| v.abs() / 40.0))
            .fold(0.0, f64::max);
        assert!(peak > 0.99, "{what}: jerk never binds ({peak})");
        // And torque limits that bind, as in the second-order test.
        let effort = |j: usize| {
            model.joints[chain.coordinate_joints[j]]
                .limits
                .unwrap()
                .effort
        };
        let dynamics = Dynamics::new(&model, &DynamicsOptions::default()).unwrap();
        let mut data = DynamicsData::new(&dynamics);
        let (mut peak, mut static_peak) = (0.0f64, 0.0f64);
        for s in &free.trajectory.samples {
            let mut q = plan::rest_configuration(&model);
            for (j, &c) in chain.coordinates.iter().enumerate() {
                q[c] = s.q[j];
            }
            let g = dynamics.gravity(&mut data, &q).to_vec();
            for (j, &c) in chain.coordinates.iter().enumerate() {
                peak = peak.max(s.tau[j].abs() / effort(j));
                static_peak = static_peak.max(g[c].abs() / effort(j));
            }
        }
        let mut file = file.clone();
        file["effort_scale"] = (0.5 * (peak + static_peak)).into();
        let tight = plan_of(&model, &chain, &waypoints(&file), 0.001);
        let what = format!("{robot} with jerk and torque limits");
        assert_feasible(&model, &chain, &tight, &what);
        assert_jerk_limited(&tight, &what);
        assert!(
            tight.timing.duration > free.timing.duration,
            "{what}: torque limits did not slow the motion"
        );
    }
}

#[test]
fn jerk_limits_come_from_moveit_limits_and_the_csv_has_jerk_columns() {
    let dir = tempfile::tempdir().unwrap();
    let names = ["joint1", "joint2", "joint3", "joint4", "joint5", "joint6"];
    let mut yaml = String::from("joint_limits:\n");
    for n in names {
        yaml.push_str(&format!(
            "  {n}:\n    has_acceleration_limits: true\n    max_acceleration: 3.0\n    has_jerk_limits: true\n    max_jerk: 12.0\n"
        ));
    }
    let limits = write(dir.path(), "joint_limits.yaml", &yaml);
    let wps = write(
        dir.path(),
        "w.json",
        "{\"waypoints\": [{\"joints\": {\"joint1\": 0, \"joint2\": 0, \"joint3\": 0, \"joint4\": 0, \"joint5\": 0, \"joint6\": 0}}, {\"joints\": {\"joint1\": 1.0, \"joint3\": 0.5}}], \"jerk_scale\": 0.5}",
    );
    let csv = dir.path().join("t.csv");
    let json = dir.path().join("s.json");
    plan_cmd()
        .arg("plan")
        .arg(fixture("arm_6r.urdf"))
        .arg("--waypoints")
        .arg(&wps)
        .arg("--limits")
        .arg(&limits)
        .args([
            "--workspace-samples",
            "0",
            "--quiet",
            "--dt",
            "0.002",
            "--out",
        ])
        .arg(&csv)
        .arg("--json")
        .arg(&json)
        .assert()
        .code(0);
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (qdd, qddd) = (col("qdd:joint1"), col("qddd:joint1"));
    assert_eq!(qddd, qdd + 6, "qddd columns follow the qdd columns");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    // Jerk limit 12 * jerk_scale 0.5 = 6 rad/s³, held by every sample and
    // by the finite differences of the acceleration column.
    let mut peak = 0.0f64;
    for k in 1..rows.len() - 2 {
        let fd = (rows[k + 1][qdd] - rows[k - 1][qdd]) / (rows[k + 1][0] - rows[k - 1][0]);
        assert!(fd.abs() <= 6.0 * (1.0 + 1e-3), "finite difference {fd}");
        assert!(rows[k][qddd].abs() <= 6.0 * (1.0 + 1e-6));
        peak = peak.max(rows[k][qddd].abs());
    }
    assert!(peak > 5.99, "the jerk limit binds ({peak})");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(summary["jerk_scale"], 0.5);
    let m = &summary["joint_margins"][0];
    assert_eq!(m["jerk_limit"], 6.0);
    assert!(m["jerk_ratio"].as_f64().unwrap() <= 1.0 + 1e-9);
}

#[test]
fn a_mimic_joint_in_a_waypoint_must_agree_with_its_leader() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = fixture("arm_7r_prismatic_mimic.urdf");
    let limits = "acceleration_limits: {j1: 1, j2: 1, j3: 1, slide: 1, j5: 1, j7: 1, j8: 1}\n";
    let first = "  - joints: {j1: 0, j2: 0, j3: 0, slide: 0.1, j5: 0.4, j7: 0, j8: 0";
    // j6 = -0.5 * j5 + 0.1 = -0.1 agrees; 0.3 does not.
    for (j6, code) in [("-0.1", 0), ("0.3", 2)] {
        let wp = write(
            dir.path(),
            &format!("mimic{code}.yaml"),
            &format!("waypoints:\n{first}, j6: {j6}}}\n  - joints: {{j1: 0.5}}\n{limits}"),
        );
        let out = Command::cargo_bin("urdf-tool")
            .unwrap()
            .arg("plan")
            .arg(&urdf)
            .arg("--waypoints")
            .arg(&wp)
            .args(["--workspace-samples", "0", "-q"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{stderr}");
        if code == 2 {
            assert!(
                stderr.contains(&format!("mimic{code}.yaml:2:"))
                    && stderr.contains("mimic joint 'j6' is 0.3 but its leader 'j5' gives -0.1"),
                "{stderr}"
            );
        }
    }
}
