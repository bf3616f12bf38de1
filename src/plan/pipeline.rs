//! The pipeline as library calls: [`plan`] (limits, nodes, pieces,
//! parameterisation, sampling) and [`run`] (plan, then clearance with its
//! null-space repair, the workspace region, collision risk and takt).

use std::time::Instant;

use super::feasibility::{Timing, time_parameterise};
use super::path::Path;
use super::topp::{Limits, Torques};
use super::{
    MoveitLimits, Options, PlanError, StepTimes, Summary, Trajectory, Waypoints, check, limits,
    nodes, repair,
};
use crate::dynamics::{Dynamics, DynamicsOptions, Payload};
use crate::kinematics::Chain;
use crate::model::{Model, Transform, values};

/// Everything `plan` computed, ready to be written.
pub struct Plan {
    /// The geometric path through the waypoints.
    pub path: Path,
    /// Its time parameterisation.
    pub timing: Timing,
    /// The trajectory resampled at the fixed time step.
    pub trajectory: Trajectory,
    /// The limits the plan was made under (scales applied).
    pub limits: Limits,
    /// Wall time of each step, ms.
    pub step_times: StepTimes,
    /// (piece, waypoint index) of each `lin` piece of `path`.
    pub lin_pieces: Vec<(usize, usize)>,
}

impl Plan {
    /// When the trajectory runs each `lin` segment.
    pub fn lin_segments(&self) -> Vec<super::LinSegment> {
        let offsets = &self.timing.offsets;
        self.lin_pieces
            .iter()
            .filter(|&&(k, _)| k + 1 < offsets.len())
            .map(|&(k, w)| super::LinSegment {
                waypoint: w + 1,
                start_s: offsets[k],
                end_s: offsets[k + 1],
            })
            .collect()
    }
}

/// Plans `waypoints` on `chain`: path, time parameterisation and the
/// resampled trajectory with torques and tip poses (no collision or
/// workspace checks: [`check`] adds those).
pub fn plan(
    model: &Model,
    chain: &Chain,
    waypoints: &Waypoints,
    moveit: Option<&MoveitLimits>,
    options: &Options,
) -> Result<Plan, PlanError> {
    if !(options.dt > 0.0 && options.dt.is_finite()) {
        return Err(PlanError::Limits(format!(
            "--dt must be a positive time step in s, not {}",
            options.dt
        )));
    }
    let start = Instant::now();
    let limits = limits::resolve_limits(model, chain, waypoints, moveit)?;
    let dynamics = dynamics_of(model, chain, waypoints, options)?;
    let nodes = nodes::nodes(model, chain, waypoints, options.seed)?;
    let (path, lin_pieces) = nodes::pieces(&nodes);
    if path.pieces.is_empty() {
        return Err(waypoints
            .error(
                0,
                "every waypoint is the same configuration: there is no path".into(),
            )
            .into());
    }
    let path_ms = start.elapsed().as_secs_f64() * 1e3;
    let mut plan = parameterise(model, chain, path, limits, &dynamics, options)?;
    plan.step_times.path_ms = path_ms;
    plan.lin_pieces = lin_pieces;
    Ok(plan)
}

/// The dynamics with the payload of the options (or else the waypoint file).
fn dynamics_of(
    model: &Model,
    chain: &Chain,
    waypoints: &Waypoints,
    options: &Options,
) -> Result<Dynamics, PlanError> {
    let payload = options.payload.or_else(|| {
        waypoints.file.payload.as_ref().map(|p| Payload {
            link: chain.tip_link,
            mass: p.mass_kg,
            com: p.com_m.into(),
            inertia: nalgebra::Matrix3::zeros(),
        })
    });
    Ok(Dynamics::new(
        model,
        &DynamicsOptions {
            payload,
            ..DynamicsOptions::default()
        },
    )?)
}

/// Time parameterisation and sampling of a given path.
fn parameterise(
    model: &Model,
    chain: &Chain,
    path: Path,
    limits: Limits,
    dynamics: &Dynamics,
    options: &Options,
) -> Result<Plan, PlanError> {
    let q_rest = rest_configuration(model);
    let torques = Torques {
        dynamics,
        coordinates: &chain.coordinates,
        q_rest: &q_rest,
    };
    let t1 = Instant::now();
    let mut timing = time_parameterise(chain, &path, &limits, &torques, options)?;
    let resample_ms = timing.last_pass_ms;
    let parameterisation_ms = t1.elapsed().as_secs_f64() * 1e3 - resample_ms;
    let trajectory = Trajectory {
        joints: chain
            .coordinate_names(model)
            .into_iter()
            .map(String::from)
            .collect(),
        dt_s: options.dt,
        samples: std::mem::take(&mut timing.samples),
    };
    Ok(Plan {
        path,
        timing,
        trajectory,
        limits,
        step_times: StepTimes {
            path_ms: 0.0,
            parameterisation_ms,
            resample_ms,
            collision_ms: 0.0,
            workspace_ms: 0.0,
        },
        lin_pieces: Vec::new(),
    })
}

/// Random configurations the structural gaps are sampled over at least
/// (those of the disabled-pair matrix when it has more).
const STRUCTURAL_SAMPLES: usize = 2000;

/// Why a pair is excluded, in words.
fn reason_text(reason: crate::collision::acm::Reason, samples: usize) -> String {
    use crate::collision::acm::Reason;
    match reason {
        Reason::Adjacent => "adjacent links (one joint apart)".into(),
        Reason::Always => format!("in contact in all {samples} sampled configurations"),
        Reason::Never => format!("in contact in none of {samples} sampled configurations"),
        Reason::Default => "in contact in the SRDF's default pose".into(),
        Reason::User => "disabled by hand (SRDF or ACM file)".into(),
    }
}

/// The configuration the coordinates outside the chain are held at: each
/// coordinate's [`values::neutral`] value, as every command holds a joint
/// given no value.
pub fn rest_configuration(model: &Model) -> Vec<f64> {
    (0..model.nq()).map(|k| values::neutral(model, k)).collect()
}

/// The workspace region a plan's tip samples are checked against.
#[derive(Debug, Clone)]
pub enum RegionSpec {
    /// Not checked.
    None,
    /// The hull of this many workspace samples (seeded): `workspace`'s
    /// hull, computed in-process.
    Sampled {
        /// Workspace samples.
        samples: u64,
        /// Seed of the random streams.
        seed: u64,
    },
    /// This region.
    Given(check::Region),
}

/// How the collision pairs are chosen.
#[derive(Debug, Clone)]
pub enum PairSpec {
    /// Adjacent pairs off, plus pairs always or never in contact over this
    /// many random configurations (as `collide` does).
    Sampled {
        /// Random configurations sampled.
        samples: usize,
        /// Seed of the random streams.
        seed: u64,
    },
    /// Link pairs to disable (indices), adjacent ones added.
    Given(Vec<(usize, usize)>),
}

/// Everything besides the robot and the waypoints that a full plan needs.
pub struct Checks<'a> {
    /// Obstacles and work cell; None: no scene.
    pub scene: Option<&'a crate::collision::scene::Scene>,
    /// How the self-collision pairs are chosen.
    pub pairs: PairSpec,
    /// Where the tip must stay.
    pub region: RegionSpec,
    /// Distance below which samples count towards the collision risk index, m.
    pub cri_distance_m: f64,
    /// Filled in by the caller: robot name, SHA-256 of the URDF, scene and
    /// limits files. The rest is filled here.
    pub provenance: check::Provenance,
}

/// A plan with its checks.
pub struct Outcome {
    /// The plan.
    pub plan: Plan,
    /// Its `--json` summary.
    pub summary: Summary,
    /// Notes worth printing (e.g. no collision geometry).
    pub notes: Vec<String>,
}

/// The whole `plan` command as a library call: [`plan`], then clearance,
/// workspace region, collision risk index and takt.
pub fn run(
    model: &Model,
    chain: &Chain,
    waypoints: &Waypoints,
    moveit: Option<&MoveitLimits>,
    options: &Options,
    checks: &Checks,
) -> Result<Outcome, PlanError> {
    use crate::collision::{CollisionModel, CollisionOptions, acm};
    let mut plan = plan(model, chain, waypoints, moveit, options)?;
    let mut notes = Vec::new();
    let t = Instant::now();
    let q_rest = rest_configuration(model);
    let margin = waypoints.file.safety_margin_m;
    let mut excluded: Vec<super::ExcludedPair> = Vec::new();
    let link = |l: usize| model.links[l].name.clone();
    let mut wanted: Vec<bool> = Vec::new();
    let mut structural: Vec<Option<f64>> = Vec::new();
    let cm = match CollisionModel::new(model, checks.scene, &CollisionOptions::default()) {
        Ok(mut cm) => {
            let disabled = match &checks.pairs {
                PairSpec::Sampled { samples, seed } => {
                    let matrix = acm::compute(model, &cm, *samples, *seed);
                    excluded.extend(matrix.disabled.iter().map(|p| super::ExcludedPair {
                        a: p.link1.clone(),
                        b: p.link2.clone(),
                        reason: reason_text(p.reason, *samples),
                    }));
                    matrix.link_pairs(model)
                }
                PairSpec::Given(pairs) => {
                    let adjacent = acm::adjacent_pairs(model, &cm);
                    excluded.extend(pairs.iter().map(|&(a, b)| super::ExcludedPair {
                        a: link(a),
                        b: link(b),
                        reason: "given (--acm)".into(),
                    }));
                    excluded.extend(adjacent.iter().map(|&(a, b)| super::ExcludedPair {
                        a: link(a),
                        b: link(b),
                        reason: reason_text(acm::Reason::Adjacent, 0),
                    }));
                    let mut p = pairs.clone();
                    p.extend(adjacent);
                    p
                }
            };
            for o in checks.scene.iter().flat_map(|s| &s.obstacles) {
                excluded.extend(o.ignore_links.iter().map(|l| super::ExcludedPair {
                    a: l.clone(),
                    b: o.name.clone(),
                    reason: "ignored by the scene file (ignore_links)".into(),
                }));
            }
            cm.disable(&disabled);
            notes.extend(cm.notes.iter().cloned());
            let (samples, seed) = match checks.pairs {
                PairSpec::Sampled { samples, seed } => (samples.max(STRUCTURAL_SAMPLES), seed),
                PairSpec::Given(_) => (STRUCTURAL_SAMPLES, 0),
            };
            wanted = cm.checked_link_pairs();
            structural = acm::structural_gaps(model, &cm, &wanted, samples, seed);
            // A pair never farther apart than the safety margin cannot keep
            // it: it is judged against its structural gap alone.
            let tight: Vec<(usize, usize)> = cm
                .link_pairs()
                .into_iter()
                .zip(&structural)
                .filter_map(|(pair, g)| g.filter(|&g| g < margin).map(|g| (pair, g)))
                .map(|((a, b), g)| {
                    excluded.push(super::ExcludedPair {
                        a: link(a),
                        b: link(b),
                        reason: format!(
                            "at most {:.1} mm apart anywhere in the joint ranges, closer than the safety margin by construction: judged against that gap",
                            g * 1e3
                        ),
                    });
                    (a, b)
                })
                .collect();
            let mut disabled = disabled;
            if !tight.is_empty() {
                disabled.extend(tight);
                cm.disable(&disabled);
            }
            // Link pairs already overlapping at the start (where the robot
            // stands) overlap because of their collision geometry, not the
            // motion: MoveIt's setup assistant disables them as "default".
            let mut data = crate::collision::CollisionData::new(model, &cm);
            let mut q = q_rest.clone();
            for (k, &c) in chain.coordinates.iter().enumerate() {
                q[c] = plan.trajectory.samples[0].q[k];
            }
            cm.update(model, &mut data, &q);
            let overlapping: Vec<(usize, usize)> = cm
                .within(&mut data, crate::collision::Pairs::SelfOnly, 0.0)
                .iter()
                .filter_map(|p| match (p.a, p.b) {
                    (crate::collision::Owner::Link(a), crate::collision::Owner::Link(b)) => {
                        Some((a, b))
                    }
                    _ => None,
                })
                .collect();
            if !overlapping.is_empty() {
                let names: Vec<String> = overlapping
                    .iter()
                    .map(|&(a, b)| format!("{} - {}", model.links[a].name, model.links[b].name))
                    .collect();
                notes.push(format!(
                    "not checked: link pairs already in contact at the first waypoint (their collision geometry overlaps): {}",
                    names.join(", ")
                ));
                excluded.extend(overlapping.iter().map(|&(a, b)| super::ExcludedPair {
                    a: link(a),
                    b: link(b),
                    reason:
                        "in contact at the first waypoint (overlapping collision geometry)".into(),
                }));
                let mut all = disabled;
                all.extend(overlapping);
                cm.disable(&all);
            }
            Some(cm)
        }
        Err(e) => {
            notes.push(format!("no clearance check: {e}"));
            None
        }
    };
    let clearance_of = |plan: &mut Plan| match &cm {
        Some(cm) => check::clearance(model, chain, cm, &wanted, &q_rest, &mut plan.trajectory),
        None => check::Clearance::unchecked(plan.trajectory.samples.len()),
    };
    let mut proximity = clearance_of(&mut plan);
    let mut repaired = false;
    if let Some(cm_ref) = cm.as_ref().filter(|_| proximity.closer_than(margin)) {
        if chain.dof() > 6 {
            let outcome = match repair::repair(model, chain, cm_ref, &q_rest, &plan.path, margin) {
                Some(path) => {
                    let dynamics = dynamics_of(model, chain, waypoints, options)?;
                    let mut fixed =
                        parameterise(model, chain, path, plan.limits.clone(), &dynamics, options)?;
                    fixed.step_times.path_ms = plan.step_times.path_ms;
                    fixed.lin_pieces = plan.lin_pieces.clone();
                    let p = clearance_of(&mut fixed);
                    if p.closer_than(margin) {
                        Err("the repaired path still comes too close")
                    } else {
                        Ok((fixed, p))
                    }
                }
                None => Err("some configuration cannot reach the margin in the null space"),
            };
            match outcome {
                Ok((fixed, p)) => {
                    plan = fixed;
                    proximity = p;
                    repaired = true;
                    notes.push(format!(
                        "clearance repaired: the path was moved in the null space of the tip task to keep {margin} m"
                    ));
                }
                Err(why) => notes.push(format!("clearance not repaired: {why}")),
            }
        } else {
            notes.push(format!(
                "clearance not repaired: the chain has {} coordinates, no null space for a 6-D tip task",
                chain.dof()
            ));
        }
    }
    plan.step_times.collision_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let world_from_base = {
        let mut tree = crate::kinematics::TreeData::new(model);
        crate::kinematics::forward_kinematics(model, &mut tree, &q_rest);
        crate::kinematics::world_from_link(model, &tree, chain.base_link)
            .unwrap_or_else(Transform::identity)
    };
    let cell = checks
        .scene
        .and_then(|s| s.cell)
        .map(|c| check::Region::Cell {
            min: c.min,
            max: c.max,
            root_from_base: world_from_base,
            name: check::SCENE_CELL.into(),
        });
    let region = match &checks.region {
        _ if cell.is_some() => cell,
        RegionSpec::None => None,
        RegionSpec::Given(r) => Some(r.clone()),
        RegionSpec::Sampled { samples, seed } => {
            let ws_options = crate::workspace::Options {
                samples: *samples,
                seed: *seed,
                ..crate::workspace::Options::default()
            };
            match crate::workspace::analyse(chain, &ws_options, &mut crate::workspace::Silent) {
                Ok(ws) => {
                    let r = check::Region::from_hull(
                        &ws.hull,
                        format!("workspace hull of {samples} samples (seed {seed})"),
                    );
                    if r.is_none() {
                        notes.push("the workspace is flat: no workspace region check".into());
                    }
                    r
                }
                Err(e) => {
                    notes.push(format!("no workspace region check: {e}"));
                    None
                }
            }
        }
    };
    plan.step_times.workspace_ms = t.elapsed().as_secs_f64() * 1e3;
    let f = &waypoints.file;
    let provenance = check::Provenance {
        waypoints_sha256: crate::located::sha256_hex(waypoints.source.text().as_bytes()),
        waypoints: f.waypoints.len(),
        velocity_scale: f.velocity_scale,
        effort_scale: f.effort_scale,
        jerk_scale: f.jerk_scale,
        safety_margin_m: f.safety_margin_m,
        cri_distance_m: checks.cri_distance_m,
        takt_s: f.takt_s,
        ..checks.provenance.clone()
    };
    let mut summary = check::summarize(&check::SummaryInputs {
        model,
        chain,
        cm: cm.as_ref(),
        trajectory: &plan.trajectory,
        clearance: &proximity,
        structural: &structural,
        timing: &plan.timing,
        limits: &plan.limits,
        region: region.as_ref(),
        provenance: &provenance,
        world_from_base,
    });
    summary.repaired = repaired;
    summary.excluded_pairs = excluded;
    summary.lin_segments = plan.lin_segments();
    let st = plan.step_times;
    summary.step_times = st;
    summary.compute_time_ms = st.path_ms + st.parameterisation_ms + st.resample_ms;
    Ok(Outcome {
        plan,
        summary,
        notes,
    })
}
