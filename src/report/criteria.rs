//! The summary's criteria, one function each, and the overall verdict.
//!
//! A criterion is NOT RUN when its input is missing, and says why. The
//! template's `acceptance.criteria` lists the ones the acceptance covers:
//! overall PASS needs each of them run and passed, one not run makes the
//! report INCOMPLETE, one failed makes it FAIL. The others are shown as
//! informative and do not enter the verdict.

use super::measure::{ISO_CYCLES, ISO_SEQUENCE};
use super::model::{
    Audit, Criterion, Direction, IsoCube, Measured, PoseAccuracy, Status, TrajectoryNumbers,
};
use super::template::{CRITERIA, Limit, Template};

use Direction::{HigherIsBetter as Higher, LowerIsBetter as Lower};

/// What the criteria are judged from.
pub(super) struct Context<'a> {
    pub template: &'a Template,
    pub audit: &'a Audit,
    pub cube: Option<&'a IsoCube>,
    pub trajectory: Option<&'a TrajectoryNumbers>,
    pub measured: Option<&'a Measured>,
}

pub(super) fn judge(value: f64, direction: Direction, l: Limit) -> Status {
    let (pass, warn) = match direction {
        Direction::LowerIsBetter => (value <= l.pass, value <= l.warn),
        Direction::HigherIsBetter => (value >= l.pass, value >= l.warn),
    };
    if pass {
        Status::Pass
    } else if warn {
        Status::Warn
    } else {
        Status::Fail
    }
}

fn criterion(
    key: &str,
    value: Option<f64>,
    unit: &str,
    direction: Direction,
    limit: Limit,
    note: String,
) -> Criterion {
    Criterion {
        key: key.to_string(),
        name: CRITERIA
            .iter()
            .find(|(k, _)| *k == key)
            .map_or(key, |(_, n)| n)
            .to_string(),
        required: false,
        value,
        unit: unit.to_string(),
        direction,
        pass: limit.pass,
        warn: limit.warn,
        status: value.map_or(Status::NotRun, |v| judge(v, direction, limit)),
        note,
    }
}

/// The largest value over the poses and which pose has it.
fn worst(poses: &[PoseAccuracy], f: impl Fn(&PoseAccuracy) -> Option<f64>) -> Option<(f64, &str)> {
    poses
        .iter()
        .filter_map(|p| f(p).map(|v| (v, p.pose.as_str())))
        .fold(None, |m, c| match m {
            Some(m) if m.0 >= c.0 => Some(m),
            _ => Some(c),
        })
}

/// Every criterion, in the summary's order, marked required or not.
pub(super) fn criteria(c: &Context<'_>) -> Vec<Criterion> {
    let mut rows = vec![
        audit_errors(c),
        round_trip(c),
        pose_accuracy(c),
        pose_accuracy_orientation(c),
        pose_repeatability(c),
        pose_repeatability_orientation(c),
        gravity_torque(c),
        torque(c),
        velocity(c),
        constraint_satisfaction(c),
        mounting_plane(c),
        min_distance(c),
        self_clearance(c),
        cri(c),
        takt(c),
    ];
    for r in &mut rows {
        r.required = c.template.required(&r.key);
    }
    rows
}

/// FAIL when a required criterion failed; else INCOMPLETE when one did not
/// run; else WARN when one warned; else PASS. With no required criterion:
/// INCOMPLETE (nothing was accepted).
pub(super) fn overall(criteria: &[Criterion]) -> Status {
    let required: Vec<Status> = criteria
        .iter()
        .filter(|c| c.required)
        .map(|c| c.status)
        .collect();
    if required.contains(&Status::Fail) {
        Status::Fail
    } else if required.is_empty() || required.contains(&Status::NotRun) {
        Status::Incomplete
    } else if required.contains(&Status::Warn) {
        Status::Warn
    } else {
        Status::Pass
    }
}

fn no_plan() -> String {
    "not run: no plan".into()
}

fn no_measurements() -> String {
    "not run: no measurements".into()
}

fn audit_errors(c: &Context<'_>) -> Criterion {
    let a = c.audit;
    criterion(
        "audit_errors",
        Some(a.errors as f64),
        "count",
        Lower,
        c.template.thresholds.audit_errors,
        format!("{} warnings, {} infos", a.warnings, a.infos),
    )
}

fn round_trip(c: &Context<'_>) -> Criterion {
    let (value, note) = match &c.audit.round_trip {
        Some(r) => (
            Some(r.passed as f64 / r.samples.max(1) as f64),
            format!("{} of {} samples", r.passed, r.samples),
        ),
        None => (None, "not run: the chain has no moving joint".into()),
    };
    criterion(
        "round_trip",
        value,
        "fraction",
        Higher,
        c.template.thresholds.round_trip_success,
        note,
    )
}

/// ISO 9283:1998, 6.9 deviations of the measurements, in words (empty when
/// the file follows it): those that make it non-conforming (cycles, missing
/// poses), and the order.
fn sequence_problems(m: &Measured) -> (Vec<String>, Vec<String>) {
    let mut problems = Vec::new();
    if m.fewest_cycles < ISO_CYCLES {
        problems.push(format!(
            "{} cycles of the {ISO_CYCLES} of 6.9",
            m.fewest_cycles
        ));
    }
    if !m.missing_poses.is_empty() {
        problems.push(format!(
            "{} pose{} missing ({})",
            m.missing_poses.len(),
            if m.missing_poses.len() == 1 { "" } else { "s" },
            m.missing_poses.join(", ")
        ));
    }
    let mut order_problems = Vec::new();
    if m.cycles_out_of_sequence > 0 {
        let order: Vec<String> = ISO_SEQUENCE.iter().map(|k| format!("P{}", k + 1)).collect();
        order_problems.push(format!(
            "{} of {} cycles not in the order {}",
            m.cycles_out_of_sequence,
            m.cycles_total,
            order.join(", ")
        ));
    }
    (problems, order_problems)
}

/// The instrument's uncertainty in a measured criterion's unit (mm or
/// mrad); None: not stated.
fn uncertainty(t: &Template, unit: &str) -> Option<f64> {
    match unit {
        "mm" => t.instrument.uncertainty_mm,
        _ => t.instrument.uncertainty_mrad,
    }
}

/// A measured criterion, judged as a measurement:
/// - measurements that do not follow ISO 9283:1998, 6.9 (fewer than 30
///   cycles, a pose never measured) are non-conforming: NOT RUN, the value
///   shown for information;
/// - the instrument's uncertainty over the pass limit must be at most
///   `instrument.max_uncertainty_ratio`: above it (or not stated) a PASS is
///   a WARN, above 1 the criterion does not run (the instrument cannot
///   resolve the limit);
/// - cycles measured out of the ISO order make a PASS a WARN.
fn measured_criterion(
    c: &Context<'_>,
    key: &str,
    unit: &str,
    limit: Limit,
    value: impl Fn(&Measured) -> Result<(f64, String), String>,
) -> Criterion {
    let Some(m) = c.measured else {
        return criterion(key, None, unit, Lower, limit, no_measurements());
    };
    let (v, note) = match value(m) {
        Err(why) => return criterion(key, None, unit, Lower, limit, why),
        Ok(found) => found,
    };
    let mut row = criterion(key, Some(v), unit, Lower, limit, note);
    let (non_conforming, order) = sequence_problems(m);
    if !non_conforming.is_empty() {
        row.status = Status::NotRun;
        row.note = format!(
            "not run: non-conforming measurements (ISO 9283:1998, 6.9): {}; {}",
            non_conforming.join("; "),
            row.note
        );
        return row;
    }
    let max_ratio = c.template.instrument.max_uncertainty_ratio;
    let mut warnings = order;
    match uncertainty(c.template, unit) {
        Some(u) => {
            let ratio = u / limit.pass;
            let said = format!(
                "instrument uncertainty {} {unit} = {} x the {} {unit} limit",
                crate::units::fixed(u, 3),
                crate::units::fixed(ratio, 2),
                crate::units::fixed(limit.pass, 3)
            );
            if ratio.is_nan() || ratio > 1.0 {
                row.status = Status::NotRun;
                row.note = format!("not run: {said}, it cannot resolve the limit; {}", row.note);
                return row;
            }
            if ratio > max_ratio {
                warnings.push(format!("{said}, more than {max_ratio}"));
            } else {
                row.note = format!("{}; {said}", row.note);
            }
        }
        None => warnings.push(format!("instrument uncertainty ({unit}) not stated")),
    }
    if !warnings.is_empty() {
        if row.status == Status::Pass {
            row.status = Status::Warn;
        }
        row.note = format!("{}; WARN: {}", row.note, warnings.join("; "));
    }
    row
}

fn pose_accuracy(c: &Context<'_>) -> Criterion {
    measured_criterion(c, "pose_accuracy", "mm", c.template.thresholds.ap_mm, |m| {
        let (v, pose) = worst(&m.poses, |p| Some(p.ap_m)).ok_or("not run: no pose measured")?;
        Ok((1e3 * v, format!("largest of the poses ({pose}); 7.2.1")))
    })
}

fn pose_accuracy_orientation(c: &Context<'_>) -> Criterion {
    measured_criterion(
        c,
        "pose_accuracy_orientation",
        "mrad",
        c.template.thresholds.ap_mrad,
        |m| {
            let (v, pose) = worst(&m.poses, |p| {
                p.ap_abc_rad
                    .map(|a| a.iter().fold(0.0, |m: f64, v| m.max(v.abs())))
            })
            .ok_or("not run: no orientations measured (qx, qy, qz, qw)")?;
            Ok((
                1e3 * v,
                format!("largest |APa|, |APb|, |APc| ({pose}); 7.2.1"),
            ))
        },
    )
}

fn pose_repeatability(c: &Context<'_>) -> Criterion {
    measured_criterion(
        c,
        "pose_repeatability",
        "mm",
        c.template.thresholds.rp_mm,
        |m| {
            let (v, pose) = worst(&m.poses, |p| p.rp_m)
                .ok_or("not run: one cycle per pose gives no repeatability (n = 1)")?;
            Ok((1e3 * v, format!("largest of the poses ({pose}); 7.2.2")))
        },
    )
}

fn pose_repeatability_orientation(c: &Context<'_>) -> Criterion {
    measured_criterion(
        c,
        "pose_repeatability_orientation",
        "mrad",
        c.template.thresholds.rp_mrad,
        |m| {
            if m.poses.iter().all(|p| p.ap_abc_rad.is_none()) {
                return Err("not run: no orientations measured (qx, qy, qz, qw)".into());
            }
            let (v, pose) = worst(&m.poses, |p| {
                p.rp_abc_rad
                    .map(|a| a.iter().fold(0.0, |m: f64, v| m.max(v.abs())))
            })
            .ok_or("not run: one cycle per pose gives no repeatability (n = 1)")?;
            Ok((1e3 * v, format!("largest RPa, RPb, RPc ({pose}); 7.2.2")))
        },
    )
}

fn gravity_torque(c: &Context<'_>) -> Criterion {
    let poses = c.cube.map_or(&[][..], |k| &k.poses[..]);
    let worst = poses
        .iter()
        .filter(|p| p.reached)
        .filter_map(|p| Some((p.gravity_torque_ratio?, p)))
        .fold(None, |m: Option<(f64, _)>, x| match m {
            Some(m) if m.0 >= x.0 => Some(m),
            _ => Some(x),
        });
    let load = c.cube.map_or(0.0, |k| k.payload_kg);
    let load = if load > 0.0 {
        format!("{} kg test load", crate::units::fixed(load, 3))
    } else {
        "no load (no rated payload)".into()
    };
    let unreached: Vec<&str> = poses
        .iter()
        .filter(|p| !p.reached)
        .map(|p| p.name.as_str())
        .collect();
    if !poses.is_empty() && !unreached.is_empty() {
        return criterion(
            "gravity_torque",
            None,
            "|tau|/effort",
            Lower,
            c.template.thresholds.gravity_torque_ratio,
            format!("not run: {} not reached", unreached.join(", ")),
        );
    }
    let note = match worst {
        Some((_, p)) => format!(
            "largest at the poses ({}, {}), {load}",
            p.name,
            p.gravity_torque_joint.as_deref().unwrap_or("-")
        ),
        None if poses.iter().any(|p| p.reached) => "not run: the URDF has no effort limits".into(),
        None => "not run: no ISO pose reached".into(),
    };
    criterion(
        "gravity_torque",
        worst.map(|w| w.0),
        "|tau|/effort",
        Lower,
        c.template.thresholds.gravity_torque_ratio,
        note,
    )
}

fn torque(c: &Context<'_>) -> Criterion {
    let limit = c.template.thresholds.torque_ratio;
    let Some(t) = c.trajectory else {
        return criterion("torque", None, "|tau|/effort", Lower, limit, no_plan());
    };
    let worst = t
        .joint_torques
        .iter()
        .filter_map(|j| Some((j.ratio?, j.joint.as_str())))
        .fold(None, |m: Option<(f64, &str)>, x| match m {
            Some(m) if m.0 >= x.0 => Some(m),
            _ => Some(x),
        });
    criterion(
        "torque",
        worst.map(|w| w.0),
        "|tau|/effort",
        Lower,
        limit,
        match worst {
            Some((_, joint)) => {
                format!("peak over the trajectory ({joint})")
            }
            None => "not run: no effort limits in the URDF".into(),
        },
    )
}

fn velocity(c: &Context<'_>) -> Criterion {
    let limit = c.template.thresholds.velocity_ratio;
    let Some(t) = c.trajectory else {
        return criterion("velocity", None, "|qd|/limit", Lower, limit, no_plan());
    };
    let worst = t
        .joint_margins
        .iter()
        .map(|m| (m.velocity_ratio, m.joint.as_str()))
        .fold(None, |m: Option<(f64, &str)>, x| match m {
            Some(m) if m.0 >= x.0 => Some(m),
            _ => Some(x),
        });
    let judged = if limit.pass < 1.0 {
        "against the template's ceiling"
    } else {
        "judged against the limit only"
    };
    criterion(
        "velocity",
        worst.map(|w| w.0),
        "|qd|/limit",
        Lower,
        limit,
        format!("peak ({}); {judged}", worst.map_or("-", |w| w.1)),
    )
}

fn constraint_satisfaction(c: &Context<'_>) -> Criterion {
    let limit = c.template.thresholds.constraint_satisfaction;
    let Some(t) = c.trajectory else {
        return criterion(
            "constraint_satisfaction",
            None,
            "fraction",
            Higher,
            limit,
            no_plan(),
        );
    };
    let note = match (&t.constraint_satisfaction_rate, &t.workspace_region) {
        (Some(_), Some(_)) => "samples with the TCP inside the work region".into(),
        _ => "not run: no work region (template [region] or a scene cell)".into(),
    };
    criterion(
        "constraint_satisfaction",
        t.constraint_satisfaction_rate,
        "fraction",
        Higher,
        limit,
        note,
    )
}

fn mounting_plane(c: &Context<'_>) -> Criterion {
    let limit = c.template.thresholds.mounting_clearance_m;
    let Some(t) = c.trajectory else {
        return criterion("mounting_plane", None, "m", Higher, limit, no_plan());
    };
    criterion(
        "mounting_plane",
        t.tcp_min_height_m,
        "m",
        Higher,
        limit,
        match t.tcp_min_height_m {
            Some(_) if t.tcp_samples_below_plane > 0 => format!(
                "lowest TCP height; {} samples below the plane",
                t.tcp_samples_below_plane
            ),
            Some(_) => "lowest TCP height over the samples".into(),
            None => "not run: no trajectory samples".into(),
        },
    )
}

/// Why a clearance criterion could not be judged: no plan, no collision
/// geometry, or (for the obstacle criteria) no obstacle.
fn no_clearance(t: Option<&TrajectoryNumbers>, obstacles: bool) -> Option<String> {
    match t {
        None => Some(no_plan()),
        Some(t) if t.min_distance.is_none() => Some("not run: no collision geometry".into()),
        Some(t) if obstacles && t.obstacle_clearance.is_none() => {
            Some("not run: no obstacles in the scene (--scene)".into())
        }
        Some(_) => None,
    }
}

fn min_distance(c: &Context<'_>) -> Criterion {
    let limit = c.template.thresholds.min_distance_m;
    let closest = c.trajectory.and_then(|p| p.obstacle_clearance.as_ref());
    criterion(
        "min_distance",
        closest.map(|c| c.distance_m),
        "m",
        Higher,
        limit,
        no_clearance(c.trajectory, true).unwrap_or_else(|| {
            closest.map_or_else(String::new, |c| {
                format!("{} - {} at {:.3} s", c.a, c.b, c.t_s)
            })
        }),
    )
}

/// The closest pair of own links the motion brings closer than they are
/// built; pairs that close by construction pass (a shoulder's housing beside
/// the base it turns on is not a risk).
fn self_clearance(c: &Context<'_>) -> Criterion {
    let limit = c.template.thresholds.self_clearance_m;
    let t = c.trajectory;
    if let Some(why) = no_clearance(t, false) {
        return criterion("self_clearance", None, "m", Higher, limit, why);
    }
    let pairs = t.map_or(&[][..], |t| &t.self_clearance[..]);
    let built = pairs.iter().filter(|p| p.by_construction).count();
    let as_built = match built {
        0 => String::new(),
        n => format!(
            "; {n} pair{} as close as built, judged against their gap",
            if n == 1 { "" } else { "s" }
        ),
    };
    match pairs.iter().find(|p| !p.by_construction) {
        Some(p) => criterion(
            "self_clearance",
            Some(p.min_distance_m),
            "m",
            Higher,
            limit,
            format!("{} - {}{as_built}", p.a, p.b),
        ),
        None => {
            let mut row = criterion("self_clearance", None, "m", Higher, limit, String::new());
            row.status = Status::Pass;
            row.note = if pairs.is_empty() {
                "no pair of own links checked".into()
            } else {
                format!("every checked pair stays as far apart as it is built{as_built}")
            };
            row
        }
    }
}

fn cri(c: &Context<'_>) -> Criterion {
    let limit = c.template.thresholds.cri_s_per_mm;
    let t = c.trajectory;
    let why = no_clearance(t, true);
    criterion(
        "cri",
        t.filter(|_| why.is_none()).map(|p| p.cri_s_per_mm),
        "s/mm",
        Lower,
        limit,
        why.unwrap_or_else(|| {
            t.map_or_else(String::new, |p| {
                format!(
                    "Σ dt/d over samples closer than {} mm to an obstacle; {} high-risk span{}",
                    crate::units::fixed(1e3 * p.cri_distance_m, 0),
                    p.high_risk_spans.len(),
                    if p.high_risk_spans.len() == 1 {
                        ""
                    } else {
                        "s"
                    }
                )
            })
        }),
    )
}

fn takt(c: &Context<'_>) -> Criterion {
    let limit = c.template.thresholds.takt_margin;
    let t = c.trajectory;
    let margin = t.and_then(|p| p.takt_margin);
    criterion(
        "takt",
        margin,
        "fraction",
        Higher,
        limit,
        match (t, margin) {
            (None, _) => no_plan(),
            (Some(_), None) => "not run: no takt target (takt_s)".into(),
            (Some(p), Some(_)) => format!(
                "{:.3} s of {:.3} s",
                p.duration_s,
                p.takt_target_s.unwrap_or(f64::NAN)
            ),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_read_both_ways() {
        let l = Limit {
            pass: 0.8,
            warn: 1.0,
        };
        assert_eq!(judge(0.8, Direction::LowerIsBetter, l), Status::Pass);
        assert_eq!(judge(0.9, Direction::LowerIsBetter, l), Status::Warn);
        assert_eq!(judge(1.1, Direction::LowerIsBetter, l), Status::Fail);
        assert_eq!(judge(f64::NAN, Direction::LowerIsBetter, l), Status::Fail);
        let l = Limit {
            pass: 0.1,
            warn: 0.0,
        };
        assert_eq!(judge(0.2, Direction::HigherIsBetter, l), Status::Pass);
        assert_eq!(judge(0.05, Direction::HigherIsBetter, l), Status::Warn);
        assert_eq!(judge(-0.1, Direction::HigherIsBetter, l), Status::Fail);
    }

    fn row(status: Status, required: bool) -> Criterion {
        let mut c = criterion(
            "takt",
            None,
            "",
            Lower,
            Limit {
                pass: 0.0,
                warn: 0.0,
            },
            String::new(),
        );
        c.status = status;
        c.required = required;
        c
    }

    #[test]
    fn a_required_criterion_not_run_makes_the_report_incomplete() {
        use Status::*;
        assert_eq!(overall(&[row(Pass, true), row(NotRun, true)]), Incomplete);
        assert_eq!(overall(&[row(Pass, true), row(NotRun, false)]), Pass);
        assert_eq!(overall(&[row(Fail, true), row(NotRun, true)]), Fail);
        assert_eq!(overall(&[row(Warn, true), row(Fail, false)]), Warn);
        assert_eq!(overall(&[row(Pass, false)]), Incomplete);
    }
}
