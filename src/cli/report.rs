//! `urdf-tool report`: arguments -> `report::run` -> the PDF and JSON files.
//!
//! The arguments are parsed in every build, so `--help`, completions and
//! the man page do not depend on the cargo features; a build without the
//! `report` feature has no PDF code and `run` says how to get it.

#[cfg(feature = "report")]
use std::path::Path;
use std::path::PathBuf;

#[cfg(feature = "report")]
use anyhow::{Context, anyhow, bail};
use clap::Args;

use super::common::{ChainArgs, Exit, Failure, RobotArgs, SummaryFormat};
#[cfg(feature = "report")]
use super::common::{is_stdout, print};
#[cfg(feature = "report")]
use urdf_tool::diagnostic::LocatedError;
#[cfg(feature = "report")]
use urdf_tool::located::{self, Format, sha256_hex};
#[cfg(feature = "report")]
use urdf_tool::report::{self, HashedFile, Inputs, PlanInput, Status, Template};
#[cfg(feature = "report")]
use urdf_tool::source::Source;
#[cfg(feature = "report")]
use urdf_tool::workspace;

#[derive(Debug, Args)]
// Without the PDF nothing reads the arguments: they are parsed only so the
// command line is the same in every build.
#[cfg_attr(not(feature = "report"), allow(dead_code))]
pub struct ReportArgs {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    chain: ChainArgs,
    /// The PDF to write (`-`: standard output).
    #[arg(long, short, value_name = "FILE")]
    output: PathBuf,
    /// Also write every number of the report as JSON.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// What goes to stdout: nothing (text: the one-line summary is on
    /// stderr), or every number of the report as JSON (what --json writes).
    #[arg(long, value_enum, default_value = "text")]
    format: SummaryFormat,
    /// The template (TOML) [default: templates/report.toml, built in].
    #[arg(long, value_name = "FILE")]
    template: Option<PathBuf>,
    /// Workspace configurations to sample.
    #[arg(long, default_value_t = 200_000)]
    samples: u64,
    /// Seed of the workspace, round trip and ISO cube searches.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads [default: one per core]; the report's bytes do not
    /// depend on it.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
    /// Voxel edge of the workspace occupancy grid, m.
    #[arg(long, value_name = "EDGE_M", default_value_t = 0.02)]
    voxel: f64,
    /// Rated payload on the tip link for the gravity torque margin at
    /// P1..P5: mass in kg, optionally its centre of mass in the tip frame
    /// in m (`1.5@0,0,0.1`) [default: the template's].
    #[arg(long, value_name = "KG[@X,Y,Z]")]
    payload: Option<String>,
    /// Measured poses of P1..P5 (CSV: pose, cycle, x_m, y_m, z_m and
    /// optionally qx, qy, qz, qw) for ISO 9283 AP and RP.
    #[arg(long, value_name = "FILE")]
    measurements: Option<PathBuf>,
    /// A plan's JSON summary (`plan --json`): margins, CRI, takt.
    #[arg(long, value_name = "FILE")]
    plan_json: Option<PathBuf>,
    /// A plan's trajectory as JSON (joints, dt_s, samples), for the figures.
    #[arg(long, value_name = "FILE")]
    trajectory: Option<PathBuf>,
    /// Plan through these waypoints in-process (as `urdf-tool plan` does,
    /// with the same seed), instead of --plan-json and --trajectory.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["plan_json", "trajectory"])]
    waypoints: Option<PathBuf>,
    /// Obstacles for the plan's clearance check (JSON or YAML scene).
    #[arg(long, value_name = "FILE", requires = "waypoints")]
    scene: Option<PathBuf>,
    /// MoveIt joint_limits.yaml for the plan (velocity, acceleration).
    #[arg(long, value_name = "FILE", requires = "waypoints")]
    limits: Option<PathBuf>,
    /// The plan's resampling time step, s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.004,
        requires = "waypoints"
    )]
    dt: f64,
    /// No chain description on stderr.
    #[arg(long, short)]
    quiet: bool,
}

#[cfg(feature = "report")]
/// Reads an input file and records its hash under `role`.
fn input_file(path: &Path, role: &str, files: &mut Vec<HashedFile>) -> Result<Source, Failure> {
    let source = located::read(path)?;
    files.push(HashedFile {
        role: role.into(),
        path: path.display().to_string(),
        sha256: sha256_hex(source.text().as_bytes()),
    });
    Ok(source)
}

#[cfg(feature = "report")]
/// A JSON file into `T`, errors located as `file:line:column`.
fn json_file<T: serde::de::DeserializeOwned>(
    path: &Path,
    what: &str,
    files: &mut Vec<HashedFile>,
) -> Result<T, Failure> {
    let source = input_file(path, what, files)?;
    located::parse_as(&source, Format::Json).map_err(|e| {
        LocatedError {
            message: format!("not a {what} JSON file: {}", e.message),
            ..e
        }
        .into()
    })
}

#[cfg(feature = "report")]
fn source_date_epoch() -> Result<Option<i64>, Failure> {
    match std::env::var("SOURCE_DATE_EPOCH") {
        Err(_) => Ok(None),
        Ok(s) if s.is_empty() => Ok(None),
        Ok(s) => s
            .trim()
            .parse::<i64>()
            .map(Some)
            .map_err(|_| anyhow!("SOURCE_DATE_EPOCH=`{s}` is not a Unix time in seconds")),
    }
}

#[cfg(feature = "report")]
/// Plans `--waypoints` in-process with the test load on the tip link; None
/// when the plan is infeasible (said on stderr).
fn plan_in_process(
    args: &ReportArgs,
    waypoints_path: &Path,
    model: &urdf_tool::model::Model,
    chain: &urdf_tool::kinematics::Chain,
    urdf_text: &str,
    (scene, test_load): (
        Option<&urdf_tool::collision::scene::Scene>,
        Option<(f64, [f64; 3])>,
    ),
    files: &mut Vec<HashedFile>,
) -> Result<Option<PlanInput>, Failure> {
    use urdf_tool::plan::check::Provenance;
    use urdf_tool::plan::{self, Checks, MoveitLimits, PairSpec, PlanError, RegionSpec, Waypoints};
    let waypoints = Waypoints::parse(input_file(waypoints_path, "waypoints", files)?)?;
    let scene_text = match &args.scene {
        Some(p) => Some(input_file(p, "scene", files)?.text().to_string()),
        None => None,
    };
    if let Some(p) = &args.limits {
        input_file(p, "limits", files)?;
    }
    let moveit = args.limits.as_deref().map(MoveitLimits::load).transpose()?;
    let payload = test_load.map(|(mass, com)| urdf_tool::dynamics::Payload {
        link: chain.tip_link,
        mass,
        com: com.into(),
        inertia: nalgebra::Matrix3::zeros(),
    });
    let checks = Checks {
        scene,
        pairs: PairSpec::Sampled {
            samples: 2_000,
            seed: args.seed,
        },
        // The report judges the TCP against the user's region itself.
        region: RegionSpec::None,
        cri_distance_m: 0.05,
        provenance: Provenance {
            robot: model.name.clone(),
            urdf_sha256: sha256_hex(urdf_text.as_bytes()),
            scene_sha256: scene_text.as_deref().map(|t| sha256_hex(t.as_bytes())),
            limits_sha256: moveit
                .as_ref()
                .and_then(|m| m.source.as_ref())
                .map(|s| sha256_hex(s.text().as_bytes())),
            ..Provenance::default()
        },
    };
    let options = plan::Options {
        dt: args.dt,
        payload,
        seed: args.seed,
        ..plan::Options::default()
    };
    match plan::run(model, chain, &waypoints, moveit.as_ref(), &options, &checks) {
        Ok(outcome) => {
            let name = waypoints_path.display().to_string();
            Ok(Some(PlanInput {
                summary: Some((name.clone(), outcome.summary)),
                trajectory: Some((name, outcome.plan.trajectory)),
            }))
        }
        Err(PlanError::Infeasible(why)) => {
            eprintln!("error: {why}");
            Ok(None)
        }
        Err(e) => Err(e.into()),
    }
}

/// The PDF and JSON files of `args`.
#[cfg(feature = "report")]
pub fn run(args: ReportArgs) -> Result<Exit, Failure> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(usize::from(n));
    }
    let pool = pool.build().context("cannot start the worker threads")?;
    pool.install(|| report_with(&args))
}

/// A build without the `report` feature: exit 2, saying how to get the
/// report.
#[cfg(not(feature = "report"))]
pub fn run(_args: ReportArgs) -> Result<Exit, Failure> {
    anyhow::bail!(
        "this urdf-tool was built without the PDF report (the `report` cargo feature); rebuild with the default features: cargo install urdf-tool"
    )
}

#[cfg(feature = "report")]
fn report_with(args: &ReportArgs) -> Result<Exit, Failure> {
    let to_stdout: Vec<&str> = [("-o", Some(&args.output)), ("--json", args.json.as_ref())]
        .into_iter()
        .filter(|(_, p)| p.is_some_and(|p| is_stdout(p)))
        .map(|(flag, _)| flag)
        .chain((args.format == SummaryFormat::Json).then_some("--format json"))
        .collect();
    if to_stdout.len() > 1 {
        anyhow::bail!(
            "only one output can go to standard output: {}",
            to_stdout.join(", ")
        );
    }
    let (file, model) = args.robot.load(args.quiet)?;
    let chain = args.chain.select(&model, args.quiet)?;
    let mut files = Vec::new();
    let mut template = match &args.template {
        Some(path) => Template::parse(&input_file(path, "template", &mut files)?)?,
        None => Template::default(),
    };
    if let Some(spec) = &args.payload {
        let p = super::dynamics::parse_payload(spec, None, chain.tip_link)?;
        template.robot.rated_payload_kg = p.mass;
        template.robot.rated_payload_com_m = [p.com.x, p.com.y, p.com.z];
    }
    let measurements = match &args.measurements {
        Some(path) => {
            let source = input_file(path, "measurements", &mut files)?;
            Some((
                path.display().to_string(),
                report::measure::parse(&source)?,
                report::measure::provenance(&source),
            ))
        }
        None => None,
    };
    let scene = args
        .scene
        .as_deref()
        .map(urdf_tool::collision::scene::Scene::load)
        .transpose()?;
    let mut plan = PlanInput::default();
    if let Some(path) = &args.waypoints {
        let context = (scene.as_ref(), template.test_load());
        match plan_in_process(
            args,
            path,
            &model,
            &chain,
            file.doc.source.text(),
            context,
            &mut files,
        )? {
            Some(p) => plan = p,
            None => return Ok(Exit::Findings),
        }
    }
    if let Some(path) = &args.plan_json {
        let s: urdf_tool::plan::Summary = json_file(path, "plan summary", &mut files)?;
        plan.summary = Some((path.display().to_string(), s));
    }
    if let Some(path) = &args.trajectory {
        let t: urdf_tool::plan::Trajectory = json_file(path, "trajectory", &mut files)?;
        if let Some(s) = t
            .samples
            .iter()
            .find(|s| [s.q.len(), s.qd.len(), s.qdd.len(), s.tau.len()] != [t.joints.len(); 4])
        {
            bail!(
                "{}: the sample at t = {} s does not have one q, qd, qdd and tau per joint ({} joints)",
                path.display(),
                s.t_s,
                t.joints.len()
            );
        }
        plan.trajectory = Some((path.display().to_string(), t));
    }
    let rendered = report::run(Inputs {
        urdf: &args.robot.robot,
        robot_file: &file,
        model: &model,
        chain: &chain,
        open: args.robot.open_options()?,
        max_file_size: args.robot.max_file_size,
        template,
        workspace: workspace::Options {
            samples: args.samples,
            seed: args.seed,
            voxel_edge_m: args.voxel,
            ..workspace::Options::default()
        },
        plan,
        scene: scene.as_ref(),
        measurements,
        files,
        command_line: std::env::args().collect(),
        working_directory: std::env::current_dir()
            .map_or_else(|e| format!("unknown ({e})"), |d| d.display().to_string()),
        source_date_epoch: source_date_epoch()?,
    })?;
    urdf_tool::atomic::write(&args.output, &rendered.pdf)
        .with_context(|| format!("cannot write {}", args.output.display()))?;
    let json = || -> Result<String, Failure> {
        Ok(serde_json::to_string_pretty(&rendered.report)? + "\n")
    };
    if let Some(path) = &args.json {
        urdf_tool::atomic::write(path, json()?.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if args.format == SummaryFormat::Json {
        print(&json()?);
    }
    let r = &rendered.report;
    if !args.quiet {
        eprintln!(
            "report: {} -> {} ({}; {} pages)",
            r.title.urdf,
            args.output.display(),
            r.overall.label(),
            rendered.pages
        );
    }
    Ok(if matches!(r.overall, Status::Fail | Status::Incomplete) {
        Exit::Findings
    } else {
        Exit::Clean
    })
}
