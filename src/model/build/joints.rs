//! The second phase: every `<joint>` as a model [`Joint`] (type, frame,
//! normalised axis, limits, the `<mimic>` as written), the index from joint
//! names to joint indices, and the [`Tree`] the joints attach. Owns the
//! per-joint checks (name, ends, type, origin, axis), made one joint at a
//! time so each joint's diagnostics come together in file order; not the
//! root or loop checks ([`super::tree`]) nor mimic resolution
//! ([`super::mimic`]), which need every joint read first.

use std::collections::HashMap;

use nalgebra::Vector3;

use super::names::{self, Kind};
use super::tree::Tree;
use super::{attr_span, pose};
use crate::diagnostic::{Diagnostic, Rule};
use crate::model::{Coordinate, Document, Joint, JointType, Limits};

/// What [`read_joints`] returns.
pub(super) struct Joints<'d> {
    /// Every joint, in file order; one with an undefined end names link 0
    /// there and is left out of `tree`.
    pub(super) joints: Vec<Joint>,
    /// The first joint of each name.
    pub(super) joint_by_name: HashMap<&'d str, usize>,
    /// Parent and child joints of each link.
    pub(super) tree: Tree,
}

/// Reads every joint, in file order, and attaches it to the tree when both
/// its links exist and its child has no parent yet. Per joint, in this
/// order: U006 `duplicate-name`, U005 `undefined-link` (parent, then child),
/// the note U009 `floating-or-planar-joint`, U004 `non-finite-value` (the
/// origin), U205 `zero-joint-axis`, U008 `multiple-parents`.
pub(super) fn read_joints<'d>(
    doc: &'d Document,
    link_by_name: &HashMap<&str, usize>,
    errors: &mut Vec<Diagnostic>,
    notes: &mut Vec<Diagnostic>,
) -> Joints<'d> {
    let mut joint_by_name = HashMap::new();
    let mut joints = Vec::with_capacity(doc.robot.joints.len());
    let mut tree = Tree::new(doc.robot.links.len());
    for (i, j) in doc.robot.joints.iter().enumerate() {
        names::register(doc, Kind::Joint, &mut joint_by_name, &j.name, i, errors);
        let parent = end_link(doc, i, "parent", &j.parent.link, link_by_name, errors);
        let child = end_link(doc, i, "child", &j.child.link, link_by_name, errors);
        let joint = read_joint(doc, i, parent, child, errors, notes);
        if let (Some(p), Some(c)) = (parent, child) {
            tree.attach(doc, i, p, c, errors);
        }
        joints.push(joint);
    }
    Joints {
        joints,
        joint_by_name,
        tree,
    }
}

/// The index of link `name`, which joint `j`'s `which` element
/// (`<parent>` or `<child>`) names, or U005 `undefined-link` at that name.
fn end_link(
    doc: &Document,
    j: usize,
    which: &str,
    name: &str,
    link_by_name: &HashMap<&str, usize>,
    errors: &mut Vec<Diagnostic>,
) -> Option<usize> {
    let found = link_by_name.get(name).copied();
    if found.is_none() {
        let e = doc.joint(j);
        errors.push(
            Diagnostic::new(
                Rule::UndefinedLink,
                attr_span(e.child(which), "link", e.name_range()),
                format!(
                    "joint '{}' names {which} link '{name}', which is not defined",
                    doc.robot.joints[j].name
                ),
            )
            .with_help("define the link with <link name=\"...\"> or correct the name"),
        );
    }
    found
}

/// Joint `j` as the model reads it, with `parent` and `child` from
/// [`end_link`] (link 0 for an undefined one). Emits, in order, the note
/// U009 and the errors U004 (origin) and U205.
fn read_joint(
    doc: &Document,
    j: usize,
    parent: Option<usize>,
    child: Option<usize>,
    errors: &mut Vec<Diagnostic>,
    notes: &mut Vec<Diagnostic>,
) -> Joint {
    let written = &doc.robot.joints[j];
    let e = doc.joint(j);
    let joint_type = joint_type(doc, j, notes);
    check_origin(doc, j, errors);
    let (axis, axis_written) = unit_axis(doc, j, joint_type, errors);
    let limits = e.child("limit").map(|_| Limits {
        lower: finite_or(written.limit.lower, 0.0),
        upper: finite_or(written.limit.upper, 0.0),
        effort: written.limit.effort,
        velocity: written.limit.velocity,
    });
    Joint {
        name: written.name.clone(),
        joint_type,
        parent_link: parent.unwrap_or(0),
        child_link: child.unwrap_or(0),
        parent_from_joint: pose(&written.origin),
        axis,
        axis_written,
        limits,
        coordinate: Coordinate::None,
        mimic: written.mimic.as_ref().map(|m| {
            (
                m.joint.clone(),
                m.multiplier.unwrap_or(1.0),
                m.offset.unwrap_or(0.0),
            )
        }),
        span: e.range(),
    }
}

/// Joint `j`'s type; a floating or planar joint gets the note U009
/// `floating-or-planar-joint`, as the model treats it as fixed.
fn joint_type(doc: &Document, j: usize, notes: &mut Vec<Diagnostic>) -> JointType {
    let joint_type = match doc.robot.joints[j].joint_type {
        urdf_rs::JointType::Revolute => JointType::Revolute,
        urdf_rs::JointType::Continuous => JointType::Continuous,
        urdf_rs::JointType::Prismatic => JointType::Prismatic,
        urdf_rs::JointType::Fixed => JointType::Fixed,
        urdf_rs::JointType::Floating => JointType::Floating,
        urdf_rs::JointType::Planar => JointType::Planar,
        // The document checks refuse every other type.
        urdf_rs::JointType::Spherical => JointType::Fixed,
    };
    if matches!(joint_type, JointType::Floating | JointType::Planar) {
        let e = doc.joint(j);
        notes.push(
            Diagnostic::new(
                Rule::FloatingOrPlanarJoint,
                attr_span(Some(e), "type", e.name_range()),
                format!(
                    "joint '{}' is {}; it is treated as fixed",
                    doc.robot.joints[j].name,
                    joint_type.as_str()
                ),
            )
            .with_help("model the free motion with prismatic and revolute joints if it matters"),
        );
    }
    joint_type
}

/// U004 `non-finite-value` at joint `j`'s `<origin>` when its `xyz` or
/// `rpy` holds nan or inf.
fn check_origin(doc: &Document, j: usize, errors: &mut Vec<Diagnostic>) {
    let origin = &doc.robot.joints[j].origin;
    if finite(&*origin.xyz) && finite(&*origin.rpy) {
        return;
    }
    let e = doc.joint(j);
    errors.push(Diagnostic::new(
        Rule::NonFiniteValue,
        e.child("origin").map_or(e.name_range(), |o| o.range()),
        format!(
            "joint '{}' has a non-finite origin",
            doc.robot.joints[j].name
        ),
    ));
}

/// Joint `j`'s axis normalised (x when it has no direction) and as
/// written; U205 `zero-joint-axis` when a moving joint's axis has no
/// direction.
fn unit_axis(
    doc: &Document,
    j: usize,
    joint_type: JointType,
    errors: &mut Vec<Diagnostic>,
) -> (Vector3<f64>, Vector3<f64>) {
    let axis_written = Vector3::from(doc.robot.joints[j].axis.xyz.0);
    let norm = axis_written.norm();
    if joint_type.is_moving() && !(norm.is_finite() && norm > 1e-12) {
        let e = doc.joint(j);
        errors.push(
            Diagnostic::new(
                Rule::ZeroJointAxis,
                attr_span(e.child("axis"), "xyz", e.name_range()),
                format!(
                    "joint '{}' has axis ({} {} {}), which has no direction",
                    doc.robot.joints[j].name, axis_written.x, axis_written.y, axis_written.z
                ),
            )
            .with_help("give the axis as a unit vector in the joint frame, e.g. xyz=\"0 0 1\""),
        );
    }
    let axis = if norm > 0.0 && norm.is_finite() {
        axis_written / norm
    } else {
        Vector3::x()
    };
    (axis, axis_written)
}

fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

fn finite_or(v: f64, default: f64) -> f64 {
    if v.is_finite() { v } else { default }
}
