//! `inertia-implausible`: mass and collision volume imply an impossible density.

use std::f64::consts::PI;

use super::inertial_span;
use super::prelude::*;
use crate::mesh::MeshCache;
use crate::model::{Link, Shape};
use crate::packages::MeshResolution;
use crate::units::brief;

/// Plausible apparent densities, kg/m^3: foam-filled covers to tungsten.
const LOW: f64 = 100.0;
const HIGH: f64 = 25_000.0;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::InertiaImplausible,
    summary: "Mass divided by collision volume is far outside 100..25000 kg/m^3.",
    explanation: r#"Real links are between hollow plastic covers (a few hundred kg/m^3 apparent
density) and steel or tungsten parts (8000..19000). A link whose `<mass>` divided by the volume
of its collision shapes falls outside 100..25000 kg/m^3 usually has a mass in the wrong unit
(grams for kilograms), a mesh in the wrong scale, or a placeholder mass. Volumes come from
boxes, cylinders, spheres, capsules and closed meshes; links with an open mesh are skipped."#,
    example: r#"<link name="forearm">
  <inertial><mass value="1500"/>...</inertial>   <!-- grams, not kg -->
  <collision><geometry><box size="0.1 0.1 0.4"/></geometry></collision>
</link>"#,
    check: Check::Model(check),
    fix: None,
};

/// Total collision volume of a link, m^3 (None when a mesh is open or unreadable).
pub(crate) fn collision_volume(link: &Link, meshes: &MeshCache) -> Option<f64> {
    let mut total = 0.0;
    for g in &link.collisions {
        total += match &g.shape {
            Shape::Box(s) => s.x * s.y * s.z,
            Shape::Cylinder { radius, length } => PI * radius * radius * length,
            Shape::Capsule { radius, length } => {
                PI * radius * radius * (length + 4.0 / 3.0 * radius)
            }
            Shape::Sphere { radius } => 4.0 / 3.0 * PI * radius.powi(3),
            Shape::Mesh {
                scale,
                resolution: MeshResolution::Found(path),
                ..
            } => {
                let mesh = meshes.get(path)?.as_ref().ok()?;
                if !mesh.is_closed() {
                    return None;
                }
                mesh.signed_volume(scale).abs()
            }
            Shape::Mesh { .. } => return None,
        };
    }
    Some(total)
}

fn check(ctx: &Context<'_>, model: &Model, out: &mut Vec<Diagnostic>) {
    for (l, link) in model.links.iter().enumerate() {
        let Some(inertial) = link.inertial else {
            continue;
        };
        if inertial.mass <= 0.0 || link.collisions.is_empty() {
            continue;
        }
        let Some(volume) = collision_volume(link, ctx.meshes) else {
            continue;
        };
        if volume <= 0.0 {
            continue;
        }
        let density = inertial.mass / volume;
        if !(LOW..=HIGH).contains(&density) {
            out.push(
                Diagnostic::new(
                    Rule::InertiaImplausible,
                    inertial_span(ctx.doc, l, "mass"),
                    format!(
                        "link '{}': {} kg in {} m³ of collision geometry is {} kg/m³",
                        link.name,
                        brief(inertial.mass),
                        brief(volume),
                        brief(density)
                    ),
                )
                .with_help("check the mass unit (kg) and the mesh scale (m); real parts are 100..25000 kg/m³"),
            );
        }
    }
}
