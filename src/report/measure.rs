//! ISO 9283:1998 pose accuracy (AP, clause 7.2.1) and pose repeatability
//! (RP, clause 7.2.2) from measured positions of the ISO poses.
//!
//! The measurement file is CSV with a header naming the columns `pose`,
//! `cycle`, `x_m`, `y_m`, `z_m` and optionally `qx`, `qy`, `qz`, `qw` (the
//! measured tool orientation, base frame), in any order; `pose` is `P1` ..
//! `P5` (or `1` .. `5`). Positions are in the robot's base frame, m, of the
//! TCP. The file's row order is the order the poses were measured in:
//! ISO 9283:1998 clause 6.9 asks for 30 cycles of P1, P5, P4, P3, P2, which
//! [`sequence`] checks.

use std::collections::BTreeMap;

use nalgebra::{UnitQuaternion, Vector3};

use super::model::{IsoPose, PoseAccuracy};
use crate::diagnostic::LocatedError;
use crate::source::Source;

/// Cycles ISO 9283:1998 clause 6.9 asks for.
pub const ISO_CYCLES: usize = 30;

/// The pose order of one cycle (ISO 9283:1998, 7.2.1), 0-based indices.
pub const ISO_SEQUENCE: [usize; 5] = [0, 4, 3, 2, 1];

/// How a measurement file follows clause 6.9.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sequence {
    /// Distinct cycles.
    pub cycles: usize,
    /// The fewest measurements of a measured pose.
    pub fewest_cycles: usize,
    /// Poses with no measurement, 0-based.
    pub missing: Vec<usize>,
    /// Cycles whose poses, in file order, are not P1, P5, P4, P3, P2.
    pub out_of_sequence: usize,
}

/// Checks cycles, missing poses and the pose order of each cycle (rows in
/// file order; a cycle is the rows sharing a cycle number).
pub fn sequence(measurements: &[Measurement]) -> Sequence {
    let mut cycles: Vec<(u64, Vec<usize>)> = Vec::new();
    let mut per_pose = [0usize; 5];
    for m in measurements {
        per_pose[m.pose] += 1;
        match cycles.iter_mut().find(|(c, _)| *c == m.cycle) {
            Some((_, poses)) => poses.push(m.pose),
            None => cycles.push((m.cycle, vec![m.pose])),
        }
    }
    Sequence {
        cycles: cycles.len(),
        fewest_cycles: per_pose
            .iter()
            .copied()
            .filter(|&n| n > 0)
            .min()
            .unwrap_or(0),
        missing: (0..5).filter(|&k| per_pose[k] == 0).collect(),
        out_of_sequence: cycles
            .iter()
            .filter(|(_, poses)| poses[..] != ISO_SEQUENCE[..])
            .count(),
    }
}

/// One measured pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// 0 for P1 .. 4 for P5.
    pub pose: usize,
    /// The cycle it was measured in.
    pub cycle: u64,
    /// Measured position, base frame, m.
    pub position_m: Vector3<f64>,
    /// Measured orientation, base frame; None when the file has none.
    pub orientation: Option<UnitQuaternion<f64>>,
}

/// Where measurements come from, as their file says.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Provenance {
    /// The `#` comment lines before the header, without the `#` (at most
    /// 20 lines of 200 characters).
    pub lines: Vec<String>,
    /// Whether they call the data synthetic, simulated or generated.
    pub synthetic: bool,
}

/// Characters of a provenance line printed (the rest is cut, marked "…").
const PROVENANCE_LINE_CHARS: usize = 200;

/// The provenance `source` states.
pub fn provenance(source: &Source) -> Provenance {
    let lines: Vec<String> = source
        .text()
        .lines()
        .map(str::trim)
        .take_while(|l| l.is_empty() || l.starts_with('#'))
        .filter_map(|l| l.strip_prefix('#'))
        .map(|l| {
            // A longer line is cut where the page says so, never mid-sentence
            // without a mark.
            let l = l.trim();
            match l.char_indices().nth(PROVENANCE_LINE_CHARS) {
                Some((end, _)) => format!("{}…", &l[..end]),
                None => l.to_string(),
            }
        })
        .filter(|l| !l.is_empty())
        .take(20)
        .collect();
    let synthetic = lines.iter().any(|l| {
        let l = l.to_lowercase();
        ["synthetic", "simulated", "generated"]
            .iter()
            .any(|w| l.contains(w))
    });
    Provenance { lines, synthetic }
}

/// Parses measurements (CSV); errors are located in `source`.
pub fn parse(source: &Source) -> Result<Vec<Measurement>, LocatedError> {
    let text = source.text();
    let err = |line: usize, column: usize, message: String| {
        LocatedError::at_line(source, line, column, message)
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((h, header)) = lines.next() else {
        return Err(err(
            1,
            1,
            "empty file: expected a header `pose,cycle,x_m,y_m,z_m`".into(),
        ));
    };
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |c: &str| columns.iter().position(|&n| n == c);
    let mut required = [0usize; 5];
    for (slot, c) in required
        .iter_mut()
        .zip(["pose", "cycle", "x_m", "y_m", "z_m"])
    {
        *slot = find(c).ok_or_else(|| {
            err(
                h + 1,
                1,
                format!("the header has no `{c}` column (need pose, cycle, x_m, y_m, z_m)"),
            )
        })?;
    }
    let quat: Vec<Option<usize>> = ["qx", "qy", "qz", "qw"].iter().map(|c| find(c)).collect();
    let has_quat = quat.iter().all(Option::is_some);
    if !has_quat && quat.iter().any(Option::is_some) {
        return Err(err(
            h + 1,
            1,
            "orientation needs all of qx, qy, qz, qw".into(),
        ));
    }
    let mut out = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != columns.len() {
            return Err(err(
                i + 1,
                1,
                format!("{} fields, the header has {}", cells.len(), columns.len()),
            ));
        }
        let column_of = |k: usize| cells[..k].iter().map(|c| c.len() + 1).sum::<usize>() + 1;
        let number = |k: usize, what: &str| -> Result<f64, LocatedError> {
            let cell = cells[k].trim();
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    err(
                        i + 1,
                        column_of(k),
                        format!("`{cell}` is not a finite {what}"),
                    )
                })
        };
        let pose_cell = cells[required[0]].trim();
        let pose = pose_cell
            .strip_prefix('P')
            .or_else(|| pose_cell.strip_prefix('p'))
            .unwrap_or(pose_cell)
            .parse::<usize>()
            .ok()
            .filter(|p| (1..=5).contains(p))
            .ok_or_else(|| {
                err(
                    i + 1,
                    column_of(required[0]),
                    format!("`{pose_cell}` is not an ISO pose (P1 .. P5)"),
                )
            })?;
        let cycle_cell = cells[required[1]].trim();
        let cycle = cycle_cell.parse::<u64>().map_err(|_| {
            err(
                i + 1,
                column_of(required[1]),
                format!("`{cycle_cell}` is not a cycle number"),
            )
        })?;
        let position_m = Vector3::new(
            number(required[2], "x in m")?,
            number(required[3], "y in m")?,
            number(required[4], "z in m")?,
        );
        let orientation = if has_quat {
            let q: Vec<f64> = quat
                .iter()
                .flatten()
                .map(|&k| number(k, "quaternion component"))
                .collect::<Result<_, _>>()?;
            let raw = nalgebra::Quaternion::new(q[3], q[0], q[1], q[2]);
            if raw.norm() < 1e-9 {
                return Err(err(
                    i + 1,
                    column_of(quat[0].unwrap_or(0)),
                    "zero quaternion".into(),
                ));
            }
            Some(UnitQuaternion::from_quaternion(raw))
        } else {
            None
        };
        out.push(Measurement {
            pose: pose - 1,
            cycle,
            position_m,
            orientation,
        });
    }
    Ok(out)
}

/// Mean and sample standard deviation (n - 1; 0 for one value).
fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// AP and RP of every pose that has measurements, against the commanded
/// positions and orientation (`commanded_rotation`, base frame).
pub fn accuracy(
    measurements: &[Measurement],
    poses: &[IsoPose],
    commanded_rotation: &UnitQuaternion<f64>,
) -> Vec<PoseAccuracy> {
    let mut by_pose: BTreeMap<usize, Vec<&Measurement>> = BTreeMap::new();
    for m in measurements {
        by_pose.entry(m.pose).or_default().push(m);
    }
    by_pose
        .into_iter()
        .filter_map(|(k, ms)| {
            let pose = poses.get(k)?;
            let c = Vector3::from(pose.position_m);
            let n = ms.len() as f64;
            let mean = ms.iter().map(|m| m.position_m).sum::<Vector3<f64>>() / n;
            let ap = mean - c;
            let l: Vec<f64> = ms.iter().map(|m| (m.position_m - mean).norm()).collect();
            let (l_mean, s_l) = mean_sd(&l);
            // One measurement has no spread: no repeatability.
            let repeated = ms.len() >= 2;
            let (ap_abc, rp_abc) = if ms.iter().all(|m| m.orientation.is_some()) {
                // Small rotation errors: components of log(R_c^T R_m) in
                // base axes, about x, y, z (a, b, c).
                let errors: Vec<Vector3<f64>> = ms
                    .iter()
                    .filter_map(|m| m.orientation)
                    .map(|q| (q * commanded_rotation.inverse()).scaled_axis())
                    .collect();
                let comp = |a: usize| mean_sd(&errors.iter().map(|e| e[a]).collect::<Vec<_>>());
                let [a, b, cc] = [comp(0), comp(1), comp(2)];
                (
                    Some([a.0, b.0, cc.0]),
                    repeated.then_some([3.0 * a.1, 3.0 * b.1, 3.0 * cc.1]),
                )
            } else {
                (None, None)
            };
            Some(PoseAccuracy {
                pose: pose.name.clone(),
                cycles: ms.len(),
                commanded_m: pose.position_m,
                mean_m: [mean.x, mean.y, mean.z],
                ap_xyz_m: [ap.x, ap.y, ap.z],
                ap_m: ap.norm(),
                l_mean_m: l_mean,
                s_l_m: repeated.then_some(s_l),
                rp_m: repeated.then_some(l_mean + 3.0 * s_l),
                ap_abc_rad: ap_abc,
                rp_abc_rad: rp_abc,
            })
        })
        .collect()
}
