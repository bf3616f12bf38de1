//! Which coordinates the samples draw, and how: the independent coordinates
//! of both models paired through the joint matching, each drawn in the
//! range both files allow or held at its neutral value.

use crate::diff::matching::Matching;
use crate::model::{Coordinate, Model};

/// How one coordinate is set in the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanCoordinate {
    /// Independent coordinate index in the old and new model.
    pub old: Option<usize>,
    /// Independent coordinate index in the new model (None: not in it).
    pub new: Option<usize>,
    /// The joint's name in the old file (None: not in it).
    pub old_joint: Option<String>,
    /// The joint's name in the new file (None: not in it).
    pub new_joint: Option<String>,
    /// "rad" or "m".
    pub unit: &'static str,
    /// Drawn uniformly in `[lower, upper]`; held at `lower` when `held`.
    pub lower: f64,
    /// Upper end of the drawn range, `unit`.
    pub upper: f64,
    /// Whether the coordinate is held rather than drawn.
    pub held: bool,
}

impl PlanCoordinate {
    /// The name to show: the new joint's, else the old one's.
    pub fn name(&self) -> &str {
        self.new_joint
            .as_deref()
            .or(self.old_joint.as_deref())
            .unwrap_or("")
    }

    /// 0 clamped into the range: the value a held coordinate keeps. An
    /// empty range (lower above upper, a lint finding) holds `lower`.
    pub fn neutral(&self) -> f64 {
        if self.lower <= self.upper {
            0.0f64.clamp(self.lower, self.upper)
        } else {
            self.lower
        }
    }
}

/// Pairs the independent coordinates of both models; says in `notes` which
/// are held and which ranges do not overlap.
pub(super) fn plan(
    old: &Model,
    new: &Model,
    matching: &Matching,
    notes: &mut Vec<String>,
) -> Vec<PlanCoordinate> {
    let mut out = Vec::new();
    let mut new_used = vec![false; new.nq()];
    for (ko, &jo) in old.coordinates.iter().enumerate() {
        let a = &old.joints[jo];
        let partner =
            matching.joints.old_to_new[jo].and_then(|jn| match new.joints[jn].coordinate {
                Coordinate::Independent(kn)
                    if new.joints[jn].joint_type.is_angular() == a.joint_type.is_angular() =>
                {
                    Some((kn, jn))
                }
                _ => None,
            });
        let (lo, hi) = a.sampling_range();
        match partner {
            Some((kn, jn)) => {
                new_used[kn] = true;
                let b = &new.joints[jn];
                let (nlo, nhi) = b.sampling_range();
                let (mut lower, mut upper) = (lo.max(nlo), hi.min(nhi));
                if lower > upper {
                    notes.push(format!(
                        "joint '{}': the old range [{lo}, {hi}] and the new [{nlo}, {nhi}] {} do not overlap; sampled in the new range",
                        b.name,
                        b.joint_type.units().position
                    ));
                    (lower, upper) = (nlo, nhi);
                }
                out.push(PlanCoordinate {
                    old: Some(ko),
                    new: Some(kn),
                    old_joint: Some(a.name.clone()),
                    new_joint: Some(b.name.clone()),
                    unit: b.joint_type.units().position,
                    lower,
                    upper,
                    held: false,
                });
            }
            None => out.push(PlanCoordinate {
                old: Some(ko),
                new: None,
                old_joint: Some(a.name.clone()),
                new_joint: None,
                unit: a.joint_type.units().position,
                lower: lo,
                upper: hi,
                held: true,
            }),
        }
    }
    for (kn, &jn) in new.coordinates.iter().enumerate() {
        if new_used[kn] {
            continue;
        }
        let b = &new.joints[jn];
        let (lower, upper) = b.sampling_range();
        out.push(PlanCoordinate {
            old: None,
            new: Some(kn),
            old_joint: None,
            new_joint: Some(b.name.clone()),
            unit: b.joint_type.units().position,
            lower,
            upper,
            held: true,
        });
    }
    for c in out.iter().filter(|c| c.held) {
        let which = if c.old.is_some() { "old" } else { "new" };
        notes.push(format!(
            "joint '{}' is an independent coordinate of the {which} file only: held at {} {} in every sample",
            c.name(),
            c.neutral(),
            c.unit
        ));
    }
    out
}

/// The configurations of the old (length `nq_old`) and new (length
/// `nq_new`) model with every coordinate at its neutral value: where the
/// held ones stay, and what drawn ones start from.
pub(super) fn held(
    coordinates: &[PlanCoordinate],
    nq_old: usize,
    nq_new: usize,
) -> (Vec<f64>, Vec<f64>) {
    let mut q_old_held = vec![0.0; nq_old];
    let mut q_new_held = vec![0.0; nq_new];
    for c in coordinates {
        let v = c.neutral();
        if let Some(k) = c.old {
            q_old_held[k] = v;
        }
        if let Some(k) = c.new {
            q_new_held[k] = v;
        }
    }
    (q_old_held, q_new_held)
}
