//! Scene files: named obstacles (boxes, spheres, cylinders, meshes,
//! half-spaces) with poses in the robot's base (root link) frame, read from
//! JSON or YAML. The format is documented in `docs/scene.md`.
//!
//! Every error names `file:line:column`: syntax, unknown shapes or keys,
//! malformed poses, sizes that are not positive, duplicate names, mesh
//! files that do not exist.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;

use super::Primitive;
use crate::diagnostic::{LocatedError, Location};
use crate::located;
use crate::model::{Transform, origin_transform};
use crate::source::Source;

/// One obstacle, ready for the collision model.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// The obstacle's name, as messages give it.
    pub name: String,
    /// The obstacle's frame in the base (root link) frame.
    pub world_from_obstacle: Transform,
    /// The obstacle's shape, in its frame.
    pub primitive: Primitive,
    /// Links never checked against this obstacle (e.g. the base on the floor).
    pub ignore_links: Vec<String>,
}

/// The robot's surroundings: obstacles and an optional work cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The obstacles, in file order.
    pub obstacles: Vec<Obstacle>,
    /// The work cell the tool must stay in (`plan`'s constraint
    /// satisfaction rate): an axis-aligned box in the root link frame, m.
    pub cell: Option<Cell>,
}

/// An axis-aligned box in the root link frame, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The lowest corner, m.
    pub min: Vector3<f64>,
    /// The highest corner, m.
    pub max: Vector3<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    #[serde(default)]
    obstacles: Vec<RawObstacle>,
    cell: Option<RawCell>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCell {
    min: [f64; 3],
    max: [f64; 3],
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPose {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBox {
    size: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSphere {
    radius: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCylinder {
    radius: f64,
    length: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    file: PathBuf,
    #[serde(default = "unit_scale")]
    scale: [f64; 3],
}

fn unit_scale() -> [f64; 3] {
    [1.0; 3]
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHalfSpace {
    normal: [f64; 3],
}

/// Exactly one shape key per obstacle; checked while deserializing so the
/// error carries the obstacle's position.
#[derive(Debug, Deserialize)]
#[serde(try_from = "RawObstacleFields")]
struct RawObstacle {
    name: String,
    pose: RawPose,
    primitive: Primitive,
    ignore_links: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacleFields {
    name: String,
    #[serde(default)]
    pose: RawPose,
    #[serde(rename = "box")]
    cuboid: Option<RawBox>,
    sphere: Option<RawSphere>,
    cylinder: Option<RawCylinder>,
    mesh: Option<RawMesh>,
    half_space: Option<RawHalfSpace>,
    #[serde(default)]
    ignore_links: Vec<String>,
}

const SHAPE_KEYS: &str = "box, sphere, cylinder, mesh or half_space";

impl TryFrom<RawObstacleFields> for RawObstacle {
    type Error = String;

    fn try_from(r: RawObstacleFields) -> Result<Self, String> {
        let name = r.name;
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !finite(&r.pose.xyz) || !finite(&r.pose.rpy) {
            return Err(format!(
                "obstacle '{name}': the pose must be finite numbers"
            ));
        }
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(format!(
                    "obstacle '{name}': {what} must be positive, not {v}"
                ))
            }
        };
        let mut shapes = Vec::new();
        if let Some(b) = r.cuboid {
            for (axis, v) in ["x", "y", "z"].iter().zip(b.size) {
                positive(&format!("box size along {axis}"), v)?;
            }
            shapes.push(Primitive::Box(Vector3::from(b.size)));
        }
        if let Some(s) = r.sphere {
            shapes.push(Primitive::Sphere(positive("sphere radius", s.radius)?));
        }
        if let Some(c) = r.cylinder {
            shapes.push(Primitive::Cylinder {
                radius: positive("cylinder radius", c.radius)?,
                length: positive("cylinder length", c.length)?,
            });
        }
        if let Some(m) = r.mesh {
            if !m.scale.iter().all(|s| s.is_finite() && *s != 0.0) {
                return Err(format!(
                    "obstacle '{name}': mesh scale must be three nonzero numbers"
                ));
            }
            shapes.push(Primitive::Mesh {
                path: m.file,
                scale: Vector3::from(m.scale),
            });
        }
        if let Some(h) = r.half_space {
            let n = Vector3::from(h.normal);
            if !(finite(&h.normal) && n.norm() > 1e-12) {
                return Err(format!(
                    "obstacle '{name}': half_space normal must be a nonzero vector"
                ));
            }
            shapes.push(Primitive::HalfSpace(n.normalize()));
        }
        if shapes.len() != 1 {
            return Err(format!(
                "obstacle '{name}' has {} shapes; give exactly one of {SHAPE_KEYS}",
                shapes.len()
            ));
        }
        Ok(RawObstacle {
            name,
            pose: r.pose,
            primitive: shapes.remove(0),
            ignore_links: r.ignore_links,
        })
    }
}

impl Scene {
    /// Reads a JSON or YAML scene file (JSON when the extension is `.json`
    /// or the text starts with `{`). Mesh paths are relative to the file.
    pub fn load(path: &Path) -> Result<Scene, LocatedError> {
        Self::parse(&located::read(path)?)
    }

    /// Parses a scene from its text (see [`Scene::load`]).
    pub fn parse(source: &Source) -> Result<Scene, LocatedError> {
        let raw: RawScene = located::parse(source)?;
        let dir = source.path().parent().unwrap_or(Path::new(""));
        let mut obstacles: Vec<Obstacle> = Vec::with_capacity(raw.obstacles.len());
        for o in raw.obstacles {
            // Located by the text of the name: the n-th occurrence for a
            // repeated one.
            let at_name = |n: usize| {
                let offset = source
                    .text()
                    .match_indices(o.name.as_str())
                    .nth(n)
                    .map_or(0, |(i, _)| i);
                Location::offset(source, offset)
            };
            let seen = obstacles.iter().filter(|p| p.name == o.name).count();
            if seen > 0 {
                return Err(LocatedError::new(
                    at_name(seen),
                    format!("obstacle name '{}' is used twice", o.name),
                ));
            }
            let primitive = match o.primitive {
                Primitive::Mesh { path, scale } => {
                    let full = dir.join(&path);
                    if !full.is_file() {
                        let needle = path.to_string_lossy();
                        let offset = source.text().find(needle.as_ref()).unwrap_or(0);
                        return Err(LocatedError::new(
                            Location::offset(source, offset),
                            format!(
                                "obstacle '{}': mesh file {} does not exist",
                                o.name,
                                full.display()
                            ),
                        ));
                    }
                    Primitive::Mesh { path: full, scale }
                }
                other => other,
            };
            obstacles.push(Obstacle {
                world_from_obstacle: origin_transform(o.pose.xyz, o.pose.rpy),
                name: o.name,
                primitive,
                ignore_links: o.ignore_links,
            });
        }
        let cell = match raw.cell {
            None => None,
            Some(c) => {
                let ok = (0..3)
                    .all(|i| c.min[i].is_finite() && c.max[i].is_finite() && c.min[i] < c.max[i]);
                if !ok {
                    let offset = source.text().find("cell").unwrap_or(0);
                    return Err(LocatedError::new(
                        Location::offset(source, offset),
                        format!(
                            "cell: min {:?} must be below max {:?} on every axis (finite numbers, m)",
                            c.min, c.max
                        ),
                    ));
                }
                Some(Cell {
                    min: Vector3::from(c.min),
                    max: Vector3::from(c.max),
                })
            }
        };
        Ok(Scene { obstacles, cell })
    }
}
