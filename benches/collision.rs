//! Panda's collision model: building it (loading the collision meshes and
//! their convex hulls), and the self-collision minimum distance (forward
//! kinematics, shape placement and the query) at random configurations.
//! Run with `cargo bench --bench collision`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use urdf_tool::collision::{CollisionData, CollisionModel, CollisionOptions, Pairs, acm};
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
    let options = CollisionOptions::default();
    let mut group = c.benchmark_group("collision_model");
    group.sample_size(20);
    group.bench_function("build_panda_convex_hulls", |b| {
        b.iter(|| black_box(CollisionModel::new(&model, None, &options).unwrap()))
    });
    group.finish();

    let mut cm = CollisionModel::new(&model, None, &options).unwrap();
    let matrix = acm::compute(&model, &cm, 10_000, 0);
    cm.disable(&matrix.link_pairs(&model));
    let mut data = CollisionData::new(&model, &cm);
    let mut rng = Rng::new(11);
    let qs: Vec<Vec<f64>> = (0..256)
        .map(|_| {
            model
                .coordinates
                .iter()
                .map(|&j| {
                    let (lo, hi) = model.joints[j].sampling_range();
                    rng.uniform(lo, hi)
                })
                .collect()
        })
        .collect();
    let mut i = 0;
    c.bench_function("self_distance_panda_convex_hulls", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            cm.update(&model, &mut data, black_box(&qs[i]));
            black_box(cm.min_distance(&mut data, Pairs::SelfOnly))
        })
    });
    let mut group = c.benchmark_group("disabled_pair_matrix");
    group.sample_size(10);
    group.bench_function("panda_10000_samples", |b| {
        b.iter(|| black_box(acm::compute(&model, &cm, 10_000, 0)))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
