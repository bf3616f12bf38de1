//! Kinematics on the synthetic fixtures: the Jacobian against central finite
//! differences of FK, and the FK -> IK -> FK round trip as a property test.

use nalgebra::Matrix6xX;
use proptest::prelude::*;
use urdf_tool::kinematics::ik::{IkOptions, IkSolver};
use urdf_tool::kinematics::{Chain, ChainData};

use crate::common;

const FIXTURES: &[&str] = &[
    "planar_2r.urdf",
    "arm_6r.urdf",
    "arm_7r_prismatic_mimic.urdf",
];

fn chain(file: &str) -> Chain {
    let (_, model) = common::load(&common::fixture(file));
    Chain::select(&model, None, None).unwrap()
}

#[test]
fn jacobian_matches_central_finite_differences() {
    for file in FIXTURES {
        let chain = chain(file);
        let mut data = ChainData::new(&chain);
        let mut jac = Matrix6xX::zeros(chain.dof());
        let mut rng = urdf_tool::rng::Rng::new(3);
        for _ in 0..50 {
            let q: Vec<f64> = (0..chain.dof())
                .map(|k| rng.uniform(chain.lower[k], chain.upper[k]))
                .collect();
            chain.jacobian(&mut data, &q, &mut jac);
            let h = 1e-6;
            for c in 0..chain.dof() {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[c] += h;
                qm[c] -= h;
                let (tp, tm) = (chain.forward(&qp), chain.forward(&qm));
                let dv = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
                let dw =
                    urdf_tool::kinematics::log3((tp.rotation * tm.rotation.inverse()).matrix())
                        / (2.0 * h);
                for r in 0..3 {
                    assert!(
                        (jac[(r, c)] - dv[r]).abs() < 1e-7,
                        "{file}: J[{r},{c}] {} vs {}",
                        jac[(r, c)],
                        dv[r]
                    );
                    assert!(
                        (jac[(r + 3, c)] - dw[r]).abs() < 1e-7,
                        "{file}: J[{},{c}] {} vs {}",
                        r + 3,
                        jac[(r + 3, c)],
                        dw[r]
                    );
                }
            }
        }
    }
}

#[test]
fn mimic_follower_folds_into_its_leader() {
    let (_, model) = common::load(&common::fixture("arm_7r_prismatic_mimic.urdf"));
    let chain = Chain::select(&model, None, None).unwrap();
    // j6 follows j5, so the chain has 7 coordinates for 8 moving joints.
    assert_eq!(chain.dof(), 7);
    assert!(!chain.coordinate_names(&model).contains(&"j6"));
}

#[test]
fn planar_2r_reaches_two_metres_straight() {
    let chain = chain("planar_2r.urdf");
    let t = chain.forward(&[0.0, 0.0]);
    assert!((t.translation.vector - nalgebra::Vector3::new(2.0, 0.0, 0.0)).norm() < 1e-15);
    let t = chain.forward(&[std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2]);
    assert!((t.translation.vector - nalgebra::Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-15);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn fk_ik_fk_round_trip(seed in any::<u64>(), which in 1usize..3) {
        let file = FIXTURES[which];
        let chain = chain(file);
        let mut rng = urdf_tool::rng::Rng::new(seed);
        let q: Vec<f64> = (0..chain.dof()).map(|k| rng.uniform(chain.lower[k], chain.upper[k])).collect();
        let target = chain.forward(&q);
        let start: Vec<f64> = (0..chain.dof()).map(|k| rng.uniform(chain.lower[k], chain.upper[k])).collect();
        let options = IkOptions { max_restarts: 1000, ..IkOptions::default() };
        let r = IkSolver::new(&chain).solve(&target, &start, seed, &options);
        prop_assert!(r.converged, "{file}: q={q:?} start={start:?} {r:?}");
        let reached = chain.forward(&r.q);
        prop_assert!((reached.translation.vector - target.translation.vector).norm() <= 1e-5);
        prop_assert!(urdf_tool::kinematics::rotation_angle((reached.rotation.inverse() * target.rotation).matrix()) <= 1e-5);
        for (k, v) in r.q.iter().enumerate() {
            prop_assert!(!chain.bounded[k] || (chain.lower[k] <= *v && *v <= chain.upper[k]));
        }
    }
}
