//! A plan's numbers as the report judges them: the TCP's path (forward
//! kinematics of the tool chain at every sample), constraint satisfaction
//! against a region the user gave, the TCP's height above the mounting
//! plane, the deviation of `lin` segments from their lines, and the peak
//! torques against the URDF's effort ratings.

use nalgebra::UnitQuaternion;

use super::PlanInput;
use super::model::{JointTorque, LinDeviation, TrajectoryNumbers};
use super::template::Template;
use crate::collision::scene::Scene;
use crate::kinematics::Chain;
use crate::model::{Model, Transform};
use crate::plan::{LinSegment, Trajectory, check::SCENE_CELL};
use crate::workspace::Point;

/// What the trajectory numbers are made from. `tool` ends at the TCP.
pub(super) struct MotionInputs<'a> {
    pub model: &'a Model,
    pub chain: &'a Chain,
    pub tool: &'a Chain,
    pub template: &'a Template,
    pub scene: Option<&'a Scene>,
    pub plan: &'a PlanInput,
}

/// The TCP pose at every sample, base frame.
pub(super) fn tcp_poses(tool: &Chain, trajectory: &Trajectory) -> Vec<Transform> {
    trajectory
        .samples
        .iter()
        .map(|s| tool.forward(&s.q))
        .collect()
}

/// The chain's base frame in the root link frame, with every coordinate
/// outside the chain at rest (as the plan holds them).
pub(super) fn world_from_base(model: &Model, chain: &Chain) -> Transform {
    let mut tree = crate::kinematics::TreeData::new(model);
    crate::kinematics::forward_kinematics(
        model,
        &mut tree,
        &crate::plan::rest_configuration(model),
    );
    crate::kinematics::world_from_link(model, &tree, chain.base_link)
        .unwrap_or_else(Transform::identity)
}

/// One point of a `lin` segment's deviation: the fraction of the line
/// (%), the TCP's distance from the line (m) and its orientation's angle
/// from the interpolated one (rad).
pub(super) type LinPoint = (f64, f64, f64);

/// The deviation of the TCP from the straight line (and the slerp of its
/// orientation) between the first and last samples of the segment, which
/// lie on it.
pub(super) fn lin_deviation(
    trajectory: &Trajectory,
    tcp: &[Transform],
    segment: &LinSegment,
) -> Vec<LinPoint> {
    let inside: Vec<usize> = (0..trajectory.samples.len())
        .filter(|&k| {
            let t = trajectory.samples[k].t_s;
            t >= segment.start_s - 1e-9 && t <= segment.end_s + 1e-9
        })
        .collect();
    let (Some(&a), Some(&b)) = (inside.first(), inside.last()) else {
        return Vec::new();
    };
    let (pa, pb) = (tcp[a].translation.vector, tcp[b].translation.vector);
    let ra = UnitQuaternion::from_rotation_matrix(&tcp[a].rotation);
    let rb = UnitQuaternion::from_rotation_matrix(&tcp[b].rotation);
    let line = pb - pa;
    let length = line.norm();
    let angle = ra.angle_to(&rb);
    inside
        .iter()
        .map(|&k| {
            let p = tcp[k].translation.vector;
            let r = UnitQuaternion::from_rotation_matrix(&tcp[k].rotation);
            // The fraction along the line; a pure rotation goes by angle.
            let f = if length > 1e-9 {
                ((p - pa).dot(&line) / (length * length)).clamp(0.0, 1.0)
            } else if angle > 1e-12 {
                (ra.angle_to(&r) / angle).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let off_line = (p - (pa + f * line)).norm();
            let ideal = ra.try_slerp(&rb, f, 1e-12).unwrap_or(ra);
            (100.0 * f, off_line, ideal.angle_to(&r))
        })
        .collect()
}

/// The plan's violations and each joint whose peak torque is over its URDF
/// effort (the plan limits torque only under an `effort_scale`), at the
/// first sample over it, in time order.
fn with_effort_violations(
    plan: &[crate::plan::Violation],
    torques: &[JointTorque],
    trajectory: Option<&crate::plan::Trajectory>,
) -> Vec<crate::plan::Violation> {
    let mut out = plan.to_vec();
    for (k, t) in torques.iter().enumerate() {
        let Some(effort) = t.effort.filter(|_| t.ratio.is_some_and(|r| r > 1.0)) else {
            continue;
        };
        let already = plan
            .iter()
            .any(|v| v.kind == "torque" && v.what.contains(&t.joint));
        if already {
            continue;
        }
        let first = trajectory.and_then(|tr| {
            tr.samples
                .iter()
                .find(|x| x.tau.get(k).is_some_and(|v| v.abs() > effort))
                .map(|x| x.t_s)
        });
        out.push(crate::plan::Violation {
            kind: "torque".into(),
            t_s: first.unwrap_or(0.0),
            what: format!(
                "{}: peak |tau| {:.2} over the URDF effort {effort:.2} (N·m or N){}",
                t.joint,
                t.max_abs_torque,
                if first.is_none() {
                    "; when: not in the plan summary"
                } else {
                    ""
                }
            ),
        });
    }
    out.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    out
}

/// The report's trajectory numbers (None without a plan summary).
pub(super) fn trajectory_numbers(i: &MotionInputs<'_>) -> Option<TrajectoryNumbers> {
    let (source, s) = i.plan.summary.as_ref()?;
    let trajectory = i.plan.trajectory.as_ref().map(|t| &t.1);
    let tcp = trajectory.map(|t| tcp_poses(i.tool, t));
    let positions: Option<Vec<Point>> = tcp
        .as_ref()
        .map(|poses| poses.iter().map(|p| p.translation.vector).collect());
    // Constraint satisfaction only against a region the user gave.
    let (rate, region) = match (&i.template.region, i.scene.and_then(|s| s.cell), &positions) {
        (Some(r), _, Some(ps)) => (
            Some(fraction(ps, |p| r.contains(p))),
            Some(format!(
                "the template's region x {}..{}, y {}..{}, z {}..{} m (base frame)",
                r.min_m[0], r.max_m[0], r.min_m[1], r.max_m[1], r.min_m[2], r.max_m[2]
            )),
        ),
        (None, Some(cell), Some(ps)) => {
            let world_from_base = world_from_base(i.model, i.chain);
            let inside = |p: &Point| {
                let w = world_from_base * nalgebra::Point3::from(*p);
                (0..3).all(|k| w[k] >= cell.min[k] && w[k] <= cell.max[k])
            };
            (Some(fraction(ps, inside)), Some(SCENE_CELL.to_string()))
        }
        (None, None, _) if s.workspace_region.as_deref() == Some(SCENE_CELL) => (
            s.constraint_satisfaction_rate,
            Some(format!("the {SCENE_CELL} (tip link, from the plan)")),
        ),
        _ => (None, None),
    };
    let heights: Option<Vec<f64>> = positions
        .as_ref()
        .map(|ps| ps.iter().map(|p| i.template.mounting.height(p)).collect());
    let lin_segments = match (trajectory, &tcp) {
        (Some(t), Some(poses)) => s
            .lin_segments
            .iter()
            .map(|seg| {
                let points = lin_deviation(t, poses, seg);
                let inside: Vec<&Transform> = t
                    .samples
                    .iter()
                    .zip(poses)
                    .filter(|(x, _)| x.t_s >= seg.start_s - 1e-9 && x.t_s <= seg.end_s + 1e-9)
                    .map(|(_, p)| p)
                    .collect();
                let length_m = match (inside.first(), inside.last()) {
                    (Some(a), Some(b)) => (b.translation.vector - a.translation.vector).norm(),
                    _ => 0.0,
                };
                LinDeviation {
                    waypoint: seg.waypoint,
                    start_s: seg.start_s,
                    end_s: seg.end_s,
                    length_m,
                    max_position_deviation_m: points.iter().map(|p| p.1).fold(0.0, f64::max),
                    max_orientation_deviation_rad: points.iter().map(|p| p.2).fold(0.0, f64::max),
                }
            })
            .collect(),
        _ => Vec::new(),
    };
    let joint_torques = s
        .joint_margins
        .iter()
        .map(|m| {
            let effort = effort_of(i.model, &m.joint);
            JointTorque {
                joint: m.joint.clone(),
                max_abs_torque: m.max_abs_torque,
                effort,
                ratio: effort.map(|e| m.max_abs_torque / e),
            }
        })
        .collect::<Vec<JointTorque>>();
    let violations = with_effort_violations(&s.violations, &joint_torques, trajectory);
    Some(TrajectoryNumbers {
        source: source.clone(),
        waypoints: s.waypoints,
        velocity_scale: s.velocity_scale,
        duration_s: s.duration_s,
        dt_s: s.dt_s,
        takt_target_s: s.takt_target_s,
        takt_margin: s.takt_margin,
        constraint_satisfaction_rate: rate,
        workspace_region: region,
        min_distance: s.min_distance.clone(),
        obstacle_clearance: s.obstacle_clearance.clone(),
        self_clearance: s.self_clearance.clone(),
        safety_margin_m: s.safety_margin_m,
        cri_distance_m: s.cri_distance_m,
        cri_s_per_mm: s.cri_s_per_mm,
        high_risk_spans: s.high_risk_spans.clone(),
        joint_margins: s.joint_margins.clone(),
        joint_torques,
        violations,
        excluded_pairs: s.excluded_pairs.clone(),
        tcp_min_height_m: heights
            .as_ref()
            .and_then(|h| h.iter().copied().reduce(f64::min)),
        tcp_samples_below_plane: heights.map_or(0, |h| h.iter().filter(|&&v| v < 0.0).count()),
        lin_segments,
        trajectory_samples: trajectory.map_or(0, |t| t.samples.len()),
    })
}

fn fraction(points: &[Point], inside: impl Fn(&Point) -> bool) -> f64 {
    points.iter().filter(|p| inside(p)).count() as f64 / points.len().max(1) as f64
}

/// A joint's URDF effort rating, N·m or N (None: none given).
pub(super) fn effort_of(model: &Model, joint: &str) -> Option<f64> {
    let j = model.joint_index(joint)?;
    model.joints[j].usable_effort()
}
