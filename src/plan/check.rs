//! Checks of a resampled trajectory: clearance (self and scene), the
//! workspace region, the collision risk index, takt; and the summary.
//!
//! Collision risk index (CRI), in s/mm: the sum over samples whose distance
//! d from the robot (tool and links) to the closest scene obstacle is below
//! `cri_distance_m` of Δt / d_mm, with Δt the time to the next sample and
//! d_mm = max(d, 0.01 mm) in mm (a contact counts as 0.01 mm). A second
//! spent 10 mm from an obstacle adds 0.1; one spent 1 mm away adds 1.
//! High-risk spans: runs of samples with d < 5 mm lasting more than 0.1 s.
//! The robot's own links are not part of the index: each checked link pair
//! is reported apart, beside its structural gap
//! ([`crate::collision::acm::structural_gaps`]), and a pair whose closest
//! approach is within [`STRUCTURAL_TOLERANCE_M`] of that gap is as close as
//! it is built, not brought close by the motion.

use nalgebra::Vector3;
use rayon::prelude::*;

use super::FEASIBILITY_TOLERANCE;
use super::feasibility::Timing;
use super::output::{
    Binding, Closest, JointMargin, PairClearance, RiskSpan, Summary, Trajectory, Violation,
};
use super::topp::Limits;
use crate::collision::{CollisionData, CollisionModel, Pairs, Proximity};
use crate::kinematics::Chain;
use crate::model::Model;
use crate::workspace::Hull;

/// Distance below which a span is high-risk, m.
pub const HIGH_RISK_DISTANCE_M: f64 = 0.005;
/// Shortest high-risk span reported, s.
pub const HIGH_RISK_DURATION_S: f64 = 0.1;
/// Constraint satisfaction rates below this are a finding.
pub const SATISFACTION_THRESHOLD: f64 = 0.999;

/// The name of the region a scene's `cell` gives.
pub const SCENE_CELL: &str = "scene's work cell";

/// Where the tip is allowed to be, in the chain's base frame.
#[derive(Debug, Clone)]
pub enum Region {
    /// A solid convex hull (its own point-in-hull test).
    Hull {
        /// The hull, base frame.
        hull: Box<Hull>,
        /// The region's name as the summary gives it.
        name: String,
    },
    /// An axis-aligned box in the root link frame, m; `root_from_base`
    /// carries the tip position (base frame) into it.
    Cell {
        /// Lowest corner, root link frame, m.
        min: Vector3<f64>,
        /// Highest corner, root link frame, m.
        max: Vector3<f64>,
        /// The chain's base frame in the root link frame.
        root_from_base: crate::model::Transform,
        /// The region's name as the summary gives it.
        name: String,
    },
}

impl Region {
    /// A solid hull as a region; None for a flat or degenerate one.
    pub fn from_hull(hull: &Hull, name: String) -> Option<Self> {
        (hull.dimension == 3).then(|| Region::Hull {
            hull: Box::new(hull.clone()),
            name,
        })
    }

    /// The region's name as the summary gives it.
    pub fn name(&self) -> &str {
        match self {
            Region::Hull { name, .. } | Region::Cell { name, .. } => name,
        }
    }

    /// Whether the tip position `p` (base frame, m) is inside the region
    /// (its boundary included).
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        match self {
            Region::Hull { hull, .. } => hull.contains(p),
            Region::Cell {
                min,
                max,
                root_from_base,
                ..
            } => {
                let p = root_from_base * nalgebra::Point3::from(*p);
                (0..3).all(|i| p[i] >= min[i] && p[i] <= max[i])
            }
        }
    }
}

/// How far below its structural gap a link pair's closest approach may be
/// and still count as close by construction, m: the motion changed it by
/// less than half a millimetre.
pub const STRUCTURAL_TOLERANCE_M: f64 = 0.5e-3;

/// The clearance of a trajectory, sample by sample.
#[derive(Debug, Clone, Default)]
pub struct Clearance {
    /// The closest checked pair at each sample, links and obstacles (None
    /// without pairs to check): the safety margin's check and the repair.
    pub closest: Vec<Option<Proximity>>,
    /// The closest link-obstacle pair at each sample (None without
    /// obstacles): the collision risk index.
    pub obstacle: Vec<Option<Proximity>>,
    /// Each link pair's smallest distance over the samples, in
    /// [`CollisionModel::link_pairs`] order (infinite: not checked).
    pub link_pairs: Vec<f64>,
}

impl Clearance {
    /// No pairs to check over `samples` samples.
    pub fn unchecked(samples: usize) -> Self {
        Self {
            closest: vec![None; samples],
            obstacle: vec![None; samples],
            link_pairs: Vec::new(),
        }
    }

    /// Whether some sample comes closer than `margin`, m.
    pub fn closer_than(&self, margin: f64) -> bool {
        self.closest.iter().flatten().any(|p| p.distance < margin)
    }
}

/// The clearance at each sample; every sample's `min_distance_m` is set to
/// its closest pair.
pub fn clearance(
    model: &Model,
    chain: &Chain,
    cm: &CollisionModel,
    wanted: &[bool],
    q_rest: &[f64],
    trajectory: &mut Trajectory,
) -> Clearance {
    let pairs = wanted.len();
    type Row = (usize, Option<Proximity>, Option<Proximity>);
    let lower = |mut a: Vec<f64>, b: Vec<f64>| {
        for (x, y) in a.iter_mut().zip(b) {
            *x = x.min(y);
        }
        a
    };
    let (mut rows, link_pairs): (Vec<Row>, Vec<f64>) = trajectory
        .samples
        .par_iter()
        .enumerate()
        .fold(
            || {
                (
                    CollisionData::new(model, cm),
                    q_rest.to_vec(),
                    Vec::new(),
                    vec![f64::INFINITY; pairs],
                )
            },
            |(mut data, mut q, mut rows, mut closest), (n, sample)| {
                for (k, &c) in chain.coordinates.iter().enumerate() {
                    q[c] = sample.q[k];
                }
                cm.update(model, &mut data, &q);
                let own = cm.min_distance(&mut data, Pairs::SelfOnly);
                let scene = cm.min_distance(&mut data, Pairs::SceneOnly);
                cm.lower_link_pair_distances(&data, wanted, &mut closest);
                rows.push((n, own, scene));
                (data, q, rows, closest)
            },
        )
        .map(|(_, _, rows, closest)| (rows, closest))
        .reduce(
            || (Vec::new(), vec![f64::INFINITY; pairs]),
            |(mut ra, pa), (rb, pb)| {
                ra.extend(rb);
                (ra, lower(pa, pb))
            },
        );
    rows.sort_unstable_by_key(|r| r.0);
    let closest: Vec<Option<Proximity>> = rows
        .iter()
        .map(|&(_, own, scene)| match (own, scene) {
            (Some(a), Some(b)) => Some(if b.distance < a.distance { b } else { a }),
            (a, b) => a.or(b),
        })
        .collect();
    for (s, p) in trajectory.samples.iter_mut().zip(&closest) {
        s.min_distance_m = p.map(|p| p.distance);
    }
    Clearance {
        closest,
        obstacle: rows.into_iter().map(|r| r.2).collect(),
        link_pairs,
    }
}

/// What the summary says about the inputs.
#[derive(Debug, Clone, Default)]
pub struct Provenance {
    /// The robot's name.
    pub robot: String,
    /// SHA-256 of the robot description, lowercase hex.
    pub urdf_sha256: String,
    /// SHA-256 of the waypoint file, lowercase hex.
    pub waypoints_sha256: String,
    /// SHA-256 of the scene file; None without a scene.
    pub scene_sha256: Option<String>,
    /// SHA-256 of the `--limits` file; None without one.
    pub limits_sha256: Option<String>,
    /// Number of waypoints.
    pub waypoints: usize,
    /// Fraction of the velocity limits used.
    pub velocity_scale: f64,
    /// Torque limits = URDF effort times this; None: no torque limits.
    pub effort_scale: Option<f64>,
    /// Fraction of the jerk limits used; None: as given (1).
    pub jerk_scale: Option<f64>,
    /// Smallest allowed distance to obstacles and between links, m.
    pub safety_margin_m: f64,
    /// Distance below which samples count towards the collision risk index, m.
    pub cri_distance_m: f64,
    /// Target cycle time, s; None without one.
    pub takt_s: Option<f64>,
}

fn intervals(trajectory: &Trajectory) -> Vec<f64> {
    let s = &trajectory.samples;
    (0..s.len())
        .map(|k| s.get(k + 1).map_or(0.0, |n| n.t_s - s[k].t_s))
        .collect()
}

/// The sample of `a..=b` with the smallest distance.
fn closest_in(proximity: &[Option<Proximity>], a: usize, b: usize) -> usize {
    let d = |i: usize| proximity[i].map_or(f64::INFINITY, |p| p.distance);
    (a..=b)
        .min_by(|&x, &y| d(x).total_cmp(&d(y)))
        .expect("a span has samples")
}

/// What the summary is built from.
pub struct SummaryInputs<'a> {
    /// The robot.
    pub model: &'a Model,
    /// The planned base->tip chain.
    pub chain: &'a Chain,
    /// The collision model; None without collision geometry.
    pub cm: Option<&'a CollisionModel>,
    /// The resampled trajectory.
    pub trajectory: &'a Trajectory,
    /// The clearance at each sample ([`clearance`]).
    pub clearance: &'a Clearance,
    /// Each link pair's structural gap, m, in [`CollisionModel::link_pairs`]
    /// order ([`crate::collision::acm::structural_gaps`]; empty without
    /// collision geometry).
    pub structural: &'a [Option<f64>],
    /// The time parameterisation.
    pub timing: &'a Timing,
    /// The limits the plan was made under.
    pub limits: &'a Limits,
    /// Where the tip must stay; None: not checked.
    pub region: Option<&'a Region>,
    /// What the summary says about the inputs.
    pub provenance: &'a Provenance,
    /// The chain's base frame in the collision model's world (root link)
    /// frame, for the witness points.
    pub world_from_base: crate::model::Transform,
}

/// Builds the summary and its list of violations: one function per check.
pub fn summarize(inputs: &SummaryInputs<'_>) -> Summary {
    let SummaryInputs {
        model,
        chain,
        trajectory,
        timing,
        limits,
        region,
        provenance,
        ..
    } = *inputs;
    let mut violations = Vec::new();
    let joint_margins = joint_margins(trajectory, limits, &mut violations);
    position_limits(chain, trajectory, &mut violations);
    let constraint_satisfaction_rate = workspace_region(trajectory, region, &mut violations);
    let clearance = clearance_summary(inputs, &mut violations);
    let takt_margin = takt(timing.duration, provenance.takt_s, &mut violations);
    violations.sort_by(|a, b| a.t_s.total_cmp(&b.t_s).then(a.kind.cmp(&b.kind)));
    Summary {
        tool_version: env!("CARGO_PKG_VERSION").to_string(),
        robot: provenance.robot.clone(),
        urdf_sha256: provenance.urdf_sha256.clone(),
        waypoints_sha256: provenance.waypoints_sha256.clone(),
        scene_sha256: provenance.scene_sha256.clone(),
        limits_sha256: provenance.limits_sha256.clone(),
        base_link: model.links[chain.base_link].name.clone(),
        tip_link: model.links[chain.tip_link].name.clone(),
        joints: trajectory.joints.clone(),
        waypoints: provenance.waypoints,
        duration_s: timing.duration,
        compute_time_ms: 0.0,
        step_times: Default::default(),
        dt_s: trajectory.dt_s,
        grid_points: timing.grid_points,
        feasibility: timing.feasibility.clone(),
        velocity_scale: provenance.velocity_scale,
        effort_scale: provenance.effort_scale,
        jerk_scale: limits
            .jerk
            .as_ref()
            .map(|_| provenance.jerk_scale.unwrap_or(1.0)),
        joint_margins,
        constraint_satisfaction_rate,
        workspace_region: region.map(|r| r.name().to_string()),
        safety_margin_m: provenance.safety_margin_m,
        min_distance: clearance.min_distance,
        obstacle_clearance: clearance.obstacle_clearance,
        self_clearance: clearance.self_clearance,
        repaired: false,
        cri_distance_m: provenance.cri_distance_m,
        cri_s_per_mm: clearance.cri_s_per_mm,
        high_risk_spans: clearance.spans,
        takt_target_s: provenance.takt_s,
        takt_margin,
        violations,
        excluded_pairs: Vec::new(),
        lin_segments: Vec::new(),
    }
}

/// The first sample where `ratio` exceeds 1 by more than the feasibility
/// tolerance, as a violation of `kind`.
fn first_over(
    samples: &[super::Sample],
    kind: &str,
    joint: &str,
    limit_name: &str,
    ratio: impl Fn(&super::Sample) -> f64,
) -> Option<Violation> {
    let s = samples
        .iter()
        .find(|s| ratio(s) > 1.0 + FEASIBILITY_TOLERANCE)?;
    Some(Violation {
        kind: kind.into(),
        t_s: s.t_s,
        what: format!("'{joint}' at {:.4} times its {limit_name} limit", ratio(s)),
    })
}

/// Per joint: peaks, limit ratios and the binding limit; a violation for
/// each limit (jerk, velocity, acceleration, torque) a sample exceeds.
fn joint_margins(
    trajectory: &Trajectory,
    limits: &Limits,
    violations: &mut Vec<Violation>,
) -> Vec<JointMargin> {
    let samples = &trajectory.samples;
    (0..trajectory.joints.len())
        .map(|j| {
            let name = &trajectory.joints[j];
            let peak = |f: &dyn Fn(&super::Sample) -> f64| {
                samples.iter().map(f).fold(0.0, |m: f64, v| m.max(v.abs()))
            };
            let max_v = peak(&|s| s.qd[j]);
            let max_a = peak(&|s| s.qdd[j]);
            let max_t = peak(&|s| s.tau[j]);
            let vr = max_v / limits.velocity[j];
            let ar = max_a / limits.acceleration[j];
            let effort = limits.effort.as_ref().map(|e| e[j]);
            let tr = effort.map(|e| max_t / e);
            // Jerk: in jerk-limited plans, for joints with a jerk limit.
            let jerk_limit = limits.jerk.as_ref().map(|l| l[j]).filter(|l| l.is_finite());
            let max_j = limits
                .jerk
                .as_ref()
                .map(|_| peak(&|s| s.qddd.get(j).copied().unwrap_or(0.0)));
            let jr = jerk_limit.zip(max_j).map(|(l, m)| m / l);
            let mut binding = (vr, Binding::Velocity);
            for (r, b) in [
                (Some(ar), Binding::Acceleration),
                (tr, Binding::Torque),
                (jr, Binding::Jerk),
            ] {
                if let Some(r) = r
                    && r > binding.0
                {
                    binding = (r, b);
                }
            }
            if binding.0 == 0.0 {
                binding.1 = Binding::None;
            }
            if let (Some(l), Some(jr)) = (jerk_limit, jr)
                && jr > 1.0 + FEASIBILITY_TOLERANCE
            {
                violations.extend(first_over(samples, "jerk", name, "jerk", |s| {
                    s.qddd[j].abs() / l
                }));
            }
            for (kind, ratio, limit) in [
                ("velocity", vr, limits.velocity[j]),
                ("acceleration", ar, limits.acceleration[j]),
            ] {
                if ratio > 1.0 + FEASIBILITY_TOLERANCE {
                    let value = |s: &super::Sample| {
                        if kind == "velocity" {
                            s.qd[j]
                        } else {
                            s.qdd[j]
                        }
                    };
                    violations.extend(first_over(samples, kind, name, kind, |s| {
                        value(s).abs() / limit
                    }));
                }
            }
            if let (Some(e), Some(tr)) = (effort, tr)
                && tr > 1.0 + FEASIBILITY_TOLERANCE
            {
                violations.extend(first_over(samples, "torque", name, "effort", |s| {
                    s.tau[j].abs() / e
                }));
            }
            JointMargin {
                joint: name.clone(),
                velocity_limit: limits.velocity[j],
                acceleration_limit: limits.acceleration[j],
                effort_limit: effort,
                max_abs_velocity: max_v,
                max_abs_acceleration: max_a,
                max_abs_torque: max_t,
                velocity_ratio: vr,
                acceleration_ratio: ar,
                torque_ratio: tr,
                binding: binding.1,
                jerk_limit,
                max_abs_jerk: max_j,
                jerk_ratio: jr,
            }
        })
        .collect()
}

/// Joint positions that leave their limits between waypoints (the spline
/// can overshoot where the waypoints are within them).
fn position_limits(chain: &Chain, trajectory: &Trajectory, violations: &mut Vec<Violation>) {
    for (j, name) in trajectory.joints.iter().enumerate() {
        if chain.bounded[j]
            && let Some(s) = trajectory
                .samples
                .iter()
                .find(|s| s.q[j] < chain.lower[j] - 1e-9 || s.q[j] > chain.upper[j] + 1e-9)
        {
            violations.push(Violation {
                kind: "position".into(),
                t_s: s.t_s,
                what: format!(
                    "'{name}' = {:.6} leaves its limits [{}, {}] between waypoints",
                    s.q[j], chain.lower[j], chain.upper[j]
                ),
            });
        }
    }
}

/// The fraction of samples with the tip inside the region (None without
/// one); below [`SATISFACTION_THRESHOLD`] a violation at the first sample
/// outside.
fn workspace_region(
    trajectory: &Trajectory,
    region: Option<&Region>,
    violations: &mut Vec<Violation>,
) -> Option<f64> {
    let r = region?;
    let samples = &trajectory.samples;
    let inside = |s: &super::Sample| r.contains(&Vector3::from(s.tip_xyz_m));
    let rate = samples.iter().filter(|s| inside(s)).count() as f64 / samples.len() as f64;
    if rate < SATISFACTION_THRESHOLD {
        violations.push(Violation {
            kind: "workspace".into(),
            t_s: samples.iter().find(|s| !inside(s)).map_or(0.0, |s| s.t_s),
            what: format!(
                "{:.3} % of the samples have the tip inside the {} (threshold {:.1} %)",
                100.0 * rate,
                r.name(),
                100.0 * SATISFACTION_THRESHOLD
            ),
        });
    }
    Some(rate)
}

/// What the clearance check found.
struct ClearanceNumbers {
    min_distance: Option<Closest>,
    obstacle_clearance: Option<Closest>,
    self_clearance: Vec<PairClearance>,
    cri_s_per_mm: f64,
    spans: Vec<RiskSpan>,
}

/// Runs of consecutive samples whose distance is below `limit`, as
/// (first, last) sample indices.
fn runs_below(proximity: &[Option<Proximity>], limit: f64) -> Vec<(usize, usize)> {
    let mut runs = Vec::new();
    let mut run: Option<(usize, usize)> = None;
    for (k, p) in proximity.iter().enumerate() {
        if p.is_some_and(|p| p.distance < limit) {
            run = Some(run.map_or((k, k), |(a, _)| (a, k)));
        } else if let Some(r) = run.take() {
            runs.push(r);
        }
    }
    runs.extend(run);
    runs
}

/// The closest approach over the samples.
fn closest_of(
    proximity: &[Option<Proximity>],
    inputs: &SummaryInputs<'_>,
    name: &dyn Fn(&Proximity) -> (String, String),
) -> Option<Closest> {
    let k = (0..proximity.len())
        .filter(|&k| proximity[k].is_some())
        .min_by(|&x, &y| {
            let d = |i: usize| proximity[i].map_or(f64::INFINITY, |p| p.distance);
            d(x).total_cmp(&d(y))
        })?;
    let p = proximity[k]?;
    let in_base = |v: &Vector3<f64>| {
        let b = inputs
            .world_from_base
            .inverse_transform_point(&nalgebra::Point3::from(*v));
        Some([b.x, b.y, b.z])
    };
    let (a, b) = name(&p);
    Some(Closest {
        distance_m: p.distance,
        t_s: inputs.trajectory.samples[k].t_s,
        a,
        b,
        point_a_m: in_base(&p.point_a),
        point_b_m: in_base(&p.point_b),
    })
}

/// The closest approach (all pairs) and to an obstacle, each link pair's
/// clearance against its structural minimum, the collision risk index and
/// the high-risk spans (obstacles), and a violation for each run of
/// samples closer than the safety margin (all pairs).
fn clearance_summary(
    inputs: &SummaryInputs<'_>,
    violations: &mut Vec<Violation>,
) -> ClearanceNumbers {
    let SummaryInputs {
        model,
        cm,
        trajectory,
        clearance,
        structural,
        provenance,
        ..
    } = *inputs;
    let samples = &trajectory.samples;
    let name = |p: &Proximity| {
        cm.map_or((String::new(), String::new()), |cm| {
            (
                cm.owner_name(model, p.a).to_string(),
                cm.owner_name(model, p.b).to_string(),
            )
        })
    };
    let dts = intervals(trajectory);
    let cri = clearance
        .obstacle
        .iter()
        .zip(&dts)
        .filter_map(|(p, dt)| {
            let d = p.as_ref()?.distance;
            (d < provenance.cri_distance_m).then(|| dt / (d * 1e3).max(0.01))
        })
        // Not `sum()`: a float sum of nothing is -0.0.
        .fold(0.0, |total, term| total + term);
    let spans = runs_below(&clearance.obstacle, HIGH_RISK_DISTANCE_M)
        .into_iter()
        .filter(|&(a, b)| samples[b].t_s - samples[a].t_s > HIGH_RISK_DURATION_S)
        .map(|(a, b)| {
            let k = closest_in(&clearance.obstacle, a, b);
            let p = clearance.obstacle[k].expect("span samples have a distance");
            let (na, nb) = name(&p);
            RiskSpan {
                start_s: samples[a].t_s,
                end_s: samples[b].t_s,
                min_distance_m: p.distance,
                a: na,
                b: nb,
                q: samples[k].q.clone(),
            }
        })
        .collect();
    for (a, b) in runs_below(&clearance.closest, provenance.safety_margin_m) {
        let k = closest_in(&clearance.closest, a, b);
        let p = clearance.closest[k].expect("span samples have a distance");
        let (na, nb) = name(&p);
        violations.push(Violation {
            kind: "clearance".into(),
            t_s: samples[k].t_s,
            what: format!(
                "{na} - {nb}: {:.4} m apart (safety margin {} m), from {:.3} s to {:.3} s",
                p.distance, provenance.safety_margin_m, samples[a].t_s, samples[b].t_s
            ),
        });
    }
    let mut self_clearance: Vec<PairClearance> = match cm {
        Some(cm) => cm
            .link_pairs()
            .iter()
            .zip(&clearance.link_pairs)
            .enumerate()
            .filter(|(_, (_, d))| d.is_finite())
            .map(|(k, (&(a, b), &d))| {
                let gap = structural.get(k).copied().flatten();
                PairClearance {
                    a: model.links[a].name.clone(),
                    b: model.links[b].name.clone(),
                    min_distance_m: d,
                    structural_gap_m: gap,
                    by_construction: gap.is_some_and(|g| d >= g - STRUCTURAL_TOLERANCE_M),
                }
            })
            .collect(),
        None => Vec::new(),
    };
    self_clearance.sort_by(|x, y| {
        x.min_distance_m
            .total_cmp(&y.min_distance_m)
            .then_with(|| (&x.a, &x.b).cmp(&(&y.a, &y.b)))
    });
    ClearanceNumbers {
        min_distance: closest_of(&clearance.closest, inputs, &name),
        obstacle_clearance: closest_of(&clearance.obstacle, inputs, &name),
        self_clearance,
        cri_s_per_mm: cri,
        spans,
    }
}

/// (target - duration) / target; over the takt is a violation.
fn takt(duration: f64, takt_s: Option<f64>, violations: &mut Vec<Violation>) -> Option<f64> {
    let t = takt_s?;
    let margin = (t - duration) / t;
    if margin < 0.0 {
        violations.push(Violation {
            kind: "takt".into(),
            t_s: duration,
            what: format!("the motion takes {duration:.3} s, over the takt time of {t} s"),
        });
    }
    Some(margin)
}
