//! FK tip pose and Jacobian of the 7-DOF panda chain (panda_link0 ->
//! panda_link8). Run with `cargo bench --bench kinematics`.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use urdf_tool::kinematics::{Chain, ChainData};
use urdf_tool::rng::Rng;
use urdf_tool::robot_file::{self, OpenOptions};

fn panda() -> Option<Chain> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots/panda/panda.urdf");
    if !path.is_file() {
        eprintln!("skipped: {} is absent", path.display());
        return None;
    }
    let (_, model) = robot_file::load(&path, u64::MAX, &OpenOptions::default()).ok()?;
    Chain::select(&model, Some("panda_link0"), Some("panda_link8")).ok()
}

fn configurations(chain: &Chain) -> Vec<Vec<f64>> {
    let mut rng = Rng::new(1);
    (0..256)
        .map(|_| {
            (0..chain.dof())
                .map(|k| rng.uniform(chain.lower[k], chain.upper[k]))
                .collect()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let Some(chain) = panda() else { return };
    let qs = configurations(&chain);
    let mut i = 0;
    c.bench_function("fk_tip_pose_panda", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            black_box(chain.forward(black_box(&qs[i])))
        })
    });
    let mut data = ChainData::new(&chain);
    let mut jac = nalgebra::Matrix6xX::zeros(chain.dof());
    c.bench_function("jacobian_panda", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            black_box(chain.jacobian(&mut data, black_box(&qs[i]), &mut jac));
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
