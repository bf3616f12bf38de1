//! The impact on one base -> tip chain: its largest tip displacement and
//! rotation, the joint ranges along it, and (when asked) its workspace.

use super::chains::ChainPair;
use super::coordinates::PlanCoordinate;
use super::sampling::{Acc, Largest};
use super::{ImpactError, Options};
use crate::diff::matching::Matching;
use crate::diff::side::Side;
use crate::kinematics::Chain;
use crate::model::{JointType, Model};
use crate::workspace;

/// A joint's range as one file has it.
#[derive(Debug, Clone, PartialEq)]
pub struct JointRange {
    /// The joint's name.
    pub joint: String,
    /// The joint's type.
    pub joint_type: JointType,
    /// rad or m (`unit`); continuous joints: [-pi, pi].
    pub lower: f64,
    /// rad or m (`unit`).
    pub upper: f64,
    /// "rad" or "m".
    pub unit: &'static str,
}

/// A moving joint of a chain whose range or type differs (None: not a
/// moving joint of that file's chain).
#[derive(Debug, Clone, PartialEq)]
pub struct RangeChange {
    /// The range in the old file.
    pub old: Option<JointRange>,
    /// The range in the new file.
    pub new: Option<JointRange>,
}

/// Workspace hull and reach of one chain in both files.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceChange {
    /// Configurations sampled per file.
    pub samples: u64,
    /// Convex hull volume of the old chain's tip positions, m³.
    pub old_hull_volume_m3: f64,
    /// Convex hull volume of the new chain's tip positions, m³.
    pub new_hull_volume_m3: f64,
    /// Largest distance of the tip from the base origin, m.
    pub old_max_reach_m: f64,
    /// The same in the new file, m.
    pub new_max_reach_m: f64,
}

/// The impact on one base -> tip chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainImpact {
    /// Base link name in the old file.
    pub old_base: String,
    /// Tip link name in the old file.
    pub old_tip: String,
    /// Base link name in the new file.
    pub new_base: String,
    /// Tip link name in the new file.
    pub new_tip: String,
    /// Plan coordinates (indices into [`super::Impact::coordinates`]) that move
    /// either chain.
    pub coordinates: Vec<usize>,
    /// Chain coordinates of one file with no partner on the other chain.
    pub only_old: Vec<String>,
    /// The same for the new file.
    pub only_new: Vec<String>,
    /// Largest distance between the old and new tip origins (base frame), m.
    pub displacement: Largest,
    /// Largest angle between the old and new tip frames, rad.
    pub rotation: Largest,
    /// Moving joints of the chain whose range or type differs.
    pub ranges: Vec<RangeChange>,
    /// Workspace before and after; None unless asked for.
    pub workspace: Option<WorkspaceChange>,
}

impl ChainImpact {
    /// Whether the two chains are moved by the same coordinates.
    pub fn same_coordinates(&self) -> bool {
        self.only_old.is_empty() && self.only_new.is_empty()
    }
}

/// The impact on chain pair `p`, the `i`th measured: its maxima are read
/// from `total`; its workspace is computed here when `options` ask.
#[allow(clippy::too_many_arguments)]
pub(super) fn measure(
    old: &Side,
    new: &Side,
    matching: &Matching,
    coordinates: &[PlanCoordinate],
    p: &ChainPair,
    total: &Acc,
    i: usize,
    options: &Options,
) -> Result<ChainImpact, ImpactError> {
    let (om, nm) = (&old.model, &new.model);
    // Plan coordinates moving either chain.
    let in_old: Vec<usize> = p.old.coordinates.clone();
    let in_new: Vec<usize> = p.new.coordinates.clone();
    let mut which: Vec<usize> = coordinates
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            c.old.is_some_and(|k| in_old.contains(&k)) || c.new.is_some_and(|k| in_new.contains(&k))
        })
        .map(|(i, _)| i)
        .collect();
    which.sort_unstable();
    let only_old = coordinates
        .iter()
        .filter(|c| {
            c.old.is_some_and(|k| in_old.contains(&k))
                && !c.new.is_some_and(|k| in_new.contains(&k))
        })
        .map(|c| c.old_joint.clone().unwrap_or_default())
        .collect();
    let only_new = coordinates
        .iter()
        .filter(|c| {
            c.new.is_some_and(|k| in_new.contains(&k))
                && !c.old.is_some_and(|k| in_old.contains(&k))
        })
        .map(|c| c.new_joint.clone().unwrap_or_default())
        .collect();

    // Ranges of the moving joints on either path.
    let range = |model: &Model, j: usize| {
        let joint = &model.joints[j];
        let (lower, upper) = joint.range();
        JointRange {
            joint: joint.name.clone(),
            joint_type: joint.joint_type,
            lower,
            upper,
            unit: joint.joint_type.units().position,
        }
    };
    let moving = |model: &Model, chain: &Chain| -> Vec<usize> {
        chain
            .path_joints
            .iter()
            .copied()
            .filter(|&j| model.joints[j].joint_type.is_moving())
            .collect()
    };
    let (old_moving, new_moving) = (moving(om, &p.old), moving(nm, &p.new));
    let mut ranges = Vec::new();
    for &jo in &old_moving {
        let partner = matching.joints.old_to_new[jo].filter(|jn| new_moving.contains(jn));
        let a = range(om, jo);
        let b = partner.map(|jn| range(nm, jn));
        let differs = match &b {
            Some(b) => a.joint_type != b.joint_type || a.lower != b.lower || a.upper != b.upper,
            None => true,
        };
        if differs {
            ranges.push(RangeChange {
                old: Some(a),
                new: b,
            });
        }
    }
    for &jn in &new_moving {
        let partner = matching.joints.new_to_old[jn].filter(|jo| old_moving.contains(jo));
        if partner.is_none() {
            ranges.push(RangeChange {
                old: None,
                new: Some(range(nm, jn)),
            });
        }
    }

    let name = |model: &Model, l: usize| model.links[l].name.clone();
    let workspace = match &options.workspace {
        // A chain without moving joints has a single pose, no workspace.
        Some(_) if p.old.dof() == 0 || p.new.dof() == 0 => None,
        None => None,
        Some(wopts) => {
            let label = format!(
                "{} -> {}",
                name(nm, p.new.base_link),
                name(nm, p.new.tip_link)
            );
            let run = |chain: &Chain| {
                workspace::analyse(chain, wopts, &mut workspace::Silent).map_err(|error| {
                    ImpactError::Workspace {
                        chain: label.clone(),
                        error,
                    }
                })
            };
            let a = run(&p.old)?;
            let b = run(&p.new)?;
            Some(WorkspaceChange {
                samples: wopts.samples,
                old_hull_volume_m3: a.hull.volume_m3,
                new_hull_volume_m3: b.hull.volume_m3,
                old_max_reach_m: a.reach.max_from_base_m,
                new_max_reach_m: b.reach.max_from_base_m,
            })
        }
    };
    Ok(ChainImpact {
        old_base: name(om, p.old.base_link),
        old_tip: name(om, p.old.tip_link),
        new_base: name(nm, p.new.base_link),
        new_tip: name(nm, p.new.tip_link),
        coordinates: which,
        only_old,
        only_new,
        displacement: total.displacement[i],
        rotation: total.rotation[i],
        ranges,
        workspace,
    })
}
