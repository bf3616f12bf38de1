//! RNEA, gravity and the mass matrix against Pinocchio's numbers in
//! `../shared/robots/*/oracle.json`, and the algorithms against each other.

use nalgebra::DMatrix;
use urdf_tool::dynamics::{Dynamics, DynamicsData, DynamicsOptions};
use urdf_tool::model::Model;
use urdf_tool::rng::Rng;

use crate::common::{self, f64s, matrix};

fn max_abs(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The independent coordinates of an oracle vector over all joints.
fn independent(model: &Model, names: &[String], all: &[f64]) -> Vec<f64> {
    model
        .coordinates
        .iter()
        .map(|&j| {
            all[names
                .iter()
                .position(|n| *n == model.joints[j].name)
                .unwrap()]
        })
        .collect()
}

#[test]
#[ignore = "needs ../shared/robots"]
fn rnea_gravity_and_mass_matrix_match_pinocchio_on_every_shared_robot() {
    for (name, urdf, oracle) in common::shared_robot_each(common::ROBOTS) {
        let (_, model) = common::load(&urdf);
        let names = common::oracle_joint_names(&oracle, &model, name);
        let dynamics = Dynamics::new(&model, &DynamicsOptions::default()).unwrap();
        let mut data = DynamicsData::new(&dynamics);
        let zero = vec![0.0; dynamics.nv];
        let (mut g_err, mut tau_err, mut m_rel, mut m_abs, mut reduced_err) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut reduced_checked = 0;
        let mut rest_err = 0.0f64;
        for sample in oracle["samples"].as_array().unwrap() {
            let q = f64s(&sample["q"]);
            let v = f64s(&sample["v"]);
            let a = f64s(&sample["a"]);
            let g = dynamics.rnea_joints(&mut data, &q, &zero, &zero).to_vec();
            g_err = g_err.max(max_abs(&g, &f64s(&sample["gravity"])));
            // The gravity pass at rest against RNEA with zero rates.
            let qi = independent(&model, &names, &q);
            let rest = vec![0.0; model.nq()];
            let slow = dynamics.rnea(&mut data, &qi, &rest, &rest).to_vec();
            let fast = dynamics.gravity(&mut data, &qi).to_vec();
            rest_err = rest_err.max(max_abs(&fast, &slow));
            let tau = dynamics.rnea_joints(&mut data, &q, &v, &a).to_vec();
            tau_err = tau_err.max(max_abs(&tau, &f64s(&sample["tau"])));
            let expected_m = matrix(&sample["mass_matrix"]);
            let scale = expected_m
                .iter()
                .flatten()
                .map(|x| x.abs())
                .fold(0.0, f64::max);
            let m = dynamics.mass_matrix_joints(&mut data, &q);
            for (r, row) in expected_m.iter().enumerate() {
                for (c, e) in row.iter().enumerate() {
                    m_abs = m_abs.max((m[(r, c)] - e).abs());
                    m_rel = m_rel.max((m[(r, c)] - e).abs() / scale);
                }
            }
            // Mimic robots: forces over the independent joints.
            if let Some(expected) = sample.get("gravity_reduced") {
                let qi = independent(&model, &names, &q);
                let vi = independent(&model, &names, &v);
                let ai = independent(&model, &names, &a);
                let gr = dynamics.gravity(&mut data, &qi).to_vec();
                reduced_err = reduced_err.max(max_abs(&gr, &f64s(expected)));
                let tr = dynamics.rnea(&mut data, &qi, &vi, &ai).to_vec();
                reduced_err = reduced_err.max(max_abs(&tr, &f64s(&sample["tau_reduced"])));
                reduced_checked += 1;
            }
        }
        eprintln!(
            "{name}: max |g| error {g_err:e} N·m, max |tau| error {tau_err:e} N·m, max M error {m_abs:e} ({m_rel:e} relative to max |M|), reduced forces error {reduced_err:e} N·m over {reduced_checked} samples"
        );
        assert!(g_err < 1e-8, "{name}: gravity error {g_err:e}");
        assert!(tau_err < 1e-8, "{name}: tau error {tau_err:e}");
        assert!(m_rel < 1e-9, "{name}: mass matrix error {m_rel:e}");
        assert!(reduced_err < 1e-8, "{name}: reduced error {reduced_err:e}");
        assert!(
            rest_err < 1e-12,
            "{name}: gravity() differs from rnea() at rest by {rest_err:e}"
        );
        if name == "panda" {
            assert_eq!(reduced_checked, oracle["samples"].as_array().unwrap().len());
        }
    }
}

/// Random (q, qd, qdd) over the coordinates of a model, within the sampling ranges.
fn random_state(model: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let q = model
        .coordinates
        .iter()
        .map(|&j| {
            let (lo, hi) = model.joints[j].sampling_range();
            rng.uniform(lo, hi)
        })
        .collect();
    let qd = (0..model.nq()).map(|_| rng.uniform(-2.0, 2.0)).collect();
    let qdd = (0..model.nq()).map(|_| rng.uniform(-5.0, 5.0)).collect();
    (q, qd, qdd)
}

/// M(q) is symmetric positive definite, and RNEA = M qdd + C qd + g with
/// C qd + g = RNEA(q, qd, 0), over independent coordinates (mimic reduced).
#[test]
fn mass_matrix_is_spd_and_consistent_with_rnea() {
    for name in ["arm_6r", "arm_7r_prismatic_mimic"] {
        let (_, model) = common::load(&common::fixture(&format!("{name}.urdf")));
        assert_mass_matrix_is_spd_and_consistent_with_rnea(name, &model);
    }
}

#[test]
#[ignore = "needs ../shared/robots"]
fn mass_matrix_is_spd_and_consistent_with_rnea_on_every_shared_robot() {
    for (name, urdf, _) in common::shared_robot_each(common::ROBOTS) {
        let (_, model) = common::load(&urdf);
        assert_mass_matrix_is_spd_and_consistent_with_rnea(name, &model);
    }
}

/// The checks of the two tests above, on one model.
fn assert_mass_matrix_is_spd_and_consistent_with_rnea(name: &str, model: &Model) {
    let dynamics = Dynamics::new(model, &DynamicsOptions::default()).unwrap();
    let mut data = DynamicsData::new(&dynamics);
    for i in 0..50 {
        let mut rng = Rng::stream(5, i);
        let (q, qd, qdd) = random_state(model, &mut rng);
        let tau = dynamics.rnea(&mut data, &q, &qd, &qdd).to_vec();
        let bias = dynamics
            .rnea(&mut data, &q, &qd, &vec![0.0; model.nq()])
            .to_vec();
        let m: DMatrix<f64> = dynamics.mass_matrix(&mut data, &q).clone();
        let scale = m.abs().max().max(1e-12);
        assert!(
            (&m - m.transpose()).abs().max() <= 1e-12 * scale,
            "{name}: M not symmetric"
        );
        let eigen = m.clone().symmetric_eigen();
        assert!(
            eigen.eigenvalues.min() > 0.0,
            "{name}: M not positive definite: {}",
            eigen.eigenvalues
        );
        let mqdd = &m * nalgebra::DVector::from_column_slice(&qdd);
        for k in 0..model.nq() {
            let expected = mqdd[k] + bias[k];
            assert!(
                (tau[k] - expected).abs() <= 1e-9 * (1.0 + tau[k].abs()),
                "{name}: coordinate {k}: rnea {} vs M qdd + C qd + g {expected}",
                tau[k]
            );
        }
        // Columns of M are RNEA with a unit acceleration and no gravity
        // or velocity.
        let no_gravity = Dynamics::new(
            model,
            &DynamicsOptions {
                gravity: nalgebra::Vector3::zeros(),
                payload: None,
            },
        )
        .unwrap();
        let mut e = vec![0.0; model.nq()];
        let zero = vec![0.0; model.nq()];
        for c in 0..model.nq() {
            e.fill(0.0);
            e[c] = 1.0;
            let column = no_gravity.rnea(&mut data, &q, &zero, &e).to_vec();
            for r in 0..model.nq() {
                assert!(
                    (column[r] - m[(r, c)]).abs() <= 1e-10 * scale,
                    "{name}: M column {c}"
                );
            }
        }
    }
}

/// A payload adds J_p^T (-m g) to the gravity torques, J_p the linear
/// Jacobian of the payload's centre of mass.
#[test]
fn payload_adds_the_jacobian_transpose_of_its_weight() {
    use urdf_tool::dynamics::Payload;
    use urdf_tool::kinematics::{Chain, ChainData};
    let (_, model) = common::load(&common::fixture("arm_6r.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    let com = nalgebra::Vector3::new(0.02, -0.03, 0.1);
    let mass = 2.5;
    let payload = Payload {
        link: chain.tip_link,
        mass,
        com,
        inertia: nalgebra::Matrix3::from_diagonal_element(0.01),
    };
    let options = DynamicsOptions::default();
    let bare = Dynamics::new(&model, &options).unwrap();
    let loaded = Dynamics::new(
        &model,
        &DynamicsOptions {
            payload: Some(payload),
            ..options.clone()
        },
    )
    .unwrap();
    let mut data = DynamicsData::new(&bare);
    let mut chain_data = ChainData::new(&chain);
    let mut jac = nalgebra::Matrix6xX::zeros(chain.dof());
    for i in 0..20 {
        let (q, _, _) = random_state(&model, &mut Rng::stream(9, i));
        let without = bare.gravity(&mut data, &q).to_vec();
        let with = loaded.gravity(&mut data, &q).to_vec();
        let chain_q: Vec<f64> = chain.coordinates.iter().map(|&k| q[k]).collect();
        let base_from_tip = chain.jacobian(&mut chain_data, &chain_q, &mut jac);
        let r = base_from_tip.rotation * com;
        let weight = -options.gravity * mass;
        for (c, &k) in chain.coordinates.iter().enumerate() {
            let lin = jac.fixed_view::<3, 1>(0, c).into_owned();
            let ang = jac.fixed_view::<3, 1>(3, c).into_owned();
            let expected = (lin + ang.cross(&r)).dot(&weight);
            assert!(
                (with[k] - without[k] - expected).abs() < 1e-10,
                "coordinate {k}: {} vs {expected}",
                with[k] - without[k]
            );
        }
    }
}

/// `urdf-tool dynamics`: the JSON shape of the issue, CSV input with
/// q:/qd:/qdd: columns, gravity-only rows, exit 1 above an effort limit.
#[test]
fn dynamics_cli_json_and_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = common::fixture("arm_6r.urdf");
    let (_, model) = common::load(&urdf);
    let names = model.coordinate_names();
    let input = dir.path().join("states.csv");
    let header: Vec<String> = names
        .iter()
        .map(|n| format!("q:{n}"))
        .chain([format!("qd:{}", names[0]), format!("qdd:{}", names[1])])
        .collect();
    std::fs::write(
        &input,
        format!(
            "{}\n0.1,0.2,0.3,0.4,0.5,0.6,1.0,2.0\n0,0,0,0,0,0,0,0\n",
            header.join(",")
        ),
    )
    .unwrap();
    let out = assert_cmd::Command::cargo_bin("urdf-tool")
        .unwrap()
        .arg("dynamics")
        .arg(&urdf)
        .arg("--input")
        .arg(&input)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    let v: serde_json::Value =
        serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{e}: {stderr}"));
    assert_eq!(v["joints"].as_array().unwrap().len(), names.len());
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    let dynamics = Dynamics::new(&model, &DynamicsOptions::default()).unwrap();
    let mut data = DynamicsData::new(&dynamics);
    let mut qd = vec![0.0; model.nq()];
    let mut qdd = vec![0.0; model.nq()];
    qd[0] = 1.0;
    qdd[1] = 2.0;
    let expected = dynamics
        .rnea(&mut data, &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6], &qd, &qdd)
        .to_vec();
    assert!(max_abs(&f64s(&results[0]["tau"]), &expected) < 1e-12);
    let margin = results[0]["margin"].as_array().unwrap();
    assert_eq!(margin.len(), names.len());
    let effort = model.joints[model.coordinates[0]].limits.unwrap().effort;
    assert!((margin[0].as_f64().unwrap() - expected[0].abs() / effort).abs() < 1e-12);
    let exit = out.status.code();
    let over = results
        .iter()
        .any(|r| r["max_margin"].as_f64().is_some_and(|m| m > 1.0));
    assert_eq!(exit, Some(if over { 1 } else { 0 }), "{stderr}");
    // A heavy payload exceeds the limits: exit 1, binding joint named.
    let out = assert_cmd::Command::cargo_bin("urdf-tool")
        .unwrap()
        .arg("dynamics")
        .arg(&urdf)
        .args([
            "--q-all",
            "0,1.2,0,0,0,0",
            "--payload",
            "500@0,0,0.1",
            "--format",
            "json",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["results"][0]["binding_joint"].is_string());
    assert_eq!(v["payload"]["mass"], 500.0);
    // A column naming no joint of the robot is an error with its line.
    std::fs::write(&input, "q:nope\n1\n").unwrap();
    let out = assert_cmd::Command::cargo_bin("urdf-tool")
        .unwrap()
        .arg("dynamics")
        .arg(&urdf)
        .arg("--input")
        .arg(&input)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(&format!("{}:2", input.display())),
        "{stderr}"
    );
    assert!(stderr.contains("nope"), "{stderr}");
}
