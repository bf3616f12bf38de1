//! `urdf-tool plan`: a time-optimal trajectory through waypoints under
//! velocity, acceleration and torque limits, checked against the scene and
//! the workspace (exit 1 when a constraint is violated).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use super::common::{ChainArgs, Exit, Failure, RobotArgs, SummaryFormat, is_stdout, print};
use urdf_tool::collision::acm::Acm;
use urdf_tool::collision::scene::Scene;
use urdf_tool::located::sha256_hex;
use urdf_tool::plan::check::Provenance;
use urdf_tool::plan::{
    self, Checks, MoveitLimits, Options, PairSpec, PlanError, RegionSpec, Summary, Trajectory,
    Waypoints,
};

#[derive(Debug, Args)]
pub struct PlanArgs {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    chain: ChainArgs,
    /// Waypoints, limits and options (JSON or YAML); see docs/plan.md.
    #[arg(long, value_name = "FILE")]
    waypoints: PathBuf,
    /// Obstacles (JSON or YAML, poses in the root link frame); see docs/scene.md.
    #[arg(long, value_name = "SCENE")]
    scene: Option<PathBuf>,
    /// MoveIt joint_limits.yaml: max_velocity / max_acceleration where the
    /// has_ flags are true (the waypoint file's own limits win).
    #[arg(long, value_name = "FILE")]
    limits: Option<PathBuf>,
    /// Payload on the tip link: MASS_KG or MASS_KG@X,Y,Z (centre of mass in
    /// the tip frame, m); overrides the waypoint file's.
    #[arg(long, value_name = "KG[@X,Y,Z]")]
    payload: Option<String>,
    /// Resampling time step, s.
    #[arg(long, value_name = "S", default_value_t = 0.004)]
    dt: f64,
    /// Trajectory CSV: t, q:/qd:/qdd:(/qddd:)/tau:<joint>, tip pose,
    /// min_distance_m (qddd: jerk, in jerk-limited plans). `-` writes it on
    /// standard output (the text summary then goes to stderr).
    #[arg(long = "output", short = 'o', alias = "out", value_name = "FILE")]
    output: Option<PathBuf>,
    /// Summary JSON (the numbers `report --plan-json` reads).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// The trajectory as JSON (`report --trajectory` reads it).
    #[arg(long, value_name = "FILE")]
    trajectory_json: Option<PathBuf>,
    /// The geometric path as (s, q) samples, CSV.
    #[arg(long, value_name = "FILE")]
    path_out: Option<PathBuf>,
    /// Step of --path-out in the path parameter (rad or m).
    #[arg(long, value_name = "S", default_value_t = 0.005)]
    path_step: f64,
    /// Samples closer than this add to the collision risk index, m.
    #[arg(long, value_name = "M", default_value_t = 0.05)]
    cri_distance: f64,
    /// Workspace samples for the hull the tip is checked against (0: no
    /// workspace check).
    #[arg(long, value_name = "N", default_value_t = 100_000)]
    workspace_samples: u64,
    /// Disabled collision pairs (JSON from `collide --write-acm`, or an
    /// SRDF), instead of sampling them.
    #[arg(long, value_name = "FILE")]
    acm: Option<PathBuf>,
    /// Random configurations for the disabled-pair matrix.
    #[arg(long, value_name = "N", default_value_t = 2_000)]
    acm_samples: usize,
    /// Seed of every random choice (IK restarts, workspace, pair sampling).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// What goes to stdout: the text summary, or the summary JSON (what
    /// --json writes).
    #[arg(long, value_enum, default_value = "text")]
    format: SummaryFormat,
    /// The spelling of `--format json` before it (hidden).
    #[arg(long, hide = true)]
    print_json: bool,
    /// Nothing on stderr but errors.
    #[arg(long, short)]
    quiet: bool,
}

fn write_csv(trajectory: &Trajectory) -> String {
    // Jerk columns only in jerk-limited plans (a second-order plan's
    // acceleration jumps; its files keep their old layout).
    let jerk = trajectory.samples.iter().any(|p| !p.qddd.is_empty());
    let prefixes: &[&str] = if jerk {
        &["q", "qd", "qdd", "qddd", "tau"]
    } else {
        &["q", "qd", "qdd", "tau"]
    };
    let mut s = String::from("t");
    for prefix in prefixes {
        for j in &trajectory.joints {
            let _ = write!(s, ",{prefix}:{j}");
        }
    }
    s.push_str(",tip_x,tip_y,tip_z,tip_qx,tip_qy,tip_qz,tip_qw,min_distance_m\n");
    for p in &trajectory.samples {
        let _ = write!(s, "{}", p.t_s);
        for v in
            p.q.iter()
                .chain(&p.qd)
                .chain(&p.qdd)
                .chain(&p.qddd)
                .chain(&p.tau)
        {
            let _ = write!(s, ",{v}");
        }
        for v in p.tip_xyz_m.iter().chain(&p.tip_quat_xyzw) {
            let _ = write!(s, ",{v}");
        }
        match p.min_distance_m {
            Some(d) => {
                let _ = writeln!(s, ",{d}");
            }
            None => s.push_str(",\n"),
        }
    }
    s
}

fn write_path(path: &plan::path::Path, joints: &[String], step: f64) -> String {
    let mut s = String::from("s");
    for j in joints {
        let _ = write!(s, ",q:{j}");
    }
    s.push('\n');
    for (at, q) in path.samples(step) {
        let _ = write!(s, "{at}");
        for v in q {
            let _ = write!(s, ",{v}");
        }
        s.push('\n');
    }
    s
}

fn render_text(summary: &Summary) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "plan: {} -> {}, {} waypoints: duration {:.3} s (dt {} s, {} grid points; {})",
        summary.base_link,
        summary.tip_link,
        summary.waypoints,
        summary.duration_s,
        summary.dt_s,
        summary.grid_points,
        summary.feasibility
    );
    let _ = writeln!(
        s,
        "compute {:.2} ms (path {:.2}, parameterisation {:.2}, resampling {:.2}); checks: collision {:.1} ms, workspace {:.1} ms",
        summary.compute_time_ms,
        summary.step_times.path_ms,
        summary.step_times.parameterisation_ms,
        summary.step_times.resample_ms,
        summary.step_times.collision_ms,
        summary.step_times.workspace_ms
    );
    let jerk = summary.jerk_scale.is_some();
    let _ = writeln!(
        s,
        "{:<24} {:>10} {:>10}{} {:>10} {:>8}  binding",
        "joint",
        "|qd|/lim",
        "|qdd|/lim",
        if jerk {
            format!(" {:>10}", "|qddd|/lim")
        } else {
            String::new()
        },
        "|tau|/eff",
        "peak tau"
    );
    for m in &summary.joint_margins {
        let _ = writeln!(
            s,
            "{:<24} {:>10.4} {:>10.4}{} {:>10} {:>8.2}  {}",
            m.joint,
            m.velocity_ratio,
            m.acceleration_ratio,
            if jerk {
                format!(
                    " {:>10}",
                    m.jerk_ratio.map_or("-".into(), |r| format!("{r:.4}"))
                )
            } else {
                String::new()
            },
            m.torque_ratio.map_or("-".into(), |r| format!("{r:.4}")),
            m.max_abs_torque,
            serde_json::to_value(m.binding)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default()
        );
    }
    let _ = writeln!(
        s,
        "(ratios of the peak over the limit; peak tau in N·m or N, gravity and payload included)"
    );
    match &summary.min_distance {
        Some(c) => {
            let _ = writeln!(
                s,
                "minimum distance {:.4} m ({} - {}) at t = {:.3} s; safety margin {} m",
                c.distance_m, c.a, c.b, c.t_s, summary.safety_margin_m
            );
        }
        None => {
            let _ = writeln!(s, "minimum distance: no collision pairs to check");
        }
    }
    match &summary.obstacle_clearance {
        Some(c) => {
            let _ = writeln!(
                s,
                "obstacle clearance {:.4} m ({} - {}) at t = {:.3} s",
                c.distance_m, c.a, c.b, c.t_s
            );
        }
        None => {
            let _ = writeln!(s, "obstacle clearance: no obstacles in the scene");
        }
    }
    if let Some(p) = summary.self_clearance.first() {
        let gap = p
            .structural_gap_m
            .map_or(String::new(), |g| format!("; structural gap {g:.4} m"));
        let _ = writeln!(
            s,
            "closest own links {} - {}: {:.4} m{gap}{}",
            p.a,
            p.b,
            p.min_distance_m,
            if p.by_construction {
                " (that close by construction)"
            } else {
                ""
            }
        );
    }
    let _ = writeln!(
        s,
        "collision risk index {:.4} s/mm (samples closer than {} m to an obstacle); {} high-risk span{}",
        summary.cri_s_per_mm,
        summary.cri_distance_m,
        summary.high_risk_spans.len(),
        if summary.high_risk_spans.len() == 1 {
            ""
        } else {
            "s"
        }
    );
    match (
        summary.constraint_satisfaction_rate,
        &summary.workspace_region,
    ) {
        (Some(r), Some(name)) => {
            let _ = writeln!(
                s,
                "constraint satisfaction {:.3} % (tip inside the {name})",
                100.0 * r
            );
        }
        _ => {
            let _ = writeln!(s, "constraint satisfaction: not checked");
        }
    }
    if let (Some(t), Some(m)) = (summary.takt_target_s, summary.takt_margin) {
        let _ = writeln!(s, "takt {t} s: margin {:.1} %", 100.0 * m);
    }
    if summary.violations.is_empty() {
        let _ = writeln!(s, "every constraint holds");
    } else {
        for v in &summary.violations {
            let _ = writeln!(
                s,
                "violation ({}) at t = {:.3} s: {}",
                v.kind, v.t_s, v.what
            );
        }
    }
    s
}

fn write(path: &std::path::Path, bytes: &[u8]) -> Result<(), Failure> {
    urdf_tool::atomic::write(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))
}

pub fn run(args: PlanArgs) -> Result<Exit, Failure> {
    let json_out = args.format == SummaryFormat::Json || args.print_json;
    let to_stdout: Vec<&str> = [
        ("-o", &args.output),
        ("--json", &args.json),
        ("--trajectory-json", &args.trajectory_json),
        ("--path-out", &args.path_out),
    ]
    .into_iter()
    .filter(|(_, p)| p.as_deref().is_some_and(is_stdout))
    .map(|(flag, _)| flag)
    .collect();
    let stdout_taken = !to_stdout.is_empty();
    if to_stdout.len() > 1 || (stdout_taken && json_out) {
        anyhow::bail!(
            "only one output can go to standard output (`-`): {}{}",
            to_stdout.join(", "),
            if json_out { ", --format json" } else { "" }
        );
    }
    let (file, model) = args.robot.load(args.quiet)?;
    let chain = args.chain.select(&model, args.quiet)?;
    let waypoints = Waypoints::load(&args.waypoints)?;
    let moveit = args.limits.as_deref().map(MoveitLimits::load).transpose()?;
    let scene_bytes = args
        .scene
        .as_ref()
        .map(|p| std::fs::read(p).with_context(|| format!("cannot read {}", p.display())))
        .transpose()?;
    let scene = args.scene.as_deref().map(Scene::load).transpose()?;
    let payload = args
        .payload
        .as_deref()
        .map(|p| super::dynamics::parse_payload(p, None, chain.tip_link))
        .transpose()?;
    if !(args.cri_distance.is_finite() && args.cri_distance > 0.0) {
        anyhow::bail!(
            "--cri-distance must be a positive distance in m, not {}",
            args.cri_distance
        );
    }
    if !(args.path_step.is_finite() && args.path_step > 0.0) {
        anyhow::bail!("--path-step must be positive, not {}", args.path_step);
    }
    let pairs = match &args.acm {
        Some(p) => PairSpec::Given(Acm::load(p, &model)?.link_pairs(&model)),
        None => PairSpec::Sampled {
            samples: args.acm_samples,
            seed: args.seed,
        },
    };
    let checks = Checks {
        scene: scene.as_ref(),
        pairs,
        region: if args.workspace_samples == 0 {
            RegionSpec::None
        } else {
            RegionSpec::Sampled {
                samples: args.workspace_samples,
                seed: args.seed,
            }
        },
        cri_distance_m: args.cri_distance,
        provenance: Provenance {
            robot: model.name.clone(),
            urdf_sha256: sha256_hex(file.doc.source.text().as_bytes()),
            scene_sha256: scene_bytes.as_deref().map(sha256_hex),
            limits_sha256: moveit
                .as_ref()
                .and_then(|m| m.source.as_ref())
                .map(|s| sha256_hex(s.text().as_bytes())),
            ..Provenance::default()
        },
    };
    let options = Options {
        dt: args.dt,
        payload,
        seed: args.seed,
        ..Options::default()
    };
    let outcome = match plan::run(
        &model,
        &chain,
        &waypoints,
        moveit.as_ref(),
        &options,
        &checks,
    ) {
        Ok(o) => o,
        Err(PlanError::Infeasible(why)) => {
            eprintln!("error: {why}");
            return Ok(Exit::Findings);
        }
        Err(e) => return Err(e.into()),
    };
    if !args.quiet {
        for note in &outcome.notes {
            eprintln!("note: {note}");
        }
    }
    let summary = &outcome.summary;
    let json = serde_json::to_string_pretty(summary)? + "\n";
    if let Some(p) = &args.output {
        write(p, write_csv(&outcome.plan.trajectory).as_bytes())?;
    }
    if let Some(p) = &args.trajectory_json {
        write(
            p,
            serde_json::to_string(&outcome.plan.trajectory)?.as_bytes(),
        )?;
    }
    if let Some(p) = &args.path_out {
        write(
            p,
            write_path(
                &outcome.plan.path,
                &outcome.plan.trajectory.joints,
                args.path_step,
            )
            .as_bytes(),
        )?;
    }
    if let Some(p) = &args.json {
        write(p, json.as_bytes())?;
    }
    if json_out {
        super::common::write_stdout(json.as_bytes());
    } else if stdout_taken {
        if !args.quiet {
            eprint!("{}", render_text(summary));
        }
    } else {
        print(&render_text(summary));
    }
    Ok(if summary.violations.is_empty() {
        Exit::Clean
    } else {
        Exit::Findings
    })
}
