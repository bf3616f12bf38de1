//! What changed, element by element: the robot, its joints and links (with
//! their visuals and collisions), each change with its place in both files.
//!
//! Values are compared as the ecosystem reads them, never as text: numbers
//! after parsing (`0.10` and `1e-1` are one number), origins as rigid
//! transforms (an `rpy` of `0 0 6.283185307179586` is the identity), axes
//! after normalisation, inertia tensors in the link frame (a rotated
//! inertial frame with a rotated tensor is the same body), absent
//! `<dynamics>` or `<inertial>` as urdfdom's defaults (zeros). Parent,
//! child and mimic leaders are compared through the name matching, so a
//! renamed link is not also a changed joint. Materials are compared only
//! when asked, by their resolved colour and texture.

use std::ops::Range;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::matching::Matching;
use super::meshes::{Comparison, Meshes};
use super::side::Side;
use crate::model::{JointType, Transform, origin_transform};
use crate::units::{angle, length, shortest};
use crate::xml::Element;

/// Rotations closer than this (rad) are the same; it only absorbs the
/// rounding of rpy -> matrix (a turn of 2 pi is 2.4e-16 from the identity).
const SAME_ANGLE_RAD: f64 = 1e-12;
/// Relative tolerance on link-frame inertia tensors, which are computed
/// (`R I R^T`) and so carry rounding.
const SAME_TENSOR: f64 = 1e-12;

/// A value as one file has it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Not in the file (an element or attribute that is not there).
    Absent,
    /// Text compared as written (a name, a filename, a type).
    Text(String),
    /// One or more numbers in `unit` ("" for pure numbers).
    Numbers(Vec<f64>, &'static str),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Absent => f.write_str("(none)"),
            Value::Text(s) => f.write_str(s),
            Value::Numbers(v, unit) => {
                let text: Vec<String> = v.iter().map(|&x| shortest(x)).collect();
                f.write_str(&text.join(" "))?;
                if !unit.is_empty() {
                    write!(f, " {unit}")?;
                }
                Ok(())
            }
        }
    }
}

/// One field that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// What changed, e.g. `origin xyz`, `limit upper`, `collision[0] mesh content`.
    pub field: String,
    /// The value in the old file.
    pub old: Value,
    /// The value in the new file.
    pub new: Value,
    /// What the change amounts to, e.g. "moved 1 mm".
    pub detail: Option<String>,
    /// Byte spans of the value in each file (None where the element is absent).
    pub old_span: Option<Range<usize>>,
    /// Byte span of the value in the new file (None where it is absent).
    pub new_span: Option<Range<usize>>,
}

/// Which kind of element an [`ElementDiff`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ElementKind {
    /// The `<robot>` element.
    Robot,
    /// A `<joint>`.
    Joint,
    /// A `<link>`.
    Link,
}

impl ElementKind {
    /// The element's tag name (`"robot"`, `"joint"`, `"link"`).
    pub fn as_str(self) -> &'static str {
        match self {
            ElementKind::Robot => "robot",
            ElementKind::Joint => "joint",
            ElementKind::Link => "link",
        }
    }
}

/// How an element differs between the files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Only in the new file.
    Added,
    /// Only in the old file.
    Removed,
    /// Matched under another name (its `changes` may still be non-empty).
    Renamed,
    /// Matched by name, with changes.
    Changed,
}

/// One `<robot>`, `<joint>` or `<link>` that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementDiff {
    /// Robot, joint or link.
    pub kind: ElementKind,
    /// Added, removed, renamed or changed.
    pub status: Status,
    /// The name in the old file; None when added.
    pub old_name: Option<String>,
    /// The name in the new file; None when removed.
    pub new_name: Option<String>,
    /// The element's name in each file (for the start-tag location).
    pub old_span: Option<Range<usize>>,
    /// Byte span of the element's name in the new file (None when removed).
    pub new_span: Option<Range<usize>>,
    /// The fields that differ (empty for an added or removed element).
    pub changes: Vec<Change>,
}

impl ElementDiff {
    /// The name to call it by: the new one, else the old.
    pub fn name(&self) -> &str {
        self.new_name
            .as_deref()
            .or(self.old_name.as_deref())
            .unwrap_or("")
    }
}

/// Everything the comparisons read.
pub(super) struct Ctx<'a> {
    pub old: &'a Side,
    pub new: &'a Side,
    pub matching: &'a Matching,
    pub meshes: &'a Meshes,
    pub materials: bool,
    /// While looking for renames: a link or joint unmatched on both sides
    /// may still be the same one.
    pub tentative: bool,
    /// Meshes whose content could not be compared.
    pub notes: std::cell::RefCell<Vec<String>>,
}

/// The span of `attr` on the element reached by `path` below `e`, or of the
/// deepest element on the way that exists.
fn span_of(e: Element<'_>, path: &[&str], attr: Option<&str>) -> Range<usize> {
    let mut cur = e;
    for name in path {
        match cur.child(name) {
            Some(c) => cur = c,
            None => return cur.name_range(),
        }
    }
    attr.and_then(|a| cur.attr(a))
        .map_or_else(|| cur.name_range(), |a| a.value_range.clone())
}

/// Collects the changes of one element pair.
struct Fields<'e> {
    old: Element<'e>,
    new: Element<'e>,
    /// Prefix of field names (`collision[0] `).
    prefix: String,
    out: Vec<Change>,
}

impl<'e> Fields<'e> {
    fn new(old: Element<'e>, new: Element<'e>, prefix: String) -> Self {
        Self {
            old,
            new,
            prefix,
            out: Vec::new(),
        }
    }

    fn push(
        &mut self,
        field: &str,
        old: Value,
        new: Value,
        detail: Option<String>,
        path: &[&str],
        attr: Option<&str>,
    ) {
        self.out.push(Change {
            field: format!("{}{field}", self.prefix),
            old,
            new,
            detail,
            old_span: Some(span_of(self.old, path, attr)),
            new_span: Some(span_of(self.new, path, attr)),
        });
    }

    /// A scalar that urdfdom defaults when absent: compared as numbers.
    fn scalar(
        &mut self,
        field: &str,
        old: f64,
        new: f64,
        unit: &'static str,
        path: &[&str],
        attr: &str,
    ) {
        if !same_number(old, new) {
            self.push(
                field,
                Value::Numbers(vec![old], unit),
                Value::Numbers(vec![new], unit),
                Some(delta(new - old, unit)),
                path,
                Some(attr),
            );
        }
    }

    /// An optional scalar (absent is not zero).
    fn optional(
        &mut self,
        field: &str,
        old: Option<f64>,
        new: Option<f64>,
        unit: &'static str,
        path: &[&str],
        attr: &str,
    ) {
        match (old, new) {
            (Some(a), Some(b)) => self.scalar(field, a, b, unit, path, attr),
            (None, None) => {}
            (a, b) => {
                let v = |x: Option<f64>| x.map_or(Value::Absent, |x| Value::Numbers(vec![x], unit));
                self.push(field, v(a), v(b), None, path, Some(attr));
            }
        }
    }

    fn text(&mut self, field: &str, old: &str, new: &str, path: &[&str], attr: &str) {
        if old != new {
            self.push(
                field,
                Value::Text(old.to_string()),
                Value::Text(new.to_string()),
                None,
                path,
                Some(attr),
            );
        }
    }

    /// An `<origin>` below `path`, compared as a rigid transform.
    fn origin(&mut self, field: &str, old: &urdf_rs::Pose, new: &urdf_rs::Pose, path: &[&str]) {
        let a = origin_transform(*old.xyz, *old.rpy);
        let b = origin_transform(*new.xyz, *new.rpy);
        let mut origin_path = path.to_vec();
        origin_path.push("origin");
        if old.xyz.0 != new.xyz.0 {
            let moved = (b.translation.vector - a.translation.vector).norm();
            self.push(
                &format!("{field} xyz"),
                Value::Numbers(old.xyz.to_vec(), "m"),
                Value::Numbers(new.xyz.to_vec(), "m"),
                Some(format!("moved {}", length(moved))),
                &origin_path,
                Some("xyz"),
            );
        }
        let turned = rotation_between(&a, &b);
        if turned > SAME_ANGLE_RAD {
            self.push(
                &format!("{field} rpy"),
                Value::Numbers(old.rpy.to_vec(), "rad"),
                Value::Numbers(new.rpy.to_vec(), "rad"),
                Some(format!("turned {}", angle(turned))),
                &origin_path,
                Some("rpy"),
            );
        }
    }
}

fn same_number(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

/// The angle of the rotation from frame `a` to frame `b`, rad.
pub fn rotation_between(a: &Transform, b: &Transform) -> f64 {
    crate::kinematics::rotation_angle((a.rotation.inverse() * b.rotation).matrix())
}

/// "+0.001 m"-style signed difference, rounded to 12 significant digits
/// so that `3.5 - 3.228604` reads 0.271396 and not 0.2713960000000002.
fn delta(d: f64, unit: &str) -> String {
    let sign = if d > 0.0 { "+" } else { "" };
    let rounded: f64 = format!("{d:.11e}").parse().unwrap_or(d);
    if unit.is_empty() {
        format!("{sign}{}", shortest(rounded))
    } else {
        format!("{sign}{} {unit}", shortest(rounded))
    }
}

/// The changes of joint `o` (old) against joint `n` (new).
pub(super) fn joint(ctx: &Ctx<'_>, o: usize, n: usize) -> Vec<Change> {
    let (od, nd) = (&ctx.old.doc, &ctx.new.doc);
    let (a, b) = (&od.robot.joints[o], &nd.robot.joints[n]);
    let (am, bm) = (&ctx.old.model.joints[o], &ctx.new.model.joints[n]);
    let mut f = Fields::new(od.joint(o), nd.joint(n), String::new());
    f.text(
        "type",
        am.joint_type.as_str(),
        bm.joint_type.as_str(),
        &[],
        "type",
    );
    for (which, old_link, new_link) in [
        ("parent", am.parent_link, bm.parent_link),
        ("child", am.child_link, bm.child_link),
    ] {
        if !ctx.matching.links.same(old_link, new_link, ctx.tentative) {
            f.text(
                which,
                &ctx.old.model.links[old_link].name,
                &ctx.new.model.links[new_link].name,
                &[which],
                "link",
            );
        }
    }
    f.origin("origin", &a.origin, &b.origin, &[]);
    let both_fixed = am.joint_type == JointType::Fixed && bm.joint_type == JointType::Fixed;
    if both_fixed {
        // Axis, limits, dynamics and the rest mean nothing on a fixed joint.
        return f.out;
    }
    let units = bm.joint_type.units();
    if (am.axis - bm.axis).norm() > 1e-12 {
        let turned = am.axis.angle(&bm.axis);
        f.push(
            "axis",
            Value::Numbers(a.axis.xyz.to_vec(), ""),
            Value::Numbers(b.axis.xyz.to_vec(), ""),
            Some(format!("turned {}", angle(turned))),
            &["axis"],
            Some("xyz"),
        );
    }
    let (al, bl) = (f.old.child("limit"), f.new.child("limit"));
    match (al.is_some(), bl.is_some()) {
        (false, false) => {}
        (true, true) => {
            let (x, y) = (&a.limit, &b.limit);
            f.scalar(
                "limit lower",
                x.lower,
                y.lower,
                units.position,
                &["limit"],
                "lower",
            );
            f.scalar(
                "limit upper",
                x.upper,
                y.upper,
                units.position,
                &["limit"],
                "upper",
            );
            f.scalar(
                "limit effort",
                x.effort,
                y.effort,
                units.effort,
                &["limit"],
                "effort",
            );
            f.scalar(
                "limit velocity",
                x.velocity,
                y.velocity,
                units.velocity,
                &["limit"],
                "velocity",
            );
            for (name, xa, ya, unit) in [
                (
                    "acceleration",
                    x.acceleration,
                    y.acceleration,
                    units.acceleration,
                ),
                (
                    "deceleration",
                    x.deceleration,
                    y.deceleration,
                    units.acceleration,
                ),
                ("jerk", x.jerk, y.jerk, units.jerk),
            ] {
                let finite = |v: f64| v.is_finite().then_some(v);
                f.optional(
                    &format!("limit {name}"),
                    finite(xa),
                    finite(ya),
                    unit,
                    &["limit"],
                    name,
                );
            }
        }
        (had, _) => {
            let describe = |l: &urdf_rs::JointLimit| {
                Value::Text(format!(
                    "lower {} upper {} {}, effort {} {}, velocity {} {}",
                    shortest(l.lower),
                    shortest(l.upper),
                    units.position,
                    shortest(l.effort),
                    units.effort,
                    shortest(l.velocity),
                    units.velocity
                ))
            };
            let (old, new) = if had {
                (describe(&a.limit), Value::Absent)
            } else {
                (Value::Absent, describe(&b.limit))
            };
            f.push("limit", old, new, None, &["limit"], None);
        }
    }
    let dynamics =
        |d: &Option<urdf_rs::Dynamics>| d.as_ref().map_or((0.0, 0.0), |d| (d.damping, d.friction));
    let (ad, bd) = (dynamics(&a.dynamics), dynamics(&b.dynamics));
    f.scalar(
        "dynamics damping",
        ad.0,
        bd.0,
        units.damping,
        &["dynamics"],
        "damping",
    );
    f.scalar(
        "dynamics friction",
        ad.1,
        bd.1,
        units.effort,
        &["dynamics"],
        "friction",
    );
    match (&a.mimic, &b.mimic) {
        (None, None) => {}
        (Some(x), Some(y)) => {
            let leader = |side: &Side, name: &str| side.model.joint_index(name);
            let same_leader = match (leader(ctx.old, &x.joint), leader(ctx.new, &y.joint)) {
                (Some(p), Some(q)) => ctx.matching.joints.same(p, q, ctx.tentative),
                _ => x.joint == y.joint,
            };
            if !same_leader {
                f.text("mimic joint", &x.joint, &y.joint, &["mimic"], "joint");
            }
            f.scalar(
                "mimic multiplier",
                x.multiplier.unwrap_or(1.0),
                y.multiplier.unwrap_or(1.0),
                "",
                &["mimic"],
                "multiplier",
            );
            f.scalar(
                "mimic offset",
                x.offset.unwrap_or(0.0),
                y.offset.unwrap_or(0.0),
                units.position,
                &["mimic"],
                "offset",
            );
        }
        (x, y) => {
            let describe = |m: &Option<urdf_rs::Mimic>| {
                m.as_ref().map_or(Value::Absent, |m| {
                    Value::Text(format!(
                        "{} x {} + {}",
                        m.joint,
                        shortest(m.multiplier.unwrap_or(1.0)),
                        shortest(m.offset.unwrap_or(0.0))
                    ))
                })
            };
            f.push("mimic", describe(x), describe(y), None, &["mimic"], None);
        }
    }
    match (&a.safety_controller, &b.safety_controller) {
        (None, None) => {}
        (Some(x), Some(y)) => {
            let p = &["safety_controller"];
            f.scalar(
                "safety_controller soft_lower_limit",
                x.soft_lower_limit,
                y.soft_lower_limit,
                units.position,
                p,
                "soft_lower_limit",
            );
            f.scalar(
                "safety_controller soft_upper_limit",
                x.soft_upper_limit,
                y.soft_upper_limit,
                units.position,
                p,
                "soft_upper_limit",
            );
            f.scalar(
                "safety_controller k_position",
                x.k_position,
                y.k_position,
                units.k_position,
                p,
                "k_position",
            );
            f.scalar(
                "safety_controller k_velocity",
                x.k_velocity,
                y.k_velocity,
                units.damping,
                p,
                "k_velocity",
            );
        }
        (x, y) => {
            let describe = |s: &Option<urdf_rs::SafetyController>| {
                s.as_ref().map_or(Value::Absent, |s| {
                    Value::Text(format!(
                        "soft limits {} .. {} {}, k_position {}, k_velocity {}",
                        shortest(s.soft_lower_limit),
                        shortest(s.soft_upper_limit),
                        units.position,
                        shortest(s.k_position),
                        shortest(s.k_velocity)
                    ))
                })
            };
            f.push(
                "safety_controller",
                describe(x),
                describe(y),
                None,
                &["safety_controller"],
                None,
            );
        }
    }
    let calibration = |c: &Option<urdf_rs::Calibration>| {
        c.as_ref().map_or((None, None), |c| (c.rising, c.falling))
    };
    let (ac, bc) = (calibration(&a.calibration), calibration(&b.calibration));
    f.optional(
        "calibration rising",
        ac.0,
        bc.0,
        units.position,
        &["calibration"],
        "rising",
    );
    f.optional(
        "calibration falling",
        ac.1,
        bc.1,
        units.position,
        &["calibration"],
        "falling",
    );
    f.out
}

/// Mass properties in the link frame: mass, centre of mass, tensor about it.
struct MassProperties {
    mass: f64,
    com: [f64; 3],
    tensor: Matrix3<f64>,
}

fn mass_properties(l: &urdf_rs::Link, present: bool) -> MassProperties {
    if !present {
        return MassProperties {
            mass: 0.0,
            com: [0.0; 3],
            tensor: Matrix3::zeros(),
        };
    }
    let i = &l.inertial.inertia;
    let inertial = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let r = origin_transform(*l.inertial.origin.xyz, *l.inertial.origin.rpy).rotation;
    let rm = r.matrix();
    MassProperties {
        mass: l.inertial.mass.value,
        com: l.inertial.origin.xyz.0,
        tensor: rm * inertial * rm.transpose(),
    }
}

/// Principal moments (ascending, kg·m²) and the matching unit axes.
fn principal(tensor: &Matrix3<f64>) -> ([f64; 3], [Vector3<f64>; 3]) {
    let eigen = SymmetricEigen::new(*tensor);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    let moments = order.map(|i| eigen.eigenvalues[i]);
    let axes = order.map(|i| eigen.eigenvectors.column(i).into_owned());
    (moments, axes)
}

fn inertia_change(old: &Matrix3<f64>, new: &Matrix3<f64>) -> Option<(Value, Value, String)> {
    let scale = old.abs().max().max(new.abs().max());
    if (old - new).abs().max() <= SAME_TENSOR * scale {
        return None;
    }
    let (om, oa) = principal(old);
    let (nm, na) = (principal(new).0, principal(new).1);
    let mut detail = format!(
        "principal moments {:+.3e}, {:+.3e}, {:+.3e} kg·m²",
        nm[0] - om[0],
        nm[1] - om[1],
        nm[2] - om[2]
    );
    // An axis is defined only where its moment stands apart from the others.
    let distinct = |m: &[f64; 3], k: usize| {
        let tol = 1e-9 * m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        (0..3).all(|j| j == k || (m[j] - m[k]).abs() > tol)
    };
    let turned: Vec<f64> = (0..3)
        .filter(|&k| distinct(&om, k) && distinct(&nm, k))
        .map(|k| oa[k].dot(&na[k]).abs().clamp(0.0, 1.0).acos())
        .collect();
    if let Some(max) = turned.iter().copied().reduce(f64::max) {
        detail.push_str(&format!("; principal axes turned up to {}", angle(max)));
    }
    Some((
        Value::Numbers(om.to_vec(), "kg·m²"),
        Value::Numbers(nm.to_vec(), "kg·m²"),
        detail,
    ))
}

/// A visual's resolved colour (rgba) and texture file.
type Material = (Option<[f64; 4]>, Option<String>);

/// A `<visual>` or `<collision>` as compared.
struct Item<'a> {
    origin: &'a urdf_rs::Pose,
    geometry: &'a urdf_rs::Geometry,
    /// Resolved colour and texture, for visuals that have either.
    material: Option<Material>,
    name: Option<&'a str>,
    element: Element<'a>,
}

fn items<'a>(side: &'a Side, link: usize, kind: &'static str) -> Vec<Item<'a>> {
    let l = &side.doc.robot.links[link];
    let elements: Vec<Element<'a>> = side.doc.link(link).children_named(kind).collect();
    let materials = &side.doc.robot.materials;
    let resolve = |m: &Option<urdf_rs::Material>| {
        m.as_ref()
            .map(|m| {
                let named = materials
                    .iter()
                    .find(|d| d.name == m.name && !m.name.is_empty());
                let color = m
                    .color
                    .as_ref()
                    .or(named.and_then(|d| d.color.as_ref()))
                    .map(|c| c.rgba.0);
                let texture = m
                    .texture
                    .as_ref()
                    .or(named.and_then(|d| d.texture.as_ref()))
                    .map(|t| t.filename.clone());
                (color, texture)
            })
            .filter(|(color, texture)| color.is_some() || texture.is_some())
    };
    if kind == "visual" {
        l.visual
            .iter()
            .zip(elements)
            .map(|(v, e)| Item {
                origin: &v.origin,
                geometry: &v.geometry,
                material: resolve(&v.material),
                name: v.name.as_deref(),
                element: e,
            })
            .collect()
    } else {
        l.collision
            .iter()
            .zip(elements)
            .map(|(c, e)| Item {
                origin: &c.origin,
                geometry: &c.geometry,
                material: None,
                name: c.name.as_deref(),
                element: e,
            })
            .collect()
    }
}

fn shape_name(g: &urdf_rs::Geometry) -> &'static str {
    match g {
        urdf_rs::Geometry::Box { .. } => "box",
        urdf_rs::Geometry::Cylinder { .. } => "cylinder",
        urdf_rs::Geometry::Capsule { .. } => "capsule",
        urdf_rs::Geometry::Sphere { .. } => "sphere",
        urdf_rs::Geometry::Mesh { .. } => "mesh",
    }
}

fn describe_item(item: &Item<'_>) -> Value {
    let shape = match item.geometry {
        urdf_rs::Geometry::Box { size } => format!("box {}", Value::Numbers(size.to_vec(), "m")),
        urdf_rs::Geometry::Cylinder { radius, length } => {
            format!(
                "cylinder radius {} m, length {} m",
                shortest(*radius),
                shortest(*length)
            )
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            format!(
                "capsule radius {} m, length {} m",
                shortest(*radius),
                shortest(*length)
            )
        }
        urdf_rs::Geometry::Sphere { radius } => format!("sphere radius {} m", shortest(*radius)),
        urdf_rs::Geometry::Mesh { filename, .. } => format!("mesh {filename}"),
    };
    Value::Text(shape)
}

/// The changes of one geometry item pair (empty when they are the same).
fn item_changes(ctx: &Ctx<'_>, a: &Item<'_>, b: &Item<'_>, prefix: String) -> Vec<Change> {
    let mut f = Fields::new(a.element, b.element, prefix);
    f.origin("origin", a.origin, b.origin, &[]);
    let g = ["geometry"];
    match (a.geometry, b.geometry) {
        (urdf_rs::Geometry::Box { size: x }, urdf_rs::Geometry::Box { size: y }) => {
            if x.0 != y.0 {
                f.push(
                    "box size",
                    Value::Numbers(x.to_vec(), "m"),
                    Value::Numbers(y.to_vec(), "m"),
                    None,
                    &["geometry", "box"],
                    Some("size"),
                );
            }
        }
        (
            urdf_rs::Geometry::Cylinder {
                radius: r1,
                length: l1,
            },
            urdf_rs::Geometry::Cylinder {
                radius: r2,
                length: l2,
            },
        ) => {
            f.scalar(
                "cylinder radius",
                *r1,
                *r2,
                "m",
                &["geometry", "cylinder"],
                "radius",
            );
            f.scalar(
                "cylinder length",
                *l1,
                *l2,
                "m",
                &["geometry", "cylinder"],
                "length",
            );
        }
        (
            urdf_rs::Geometry::Capsule {
                radius: r1,
                length: l1,
            },
            urdf_rs::Geometry::Capsule {
                radius: r2,
                length: l2,
            },
        ) => {
            f.scalar(
                "capsule radius",
                *r1,
                *r2,
                "m",
                &["geometry", "capsule"],
                "radius",
            );
            f.scalar(
                "capsule length",
                *l1,
                *l2,
                "m",
                &["geometry", "capsule"],
                "length",
            );
        }
        (urdf_rs::Geometry::Sphere { radius: r1 }, urdf_rs::Geometry::Sphere { radius: r2 }) => {
            f.scalar(
                "sphere radius",
                *r1,
                *r2,
                "m",
                &["geometry", "sphere"],
                "radius",
            );
        }
        (
            urdf_rs::Geometry::Mesh {
                filename: m1,
                scale: s1,
            },
            urdf_rs::Geometry::Mesh {
                filename: m2,
                scale: s2,
            },
        ) => {
            let mesh = ["geometry", "mesh"];
            let content = ctx.meshes.compare(m1, m2);
            if let Comparison::Unknown(why) = &content
                && !ctx.tentative
            {
                ctx.notes
                    .borrow_mut()
                    .push(format!("mesh content of `{m2}` not compared: {why}"));
            }
            if m1 != m2 {
                let detail = match &content {
                    Comparison::Same => Some("same content".to_string()),
                    _ => None,
                };
                f.push(
                    "mesh filename",
                    Value::Text(m1.clone()),
                    Value::Text(m2.clone()),
                    detail,
                    &mesh,
                    Some("filename"),
                );
            }
            let scale = |s: &Option<urdf_rs::Vec3>| s.map_or([1.0; 3], |s| s.0);
            if scale(s1) != scale(s2) {
                f.push(
                    "mesh scale",
                    Value::Numbers(scale(s1).to_vec(), ""),
                    Value::Numbers(scale(s2).to_vec(), ""),
                    None,
                    &mesh,
                    Some("scale"),
                );
            }
            if let Comparison::Changed { old, new } = content {
                f.push(
                    "mesh content",
                    Value::Text(format!("sha256 {old}")),
                    Value::Text(format!("sha256 {new}")),
                    Some("the mesh file's bytes differ".into()),
                    &mesh,
                    Some("filename"),
                );
            }
        }
        (x, y) => {
            f.push(
                "geometry",
                Value::Text(shape_name(x).into()),
                Value::Text(shape_name(y).into()),
                None,
                &g,
                None,
            );
        }
    }
    if ctx.materials && a.material != b.material {
        let show = |m: &Option<Material>| match m {
            None => Value::Absent,
            Some((color, texture)) => {
                let mut parts = Vec::new();
                if let Some(c) = color {
                    parts.push(format!("rgba {}", Value::Numbers(c.to_vec(), "")));
                }
                if let Some(t) = texture {
                    parts.push(format!("texture {t}"));
                }
                Value::Text(parts.join(", "))
            }
        };
        f.push(
            "material",
            show(&a.material),
            show(&b.material),
            None,
            &["material"],
            None,
        );
    }
    f.out
}

/// Pairs old and new items: identical ones first (order does not matter),
/// then same-named, then the rest in order; leftovers are added or removed.
fn pair_items(
    ctx: &Ctx<'_>,
    a: &[Item<'_>],
    b: &[Item<'_>],
) -> Vec<(Option<usize>, Option<usize>)> {
    let mut used_a = vec![false; a.len()];
    let mut used_b = vec![false; b.len()];
    let mut pairs = Vec::new();
    for (i, x) in a.iter().enumerate() {
        if let Some(j) = (0..b.len())
            .find(|&j| !used_b[j] && item_changes(ctx, x, &b[j], String::new()).is_empty())
        {
            used_a[i] = true;
            used_b[j] = true;
            pairs.push((Some(i), Some(j)));
        }
    }
    for (i, x) in a.iter().enumerate() {
        if used_a[i] || x.name.is_none() {
            continue;
        }
        if let Some(j) = (0..b.len()).find(|&j| !used_b[j] && b[j].name == x.name) {
            used_a[i] = true;
            used_b[j] = true;
            pairs.push((Some(i), Some(j)));
        }
    }
    let rest_b: Vec<usize> = (0..b.len()).filter(|&j| !used_b[j]).collect();
    let rest_a: Vec<usize> = (0..a.len()).filter(|&i| !used_a[i]).collect();
    for k in 0..rest_a.len().max(rest_b.len()) {
        pairs.push((rest_a.get(k).copied(), rest_b.get(k).copied()));
    }
    pairs
}

fn item_label(kind: &str, index: usize, item: &Item<'_>) -> String {
    match item.name {
        Some(name) => format!("{kind} '{name}'"),
        None => format!("{kind}[{index}]"),
    }
}

/// The changes of link `o` (old) against link `n` (new).
pub(super) fn link(ctx: &Ctx<'_>, o: usize, n: usize) -> Vec<Change> {
    let (od, nd) = (&ctx.old.doc, &ctx.new.doc);
    let (a, b) = (&od.robot.links[o], &nd.robot.links[n]);
    let (ae, be) = (od.link(o), nd.link(n));
    let mut f = Fields::new(ae, be, String::new());
    let (am, bm) = (
        mass_properties(a, ae.child("inertial").is_some()),
        mass_properties(b, be.child("inertial").is_some()),
    );
    f.scalar(
        "mass",
        am.mass,
        bm.mass,
        "kg",
        &["inertial", "mass"],
        "value",
    );
    if am.com != bm.com {
        let moved = (Vector3::from(bm.com) - Vector3::from(am.com)).norm();
        f.push(
            "centre of mass",
            Value::Numbers(am.com.to_vec(), "m"),
            Value::Numbers(bm.com.to_vec(), "m"),
            Some(format!("moved {} (link frame)", length(moved))),
            &["inertial", "origin"],
            Some("xyz"),
        );
    }
    if let Some((old, new, detail)) = inertia_change(&am.tensor, &bm.tensor) {
        f.push(
            "inertia",
            old,
            new,
            Some(detail),
            &["inertial", "inertia"],
            None,
        );
    }
    let mut out = f.out;
    for kind in ["visual", "collision"] {
        let (xs, ys) = (items(ctx.old, o, kind), items(ctx.new, n, kind));
        for (i, j) in pair_items(ctx, &xs, &ys) {
            match (i, j) {
                (Some(i), Some(j)) => {
                    let label = item_label(kind, j, &ys[j]);
                    out.extend(item_changes(ctx, &xs[i], &ys[j], format!("{label} ")));
                }
                (Some(i), None) => out.push(Change {
                    field: item_label(kind, i, &xs[i]),
                    old: describe_item(&xs[i]),
                    new: Value::Absent,
                    detail: Some("removed".into()),
                    old_span: Some(xs[i].element.name_range()),
                    new_span: Some(be.name_range()),
                }),
                (None, Some(j)) => out.push(Change {
                    field: item_label(kind, j, &ys[j]),
                    old: Value::Absent,
                    new: describe_item(&ys[j]),
                    detail: Some("added".into()),
                    old_span: Some(ae.name_range()),
                    new_span: Some(ys[j].element.name_range()),
                }),
                (None, None) => {}
            }
        }
    }
    out
}

/// The `<robot>` itself: its name.
pub(super) fn robot(ctx: &Ctx<'_>) -> Vec<Change> {
    let mut f = Fields::new(ctx.old.doc.root(), ctx.new.doc.root(), String::new());
    f.text(
        "name",
        &ctx.old.doc.robot.name,
        &ctx.new.doc.robot.name,
        &[],
        "name",
    );
    f.out
}
