//! `urdf-tool info`: the robot at a glance.

use std::fmt::Write;

use clap::Args;
use serde::Serialize;

use super::common::{ChainArgs, Exit, Failure, RobotArgs, describe_chain, print};
use urdf_tool::kinematics::Chain;
use urdf_tool::model::{Coordinate, Model, Shape};
use urdf_tool::packages::MeshResolution;
use urdf_tool::units::JointUnits;

#[derive(Debug, Args)]
pub struct InfoArgs {
    #[command(flatten)]
    robot: RobotArgs,
    #[command(flatten)]
    chain: ChainArgs,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: InfoFormat,
    /// Nothing on stderr but errors.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum InfoFormat {
    Text,
    Json,
}

#[derive(Serialize)]
struct JointRow<'a> {
    name: &'a str,
    #[serde(rename = "type")]
    joint_type: &'a str,
    parent: &'a str,
    child: &'a str,
    /// Unit axis in the joint frame.
    axis: [f64; 3],
    /// rad or m; null when the joint has no position limits.
    lower: Option<f64>,
    upper: Option<f64>,
    /// N·m or N.
    effort: Option<f64>,
    /// rad/s or m/s.
    velocity: Option<f64>,
    /// "rad" or "m".
    unit: &'a str,
    mimic: Option<MimicRow<'a>>,
    independent: bool,
    in_chain: bool,
}

#[derive(Serialize)]
struct MimicRow<'a> {
    joint: &'a str,
    multiplier: f64,
    offset: f64,
}

#[derive(Serialize)]
struct MeshRow<'a> {
    link: &'a str,
    kind: &'a str,
    uri: &'a str,
    /// "found", "not-found", "unresolved-package", "unsupported-uri".
    status: &'a str,
    path: Option<String>,
}

#[derive(Serialize)]
struct Info<'a> {
    robot: &'a str,
    file: String,
    root: &'a str,
    base: &'a str,
    tip: &'a str,
    chain_joints: Vec<&'a str>,
    dof: usize,
    independent_joints: Vec<&'a str>,
    link_count: usize,
    joint_count: usize,
    total_mass_kg: f64,
    joints: Vec<JointRow<'a>>,
    meshes: Vec<MeshRow<'a>>,
}

fn collect<'a>(model: &'a Model, chain: &Chain) -> Info<'a> {
    let joints = model
        .joints
        .iter()
        .enumerate()
        .map(|(j, joint)| {
            let unit = JointUnits::of(!joint.joint_type.is_angular()).position;
            let limits = joint.limits;
            let bounded = joint.is_bounded();
            JointRow {
                name: &joint.name,
                joint_type: joint.joint_type.as_str(),
                parent: &model.links[joint.parent_link].name,
                child: &model.links[joint.child_link].name,
                axis: [joint.axis.x, joint.axis.y, joint.axis.z],
                lower: limits.filter(|_| bounded).map(|l| l.lower),
                upper: limits.filter(|_| bounded).map(|l| l.upper),
                effort: limits.map(|l| l.effort),
                velocity: limits.map(|l| l.velocity),
                unit,
                mimic: joint.mimic.as_ref().map(|(leader, m, o)| MimicRow {
                    joint: leader,
                    multiplier: *m,
                    offset: *o,
                }),
                independent: matches!(joint.coordinate, Coordinate::Independent(_)),
                in_chain: chain.path_joints.contains(&j),
            }
        })
        .collect();
    let mut meshes = Vec::new();
    for link in &model.links {
        for (kind, list) in [("visual", &link.visuals), ("collision", &link.collisions)] {
            for g in list {
                if let Shape::Mesh {
                    filename,
                    resolution,
                    ..
                } = &g.shape
                {
                    let (status, path) = match resolution {
                        MeshResolution::Found(p) => ("found", Some(p)),
                        MeshResolution::NotFound(p) => ("not-found", Some(p)),
                        MeshResolution::UnresolvedPackage { .. } => ("unresolved-package", None),
                        MeshResolution::UnsupportedUri(_) => ("unsupported-uri", None),
                        MeshResolution::OutsideSandbox(p) => ("outside-sandbox", Some(p)),
                    };
                    meshes.push(MeshRow {
                        link: &link.name,
                        kind,
                        uri: filename,
                        status,
                        path: path.map(|p| p.display().to_string()),
                    });
                }
            }
        }
    }
    Info {
        robot: &model.name,
        file: model.path.display().to_string(),
        root: &model.links[model.root_link].name,
        base: &model.links[chain.base_link].name,
        tip: &model.links[chain.tip_link].name,
        chain_joints: chain.coordinate_names(model),
        dof: chain.dof(),
        independent_joints: model.coordinate_names(),
        link_count: model.links.len(),
        joint_count: model.joints.len(),
        total_mass_kg: model.total_mass(),
        joints,
        meshes,
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |v| format!("{v}"))
}

fn render_text(info: &Info<'_>, model: &Model, chain: &Chain, args: &ChainArgs) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "robot: {} ({})", info.robot, info.file);
    let _ = writeln!(s, "root link: {}", info.root);
    let _ = writeln!(s, "{}", describe_chain(model, chain, args));
    let counts = |t: &str| {
        model
            .joints
            .iter()
            .filter(|j| j.joint_type.as_str() == t)
            .count()
    };
    let _ = writeln!(
        s,
        "links: {}, joints: {} ({} revolute, {} continuous, {} prismatic, {} fixed, {} floating, {} planar)",
        info.link_count,
        info.joint_count,
        counts("revolute"),
        counts("continuous"),
        counts("prismatic"),
        counts("fixed"),
        counts("floating"),
        counts("planar")
    );
    let _ = writeln!(
        s,
        "independent coordinates (whole tree): {} ({})",
        info.independent_joints.len(),
        info.independent_joints.join(", ")
    );
    let _ = writeln!(s, "total mass: {:.6} kg", info.total_mass_kg);
    let _ = writeln!(
        s,
        "\njoints (limits in rad or m, effort in N·m or N, velocity in rad/s or m/s; * = on the chain):"
    );
    let rows: Vec<[String; 8]> = info
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            [
                format!("{}{}", if j.in_chain { "*" } else { " " }, j.name),
                j.joint_type.to_string(),
                if model.joints[k].joint_type.is_moving() {
                    format!("{} {} {}", j.axis[0], j.axis[1], j.axis[2])
                } else {
                    "-".to_string()
                },
                fmt_opt(j.lower),
                fmt_opt(j.upper),
                fmt_opt(j.effort),
                fmt_opt(j.velocity),
                j.mimic.as_ref().map_or("-".to_string(), |m| {
                    format!("{} x{} {:+}", m.joint, m.multiplier, m.offset)
                }),
            ]
        })
        .collect();
    let header = [
        "joint", "type", "axis", "lower", "upper", "effort", "velocity", "mimic",
    ]
    .map(str::to_string);
    s.push_str(&table(&header, &rows));
    let _ = writeln!(s, "\nmeshes: {}", info.meshes.len());
    for m in &info.meshes {
        let _ = writeln!(
            s,
            "  {:<24} {:<9} {:<18} {}{}",
            m.link,
            m.kind,
            m.status,
            m.uri,
            m.path
                .as_ref()
                .filter(|_| m.status != "found")
                .map(|p| format!(" (looked at {p})"))
                .unwrap_or_default()
        );
    }
    s
}

/// Left-aligned columns separated by two spaces.
fn table<const N: usize>(header: &[String; N], rows: &[[String; N]]) -> String {
    let mut widths = header.each_ref().map(|h| h.chars().count());
    for r in rows {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let mut s = String::new();
    for r in std::iter::once(header).chain(rows) {
        let line: Vec<String> = r
            .iter()
            .zip(widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect();
        let _ = writeln!(s, "  {}", line.join("  ").trim_end());
    }
    s
}

/// Shows whatever `validate` can build a model of; exits 1 when reading or
/// building it found errors (printed on stderr), as `validate` would.
pub fn run(args: InfoArgs) -> Result<Exit, Failure> {
    let (_, model, findings) = args.robot.load_lenient(args.quiet)?;
    let chain = Chain::select(
        &model,
        args.chain.base.as_deref(),
        args.chain.tip.as_deref(),
    )?;
    let info = collect(&model, &chain);
    match args.format {
        InfoFormat::Json => print(&serde_json::to_string_pretty(&info)?),
        InfoFormat::Text => print(&render_text(&info, &model, &chain, &args.chain)),
    }
    let errors = findings
        .iter()
        .any(|d| d.severity == urdf_tool::diagnostic::Severity::Error);
    Ok(if errors { Exit::Findings } else { Exit::Clean })
}
