//! One file per rule: its explanation, example and check.

use std::ops::Range;

use nalgebra::{Matrix3, SymmetricEigen};

use crate::diagnostic::{Diagnostic, Rule};
use crate::mesh::MeshCache;
use crate::model::{Document, Model, Shape};
use crate::packages::MeshResolution;
use crate::xml::{Attribute, Element};

pub(crate) mod continuous_joint_with_limits;
pub(crate) mod duplicate_material;
pub(crate) mod duplicate_name;
pub(crate) mod empty_joint_range;
pub(crate) mod floating_or_planar_joint;
pub(crate) mod ik_round_trip;
pub(crate) mod implausible_joint_range;
pub(crate) mod inertia_implausible;
pub(crate) mod inertia_not_positive_definite;
pub(crate) mod inertia_triangle_inequality;
pub(crate) mod invalid_urdf_version;
pub(crate) mod joint_limit_inverted;
pub(crate) mod malformed_package_uri;
pub(crate) mod malformed_value;
pub(crate) mod mesh_not_found;
pub(crate) mod mesh_outside_root;
pub(crate) mod mesh_scale_suspicious;
pub(crate) mod mimic_cycle;
pub(crate) mod mimic_range_inconsistent;
pub(crate) mod mimic_unknown_joint;
pub(crate) mod mimic_zero_multiplier;
pub(crate) mod missing_collision;
pub(crate) mod missing_element;
pub(crate) mod missing_inertial;
pub(crate) mod missing_joint_limit;
pub(crate) mod multiple_parents;
pub(crate) mod multiple_roots;
pub(crate) mod non_finite_value;
pub(crate) mod non_positive_effort;
pub(crate) mod non_positive_mass;
pub(crate) mod non_positive_velocity;
pub(crate) mod non_unit_joint_axis;
pub(crate) mod texture_without_filename;
pub(crate) mod tiny_inertia;
pub(crate) mod undefined_link;
pub(crate) mod unknown_joint_type;
pub(crate) mod unresolved_package;
pub(crate) mod unsupported_mesh_format;
pub(crate) mod unused_suppression;
pub(crate) mod whitespace_in_number;
pub(crate) mod xacro_not_expanded;
pub(crate) mod xml_syntax;
pub(crate) mod zero_configuration_outside_limits;
pub(crate) mod zero_joint_axis;

/// Items every rule file uses.
pub(crate) mod prelude {
    pub(crate) use super::super::{Check, Context, RuleSpec};
    pub(crate) use crate::diagnostic::{Diagnostic, Rule};
    pub(crate) use crate::model::Model;
}

/// The span of `name="..."`'s value, or of the element's name.
pub(crate) fn name_span(e: Element<'_>) -> Range<usize> {
    e.attr("name")
        .map_or_else(|| e.name_range(), |a| a.value_range.clone())
}

/// The `<limit>` attribute `attr` of joint `j`.
pub(crate) fn limit_attr<'d>(doc: &'d Document, j: usize, attr: &str) -> Option<Attribute<'d>> {
    doc.joint(j).child("limit").and_then(|l| l.attr(attr))
}

/// The span of a joint's `<limit>` attribute, else its `<limit>`, else the joint's name.
pub(crate) fn limit_span(doc: &Document, j: usize, attr: &str) -> Range<usize> {
    let e = doc.joint(j);
    match e.child("limit") {
        Some(l) => l
            .attr(attr)
            .map_or_else(|| l.name_range(), |a| a.value_range.clone()),
        None => name_span(e),
    }
}

/// The span of link `l`'s `<inertial>` child `child` (`mass`, `inertia`),
/// else of the link's name.
pub(crate) fn inertial_span(doc: &Document, l: usize, child: &str) -> Range<usize> {
    let e = doc.link(l);
    e.child("inertial")
        .and_then(|i| i.child(child))
        .map_or_else(|| name_span(e), |c| c.name_range())
}

/// Principal moments of a symmetric inertia tensor, ascending, kg·m².
pub(crate) fn principal_moments(inertia: &Matrix3<f64>) -> [f64; 3] {
    let mut m: [f64; 3] = SymmetricEigen::new(*inertia).eigenvalues.into();
    m.sort_by(f64::total_cmp);
    m
}

/// What a geometry rule says about one mesh: rule, message, help.
pub(crate) type MeshFinding = Option<(Rule, String, String)>;

/// Calls `f(link, kind, uri, resolution, meshes)` for every `<mesh>` of the
/// model and reports what it returns at the mesh's `filename`.
pub(crate) fn geometry_diagnostics(
    ctx: &super::Context<'_>,
    model: &Model,
    out: &mut Vec<Diagnostic>,
    f: impl Fn(&str, &str, &str, &MeshResolution, &MeshCache) -> MeshFinding,
) {
    for (l, link) in model.links.iter().enumerate() {
        let e = ctx.doc.link(l);
        for (kind, list) in [("visual", &link.visuals), ("collision", &link.collisions)] {
            for (g, el) in list.iter().zip(e.children_named(kind)) {
                let Shape::Mesh {
                    filename,
                    resolution,
                    ..
                } = &g.shape
                else {
                    continue;
                };
                let Some((rule, message, help)) =
                    f(&link.name, kind, filename, resolution, ctx.meshes)
                else {
                    continue;
                };
                let span = el
                    .child("geometry")
                    .and_then(|g| g.child("mesh"))
                    .and_then(|m| m.attr("filename"))
                    .map_or_else(|| el.name_range(), |a| a.value_range.clone());
                out.push(Diagnostic::new(rule, span, message).with_help(help));
            }
        }
    }
}

/// Adds to `d` the fix that replaces the `<inertia>` of link `l` by the
/// nearest valid tensor, naming the principal moments before and after.
pub(crate) fn with_nearest_valid_inertia(
    d: Diagnostic,
    doc: &Document,
    l: usize,
    inertia: &Matrix3<f64>,
) -> Diagnostic {
    let Some(e) = doc
        .link(l)
        .child("inertial")
        .and_then(|i| i.child("inertia"))
    else {
        return d;
    };
    let before = principal_moments(inertia);
    let fixed = crate::lint::fix::nearest_valid_inertia(inertia);
    let after = principal_moments(&fixed);
    let list = |m: [f64; 3]| m.map(crate::units::brief).join(", ");
    d.with_fix(
        crate::diagnostic::Safety::Safe,
        format!(
            "nearest valid tensor, same principal axes: moments {} -> {} kg·m²",
            list(before),
            list(after)
        ),
        crate::lint::fix::inertia_edits(e, &fixed),
    )
}

/// The moving joints (revolute, continuous, prismatic) whose `<limit>`
/// writes `attr`, with their index.
pub(crate) fn moving_joints_with_limit<'d>(
    doc: &'d Document,
    attr: &'d str,
) -> impl Iterator<Item = (usize, &'d urdf_rs::Joint)> + 'd {
    doc.robot
        .joints
        .iter()
        .enumerate()
        .filter(move |(j, joint)| {
            matches!(
                joint.joint_type,
                urdf_rs::JointType::Revolute
                    | urdf_rs::JointType::Continuous
                    | urdf_rs::JointType::Prismatic
            ) && limit_attr(doc, *j, attr).is_some()
        })
}
