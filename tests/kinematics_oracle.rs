//! FK and Jacobian against Pinocchio's numbers in `../shared/robots/*/oracle.json`.

use urdf_tool::kinematics::{Chain, ChainData};

use crate::common::{self, f64s, matrix};

#[test]
#[ignore = "needs ../shared/robots"]
fn fk_and_jacobian_match_pinocchio_on_every_shared_robot() {
    for (name, urdf, oracle) in common::shared_robot_each(common::ROBOTS) {
        let (_, model) = common::load(&urdf);
        let names = common::oracle_joint_names(&oracle, &model, name);
        let base = model.link_index(oracle["base"].as_str().unwrap()).unwrap();
        let tip = model.link_index(oracle["tip"].as_str().unwrap()).unwrap();
        let chain = Chain::new(&model, base, tip).unwrap();
        let mut data = ChainData::new(&chain);
        let mut jac = nalgebra::Matrix6xX::zeros(chain.dof());
        let columns: Vec<usize> = chain
            .coordinate_joints
            .iter()
            .map(|&j| {
                names
                    .iter()
                    .position(|n| *n == model.joints[j].name)
                    .unwrap()
            })
            .collect();
        let mut worst = (0.0f64, 0.0f64);
        for sample in oracle["samples"].as_array().unwrap() {
            let q_all = f64s(&sample["q"]);
            let q: Vec<f64> = columns.iter().map(|&c| q_all[c]).collect();
            let pose = chain.forward(&q);
            let pose_j = chain.jacobian(&mut data, &q, &mut jac);
            assert_eq!(pose, pose_j);
            let t = f64s(&sample["tip_pose"]["translation"]);
            let r = matrix(&sample["tip_pose"]["rotation"]);
            for i in 0..3 {
                worst.0 = worst.0.max((pose.translation.vector[i] - t[i]).abs());
                for (k, expected) in r[i].iter().enumerate() {
                    worst.0 = worst
                        .0
                        .max((pose.rotation.matrix()[(i, k)] - expected).abs());
                }
            }
            // Oracle Jacobian columns are over all joints; fold mimic columns
            // into their leaders as the oracle's conventions describe.
            let j_all = matrix(&sample["jacobian"]);
            for (c, &jj) in chain.coordinate_joints.iter().enumerate() {
                for row in 0..6 {
                    let mut expected = j_all[row][columns[c]];
                    for (k, other) in model.joints.iter().enumerate() {
                        if let Some((leader, m, _)) = &other.mimic
                            && *leader == model.joints[jj].name
                            && chain.path_joints.contains(&k)
                        {
                            let col = names.iter().position(|n| *n == other.name).unwrap();
                            expected += m * j_all[row][col];
                        }
                    }
                    worst.1 = worst.1.max((jac[(row, c)] - expected).abs());
                }
            }
            // Joints not in the chain have zero oracle columns.
            for (col, n) in names.iter().enumerate() {
                let j = model.joint_index(n).unwrap();
                if !chain.coordinate_joints.contains(&j) && !chain.path_joints.contains(&j) {
                    for row in j_all.iter() {
                        assert!(
                            row[col].abs() < 1e-12,
                            "{name}: joint {n} should not move the tip"
                        );
                    }
                }
            }
        }
        eprintln!(
            "{name}: max pose error {:e}, max jacobian error {:e}",
            worst.0, worst.1
        );
        assert!(worst.0 < 1e-9, "{name}: pose error {:e}", worst.0);
        assert!(worst.1 < 1e-9, "{name}: jacobian error {:e}", worst.1);
    }
}
