//! The ISO 9283 test cube and its five poses (ISO 9283:1998, clause 6.8).
//!
//! Placement, in order of preference: the template's centre and edge (the
//! part of the workspace with the greatest anticipated use, which only the
//! user knows); else the largest axis-aligned cube in the template's search
//! box; else the largest one above the mounting plane. A search runs on a
//! lattice over the box (or the workspace's bounding box) of its own fixed
//! workspace sampling ([`SEARCH_SAMPLES`] at seed [`SEARCH_SEED`]), and
//! every IK search uses fixed seeds, so the cube does not move with
//! `--seed` or `--samples`. Lattice points count when they are inside that
//! hull, above the mounting plane and reached by IK with the TCP at the
//! template orientation; the largest all-reached sub-cube is then checked
//! on its 27 points of a 3 x 3 x 3 lattice, shrunk and grown by bisection
//! (up to two lattice steps).
//!
//! P1 is the centre; P2..P5 lie on the diagonals of the plane C1-C2-C7-C8
//! (corners (-,-,-), (+,+,-), (+,+,+), (-,-,+)), at 10 % of the diagonal
//! from the corners. The five poses share one IK branch: P1 is solved
//! nearest the reference configuration (the template's, else mid-range),
//! and P2..P5 are reached from P1's solution by following the straight TCP
//! line to each in short steps, IK seeded by the previous step, no joint
//! jumping. A cube whose poses cannot be reached that way is shrunk.
//!
//! IK ends on its restart cap ([`IK_MAX_RESTARTS`]), never on time, so the
//! cube does not depend on the machine's speed or load. Not here: page layout, figures.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use super::model::{IsoCube, IsoPose};
use super::template::Mounting;
use crate::collision::{CollisionData, CollisionModel, Owner, Pairs};
use crate::dynamics::{self, Dynamics, DynamicsData, DynamicsOptions, Payload};
use crate::kinematics::ik::{IkOptions, IkSolver};
use crate::kinematics::{Chain, ChainData};
use crate::model::{Coordinate, Model, Transform};
use crate::rng::Rng;
use crate::workspace::{self, Hull, Point};

/// IK restarts per target after the first attempt.
pub const IK_MAX_RESTARTS: usize = 6;

/// The search's own workspace sampling: fixed, so the cube is the same
/// whatever `--seed` and `--samples` the report runs with.
pub const SEARCH_SAMPLES: u64 = 50_000;
/// Seed of that sampling.
pub const SEARCH_SEED: u64 = 0;

/// Seed of every IK restart stream of the cube.
const IK_SEED: u64 = 9283;

/// Grow steps of the edge bisection.
const BISECTION_STEPS: usize = 6;

/// Longest TCP step when following a line from P1, m, and the largest joint
/// change per step that is not a branch flip, rad or m.
const FOLLOW_STEP_M: f64 = 0.01;
const FLIP_STEP: f64 = 0.25;

/// Extra P1 starts besides the reference (and the nearest lattice point's
/// solution): the converged solution nearest the reference wins.
const P1_STARTS: usize = 24;

/// What the cube is computed with. `chain` ends at the TCP.
#[derive(Debug, Clone)]
pub struct CubeOptions {
    /// TCP roll, pitch, yaw held over the cube, base frame, rad (fixed axes).
    pub orientation_rpy_rad: [f64; 3],
    /// Lattice cells along the longest side of the search box.
    pub lattice_cells: u32,
    /// Test load on the tip link: kg and centre of mass in the tip frame.
    pub payload: Option<(f64, [f64; 3])>,
    /// The template's centre and edge, base frame, m.
    pub given: Option<([f64; 3], f64)>,
    /// The template's search box, base frame, m.
    pub search_box: Option<([f64; 3], [f64; 3])>,
    /// The mounting plane.
    pub mounting: Mounting,
    /// In chain order, rad or m.
    pub reference_q: Vec<f64>,
    /// Where `reference_q` comes from, in words.
    pub reference_source: String,
}

fn ik_options(max_restarts: usize) -> IkOptions {
    IkOptions {
        position_tolerance: 1e-6,
        rotation_tolerance: 1e-6,
        max_restarts,
        ..IkOptions::default()
    }
}

fn target(rotation: &Rotation3<f64>, p: &Point) -> Transform {
    Transform::from_parts(nalgebra::Translation3::from(*p), *rotation)
}

/// Tries to reach `p` at `rotation`: from `seed_q`, then restarts.
fn reach(
    solver: &mut IkSolver<'_>,
    rotation: &Rotation3<f64>,
    p: &Point,
    seed_q: &[f64],
    seed: u64,
) -> Option<Vec<f64>> {
    let r = solver.solve(
        &target(rotation, p),
        seed_q,
        seed,
        &ik_options(IK_MAX_RESTARTS),
    );
    r.converged.then_some(r.q)
}

/// Joint-space distance, continuous joints wrapped.
fn joint_distance(chain: &Chain, a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .enumerate()
        .map(|(k, (x, y))| {
            let d = x - y;
            let d = if chain.bounded[k] {
                d
            } else {
                crate::kinematics::ik::wrap_angle(d)
            };
            d * d
        })
        .sum::<f64>()
        .sqrt()
}

/// Largest |a - b| over the joints, rad or m.
fn largest_change(a: &[f64], b: &[f64]) -> (usize, f64) {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .enumerate()
        .fold((0, 0.0), |m, (k, d)| if d > m.1 { (k, d) } else { m })
}

/// P1 at `p`: the converged solution nearest the reference among starts
/// at the reference, at `hint` and at fixed random configurations.
fn solve_p1(
    chain: &Chain,
    rotation: &Rotation3<f64>,
    p: &Point,
    reference: &[f64],
    hint: Option<&[f64]>,
) -> Option<Vec<f64>> {
    let mut solver = IkSolver::new(chain);
    let mut rng = Rng::new(IK_SEED);
    let mut starts: Vec<Vec<f64>> = vec![reference.to_vec()];
    starts.extend(hint.map(<[f64]>::to_vec));
    starts.extend((0..P1_STARTS).map(|_| chain.random_q(&mut rng)));
    starts
        .iter()
        .filter_map(|start| {
            let r = solver.solve(&target(rotation, p), start, IK_SEED, &ik_options(0));
            r.converged.then_some(r.q)
        })
        .min_by(|a, b| {
            joint_distance(chain, a, reference).total_cmp(&joint_distance(chain, b, reference))
        })
}

/// Follows the straight TCP line from `from` (reached at `q`) to `to` in
/// steps of at most [`FOLLOW_STEP_M`], each IK seeded by the previous step
/// without restarts; None when a step fails or a joint jumps.
fn follow(
    solver: &mut IkSolver<'_>,
    rotation: &Rotation3<f64>,
    from: &Point,
    to: &Point,
    q: &[f64],
) -> Option<Vec<f64>> {
    let steps = ((to - from).norm() / FOLLOW_STEP_M).ceil().max(1.0) as usize;
    let mut q = q.to_vec();
    for i in 1..=steps {
        let p = from.lerp(to, i as f64 / steps as f64);
        let r = solver.solve(&target(rotation, &p), &q, IK_SEED, &ik_options(0));
        if !r.converged || largest_change(&r.q, &q).1 > FLIP_STEP {
            return None;
        }
        q = r.q;
    }
    Some(q)
}

/// P1..P5 of a cube of `edge` centred at `centre`.
pub fn iso_points(centre: &Point, edge: f64) -> [Point; 5] {
    let h = 0.5 * edge;
    let corner = |x: f64, y: f64, z: f64| centre + Vector3::new(x * h, y * h, z * h);
    let (c1, c2, c7, c8) = (
        corner(-1.0, -1.0, -1.0),
        corner(1.0, 1.0, -1.0),
        corner(1.0, 1.0, 1.0),
        corner(-1.0, -1.0, 1.0),
    );
    let near = |from: Point, to: Point| from + 0.1 * (to - from);
    [
        *centre,
        near(c1, c7),
        near(c2, c8),
        near(c7, c1),
        near(c8, c2),
    ]
}

/// The 27 points of the 3 x 3 x 3 lattice on the cube.
fn lattice_points(centre: &Point, edge: f64) -> Vec<Point> {
    let h = 0.5 * edge;
    let mut points = Vec::with_capacity(27);
    for i in -1..=1 {
        for j in -1..=1 {
            for k in -1..=1 {
                points.push(centre + Vector3::new(i as f64, j as f64, k as f64) * h);
            }
        }
    }
    points
}

/// Lowest corner of the cube above the mounting plane, m.
fn clearance(mounting: &Mounting, centre: &Point, edge: f64) -> f64 {
    lattice_points(centre, edge)
        .iter()
        .map(|p| mounting.height(p))
        .fold(f64::INFINITY, f64::min)
}

/// What one check of a cube found: P2..P5 on P1's branch (None: not all).
struct Check {
    branch: Option<[Vec<f64>; 4]>,
}

/// The search's lattice of reached points.
struct Lattice {
    origin: Point,
    step: f64,
    dims: [usize; 3],
    reached: Vec<bool>,
    /// The reached points and their IK solutions, in index order.
    solutions: Vec<(Point, Vec<f64>)>,
    tested: usize,
}

impl Lattice {
    /// The IK solution of the reached lattice point nearest to `p` (the
    /// first in index order among equals).
    fn nearest(&self, p: &Point) -> Option<&[f64]> {
        let mut best: Option<(f64, &[f64])> = None;
        for (at, q) in &self.solutions {
            let d = (at - p).norm_squared();
            if best.is_none_or(|b| d < b.0) {
                best = Some((d, q));
            }
        }
        best.map(|b| b.1)
    }

    fn point(&self, i: usize, j: usize, k: usize) -> Point {
        self.origin + Vector3::new(i as f64, j as f64, k as f64) * self.step
    }

    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        (i * self.dims[1] + j) * self.dims[2] + k
    }
}

fn lattice(
    chain: &Chain,
    hull: &Hull,
    (lo, hi): (Point, Point),
    rotation: &Rotation3<f64>,
    options: &CubeOptions,
) -> Lattice {
    let extent = hi - lo;
    let step = extent.max() / f64::from(options.lattice_cells);
    let dims = [0, 1, 2].map(|a| (extent[a] / step).floor() as usize + 1);
    // Centre the lattice in the box.
    let used = Vector3::new(
        (dims[0] - 1) as f64,
        (dims[1] - 1) as f64,
        (dims[2] - 1) as f64,
    ) * step;
    let origin = lo + 0.5 * (extent - used);
    let mut lattice = Lattice {
        origin,
        step,
        dims,
        reached: Vec::new(),
        solutions: Vec::new(),
        tested: 0,
    };
    let points: Vec<(usize, Point)> = (0..dims[0] * dims[1] * dims[2])
        .map(|n| {
            let (i, j, k) = (
                n / (dims[1] * dims[2]),
                (n / dims[2]) % dims[1],
                n % dims[2],
            );
            (n, lattice.point(i, j, k))
        })
        .filter(|(_, p)| hull.contains(p) && options.mounting.height(p) >= 0.0)
        .collect();
    let reached: Vec<(usize, Point, Option<Vec<f64>>)> = points
        .par_iter()
        .map_init(
            || IkSolver::new(chain),
            |solver, &(n, p)| {
                let seed = IK_SEED.wrapping_add(n as u64);
                (
                    n,
                    p,
                    reach(solver, rotation, &p, &options.reference_q, seed),
                )
            },
        )
        .collect();
    lattice.tested = points.len();
    lattice.reached = vec![false; dims[0] * dims[1] * dims[2]];
    for (n, p, q) in reached {
        if let Some(q) = q {
            lattice.reached[n] = true;
            lattice.solutions.push((p, q));
        }
    }
    lattice
}

/// The largest all-reached sub-cube: (lower corner indices, points per
/// edge); among equal sizes the one whose centre is nearest the centroid of
/// the reached points.
fn largest_cube(l: &Lattice) -> Option<([usize; 3], usize)> {
    let [nx, ny, nz] = l.dims;
    let mut size = vec![0usize; nx * ny * nz];
    let reached: Vec<Point> = (0..nx * ny * nz)
        .filter(|&n| l.reached[n])
        .map(|n| l.point(n / (ny * nz), (n / nz) % ny, n % nz))
        .collect();
    let centroid = reached.iter().sum::<Vector3<f64>>() / reached.len().max(1) as f64;
    let mut best: Option<([usize; 3], usize, f64)> = None;
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                let n = l.index(i, j, k);
                if !l.reached[n] {
                    continue;
                }
                let s = if i == 0 || j == 0 || k == 0 {
                    1
                } else {
                    1 + [
                        l.index(i - 1, j, k),
                        l.index(i, j - 1, k),
                        l.index(i, j, k - 1),
                        l.index(i - 1, j - 1, k),
                        l.index(i - 1, j, k - 1),
                        l.index(i, j - 1, k - 1),
                        l.index(i - 1, j - 1, k - 1),
                    ]
                    .iter()
                    .map(|&m| size[m])
                    .min()
                    .unwrap_or(0)
                };
                size[n] = s;
                let corner = [i + 1 - s, j + 1 - s, k + 1 - s];
                let centre = (l.point(corner[0], corner[1], corner[2]) + l.point(i, j, k)) / 2.0;
                let d = (centre - centroid).norm();
                let better = match best {
                    None => true,
                    Some((_, bs, bd)) => s > bs || (s == bs && d < bd),
                };
                if better {
                    best = Some((corner, s, d));
                }
            }
        }
    }
    best.map(|(c, s, _)| (c, s))
}

/// The cube's placement and P1, found before the edge is settled.
struct Placement {
    centre: Point,
    /// The edge to start from, and the grow and shrink step, m.
    edge: f64,
    step: f64,
    /// The search hull (None: the template placed the cube).
    hull: Option<Hull>,
    lattice: Option<Lattice>,
}

/// The ISO cube of `chain` (ending at the TCP), with P1..P5 evaluated.
pub fn cube(
    model: &Model,
    chain: &Chain,
    options: &CubeOptions,
    collision: Option<&CollisionModel>,
) -> IsoCube {
    let [roll, pitch, yaw] = options.orientation_rpy_rad;
    let rotation = Rotation3::from_euler_angles(roll, pitch, yaw);
    let q = UnitQuaternion::from_rotation_matrix(&rotation);
    let mut out = IsoCube {
        orientation_rpy_rad: options.orientation_rpy_rad,
        orientation_quat_xyzw: [q.i, q.j, q.k, q.w],
        placement: String::new(),
        search_samples: 0,
        search_seed: SEARCH_SEED,
        reference_q: options.reference_q.clone(),
        reference_source: options.reference_source.clone(),
        branch: String::new(),
        mounting_clearance_m: None,
        lattice_step_m: 0.0,
        lattice_tested: 0,
        lattice_reached: 0,
        centre_m: None,
        edge_m: None,
        payload_kg: options.payload.map_or(0.0, |p| p.0),
        payload_com_m: options.payload.map_or([0.0; 3], |p| p.1),
        poses: Vec::new(),
    };
    let placement = match options.given {
        Some((centre, edge)) => {
            out.placement = "the template's centre and edge (cube.centre_m, cube.edge_m)".into();
            Placement {
                centre: Point::from(centre),
                edge,
                step: 0.0,
                hull: None,
                lattice: None,
            }
        }
        None => {
            out.search_samples = SEARCH_SAMPLES;
            match search(chain, &rotation, options, &mut out) {
                Some(p) => p,
                None => return out,
            }
        }
    };
    let centre = placement.centre;
    let hint = placement.lattice.as_ref().and_then(|l| l.nearest(&centre));
    let p1 = solve_p1(chain, &rotation, &centre, &options.reference_q, hint);
    let check = |edge: f64| -> Check {
        let Some(p1) = &p1 else {
            return Check { branch: None };
        };
        let lattice = lattice_points(&centre, edge);
        let points = iso_points(&centre, edge);
        let inside = |p: &Point| placement.hull.as_ref().is_none_or(|h| h.contains(p));
        if placement.hull.is_some()
            && !(lattice.iter().chain(&points).all(inside)
                && clearance(&options.mounting, &centre, edge) >= 0.0)
        {
            return Check { branch: None };
        }
        let lattice_ok = placement.lattice.is_none()
            || lattice.par_iter().enumerate().all(|(i, p)| {
                let mut solver = IkSolver::new(chain);
                reach(&mut solver, &rotation, p, p1, IK_SEED ^ i as u64).is_some()
            });
        if !lattice_ok {
            return Check { branch: None };
        }
        let followed: Vec<Option<Vec<f64>>> = points[1..]
            .par_iter()
            .map(|p| follow(&mut IkSolver::new(chain), &rotation, &centre, p, p1))
            .collect();
        let branch: Option<[Vec<f64>; 4]> = followed
            .into_iter()
            .collect::<Option<Vec<_>>>()
            .and_then(|v| v.try_into().ok());
        // A searched cube is one whose poses the robot can take: none in
        // collision (a given cube keeps its place; its colliding poses are
        // reported unreached).
        let free = |rest: &[Vec<f64>; 4]| {
            collision.is_none_or(|cm| {
                let mut data = CollisionData::new(model, cm);
                std::iter::once(p1)
                    .chain(rest)
                    .all(|q| overlaps(model, chain, cm, &mut data, q).is_none())
            })
        };
        Check {
            branch: branch.filter(|rest| placement.lattice.is_none() || free(rest)),
        }
    };
    let edge = if placement.lattice.is_some() {
        // Shrink in quarter steps until the cube passes, then grow by
        // bisection up to two lattice steps larger.
        let step = placement.step;
        let (mut good, mut bad) = (placement.edge, placement.edge + 2.0 * step);
        let mut found = check(good).branch.is_some();
        while !found {
            good -= 0.25 * step;
            if good < 0.5 * step {
                break;
            }
            bad = good + 0.25 * step;
            found = check(good).branch.is_some();
        }
        if !found {
            out.branch = "P1..P5 could not be reached on one IK branch at any edge".into();
            return out;
        }
        for _ in 0..BISECTION_STEPS {
            let mid = 0.5 * (good + bad);
            if check(mid).branch.is_some() {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    } else {
        placement.edge
    };
    let found = check(edge);
    out.centre_m = Some([centre.x, centre.y, centre.z]);
    out.edge_m = Some(edge);
    out.mounting_clearance_m = Some(clearance(&options.mounting, &centre, edge));
    let names = chain.coordinate_names(model);
    let solutions: Vec<Option<Vec<f64>>> = match (&p1, found.branch) {
        (Some(p1), Some(rest)) => {
            let (k, change) = rest
                .iter()
                .map(|q| largest_change(q, p1))
                .fold((0, 0.0), |m, c| if c.1 > m.1 { c } else { m });
            out.branch = format!(
                "P1 solved nearest the reference configuration ({}); P2..P5 reached from P1's \
                 solution along straight TCP lines in steps of at most {:.0} mm, IK seeded by the \
                 previous step, no joint moving more than {FLIP_STEP} rad in a step: one IK \
                 branch. Largest joint change from P1: {change:.3} ({})",
                options.reference_source,
                FOLLOW_STEP_M * 1e3,
                names.get(k).copied().unwrap_or("-")
            );
            std::iter::once(Some(p1.clone()))
                .chain(rest.into_iter().map(Some))
                .collect()
        }
        (Some(p1), None) => {
            out.branch = "P1 is reached, but not all of P2..P5 on its IK branch (the template's \
                          cube does not fit the robot at this orientation)"
                .into();
            std::iter::once(Some(p1.clone()))
                .chain(std::iter::repeat_n(None, 4))
                .collect()
        }
        (None, _) => {
            out.branch = "P1 is not reached at the TCP orientation".into();
            vec![None; 5]
        }
    };
    out.poses = poses(model, chain, &rotation, &centre, edge, &solutions, options);
    if let Some(cm) = collision {
        let mut data = CollisionData::new(model, cm);
        for pose in out.poses.iter_mut() {
            let Some(q) = pose.q.as_ref() else { continue };
            if let Some(hits) = overlaps(model, chain, cm, &mut data, q) {
                *pose = unreached(pose.name.clone(), pose.position_m, Some(hits));
            }
        }
    }
    out
}

/// The overlaps (self and scene) of the chain at `q`, in words; None when
/// nothing touches.
fn overlaps(
    model: &Model,
    chain: &Chain,
    cm: &CollisionModel,
    data: &mut CollisionData,
    q: &[f64],
) -> Option<String> {
    cm.update(model, data, &model_q(model, chain, q));
    let mut hits = cm.within(data, Pairs::All, 0.0);
    hits.retain(|h| {
        let link = |o: Owner| match o {
            Owner::Link(l) => l,
            Owner::Obstacle(_) => model.root_link,
        };
        moved_by_chain(model, chain, link(h.a), link(h.b))
    });
    if hits.is_empty() {
        return None;
    }
    let pairs: Vec<String> = hits
        .iter()
        .map(|h| {
            format!(
                "{} - {} overlap {} mm",
                cm.owner_name(model, h.a),
                cm.owner_name(model, h.b),
                crate::units::fixed(-1e3 * h.distance, 1)
            )
        })
        .collect();
    Some(pairs.join(", "))
}

/// Whether the chain's joints move link `a` relative to link `b` (an
/// obstacle counts as the root link). Two links whose relative pose only
/// joints outside the chain set (two gripper fingers, closed at rest; a
/// base on the floor) touch or not whatever the pose: that is the model's
/// rest state, not the pose's.
fn moved_by_chain(model: &Model, chain: &Chain, a: usize, b: usize) -> bool {
    let to_root = |mut link: usize| {
        let mut joints = Vec::new();
        while let Some(j) = model.parent_joint[link] {
            joints.push(j);
            link = model.joints[j].parent_link;
        }
        joints
    };
    let (pa, pb) = (to_root(a), to_root(b));
    let in_chain = |j: usize| match model.joints[j].coordinate {
        Coordinate::Independent(c) | Coordinate::Mimic { leader: c, .. } => {
            chain.coordinates.contains(&c)
        }
        Coordinate::None => false,
    };
    let between = pa.iter().filter(|j| !pb.contains(j));
    between
        .chain(pb.iter().filter(|j| !pa.contains(j)))
        .any(|&j| in_chain(j))
}

/// A pose not reached (no IK solution on the branch, or one in collision):
/// no numbers, they would describe a configuration the robot does not take.
fn unreached(name: String, position_m: [f64; 3], collision: Option<String>) -> IsoPose {
    IsoPose {
        name,
        position_m,
        reached: false,
        collision,
        q: None,
        joint_change_from_p1: None,
        ik_position_error_m: None,
        ik_rotation_error_rad: None,
        min_singular_value: None,
        joint_limit_margin: None,
        joint_limit_joint: None,
        gravity_torque_ratio: None,
        gravity_torque_joint: None,
    }
}

/// Searches the largest cube (template box, or above the mounting plane).
fn search(
    chain: &Chain,
    rotation: &Rotation3<f64>,
    options: &CubeOptions,
    out: &mut IsoCube,
) -> Option<Placement> {
    let ws_options = workspace::Options {
        samples: SEARCH_SAMPLES,
        seed: SEARCH_SEED,
        voxel_edge_m: 0.05,
        dexterity_samples: 64,
        ..workspace::Options::default()
    };
    let ws = workspace::analyse(chain, &ws_options, &mut workspace::Silent).ok()?;
    if ws.hull.dimension < 3 {
        out.placement = "none: the workspace is flat".into();
        return None;
    }
    let (mut lo, mut hi) = (ws.reach.bbox_min_m, ws.reach.bbox_max_m);
    out.placement = match options.search_box {
        Some((a, b)) => {
            lo = lo.sup(&Point::from(a));
            hi = hi.inf(&Point::from(b));
            "the largest cube in the template's search box (cube.search_min_m, cube.search_max_m)"
                .into()
        }
        None => "the largest cube above the mounting plane (no centre, edge or search box in the \
                 template)"
            .into(),
    };
    if (0..3).any(|i| hi[i] <= lo[i]) {
        out.placement = format!("none: {} is outside the workspace", out.placement);
        return None;
    }
    let l = lattice(chain, &ws.hull, (lo, hi), rotation, options);
    out.lattice_step_m = l.step;
    out.lattice_tested = l.tested;
    out.lattice_reached = l.reached.iter().filter(|&&r| r).count();
    let Some((corner, points)) = largest_cube(&l).filter(|&(_, s)| s >= 2) else {
        out.placement = format!(
            "none: no two adjacent lattice points are reached at this orientation ({})",
            out.placement
        );
        return None;
    };
    let edge = (points - 1) as f64 * l.step;
    Some(Placement {
        centre: l.point(corner[0], corner[1], corner[2]) + Vector3::repeat(0.5 * edge),
        edge,
        step: l.step,
        hull: Some(ws.hull),
        lattice: Some(l),
    })
}

fn poses(
    model: &Model,
    chain: &Chain,
    rotation: &Rotation3<f64>,
    centre: &Point,
    edge: f64,
    solutions: &[Option<Vec<f64>>],
    options: &CubeOptions,
) -> Vec<IsoPose> {
    let payload = options.payload.map(|(mass, com)| Payload {
        link: chain.tip_link,
        mass,
        com: Vector3::from(com),
        inertia: nalgebra::Matrix3::zeros(),
    });
    let dynamics = Dynamics::new(
        model,
        &DynamicsOptions {
            payload,
            ..DynamicsOptions::default()
        },
    )
    .ok();
    let mut dyn_data = dynamics.as_ref().map(DynamicsData::new);
    let mut chain_data = ChainData::new(chain);
    let mut jacobian = nalgebra::Matrix6xX::zeros(chain.dof());
    let names = chain.coordinate_names(model);
    let p1 = solutions[0].clone();
    let mut out = Vec::new();
    for (k, (p, q)) in iso_points(centre, edge).iter().zip(solutions).enumerate() {
        let name = format!("P{}", k + 1);
        let Some(q) = q else {
            out.push(unreached(name, [p.x, p.y, p.z], None));
            continue;
        };
        let pose = chain.forward(q);
        let position_error_m = (pose.translation.vector - p).norm();
        let rotation_error_rad =
            crate::kinematics::rotation_angle((pose.rotation.inverse() * rotation).matrix());
        chain.jacobian(&mut chain_data, q, &mut jacobian);
        let sigma = jacobian
            .clone()
            .svd(false, false)
            .singular_values
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let limit = (0..chain.dof())
            .filter(|&i| chain.bounded[i] && chain.upper[i] > chain.lower[i])
            .map(|i| {
                let range = chain.upper[i] - chain.lower[i];
                let m = (q[i] - chain.lower[i]).min(chain.upper[i] - q[i]) / range;
                (i, m)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let gravity = match (&dynamics, dyn_data.as_mut()) {
            (Some(d), Some(data)) => {
                let q_model = model_q(model, chain, q);
                let tau = d.gravity(data, &q_model).to_vec();
                dynamics::margins(model, &tau).binding
            }
            _ => None,
        };
        out.push(IsoPose {
            name,
            position_m: [p.x, p.y, p.z],
            reached: true,
            collision: None,
            joint_change_from_p1: p1.as_ref().map(|p1| largest_change(q, p1).1),
            q: Some(q.clone()),
            ik_position_error_m: Some(position_error_m),
            ik_rotation_error_rad: Some(rotation_error_rad),
            min_singular_value: Some(sigma),
            joint_limit_margin: limit.map(|l| l.1),
            joint_limit_joint: limit.map(|l| names[l.0].to_string()),
            gravity_torque_ratio: gravity.map(|g| g.1),
            gravity_torque_joint: gravity
                .map(|g| model.joints[model.coordinates[g.0]].name.clone()),
        });
    }
    out
}

/// A model configuration with the chain at `q` and every other coordinate
/// at 0 moved into its limits.
fn model_q(model: &Model, chain: &Chain, q: &[f64]) -> Vec<f64> {
    let mut full = crate::plan::rest_configuration(model);
    for (k, &c) in chain.coordinates.iter().enumerate() {
        full[c] = q[k];
    }
    full
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_points_sit_at_ten_percent_of_the_diagonals() {
        let c = Point::new(1.0, 2.0, 3.0);
        let p = iso_points(&c, 1.0);
        assert_eq!(p[0], c);
        // P2 is 10 % of the space diagonal (sqrt 3) from corner C1.
        let c1 = c - Vector3::repeat(0.5);
        assert!(((p[1] - c1).norm() - 0.1 * 3f64.sqrt()).abs() < 1e-12);
        // P2..P5 are symmetric about the centre.
        assert!((p[1] + p[3] - 2.0 * c).norm() < 1e-12);
        assert!((p[2] + p[4] - 2.0 * c).norm() < 1e-12);
        assert!((p[2] - (c + Vector3::new(0.4, 0.4, -0.4))).norm() < 1e-12);
    }
}
