//! `plan` on panda (panda_link0 -> panda_link8): 100 waypoints of a smooth
//! joint curve (fixtures/plan/panda_sine_100*.json: mid + 0.35 range sin),
//! URDF velocity limits, Franka's datasheet acceleration limits, with and
//! without torque limits (effort_scale 1). Measures `plan::plan` (path,
//! TOPP-RA with the feasibility loop, the final sampling pass at dt =
//! 4 ms) in-process; median of 51 runs after 5 warm-ups. Run with
//! `cargo bench --bench plan`; compare durations with toppra by
//! `benches/toppra/compare.py`.

use std::path::Path;
use std::time::Instant;

use urdf_tool::kinematics::Chain;
use urdf_tool::model::{self, BuildOptions};
use urdf_tool::plan::{self, Options, Waypoints};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = root.join("../shared/robots/panda/panda.urdf");
    if !urdf.is_file() {
        eprintln!("skipped: {} is absent", urdf.display());
        return;
    }
    let (_, model) = model::load(&urdf, u64::MAX, &BuildOptions::default()).unwrap();
    let chain = Chain::select(&model, None, Some("panda_link8")).unwrap();
    println!(
        "threads: {} (RAYON_NUM_THREADS to change)",
        rayon::current_num_threads()
    );
    for name in ["panda_sine_100", "panda_sine_100_torque"] {
        let waypoints = Waypoints::load(&root.join(format!("fixtures/plan/{name}.json"))).unwrap();
        let options = Options::default();
        let (mut total, mut topp, mut pass) = (Vec::new(), Vec::new(), Vec::new());
        let mut last = None;
        for run in 0..56 {
            let t = Instant::now();
            let p = plan::plan(&model, &chain, &waypoints, None, &options).unwrap();
            let ms = t.elapsed().as_secs_f64() * 1e3;
            if run >= 5 {
                total.push(ms);
                topp.push(p.step_times.path_ms + p.step_times.parameterisation_ms);
                pass.push(p.step_times.resample_ms);
            }
            last = Some(p);
        }
        let p = last.unwrap();
        println!(
            "{name}: duration {:.3} s, {} grid points, {} samples; median of {} runs: total {:.3} ms = path + TOPP-RA {:.3} ms + final sampling pass {:.3} ms; {}",
            p.timing.duration,
            p.timing.grid_points,
            p.trajectory.samples.len(),
            total.len(),
            median(total),
            median(topp),
            median(pass),
            p.timing.feasibility
        );
    }
}
