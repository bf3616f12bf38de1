//! The ISO 9283 test cube and its five poses.
//!
//! The cube is the largest axis-aligned cube found on a lattice over the
//! workspace's bounding box whose lattice points all lie inside the convex
//! hull of the sampled workspace and are reached by IK with the tool held at
//! one fixed orientation; its edge is then grown about its centre by
//! bisection (up to two lattice steps), checking the cube's 27 points of a
//! 3 x 3 x 3 lattice and P2..P5 each time. P1 is the centre; P2..P5 lie on
//! the diagonals of the plane C1-C2-C7-C8 (corners (-,-,-), (+,+,-),
//! (+,+,+), (-,-,+) of the cube), at 10 % of the diagonal from the corners,
//! as ISO 9283:1998 clause 6.2 places them.
//!
//! IK runs with a restart cap and no effective time budget, so the cube
//! does not depend on the machine's speed. Not here: page layout, figures.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use rayon::prelude::*;

use super::model::{IsoCube, IsoPose};
use crate::dynamics::{self, Dynamics, DynamicsData, DynamicsOptions, Payload};
use crate::kinematics::ik::{IkOptions, IkSolver};
use crate::kinematics::{Chain, ChainData};
use crate::model::{Model, Transform};
use crate::workspace::{Hull, Point, Workspace};

/// IK restarts per target after the first attempt.
pub const IK_MAX_RESTARTS: usize = 6;

/// Grow steps of the edge bisection.
const BISECTION_STEPS: usize = 6;

/// What the cube is computed with.
#[derive(Debug, Clone)]
pub struct CubeOptions {
    pub orientation_rpy_rad: [f64; 3],
    pub lattice_cells: u32,
    pub payload_kg: f64,
    pub payload_com_m: [f64; 3],
    pub seed: u64,
}

fn ik_options() -> IkOptions {
    IkOptions {
        position_tolerance: 1e-6,
        rotation_tolerance: 1e-6,
        max_restarts: IK_MAX_RESTARTS,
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
    let r = solver.solve(&target(rotation, p), seed_q, seed, &ik_options());
    r.converged.then_some(r.q)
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

/// The 27 points of the 3 x 3 x 3 lattice on the cube plus P2..P5.
fn check_points(centre: &Point, edge: f64) -> Vec<Point> {
    let h = 0.5 * edge;
    let mut points = Vec::with_capacity(31);
    for i in -1..=1 {
        for j in -1..=1 {
            for k in -1..=1 {
                points.push(centre + Vector3::new(i as f64, j as f64, k as f64) * h);
            }
        }
    }
    points.extend_from_slice(&iso_points(centre, edge)[1..]);
    points
}

/// Whether every point is inside the hull and reached; IK starts from the
/// solution of the nearest reached lattice point.
fn all_reached(
    chain: &Chain,
    hull: &Hull,
    lattice: &Lattice,
    rotation: &Rotation3<f64>,
    points: &[Point],
    seed: u64,
) -> bool {
    points.iter().all(|p| hull.contains(p))
        && points.par_iter().enumerate().all(|(i, p)| {
            let mut solver = IkSolver::new(chain);
            reach(
                &mut solver,
                rotation,
                p,
                lattice.nearest(p),
                seed ^ i as u64,
            )
            .is_some()
        })
}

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
    fn nearest(&self, p: &Point) -> &[f64] {
        let mut best: Option<(f64, &[f64])> = None;
        for (at, q) in &self.solutions {
            let d = (at - p).norm_squared();
            if best.is_none_or(|b| d < b.0) {
                best = Some((d, q));
            }
        }
        best.map_or(&[], |b| b.1)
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
    ws: &Workspace,
    hull: &Hull,
    rotation: &Rotation3<f64>,
    options: &CubeOptions,
) -> Lattice {
    let (lo, hi) = (ws.reach.bbox_min_m, ws.reach.bbox_max_m);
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
        .filter(|(_, p)| hull.contains(p))
        .collect();
    let midpoint = chain.midpoint();
    let reached: Vec<(usize, Point, Option<Vec<f64>>)> = points
        .par_iter()
        .map_init(
            || IkSolver::new(chain),
            |solver, &(n, p)| {
                let seed = options.seed.wrapping_add(n as u64);
                (n, p, reach(solver, rotation, &p, &midpoint, seed))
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

/// The largest all-reached sub-cube: (lower corner indices, points per edge).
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

/// The ISO cube of `chain` inside `ws`, with P1..P5 evaluated.
pub fn cube(model: &Model, chain: &Chain, ws: &Workspace, options: &CubeOptions) -> IsoCube {
    let [roll, pitch, yaw] = options.orientation_rpy_rad;
    let rotation = Rotation3::from_euler_angles(roll, pitch, yaw);
    let q = UnitQuaternion::from_rotation_matrix(&rotation);
    let mut out = IsoCube {
        orientation_rpy_rad: options.orientation_rpy_rad,
        orientation_quat_xyzw: [q.i, q.j, q.k, q.w],
        lattice_step_m: 0.0,
        lattice_tested: 0,
        lattice_reached: 0,
        centre_m: None,
        edge_m: None,
        payload_kg: options.payload_kg,
        payload_com_m: options.payload_com_m,
        poses: Vec::new(),
    };
    let hull = &ws.hull;
    if hull.dimension < 3 {
        return out;
    }
    let l = lattice(chain, ws, hull, &rotation, options);
    out.lattice_step_m = l.step;
    out.lattice_tested = l.tested;
    out.lattice_reached = l.reached.iter().filter(|&&r| r).count();
    let Some((corner, points)) = largest_cube(&l).filter(|&(_, s)| s >= 2) else {
        return out;
    };
    let edge = (points - 1) as f64 * l.step;
    let centre = l.point(corner[0], corner[1], corner[2]) + Vector3::repeat(0.5 * edge);
    // The lattice cube passed at its lattice points; P2..P5 are not lattice
    // points, so shrink until they pass too, then grow by bisection.
    let pass = |e: f64| {
        all_reached(
            chain,
            hull,
            &l,
            &rotation,
            &check_points(&centre, e),
            options.seed,
        )
    };
    let (mut good, mut bad) = (edge, edge + 2.0 * l.step);
    while !pass(good) {
        good -= 0.25 * l.step;
        if good < 0.5 * l.step {
            return out;
        }
        bad = good + 0.25 * l.step;
    }
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (good + bad);
        if pass(mid) {
            good = mid;
        } else {
            bad = mid;
        }
    }
    out.centre_m = Some([centre.x, centre.y, centre.z]);
    out.edge_m = Some(good);
    out.poses = poses(model, chain, &rotation, &centre, good, &l, options);
    out
}

fn poses(
    model: &Model,
    chain: &Chain,
    rotation: &Rotation3<f64>,
    centre: &Point,
    edge: f64,
    lattice: &Lattice,
    options: &CubeOptions,
) -> Vec<IsoPose> {
    let payload = (options.payload_kg > 0.0).then(|| Payload {
        link: chain.tip_link,
        mass: options.payload_kg,
        com: Vector3::from(options.payload_com_m),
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
    let mut solver = IkSolver::new(chain);
    let mut chain_data = ChainData::new(chain);
    let mut jacobian = nalgebra::Matrix6xX::zeros(chain.dof());
    let names = chain.coordinate_names(model);
    let mut out = Vec::new();
    // The same starts and restart seeds as the accepting check: P1 is its
    // point 13 (the centre of the 3 x 3 x 3 lattice), P2..P5 its 27..30.
    for (k, (p, i)) in iso_points(centre, edge)
        .iter()
        .zip([13u64, 27, 28, 29, 30])
        .enumerate()
    {
        let target = target(rotation, p);
        let r = solver.solve(&target, lattice.nearest(p), options.seed ^ i, &ik_options());
        chain.jacobian(&mut chain_data, &r.q, &mut jacobian);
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
                let m = (r.q[i] - chain.lower[i]).min(chain.upper[i] - r.q[i]) / range;
                (i, m)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let gravity = match (&dynamics, dyn_data.as_mut()) {
            (Some(d), Some(data)) => {
                let q_model = model_q(model, chain, &r.q);
                let tau = d.gravity(data, &q_model).to_vec();
                dynamics::margins(model, &tau).binding
            }
            _ => None,
        };
        out.push(IsoPose {
            name: format!("P{}", k + 1),
            position_m: [p.x, p.y, p.z],
            q: r.q.clone(),
            ik_position_error_m: r.position_error_m,
            ik_rotation_error_rad: r.rotation_error_rad,
            min_singular_value: sigma,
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
    let mut full: Vec<f64> = model
        .coordinates
        .iter()
        .map(|&j| {
            model.joints[j]
                .limits
                .filter(|l| l.lower <= l.upper)
                .map_or(0.0, |l| 0.0f64.max(l.lower).min(l.upper))
        })
        .collect();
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
