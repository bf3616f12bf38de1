//! The immutable robot model: links, joints, the kinematic tree with fixed
//! joints merged into bodies, the independent coordinates (mimic joints
//! folded in), limits, inertia and geometry, each with its place in the file.
//!
//! Built once from a [`Document`]; never changed by an algorithm. Algorithms
//! take `&Model` plus a scratch `Data` of their own (see `kinematics`).
//! Everything the builder cannot make a tree of (undefined links, duplicate
//! names, cycles, unknown mimic leaders) is a located [`Diagnostic`]; things a
//! usable model can still carry (an extra root, a floating joint treated as
//! fixed) are kept as `notes`.

mod build;
pub mod document;

mod typed;
pub mod values;

use std::ops::Range;
use std::path::PathBuf;

use nalgebra::{Matrix3, Vector3};

pub use build::BuildOptions;
pub use document::{Document, LoadError, Unreadable};

use crate::diagnostic::Diagnostic;
use crate::packages::MeshResolution;
use crate::units::JointUnits;

/// A rigid transform. Names say which frame it maps from and to:
/// `parent_from_joint` maps joint-frame coordinates to parent-frame ones.
pub type Transform = nalgebra::IsometryMatrix3<f64>;

/// A joint's `type` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum JointType {
    /// Rotation about the axis within `<limit>` lower/upper (rad).
    Revolute,
    /// Rotation about the axis without bounds (rad).
    Continuous,
    /// Translation along the axis within `<limit>` lower/upper (m).
    Prismatic,
    /// No motion: the child is merged into the parent's body.
    Fixed,
    /// Kept as written; the model treats it as fixed (with a note).
    Floating,
    /// Kept as written; the model treats it as fixed (with a note).
    Planar,
}

impl JointType {
    /// The URDF spelling (`"revolute"`, `"fixed"`, ...).
    pub fn as_str(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
            JointType::Floating => "floating",
            JointType::Planar => "planar",
        }
    }

    /// Revolute, continuous or prismatic: the joint types the model moves.
    pub fn is_moving(self) -> bool {
        matches!(
            self,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        )
    }

    /// Revolute or continuous: the joint's value is an angle (rad), not a
    /// length (m).
    pub fn is_angular(self) -> bool {
        matches!(self, JointType::Revolute | JointType::Continuous)
    }

    /// The units of the joint's value, rates and effort: a prismatic joint's
    /// in m and N, every other type's in rad and N·m.
    pub fn units(self) -> &'static JointUnits {
        JointUnits::of(self == JointType::Prismatic)
    }
}

/// `<limit>` as written (absent attributes as urdfdom reads them: lower and
/// upper 0, effort and velocity 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// rad or m
    pub lower: f64,
    /// rad or m
    pub upper: f64,
    /// N·m or N
    pub effort: f64,
    /// rad/s or m/s
    pub velocity: f64,
}

/// How one moving joint's value follows from the independent coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coordinate {
    /// Not a moving joint (fixed, floating, planar).
    None,
    /// The independent coordinate with this index in `q`.
    Independent(usize),
    /// `value = multiplier * q[leader] + offset`, with mimic chains already
    /// resolved to their independent leader.
    Mimic {
        /// Index in `q` of the independent leader coordinate.
        leader: usize,
        /// Factor on the leader's value.
        multiplier: f64,
        /// Added to the product (rad or m, the follower's unit).
        offset: f64,
    },
}

/// One `<joint>` as the model reads it.
#[derive(Debug, Clone)]
pub struct Joint {
    /// The `name` attribute.
    pub name: String,
    /// The `type` attribute.
    pub joint_type: JointType,
    /// Index in [`Model::links`] of the `<parent>` link.
    pub parent_link: usize,
    /// Index in [`Model::links`] of the `<child>` link.
    pub child_link: usize,
    /// `<origin>`: the joint frame in the parent link frame.
    pub parent_from_joint: Transform,
    /// Unit axis in the joint frame (the written axis, normalised).
    pub axis: Vector3<f64>,
    /// The axis as written, before normalisation.
    pub axis_written: Vector3<f64>,
    /// `<limit>` as written; None when the joint has no `<limit>`.
    pub limits: Option<Limits>,
    /// How the joint's value follows from `q`.
    pub coordinate: Coordinate,
    /// `<mimic>` as written: leader joint name, multiplier, offset. None
    /// also where the model ignores a `<mimic>` that names no usable leader
    /// (a `mimic-unknown-joint` or `mimic-cycle` error).
    pub mimic: Option<(String, f64, f64)>,
    /// Byte span of the `<joint>` element.
    pub span: Range<usize>,
}

impl Joint {
    /// The joint's range: URDF limits for revolute and prismatic joints,
    /// [-pi, pi] for continuous ones (rad or m).
    pub fn range(&self) -> (f64, f64) {
        match (self.joint_type, self.limits) {
            (JointType::Continuous, _) => (-std::f64::consts::PI, std::f64::consts::PI),
            (JointType::Revolute | JointType::Prismatic, Some(l)) => (l.lower, l.upper),
            _ => (0.0, 0.0),
        }
    }

    /// The range random values of the joint are drawn from: [`Self::range`],
    /// except that a revolute range wider than one turn is drawn from one
    /// turn inside it (nearest to [-pi, pi]). Every orientation is still
    /// drawn, each once, and a range written as ±1e16 rad (rotors) does not
    /// produce values whose neighbouring doubles are radians apart.
    pub fn sampling_range(&self) -> (f64, f64) {
        let (lower, upper) = self.range();
        let turn = std::f64::consts::TAU;
        if self.joint_type != JointType::Revolute
            || (upper - lower).is_nan()
            || upper - lower <= turn
        {
            return (lower, upper);
        }
        let lo = lower.max(-std::f64::consts::PI);
        if lo + turn <= upper {
            (lo, lo + turn)
        } else {
            (upper - turn, upper)
        }
    }

    /// The effort limit if it can bound anything: positive and finite (N·m
    /// or N). A zero, negative or absent limit (lint findings) is None.
    pub fn usable_effort(&self) -> Option<f64> {
        self.limits
            .map(|l| l.effort)
            .filter(|e| *e > 0.0 && e.is_finite())
    }

    /// The velocity limit if it can bound anything: positive and finite
    /// (rad/s or m/s).
    pub fn usable_velocity(&self) -> Option<f64> {
        self.limits
            .map(|l| l.velocity)
            .filter(|v| *v > 0.0 && v.is_finite())
    }

    /// Whether the value is bounded by lower/upper (continuous joints are not).
    pub fn is_bounded(&self) -> bool {
        matches!(self.joint_type, JointType::Revolute | JointType::Prismatic)
    }
}

/// Mass properties as written in `<inertial>`, in the link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// kg
    pub mass: f64,
    /// Pose of the inertial frame (centre of mass) in the link frame.
    pub link_from_inertial: Transform,
    /// Rotational inertia about the centre of mass, in the inertial frame, kg·m².
    pub inertia: Matrix3<f64>,
}

/// The shape of a `<geometry>`, in the geometry frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Full edge lengths, m.
    Box(Vector3<f64>),
    /// Along z of the geometry frame, m.
    Cylinder {
        /// m
        radius: f64,
        /// Full length along z, m.
        length: f64,
    },
    /// Along z of the geometry frame: a cylinder with hemispherical caps.
    Capsule {
        /// m
        radius: f64,
        /// Length of the cylindrical part (between the cap centres), m.
        length: f64,
    },
    /// Centred on the geometry frame.
    Sphere {
        /// m
        radius: f64,
    },
    /// A mesh file, in the geometry frame after scaling.
    Mesh {
        /// The `filename` attribute as written (`package://...`, a path, ...).
        filename: String,
        /// Per-axis scale factors (dimensionless).
        scale: Vector3<f64>,
        /// Where `filename` was found on disk, or why it was not.
        resolution: MeshResolution,
    },
}

/// One `<visual>` or `<collision>` of a link.
#[derive(Debug, Clone)]
pub struct Geometry {
    /// `<origin>`: the geometry frame in the link frame.
    pub link_from_geometry: Transform,
    /// What `<geometry>` holds.
    pub shape: Shape,
    /// Byte span of the `<visual>` or `<collision>` element.
    pub span: Range<usize>,
}

/// One `<link>` as the model reads it.
#[derive(Debug, Clone)]
pub struct Link {
    /// The `name` attribute.
    pub name: String,
    /// `<inertial>`; None when the link has none.
    pub inertial: Option<Inertial>,
    /// `<visual>` elements, in document order.
    pub visuals: Vec<Geometry>,
    /// `<collision>` elements, in document order.
    pub collisions: Vec<Geometry>,
    /// Byte span of the `<link>` element.
    pub span: Range<usize>,
}

/// A rigid body of the merged tree: a link moved by a joint plus everything
/// attached to it through fixed joints (body 0 holds the root link).
#[derive(Debug, Clone)]
pub struct Body {
    /// The link whose frame is the body frame.
    pub link: usize,
    /// The moving joint that moves this body (None for body 0).
    pub joint: Option<usize>,
    /// Parent body (None for body 0).
    pub parent: Option<usize>,
    /// kg
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass in body axes, kg·m².
    pub inertia: Matrix3<f64>,
}

/// The robot: links, joints and the merged tree of bodies.
#[derive(Debug, Clone)]
pub struct Model {
    /// The `<robot name>` attribute (empty when absent).
    pub name: String,
    /// The path of the file the model was read from.
    pub path: PathBuf,
    /// Every `<link>`, in document order.
    pub links: Vec<Link>,
    /// Every `<joint>`, in document order.
    pub joints: Vec<Joint>,
    /// Index in `links` of the root link (its frame is the world frame of
    /// [`crate::kinematics::TreeData`]).
    pub root_link: usize,
    /// For each link, the joint whose child it is (None for the root and for
    /// links outside the root's tree).
    pub parent_joint: Vec<Option<usize>>,
    /// For each link, the joints it is the parent of, in declaration order.
    pub child_joints: Vec<Vec<usize>>,
    /// Moving joints in model order: depth first from the root, the child
    /// joints of a link taken in name order (urdfdom's and so Pinocchio's).
    pub moving_joints: Vec<usize>,
    /// Joint index of each independent coordinate; `nq = coordinates.len()`.
    pub coordinates: Vec<usize>,
    /// Bodies in model order; body 0 is the root body.
    pub bodies: Vec<Body>,
    /// For each link: its body and its pose in the body frame (None outside
    /// the root's tree).
    pub link_in_body: Vec<Option<(usize, Transform)>>,
    /// Non-fatal observations made while building (extra roots, joint types
    /// treated as fixed).
    pub notes: Vec<Diagnostic>,
}

impl Model {
    /// Number of independent coordinates.
    pub fn nq(&self) -> usize {
        self.coordinates.len()
    }

    /// Index in `links` of the link named `name`; None when there is none.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index in `joints` of the joint named `name`; None when there is none.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Names of the independent coordinates, in model order.
    pub fn coordinate_names(&self) -> Vec<&str> {
        self.coordinates
            .iter()
            .map(|&j| self.joints[j].name.as_str())
            .collect()
    }

    /// Leaf links of the root's tree (no child joints), in declaration order.
    pub fn leaves(&self) -> Vec<usize> {
        (0..self.links.len())
            .filter(|&l| self.link_in_body[l].is_some() && self.child_joints[l].is_empty())
            .collect()
    }

    /// Links from `link` up to the root, `link` first.
    pub fn path_to_root(&self, link: usize) -> Vec<usize> {
        let mut path = vec![link];
        let mut l = link;
        while let Some(j) = self.parent_joint[l] {
            l = self.joints[j].parent_link;
            path.push(l);
        }
        path
    }

    /// Sum of all `<inertial>` masses, kg (0, not the -0 an empty `sum`
    /// of f64 gives, for a robot without masses).
    pub fn total_mass(&self) -> f64 {
        self.links
            .iter()
            .filter_map(|l| l.inertial.map(|i| i.mass))
            .fold(0.0, |a, m| a + m)
    }

    /// Expands independent coordinates `q` (length `nq`) into one value per
    /// joint (`out`, length `joints.len()`; 0 for non-moving joints).
    pub fn joint_values(&self, q: &[f64], out: &mut [f64]) {
        for (j, joint) in self.joints.iter().enumerate() {
            out[j] = match joint.coordinate {
                Coordinate::None => 0.0,
                Coordinate::Independent(k) => q[k],
                Coordinate::Mimic {
                    leader,
                    multiplier,
                    offset,
                } => multiplier * q[leader] + offset,
            };
        }
    }
}

/// The motion of a moving joint at value `value` (rad or m): the child-link
/// frame in the joint frame.
pub fn joint_motion(joint_type: JointType, axis: &Vector3<f64>, value: f64) -> Transform {
    match joint_type {
        JointType::Prismatic => Transform::from_parts(
            nalgebra::Translation3::from(axis * value),
            nalgebra::Rotation3::identity(),
        ),
        t if t.is_angular() => Transform::from_parts(
            nalgebra::Translation3::identity(),
            nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), value),
        ),
        _ => Transform::identity(),
    }
}

/// URDF `<origin xyz rpy>`: rotation `Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn origin_transform(xyz: [f64; 3], rpy: [f64; 3]) -> Transform {
    Transform::from_parts(
        nalgebra::Translation3::new(xyz[0], xyz[1], xyz[2]),
        nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Why a model could not be made from a file.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read or parsed.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The file parsed but makes no tree (undefined links, duplicate names,
    /// cycles, ...).
    #[error("{}", .diagnostics.iter().map(|d| d.render_short(text)).collect::<Vec<_>>().join("\n"))]
    Build {
        /// The document the diagnostics point into.
        text: crate::source::Source,
        /// Located where a user edits them (the .xacro sources for a xacro input).
        diagnostics: Vec<Diagnostic>,
    },
}
