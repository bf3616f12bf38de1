//! The one boundary between the robot math (nalgebra, `f64`) and parry's
//! glam types: every conversion happens here, and here only geometry
//! descriptions become parry shapes.
//!
//! URDF cylinders (and capsules) lie along z of their frame, parry's along
//! y: the shape frame gets a quarter turn about x. Meshes become their
//! convex hull unless triangle meshes are asked for.

use nalgebra::{UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::shape::{ConvexPolyhedron, SharedShape, SupportMap, TriMeshFlags};
use parry3d_f64::transformation::try_convex_hull;

use crate::mesh::{MeshCache, TriMesh};
use crate::model::Transform;

/// How meshes are modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MeshMode {
    /// The convex hull of the mesh's vertices: fast, and never smaller than
    /// the mesh.
    #[default]
    ConvexHull,
    /// The triangles as given: exact distances, slower, and penetration
    /// depths only where parry supports them.
    TriangleMesh,
}

/// A geometry, with sizes in metres, in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    /// Full edge lengths.
    Box(Vector3<f64>),
    /// A sphere of this radius about the frame origin.
    Sphere(f64),
    /// Along z.
    Cylinder {
        /// m
        radius: f64,
        /// Full length, m.
        length: f64,
    },
    /// Along z; `length` of the cylindrical part.
    Capsule {
        /// m
        radius: f64,
        /// Length between the cap centres, m.
        length: f64,
    },
    /// A mesh file, scaled per axis.
    Mesh {
        /// The resolved mesh file.
        path: std::path::PathBuf,
        /// Per-axis scale factors (dimensionless).
        scale: Vector3<f64>,
    },
    /// The solid side of the plane through the frame origin: points `p`
    /// with `p · normal <= 0`, `normal` the outward unit normal.
    HalfSpace(Vector3<f64>),
}

/// Why a geometry could not become a shape.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    /// A size that is not usable (e.g. a radius that is not positive).
    #[error("{0}")]
    Invalid(String),
    /// A mesh that could not be loaded or hulled.
    #[error("mesh {path}: {error}")]
    Mesh {
        /// The mesh file.
        path: String,
        /// Why.
        error: String,
    },
}

/// A nalgebra vector as parry's vector.
pub fn vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A parry vector as a nalgebra vector.
pub fn from_vector(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A nalgebra rigid transform as parry's pose (same frames).
pub fn pose(t: &Transform) -> Pose {
    let q = UnitQuaternion::from_rotation_matrix(&t.rotation);
    Pose::from_parts(
        vector(&t.translation.vector),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// The quarter turn about x taking parry's y axis to URDF's z axis.
fn y_to_z() -> Pose {
    Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2))
}

/// A convex hull's vertices with their edge graph, for a support function
/// that climbs from vertex to neighbour instead of scanning every vertex
/// (parry's `ConvexPolyhedron` scans): on a convex polytope a vertex no
/// neighbour improves on is the global maximum of a linear function.
#[derive(Debug, Clone)]
pub struct SupportGraph {
    points: Vec<Vector>,
    /// Neighbours of vertex `i`: `neighbors[offsets[i]..offsets[i + 1]]`.
    offsets: Vec<u32>,
    neighbors: Vec<u32>,
    /// The extreme vertex along -x, +x, -y, +y, -z, +z: where climbs start.
    starts: [u32; 6],
}

impl SupportGraph {
    fn new(points: Vec<Vector>, triangles: &[[u32; 3]]) -> Option<Self> {
        let n = points.len();
        let mut edges: Vec<(u32, u32)> = triangles
            .iter()
            .flat_map(|&[a, b, c]| [(a, b), (b, a), (b, c), (c, b), (c, a), (a, c)])
            .filter(|&(a, b)| (a as usize) < n && (b as usize) < n)
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let mut offsets = vec![0u32; n + 1];
        for &(a, _) in &edges {
            offsets[a as usize + 1] += 1;
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let neighbors = edges.iter().map(|&(_, b)| b).collect();
        let extreme = |axis: usize, sign: f64| {
            (0..n)
                .max_by(|&i, &j| (points[i][axis] * sign).total_cmp(&(points[j][axis] * sign)))
                .map_or(0, |i| i as u32)
        };
        let starts = [
            extreme(0, -1.0),
            extreme(0, 1.0),
            extreme(1, -1.0),
            extreme(1, 1.0),
            extreme(2, -1.0),
            extreme(2, 1.0),
        ];
        (n > 0).then_some(Self {
            points,
            offsets,
            neighbors,
            starts,
        })
    }
}

impl SupportMap for SupportGraph {
    fn local_support_point(&self, dir: Vector) -> Vector {
        let abs = dir.abs();
        let axis = if abs.x >= abs.y && abs.x >= abs.z {
            0
        } else if abs.y >= abs.z {
            1
        } else {
            2
        };
        let mut best = self.starts[2 * axis + usize::from(dir[axis] > 0.0)] as usize;
        let mut best_dot = self.points[best].dot(dir);
        loop {
            let mut next = best;
            let range = self.offsets[best] as usize..self.offsets[best + 1] as usize;
            for &k in &self.neighbors[range] {
                let d = self.points[k as usize].dot(dir);
                if d > best_dot {
                    best_dot = d;
                    next = k as usize;
                }
            }
            if next == best {
                return self.points[best];
            }
            best = next;
        }
    }
}

/// A parry shape and its pose in the geometry frame.
pub struct Built {
    /// The parry shape, in the shape frame.
    pub shape: SharedShape,
    /// The fast support function of a convex hull.
    pub hull: Option<SupportGraph>,
    /// The shape frame in the geometry frame (a quarter turn for cylinders).
    pub geometry_from_shape: Pose,
    /// True when a mesh asked to be a hull was kept as triangles because
    /// its vertices span no volume.
    pub flat_mesh_kept: bool,
}

fn positive(what: &str, v: f64) -> Result<f64, ShapeError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ShapeError::Invalid(format!(
            "{what} must be a positive number, not {v}"
        )))
    }
}

/// Builds the parry shape of `primitive`, loading meshes through `cache`
/// (or from disk when the cache does not hold them).
pub fn build(
    primitive: &Primitive,
    mode: MeshMode,
    cache: &MeshCache,
) -> Result<Built, ShapeError> {
    let plain = |shape| Built {
        shape,
        hull: None,
        geometry_from_shape: Pose::identity(),
        flat_mesh_kept: false,
    };
    Ok(match primitive {
        Primitive::Box(size) => {
            for (axis, v) in ["x", "y", "z"].iter().zip(size.iter()) {
                positive(&format!("box size along {axis}"), *v)?;
            }
            plain(SharedShape::cuboid(
                size.x / 2.0,
                size.y / 2.0,
                size.z / 2.0,
            ))
        }
        Primitive::Sphere(r) => plain(SharedShape::ball(positive("sphere radius", *r)?)),
        Primitive::Cylinder { radius, length } => Built {
            hull: None,
            shape: SharedShape::cylinder(
                positive("cylinder length", *length)? / 2.0,
                positive("cylinder radius", *radius)?,
            ),
            geometry_from_shape: y_to_z(),
            flat_mesh_kept: false,
        },
        Primitive::Capsule { radius, length } => {
            let radius = positive("capsule radius", *radius)?;
            if !(length.is_finite() && *length >= 0.0) {
                return Err(ShapeError::Invalid(format!(
                    "capsule length must be a number >= 0, not {length}"
                )));
            }
            plain(SharedShape::capsule_z(length / 2.0, radius))
        }
        Primitive::HalfSpace(normal) => {
            let n = normal.norm();
            if !(n.is_finite() && n > 1e-12) {
                return Err(ShapeError::Invalid(
                    "half-space normal must be a nonzero vector".into(),
                ));
            }
            plain(SharedShape::halfspace(vector(&(normal / n))))
        }
        Primitive::Mesh { path, scale } => {
            if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
                return Err(ShapeError::Invalid(format!(
                    "mesh scale must be three nonzero numbers, not {} {} {}",
                    scale.x, scale.y, scale.z
                )));
            }
            let mesh_error = |error: String| ShapeError::Mesh {
                path: path.display().to_string(),
                error,
            };
            let loaded;
            let mesh: &TriMesh = match cache.get(path) {
                Some(Ok(m)) => m,
                Some(Err(e)) => return Err(mesh_error(e.to_string())),
                None => {
                    loaded = TriMesh::load(path).map_err(|e| mesh_error(e.to_string()))?;
                    &loaded
                }
            };
            mesh_shape(mesh, scale, mode).map_err(mesh_error)?
        }
    })
}

/// The mesh's distinct vertices, scaled, in parry's types.
fn scaled_vertices(mesh: &TriMesh, scale: &Vector3<f64>) -> (Vec<Vector>, Vec<u32>) {
    let mut seen = std::collections::HashMap::with_capacity(mesh.vertices.len());
    let mut points = Vec::new();
    let ids = mesh
        .vertices
        .iter()
        .map(|v| {
            let key = [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
            *seen.entry(key).or_insert_with(|| {
                points.push(vector(&v.component_mul(scale)));
                (points.len() - 1) as u32
            })
        })
        .collect();
    (points, ids)
}

fn mesh_shape(mesh: &TriMesh, scale: &Vector3<f64>, mode: MeshMode) -> Result<Built, String> {
    let (points, ids) = scaled_vertices(mesh, scale);
    let triangles = || -> Result<SharedShape, String> {
        // A negative scale mirrors the mesh: flip the winding back.
        let mirrored = scale.x * scale.y * scale.z < 0.0;
        let indices: Vec<[u32; 3]> = mesh
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| ids[i as usize]);
                if mirrored { [a, c, b] } else { [a, b, c] }
            })
            .filter(|[a, b, c]| a != b && b != c && a != c)
            .collect();
        SharedShape::trimesh_with_flags(points.clone(), indices, TriMeshFlags::empty())
            .map_err(|e| format!("not a usable triangle mesh: {e}"))
    };
    let plain = |shape, flat| Built {
        shape,
        hull: None,
        geometry_from_shape: Pose::identity(),
        flat_mesh_kept: flat,
    };
    match mode {
        MeshMode::TriangleMesh => Ok(plain(triangles()?, false)),
        MeshMode::ConvexHull => {
            let hull = try_convex_hull(&points)
                .ok()
                .and_then(|(vertices, indices)| {
                    let polyhedron =
                        ConvexPolyhedron::from_convex_mesh(vertices.clone(), &indices)?;
                    Some((polyhedron, SupportGraph::new(vertices, &indices)?))
                });
            match hull {
                Some((polyhedron, hull)) => Ok(Built {
                    shape: SharedShape::new(polyhedron),
                    hull: Some(hull),
                    geometry_from_shape: Pose::identity(),
                    flat_mesh_kept: false,
                }),
                // Coplanar or collinear vertices have no 3-D hull.
                None => Ok(plain(triangles()?, true)),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    /// The climbing support point is as far along every direction as the
    /// farthest hull vertex (checked by brute force on a random cloud).
    #[test]
    fn hull_support_climbs_to_the_global_maximum() {
        let mut rng = Rng::new(4);
        let cloud: Vec<Vector> = (0..400)
            .map(|_| {
                Vector::new(
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-0.2, 0.2),
                    rng.uniform(-0.5, 0.5),
                )
            })
            .collect();
        let (vertices, indices) = try_convex_hull(&cloud).unwrap();
        let hull = SupportGraph::new(vertices.clone(), &indices).unwrap();
        for _ in 0..2000 {
            let dir = Vector::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            );
            let best = vertices
                .iter()
                .map(|v| v.dot(dir))
                .fold(f64::NEG_INFINITY, f64::max);
            let got = hull.local_support_point(dir).dot(dir);
            assert!((got - best).abs() <= 1e-12, "{got} vs {best}");
        }
    }
}
