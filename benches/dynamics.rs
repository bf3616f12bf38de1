//! Inverse dynamics (RNEA), gravity and the mass matrix (CRBA) of panda's
//! whole tree (9 moving joints: 7 arm joints and 2 fingers). Run with
//! `cargo bench --bench dynamics`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use urdf_tool::dynamics::{Dynamics, DynamicsData, DynamicsOptions};
use urdf_tool::model::Model;
use urdf_tool::rng::Rng;
use urdf_tool::robot_file::{self, OpenOptions};

fn panda() -> Option<Model> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots/panda/panda.urdf");
    if !path.is_file() {
        eprintln!("skipped: {} is absent", path.display());
        return None;
    }
    robot_file::load(&path, u64::MAX, &OpenOptions::default())
        .ok()
        .map(|(_, m)| m)
}

fn bench(c: &mut Criterion) {
    let Some(model) = panda() else { return };
    let dynamics = Dynamics::new(&model, &DynamicsOptions::default()).unwrap();
    let mut data = DynamicsData::new(&dynamics);
    let mut rng = Rng::new(3);
    let states: Vec<[Vec<f64>; 3]> = (0..256)
        .map(|_| {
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
            [q, qd, qdd]
        })
        .collect();
    let mut i = 0;
    c.bench_function("rnea_panda", |b| {
        b.iter(|| {
            i = (i + 1) % states.len();
            let [q, qd, qdd] = &states[i];
            black_box(dynamics.rnea(&mut data, black_box(q), black_box(qd), black_box(qdd))[0])
        })
    });
    c.bench_function("gravity_panda", |b| {
        b.iter(|| {
            i = (i + 1) % states.len();
            black_box(dynamics.gravity(&mut data, black_box(&states[i][0]))[0])
        })
    });
    c.bench_function("crba_panda", |b| {
        b.iter(|| {
            i = (i + 1) % states.len();
            black_box(dynamics.mass_matrix(&mut data, black_box(&states[i][0]))[(0, 0)])
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
