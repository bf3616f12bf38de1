//! `urdf-tool ik`: inverse kinematics of the chain for pose targets.

use std::collections::HashMap;
use std::fmt::Write;
use std::path::PathBuf;

use anyhow::{anyhow, bail};
use clap::Args;
use nalgebra::{Quaternion, Translation3, UnitQuaternion};
use serde::Serialize;

use super::common::{ChainArgs, Exit, Failure, Format, RobotArgs, TIMEOUT_IGNORED, print};
use super::input::{parse_list, read_records};
use urdf_tool::kinematics::Chain;
use urdf_tool::kinematics::ik::{DEFAULT_MAX_RESTARTS, IkOptions, IkResult, IkSolver};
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
    /// CSV with columns x,y,z,qx,qy,qz,qw (optional seed columns named by
    /// joint), or JSON lines {"xyz": [..], "quat_xyzw": [..], "seed": {"joint": v}}.
    #[arg(long, value_name = "FILE", conflicts_with = "target")]
    input: Option<PathBuf>,
    /// Starting configuration in chain order [default: the middle of each
    /// joint's range].
    #[arg(long, value_name = "V1,V2,..", allow_hyphen_values = true)]
    seed_q: Option<String>,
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
    /// Hold a joint at a value (rad or m): JOINT=VALUE. Repeatable.
    #[arg(long, value_name = "JOINT=VALUE")]
    lock: Vec<String>,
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

fn pose_from(values: &[f64], at: &str) -> Result<Transform, Failure> {
    let [x, y, z, qx, qy, qz, qw] = values else {
        bail!(
            "{at}: a target is 7 numbers x y z qx qy qz qw, got {}",
            values.len()
        );
    };
    let q = Quaternion::new(*qw, *qx, *qy, *qz);
    let norm = q.norm();
    if !(norm.is_finite() && norm > 1e-9 && values.iter().all(|v| v.is_finite())) {
        bail!("{at}: the target must be finite with a non-zero quaternion");
    }
    let rotation = UnitQuaternion::from_quaternion(q).to_rotation_matrix();
    Ok(Transform::from_parts(
        Translation3::new(*x, *y, *z),
        rotation,
    ))
}

fn flatten_target(v: &serde_json::Value) -> Result<HashMap<String, f64>, String> {
    let mut out = HashMap::new();
    let list = |key: &str, n: usize| -> Result<Vec<f64>, String> {
        let a = v
            .get(key)
            .and_then(|a| a.as_array())
            .ok_or_else(|| format!("expected `{key}`: an array of {n} numbers"))?;
        let nums: Option<Vec<f64>> = a.iter().map(|x| x.as_f64()).collect();
        nums.filter(|n2| n2.len() == n)
            .ok_or_else(|| format!("`{key}` must hold {n} numbers"))
    };
    for (k, val) in ["x", "y", "z"].iter().zip(list("xyz", 3)?) {
        out.insert(k.to_string(), val);
    }
    for (k, val) in ["qx", "qy", "qz", "qw"].iter().zip(list("quat_xyzw", 4)?) {
        out.insert(k.to_string(), val);
    }
    if let Some(seed) = v.get("seed").and_then(|s| s.as_object()) {
        for (k, val) in seed {
            let x = val
                .as_f64()
                .ok_or_else(|| format!("seed value of `{k}` is not a number"))?;
            out.insert(k.clone(), x);
        }
    }
    Ok(out)
}

fn targets(args: &IkArgs, model: &Model, chain: &Chain) -> Result<Vec<Target>, Failure> {
    if let Some(path) = &args.input {
        let names = chain.coordinate_names(model);
        return read_records(path, &flatten_target)?
            .into_iter()
            .map(|r| {
                let get = |k: &str| {
                    r.values
                        .get(k)
                        .copied()
                        .ok_or_else(|| anyhow!("{}: no `{k}` value", r.at))
                };
                let values = ["x", "y", "z", "qx", "qy", "qz", "qw"]
                    .iter()
                    .map(|k| get(k))
                    .collect::<Result<Vec<_>, _>>()?;
                let present = names.iter().filter(|n| r.values.contains_key(**n)).count();
                let seed = match present {
                    0 => None,
                    n if n == names.len() => Some(names.iter().map(|n| r.values[*n]).collect()),
                    _ => bail!(
                        "{}: seed columns must name every chain joint ({}) or none",
                        r.at,
                        names.join(", ")
                    ),
                };
                Ok(Target {
                    pose: pose_from(&values, &r.at)?,
                    at: r.at,
                    seed,
                })
            })
            .collect();
    }
    args.target
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let at = format!("--target #{}", i + 1);
            Ok(Target {
                pose: pose_from(&parse_list(t, &at)?, &at)?,
                at,
                seed: None,
            })
        })
        .collect()
}

fn options(args: &IkArgs, model: &Model, chain: &Chain) -> Result<IkOptions, Failure> {
    let names = chain.coordinate_names(model);
    let locked = args
        .lock
        .iter()
        .map(|l| {
            let (name, value) = l
                .split_once('=')
                .ok_or_else(|| anyhow!("--lock {l}: expected JOINT=VALUE"))?;
            let i = names
                .iter()
                .position(|n| *n == name.trim())
                .ok_or_else(|| {
                    anyhow!(
                        "--lock {l}: '{name}' is not a coordinate of the chain ({})",
                        names.join(", ")
                    )
                })?;
            let v = value
                .trim()
                .parse::<f64>()
                .map_err(|_| anyhow!("--lock {l}: `{value}` is not a number"))?;
            Ok((i, v))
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
    let targets = targets(&args, &model, &chain)?;
    let default_seed = match &args.seed_q {
        Some(s) => super::input::q_from_list(&chain, &model, s)?,
        None => chain.midpoint(),
    };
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
