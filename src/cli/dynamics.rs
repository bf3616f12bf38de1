//! `urdf-tool dynamics`: joint torques of the whole tree along a list of
//! states, with a payload, and the margins against the effort limits.

use std::fmt::Write;
use std::path::PathBuf;

use anyhow::{Context, anyhow, bail};
use clap::Args;
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use super::common::{Exit, Failure, Format, RobotArgs, print};
use super::input::{
    JointValueArgs, Notes, State, model_list, model_named, model_state, parse_list,
};
use urdf_tool::dynamics::{Dynamics, DynamicsData, DynamicsOptions, Payload, margins};
use urdf_tool::kinematics::default_tip;
use urdf_tool::units::JointUnits;

#[derive(Debug, Args)]
pub struct DynamicsArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// States, one per record: a CSV whose header names `q:NAME`,
    /// `qd:NAME`, `qdd:NAME` (a plain `NAME` is a position; other columns,
    /// such as plan's `tau:`, are ignored), JSON lines {"q": {..}, "qd":
    /// {..}, "qdd": {..}}, or the JSON that ik and plan write. `-` reads
    /// standard input. Missing rates are zero; a joint given no position is
    /// held at 0 brought into its range (stderr says which).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["q_all", "q_old"])]
    input: Option<PathBuf>,
    /// Positions of every independent joint of the robot, in model order
    /// (rad or m; `info` lists them). fk and ik's --q is the chain's.
    #[arg(long = "q-all", value_name = "V1,V2,..", allow_hyphen_values = true)]
    q_all: Option<String>,
    /// Velocities of every independent joint, with --q-all (rad/s or m/s)
    /// [default: zero].
    #[arg(long = "qd-all", value_name = "V1,V2,..", allow_hyphen_values = true)]
    qd_all: Option<String>,
    /// Accelerations of every independent joint, with --q-all (rad/s² or
    /// m/s²) [default: zero].
    #[arg(long = "qdd-all", value_name = "V1,V2,..", allow_hyphen_values = true)]
    qdd_all: Option<String>,
    #[command(flatten)]
    old: OldLists,
    #[command(flatten)]
    joint: JointValueArgs,
    /// A payload on the tip link: mass in kg, optionally its centre of mass
    /// in the tip frame in m, e.g. `2.5@0,0,0.1`.
    #[arg(long, value_name = "MASS[@X,Y,Z]")]
    payload: Option<String>,
    /// The payload's rotational inertia about its centre of mass in tip
    /// axes, kg·m²: `ixx,iyy,izz` or `ixx,iyy,izz,ixy,ixz,iyz` [default: a
    /// point mass].
    #[arg(
        long,
        value_name = "IXX,IYY,IZZ[,IXY,IXZ,IYZ]",
        requires = "payload",
        allow_hyphen_values = true
    )]
    payload_inertia: Option<String>,
    /// The link carrying the payload [default: the tool frame, as for fk].
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// Gravity acceleration in the root link frame, m/s².
    #[arg(
        long,
        value_name = "X,Y,Z",
        allow_hyphen_values = true,
        default_value = "0,0,-9.81"
    )]
    gravity: String,
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Nothing on stderr but errors.
    #[arg(long, short)]
    quiet: bool,
}

/// The spellings before --q-all (hidden; they warn): --q meant every
/// independent joint here but the chain's coordinates in fk and ik.
#[derive(Debug, Args)]
pub(super) struct OldLists {
    #[arg(
        long = "q",
        hide = true,
        allow_hyphen_values = true,
        conflicts_with = "q_all"
    )]
    q_old: Option<String>,
    #[arg(
        long = "qd",
        hide = true,
        allow_hyphen_values = true,
        conflicts_with = "qd_all"
    )]
    qd_old: Option<String>,
    #[arg(
        long = "qdd",
        hide = true,
        allow_hyphen_values = true,
        conflicts_with = "qdd_all"
    )]
    qdd_old: Option<String>,
}

impl OldLists {
    /// The lists given with the new or the old spelling, warning about the
    /// old one.
    pub(super) fn merge(
        &self,
        q: &Option<String>,
        qd: &Option<String>,
        qdd: &Option<String>,
    ) -> [Option<String>; 3] {
        let pick = |new: &Option<String>, old: &Option<String>, flag: &str| {
            if old.is_some() {
                super::common::warn_all_joints_flag(flag);
            }
            new.clone().or_else(|| old.clone())
        };
        [
            pick(q, &self.q_old, "q"),
            pick(qd, &self.qd_old, "qd"),
            pick(qdd, &self.qdd_old, "qdd"),
        ]
    }
}

#[derive(Serialize)]
struct PayloadOut<'a> {
    link: &'a str,
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
}

#[derive(Serialize)]
struct Result1 {
    tau: Vec<f64>,
    margin: Vec<Option<f64>>,
    binding_joint: Option<String>,
    max_margin: Option<f64>,
}

#[derive(Serialize)]
struct Output<'a> {
    robot: &'a str,
    /// m/s², root link frame.
    gravity: [f64; 3],
    payload: Option<PayloadOut<'a>>,
    joints: Vec<&'a str>,
    units: Vec<&'static str>,
    /// N·m or N; null where the joint has no positive effort limit.
    effort: Vec<Option<f64>>,
    results: Vec<Result1>,
}

fn three(s: &str, what: &str) -> Result<Vector3<f64>, Failure> {
    let v = parse_list(s, what)?;
    if v.len() != 3 || !v.iter().all(|x| x.is_finite()) {
        bail!("{what}: expected three finite numbers x,y,z, got `{s}`");
    }
    Ok(Vector3::new(v[0], v[1], v[2]))
}

pub(super) fn parse_payload(
    spec: &str,
    inertia: Option<&str>,
    link: usize,
) -> Result<Payload, Failure> {
    let (mass, com) = match spec.split_once('@') {
        Some((m, c)) => (m, Some(c)),
        None => (spec, None),
    };
    let mass: f64 = mass
        .trim()
        .parse()
        .map_err(|_| anyhow!("--payload: `{mass}` is not a mass in kg"))?;
    if !(mass.is_finite() && mass >= 0.0) {
        bail!("--payload: the mass must be a number >= 0 kg, not {mass}");
    }
    let com = match com {
        Some(c) => three(c, "--payload centre of mass")?,
        None => Vector3::zeros(),
    };
    let inertia = match inertia {
        None => Matrix3::zeros(),
        Some(s) => {
            let v = parse_list(s, "--payload-inertia")?;
            let (ixx, iyy, izz, ixy, ixz, iyz) = match v[..] {
                [a, b, c] => (a, b, c, 0.0, 0.0, 0.0),
                [a, b, c, d, e, f] => (a, b, c, d, e, f),
                _ => bail!(
                    "--payload-inertia: expected 3 or 6 numbers, got {}",
                    v.len()
                ),
            };
            Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
        }
    };
    Ok(Payload {
        link,
        mass,
        com,
        inertia,
    })
}

fn fmt_margin(m: Option<f64>) -> String {
    m.map_or("-".to_string(), |m| format!("{m:.3}"))
}

fn render_text(out: &Output<'_>) -> String {
    let mut s = String::new();
    let g = out.gravity;
    let _ = writeln!(
        s,
        "{}: gravity {} {} {} m/s² (root frame){}",
        out.robot,
        g[0],
        g[1],
        g[2],
        out.payload.as_ref().map_or(String::new(), |p| format!(
            "; payload {} kg at {} {} {} m on {}",
            p.mass, p.com[0], p.com[1], p.com[2], p.link
        ))
    );
    let width = out.joints.iter().map(|j| j.len()).max().unwrap_or(5).max(5);
    for (i, r) in out.results.iter().enumerate() {
        let _ = writeln!(
            s,
            "state {}: binding joint {} (margin {})",
            i + 1,
            r.binding_joint.as_deref().unwrap_or("-"),
            fmt_margin(r.max_margin)
        );
        let _ = writeln!(
            s,
            "  {:<width$} {:>14} {:>10} {:>8}",
            "joint", "tau", "effort", "margin"
        );
        for (k, joint) in out.joints.iter().enumerate() {
            let effort = out.effort[k].map_or("-".to_string(), |e| format!("{e}"));
            let unit = out.units[k];
            let _ = writeln!(
                s,
                "  {joint:<width$} {:>10.4} {unit:<3} {effort:>10} {:>8}",
                r.tau[k],
                fmt_margin(r.margin[k])
            );
        }
    }
    s
}

fn render_csv(out: &Output<'_>) -> String {
    let mut s = String::new();
    let header: Vec<String> = out
        .joints
        .iter()
        .map(|j| format!("tau:{j}"))
        .chain(out.joints.iter().map(|j| format!("margin:{j}")))
        .chain(["binding_joint".to_string(), "max_margin".to_string()])
        .collect();
    s.push_str(&header.join(","));
    s.push('\n');
    for r in &out.results {
        let cells: Vec<String> = r
            .tau
            .iter()
            .map(|t| t.to_string())
            .chain(
                r.margin
                    .iter()
                    .map(|m| m.map_or(String::new(), |m| m.to_string())),
            )
            .chain([
                r.binding_joint.clone().unwrap_or_default(),
                r.max_margin.map_or(String::new(), |m| m.to_string()),
            ])
            .collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

pub fn run(args: DynamicsArgs) -> Result<Exit, Failure> {
    let (_, model) = args.robot.load(args.quiet)?;
    let gravity = three(&args.gravity, "--gravity")?;
    let tip = match &args.tip {
        Some(name) => model.link_index(name).ok_or_else(|| {
            anyhow!(
                "--tip: no link named '{name}'{}",
                urdf_tool::names::hint(name, "links", model.links.iter().map(|l| l.name.as_str()))
            )
        })?,
        None => default_tip(&model, model.root_link),
    };
    let payload = args
        .payload
        .as_deref()
        .map(|p| parse_payload(p, args.payload_inertia.as_deref(), tip))
        .transpose()?;
    let options = DynamicsOptions { gravity, payload };
    let dynamics = Dynamics::new(&model, &options)?;
    let [q_all, qd_all, qdd_all] = args.old.merge(&args.q_all, &args.qd_all, &args.qdd_all);
    let listed = match &q_all {
        Some(q) => {
            let mut n = model_named(&model, &model_list(&model, q, "--q-all")?, "--q-all");
            for (list, slot, what) in [
                (&qd_all, &mut n.qd, "--qd-all"),
                (&qdd_all, &mut n.qdd, "--qdd-all"),
            ] {
                if let Some(l) = list {
                    *slot = model_named(&model, &model_list(&model, l, what)?, what).q;
                }
            }
            Some(n)
        }
        None => None,
    };
    let Some(named) = args.joint.given(&model, listed, args.input.as_deref())? else {
        bail!("give the states with --input, --q-all or --joint");
    };
    if q_all.is_none() && (qd_all.is_some() || qdd_all.is_some()) {
        bail!("--qd-all and --qdd-all go with --q-all");
    }
    let mut notes = Notes::default();
    let states: Vec<State> = named
        .into_iter()
        .map(|n| model_state(&model, &args.joint.on_top(&model, n)?, &mut notes))
        .collect::<Result<_, _>>()?;
    notes.print(args.quiet);
    let mut data = DynamicsData::new(&dynamics);
    let joints = model.coordinate_names();
    let mut over_limit = false;
    let results = states
        .iter()
        .map(|s| {
            let tau = dynamics.rnea(&mut data, &s.q, &s.qd, &s.qdd).to_vec();
            let m = margins(&model, &tau);
            over_limit |= m.binding.is_some_and(|(_, v)| v > 1.0);
            Result1 {
                tau,
                binding_joint: m.binding.map(|(k, _)| joints[k].to_string()),
                max_margin: m.binding.map(|(_, v)| v),
                margin: m.margin,
            }
        })
        .collect();
    let out = Output {
        robot: &model.name,
        gravity: gravity.into(),
        payload: payload.map(|p| PayloadOut {
            link: &model.links[p.link].name,
            mass: p.mass,
            com: p.com.into(),
            inertia: [0, 1, 2].map(|i| [p.inertia[(i, 0)], p.inertia[(i, 1)], p.inertia[(i, 2)]]),
        }),
        units: model
            .coordinates
            .iter()
            .map(|&j| JointUnits::of(!model.joints[j].joint_type.is_angular()).effort)
            .collect(),
        effort: model
            .coordinates
            .iter()
            .map(|&j| model.joints[j].usable_effort())
            .collect(),
        joints,
        results,
    };
    match args.format {
        Format::Json => print(&serde_json::to_string_pretty(&out).context("JSON output")?),
        Format::Text => print(&render_text(&out)),
        Format::Csv => print(&render_csv(&out)),
    }
    Ok(if over_limit {
        Exit::Findings
    } else {
        Exit::Clean
    })
}
