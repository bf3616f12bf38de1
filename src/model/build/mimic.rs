//! Mimic resolution: which `<mimic>` tags the model follows, and each
//! moving joint's [`Coordinate`] (independent, or a multiple of an
//! independent leader plus an offset, chains composed). A tag naming no
//! usable leader, or on a cycle of tags, is reported and ignored, so the
//! joint is independent, as Pinocchio reads it. Owns the mimic checks that
//! need the tree (U301, U303); not the ones over the built model (zero
//! multiplier, inconsistent ranges), which are lint rules.

use std::collections::HashMap;
use std::ops::Range;

use super::attr_span;
use crate::diagnostic::{Diagnostic, Rule};
use crate::model::{Coordinate, Document, Joint};

/// Drops the `<mimic>` of every moving joint whose leader is unusable
/// (U301 `mimic-unknown-joint`, in body order), then of every joint on a
/// cycle of leaders (U303 `mimic-cycle`, one per cycle), and gives each
/// moving joint its coordinate. Returns the independent coordinates: the
/// joint of each, in body order.
pub(super) fn resolve_coordinates(
    doc: &Document,
    joints: &mut [Joint],
    joint_by_name: &HashMap<&str, usize>,
    moving_joints: &[usize],
    errors: &mut Vec<Diagnostic>,
) -> Vec<usize> {
    drop_unknown_leaders(doc, joints, joint_by_name, moving_joints, errors);
    let (cyclic, cycle_errors) = mimic_cycles(doc, joints, joint_by_name);
    errors.extend(cycle_errors);
    for j in cyclic {
        joints[j].mimic = None;
    }
    assign_coordinates(joints, joint_by_name, moving_joints)
}

/// U301 `mimic-unknown-joint` for each moving joint whose `<mimic>` names
/// no moving joint of the tree, in body order; those tags are dropped.
fn drop_unknown_leaders(
    doc: &Document,
    joints: &mut [Joint],
    joint_by_name: &HashMap<&str, usize>,
    moving_joints: &[usize],
    errors: &mut Vec<Diagnostic>,
) {
    let moving: Vec<bool> = (0..joints.len())
        .map(|j| moving_joints.contains(&j))
        .collect();
    let broken: Vec<usize> = moving_joints
        .iter()
        .copied()
        .filter_map(|j| {
            let d = check_mimic_leader(doc, joints, joint_by_name, &moving, j).err()?;
            errors.push(d);
            Some(j)
        })
        .collect();
    for j in broken {
        joints[j].mimic = None;
    }
}

/// Numbers the moving joints without a `<mimic>` as the independent
/// coordinates, in body order, then resolves every follower to its leader's.
fn assign_coordinates(
    joints: &mut [Joint],
    joint_by_name: &HashMap<&str, usize>,
    moving_joints: &[usize],
) -> Vec<usize> {
    let mut coordinates = Vec::new();
    for &j in moving_joints {
        if joints[j].mimic.is_none() {
            joints[j].coordinate = Coordinate::Independent(coordinates.len());
            coordinates.push(j);
        }
    }
    for &j in moving_joints {
        if joints[j].mimic.is_some() {
            joints[j].coordinate = resolve_mimic(joints, joint_by_name, j);
        }
    }
    coordinates
}

/// Whether the `<mimic>` of `follower` names a moving joint of the tree;
/// else why not, located.
fn check_mimic_leader(
    doc: &Document,
    joints: &[Joint],
    by_name: &HashMap<&str, usize>,
    moving: &[bool],
    follower: usize,
) -> Result<(), Diagnostic> {
    let Some((leader_name, _, _)) = &joints[follower].mimic else {
        return Ok(());
    };
    let why = match by_name.get(leader_name.as_str()) {
        Some(&l) if moving[l] => return Ok(()),
        None => "does not exist",
        Some(&l) if joints[l].joint_type.is_moving() => "is not connected to the root link",
        Some(_) => "is not a moving joint",
    };
    Err(Diagnostic::new(
        Rule::MimicUnknownJoint,
        mimic_span(doc, follower),
        format!(
            "joint '{}' mimics '{leader_name}', which {why}; the mimic is ignored",
            joints[follower].name
        ),
    )
    .with_help("name a revolute, continuous or prismatic joint of this robot"))
}

fn mimic_span(doc: &Document, j: usize) -> Range<usize> {
    let e = doc.joint(j);
    attr_span(e.child("mimic"), "joint", e.name_range())
}

/// The joints on cycles of `<mimic>` leaders (each leader already checked
/// to exist), and one located U303 `mimic-cycle` per cycle.
fn mimic_cycles(
    doc: &Document,
    joints: &[Joint],
    by_name: &HashMap<&str, usize>,
) -> (Vec<usize>, Vec<Diagnostic>) {
    let leader = |j: usize| {
        joints[j]
            .mimic
            .as_ref()
            .and_then(|(name, _, _)| by_name.get(name.as_str()).copied())
    };
    let mut on_cycle = vec![false; joints.len()];
    let mut errors = Vec::new();
    for start in 0..joints.len() {
        let mut path = vec![start];
        while let Some(l) = leader(path[path.len() - 1]) {
            if on_cycle[l] {
                break;
            }
            let Some(at) = path.iter().position(|&p| p == l) else {
                path.push(l);
                continue;
            };
            let cycle = &path[at..];
            let mut names: Vec<&str> = cycle.iter().map(|&c| joints[c].name.as_str()).collect();
            names.push(&joints[l].name);
            for &c in cycle {
                on_cycle[c] = true;
            }
            errors.push(
                Diagnostic::new(
                    Rule::MimicCycle,
                    mimic_span(doc, l),
                    format!(
                        "mimic joints form a cycle: {}; the mimics of the cycle are ignored",
                        names.join(" -> ")
                    ),
                )
                .with_help("one joint of the cycle must be independent (no <mimic>)"),
            );
            break;
        }
    }
    let members = (0..joints.len()).filter(|&j| on_cycle[j]).collect();
    (members, errors)
}

/// Follows `<mimic>` links from a follower whose leaders were checked to its
/// independent leader, composing multipliers and offsets.
fn resolve_mimic(joints: &[Joint], by_name: &HashMap<&str, usize>, follower: usize) -> Coordinate {
    let mut multiplier = 1.0;
    let mut offset = 0.0;
    let mut current = follower;
    loop {
        match (&joints[current].mimic, joints[current].coordinate) {
            (_, Coordinate::Independent(k)) if current != follower => {
                return Coordinate::Mimic {
                    leader: k,
                    multiplier,
                    offset,
                };
            }
            (Some((leader_name, m, o)), _) => {
                // value(current) = m * value(leader) + o
                offset += multiplier * o;
                multiplier *= m;
                match by_name.get(leader_name.as_str()) {
                    Some(&l) => current = l,
                    None => return Coordinate::None,
                }
            }
            _ => return Coordinate::None,
        }
    }
}
