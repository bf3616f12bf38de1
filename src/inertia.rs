//! Mass properties of a link computed from its collision geometry, with
//! parry's mass-property functions.
//!
//! Owns the conversion of URDF shapes (cylinders and capsules along z,
//! meshes with their scale) into parry's shape frames. parry gives each
//! shape's closed form (and the tetrahedron integrals of meshes); composing
//! parts is done here in nalgebra, since parry's own composition goes
//! through an eigen-decomposition that loses about eight digits.

use nalgebra::{Matrix3, Vector3};
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::mass_properties::details::{
    tetrahedron_unit_inertia_tensor_wrt_point, trimesh_signed_volume_and_center_of_mass,
};
use parry3d_f64::math::Vec3;
use parry3d_f64::transformation::try_convex_hull;

use crate::mesh::MeshCache;
use crate::model::{Link, Shape, Transform};
use crate::packages::MeshResolution;

/// Mass properties in the link frame.
#[derive(Debug, Clone)]
pub struct MassEstimate {
    /// kg
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, link axes, kg·m².
    pub inertia: Matrix3<f64>,
    /// Volume of the collision geometry, m³ (overlaps counted twice).
    pub volume: f64,
    /// What was assumed, e.g. an open mesh replaced by its convex hull.
    pub notes: Vec<String>,
}

/// Why a link's mass properties cannot be computed from its geometry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InertiaError {
    /// The link has no `<collision>`.
    #[error("the link has no collision geometry to compute it from")]
    NoCollision,
    /// A collision mesh (filename as written) could not be read or hulled
    /// (the reason).
    #[error("collision mesh `{0}` could not be read: {1}")]
    Mesh(String, String),
    /// A collision mesh (filename as written) did not resolve to a found
    /// local file.
    #[error("collision mesh `{0}` is not a local file that was found")]
    MeshMissing(String),
    /// The collision geometry's total volume is zero.
    #[error("the collision geometry has no volume")]
    ZeroVolume,
}

fn vec3(v: &Vector3<f64>) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

fn mat3(m: &parry3d_f64::math::Mat3) -> Matrix3<f64> {
    Matrix3::new(
        m.x_axis.x, m.y_axis.x, m.z_axis.x, m.x_axis.y, m.y_axis.y, m.z_axis.y, m.x_axis.z,
        m.y_axis.z, m.z_axis.z,
    )
}

/// One shape's mass, centre of mass and inertia (about it), in the link frame.
struct Part {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

impl Part {
    /// A parry primitive's properties (centre at the shape origin, axes
    /// along the shape's), placed by `link_from_shape`.
    fn primitive(mp: &MassProperties, link_from_shape: &Transform) -> Self {
        let r = link_from_shape.rotation.matrix();
        Self {
            mass: mp.mass(),
            com: (link_from_shape
                * nalgebra::Point3::new(mp.local_com.x, mp.local_com.y, mp.local_com.z))
            .coords,
            inertia: r * mat3(&mp.reconstruct_inertia_matrix()) * r.transpose(),
        }
    }

    /// A closed triangle mesh (vertices in the link frame), integrated with
    /// parry's tetrahedron formulas.
    fn mesh(vertices: &[Vec3], triangles: &[[u32; 3]], density: f64) -> Self {
        let (volume, com) = trimesh_signed_volume_and_center_of_mass(vertices, triangles);
        let mut unit = parry3d_f64::math::Mat3::ZERO;
        for t in triangles {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let tetra = parry3d_f64::shape::Tetrahedron::new(com, a, b, c);
            unit += tetrahedron_unit_inertia_tensor_wrt_point(com, com, a, b, c)
                * tetra.signed_volume();
        }
        let sign = volume.signum();
        Self {
            mass: volume.abs() * density,
            com: Vector3::new(com.x, com.y, com.z),
            inertia: mat3(&unit) * (density * sign),
        }
    }
}

/// Mass properties of `link`'s collision shapes at `density` (kg/m³).
pub fn from_collisions(
    link: &Link,
    meshes: &MeshCache,
    density: f64,
) -> Result<MassEstimate, InertiaError> {
    if link.collisions.is_empty() {
        return Err(InertiaError::NoCollision);
    }
    let mut notes = Vec::new();
    let mut parts = Vec::with_capacity(link.collisions.len());
    for g in &link.collisions {
        let at = &g.link_from_geometry;
        let part = match &g.shape {
            Shape::Box(s) => {
                Part::primitive(&MassProperties::from_cuboid(density, vec3(&(s / 2.0))), at)
            }
            Shape::Cylinder { radius, length } => {
                // parry's cylinders lie along y, URDF's along z: turn y onto z.
                let y_to_z = Transform::from_parts(
                    nalgebra::Translation3::identity(),
                    nalgebra::Rotation3::from_axis_angle(
                        &Vector3::x_axis(),
                        std::f64::consts::FRAC_PI_2,
                    ),
                );
                Part::primitive(
                    &MassProperties::from_cylinder(density, length / 2.0, *radius),
                    &(at * y_to_z),
                )
            }
            Shape::Capsule { radius, length } => Part::primitive(
                &MassProperties::from_capsule(
                    density,
                    Vec3::new(0.0, 0.0, -length / 2.0),
                    Vec3::new(0.0, 0.0, length / 2.0),
                    *radius,
                ),
                at,
            ),
            Shape::Sphere { radius } => {
                Part::primitive(&MassProperties::from_ball(density, *radius), at)
            }
            Shape::Mesh {
                filename,
                scale,
                resolution,
            } => {
                let MeshResolution::Found(path) = resolution else {
                    return Err(InertiaError::MeshMissing(filename.clone()));
                };
                let mesh = match meshes.get(path) {
                    Some(Ok(m)) => m,
                    Some(Err(e)) => {
                        return Err(InertiaError::Mesh(filename.clone(), e.to_string()));
                    }
                    None => return Err(InertiaError::MeshMissing(filename.clone())),
                };
                let vertices: Vec<Vec3> = mesh
                    .vertices
                    .iter()
                    .map(|v| vec3(&(at * nalgebra::Point3::from(v.component_mul(scale))).coords))
                    .collect();
                if mesh.is_closed() {
                    Part::mesh(&vertices, &mesh.triangles, density)
                } else {
                    notes.push(format!(
                        "mesh `{filename}` is not closed: its convex hull was used"
                    ));
                    let (hull_vertices, hull_triangles) =
                        try_convex_hull(&vertices).map_err(|e| {
                            InertiaError::Mesh(filename.clone(), format!("no convex hull: {e:?}"))
                        })?;
                    Part::mesh(&hull_vertices, &hull_triangles, density)
                }
            }
        };
        parts.push(part);
    }
    let mass: f64 = parts.iter().map(|p| p.mass).sum();
    if !(mass.is_finite() && mass > 0.0) {
        return Err(InertiaError::ZeroVolume);
    }
    let com = parts.iter().map(|p| p.com * p.mass).sum::<Vector3<f64>>() / mass;
    let mut inertia = Matrix3::zeros();
    for p in &parts {
        let d = p.com - com;
        inertia += p.inertia + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * p.mass;
    }
    Ok(MassEstimate {
        mass,
        com,
        inertia: (inertia + inertia.transpose()) * 0.5,
        volume: mass / density,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Geometry, origin_transform};

    fn link(shapes: Vec<(Transform, Shape)>) -> Link {
        Link {
            name: "l".into(),
            inertial: None,
            visuals: Vec::new(),
            collisions: shapes
                .into_iter()
                .map(|(t, shape)| Geometry {
                    link_from_geometry: t,
                    shape,
                    span: 0..0,
                })
                .collect(),
            span: 0..0,
        }
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + b.abs())
    }

    #[test]
    fn box_cylinder_sphere_match_closed_forms() {
        let meshes = MeshCache::default();
        let rho = 2700.0;
        let (a, b, c) = (0.1, 0.2, 0.3);
        let e = from_collisions(
            &link(vec![(
                Transform::identity(),
                Shape::Box(Vector3::new(a, b, c)),
            )]),
            &meshes,
            rho,
        )
        .unwrap();
        let m = rho * a * b * c;
        assert!(close(e.mass, m));
        assert!(close(e.inertia[(0, 0)], m * (b * b + c * c) / 12.0));
        assert!(close(e.inertia[(1, 1)], m * (a * a + c * c) / 12.0));
        assert!(close(e.inertia[(2, 2)], m * (a * a + b * b) / 12.0));

        let (r, h) = (0.05, 0.4);
        let e = from_collisions(
            &link(vec![(
                Transform::identity(),
                Shape::Cylinder {
                    radius: r,
                    length: h,
                },
            )]),
            &meshes,
            rho,
        )
        .unwrap();
        let m = rho * std::f64::consts::PI * r * r * h;
        assert!(close(e.mass, m));
        // Along z: izz = m r²/2, ixx = iyy = m (3r² + h²)/12.
        assert!(close(e.inertia[(2, 2)], m * r * r / 2.0), "{}", e.inertia);
        assert!(
            close(e.inertia[(0, 0)], m * (3.0 * r * r + h * h) / 12.0),
            "{} vs {}",
            e.inertia,
            m * (3.0 * r * r + h * h) / 12.0
        );
        assert!(close(e.inertia[(1, 1)], m * (3.0 * r * r + h * h) / 12.0));

        let at = origin_transform([0.1, 0.0, 0.2], [0.0, 0.0, 0.0]);
        let e =
            from_collisions(&link(vec![(at, Shape::Sphere { radius: r })]), &meshes, rho).unwrap();
        let m = rho * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        assert!(close(e.mass, m));
        assert!(close(e.inertia[(0, 0)], 0.4 * m * r * r));
        assert!((e.com - Vector3::new(0.1, 0.0, 0.2)).norm() < 1e-15);
        assert_eq!(
            from_collisions(&link(vec![]), &meshes, rho).unwrap_err(),
            InertiaError::NoCollision
        );
    }

    #[test]
    fn mesh_cube_matches_the_box() {
        let dir = tempfile::tempdir().unwrap();
        let stl = dir.path().join("cube.stl");
        std::fs::write(&stl, crate::mesh::tests::cube_stl()).unwrap();
        let meshes = MeshCache::load([stl.as_path()]);
        let scale = Vector3::new(0.1, 0.2, 0.3);
        // The unit cube spans [0, 1]^3: its scaled centre is at scale / 2.
        let at = origin_transform([0.0, 0.0, 0.0], [0.3, -0.2, 0.5]);
        let mesh = Shape::Mesh {
            filename: "cube.stl".into(),
            scale,
            resolution: MeshResolution::Found(stl.clone()),
        };
        let boxed = Shape::Box(scale);
        let centre = at * nalgebra::Point3::from(scale / 2.0);
        let box_at =
            Transform::from_parts(nalgebra::Translation3::from(centre.coords), at.rotation);
        let a = from_collisions(&link(vec![(at, mesh)]), &meshes, 1000.0).unwrap();
        let b = from_collisions(&link(vec![(box_at, boxed)]), &meshes, 1000.0).unwrap();
        assert!(close(a.mass, b.mass), "{} {}", a.mass, b.mass);
        assert!((a.com - b.com).norm() < 1e-12);
        assert!(
            (a.inertia - b.inertia).norm() < 1e-12 * b.inertia.norm(),
            "{}\n{}",
            a.inertia,
            b.inertia
        );
    }
}
