//! The collision model: parry shapes from the URDF's `<collision>` elements
//! and from a scene file, placed by forward kinematics, and the queries at
//! one configuration: in collision, the minimum (signed) distance with its
//! pair and witness points, and every pair closer than a margin.
//!
//! Owns the shapes and the pair lists; [`acm`] decides which link pairs are
//! never checked (adjacent links, pairs always or never in collision), and
//! [`scene`] reads obstacle files. Meshes are convex hulls unless
//! [`MeshMode::TriangleMesh`] is asked for. parry's glam types never leave
//! this module: [`shapes`] is the one conversion boundary, and results are
//! nalgebra vectors in the world (root link) frame, metres.
//!
//! [`CollisionModel`] is immutable during queries and `Send + Sync`;
//! [`CollisionData`] holds one thread's buffers (poses, candidate lists), so
//! the distance queries allocate nothing.

pub mod acm;
pub mod scene;
pub mod shapes;

use nalgebra::Vector3;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
use parry3d_f64::query::{self, ClosestPoints};
use parry3d_f64::shape::{Cuboid, SharedShape, SupportMap};

use crate::kinematics::{TreeData, forward_kinematics};
use crate::mesh::MeshCache;
use crate::model::{Model, Shape};
use crate::packages::MeshResolution;
pub use shapes::{MeshMode, Primitive, ShapeError};

/// Who owns a collision object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Owner {
    /// A robot link (index into `model.links`).
    Link(usize),
    /// A scene obstacle (index into the scene's obstacles).
    Obstacle(usize),
}

/// A conservative bound of a shape, in the shape frame.
#[derive(Debug, Clone, Copy)]
enum Bound {
    Sphere {
        center: Vector,
        radius: f64,
    },
    /// The half-space `p · normal <= 0`.
    HalfSpace {
        normal: Vector,
    },
}

struct Object {
    owner: Owner,
    /// Index of the geometry in its link's `<collision>` list or the
    /// obstacle (always 0).
    geometry: usize,
    /// The body moving the object; None for scene obstacles.
    body: Option<usize>,
    /// Shape pose in the body frame (or in the world for obstacles).
    body_from_shape: Pose,
    shape: SharedShape,
    bound: Bound,
    /// For shapes with costly support functions (hulls, triangle meshes):
    /// their bounding box in the shape frame (box centre pose, box), a
    /// cheap first test before the shape itself.
    proxy: Option<(Pose, Cuboid)>,
    /// The convex hull's climbing support function, when it is a hull.
    hull: Option<shapes::SupportGraph>,
}

impl Object {
    /// The support function GJK uses: the climbing one for hulls.
    fn support_map(&self) -> Option<&dyn SupportMap> {
        match &self.hull {
            Some(h) => Some(h),
            None => self.shape.as_support_map(),
        }
    }
}

impl std::fmt::Debug for Object {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Object")
            .field("owner", &self.owner)
            .field("geometry", &self.geometry)
            .field("body", &self.body)
            .finish_non_exhaustive()
    }
}

/// Two objects to check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct ObjectPair {
    a: u32,
    b: u32,
    /// Self pairs: the index of their link pair in
    /// [`CollisionModel::link_pairs`] order (0 for scene pairs).
    link_pair: u32,
}

/// How the collision model is built.
#[derive(Debug, Clone, Default)]
pub struct CollisionOptions {
    /// How meshes are modelled (convex hulls by default).
    pub meshes: MeshMode,
}

/// Why a collision model cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CollisionError {
    /// A link's `<collision>` geometry cannot become a shape.
    #[error("link '{link}', <collision> {index}: {error}")]
    Geometry {
        /// The link's name.
        link: String,
        /// 0-based index of the `<collision>` within the link.
        index: usize,
        /// Why the shape could not be built.
        error: ShapeError,
    },
    /// A link's collision mesh did not resolve to a file that exists.
    #[error("link '{link}', <collision> {index}: mesh '{uri}' {why}")]
    MeshNotFound {
        /// The link's name.
        link: String,
        /// 0-based index of the `<collision>` within the link.
        index: usize,
        /// The mesh `filename` as written.
        uri: String,
        /// What the resolver found instead, as a phrase.
        why: String,
    },
    /// A scene obstacle's geometry cannot become a shape.
    #[error("obstacle '{name}': {error}")]
    Obstacle {
        /// The obstacle's name.
        name: String,
        /// Why the shape could not be built.
        error: ShapeError,
    },
    /// A scene obstacle ignores a link the robot does not have.
    #[error("obstacle '{obstacle}' ignores link '{link}', which the robot does not have")]
    UnknownIgnoredLink {
        /// The obstacle's name.
        obstacle: String,
        /// The link name it gives.
        link: String,
    },
}

/// The collision shapes of a robot (and scene), with the pairs to check.
#[derive(Debug)]
pub struct CollisionModel {
    objects: Vec<Object>,
    /// Every pair of objects on two different links with geometry, in link
    /// pair order; `self_enabled` says which are checked.
    self_pairs: Vec<ObjectPair>,
    self_enabled: Vec<bool>,
    scene_pairs: Vec<ObjectPair>,
    /// Pairs checked by the queries: enabled self pairs, then scene pairs.
    active: Vec<ObjectPair>,
    /// Links with at least one collision object, in link order.
    pub links_with_geometry: Vec<usize>,
    /// Names of the scene obstacles.
    pub obstacle_names: Vec<String>,
    /// How meshes were modelled.
    pub mesh_mode: MeshMode,
    /// Things worth telling the user (flat meshes kept as triangles).
    pub notes: Vec<String>,
}

/// One thread's buffers for queries.
#[derive(Debug, Clone)]
pub struct CollisionData {
    tree: TreeData,
    world_from_shape: Vec<Pose>,
    /// (lower bound on the distance, index into `active`), reused per query.
    candidates: Vec<(f64, u32)>,
}

/// The distance between two objects at one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proximity {
    /// The first object's owner.
    pub a: Owner,
    /// The second object's owner.
    pub b: Owner,
    /// Geometry index within each owner (the n-th `<collision>` of a link).
    pub geometry_a: usize,
    /// Geometry index of the second object within its owner (0 for an obstacle).
    pub geometry_b: usize,
    /// Signed distance, m: the gap when apart, minus the penetration depth
    /// when overlapping.
    pub distance: f64,
    /// Witness points on each object, world frame, m (the deepest points
    /// when overlapping).
    pub point_a: Vector3<f64>,
    /// Witness point on object `b`, world frame, m.
    pub point_b: Vector3<f64>,
}

/// A measured pair in parry's types (world frame).
#[derive(Debug, Clone, Copy)]
struct Measured {
    distance: f64,
    point_a: Vector,
    point_b: Vector,
}

impl Proximity {
    /// Whether the objects touch or overlap (distance <= 0 m).
    pub fn in_collision(&self) -> bool {
        self.distance <= 0.0
    }
}

/// Which pairs a query looks at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pairs {
    /// Robot links against each other (the enabled pairs only).
    SelfOnly,
    /// Robot links against scene obstacles.
    SceneOnly,
    /// Both.
    All,
}

impl CollisionModel {
    /// Builds the shapes of every link's `<collision>` elements (meshes
    /// loaded once, in parallel) and of the scene's obstacles. Every pair of
    /// distinct links is enabled until [`CollisionModel::disable`] is given
    /// a matrix.
    pub fn new(
        model: &Model,
        scene: Option<&scene::Scene>,
        options: &CollisionOptions,
    ) -> Result<Self, CollisionError> {
        let mesh_paths: Vec<&std::path::Path> = model
            .links
            .iter()
            .flat_map(|l| &l.collisions)
            .filter_map(|g| match &g.shape {
                Shape::Mesh {
                    resolution: MeshResolution::Found(p),
                    ..
                } => Some(p.as_path()),
                _ => None,
            })
            .chain(scene.into_iter().flat_map(|s| {
                s.obstacles.iter().filter_map(|o| match &o.primitive {
                    Primitive::Mesh { path, .. } => Some(path.as_path()),
                    _ => None,
                })
            }))
            .collect();
        let cache = MeshCache::load(mesh_paths);
        let mut objects = Vec::new();
        let mut notes = Vec::new();
        for (l, link) in model.links.iter().enumerate() {
            let Some((body, body_from_link)) = model.link_in_body[l] else {
                continue;
            };
            for (index, g) in link.collisions.iter().enumerate() {
                let primitive = match &g.shape {
                    Shape::Box(size) => Primitive::Box(*size),
                    Shape::Sphere { radius } => Primitive::Sphere(*radius),
                    Shape::Cylinder { radius, length } => Primitive::Cylinder {
                        radius: *radius,
                        length: *length,
                    },
                    Shape::Capsule { radius, length } => Primitive::Capsule {
                        radius: *radius,
                        length: *length,
                    },
                    Shape::Mesh {
                        filename,
                        scale,
                        resolution,
                    } => match resolution {
                        MeshResolution::Found(path) => Primitive::Mesh {
                            path: path.clone(),
                            scale: *scale,
                        },
                        other @ (MeshResolution::NotFound(_)
                        | MeshResolution::UnresolvedPackage { .. }
                        | MeshResolution::UnsupportedUri(_)
                        | MeshResolution::OutsideSandbox(_)) => {
                            return Err(CollisionError::MeshNotFound {
                                link: link.name.clone(),
                                index,
                                uri: filename.clone(),
                                why: match other {
                                    MeshResolution::NotFound(p) => {
                                        format!("resolves to {}, which does not exist", p.display())
                                    }
                                    MeshResolution::UnresolvedPackage { name, searched } => {
                                        format!(
                                            "names package '{name}', which was not found ({searched}; give --package-path)"
                                        )
                                    }
                                    MeshResolution::OutsideSandbox(p) => {
                                        format!(
                                            "resolves to {}, outside --sandbox, which is not read",
                                            p.display()
                                        )
                                    }
                                    _ => "uses a URI scheme that is not read".to_string(),
                                },
                            });
                        }
                    },
                };
                let built = shapes::build(&primitive, options.meshes, &cache).map_err(|error| {
                    CollisionError::Geometry {
                        link: link.name.clone(),
                        index,
                        error,
                    }
                })?;
                if built.flat_mesh_kept {
                    notes.push(format!(
                        "link '{}', <collision> {index}: the mesh is flat (no volume), kept as triangles instead of a convex hull",
                        link.name
                    ));
                }
                let body_from_shape = shapes::pose(&(body_from_link * g.link_from_geometry))
                    * built.geometry_from_shape;
                objects.push(Object {
                    owner: Owner::Link(l),
                    geometry: index,
                    body: Some(body),
                    body_from_shape,
                    bound: bound_of(&built.shape),
                    proxy: proxy_of(&built.shape),
                    hull: built.hull,
                    shape: built.shape,
                });
            }
        }
        let links_with_geometry: Vec<usize> = {
            let mut v: Vec<usize> = objects
                .iter()
                .filter_map(|o| match o.owner {
                    Owner::Link(l) => Some(l),
                    Owner::Obstacle(_) => None,
                })
                .collect();
            v.dedup();
            v
        };
        let robot_objects = objects.len();
        // Link pair (i, j), i < j positions in links_with_geometry, has index
        // i * n - i * (i + 1) / 2 + (j - i - 1): link_pairs()'s order.
        let n = links_with_geometry.len();
        let position = |o: &Object| match o.owner {
            Owner::Link(l) => links_with_geometry.binary_search(&l).unwrap_or(0),
            Owner::Obstacle(_) => 0,
        };
        let mut self_pairs = Vec::new();
        for a in 0..robot_objects {
            for b in a + 1..robot_objects {
                let (i, j) = (position(&objects[a]), position(&objects[b]));
                if i != j {
                    let (i, j) = (i.min(j), i.max(j));
                    self_pairs.push(ObjectPair {
                        a: a as u32,
                        b: b as u32,
                        link_pair: (i * n - i * (i + 1) / 2 + (j - i - 1)) as u32,
                    });
                }
            }
        }
        let mut obstacle_names = Vec::new();
        let mut scene_pairs = Vec::new();
        if let Some(scene) = scene {
            for (i, obstacle) in scene.obstacles.iter().enumerate() {
                let built = shapes::build(&obstacle.primitive, options.meshes, &cache).map_err(
                    |error| CollisionError::Obstacle {
                        name: obstacle.name.clone(),
                        error,
                    },
                )?;
                let mut ignored = Vec::new();
                for name in &obstacle.ignore_links {
                    match model.link_index(name) {
                        Some(l) => ignored.push(l),
                        None => {
                            return Err(CollisionError::UnknownIgnoredLink {
                                obstacle: obstacle.name.clone(),
                                link: name.clone(),
                            });
                        }
                    }
                }
                let index = objects.len() as u32;
                objects.push(Object {
                    owner: Owner::Obstacle(i),
                    geometry: 0,
                    body: None,
                    body_from_shape: shapes::pose(&obstacle.world_from_obstacle)
                        * built.geometry_from_shape,
                    bound: bound_of(&built.shape),
                    proxy: proxy_of(&built.shape),
                    hull: built.hull,
                    shape: built.shape,
                });
                for (a, o) in objects[..robot_objects].iter().enumerate() {
                    if matches!(o.owner, Owner::Link(l) if !ignored.contains(&l)) {
                        scene_pairs.push(ObjectPair {
                            a: a as u32,
                            b: index,
                            link_pair: 0,
                        });
                    }
                }
                obstacle_names.push(obstacle.name.clone());
            }
        }
        let mut cm = Self {
            objects,
            self_enabled: vec![true; self_pairs.len()],
            self_pairs,
            scene_pairs,
            active: Vec::new(),
            links_with_geometry,
            obstacle_names,
            mesh_mode: options.meshes,
            notes,
        };
        cm.rebuild_active();
        Ok(cm)
    }

    fn rebuild_active(&mut self) {
        self.active = self
            .self_pairs
            .iter()
            .zip(&self.self_enabled)
            .filter(|(_, e)| **e)
            .map(|(p, _)| *p)
            .chain(self.scene_pairs.iter().copied())
            .collect();
    }

    /// Stops checking the given link pairs against each other (any order
    /// within a pair); all other pairs of links are checked.
    pub fn disable(&mut self, link_pairs: &[(usize, usize)]) {
        let key = |a: usize, b: usize| (a.min(b), a.max(b));
        let disabled: std::collections::HashSet<(usize, usize)> =
            link_pairs.iter().map(|&(a, b)| key(a, b)).collect();
        for (p, enabled) in self.self_pairs.iter().zip(self.self_enabled.iter_mut()) {
            let (Owner::Link(a), Owner::Link(b)) = (
                self.objects[p.a as usize].owner,
                self.objects[p.b as usize].owner,
            ) else {
                continue;
            };
            *enabled = !disabled.contains(&key(a, b));
        }
        self.rebuild_active();
    }

    /// Every pair of distinct links that both have geometry, `(a, b)` with
    /// `a < b` in link order.
    pub fn link_pairs(&self) -> Vec<(usize, usize)> {
        let links = &self.links_with_geometry;
        let mut out = Vec::new();
        for (i, &a) in links.iter().enumerate() {
            for &b in &links[i + 1..] {
                out.push((a.min(b), a.max(b)));
            }
        }
        out
    }

    /// Number of object pairs the queries check for `pairs`.
    pub fn pair_count(&self, pairs: Pairs) -> usize {
        let scene = self.scene_pairs.len();
        match pairs {
            Pairs::All => self.active.len(),
            Pairs::SceneOnly => scene,
            Pairs::SelfOnly => self.active.len() - scene,
        }
    }

    /// Places every object for the model coordinates `q` (length `model.nq()`).
    pub fn update(&self, model: &Model, data: &mut CollisionData, q: &[f64]) {
        forward_kinematics(model, &mut data.tree, q);
        for (o, pose) in self.objects.iter().zip(data.world_from_shape.iter_mut()) {
            if let Some(b) = o.body {
                *pose = shapes::pose(&data.tree.world_from_body[b]) * o.body_from_shape;
            }
        }
    }

    fn range(&self, pairs: Pairs) -> std::ops::Range<usize> {
        let self_count = self.active.len() - self.scene_pairs.len();
        match pairs {
            Pairs::All => 0..self.active.len(),
            Pairs::SelfOnly => 0..self_count,
            Pairs::SceneOnly => self_count..self.active.len(),
        }
    }

    /// A lower bound on the distance between the objects of a pair.
    fn lower_bound(&self, data: &CollisionData, p: ObjectPair) -> f64 {
        let world_bound = |i: u32| {
            let pose = &data.world_from_shape[i as usize];
            match self.objects[i as usize].bound {
                Bound::Sphere { center, radius } => Bound::Sphere {
                    center: pose.transform_point(center),
                    radius,
                },
                Bound::HalfSpace { normal } => Bound::HalfSpace {
                    // The plane's point is the pose origin.
                    normal: pose.rotation * normal,
                },
            }
        };
        let plane_offset =
            |i: u32, normal: Vector| data.world_from_shape[i as usize].translation.dot(normal);
        match (world_bound(p.a), world_bound(p.b)) {
            (
                Bound::Sphere {
                    center: ca,
                    radius: ra,
                },
                Bound::Sphere {
                    center: cb,
                    radius: rb,
                },
            ) => ca.distance(cb) - ra - rb,
            (Bound::Sphere { center, radius }, Bound::HalfSpace { normal }) => {
                center.dot(normal) - plane_offset(p.b, normal) - radius
            }
            (Bound::HalfSpace { normal }, Bound::Sphere { center, radius }) => {
                center.dot(normal) - plane_offset(p.a, normal) - radius
            }
            (Bound::HalfSpace { .. }, Bound::HalfSpace { .. }) => f64::NEG_INFINITY,
        }
    }

    /// True when the pair's bounding boxes (or the shapes themselves where
    /// they are cheap) are proven at least `limit` apart.
    fn proxies_apart(&self, data: &CollisionData, p: ObjectPair, limit: f64) -> bool {
        let (a, b) = (&self.objects[p.a as usize], &self.objects[p.b as usize]);
        if a.proxy.is_none() && b.proxy.is_none() {
            return false;
        }
        fn side<'o>(o: &'o Object, pose: &Pose) -> Option<(Pose, &'o dyn SupportMap)> {
            match &o.proxy {
                Some((shape_from_box, cuboid)) => Some((*pose * *shape_from_box, cuboid)),
                None => Some((*pose, o.support_map()?)),
            }
        }
        let (Some((pa, sa)), Some((pb, sb))) = (
            side(a, &data.world_from_shape[p.a as usize]),
            side(b, &data.world_from_shape[p.b as usize]),
        ) else {
            return false;
        };
        let pos12 = pa.inv_mul(&pb);
        match gjk_closest(&pos12, sa, sb, limit) {
            GJKResult::NoIntersection(_) | GJKResult::Proximity(_) => true,
            GJKResult::ClosestPoints(x, y, _) => x.distance(y) >= limit,
            GJKResult::Intersection => false,
        }
    }

    /// Whether a pair touches or overlaps: GJK for convex pairs, parry's
    /// intersection test otherwise (an unsupported pair counts as touching).
    fn intersects(&self, data: &CollisionData, p: ObjectPair) -> bool {
        let (a, b) = (&self.objects[p.a as usize], &self.objects[p.b as usize]);
        let (pa, pb) = (
            &data.world_from_shape[p.a as usize],
            &data.world_from_shape[p.b as usize],
        );
        if let (Some(sa), Some(sb)) = (a.support_map(), b.support_map()) {
            return match gjk_closest(&pa.inv_mul(pb), sa, sb, 0.0) {
                GJKResult::Intersection => true,
                GJKResult::ClosestPoints(x, y, _) => x.distance(y) <= 0.0,
                GJKResult::NoIntersection(_) | GJKResult::Proximity(_) => false,
            };
        }
        query::intersection_test(pa, &*a.shape, pb, &*b.shape).map_or(true, |r| r.intersecting)
    }

    /// Measures one pair: its signed distance (the gap when apart, minus the
    /// penetration depth when overlapping) and world witness points, or None
    /// when it is proven at least `max_dist` apart.
    ///
    /// Convex pairs go to GJK with `max_dist` as an early exit (parry's
    /// dispatcher is avoided: its cuboid-cuboid distance overestimates the
    /// gap of rotated boxes, 3.189 m for 3.087 m), and to EPA (parry's
    /// `contact`) only when they overlap. Half-spaces and triangle meshes use
    /// parry's `contact`.
    fn measure(&self, data: &CollisionData, p: ObjectPair, max_dist: f64) -> Option<Measured> {
        let (a, b) = (&self.objects[p.a as usize], &self.objects[p.b as usize]);
        let (pa, pb) = (
            &data.world_from_shape[p.a as usize],
            &data.world_from_shape[p.b as usize],
        );
        match (a.shape.as_halfspace(), b.shape.as_halfspace()) {
            (None, Some(h)) => {
                return Self::measure_halfspace(pb, h.normal, a, pa, max_dist).map(|m| Measured {
                    distance: m.distance,
                    point_a: m.point_b,
                    point_b: m.point_a,
                });
            }
            (Some(h), None) => return Self::measure_halfspace(pa, h.normal, b, pb, max_dist),
            _ => {}
        }
        let overlap = || match query::contact(pa, &*a.shape, pb, &*b.shape, 0.0) {
            Ok(Some(c)) => Measured {
                distance: c.dist.min(0.0),
                point_a: c.point1,
                point_b: c.point2,
            },
            // Touching within round-off, or no depth from parry (two
            // triangle meshes): zero, with the shape origins as witnesses.
            _ => Measured {
                distance: 0.0,
                point_a: pa.translation,
                point_b: pb.translation,
            },
        };
        if let (Some(sa), Some(sb)) = (a.support_map(), b.support_map()) {
            return match gjk_closest(&pa.inv_mul(pb), sa, sb, max_dist) {
                GJKResult::ClosestPoints(x, y, _) => {
                    let distance = x.distance(y);
                    (distance < max_dist).then(|| Measured {
                        distance,
                        point_a: pa.transform_point(x),
                        point_b: pa.transform_point(y),
                    })
                }
                GJKResult::Intersection => Some(overlap()),
                GJKResult::NoIntersection(_) | GJKResult::Proximity(_) => None,
            };
        }
        // parry refuses negative predictions; a pair beyond 1000 km is as
        // good as infinitely far.
        let prediction = max_dist.clamp(0.0, 1e6);
        match query::contact(pa, &*a.shape, pb, &*b.shape, prediction) {
            Ok(Some(c)) if c.dist > 0.0 => (c.dist < max_dist).then_some(Measured {
                distance: c.dist,
                point_a: c.point1,
                point_b: c.point2,
            }),
            Ok(Some(_)) => Some(overlap()),
            Ok(None) => None,
            // parry has no contact query for this pair (two triangle
            // meshes): its distance and closest points.
            Err(_) => {
                let d = query::distance(pa, &*a.shape, pb, &*b.shape).map_or(0.0, |d| d.distance);
                if d >= max_dist {
                    return None;
                }
                if d <= 0.0 {
                    return Some(overlap());
                }
                let (x, y) = match query::closest_points(pa, &*a.shape, pb, &*b.shape, max_dist) {
                    Ok(ClosestPoints::WithinMargin(x, y)) => (x, y),
                    _ => (pa.translation, pb.translation),
                };
                Some(Measured {
                    distance: d,
                    point_a: x,
                    point_b: y,
                })
            }
        }
    }

    /// The signed distance from the half-space `p · normal <= 0` (placed at
    /// `world_from_plane`) to `other`: the height above the plane of the
    /// other's deepest point along -normal (its support point, or the
    /// lowest vertex of a triangle mesh, which is the lowest point of its
    /// hull). `point_a` is on the plane, `point_b` on the shape.
    ///
    /// Not parry's `contact`: in parry 0.31 `contact(shape, half-space)`
    /// hands the pose of the half-space in the shape's frame to a function
    /// that wants the inverse (its distance, closest-point and intersection
    /// versions invert it), so a body 2 mm above a floor came out 2 mm deep,
    /// and triangle meshes reach that path from either order.
    fn measure_halfspace(
        world_from_plane: &Pose,
        normal: Vector,
        other: &Object,
        world_from_other: &Pose,
        max_dist: f64,
    ) -> Option<Measured> {
        let plane_from_other = world_from_plane.inv_mul(world_from_other);
        let deepest = if let Some(s) = other.support_map() {
            s.support_point_toward(&plane_from_other, -normal)
        } else if let Some(mesh) = other.shape.as_trimesh() {
            mesh.vertices()
                .iter()
                .map(|v| plane_from_other.transform_point(*v))
                .min_by(|x, y| x.dot(normal).total_cmp(&y.dot(normal)))?
        } else {
            // Every robot and obstacle shape is one of the two above.
            return None;
        };
        let distance = deepest.dot(normal);
        (distance < max_dist).then(|| Measured {
            distance,
            point_a: world_from_plane.transform_point(deepest - normal * distance),
            point_b: world_from_plane.transform_point(deepest),
        })
    }

    fn proximity(&self, p: ObjectPair, m: Measured) -> Proximity {
        let (a, b) = (&self.objects[p.a as usize], &self.objects[p.b as usize]);
        Proximity {
            a: a.owner,
            b: b.owner,
            geometry_a: a.geometry,
            geometry_b: b.geometry,
            distance: m.distance,
            point_a: shapes::from_vector(m.point_a),
            point_b: shapes::from_vector(m.point_b),
        }
    }

    /// Fills `data.candidates` with the pairs of `pairs` whose lower bound
    /// is below `limit`, sorted by lower bound.
    fn candidates(&self, data: &mut CollisionData, pairs: Pairs, limit: f64) {
        let mut candidates = std::mem::take(&mut data.candidates);
        candidates.clear();
        for i in self.range(pairs) {
            let lb = self.lower_bound(data, self.active[i]);
            if lb < limit {
                candidates.push((lb, i as u32));
            }
        }
        candidates.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
        data.candidates = candidates;
    }

    /// The pair at the smallest signed distance after [`update`], or None
    /// when there are no pairs to check.
    ///
    /// [`update`]: CollisionModel::update
    pub fn min_distance(&self, data: &mut CollisionData, pairs: Pairs) -> Option<Proximity> {
        self.candidates(data, pairs, f64::INFINITY);
        let mut best: Option<(Measured, ObjectPair)> = None;
        for &(lb, i) in &data.candidates {
            let limit = best.map_or(f64::INFINITY, |(m, _)| m.distance);
            if lb >= limit {
                break;
            }
            let p = self.active[i as usize];
            // Until a first distance is known there is nothing to prune.
            if limit.is_finite() && self.proxies_apart(data, p, limit) {
                continue;
            }
            // An overlap is measured whatever the limit: keep the deepest.
            if let Some(m) = self.measure(data, p, limit)
                && m.distance < limit
            {
                best = Some((m, p));
            }
        }
        best.map(|(m, p)| self.proximity(p, m))
    }

    /// Whether any checked pair touches or overlaps after [`update`].
    ///
    /// [`update`]: CollisionModel::update
    pub fn in_collision(&self, data: &mut CollisionData, pairs: Pairs) -> bool {
        self.candidates(data, pairs, 1e-12);
        data.candidates.iter().any(|&(_, i)| {
            let p = self.active[i as usize];
            !self.proxies_apart(data, p, 1e-12) && self.intersects(data, p)
        })
    }

    /// Every pair of owners (link-link or link-obstacle) closer than
    /// `margin` (m) after [`update`], the closest object pair of each,
    /// sorted by distance.
    ///
    /// [`update`]: CollisionModel::update
    pub fn within(&self, data: &mut CollisionData, pairs: Pairs, margin: f64) -> Vec<Proximity> {
        self.candidates(data, pairs, margin);
        let mut found: Vec<Proximity> = Vec::new();
        for &(_, i) in &data.candidates {
            let p = self.active[i as usize];
            if self.proxies_apart(data, p, margin) {
                continue;
            }
            let Some(m) = self.measure(data, p, margin) else {
                continue;
            };
            let prox = self.proximity(p, m);
            match found.iter_mut().find(|f| f.a == prox.a && f.b == prox.b) {
                Some(f) if f.distance > m.distance => *f = prox,
                Some(_) => {}
                None => found.push(prox),
            }
        }
        found.sort_by(|x, y| x.distance.total_cmp(&y.distance));
        found
    }

    /// Lowers `closest[k]` to the signed distance of link pair `k` (in
    /// [`link_pairs`] order) after [`update`] where that is smaller, for
    /// every link pair with `wanted[k]`, checked or not: a running minimum
    /// per pair. An object pair is measured only where its bounds allow it
    /// to be closer than its entry, so a minimum kept over many
    /// configurations costs little more than the first.
    ///
    /// [`link_pairs`]: CollisionModel::link_pairs
    /// [`update`]: CollisionModel::update
    pub fn lower_link_pair_distances(
        &self,
        data: &CollisionData,
        wanted: &[bool],
        closest: &mut [f64],
    ) {
        for &p in &self.self_pairs {
            let k = p.link_pair as usize;
            let limit = closest[k];
            if !wanted[k]
                || self.lower_bound(data, p) >= limit
                || (limit.is_finite() && self.proxies_apart(data, p, limit))
            {
                continue;
            }
            if let Some(m) = self.measure(data, p, limit)
                && m.distance < limit
            {
                closest[k] = m.distance;
            }
        }
    }

    /// For each link pair (in [`link_pairs`] order), whether some of its
    /// object pairs is checked.
    ///
    /// [`link_pairs`]: CollisionModel::link_pairs
    pub fn checked_link_pairs(&self) -> Vec<bool> {
        let n = self.links_with_geometry.len();
        let mut out = vec![false; n * n.saturating_sub(1) / 2];
        for (p, &e) in self.self_pairs.iter().zip(&self.self_enabled) {
            out[p.link_pair as usize] |= e;
        }
        out
    }

    /// For each enabled-or-not self pair of links (in [`link_pairs`] order),
    /// whether it touches or overlaps after [`update`]; bounds prune first.
    ///
    /// [`link_pairs`]: CollisionModel::link_pairs
    /// [`update`]: CollisionModel::update
    pub fn colliding_link_pairs(&self, data: &CollisionData, out: &mut [bool]) {
        out.fill(false);
        for &p in &self.self_pairs {
            let pair_index = p.link_pair as usize;
            if out[pair_index]
                || self.lower_bound(data, p) > 0.0
                || self.proxies_apart(data, p, 1e-12)
            {
                continue;
            }
            out[pair_index] = self.intersects(data, p);
        }
    }

    /// The display name of an owner.
    pub fn owner_name<'a>(&'a self, model: &'a Model, owner: Owner) -> &'a str {
        match owner {
            Owner::Link(l) => &model.links[l].name,
            Owner::Obstacle(o) => &self.obstacle_names[o],
        }
    }
}

impl CollisionData {
    /// Buffers for queries of `cm` over `model`.
    pub fn new(model: &Model, cm: &CollisionModel) -> Self {
        Self {
            tree: TreeData::new(model),
            world_from_shape: cm.objects.iter().map(|o| o.body_from_shape).collect(),
            candidates: Vec::with_capacity(cm.active.len()),
        }
    }
}

/// GJK between two convex shapes, shape 2 at `pos12` in shape 1's frame,
/// stopping once they are proven `max_dist` apart; points in shape 1's frame.
fn gjk_closest(pos12: &Pose, a: &dyn SupportMap, b: &dyn SupportMap, max_dist: f64) -> GJKResult {
    let dir = -pos12.translation;
    let dir = if dir.length_squared() > 1e-24 {
        dir.normalize()
    } else {
        Vector::X
    };
    let mut simplex = VoronoiSimplex::new();
    simplex.reset(CsoPoint::from_shapes(pos12, a, b, dir));
    gjk::closest_points(pos12, a, b, max_dist, true, &mut simplex)
}

fn proxy_of(shape: &SharedShape) -> Option<(Pose, Cuboid)> {
    if shape.as_convex_polyhedron().is_none() && shape.as_trimesh().is_none() {
        return None;
    }
    let aabb = shape.compute_local_aabb();
    Some((
        Pose::from_translation(aabb.center()),
        Cuboid::new(aabb.half_extents()),
    ))
}

fn bound_of(shape: &SharedShape) -> Bound {
    if let Some(h) = shape.as_halfspace() {
        return Bound::HalfSpace { normal: h.normal };
    }
    let s = shape.compute_local_bounding_sphere();
    Bound::Sphere {
        center: s.center,
        radius: s.radius,
    }
}
