//! The impact on the whole robot: total mass, centre of mass at the neutral
//! configuration, and the gravity torques of every coordinate.

use nalgebra::Vector3;

use super::coordinates::PlanCoordinate;
use super::sampling::{Acc, Largest};
use crate::kinematics::{self, TreeData};
use crate::model::Model;

/// Gravity torques of one coordinate in both files.
#[derive(Debug, Clone, PartialEq)]
pub struct GravityChange {
    /// Index into [`super::Impact::coordinates`].
    pub coordinate: usize,
    /// "N·m" or "N".
    pub unit: &'static str,
    /// Largest |g_new - g_old| (shared coordinates only).
    pub change: Option<Largest>,
    /// Largest |g| in each file (None: not a coordinate of that file).
    pub old_peak: Option<f64>,
    /// Largest |g| in the new file, `unit` (None: not a coordinate of it).
    pub new_peak: Option<f64>,
    /// Effort limits (None: no positive limit).
    pub old_effort: Option<f64>,
    /// The new file's effort limit, `unit` (None: no positive limit).
    pub new_effort: Option<f64>,
}

impl GravityChange {
    /// The largest change as a fraction of the effort limit (the new one,
    /// else the old).
    pub fn change_of_effort(&self) -> Option<f64> {
        let effort = self.new_effort.or(self.old_effort)?;
        Some(self.change?.value / effort)
    }
}

/// Mass, centre of mass and gravity torques of the whole robot.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotImpact {
    /// Total mass of the old robot, kg.
    pub old_mass_kg: f64,
    /// Total mass of the new robot, kg.
    pub new_mass_kg: f64,
    /// Centre of mass at the neutral configuration, in each root link frame, m.
    pub old_com_m: Vector3<f64>,
    /// The same for the new robot, new root link frame, m.
    pub new_com_m: Vector3<f64>,
    /// Whether the old root link is the new root (so the two frames agree).
    pub same_root: bool,
    /// Gravity torques per plan coordinate.
    pub gravity: Vec<GravityChange>,
}

/// Centre of mass of the root's tree in the root frame (after FK), m.
fn centre_of_mass(model: &Model, tree: &TreeData) -> Vector3<f64> {
    let mut mass = 0.0;
    let mut moment = Vector3::zeros();
    for (body, world_from_body) in model.bodies.iter().zip(&tree.world_from_body) {
        mass += body.mass;
        moment += (world_from_body * nalgebra::Point3::from(body.com)).coords * body.mass;
    }
    if mass > 0.0 {
        moment / mass
    } else {
        Vector3::zeros()
    }
}

/// Centre of mass of `model` at configuration `q` (length `model.nq()`), in
/// its root link frame, m.
pub(super) fn centre_of_mass_at(model: &Model, q: &[f64]) -> Vector3<f64> {
    let mut tree = TreeData::new(model);
    kinematics::forward_kinematics(model, &mut tree, q);
    centre_of_mass(model, &tree)
}

/// The gravity torques of every plan coordinate: the largest change
/// (`total.gravity`), each file's peak and its effort limit.
pub(super) fn gravity(
    om: &Model,
    nm: &Model,
    coordinates: &[PlanCoordinate],
    total: &Acc,
) -> Vec<GravityChange> {
    let effort = |model: &Model, j: usize| model.joints[j].usable_effort();
    coordinates
        .iter()
        .enumerate()
        .map(|(i, c)| GravityChange {
            coordinate: i,
            unit: if c.unit == "m" { "N" } else { "N·m" },
            change: (c.old.is_some() && c.new.is_some()).then_some(total.gravity[i]),
            old_peak: c.old.map(|k| total.old_peak[k]),
            new_peak: c.new.map(|k| total.new_peak[k]),
            old_effort: c.old.and_then(|k| effort(om, om.coordinates[k])),
            new_effort: c.new.and_then(|k| effort(nm, nm.coordinates[k])),
        })
        .collect()
}
