//! `urdf-tool workspace`: Monte Carlo reachability, hull, STL, voxels,
//! dexterity and convergence of the chain.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::{Args, ValueEnum};

use super::common::{ChainArgs, Exit, Failure, RobotArgs, is_stdout, print};
use urdf_tool::workspace::export::{self, PointsCsv};
use urdf_tool::workspace::summary::{self, Inputs};
use urdf_tool::workspace::{self, Observer, Options, Point, Workspace};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum OutputFormat {
    Text,
    Json,
}

#[derive(Debug, Args)]
pub struct WorkspaceArgs {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    chain: ChainArgs,
    /// Configurations to sample, uniformly in the joint limits (continuous
    /// joints in [-pi, pi]).
    #[arg(long, default_value_t = 1_000_000)]
    samples: u64,
    /// Seed of the random streams: the same seed gives the same results at
    /// any thread count.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads [default: one per core].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
    /// Write the convex hull as STL (binary unless --ascii), metres.
    #[arg(long, value_name = "FILE")]
    stl: Option<PathBuf>,
    /// Write the STL as ASCII instead of binary.
    #[arg(long, requires = "stl")]
    ascii: bool,
    /// Write every sampled tip position as CSV (sample,x_m,y_m,z_m).
    #[arg(long, value_name = "FILE")]
    points: Option<PathBuf>,
    /// Voxel edge of the occupancy grid, m.
    #[arg(
        long,
        value_name = "EDGE_M",
        default_value_t = 0.02,
        allow_hyphen_values = true
    )]
    voxel: f64,
    /// Write the JSON summary to this file.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Inverse condition number below which a configuration counts as
    /// near-singular.
    #[arg(
        long,
        value_name = "X",
        default_value_t = 0.01,
        allow_hyphen_values = true
    )]
    singular_threshold: f64,
    /// Most configurations the dexterity numbers use (every k-th sample,
    /// k = ceil(samples / this)).
    #[arg(long, value_name = "N", default_value_t = 16_384)]
    dexterity_samples: u64,
    /// What to print on stdout.
    #[arg(long, value_enum, default_value = "text")]
    format: OutputFormat,
    /// No chain description, progress bar or timing on stderr.
    #[arg(long, short)]
    quiet: bool,
}

/// Progress bar (on a terminal) and the points file (when asked).
struct CliObserver {
    bar: Option<indicatif::ProgressBar>,
    points: Option<PointsCsv>,
}

impl Observer for CliObserver {
    fn progress(&mut self, done: u64, _total: u64) {
        if let Some(bar) = &self.bar {
            bar.set_position(done);
        }
    }

    fn wants_points(&self) -> bool {
        self.points.is_some()
    }

    fn points(&mut self, first: u64, points: &[Point]) -> std::io::Result<()> {
        match &mut self.points {
            Some(csv) => csv.write(first, points),
            None => Ok(()),
        }
    }
}

fn progress_bar(total: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "sampling {bar:40} {human_pos}/{human_len} samples, {elapsed} (eta {eta})",
    ) {
        bar.set_style(style);
    }
    bar
}

pub fn run(args: WorkspaceArgs) -> Result<Exit, Failure> {
    let to_stdout: Vec<&str> = [
        ("--json", &args.json),
        ("--stl", &args.stl),
        ("--points", &args.points),
    ]
    .into_iter()
    .filter(|(_, p)| p.as_deref().is_some_and(is_stdout))
    .map(|(flag, _)| flag)
    .collect();
    if to_stdout.len() > 1 {
        anyhow::bail!(
            "only one output can go to stdout (`-`), not {}",
            to_stdout.join(" and ")
        );
    }
    let started = Instant::now();
    let (file, model) = args.robot.load(args.quiet)?;
    let chain = args.chain.select(&model, args.quiet)?;
    let options = Options {
        samples: args.samples,
        seed: args.seed,
        voxel_edge_m: args.voxel,
        singular_threshold: args.singular_threshold,
        dexterity_samples: args.dexterity_samples,
    };
    let mut observer = CliObserver {
        bar: (!args.quiet && std::io::stderr().is_terminal()).then(|| progress_bar(args.samples)),
        points: match &args.points {
            Some(path) => Some(
                PointsCsv::create(path)
                    .with_context(|| format!("cannot write {}", path.display()))?,
            ),
            None => None,
        },
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(usize::from(n));
    }
    let pool = pool.build().context("cannot start the worker threads")?;
    let loaded = started.elapsed().as_secs_f64();
    let ws = pool.install(|| workspace::analyse(&chain, &options, &mut observer))?;
    if let Some(bar) = observer.bar.take() {
        bar.finish_and_clear();
    }

    let writing = Instant::now();
    let inputs = Inputs {
        urdf: args.robot.robot.display().to_string(),
        urdf_sha256: urdf_tool::located::sha256_hex(file.doc.source.text().as_bytes()),
        model: &model,
        chain: &chain,
    };
    let json = summary::to_json(&ws, &inputs)?;
    if let Some(path) = &args.stl {
        let bytes = if args.ascii {
            export::stl_ascii(&ws.hull).map(String::into_bytes)
        } else {
            export::stl_binary(&ws.hull)
        }?;
        urdf_tool::atomic::write(path, &bytes)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let (Some(csv), Some(path)) = (observer.points.take(), &args.points) {
        csv.commit()
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let Some(path) = &args.json {
        urdf_tool::atomic::write(path, json.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    // A file written to stdout (`--json -`, `--stl -`, `--points -`) is all
    // that goes there: the summary moves to stderr, or is that JSON.
    let taken = |p: &Option<PathBuf>| p.as_deref().is_some_and(is_stdout);
    let stdout_taken = taken(&args.json) || taken(&args.stl) || taken(&args.points);
    match args.format {
        OutputFormat::Json if stdout_taken => {}
        OutputFormat::Json => print(&json),
        OutputFormat::Text if stdout_taken => {
            if !args.quiet {
                eprint!("{}", render_text(&ws, &inputs));
            }
        }
        OutputFormat::Text => print(&render_text(&ws, &inputs)),
    }
    if !args.quiet {
        eprintln!(
            "{}",
            render_timings(&ws, loaded, writing.elapsed().as_secs_f64(), started)
        );
    }
    Ok(Exit::Clean)
}

/// "time: 0.215 s wall = ..." on stderr: the split the benchmark reads.
fn render_timings(ws: &Workspace, load_s: f64, write_s: f64, started: Instant) -> String {
    let t = &ws.timings;
    let p = &t.phases;
    format!(
        "time: {:.4} s wall = load {:.4} + sampling pass {:.4} + hull builds {:.4} + finish {:.4} + write {:.4}; \
         sampling pass on {} threads, thread-seconds: sampling {:.4}, dexterity {:.4}, voxels {:.4}, hull filter {:.4}",
        started.elapsed().as_secs_f64(),
        load_s,
        t.parallel_wall_s,
        t.hull_build_s,
        t.finish_s,
        write_s,
        t.threads,
        p.sampling,
        p.dexterity,
        p.voxels,
        p.hull_filter,
    )
}

fn render_text(ws: &Workspace, inputs: &Inputs<'_>) -> String {
    let (model, chain) = (inputs.model, inputs.chain);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "workspace of {} -> {} ({} coordinates), {} samples, seed {}",
        model.links[chain.base_link].name,
        model.links[chain.tip_link].name,
        chain.dof(),
        ws.samples,
        ws.seed
    );
    let h = &ws.hull;
    match h.dimension {
        3 => {
            let _ = writeln!(
                s,
                "hull:         volume {:.6} m³, area {:.6} m², {} vertices, {} triangles",
                h.volume_m3,
                h.area_m2,
                h.vertices.len(),
                h.triangles.len()
            );
        }
        2 => {
            let n = h.plane_normal.unwrap_or_default();
            let _ = writeln!(
                s,
                "hull:         flat (every sample in one plane, normal {:.6} {:.6} {:.6}): area {:.6} m², {} vertices",
                n.x,
                n.y,
                n.z,
                h.area_m2,
                h.vertices.len()
            );
        }
        1 => s.push_str("hull:         a segment (every sample on one line)\n"),
        _ => s.push_str("hull:         a single point (every sample at one position)\n"),
    }
    let r = &ws.reach;
    let _ = writeln!(
        s,
        "reach:        from the base origin {:.4} .. {:.4} m; from the first joint axis {:.4} .. {:.4} m",
        r.min_from_base_m, r.max_from_base_m, r.min_from_first_axis_m, r.max_from_first_axis_m
    );
    let _ = writeln!(
        s,
        "bounding box: x {:.4} .. {:.4}, y {:.4} .. {:.4}, z {:.4} .. {:.4} m",
        r.bbox_min_m.x,
        r.bbox_max_m.x,
        r.bbox_min_m.y,
        r.bbox_max_m.y,
        r.bbox_min_m.z,
        r.bbox_max_m.z
    );
    let v = &ws.voxels;
    let [xy, xz, yz] = &v.projections;
    let _ = write!(
        s,
        "voxels:       {} m edge, {} occupied = {:.6} m³",
        v.edge_m, v.occupied, v.occupied_volume_m3
    );
    if h.volume_m3 > 0.0 {
        let _ = write!(
            s,
            " ({:.1} % of the hull)",
            100.0 * v.occupied_volume_m3 / h.volume_m3
        );
    }
    let _ = writeln!(
        s,
        "; projected areas XY {:.4}, XZ {:.4}, YZ {:.4} m²",
        xy.area_m2(),
        xz.area_m2(),
        yz.area_m2()
    );
    let d = &ws.dexterity;
    let every = match d.stride {
        1 => "every sample".to_string(),
        k => format!("every {k}{} sample by index", ordinal_suffix(k)),
    };
    let _ = writeln!(s, "dexterity:    {} configurations ({every})", d.samples);
    if let (Some(m), Some(c)) = (d.manipulability, d.inverse_condition) {
        let _ = writeln!(
            s,
            "  manipulability sqrt(det(J J^T)):   min {:.6}, median {:.6}, max {:.6}",
            m.min, m.median, m.max
        );
        let _ = writeln!(
            s,
            "  inverse condition number:          min {:.6}, median {:.6}, max {:.6}",
            c.min, c.median, c.max
        );
    }
    let _ = writeln!(
        s,
        "  near-singular (inverse condition < {}): {:.3} % ({} configurations)",
        d.singular_threshold,
        100.0 * d.singular_fraction,
        d.singular_positions.len()
    );
    s.push_str("convergence:  percent   samples  hull volume m³  hull area m²  occupied m³\n");
    for c in &ws.convergence {
        let _ = writeln!(
            s,
            "              {:>6} {:>9} {:>15.6} {:>13.6} {:>12.6}",
            c.percent, c.samples, c.hull_volume_m3, c.hull_area_m2, c.occupied_volume_m3
        );
    }
    let _ = writeln!(s, "urdf sha256:  {}", inputs.urdf_sha256);
    s
}

fn ordinal_suffix(n: u64) -> &'static str {
    match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    }
}
