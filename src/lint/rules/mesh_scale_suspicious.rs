//! `mesh-scale-suspicious`: a mesh far larger than the robot, typically millimetres.

use super::name_span;
use super::prelude::*;
use crate::diagnostic::Safety;
use crate::kinematics::{TreeData, forward_kinematics, world_from_link};
use crate::lint::fix::set_attr;
use crate::model::Shape;
use crate::packages::MeshResolution;
use crate::units::brief;
use crate::units::written_xyz;

/// A mesh whose extent exceeds this many times the robot's size is suspicious.
const FACTOR: f64 = 20.0;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MeshScaleSuspicious,
    summary: "A mesh, after its scale, is far larger than the robot's own link lengths (a CAD export in millimetres?).",
    explanation: r#"URDF lengths are metres. CAD tools often export STL in millimetres, and a
mesh used without `scale="0.001 0.001 0.001"` is then a thousand times too large: collision
checks see a robot the size of a building and every inertia computed from it is wrong by 1e15.
The check compares each collision mesh's bounding-box diagonal (after `scale`) with the size of
the robot (the spread of its link origins at the zero configuration, at least 0.1 m) and warns
above 20 times that."#,
    example: r#"<mesh filename="meshes/upper_arm.stl"/>   <!-- exported in mm, needs scale="0.001 0.001 0.001" -->"#,
    check: Check::Model(check),
    fix: Some((
        Safety::Unsafe,
        "a mesh in millimetres gets scale=\"0.001 0.001 0.001\"",
    )),
};

/// The spread of the link origins at q = 0, m (at least 0.1 m).
fn robot_size(model: &Model) -> f64 {
    let mut data = TreeData::new(model);
    forward_kinematics(model, &mut data, &vec![0.0; model.nq()]);
    let mut lo = nalgebra::Vector3::repeat(f64::INFINITY);
    let mut hi = nalgebra::Vector3::repeat(f64::NEG_INFINITY);
    for l in 0..model.links.len() {
        if let Some(t) = world_from_link(model, &data, l) {
            lo = lo.inf(&t.translation.vector);
            hi = hi.sup(&t.translation.vector);
        }
    }
    (hi - lo).norm().max(0.1)
}

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    let mut size = None;
    for (l, link) in model.links.iter().enumerate() {
        for (g, el) in link
            .collisions
            .iter()
            .zip(ctx.doc.link(l).children_named("collision"))
        {
            let Shape::Mesh {
                scale,
                resolution: MeshResolution::Found(path),
                filename,
            } = &g.shape
            else {
                continue;
            };
            let Some(Ok(mesh)) = ctx.meshes.get(path) else {
                continue;
            };
            let (lo, hi) = mesh.bounds(scale);
            let extent = (hi - lo).norm();
            let size = *size.get_or_insert_with(|| robot_size(model));
            if extent <= FACTOR * size {
                continue;
            }
            let mesh_el = el.child("geometry").and_then(|g| g.child("mesh"));
            let span = mesh_el
                .and_then(|m| m.attr("scale").or_else(|| m.attr("filename")))
                .map_or_else(|| name_span(ctx.doc.link(l)), |a| a.value_range.clone());
            let millimetres = extent / 1000.0 <= FACTOR * size;
            let mut d = Diagnostic::new(
                Rule::MeshScaleSuspicious,
                span,
                format!(
                    "collision mesh `{filename}` of link '{}' spans {} m, the robot spans {} m",
                    link.name,
                    brief(extent),
                    brief(size)
                ),
            )
            .with_help(if millimetres {
                "the mesh looks like millimetres: add scale=\"0.001 0.001 0.001\" (urdf-tool fix --unsafe does)"
            } else {
                "check the mesh's units and the scale attribute"
            });
            if let (true, Some(m)) = (millimetres, mesh_el) {
                let scaled = written_xyz([scale.x * 1e-3, scale.y * 1e-3, scale.z * 1e-3]);
                d = d.with_fix(
                    Safety::Unsafe,
                    format!("scale the mesh from millimetres to metres: scale=\"{scaled}\""),
                    vec![set_attr(m, "scale", &scaled)],
                );
            }
            out.push(d);
        }
    }
}
