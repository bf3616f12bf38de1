//! `plan` on panda (panda_link0 -> panda_link8): 100 waypoints of a smooth
//! joint curve (fixtures/plan/panda_sine_100*.json: mid + 0.35 range sin),
//! URDF velocity limits, Franka's datasheet acceleration limits, with and
//! without torque limits (effort_scale 1), and with Franka's datasheet jerk
//! limits (panda_sine_100_jerk.json: 7500, 3750, 5000, 6250, 7500, 10000,
//! 10000 rad/s³). Measures `plan::plan` (path, TOPP-RA or its jerk-limited
//! refinement with the feasibility loop, the final sampling pass at dt =
//! 4 ms) in-process; median of 51 runs after 5 warm-ups (21 after 3 for the
//! jerk-limited case). Run with `cargo bench --bench plan`; compare
//! durations with toppra by `benches/toppra/compare.py`.

use std::path::Path;
use std::time::Instant;

use urdf_tool::kinematics::Chain;
use urdf_tool::plan::{self, Options, Waypoints};
use urdf_tool::robot_file::{self, OpenOptions};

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
    let (_, model) = robot_file::load(&urdf, u64::MAX, &OpenOptions::default()).unwrap();
    let chain = Chain::select(&model, None, Some("panda_link8")).unwrap();
    println!(
        "threads: {} (RAYON_NUM_THREADS to change)",
        rayon::current_num_threads()
    );
    let mut free_duration = None;
    for (name, warm, runs) in [
        ("panda_sine_100", 5, 51),
        ("panda_sine_100_torque", 5, 51),
        ("panda_sine_100_jerk", 3, 21),
    ] {
        let waypoints = Waypoints::load(&root.join(format!("fixtures/plan/{name}.json"))).unwrap();
        let options = Options::default();
        let (mut total, mut topp, mut pass) = (Vec::new(), Vec::new(), Vec::new());
        let mut last = None;
        for run in 0..warm + runs {
            let t = Instant::now();
            let p = plan::plan(&model, &chain, &waypoints, None, &options).unwrap();
            let ms = t.elapsed().as_secs_f64() * 1e3;
            if run >= warm {
                total.push(ms);
                topp.push(p.step_times.path_ms + p.step_times.parameterisation_ms);
                pass.push(p.step_times.resample_ms);
            }
            last = Some(p);
        }
        let p = last.unwrap();
        let ratio = match free_duration {
            Some(free) if name.ends_with("jerk") => {
                format!(
                    " ({:.4} x the jerk-free duration on the same path)",
                    p.timing.duration / free
                )
            }
            _ => String::new(),
        };
        if name == "panda_sine_100" {
            free_duration = Some(p.timing.duration);
        }
        println!(
            "{name}: duration {:.3} s{ratio}, {} grid points, {} samples; median of {} runs: total {:.3} ms = path + parameterisation {:.3} ms + final sampling pass {:.3} ms; {}",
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
