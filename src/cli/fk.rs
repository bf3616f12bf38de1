//! `urdf-tool fk`: forward kinematics of the chain.

use std::fmt::Write;
use std::path::PathBuf;

use clap::{ArgGroup, Args};
use nalgebra::{Matrix6xX, UnitQuaternion};
use serde::Serialize;

use super::common::{ChainArgs, Exit, Failure, Format, RobotArgs, print};
use super::input::{JointValueArgs, Notes, chain_list, chain_q};
use urdf_tool::kinematics::{Chain, ChainData};
use urdf_tool::model::Transform;

#[derive(Debug, Args)]
// `joints` is the flattened `--joint` (JointValueArgs), named by its field.
#[command(group(ArgGroup::new("values").required(true).multiple(true).args(["q", "joints", "input"])))]
pub struct FkArgs {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    chain: ChainArgs,
    /// Joint values of the chain's coordinates, in chain order (rad or m),
    /// comma or space separated.
    #[arg(
        long,
        value_name = "V1,V2,..",
        allow_hyphen_values = true,
        conflicts_with = "input"
    )]
    q: Option<String>,
    #[command(flatten)]
    joint: JointValueArgs,
    /// Configurations, one per record: a CSV whose header names the joints
    /// (`NAME` or `q:NAME`; other columns are ignored), JSON lines
    /// {"q": {"NAME": value}}, or the JSON that ik and plan write. `-` reads
    /// standard input. A chain joint given no value is held at 0 brought
    /// into its range (stderr says which).
    #[arg(long, value_name = "FILE")]
    input: Option<PathBuf>,
    /// Also output the 6xN geometric Jacobian in the base frame.
    #[arg(long)]
    jacobian: bool,
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// No chain description on stderr.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Serialize)]
pub(super) struct Pose {
    /// m, tip origin in the base frame.
    translation: [f64; 3],
    /// Row-major; columns are the tip axes in base coordinates.
    rotation: [[f64; 3]; 3],
    quaternion_xyzw: [f64; 4],
    #[serde(skip_serializing_if = "Option::is_none")]
    jacobian: Option<Vec<Vec<f64>>>,
}

/// Quaternion `[x, y, z, w]` with `w >= 0`.
pub(super) fn quaternion_xyzw(t: &Transform) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&t.rotation);
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.i, s * q.j, s * q.k, s * q.w]
}

impl Pose {
    fn new(t: &Transform, jacobian: Option<&Matrix6xX<f64>>) -> Self {
        let r = t.rotation.matrix();
        Self {
            translation: t.translation.vector.into(),
            rotation: [0, 1, 2].map(|i| [r[(i, 0)], r[(i, 1)], r[(i, 2)]]),
            quaternion_xyzw: quaternion_xyzw(t),
            jacobian: jacobian.map(|j| {
                (0..6)
                    .map(|r| (0..j.ncols()).map(|c| j[(r, c)]).collect())
                    .collect()
            }),
        }
    }
}

#[derive(Serialize)]
struct Output<'a> {
    base: &'a str,
    tip: &'a str,
    joints: Vec<&'a str>,
    poses: Vec<Pose>,
}

const JACOBIAN_ROWS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

fn render_text(out: &Output<'_>) -> String {
    let mut s = String::new();
    for (i, p) in out.poses.iter().enumerate() {
        let _ = writeln!(s, "pose {} of {} in {}:", i + 1, out.tip, out.base);
        let t = p.translation;
        let _ = writeln!(s, "  translation [m]: {:.9} {:.9} {:.9}", t[0], t[1], t[2]);
        let _ = writeln!(
            s,
            "  rotation (rows; columns are the tip axes in base coordinates):"
        );
        for row in &p.rotation {
            let _ = writeln!(s, "    {:>13.9} {:>13.9} {:>13.9}", row[0], row[1], row[2]);
        }
        let q = p.quaternion_xyzw;
        let _ = writeln!(
            s,
            "  quaternion xyzw: {:.9} {:.9} {:.9} {:.9}",
            q[0], q[1], q[2], q[3]
        );
        if let Some(j) = &p.jacobian {
            let _ = writeln!(
                s,
                "  jacobian in {} axes (rows vx vy vz [m/s], wx wy wz [rad/s], per unit rate of: {}):",
                out.base,
                out.joints.join(", ")
            );
            for (name, row) in JACOBIAN_ROWS.iter().zip(j) {
                let cells: Vec<String> = row.iter().map(|v| format!("{v:>13.9}")).collect();
                let _ = writeln!(s, "    {name} {}", cells.join(" "));
            }
        }
    }
    s
}

fn render_csv(out: &Output<'_>) -> String {
    let mut s = String::from("x_m,y_m,z_m,qx,qy,qz,qw");
    let with_jacobian = out.poses.first().is_some_and(|p| p.jacobian.is_some());
    if with_jacobian {
        for r in JACOBIAN_ROWS {
            for j in &out.joints {
                let _ = write!(s, ",J_{r}_{j}");
            }
        }
    }
    s.push('\n');
    for p in &out.poses {
        let cells: Vec<String> = p
            .translation
            .iter()
            .chain(&p.quaternion_xyzw)
            .chain(p.jacobian.iter().flatten().flatten())
            .map(|v| v.to_string())
            .collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

pub fn run(args: FkArgs) -> Result<Exit, Failure> {
    let (_, model) = args.robot.load(args.quiet)?;
    let chain: Chain = args.chain.select(&model, args.quiet)?;
    let listed = args
        .q
        .as_deref()
        .map(|q| chain_list(&model, &chain, q, "--q"))
        .transpose()?;
    let Some(named) = args.joint.given(&model, listed, args.input.as_deref())? else {
        unreachable!("clap's `values` group requires --q, --joint or --input");
    };
    let mut notes = Notes::default();
    let configurations: Vec<Vec<f64>> = named
        .into_iter()
        .map(|n| chain_q(&model, &chain, &args.joint.on_top(&model, n)?, &mut notes))
        .collect::<Result<_, _>>()?;
    notes.print(args.quiet);
    let mut data = ChainData::new(&chain);
    let mut jac = Matrix6xX::zeros(chain.dof());
    let poses = configurations
        .iter()
        .map(|q| {
            if args.jacobian {
                let t = chain.jacobian(&mut data, q, &mut jac);
                Pose::new(&t, Some(&jac))
            } else {
                Pose::new(&chain.forward(q), None)
            }
        })
        .collect();
    let out = Output {
        base: &model.links[chain.base_link].name,
        tip: &model.links[chain.tip_link].name,
        joints: chain.coordinate_names(&model),
        poses,
    };
    match args.format {
        Format::Json => print(&serde_json::to_string_pretty(&out)?),
        Format::Text => print(&render_text(&out)),
        Format::Csv => print(&render_csv(&out)),
    }
    Ok(Exit::Clean)
}
