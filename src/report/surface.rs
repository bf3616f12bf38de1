//! Points on the surface of a collision primitive, in its own frame: the
//! corners of a box, a Fibonacci sphere, the rims of a cylinder. The cell
//! view draws an obstacle as the 2-D outline of these points; drawing is
//! not here.

use nalgebra::Vector3;

use crate::collision::Primitive;

/// Points sampled on an obstacle's surface (its frame), for its outline;
/// None for shapes drawn otherwise (half-spaces) or not at all (meshes).
pub(super) fn surface_points(primitive: &Primitive) -> Option<Vec<Vector3<f64>>> {
    // A Fibonacci sphere: directions covering the unit sphere evenly.
    let sphere = |n: usize| -> Vec<Vector3<f64>> {
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let a = golden * i as f64;
                Vector3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    let circle = |r: f64, z: f64| -> Vec<Vector3<f64>> {
        (0..48)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 48.0;
                Vector3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    Some(match primitive {
        Primitive::Box(size) => (0..8)
            .map(|k| {
                let s = |b: usize| if k & b == 0 { -0.5 } else { 0.5 };
                Vector3::new(s(1) * size.x, s(2) * size.y, s(4) * size.z)
            })
            .collect(),
        Primitive::Sphere(r) => sphere(400).into_iter().map(|d| d * *r).collect(),
        Primitive::Cylinder { radius, length } => {
            let mut p = circle(*radius, -0.5 * length);
            p.extend(circle(*radius, 0.5 * length));
            p
        }
        Primitive::Capsule { radius, length } => sphere(400)
            .into_iter()
            .flat_map(|d| [-0.5, 0.5].map(|e| d * *radius + Vector3::new(0.0, 0.0, e * length)))
            .collect(),
        Primitive::Mesh { .. } | Primitive::HalfSpace(_) => return None,
    })
}
