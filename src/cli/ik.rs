//! `urdf-tool ik`: inverse kinematics of the chain for pose targets.

use std::fmt::Write;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;
use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use serde::Serialize;

use super::common::{ChainArgs, Exit, Failure, Format, RobotArgs, TIMEOUT_IGNORED, print};
use super::input::{
    JointValueArgs, Named, Notes, chain_list, chain_q, parse_joint_value, parse_list, read_records,
};
use urdf_tool::diagnostic::LocatedError;
use urdf_tool::kinematics::Chain;
use urdf_tool::kinematics::ik::{DEFAULT_MAX_RESTARTS, IkOptions, IkResult, IkSolver};
use urdf_tool::located::Record;
use urdf_tool::model::{Model, Transform};
use urdf_tool::rng::Rng;

#[derive(Debug, Args)]
pub struct IkArgs {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    chain: ChainArgs,
    /// Target tip pose in the base frame: "x y z qx qy qz qw" (m; unit
    /// quaternion, normalised if not). Repeatable.
    #[arg(
        long,
        value_name = "\"X Y Z QX QY QZ QW\"",
        allow_hyphen_values = true,
        required_unless_present = "input"
    )]
    target: Vec<String>,
    /// Targets, one per record: a CSV with columns x,y,z,qx,qy,qz,qw (also
    /// fk's x_m.. and plan's tip_x..; seed columns named by joint, `NAME`,
    /// `q:NAME` or `seed:NAME`; other columns ignored), JSON lines
    /// {"xyz": [..], "quat_xyzw": [..], "seed": {"NAME": v}}, or the JSON
    /// that fk and plan write. `-` reads standard input.
    #[arg(long, value_name = "FILE", conflicts_with = "target")]
    input: Option<PathBuf>,
    /// Starting configuration in chain order [default: the middle of each
    /// joint's range].
    #[arg(long, value_name = "V1,V2,..", allow_hyphen_values = true)]
    seed_q: Option<String>,
    #[command(flatten)]
    joint: JointValueArgs,
    /// Seed of the random restarts (results are reproducible for a seed).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Restarts from random configurations per target before giving up (a
    /// count, not a time: the answer does not depend on the machine's load).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_RESTARTS)]
    max_restarts: usize,
    /// Ignored (with a warning): the search is capped by --max-restarts.
    #[arg(long, hide = true, value_name = "MS")]
    timeout_ms: Option<f64>,
    /// Position tolerance, m.
    #[arg(long, default_value_t = 1e-5)]
    pos_tol: f64,
    /// Rotation tolerance, rad.
    #[arg(long, default_value_t = 1e-5)]
    rot_tol: f64,
    /// Hold a chain joint at a value (rad or m): NAME=VALUE. Repeatable.
    #[arg(
        long,
        value_name = "NAME=VALUE",
        allow_hyphen_values = true,
        value_parser = parse_joint_value
    )]
    lock: Vec<(String, f64)>,
    /// Reach the target position only; ignore its orientation.
    #[arg(long)]
    position_only: bool,
    /// Weight of the orientation error against the position error (1 m ~ 1 rad).
    #[arg(long, default_value_t = 1.0)]
    orientation_weight: f64,
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// No chain description on stderr.
    #[arg(long, short)]
    quiet: bool,
}

struct Target {
    at: String,
    pose: Transform,
    seed: Option<Vec<f64>>,
}

fn pose_from(values: &[f64]) -> Result<Transform, String> {
    let [x, y, z, qx, qy, qz, qw] = values else {
        return Err(format!(
            "a target is 7 numbers x y z qx qy qz qw, got {}",
            values.len()
        ));
    };
    let q = Quaternion::new(*qw, *qx, *qy, *qz);
    let norm = q.norm();
    if !(norm.is_finite() && norm > 1e-9 && values.iter().all(|v| v.is_finite())) {
        return Err("the target must be finite with a non-zero quaternion".into());
    }
    let rotation = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
    Ok(Transform::from_parts(
        Translation3::new(*x, *y, *z),
        rotation,
    ))
}

/// The names a pose's seven numbers go by in the files our commands write
/// (fk's CSV `x_m` and JSON `translation`, plan's `tip_x` and
/// `tip_xyz_m`) and in hand-written targets (`x`, `xyz`).
const POSE_NAMES: [[&str; 6]; 7] = [
    [
        "x",
        "x_m",
        "tip_x",
        "translation[0]",
        "xyz[0]",
        "tip_xyz_m[0]",
    ],
    [
        "y",
        "y_m",
        "tip_y",
        "translation[1]",
        "xyz[1]",
        "tip_xyz_m[1]",
    ],
    [
        "z",
        "z_m",
        "tip_z",
        "translation[2]",
        "xyz[2]",
        "tip_xyz_m[2]",
    ],
    [
        "qx",
        "tip_qx",
        "quaternion_xyzw[0]",
        "quat_xyzw[0]",
        "tip_quat_xyzw[0]",
        "quat[0]",
    ],
    [
        "qy",
        "tip_qy",
        "quaternion_xyzw[1]",
        "quat_xyzw[1]",
        "tip_quat_xyzw[1]",
        "quat[1]",
    ],
    [
        "qz",
        "tip_qz",
        "quaternion_xyzw[2]",
        "quat_xyzw[2]",
        "tip_quat_xyzw[2]",
        "quat[2]",
    ],
    [
        "qw",
        "tip_qw",
        "quaternion_xyzw[3]",
        "quat_xyzw[3]",
        "tip_quat_xyzw[3]",
        "quat[3]",
    ],
];

/// A target's pose from a record, and its seed: chain joints named
/// `seed:NAME`, else `q:NAME` or a plain `NAME` (the rest from `seed`).
fn record_target(
    r: &Record,
    model: &Model,
    chain: &Chain,
    seed: &[f64],
) -> Result<Target, Failure> {
    let mut pose = Vec::with_capacity(7);
    for names in &POSE_NAMES {
        match r.first_number(names)? {
            Some(v) => pose.push(v),
            None => {
                return Err(LocatedError::new(
                    r.at.clone(),
                    format!(
                        "no `{}` value (a target needs x y z qx qy qz qw; also read as {})",
                        names[0],
                        names[1..].join(", ")
                    ),
                )
                .into());
            }
        }
    }
    let mut seed = seed.to_vec();
    let mut seeded = false;
    for (i, name) in chain.coordinate_names(model).iter().enumerate() {
        if let Some(v) = r.first_number(&[&format!("seed:{name}"), &format!("q:{name}"), name])? {
            seed[i] = v;
            seeded = true;
        }
    }
    Ok(Target {
        pose: pose_from(&pose).map_err(|message| LocatedError::new(r.at.clone(), message))?,
        at: r.at.to_string(),
        seed: seeded.then_some(seed),
    })
}

fn targets(
    args: &IkArgs,
    model: &Model,
    chain: &Chain,
    seed: &[f64],
) -> Result<Vec<Target>, Failure> {
    if let Some(path) = &args.input {
        return read_records(path)?
            .iter()
            .map(|r| record_target(r, model, chain, seed))
            .collect();
    }
    args.target
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let at = format!("--target #{}", i + 1);
            Ok(Target {
                pose: pose_from(&parse_list(t, &at)?).map_err(|e| anyhow!("{at}: {e}"))?,
                at,
                seed: None,
            })
        })
        .collect()
}

/// A warning for targets far beyond what the chain can reach, guessing
/// millimetres when that would be in reach.
fn reach_warnings(targets: &[Target], chain: &Chain) -> Vec<String> {
    let reach = chain.reach_bound();
    targets
        .iter()
        .filter_map(|t| {
            let d = t.pose.translation.vector.norm();
            (d > 2.0 * reach + 0.1).then(|| {
                let guess = if d / 1000.0 <= reach {
                    format!("; values are in m: did you mean {d:.1} mm = {:.4} m?", d / 1000.0)
                } else {
                    " (values are in m)".to_string()
                };
                format!(
                    "warning: {}: the target is {d:.4} m from the base origin, and the chain reaches at most {reach:.4} m{guess}",
                    t.at
                )
            })
        })
        .collect()
}

fn options(args: &IkArgs, model: &Model, chain: &Chain) -> Result<IkOptions, Failure> {
    let names = chain.coordinate_names(model);
    let locked = args
        .lock
        .iter()
        .map(|(name, v)| {
            let i = names.iter().position(|n| n == name).ok_or_else(|| {
                anyhow!(
                    "--lock {name}={v}: '{name}' is not a coordinate of the chain{}",
                    urdf_tool::names::hint(name, "chain's coordinates", names.iter().copied())
                )
            })?;
            Ok((i, *v))
        })
        .collect::<Result<Vec<_>, Failure>>()?;
    if args.timeout_ms.is_some() {
        eprintln!("{TIMEOUT_IGNORED}");
    }
    Ok(IkOptions {
        position_tolerance: args.pos_tol,
        rotation_tolerance: args.rot_tol,
        max_restarts: args.max_restarts,
        position_only: args.position_only,
        orientation_weight: args.orientation_weight,
        locked,
        ..IkOptions::default()
    })
}

#[derive(Serialize)]
struct Output<'a> {
    base: &'a str,
    tip: &'a str,
    joints: Vec<&'a str>,
    results: Vec<IkResult>,
}

fn render_text(out: &Output<'_>, targets: &[Target]) -> String {
    let mut s = String::new();
    for (r, t) in out.results.iter().zip(targets) {
        let _ = writeln!(
            s,
            "{}: {} (position error {:.3e} m, rotation error {:.3e} rad, {} iterations, {} restarts, {:.0} us)",
            t.at,
            if r.converged {
                "converged"
            } else {
                "NOT converged"
            },
            r.position_error_m,
            r.rotation_error_rad,
            r.iterations,
            r.restarts,
            r.time_us
        );
        for (name, v) in out.joints.iter().zip(&r.q) {
            let _ = writeln!(s, "  {name} = {v:.9}");
        }
    }
    let failed = out.results.iter().filter(|r| !r.converged).count();
    let _ = writeln!(
        s,
        "{} of {} targets converged",
        out.results.len() - failed,
        out.results.len()
    );
    s
}

fn render_csv(out: &Output<'_>) -> String {
    let mut s =
        String::from("converged,position_error_m,rotation_error_rad,iterations,restarts,time_us");
    for j in &out.joints {
        let _ = write!(s, ",{j}");
    }
    s.push('\n');
    for r in &out.results {
        let _ = write!(
            s,
            "{},{},{},{},{},{}",
            r.converged,
            r.position_error_m,
            r.rotation_error_rad,
            r.iterations,
            r.restarts,
            r.time_us
        );
        for v in &r.q {
            let _ = write!(s, ",{v}");
        }
        s.push('\n');
    }
    s
}

pub fn run(args: IkArgs) -> Result<Exit, Failure> {
    let (_, model) = args.robot.load(args.quiet)?;
    let chain = args.chain.select(&model, args.quiet)?;
    let options = options(&args, &model, &chain)?;
    let seed = match &args.seed_q {
        Some(s) => chain_list(&model, &chain, s, "--seed-q")?,
        None => Named::flags("the seed"),
    };
    let mut seed = args.joint.on_top(&model, seed)?;
    // Unnamed coordinates start from the middle of their range.
    let names = chain.coordinate_names(&model);
    for (name, mid) in names.iter().zip(chain.midpoint()) {
        seed.q.entry(name.to_string()).or_insert(mid);
    }
    let mut notes = Notes::default();
    let default_seed = chain_q(&model, &chain, &seed, &mut notes)?;
    notes.print(args.quiet);
    let targets = targets(&args, &model, &chain, &default_seed)?;
    if !args.quiet {
        for w in reach_warnings(&targets, &chain) {
            eprintln!("{w}");
        }
    }
    let mut solver = IkSolver::new(&chain);
    let results: Vec<IkResult> = targets
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let seed_q = t.seed.as_deref().unwrap_or(&default_seed);
            let stream = Rng::stream(args.seed, i as u64).next_u64();
            solver.solve(&t.pose, seed_q, stream, &options)
        })
        .collect();
    let all_converged = results.iter().all(|r| r.converged);
    let out = Output {
        base: &model.links[chain.base_link].name,
        tip: &model.links[chain.tip_link].name,
        joints: chain.coordinate_names(&model),
        results,
    };
    match args.format {
        Format::Json => print(&serde_json::to_string_pretty(&out)?),
        Format::Text => print(&render_text(&out, &targets)),
        Format::Csv => print(&render_csv(&out)),
    }
    Ok(if all_converged {
        Exit::Clean
    } else {
        Exit::Findings
    })
}
