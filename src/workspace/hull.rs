//! The convex hull of a point set, of whatever dimension the set has, and
//! the filter that tells which new points could still change it.
//!
//! Owns the one boundary with parry (glam vectors): points cross it in
//! `solid_hull` and nowhere else. A set that spans 3D goes to parry's
//! `try_convex_hull` after an affine map to unit extents along its principal
//! axes (a hull is affine-invariant, and parry's own flatness test is
//! relative, so a thin but solid workspace is not mistaken for a flat one).
//! A flat set (a planar arm) gets a 2D hull in its plane, a collinear set a
//! segment. What the hull means for the robot is decided in `super`.
//!
//! The hull is also the one point-in-hull test of the crate
//! ([`Hull::contains`], over its outward half-spaces [`Hull::half_spaces`]),
//! and [`convex_hull_2d`] the one 2-D hull (the report's outlines use it).

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector2, Vector3};

/// A position in the chain's base frame, m.
pub type Point = Vector3<f64>;

/// Extents below this fraction of the largest one count as zero: the set is
/// flat (or collinear) up to rounding in forward kinematics.
const FLAT_TOLERANCE: f64 = 1e-9;

/// Why a hull could not be computed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum HullError {
    /// The point set is empty.
    #[error("no points to take the hull of")]
    Empty,
    /// A point has a NaN or infinite coordinate.
    #[error(
        "a sampled position is not finite (NaN or infinite): check the chain's origins and limits"
    )]
    NotFinite,
    /// parry's convex hull returned an error.
    #[error("parry's convex hull failed on {points} points: {message}")]
    Parry {
        /// Points given to parry.
        points: usize,
        /// parry's error, formatted.
        message: String,
    },
    /// parry's hull failed our closedness and orientation check.
    #[error("parry's convex hull of {points} points is not a closed outward surface ({problem})")]
    NotClosed {
        /// Points given to parry.
        points: usize,
        /// What is wrong with the surface.
        problem: &'static str,
    },
}

/// The convex hull of a point set.
#[derive(Debug, Clone)]
pub struct Hull {
    /// Affine dimension of the set: 0 a point, 1 a segment, 2 a flat
    /// polygon, 3 a solid.
    pub dimension: u8,
    /// Hull vertices, a subset of the input points, m.
    pub vertices: Vec<Point>,
    /// Triangles over `vertices`, counter-clockwise seen from outside (their
    /// right-hand normal points out). Dimension 3: a closed surface.
    /// Dimension 2: the polygon as a two-sided sheet, the front fan (normal
    /// `plane_normal`) then the back fan, so every edge still has exactly two
    /// triangles. Empty below dimension 2.
    pub triangles: Vec<[u32; 3]>,
    /// Enclosed volume, m³ (0 below dimension 3).
    pub volume_m3: f64,
    /// Dimension 3: surface area. Dimension 2: the polygon's area (one
    /// side). Below: 0. m².
    pub area_m2: f64,
    /// Dimension 2: the unit normal of the polygon's plane (its front side).
    pub plane_normal: Option<Vector3<f64>>,
    /// The largest extent of the set along its principal axes, m.
    pub diameter_m: f64,
    /// Dimension 3: one outward half-space `n . p <= d` per triangle (unit
    /// `n`, from the triangles' outward winding). Empty below dimension 3.
    planes: Vec<(Vector3<f64>, f64)>,
}

/// Principal axes of a point set (columns, by decreasing spread), its mean
/// and its extent (max - min) along each axis.
struct Frame {
    mean: Point,
    axes: Matrix3<f64>,
    extents: [f64; 3],
}

impl Frame {
    fn of(points: &[Point]) -> Self {
        let n = points.len() as f64;
        let mean = points.iter().sum::<Point>() / n;
        let mut cov = Matrix3::zeros();
        for p in points {
            let d = p - mean;
            cov += d * d.transpose();
        }
        let eig = (cov / n).symmetric_eigen();
        let mut order = [0usize, 1, 2];
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let mut axes =
            Matrix3::from_columns(&order.map(|k| eig.eigenvectors.column(k).into_owned()));
        // A right-handed frame, so the polygon normal and the solid's
        // orientation follow from it without sign cases.
        if axes.determinant() < 0.0 {
            axes.set_column(2, &(-axes.column(2)));
        }
        let mut extents = [0.0; 3];
        for (k, extent) in extents.iter_mut().enumerate() {
            let axis = axes.column(k);
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    let t = axis.dot(&(p - mean));
                    (lo.min(t), hi.max(t))
                });
            *extent = hi - lo;
        }
        Self {
            mean,
            axes,
            extents,
        }
    }

    fn dimension(&self) -> u8 {
        let tol = FLAT_TOLERANCE * self.extents[0];
        if self.extents[0] <= f64::MIN_POSITIVE {
            0
        } else {
            self.extents[1..].iter().take_while(|&&e| e > tol).count() as u8 + 1
        }
    }
}

impl Hull {
    /// The convex hull of `points` (m, any frame).
    pub fn of(points: &[Point]) -> Result<Self, HullError> {
        if points.is_empty() {
            return Err(HullError::Empty);
        }
        if points.iter().any(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(HullError::NotFinite);
        }
        let frame = Frame::of(points);
        let diameter_m = frame.extents[0];
        let base = Hull {
            dimension: 0,
            vertices: vec![points[0]],
            triangles: Vec::new(),
            volume_m3: 0.0,
            area_m2: 0.0,
            plane_normal: None,
            diameter_m,
            planes: Vec::new(),
        };
        match frame.dimension() {
            0 => Ok(base),
            1 => {
                let axis = frame.axes.column(0).into_owned();
                let key = |p: &&Point| axis.dot(p);
                let lo = points.iter().min_by(|a, b| key(a).total_cmp(&key(b)));
                let hi = points.iter().max_by(|a, b| key(a).total_cmp(&key(b)));
                Ok(Hull {
                    dimension: 1,
                    vertices: lo.into_iter().chain(hi).copied().collect(),
                    ..base
                })
            }
            2 => Ok(planar_hull(points, &frame)),
            _ => solid_hull(points, &frame),
        }
    }
}

impl Hull {
    /// The outward half-spaces `n . p <= d` of a solid hull (unit `n`, one
    /// per triangle; empty below dimension 3).
    pub fn half_spaces(&self) -> &[(Vector3<f64>, f64)] {
        &self.planes
    }

    /// How far outside a face a point may be and still count as inside, m:
    /// rounding in the hull's own vertices, relative to its size.
    pub fn tolerance_m(&self) -> f64 {
        FLAT_TOLERANCE * self.diameter_m.max(1e-3)
    }

    /// Whether `p` (same frame as the hull, m) is inside a solid hull or on
    /// its boundary, within [`Hull::tolerance_m`]. A hull below dimension 3
    /// has no inside: false.
    pub fn contains(&self, p: &Point) -> bool {
        let tolerance = self.tolerance_m();
        !self.planes.is_empty() && self.planes.iter().all(|(n, d)| n.dot(p) <= d + tolerance)
    }
}

/// The 2D hull of a flat set, in the plane of its two principal axes.
fn planar_hull(points: &[Point], frame: &Frame) -> Hull {
    let e0 = frame.axes.column(0).into_owned();
    let mut e1 = frame.axes.column(1).into_owned();
    // The normal's sign is arbitrary in the eigenvectors: make its largest
    // component positive (a planar arm in XY reports +z).
    let normal = e0.cross(&e1);
    if normal[normal.iamax()] < 0.0 {
        e1 = -e1;
    }
    let uv: Vec<Vector2<f64>> = points
        .iter()
        .map(|p| {
            let d = p - frame.mean;
            Vector2::new(e0.dot(&d), e1.dot(&d))
        })
        .collect();
    let ring = convex_hull_2d(&uv);
    let vertices: Vec<Point> = ring.iter().map(|&i| points[i]).collect();
    let area_m2 = polygon_area(&ring.iter().map(|&i| uv[i]).collect::<Vec<_>>());
    let n = vertices.len() as u32;
    let mut triangles = Vec::with_capacity(2 * vertices.len());
    // Front fan from vertex 0, back fan from the last vertex: the two fans
    // share no diagonal, so every edge belongs to exactly two triangles.
    for i in 1..n.saturating_sub(1) {
        triangles.push([0, i, i + 1]);
    }
    for i in 0..n.saturating_sub(2) {
        triangles.push([n - 1, i + 1, i]);
    }
    Hull {
        dimension: 2,
        vertices,
        triangles,
        volume_m3: 0.0,
        area_m2,
        // `+ 0.0` turns -0.0 into 0.0 for the reports.
        plane_normal: Some(e0.cross(&e1).normalize().map(|v| v + 0.0)),
        diameter_m: frame.extents[0],
        planes: Vec::new(),
    }
}

/// The 2-D convex hull of `uv` by Andrew's monotone chain: indices of the
/// hull vertices, counter-clockwise, collinear and repeated points dropped.
pub fn convex_hull_2d(uv: &[Vector2<f64>]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..uv.len()).collect();
    order.sort_by(|&a, &b| {
        uv[a]
            .x
            .total_cmp(&uv[b].x)
            .then(uv[a].y.total_cmp(&uv[b].y))
    });
    order.dedup_by(|a, b| uv[*a] == uv[*b]);
    if order.len() < 3 {
        return order;
    }
    let cross = |o: usize, a: usize, b: usize| {
        let (oa, ob) = (uv[a] - uv[o], uv[b] - uv[o]);
        oa.x * ob.y - oa.y * ob.x
    };
    let half = |sweep: &mut dyn Iterator<Item = usize>| {
        let mut chain: Vec<usize> = Vec::new();
        for i in sweep {
            while chain.len() >= 2
                && cross(chain[chain.len() - 2], chain[chain.len() - 1], i) <= 0.0
            {
                chain.pop();
            }
            chain.push(i);
        }
        // The last point of each half is the first of the other.
        chain.pop();
        chain
    };
    let mut ring = half(&mut order.iter().copied());
    ring.extend(half(&mut order.iter().rev().copied()));
    ring
}

fn polygon_area(ring: &[Vector2<f64>]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.x * b.y - a.y * b.x
        })
        .sum::<f64>()
        * 0.5
}

/// The 3D hull through parry, on the points mapped to unit extents along
/// their principal axes; vertices come back as the original points.
fn solid_hull(points: &[Point], frame: &Frame) -> Result<Hull, HullError> {
    use parry3d_f64::math::Vector3 as GVec;

    let scale = frame.extents.map(|e| 1.0 / e);
    let to_unit = |p: &Point| {
        let local = frame.axes.tr_mul(&(p - frame.mean));
        GVec::new(local.x * scale[0], local.y * scale[1], local.z * scale[2])
    };
    let mapped: Vec<GVec> = points.iter().map(to_unit).collect();
    // parry returns copies of its input points: their bits find the originals.
    let bits = |v: &GVec| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    let index: HashMap<[u64; 3], usize> = mapped
        .iter()
        .enumerate()
        .map(|(i, v)| (bits(v), i))
        .collect();
    let (hull_points, mut triangles) = parry3d_f64::transformation::try_convex_hull(&mapped)
        .map_err(|e| HullError::Parry {
            points: points.len(),
            message: format!("{e:?}"),
        })?;
    let not_closed = |problem| HullError::NotClosed {
        points: points.len(),
        problem,
    };
    let vertices: Vec<Point> = hull_points
        .iter()
        .map(|v| index.get(&bits(v)).map(|&i| points[i]))
        .collect::<Option<_>>()
        .ok_or(not_closed("a vertex is not an input point"))?;
    if triangles.len() < 4
        || triangles
            .iter()
            .flatten()
            .any(|&i| i as usize >= vertices.len())
    {
        return Err(not_closed("too few triangles or a bad index"));
    }
    check_closed(&triangles).ok_or(not_closed("an edge is not shared by exactly two triangles"))?;
    let centre = vertices.iter().sum::<Point>() / vertices.len() as f64;
    let signed = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| vertices[i as usize] - centre);
        a.dot(&b.cross(&c)) / 6.0
    };
    let mut volume_m3: f64 = triangles.iter().map(signed).sum();
    if volume_m3 < 0.0 {
        for t in &mut triangles {
            t.swap(1, 2);
        }
        volume_m3 = -volume_m3;
    }
    if triangles.iter().any(|t| signed(t) < -1e-12 * volume_m3) {
        return Err(not_closed("a triangle faces inwards"));
    }
    let area_m2 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            (b - a).cross(&(c - a)).norm() * 0.5
        })
        .sum();
    let planes = triangles
        .iter()
        .filter_map(|t| {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let n = (b - a).cross(&(c - a));
            let len = n.norm();
            (len > 0.0).then(|| {
                let n = n / len;
                (n, n.dot(&a))
            })
        })
        .collect();
    Ok(Hull {
        dimension: 3,
        vertices,
        triangles,
        volume_m3,
        area_m2,
        plane_normal: None,
        diameter_m: frame.extents[0],
        planes,
    })
}

/// Some(()) when every directed edge appears once and its reverse once.
fn check_closed(triangles: &[[u32; 3]]) -> Option<()> {
    let mut edges: HashMap<(u32, u32), u32> = HashMap::with_capacity(triangles.len() * 3);
    for t in triangles {
        for k in 0..3 {
            *edges.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    edges
        .iter()
        .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
        .then_some(())
}

/// Which new points could still change a hull: everything else is inside it
/// by more than a rounding margin and can be dropped without changing the
/// hull of all points.
#[derive(Debug, Clone)]
pub enum Filter {
    /// No hull yet: keep every point.
    KeepAll,
    /// A single point: keep what is not that point.
    Point {
        /// The hull's one point, m.
        at: Point,
        /// Margin, m.
        tol: f64,
    },
    /// A segment from `from` along the unit `dir` for `length`.
    Segment {
        /// Segment start, m.
        from: Point,
        /// Unit direction.
        dir: Vector3<f64>,
        /// Segment length, m.
        length: f64,
        /// Margin, m.
        tol: f64,
    },
    /// A convex polygon in a plane.
    Polygon(PolygonFilter),
    /// A convex solid.
    Solid(CubeMap),
}

impl Filter {
    /// The filter of `hull`, with a margin of 1e-9 of its diameter.
    pub fn new(hull: &Hull) -> Self {
        // Points within `tol` of the boundary are kept: a hull of a superset
        // of the true hull vertices is still the same hull.
        let tol = FLAT_TOLERANCE * hull.diameter_m.max(f64::MIN_POSITIVE);
        match hull.dimension {
            // A degenerate polygon or segment (rounding at the flatness
            // threshold) falls back to keeping everything: never wrong.
            2 if hull.vertices.len() < 3 => Filter::KeepAll,
            2 => Filter::Polygon(PolygonFilter::new(hull, tol)),
            1 => {
                let (a, b) = (hull.vertices[0], hull.vertices[hull.vertices.len() - 1]);
                let length = (b - a).norm();
                if length > tol {
                    Filter::Segment {
                        from: a,
                        dir: (b - a) / length,
                        length,
                        tol,
                    }
                } else {
                    Filter::KeepAll
                }
            }
            0 => Filter::Point {
                at: hull.vertices[0],
                tol,
            },
            _ => Filter::Solid(CubeMap::new(hull, tol)),
        }
    }

    /// Whether `p` may lie outside the hull (or on it, within the margin).
    #[inline]
    pub fn keep(&self, p: &Point) -> bool {
        match self {
            Filter::KeepAll => true,
            Filter::Point { at, tol } => (p - at).norm() > *tol,
            Filter::Segment {
                from,
                dir,
                length,
                tol,
            } => {
                let d = p - from;
                let t = d.dot(dir);
                t <= *tol || t >= length - tol || (d - dir * t).norm() > *tol
            }
            Filter::Polygon(f) => f.keep(p),
            Filter::Solid(f) => f.keep(p),
        }
    }
}

/// A flat convex polygon: a point is dropped when it is in the plane and
/// inside every edge by the margin.
#[derive(Debug, Clone)]
pub struct PolygonFilter {
    origin: Point,
    e0: Vector3<f64>,
    e1: Vector3<f64>,
    normal: Vector3<f64>,
    /// Inward unit normal `n` and offset `d` of each edge: inside is
    /// `n . uv >= d`.
    edges: Vec<(Vector2<f64>, f64)>,
    /// Points of the plane closer than `inner_radius` to `centre` (in plane
    /// coordinates) are inside without looking at the edges.
    centre: Vector2<f64>,
    inner_radius: f64,
    tol: f64,
}

impl PolygonFilter {
    fn new(hull: &Hull, tol: f64) -> Self {
        let front = hull.vertices.len();
        let origin = hull.vertices[0];
        let normal = hull.plane_normal.unwrap_or_else(Vector3::z);
        let e0 = (hull.vertices[1 % front] - origin).normalize();
        let e1 = normal.cross(&e0);
        let uv: Vec<Vector2<f64>> = hull
            .vertices
            .iter()
            .map(|p| Vector2::new(e0.dot(&(p - origin)), e1.dot(&(p - origin))))
            .collect();
        let edges: Vec<(Vector2<f64>, f64)> = (0..front)
            .map(|i| {
                let (a, b) = (uv[i], uv[(i + 1) % front]);
                let t = (b - a).normalize();
                let n = Vector2::new(-t.y, t.x);
                (n, n.dot(&a))
            })
            .collect();
        let centre = uv.iter().sum::<Vector2<f64>>() / front as f64;
        let inner_radius = edges
            .iter()
            .map(|(n, d)| n.dot(&centre) - d)
            .fold(f64::INFINITY, f64::min);
        Self {
            origin,
            e0,
            e1,
            normal,
            edges,
            centre,
            inner_radius: (inner_radius - tol).max(0.0),
            tol,
        }
    }

    fn keep(&self, p: &Point) -> bool {
        let d = p - self.origin;
        if self.normal.dot(&d).abs() > self.tol {
            return true;
        }
        let uv = Vector2::new(self.e0.dot(&d), self.e1.dot(&d));
        if (uv - self.centre).norm_squared() < self.inner_radius * self.inner_radius {
            return false;
        }
        self.edges
            .iter()
            .any(|(n, off)| n.dot(&uv) - off < self.tol)
    }
}

/// A convex solid seen from an interior centre through a cube map of
/// directions: each cell lists the hull faces that rays through it can
/// leave by, and the distance within which every such ray is still inside.
///
/// Why this is exact: the hull is star-shaped from `centre`, so the ray from
/// `centre` through `p` leaves it through one face `f`, and `p` is inside
/// iff it is on the inner side of `f`'s plane. The cell of that ray lists
/// `f` (face lists are conservative), so testing the listed faces decides.
#[derive(Debug, Clone)]
pub struct CubeMap {
    centre: Point,
    /// Cells per side of each of the 6 cube faces.
    side: usize,
    /// Per face: outward unit normal and offset, inside is `n . x <= d`.
    planes: Vec<[f64; 4]>,
    cell_start: Vec<u32>,
    cell_faces: Vec<u32>,
    /// Squared distance from `centre` below which a point in the cell is
    /// inside by the margin.
    cell_inner_r2: Vec<f64>,
    tol: f64,
}

/// Cube face `k` looks along +axis (k even) or -axis (k odd) of axis k / 2;
/// its two in-face coordinates are these axes, in this order.
const FACE_AXES: [(usize, usize); 3] = [(1, 2), (2, 0), (0, 1)];

impl CubeMap {
    fn new(hull: &Hull, tol: f64) -> Self {
        let centre = hull.vertices.iter().sum::<Point>() / hull.vertices.len() as f64;
        let planes: Vec<[f64; 4]> = hull
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| hull.vertices[i as usize]);
                let n = (b - a).cross(&(c - a)).normalize();
                [n.x, n.y, n.z, n.dot(&a)]
            })
            .collect();
        let side = ((planes.len() as f64 / 6.0).sqrt().ceil() as usize).clamp(1, 96);
        let cells = 6 * side * side;
        // (cell, face) pairs, then grouped by cell.
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (f, t) in hull.triangles.iter().enumerate() {
            let dirs = t.map(|i| hull.vertices[i as usize] - centre);
            for k in 0..6 {
                let Some((lo, hi)) = face_window(&dirs, k) else {
                    continue;
                };
                let to_cell = |x: f64| {
                    ((((x + 1.0) * 0.5 * side as f64).floor()).max(0.0) as usize).min(side - 1)
                };
                for i in to_cell(lo[0])..=to_cell(hi[0]) {
                    for j in to_cell(lo[1])..=to_cell(hi[1]) {
                        pairs.push(((k * side * side + i * side + j) as u32, f as u32));
                    }
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut cell_start = vec![0u32; cells + 1];
        for &(cell, _) in &pairs {
            cell_start[cell as usize + 1] += 1;
        }
        for c in 0..cells {
            cell_start[c + 1] += cell_start[c];
        }
        let cell_faces: Vec<u32> = pairs.iter().map(|&(_, f)| f).collect();
        let cell_inner_r2 = (0..cells)
            .map(|c| {
                let faces = &cell_faces[cell_start[c] as usize..cell_start[c + 1] as usize];
                let r = faces
                    .iter()
                    .map(|&f| {
                        let p = &planes[f as usize];
                        p[3] - (p[0] * centre.x + p[1] * centre.y + p[2] * centre.z)
                    })
                    .fold(f64::INFINITY, f64::min);
                let r = r - tol;
                if r.is_finite() && r > 0.0 { r * r } else { 0.0 }
            })
            .collect();
        Self {
            centre,
            side,
            planes,
            cell_start,
            cell_faces,
            cell_inner_r2,
            tol,
        }
    }

    #[inline]
    fn cell(&self, u: &Vector3<f64>) -> usize {
        let a = u.map(f64::abs);
        let axis = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let k = 2 * axis + usize::from(u[axis] < 0.0);
        let (ia, ib) = FACE_AXES[axis];
        let w = a[axis];
        let s = self.side as f64;
        let to_cell = |x: f64| (((x / w + 1.0) * 0.5 * s) as usize).min(self.side - 1);
        k * self.side * self.side + to_cell(u[ia]) * self.side + to_cell(u[ib])
    }

    #[inline]
    fn keep(&self, p: &Point) -> bool {
        let u = p - self.centre;
        let r2 = u.norm_squared();
        if r2 == 0.0 {
            return false;
        }
        let cell = self.cell(&u);
        if r2 < self.cell_inner_r2[cell] {
            return false;
        }
        let faces =
            &self.cell_faces[self.cell_start[cell] as usize..self.cell_start[cell + 1] as usize];
        faces.iter().any(|&f| {
            let q = &self.planes[f as usize];
            q[0] * p.x + q[1] * p.y + q[2] * p.z - q[3] > -self.tol
        }) || faces.is_empty()
    }
}

/// The window, in cube face `k`'s coordinates, that rays through the
/// triangle `dirs` (vertices relative to the centre) cover there, if any.
///
/// The triangle is clipped to face `k`'s pyramid (slightly widened, so
/// rounding cannot lose a ray on a pyramid edge); the clipped polygon's
/// central projection onto the face is its image, and its bounding box,
/// widened by a rounding margin, the window.
fn face_window(dirs: &[Point; 3], k: usize) -> Option<([f64; 2], [f64; 2])> {
    let (axis, sign) = (k / 2, if k.is_multiple_of(2) { 1.0 } else { -1.0 });
    let (ia, ib) = FACE_AXES[axis];
    let widen = 1.0 + 1e-9;
    let mut polygon: Vec<Point> = dirs.to_vec();
    for (other, side) in [(ia, 1.0), (ia, -1.0), (ib, 1.0), (ib, -1.0)] {
        // Inside the pyramid: widen * sign * x[axis] - side * x[other] >= 0.
        let inside = |x: &Point| widen * sign * x[axis] - side * x[other];
        let mut clipped = Vec::with_capacity(polygon.len() + 1);
        for (i, a) in polygon.iter().enumerate() {
            let b = &polygon[(i + 1) % polygon.len()];
            let (da, db) = (inside(a), inside(b));
            if da >= 0.0 {
                clipped.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                clipped.push(a + (b - a) * (da / (da - db)));
            }
        }
        polygon = clipped;
        if polygon.is_empty() {
            return None;
        }
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for x in &polygon {
        let w = sign * x[axis];
        if w <= 0.0 {
            // Only the apex of the pyramid has w = 0, and the centre is
            // strictly inside the hull, off every face's plane.
            return Some(([-1.0; 2], [1.0; 2]));
        }
        for (c, other) in [ia, ib].into_iter().enumerate() {
            let t = x[other] / w;
            lo[c] = lo[c].min(t - 1e-9);
            hi[c] = hi[c].max(t + 1e-9);
        }
    }
    Some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn ball(n: usize, seed: u64) -> Vec<Point> {
        let mut rng = Rng::new(seed);
        let mut out = Vec::new();
        while out.len() < n {
            let p = Point::new(
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-0.5, 0.5),
            );
            if p.x * p.x + p.y * p.y + 4.0 * p.z * p.z <= 1.0 {
                out.push(p);
            }
        }
        out
    }

    #[test]
    fn filter_drops_only_points_inside_the_hull() {
        let points = ball(20_000, 3);
        let hull = Hull::of(&points[..2000]).unwrap();
        assert_eq!(hull.dimension, 3);
        let filter = Filter::new(&hull);
        let planes: Vec<(Point, f64)> = hull
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| hull.vertices[i as usize]);
                let n = (b - a).cross(&(c - a)).normalize();
                (n, n.dot(&a))
            })
            .collect();
        let mut dropped = 0;
        for p in &points {
            let outside = planes.iter().any(|(n, d)| n.dot(p) > *d);
            if !filter.keep(p) {
                dropped += 1;
                assert!(!outside, "dropped a point outside the hull: {p:?}");
            }
        }
        assert!(
            dropped > points.len() * 8 / 10,
            "the filter drops too little: {dropped}"
        );
    }

    #[test]
    fn hull_of_candidates_equals_hull_of_all_points() {
        let points = ball(30_000, 5);
        let all = Hull::of(&points).unwrap();
        let first = Hull::of(&points[..1000]).unwrap();
        let filter = Filter::new(&first);
        let mut candidates = first.vertices.clone();
        candidates.extend(points[1000..].iter().filter(|p| filter.keep(p)));
        assert!(candidates.len() < points.len() / 4);
        let filtered = Hull::of(&candidates).unwrap();
        let key = |p: &Point| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
        let mut a: Vec<_> = all.vertices.iter().map(key).collect();
        let mut b: Vec<_> = filtered.vertices.iter().map(key).collect();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b);
        assert!((all.volume_m3 - filtered.volume_m3).abs() <= 1e-12 * all.volume_m3);
    }

    #[test]
    fn flat_and_collinear_sets_get_their_own_hulls() {
        let square: Vec<Point> = [
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.5),
            (0.2, 0.7),
        ]
        .iter()
        .map(|&(x, y)| Point::new(x, y, 0.25))
        .collect();
        let hull = Hull::of(&square).unwrap();
        assert_eq!(hull.dimension, 2);
        assert_eq!(hull.vertices.len(), 4);
        assert!((hull.area_m2 - 1.0).abs() < 1e-12);
        assert_eq!(hull.triangles.len(), 4);
        let filter = Filter::new(&hull);
        assert!(!filter.keep(&Point::new(0.3, 0.6, 0.25)));
        assert!(filter.keep(&Point::new(0.3, 0.6, 0.26)));
        assert!(filter.keep(&Point::new(1.1, 0.6, 0.25)));
        assert!(filter.keep(&Point::new(1.0, 0.6, 0.25)));

        let line: Vec<Point> = (0..5)
            .map(|i| Point::new(i as f64, 2.0 * i as f64, 0.0))
            .collect();
        let hull = Hull::of(&line).unwrap();
        assert_eq!(hull.dimension, 1);
        let filter = Filter::new(&hull);
        assert!(!filter.keep(&Point::new(1.5, 3.0, 0.0)));
        assert!(filter.keep(&Point::new(5.0, 10.0, 0.0)));

        let hull = Hull::of(&[Point::new(1.0, 2.0, 3.0); 3]).unwrap();
        assert_eq!(hull.dimension, 0);
        assert!(matches!(Hull::of(&[]), Err(HullError::Empty)));
        assert!(matches!(
            Hull::of(&[Point::new(f64::NAN, 0.0, 0.0)]),
            Err(HullError::NotFinite)
        ));
    }
}
