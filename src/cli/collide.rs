//! `urdf-tool collide`: self- and scene-collision queries at configurations.

use std::fmt::Write;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::Args;
use serde::Serialize;

use super::common::{Exit, Failure, Format, RobotArgs, print};
use super::input::{JointValueArgs, Notes, model_list, model_named, model_state};
use urdf_tool::collision::acm::{self, Acm, Reason};
use urdf_tool::collision::scene::Scene;
use urdf_tool::collision::{
    CollisionData, CollisionModel, CollisionOptions, MeshMode, Owner, Pairs, Proximity,
};
use urdf_tool::model::Model;

#[derive(Debug, Args)]
pub struct CollideArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Obstacles (JSON or YAML, poses in the root link frame); see docs/scene.md.
    #[arg(long, value_name = "SCENE")]
    scene: Option<PathBuf>,
    /// Positions of every independent joint of the robot, in model order
    /// (rad or m; `info` lists them). fk and ik's --q is the chain's.
    #[arg(
        long = "q-all",
        value_name = "V1,V2,..",
        allow_hyphen_values = true,
        conflicts_with = "input"
    )]
    q_all: Option<String>,
    /// The spelling before --q-all (hidden; it warns).
    #[arg(
        long = "q",
        hide = true,
        allow_hyphen_values = true,
        conflicts_with_all = ["input", "q_all"]
    )]
    q_old: Option<String>,
    #[command(flatten)]
    joint: JointValueArgs,
    /// Configurations, one per record: a CSV whose header names the joints
    /// (`NAME` or `q:NAME`; other columns are ignored), JSON lines
    /// {"q": {"NAME": value}}, or the JSON that ik and plan write. `-` reads
    /// standard input. A joint given no value is held at 0 brought into its
    /// range (stderr says which).
    #[arg(long, value_name = "FILE")]
    input: Option<PathBuf>,
    /// Report every pair closer than this, m.
    #[arg(long, value_name = "M", default_value_t = 0.02)]
    margin: f64,
    /// Disabled pairs from a JSON file (as --write-acm writes) or an SRDF's
    /// <disable_collisions>, instead of sampling; adjacent pairs are always
    /// disabled.
    #[arg(long, value_name = "FILE")]
    acm: Option<PathBuf>,
    /// Write the disabled-pair matrix used to this JSON file.
    #[arg(long, value_name = "FILE")]
    write_acm: Option<PathBuf>,
    /// Random configurations sampled for the disabled-pair matrix.
    #[arg(long, value_name = "N", default_value_t = 10_000)]
    samples: usize,
    /// Seed of the sampling.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Keep meshes as triangles (exact, slower) instead of convex hulls.
    #[arg(long)]
    exact_meshes: bool,
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Nothing on stderr but errors.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Serialize)]
struct PairOut<'a> {
    a: &'a str,
    b: &'a str,
    /// "self" (link-link) or "scene" (link-obstacle).
    kind: &'static str,
    /// Signed distance, m: negative when overlapping.
    distance: f64,
    /// m, when overlapping.
    penetration_depth: Option<f64>,
    /// Witness points, root frame, m.
    point_a: [f64; 3],
    point_b: [f64; 3],
}

#[derive(Serialize)]
struct ResultOut<'a> {
    in_collision: bool,
    min_distance: Option<PairOut<'a>>,
    within_margin: Vec<PairOut<'a>>,
}

#[derive(Serialize)]
struct Output<'a> {
    robot: &'a str,
    /// "convex-hull" or "triangle-mesh".
    meshes: &'static str,
    margin: f64,
    checked_object_pairs: Checked,
    disabled_link_pairs: usize,
    results: Vec<ResultOut<'a>>,
}

#[derive(Serialize)]
struct Checked {
    #[serde(rename = "self")]
    self_pairs: usize,
    scene: usize,
}

fn pair<'a>(model: &'a Model, cm: &'a CollisionModel, p: &Proximity) -> PairOut<'a> {
    PairOut {
        a: cm.owner_name(model, p.a),
        b: cm.owner_name(model, p.b),
        kind: if matches!(p.b, Owner::Obstacle(_)) {
            "scene"
        } else {
            "self"
        },
        distance: p.distance,
        penetration_depth: (p.distance < 0.0).then_some(-p.distance),
        point_a: p.point_a.into(),
        point_b: p.point_b.into(),
    }
}

fn describe(p: &PairOut<'_>) -> String {
    let f = |v: [f64; 3]| format!("({:.4}, {:.4}, {:.4})", v[0], v[1], v[2]);
    let what = match p.penetration_depth {
        Some(d) => format!("overlap {d:.4} m"),
        None => format!("{:.4} m apart", p.distance),
    };
    format!(
        "{} - {} ({}): {what}, points {} and {}",
        p.a,
        p.b,
        p.kind,
        f(p.point_a),
        f(p.point_b)
    )
}

fn render_text(out: &Output<'_>) -> String {
    let mut s = String::new();
    for (i, r) in out.results.iter().enumerate() {
        let _ = writeln!(
            s,
            "configuration {}: {}",
            i + 1,
            if r.in_collision {
                "IN COLLISION"
            } else {
                "collision-free"
            }
        );
        match &r.min_distance {
            Some(p) => {
                let _ = writeln!(s, "  closest: {}", describe(p));
            }
            None => {
                let _ = writeln!(s, "  no pairs to check");
            }
        }
        let _ = writeln!(
            s,
            "  {} pair{} closer than {} m",
            r.within_margin.len(),
            if r.within_margin.len() == 1 { "" } else { "s" },
            out.margin
        );
        for p in &r.within_margin {
            let _ = writeln!(s, "    {}", describe(p));
        }
    }
    s
}

fn render_csv(out: &Output<'_>) -> String {
    let mut s = String::from(
        "in_collision,min_distance_m,a,b,kind,ax,ay,az,bx,by,bz,pairs_within_margin\n",
    );
    for r in &out.results {
        let min = match &r.min_distance {
            Some(p) => format!(
                "{},{},{},{},{},{},{},{},{},{}",
                p.distance,
                p.a,
                p.b,
                p.kind,
                p.point_a[0],
                p.point_a[1],
                p.point_a[2],
                p.point_b[0],
                p.point_b[1],
                p.point_b[2]
            ),
            None => ",,,,,,,,,".to_string(),
        };
        let _ = writeln!(s, "{},{min},{}", r.in_collision, r.within_margin.len());
    }
    s
}

pub fn run(args: CollideArgs) -> Result<Exit, Failure> {
    if !(args.margin.is_finite() && args.margin >= 0.0) {
        bail!("--margin must be a distance >= 0 m, not {}", args.margin);
    }
    let (_, model) = args.robot.load(args.quiet)?;
    let scene = args.scene.as_deref().map(Scene::load).transpose()?;
    if args.q_old.is_some() {
        super::common::warn_all_joints_flag("q");
    }
    let listed = match args.q_all.as_ref().or(args.q_old.as_ref()) {
        Some(q) => Some(model_named(
            &model,
            &model_list(&model, q, "--q-all")?,
            "--q-all",
        )),
        None => None,
    };
    let Some(named) = args.joint.given(&model, listed, args.input.as_deref())? else {
        bail!("give the configuration with --q-all, --joint or --input");
    };
    let mut notes = Notes::default();
    let configurations: Vec<Vec<f64>> = named
        .into_iter()
        .map(|n| model_state(&model, &args.joint.on_top(&model, n)?, &mut notes).map(|s| s.q))
        .collect::<Result<_, _>>()?;
    notes.print(args.quiet);
    let options = CollisionOptions {
        meshes: if args.exact_meshes {
            MeshMode::TriangleMesh
        } else {
            MeshMode::ConvexHull
        },
    };
    let mut cm = CollisionModel::new(&model, scene.as_ref(), &options)?;
    if !args.quiet {
        for note in &cm.notes {
            eprintln!("note: {note}");
        }
    }
    let matrix = match &args.acm {
        Some(path) => {
            let mut loaded = Acm::load(path, &model)?;
            let adjacent = acm::compute(&model, &cm, 0, 0);
            let pairs = loaded.link_pairs(&model);
            for p in adjacent.disabled {
                let (a, b) = (
                    model.link_index(&p.link1).unwrap_or(0),
                    model.link_index(&p.link2).unwrap_or(0),
                );
                if !pairs.contains(&(a, b)) && !pairs.contains(&(b, a)) {
                    loaded.disabled.push(p);
                }
            }
            loaded
        }
        None => {
            // Sampling uses convex hulls whatever the query mode: it only
            // decides which pairs are worth checking.
            if args.exact_meshes {
                let hulls = CollisionModel::new(&model, None, &CollisionOptions::default())?;
                acm::compute(&model, &hulls, args.samples, args.seed)
            } else {
                acm::compute(&model, &cm, args.samples, args.seed)
            }
        }
    };
    if !args.quiet {
        let count = |r: Reason| matrix.disabled.iter().filter(|p| p.reason == r).count();
        eprintln!(
            "disabled pairs: {} of {} link pairs ({} adjacent, {} never and {} always in collision over {} samples, {} from file); meshes as {}",
            matrix.disabled.len(),
            cm.link_pairs().len(),
            count(Reason::Adjacent),
            count(Reason::Never),
            count(Reason::Always),
            matrix.samples,
            count(Reason::Default) + count(Reason::User),
            if args.exact_meshes {
                "triangle meshes"
            } else {
                "convex hulls"
            }
        );
    }
    if let Some(path) = &args.write_acm {
        urdf_tool::atomic::write(path, (matrix.to_json() + "\n").as_bytes())
            .with_context(|| format!("{}: cannot write", path.display()))?;
    }
    cm.disable(&matrix.link_pairs(&model));
    let mut data = CollisionData::new(&model, &cm);
    let mut any_collision = false;
    let results = configurations
        .iter()
        .map(|q| {
            cm.update(&model, &mut data, q);
            let min = cm.min_distance(&mut data, Pairs::All);
            let in_collision = min.is_some_and(|p| p.in_collision());
            any_collision |= in_collision;
            let within = cm.within(&mut data, Pairs::All, args.margin);
            ResultOut {
                in_collision,
                min_distance: min.map(|p| pair(&model, &cm, &p)),
                within_margin: within.iter().map(|p| pair(&model, &cm, p)).collect(),
            }
        })
        .collect();
    let out = Output {
        robot: &model.name,
        meshes: if args.exact_meshes {
            "triangle-mesh"
        } else {
            "convex-hull"
        },
        margin: args.margin,
        checked_object_pairs: Checked {
            self_pairs: cm.pair_count(Pairs::SelfOnly),
            scene: cm.pair_count(Pairs::SceneOnly),
        },
        disabled_link_pairs: matrix.disabled.len(),
        results,
    };
    match args.format {
        Format::Json => print(&serde_json::to_string_pretty(&out).context("JSON output")?),
        Format::Text => print(&render_text(&out)),
        Format::Csv => print(&render_csv(&out)),
    }
    Ok(if any_collision {
        Exit::Findings
    } else {
        Exit::Clean
    })
}
