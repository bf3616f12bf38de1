//! Forward kinematics and Jacobians over a base->tip [`Chain`], and of every
//! link of the tree.
//!
//! A `Chain` is precomputed once from the model (fixed joints folded into
//! the constant transforms between moving joints) and is immutable and
//! `Send + Sync`; `ChainData` holds the per-thread buffers. Hot paths do not
//! allocate. Inverse kinematics lives in [`ik`].

pub mod ik;
pub mod tip;
mod values;

pub use tip::{TipChoice, TipRule, choose_tip};

use nalgebra::{Matrix3, Matrix6xX, Rotation3, Translation3, Vector3};

use crate::model::{Coordinate, JointType, Model, Transform};

/// A joint axis, with the common axis-aligned cases kept apart for speed.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Axis {
    /// +x, +y or +z (index 0, 1, 2); a negative axis negates the value.
    Aligned(usize, f64),
    General(Vector3<f64>),
}

impl Axis {
    fn new(a: &Vector3<f64>) -> Self {
        for k in 0..3 {
            let others = (0..3).filter(|&i| i != k).all(|i| a[i] == 0.0);
            if others && (a[k] == 1.0 || a[k] == -1.0) {
                return Axis::Aligned(k, a[k]);
            }
        }
        Axis::General(*a)
    }

    fn vector(&self) -> Vector3<f64> {
        match *self {
            Axis::Aligned(k, s) => {
                let mut v = Vector3::zeros();
                v[k] = s;
                v
            }
            Axis::General(v) => v,
        }
    }
}

/// How a chain segment's joint value follows from the chain's coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Value {
    Coordinate(usize),
    Mimic {
        leader: usize,
        multiplier: f64,
        offset: f64,
    },
}

#[derive(Debug, Clone)]
struct Segment {
    /// From the previous segment's child frame (or the base frame) to this
    /// joint's frame, fixed joints in between folded in.
    prev_from_joint: Transform,
    prismatic: bool,
    axis: Axis,
    value: Value,
}

/// Why a chain cannot be formed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ChainError {
    /// A link name that is not in the model, with the closest names.
    #[error("no link named '{name}'{hint}")]
    UnknownLink {
        /// The name asked for.
        name: String,
        /// The closest names, as a suffix for the message (may be empty).
        hint: String,
    },
    /// A link (first) outside the tree of the root link (second).
    #[error("link '{0}' is not connected to the root link '{1}'")]
    Detached(String, String),
    /// `base` is not on the path from the root to `tip`.
    #[error("link '{base}' is not an ancestor of link '{tip}': no base->tip chain")]
    NotAncestor {
        /// The base link's name.
        base: String,
        /// The tip link's name.
        tip: String,
    },
}

/// The kinematic chain from a base link to a tip link.
#[derive(Debug, Clone)]
pub struct Chain {
    /// Index in [`Model::links`] of the base link (its frame is the base frame).
    pub base_link: usize,
    /// Index in [`Model::links`] of the tip link (its frame is the tip frame).
    pub tip_link: usize,
    /// For each chain coordinate (entry of a chain `q`), the model's
    /// independent coordinate index, in model order. These are the
    /// independent joints that move the tip (mimic leaders included).
    pub coordinates: Vec<usize>,
    /// Joint index of each chain coordinate.
    pub coordinate_joints: Vec<usize>,
    /// Range of each chain coordinate (rad or m): URDF limits, [-pi, pi]
    /// for continuous joints. Random values are drawn from
    /// [`Chain::sampling_range`].
    pub lower: Vec<f64>,
    /// Upper end of each chain coordinate's range (rad or m); see `lower`.
    pub upper: Vec<f64>,
    /// Where random values of each coordinate are drawn from
    /// ([`crate::model::Joint::sampling_range`]).
    sampling: Vec<(f64, f64)>,
    /// False for continuous joints (their value wraps).
    pub bounded: Vec<bool>,
    /// Every URDF joint on the path base->tip, fixed ones included.
    pub path_joints: Vec<usize>,
    segments: Vec<Segment>,
    last_from_tip: Transform,
}

/// Scratch buffers for one thread's chain computations.
#[derive(Debug, Clone)]
pub struct ChainData {
    /// Joint frames (after motion) in the base frame, one per segment.
    base_from_joint: Vec<Transform>,
}

impl ChainData {
    /// Buffers sized for `chain`.
    pub fn new(chain: &Chain) -> Self {
        Self {
            base_from_joint: vec![Transform::identity(); chain.segments.len()],
        }
    }
}

impl Chain {
    /// The chain from `base` to `tip` (link indices).
    pub fn new(model: &Model, base: usize, tip: usize) -> Result<Self, ChainError> {
        let name = |l: usize| model.links[l].name.clone();
        let root = name(model.root_link);
        for l in [base, tip] {
            if model.link_in_body[l].is_none() {
                return Err(ChainError::Detached(name(l), root));
            }
        }
        let up = model.path_to_root(tip);
        let Some(pos) = up.iter().position(|&l| l == base) else {
            return Err(ChainError::NotAncestor {
                base: name(base),
                tip: name(tip),
            });
        };
        // Joints from base to tip.
        let path_joints: Vec<usize> = up[..pos]
            .iter()
            .rev()
            .filter_map(|&l| model.parent_joint[l])
            .collect();
        let mut coordinates: Vec<usize> = Vec::new();
        for &j in &path_joints {
            match model.joints[j].coordinate {
                Coordinate::Independent(k) | Coordinate::Mimic { leader: k, .. } => {
                    coordinates.push(k)
                }
                Coordinate::None => {}
            }
        }
        coordinates.sort_unstable();
        coordinates.dedup();
        let local = |k: usize| coordinates.binary_search(&k).unwrap_or(0);

        let mut segments = Vec::new();
        let mut pending = Transform::identity();
        for &j in &path_joints {
            let joint = &model.joints[j];
            let value = match joint.coordinate {
                Coordinate::None => {
                    pending *= joint.parent_from_joint;
                    continue;
                }
                Coordinate::Independent(k) => Value::Coordinate(local(k)),
                Coordinate::Mimic {
                    leader,
                    multiplier,
                    offset,
                } => Value::Mimic {
                    leader: local(leader),
                    multiplier,
                    offset,
                },
            };
            segments.push(Segment {
                prev_from_joint: pending * joint.parent_from_joint,
                prismatic: joint.joint_type == JointType::Prismatic,
                axis: Axis::new(&joint.axis),
                value,
            });
            pending = Transform::identity();
        }
        let coordinate_joints: Vec<usize> =
            coordinates.iter().map(|&k| model.coordinates[k]).collect();
        let (lower, upper): (Vec<f64>, Vec<f64>) = coordinate_joints
            .iter()
            .map(|&j| model.joints[j].range())
            .unzip();
        let sampling = coordinate_joints
            .iter()
            .map(|&j| model.joints[j].sampling_range())
            .collect();
        let bounded = coordinate_joints
            .iter()
            .map(|&j| model.joints[j].is_bounded())
            .collect();
        Ok(Self {
            base_link: base,
            tip_link: tip,
            coordinates,
            coordinate_joints,
            lower,
            upper,
            sampling,
            bounded,
            path_joints,
            segments,
            last_from_tip: pending,
        })
    }

    /// The chain from `base` (default: the root link) to `tip` (default:
    /// [`default_tip`], the tool frame).
    pub fn select(
        model: &Model,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<Self, ChainError> {
        let find = |name: &str| {
            model
                .link_index(name)
                .ok_or_else(|| ChainError::UnknownLink {
                    name: name.to_string(),
                    hint: crate::names::hint(
                        name,
                        "links",
                        model.links.iter().map(|l| l.name.as_str()),
                    ),
                })
        };
        let base = match base {
            Some(b) => find(b)?,
            None => model.root_link,
        };
        let tip = match tip {
            Some(t) => find(t)?,
            None => default_tip(model, base),
        };
        Self::new(model, base, tip)
    }

    /// The same chain ending at a tool frame fixed to the tip link,
    /// `tip_from_tool` (a TCP offset): forward kinematics, Jacobians and IK
    /// of the result are those of the tool frame. `tip_link` stays the link
    /// the tool is mounted on.
    pub fn with_tool(&self, tip_from_tool: &Transform) -> Chain {
        let mut chain = self.clone();
        chain.last_from_tip *= tip_from_tool;
        chain
    }

    /// Number of chain coordinates (the length of a chain `q`).
    pub fn dof(&self) -> usize {
        self.coordinates.len()
    }

    /// Names of the chain coordinates' joints.
    pub fn coordinate_names<'m>(&self, model: &'m Model) -> Vec<&'m str> {
        self.coordinate_joints
            .iter()
            .map(|&j| model.joints[j].name.as_str())
            .collect()
    }

    #[inline]
    fn segment_value(&self, s: &Segment, q: &[f64]) -> f64 {
        match s.value {
            Value::Coordinate(i) => q[i],
            Value::Mimic {
                leader,
                multiplier,
                offset,
            } => multiplier * q[leader] + offset,
        }
    }

    /// Pose of the tip link in the base frame, `base_from_tip`.
    /// `q`: length `dof()`, rad or m.
    pub fn forward(&self, q: &[f64]) -> Transform {
        let mut base_from_current = Transform::identity();
        for s in &self.segments {
            let v = self.segment_value(s, q);
            base_from_current = compose_motion(&(base_from_current * s.prev_from_joint), s, v);
        }
        base_from_current * self.last_from_tip
    }

    /// Position of the tip origin in the base frame, m: the translation of
    /// [`Chain::forward`], computed by carrying one point from the tip back to
    /// the base (a rotation of a vector per segment instead of a product of
    /// rotations), which is what Monte Carlo workspace sampling needs.
    /// `q`: length `dof()`, rad or m.
    pub fn tip_position(&self, q: &[f64]) -> Vector3<f64> {
        let mut p = self.last_from_tip.translation.vector;
        for s in self.segments.iter().rev() {
            let v = self.segment_value(s, q);
            if s.prismatic {
                p += s.axis.vector() * v;
            } else {
                match s.axis {
                    Axis::Aligned(k, sign) => {
                        let (sn, c) = libm::sincos(sign * v);
                        // One arm per axis: constant component indices keep
                        // the point in registers.
                        let (x, y, z) = (p.x, p.y, p.z);
                        p = match k {
                            0 => Vector3::new(x, c * y - sn * z, sn * y + c * z),
                            1 => Vector3::new(sn * z + c * x, y, c * z - sn * x),
                            _ => Vector3::new(c * x - sn * y, sn * x + c * y, z),
                        };
                    }
                    Axis::General(axis) => p = rodrigues(&axis, v) * p,
                }
            }
            p = s.prev_from_joint.rotation * p + s.prev_from_joint.translation.vector;
        }
        p
    }

    /// An upper bound on the distance from the base origin to the tip
    /// origin over every configuration in the sampling ranges, m: the sum of
    /// the fixed offsets along the chain plus the largest travel of each
    /// prismatic segment (triangle inequality).
    pub fn reach_bound(&self) -> f64 {
        let offsets: f64 = self
            .segments
            .iter()
            .map(|s| s.prev_from_joint.translation.vector.norm())
            .sum::<f64>()
            + self.last_from_tip.translation.vector.norm();
        let travel: f64 = self
            .segments
            .iter()
            .filter(|s| s.prismatic)
            .map(|s| {
                let (lead, multiplier, offset) = match s.value {
                    Value::Coordinate(i) => (i, 1.0, 0.0),
                    Value::Mimic {
                        leader,
                        multiplier,
                        offset,
                    } => (leader, multiplier, offset),
                };
                multiplier.abs() * self.lower[lead].abs().max(self.upper[lead].abs()) + offset.abs()
            })
            .sum();
        offsets + travel
    }

    /// The first moving joint's axis in the base frame: a point on it (m)
    /// and its unit direction. It does not move with `q`. None for a chain
    /// without moving joints.
    pub fn first_axis(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let s = self.segments.first()?;
        Some((
            s.prev_from_joint.translation.vector,
            s.prev_from_joint.rotation * s.axis.vector(),
        ))
    }

    /// Tip pose and the 6 x dof geometric Jacobian in the base frame, rows
    /// `[v; w]` (linear velocity of the tip origin, angular velocity), both
    /// in base axes; mimic joints folded into their leader's column.
    pub fn jacobian(
        &self,
        data: &mut ChainData,
        q: &[f64],
        jacobian: &mut Matrix6xX<f64>,
    ) -> Transform {
        let mut base_from_current = Transform::identity();
        for (s, frame) in self.segments.iter().zip(data.base_from_joint.iter_mut()) {
            let v = self.segment_value(s, q);
            base_from_current = compose_motion(&(base_from_current * s.prev_from_joint), s, v);
            *frame = base_from_current;
        }
        let base_from_tip = base_from_current * self.last_from_tip;
        let p_tip = base_from_tip.translation.vector;
        jacobian.fill(0.0);
        for (s, frame) in self.segments.iter().zip(data.base_from_joint.iter()) {
            let axis = frame.rotation * s.axis.vector();
            let (column, scale) = match s.value {
                Value::Coordinate(i) => (i, 1.0),
                Value::Mimic {
                    leader, multiplier, ..
                } => (leader, multiplier),
            };
            let (lin, ang) = if s.prismatic {
                (axis, Vector3::zeros())
            } else {
                (axis.cross(&(p_tip - frame.translation.vector)), axis)
            };
            let mut col = jacobian.column_mut(column);
            for r in 0..3 {
                col[r] += scale * lin[r];
                col[r + 3] += scale * ang[r];
            }
        }
        base_from_tip
    }

    /// Where random values of chain coordinate `k` are drawn from (rad or
    /// m): its range, or one turn of a revolute range wider than that.
    pub fn sampling_range(&self, k: usize) -> (f64, f64) {
        self.sampling[k]
    }

    /// A configuration drawn uniformly from the sampling ranges.
    pub fn random_q(&self, rng: &mut crate::rng::Rng) -> Vec<f64> {
        self.sampling
            .iter()
            .map(|&(lo, hi)| rng.uniform(lo, hi))
            .collect()
    }

    /// The midpoint of each coordinate's range.
    pub fn midpoint(&self) -> Vec<f64> {
        self.lower
            .iter()
            .zip(&self.upper)
            .map(|(l, u)| 0.5 * (l + u))
            .collect()
    }
}

/// The default tip below `base`: the arm's tool frame, never a link a
/// gripper moves ([`choose_tip`] says which rule chose it).
pub fn default_tip(model: &Model, base: usize) -> usize {
    choose_tip(model, base).link
}

/// `base_from_joint * motion(value)` with the motion applied in place.
#[inline]
fn compose_motion(base_from_joint: &Transform, s: &Segment, value: f64) -> Transform {
    let r = base_from_joint.rotation.matrix();
    if s.prismatic {
        let t = base_from_joint.translation.vector + r * (s.axis.vector() * value);
        return Transform::from_parts(Translation3::from(t), base_from_joint.rotation);
    }
    let rot = match s.axis {
        Axis::Aligned(k, sign) => {
            let (sn, c) = libm::sincos(sign * value);
            let (a, b) = ((k + 1) % 3, (k + 2) % 3);
            let ca = r.column(a);
            let cb = r.column(b);
            let mut m = *r;
            m.set_column(a, &(ca * c + cb * sn));
            m.set_column(b, &(cb * c - ca * sn));
            m
        }
        Axis::General(axis) => r * rodrigues(&axis, value),
    };
    Transform::from_parts(
        base_from_joint.translation,
        Rotation3::from_matrix_unchecked(rot),
    )
}

/// Rotation by `angle` about the unit `axis`.
fn rodrigues(axis: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let (s, c) = libm::sincos(angle);
    let k = axis.cross_matrix();
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

/// Poses of every body and link of the tree, world = root link frame.
#[derive(Debug, Clone)]
pub struct TreeData {
    /// Pose of each body frame in the world (root link) frame, one per
    /// [`Model::bodies`] entry.
    pub world_from_body: Vec<Transform>,
    joint_values: Vec<f64>,
}

impl TreeData {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        Self {
            world_from_body: vec![Transform::identity(); model.bodies.len()],
            joint_values: vec![0.0; model.joints.len()],
        }
    }

    /// The joint values of the last [`forward_kinematics`] call, one per
    /// URDF joint (rad or m; 0 for fixed joints).
    pub fn joint_values(&self) -> &[f64] {
        &self.joint_values
    }
}

/// Places every body for the model coordinates `q` (length `model.nq()`).
pub fn forward_kinematics(model: &Model, data: &mut TreeData, q: &[f64]) {
    model.joint_values(q, &mut data.joint_values);
    for (b, body) in model.bodies.iter().enumerate().skip(1) {
        let (Some(parent), Some(j)) = (body.parent, body.joint) else {
            continue;
        };
        let joint = &model.joints[j];
        let parent_link = joint.parent_link;
        let body_from_parent_link =
            model.link_in_body[parent_link].map_or(Transform::identity(), |(_, t)| t);
        let world_from_joint =
            data.world_from_body[parent] * body_from_parent_link * joint.parent_from_joint;
        data.world_from_body[b] = world_from_joint
            * crate::model::joint_motion(joint.joint_type, &joint.axis, data.joint_values[j]);
    }
}

/// Pose of `link` in the world (root link) frame after [`forward_kinematics`].
pub fn world_from_link(model: &Model, data: &TreeData, link: usize) -> Option<Transform> {
    model.link_in_body[link].map(|(b, body_from_link)| data.world_from_body[b] * body_from_link)
}

/// The rotation vector (axis times angle, rad) of a rotation matrix: the
/// SO(3) logarithm, accurate for tiny angles (where `acos` of the trace
/// loses half the digits) and near pi.
pub fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let s = v.norm();
    let c = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let theta = s.atan2(c);
    if c > -0.9 {
        // sin(theta) = s is well conditioned here.
        return if s < 1e-12 { v } else { v * (theta / s) };
    }
    // Near pi the axis comes from the symmetric part: (R + R^T)/2 - c I = (1 - c) a a^T.
    let b = (r + r.transpose()) * 0.5 - Matrix3::identity() * c;
    let k = (0..3)
        .max_by(|&i, &j| b[(i, i)].total_cmp(&b[(j, j)]))
        .unwrap_or(0);
    let mut axis = b.column(k) / (b[(k, k)] * (1.0 - c)).max(f64::MIN_POSITIVE).sqrt();
    if axis.dot(&v) < 0.0 {
        axis = -axis;
    }
    axis.normalize() * theta
}

/// The angle of a rotation, rad, in [0, pi].
pub fn rotation_angle(r: &Matrix3<f64>) -> f64 {
    let s = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    )
    .norm()
        * 0.5;
    s.atan2((r.trace() - 1.0) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log3_is_accurate_for_tiny_and_near_pi_angles() {
        let axis = nalgebra::Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8));
        for angle in [
            0.0,
            1e-12,
            1e-9,
            1e-6,
            0.3,
            2.0,
            3.0,
            3.1,
            std::f64::consts::PI - 1e-9,
        ] {
            let r = Rotation3::from_axis_angle(&axis, angle);
            let w = log3(r.matrix());
            let expected = axis.into_inner() * angle;
            assert!(
                (w - expected).norm() <= 1e-15_f64.max(angle * 1e-9),
                "angle {angle}: {w:?}"
            );
            assert!((rotation_angle(r.matrix()) - angle).abs() <= 1e-15_f64.max(angle * 1e-12));
        }
    }
}
