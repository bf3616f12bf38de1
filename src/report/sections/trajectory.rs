//! The trajectory page: each joint quantity against time with its limits,
//! the plan's numbers, then (from `cell_view.rs` and `lin.rs`) the TCP path
//! over the cell and the lin segments, then joint utilisation,
//! violations, high-risk spans and the pairs not checked.

use super::text::mm;
use super::{Scene, cell_view, lin};
use crate::model::Model;
use crate::report::ReportError;
use crate::report::figures::{self, Quantity};
use crate::report::model::Report;
use crate::report::motion;
use crate::report::pdf::{
    self, Align, BLACK, Cell, Face, GREY, LEFT, WIDTH, Writer, col, coloured,
};
use crate::units::fixed;

/// Between the last plot's axis labels and the text below them, pt.
const GAP: f32 = 8.0;

pub(super) fn trajectory(w: &mut Writer, s: &Scene<'_>) -> Result<(), ReportError> {
    let (r, model, chain, plan) = (s.report, s.model, s.chain, s.plan);
    if plan.summary.is_none() && plan.trajectory.is_none() {
        return Ok(());
    }
    w.heading("Trajectory", true);
    if let Some((source, traj)) = &plan.trajectory {
        let any_prismatic = traj.joints.iter().any(|n| {
            model
                .joint_index(n)
                .is_some_and(|j| !model.joints[j].joint_type.is_angular())
        });
        let margins = r.trajectory.as_ref().map(|t| &t.joint_margins);
        let margin = |k: usize| margins.and_then(|m| m.iter().find(|m| m.joint == traj.joints[k]));
        let position = joint_limits(model, &traj.joints, |k| {
            let j = model.joint_index(&traj.joints[k])?;
            let c = chain.coordinate_joints.iter().position(|&cj| cj == j)?;
            chain.bounded[c].then(|| (chain.lower[c], chain.upper[c]))
        });
        let velocity = joint_limits(model, &traj.joints, |k| {
            margin(k).map(|m| (-m.velocity_limit, m.velocity_limit))
        });
        let acceleration = joint_limits(model, &traj.joints, |k| {
            margin(k).map(|m| (-m.acceleration_limit, m.acceleration_limit))
        });
        // The drives' ratings: the URDF effort, whatever the plan held.
        let torque = joint_limits(model, &traj.joints, |k| {
            motion::effort_of(model, &traj.joints[k]).map(|e| (-e, e))
        });
        let jerk = joint_limits(model, &traj.joints, |k| {
            margin(k).and_then(|m| m.jerk_limit.map(|l| (-l, l)))
        });
        // Jerk only for jerk-limited plans: a second-order plan has none.
        let has_jerk = traj.samples.iter().any(|s| !s.qddd.is_empty());
        w.paragraph(
            Face::Regular,
            8.5,
            GREY,
            &format!(
                "{} samples from {source}; solid: the joint's value, dashed: its limits in its colour, numbered by joint (torque: the URDF effort). A limit that would stretch the axis beyond {} times the motion's range is left out and named as off the scale, so the motion is not flattened to a line.",
                traj.samples.len(),
                figures::LIMIT_SCALE
            ),
        );
        // Every plot on the page of the legend, the plan's numbers below
        // them: the plots as tall as that leaves room for, 146 pt at most.
        let numbers = plan_numbers(r);
        let plots = if has_jerk { 5.0 } else { 4.0 };
        let left = w.remaining() - w.pairs_height(&numbers, 110.0) - GAP;
        let step = (left / plots).clamp(96.0, 146.0).floor();
        let size = (510u32, (step - 6.0) as u32);
        for (q, limits) in [
            (Quantity::Position, &position),
            (Quantity::Velocity, &velocity),
            (Quantity::Acceleration, &acceleration),
            (Quantity::Jerk, &jerk),
            (Quantity::Torque, &torque),
        ] {
            if q == Quantity::Jerk && !has_jerk {
                continue;
            }
            w.room(step);
            w.figure(
                &figures::time_plot(traj, q, limits, any_prismatic, size)?,
                LEFT,
                510.0,
                WIDTH,
            )?;
            w.y += step;
        }
        w.y += GAP;
        w.pairs(&numbers, 110.0);
        cell_view::cell_views(w, s, traj)?;
        lin::lin_segments(w, s, traj)?;
    } else {
        w.pairs(&plan_numbers(r), 110.0);
    }
    if let Some(t) = &r.trajectory {
        w.subheading("Joint utilisation (peak over the trajectory / limit)");
        let jerk = t.joint_margins.iter().any(|m| m.max_abs_jerk.is_some());
        let mut columns = vec![
            col("Joint", 100.0, Align::Left),
            col("|qd| (rad/s or m/s)", 0.0, Align::Right),
            col("|qdd| (rad/s² or m/s²)", 0.0, Align::Right),
        ];
        if jerk {
            columns.push(col("|qddd| (rad/s³ or m/s³)", 0.0, Align::Right));
        }
        columns.push(col("|tau| / URDF effort (N·m or N)", 0.0, Align::Right));
        columns.push(col("Binding", 56.0, Align::Left));
        let free = (WIDTH - 156.0) / (columns.len() - 2) as f32;
        for c in columns.iter_mut().filter(|c| c.width == 0.0) {
            c.width = free;
        }
        let rows: Vec<Vec<Cell>> = t
            .joint_margins
            .iter()
            .zip(&t.joint_torques)
            .map(|(m, tq)| {
                let mut row: Vec<Cell> = vec![
                    m.joint.as_str().into(),
                    format!(
                        "{:.3} / {:.3} = {:.3}",
                        m.max_abs_velocity, m.velocity_limit, m.velocity_ratio
                    )
                    .into(),
                    format!(
                        "{:.3} / {:.3} = {:.3}",
                        m.max_abs_acceleration, m.acceleration_limit, m.acceleration_ratio
                    )
                    .into(),
                ];
                if jerk {
                    row.push(
                        match (m.max_abs_jerk, m.jerk_limit, m.jerk_ratio) {
                            (Some(p), Some(l), Some(r)) => format!("{p:.0} / {l:.0} = {r:.3}"),
                            (Some(p), _, _) => format!("{p:.0} / none"),
                            _ => "-".into(),
                        }
                        .into(),
                    );
                }
                row.push(
                    match (tq.effort, tq.ratio) {
                        (Some(e), Some(r)) => format!("{:.2} / {e:.2} = {r:.3}", tq.max_abs_torque),
                        _ => format!("{:.2} / none in the URDF", tq.max_abs_torque),
                    }
                    .into(),
                );
                row.push(binding(m).into());
                row
            })
            .collect();
        w.table(&columns, &rows, 8.0);
        w.subheading("Violations");
        if t.violations.is_empty() {
            w.paragraph(
                Face::Regular,
                9.0,
                BLACK,
                "None: every sample meets every limit.",
            );
        } else {
            let columns = [
                col("Kind", 70.0, Align::Left),
                col("t (s)", 50.0, Align::Right),
                col("What", WIDTH - 120.0, Align::Left),
            ];
            let rows: Vec<Vec<Cell>> = t
                .violations
                .iter()
                .map(|v| {
                    vec![
                        coloured(&v.kind, pdf::FAIL),
                        fixed(v.t_s, 3).into(),
                        v.what.as_str().into(),
                    ]
                })
                .collect();
            w.table(&columns, &rows, 8.0);
        }
        self_clearance_table(w, t);
        w.subheading("High-risk spans (closer than 5 mm to an obstacle for more than 0.1 s)");
        if t.high_risk_spans.is_empty() {
            w.paragraph(Face::Regular, 9.0, BLACK, "None.");
        } else {
            let columns = [
                col("Start (s)", 46.0, Align::Right),
                col("End (s)", 46.0, Align::Right),
                col("Closest (mm)", 56.0, Align::Right),
                col("Pair", 150.0, Align::Left),
                col(
                    "Joints at the closest instant (rad or m)",
                    WIDTH - 298.0,
                    Align::Left,
                ),
            ];
            let rows: Vec<Vec<Cell>> = t
                .high_risk_spans
                .iter()
                .map(|s| {
                    vec![
                        fixed(s.start_s, 3).into(),
                        fixed(s.end_s, 3).into(),
                        fixed(1e3 * s.min_distance_m, 2).into(),
                        format!("{} / {}", s.a, s.b).into(),
                        s.q.iter()
                            .map(|v| fixed(*v, 3))
                            .collect::<Vec<_>>()
                            .join(", ")
                            .into(),
                    ]
                })
                .collect();
            w.table(&columns, &rows, 8.0);
        }
        w.subheading("Collision pairs not checked");
        if t.excluded_pairs.is_empty() {
            w.paragraph(
                Face::Regular,
                9.0,
                BLACK,
                "None listed (a plan summary from before excluded pairs were recorded, or no collision geometry).",
            );
        } else {
            let columns = [
                col("Link or obstacle", 140.0, Align::Left),
                col("Link or obstacle", 140.0, Align::Left),
                col("Why", WIDTH - 280.0, Align::Left),
            ];
            let rows: Vec<Vec<Cell>> = t
                .excluded_pairs
                .iter()
                .map(|p| {
                    vec![
                        p.a.as_str().into(),
                        p.b.as_str().into(),
                        p.reason.as_str().into(),
                    ]
                })
                .collect();
            w.table(&columns, &rows, 7.5);
        }
    }
    Ok(())
}

/// The pairs of own links closer than the collision risk distance: each
/// with its closest approach and its structural gap (the farthest apart the
/// two ever are), and whether the motion brought them closer than that.
fn self_clearance_table(w: &mut Writer, t: &crate::report::model::TrajectoryNumbers) {
    let near: Vec<&crate::plan::PairClearance> = t
        .self_clearance
        .iter()
        .filter(|p| p.min_distance_m < t.cri_distance_m)
        .collect();
    w.subheading(&format!(
        "Self-clearance (pairs of own links closer than {} mm)",
        fixed(1e3 * t.cri_distance_m, 0)
    ));
    if near.is_empty() {
        w.paragraph(Face::Regular, 9.0, BLACK, "None.");
        return;
    }
    let columns = [
        col("Link", 130.0, Align::Left),
        col("Link", 130.0, Align::Left),
        col("Closest (mm)", 60.0, Align::Right),
        col("Structural gap (mm)", 80.0, Align::Right),
        col("Judged", WIDTH - 400.0, Align::Left),
    ];
    let rows: Vec<Vec<Cell>> = near
        .iter()
        .map(|p| {
            vec![
                p.a.as_str().into(),
                p.b.as_str().into(),
                fixed(1e3 * p.min_distance_m, 2).into(),
                p.structural_gap_m
                    .map_or("-".into(), |g| fixed(1e3 * g, 2))
                    .into(),
                if p.by_construction {
                    "as built: never farther apart"
                } else {
                    "brought closer by the motion"
                }
                .into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.0);
    w.paragraph(
        Face::Regular,
        8.0,
        BLACK,
        "Structural gap: the largest distance of the pair over random configurations in the joint ranges. A pair within 0.5 mm of it is as close as it is built and passes; the others are judged against the self-clearance limit.",
    );
}

fn joint_limits(
    model: &Model,
    names: &[String],
    f: impl Fn(usize) -> Option<(f64, f64)>,
) -> figures::JointLimits {
    names
        .iter()
        .enumerate()
        .map(|(k, n)| model.joint_index(n).and(f(k)))
        .collect()
}

/// The limit that binds a joint (its peak within 0.1 % of it), or "-":
/// a joint whose largest ratio is well under 1 is bound by nothing.
fn binding(m: &crate::plan::JointMargin) -> String {
    use crate::plan::Binding;
    let ratio = match m.binding {
        Binding::Velocity => Some(m.velocity_ratio),
        Binding::Acceleration => Some(m.acceleration_ratio),
        Binding::Torque => m.torque_ratio,
        Binding::Jerk => m.jerk_ratio,
        Binding::None => None,
    };
    match ratio {
        Some(r) if r >= 0.999 => format!("{:?}", m.binding).to_lowercase(),
        _ => "-".into(),
    }
}

/// The plan's numbers: duration, takt, region, mounting plane, clearance
/// (none without the plan's summary).
fn plan_numbers(r: &Report) -> Vec<(String, String)> {
    let Some(t) = &r.trajectory else {
        return Vec::new();
    };
    let closest = |c: &crate::plan::Closest| {
        format!(
            "{} mm between {} and {} at t = {:.3} s",
            fixed(1e3 * c.distance_m, 1),
            c.a,
            c.b,
            c.t_s
        )
    };
    let obstacle = match (&t.min_distance, &t.obstacle_clearance) {
        (None, _) => "n/a (no collision geometry)".to_string(),
        (Some(_), None) => "n/a (no obstacles in the scene)".to_string(),
        (Some(_), Some(c)) => closest(c),
    };
    let own = match t.self_clearance.iter().find(|p| !p.by_construction) {
        _ if t.self_clearance.is_empty() => "n/a (no pair of own links checked)".to_string(),
        Some(p) => format!(
            "{} mm between {} and {}, closest of the pairs the motion brings together",
            fixed(1e3 * p.min_distance_m, 1),
            p.a,
            p.b
        ),
        None => "every pair stays as far apart as it is built (see the table below)".into(),
    };
    vec![
        (
            "Plan".into(),
            format!("{} ({} waypoints)", t.source, t.waypoints),
        ),
        (
            "Duration".into(),
            format!("{:.3} s, sampled every {:.4} s", t.duration_s, t.dt_s),
        ),
        (
            "Takt".into(),
            match (t.takt_target_s, t.takt_margin) {
                (Some(target), Some(m)) => {
                    format!("target {target:.3} s, margin {:.1} %", 100.0 * m)
                }
                _ => "no takt target".into(),
            },
        ),
        (
            "Constraint satisfaction".into(),
            match (t.constraint_satisfaction_rate, &t.workspace_region) {
                (Some(v), Some(region)) => {
                    format!("{:.2} % of samples with the TCP inside {region}", 100.0 * v)
                }
                _ => "not judged: no work region given (neither a region nor a scene cell)".into(),
            },
        ),
        (
            "Mounting plane".into(),
            match t.tcp_min_height_m {
                Some(h) if t.tcp_samples_below_plane > 0 => format!(
                    "the TCP leaves it: {} samples below, lowest {} mm",
                    t.tcp_samples_below_plane,
                    mm(h)
                ),
                Some(h) => format!("the TCP stays above it, lowest {} mm", mm(h)),
                None => "n/a (no trajectory samples)".into(),
            },
        ),
        ("Obstacle clearance".into(), obstacle),
        ("Self-clearance".into(), own),
        (
            "Collision risk index".into(),
            format!(
                "{:.4} s/mm (sum of dt/d over samples closer than {} mm to an obstacle); safety margin {} mm",
                t.cri_s_per_mm,
                fixed(1e3 * t.cri_distance_m, 1),
                fixed(1e3 * t.safety_margin_m, 1)
            ),
        ),
        (
            "Violations".into(),
            format!(
                "{} in the final trajectory (listed below)",
                t.violations.len()
            ),
        ),
    ]
}
