//! Clearance repair for redundant arms: moves the path away from the
//! closest obstacle in the null space of the tip task, so the tip path stays
//! where it was (e.g. the elbow swings away from a post while the tool keeps
//! its line).
//!
//! Each piece is sampled into knots (every 0.02 of the path parameter, at
//! least 50 per piece). A knot closer than the target clearance climbs the
//! distance gradient (central differences of the minimum distance),
//! projected on the null space N = I − J⁺J of the 6 x n tip Jacobian, in
//! steps of at most 0.05 rad, each followed by an IK correction back to the
//! knot's original tip pose. The displacements are spread to neighbouring
//! knots with a raised-cosine window (so the joint path stays smooth), the
//! knots are projected onto their tip poses again, and the piece becomes the
//! spline through them.

use nalgebra::{DVector, Matrix6, Matrix6xX};

use super::path::{Path, PathPoint, Spline};
use crate::collision::{CollisionData, CollisionModel, Pairs};
use crate::kinematics::ik::{IkOptions, IkSolver};
use crate::kinematics::{Chain, ChainData};
use crate::model::{Model, Transform};

/// Extra clearance the repair aims at above the safety margin, m.
pub const BUFFER_M: f64 = 0.005;
const KNOT_STEP: f64 = 0.02;
const MIN_KNOTS: usize = 50;
const MAX_ITERATIONS: usize = 60;
const MAX_STEP: f64 = 0.05;
/// Half-width of the smoothing window, in knots.
const WINDOW: usize = 8;

struct Probe<'a> {
    model: &'a Model,
    chain: &'a Chain,
    cm: &'a CollisionModel,
    data: CollisionData,
    q_full: Vec<f64>,
}

impl Probe<'_> {
    fn distance(&mut self, q: &[f64]) -> f64 {
        for (k, &c) in self.chain.coordinates.iter().enumerate() {
            self.q_full[c] = q[k];
        }
        self.cm.update(self.model, &mut self.data, &self.q_full);
        self.cm
            .min_distance(&mut self.data, Pairs::All)
            .map_or(f64::INFINITY, |p| p.distance)
    }

    fn gradient(&mut self, q: &[f64]) -> DVector<f64> {
        let h = 1e-4;
        let mut g = DVector::zeros(q.len());
        let mut x = q.to_vec();
        for j in 0..q.len() {
            x[j] = q[j] + h;
            let plus = self.distance(&x);
            x[j] = q[j] - h;
            let minus = self.distance(&x);
            x[j] = q[j];
            g[j] = (plus - minus) / (2.0 * h);
        }
        g
    }
}

fn ik_options() -> IkOptions {
    IkOptions {
        position_tolerance: 1e-7,
        rotation_tolerance: 1e-7,
        max_restarts: 0,
        max_iterations: 50,
        null_space_gain: 0.0,
        ..IkOptions::default()
    }
}

/// Null-space direction of `g` at `q`: (I − J⁺J) g with a damped
/// pseudo-inverse.
fn null_space(chain: &Chain, cd: &mut ChainData, q: &[f64], g: &DVector<f64>) -> DVector<f64> {
    let n = q.len();
    let mut j = Matrix6xX::zeros(n);
    chain.jacobian(cd, q, &mut j);
    let jjt: Matrix6<f64> = &j * j.transpose() + Matrix6::identity() * 1e-9;
    let Some(inv) = jjt.try_inverse() else {
        return DVector::zeros(n);
    };
    let jg = &j * g;
    let correction: DVector<f64> = j.transpose() * (inv * jg);
    g - correction
}

/// Rounds of knot repair and smoothing.
const ROUNDS: usize = 4;

/// Climbs the distance gradient in the null space from `q` (whose tip pose
/// is `pose`) until the distance reaches `target`, or stays above `margin`
/// without improving. False when it ends below `margin`.
#[allow(clippy::too_many_arguments)]
fn climb(
    probe: &mut Probe,
    chain: &Chain,
    cd: &mut ChainData,
    solver: &mut IkSolver,
    pose: &Transform,
    q: &mut Vec<f64>,
    margin: f64,
    target: f64,
) -> bool {
    let mut d = probe.distance(q);
    let mut step = MAX_STEP;
    for _ in 0..MAX_ITERATIONS {
        if d >= target {
            break;
        }
        let g = probe.gradient(q);
        let dir = null_space(chain, cd, q, &g);
        let norm = dir.norm().max(1e-300);
        // Backtracking: a step must increase the distance (the closest
        // pair can change, and the null space may not help the new one).
        let mut improved = false;
        while step >= 1e-3 {
            let mut trial = q.clone();
            for (qj, dj) in trial.iter_mut().zip(dir.iter()) {
                *qj += step * dj / norm;
            }
            let trial = solver.solve(pose, &trial, 0, &ik_options()).q;
            let dt = probe.distance(&trial);
            if dt > d {
                *q = trial;
                d = dt;
                improved = true;
                break;
            }
            step *= 0.5;
        }
        if !improved {
            // A stationary point of the distance along the null space (the
            // obstacle straight "above" the self-motion): try both ways
            // along it with growing steps.
            match probe_both_ways(probe, chain, cd, solver, pose, q, d) {
                Some((better, db)) => {
                    *q = better;
                    d = db;
                    step = MAX_STEP;
                }
                None => break,
            }
        }
        step = (step * 2.0).min(MAX_STEP);
    }
    d >= margin
}

/// The best of ±step along a null-space direction, steps 0.05 to 0.4 rad,
/// if it is farther than `d`.
fn probe_both_ways(
    probe: &mut Probe,
    chain: &Chain,
    cd: &mut ChainData,
    solver: &mut IkSolver,
    pose: &Transform,
    q: &[f64],
    d: f64,
) -> Option<(Vec<f64>, f64)> {
    let n = q.len();
    // The null-space projection of the coordinate axis it keeps most of.
    let dir = (0..n)
        .map(|k| {
            let mut e = DVector::zeros(n);
            e[k] = 1.0;
            null_space(chain, cd, q, &e)
        })
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))?;
    let norm = dir.norm();
    if norm < 1e-6 {
        return None;
    }
    let mut best: Option<(Vec<f64>, f64)> = None;
    for step in [0.05, 0.1, 0.2, 0.4] {
        for sign in [1.0, -1.0] {
            let trial: Vec<f64> = q
                .iter()
                .zip(dir.iter())
                .map(|(qj, dj)| qj + sign * step * dj / norm)
                .collect();
            let trial = solver.solve(pose, &trial, 0, &ik_options()).q;
            let dt = probe.distance(&trial);
            if dt > best.as_ref().map_or(d, |b| b.1) {
                best = Some((trial, dt));
            }
        }
    }
    best
}

/// Spreads the displacements `moved - knots` of the touched knots to their
/// neighbours (weighted mean of the nearby displacements, scaled by the
/// nearest one's raised-cosine weight) and projects every changed knot back
/// onto its tip pose.
fn spread(
    knots: &[Vec<f64>],
    moved: &[Vec<f64>],
    touched: &[bool],
    poses: &[Transform],
    solver: &mut IkSolver,
) -> Vec<Vec<f64>> {
    let n = knots.len();
    let weight = |a: usize, b: usize| {
        let d = a.abs_diff(b);
        0.5 * (1.0 + (std::f64::consts::PI * d as f64 / (WINDOW + 1) as f64).cos())
    };
    let mut out = knots.to_vec();
    for k in 0..n {
        let (mut sum_w, mut max_w) = (0.0, 0.0f64);
        let mut acc = vec![0.0; knots[k].len()];
        for r in k.saturating_sub(WINDOW)..(k + WINDOW + 1).min(n) {
            if !touched[r] {
                continue;
            }
            let w = weight(k, r);
            sum_w += w;
            max_w = max_w.max(w);
            for (a, (m, o)) in acc.iter_mut().zip(moved[r].iter().zip(&knots[r])) {
                *a += w * (m - o);
            }
        }
        if sum_w > 0.0 {
            for (j, a) in acc.iter().enumerate() {
                out[k][j] = knots[k][j] + max_w * a / sum_w;
            }
            out[k] = solver.solve(&poses[k], &out[k], 0, &ik_options()).q;
        }
    }
    out
}

/// The repaired path, or None when some knot cannot reach the margin.
pub fn repair(
    model: &Model,
    chain: &Chain,
    cm: &CollisionModel,
    q_rest: &[f64],
    path: &Path,
    margin: f64,
) -> Option<Path> {
    let mut probe = Probe {
        model,
        chain,
        cm,
        data: CollisionData::new(model, cm),
        q_full: q_rest.to_vec(),
    };
    let mut cd = ChainData::new(chain);
    let mut solver = IkSolver::new(chain);
    let target = margin + BUFFER_M;
    let mut pieces = Vec::with_capacity(path.pieces.len());
    for piece in &path.pieces {
        let count = ((piece.length() / KNOT_STEP).ceil() as usize).max(MIN_KNOTS);
        let mut p = PathPoint::zeros(piece.dof());
        let knots: Vec<Vec<f64>> = (0..=count)
            .map(|k| {
                piece.eval(piece.length() * k as f64 / count as f64, &mut p);
                p.q.clone()
            })
            .collect();
        let poses: Vec<Transform> = knots.iter().map(|q| chain.forward(q)).collect();
        let mut current = knots;
        let mut changed = false;
        let mut clear = false;
        for _ in 0..ROUNDS {
            let mut moved = current.clone();
            let mut touched = vec![false; moved.len()];
            for (k, q) in moved.iter_mut().enumerate() {
                if probe.distance(q) < margin {
                    touched[k] = true;
                    if !climb(
                        &mut probe,
                        chain,
                        &mut cd,
                        &mut solver,
                        &poses[k],
                        q,
                        margin,
                        target,
                    ) {
                        return None;
                    }
                }
            }
            if !touched.iter().any(|t| *t) {
                clear = true;
                break;
            }
            changed = true;
            current = spread(&current, &moved, &touched, &poses, &mut solver);
        }
        if !clear && current.iter().any(|q| probe.distance(q) < margin) {
            return None;
        }
        if !changed {
            pieces.push(piece.clone());
            continue;
        }
        pieces.push(Spline::through(super::path::dedup(current, 1e-12)));
    }
    Some(Path { pieces })
}
