//! Inverse kinematics: damped least squares (Levenberg-Marquardt) on the
//! pose error with adaptive damping, joint limits by projection, random
//! restarts (TRAC-IK style, but capped by a count, never by a clock: the
//! same inputs give the same answer on any machine and under any load), a
//! null-space objective for redundant chains, locked joints and per-axis
//! weights.
//!
//! The step is solved in task space, `dq = Jw^T (Jw Jw^T + lambda I)^-1 ew`,
//! a 6x6 system whatever the chain's length, so a solve allocates nothing
//! after the solver is made. Damping follows Sugihara (2011):
//! `lambda = mu * E + bias`, with `E` the weighted squared error and `mu`
//! raised on a rejected step and lowered on an accepted one.

use std::time::Instant;

use nalgebra::{Matrix6, Matrix6xX, Vector3, Vector6};

use super::{Chain, ChainData};
use crate::model::Transform;
use crate::rng::Rng;

/// Restarts a search gets by default. A cap of 50 left one of 100
/// round-trip samples unsolved on two real arms of example-robot-data
/// (romeo_small, so100) that 200 solve; `cargo bench --bench ik` prints the
/// most restarts any solved target needed.
pub const DEFAULT_MAX_RESTARTS: usize = 200;

/// What the solver should reach and how hard it may try.
#[derive(Debug, Clone)]
pub struct IkOptions {
    /// Position tolerance, m.
    pub position_tolerance: f64,
    /// Rotation tolerance, rad (angle of the residual rotation).
    pub rotation_tolerance: f64,
    /// Restarts from random configurations after the first attempt. The
    /// only thing that ends a search that has not converged: the time taken
    /// is measured, never judged.
    pub max_restarts: usize,
    /// Iterations per attempt before a restart.
    pub max_iterations: usize,
    /// Weights of the position rows (x, y, z) and orientation rows.
    pub position_weight: f64,
    /// Weight of the orientation rows (see `position_weight`).
    pub orientation_weight: f64,
    /// Ignore orientation entirely.
    pub position_only: bool,
    /// Chain coordinates held at a value (index into chain `q`, value).
    pub locked: Vec<(usize, f64)>,
    /// Gain of the null-space pull toward the seed and away from limits
    /// (redundant chains only; 0 disables it).
    pub null_space_gain: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self {
            position_tolerance: 1e-5,
            rotation_tolerance: 1e-5,
            max_restarts: DEFAULT_MAX_RESTARTS,
            max_iterations: 100,
            position_weight: 1.0,
            orientation_weight: 1.0,
            position_only: false,
            locked: Vec::new(),
            null_space_gain: 0.15,
        }
    }
}

/// What one [`IkSolver::solve`] found: the best configuration over all
/// attempts and its errors.
#[derive(Debug, Clone, serde::Serialize)]
pub struct IkResult {
    /// Chain coordinates, rad or m.
    pub q: Vec<f64>,
    /// Whether both errors are within the tolerances (position alone with
    /// `position_only`).
    pub converged: bool,
    /// |p_target - p(q)|, m, base frame.
    pub position_error_m: f64,
    /// Angle of R(q)^T R_target, rad.
    pub rotation_error_rad: f64,
    /// Iterations over all attempts.
    pub iterations: usize,
    /// Restarts from random configurations (0: the seed attempt converged
    /// or `max_restarts` was 0).
    pub restarts: usize,
    /// Wall time of the solve, µs (measured, never judged).
    pub time_us: f64,
}

/// A reusable solver for one chain; holds every buffer a solve needs.
#[derive(Debug, Clone)]
pub struct IkSolver<'c> {
    chain: &'c Chain,
    data: ChainData,
    jacobian: Matrix6xX<f64>,
    trial_jacobian: Matrix6xX<f64>,
    q: Vec<f64>,
    q_trial: Vec<f64>,
    q_best: Vec<f64>,
    q_ref: Vec<f64>,
    dq: Vec<f64>,
    /// Null-space objective of the current step.
    z: Vec<f64>,
    /// Chain coordinates the user locked are false.
    free: Vec<bool>,
    /// Coordinates left out of the current step (locked or at a limit).
    blocked: Vec<bool>,
}

/// Pose error `[p_target - p; log(R_target R^T)]`, base frame.
fn pose_error(target: &Transform, current: &Transform) -> Vector6<f64> {
    let dp = target.translation.vector - current.translation.vector;
    let dr = super::log3(&(target.rotation * current.rotation.inverse()).into_inner());
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

fn split_errors(e: &Vector6<f64>) -> (f64, f64) {
    (
        Vector3::new(e[0], e[1], e[2]).norm(),
        Vector3::new(e[3], e[4], e[5]).norm(),
    )
}

impl<'c> IkSolver<'c> {
    /// A solver with buffers sized for `chain`.
    pub fn new(chain: &'c Chain) -> Self {
        let n = chain.dof();
        Self {
            chain,
            data: ChainData::new(chain),
            jacobian: Matrix6xX::zeros(n),
            trial_jacobian: Matrix6xX::zeros(n),
            q: vec![0.0; n],
            q_trial: vec![0.0; n],
            q_best: vec![0.0; n],
            q_ref: vec![0.0; n],
            dq: vec![0.0; n],
            z: vec![0.0; n],
            free: vec![true; n],
            blocked: vec![false; n],
        }
    }

    /// Column `c` of the Jacobian buffer as a fixed-size vector (the
    /// fixed size lets the 6x6 products unroll).
    #[inline]
    fn column(&self, c: usize) -> Vector6<f64> {
        self.jacobian.fixed_view::<6, 1>(0, c).into_owned()
    }

    fn project(&self, q: &mut [f64]) {
        for (i, v) in q.iter_mut().enumerate() {
            if !self.free[i] {
                continue;
            }
            *v = if self.chain.bounded[i] {
                // Not `clamp`: it panics when a file's limits are inverted.
                v.max(self.chain.lower[i]).min(self.chain.upper[i])
            } else {
                wrap_angle(*v)
            };
        }
    }

    fn weights(&self, options: &IkOptions) -> Vector6<f64> {
        let wo = if options.position_only {
            0.0
        } else {
            options.orientation_weight
        };
        let wp = options.position_weight;
        Vector6::new(wp, wp, wp, wo, wo, wo)
    }

    fn converged(&self, e: &Vector6<f64>, options: &IkOptions) -> bool {
        let (p, r) = split_errors(e);
        p <= options.position_tolerance
            && (options.position_only || r <= options.rotation_tolerance)
    }

    /// Solves for `target` (`base_from_tip`) starting from `seed_q` (chain
    /// coordinates), restarting from random configurations drawn from
    /// `Rng::new(seed)` until it converges or `max_restarts` is reached.
    /// The best configuration found is returned.
    pub fn solve(
        &mut self,
        target: &Transform,
        seed_q: &[f64],
        seed: u64,
        options: &IkOptions,
    ) -> IkResult {
        let start = Instant::now();
        let n = self.chain.dof();
        let mut rng = Rng::new(seed);
        self.free.iter_mut().for_each(|f| *f = true);
        self.q.copy_from_slice(seed_q);
        for &(i, v) in &options.locked {
            if i < n {
                self.free[i] = false;
                self.q[i] = v;
            }
        }
        let mut q = std::mem::take(&mut self.q);
        self.project(&mut q);
        self.q = q;
        let weights = self.weights(options);
        let mut best_cost = f64::INFINITY;
        let mut best_error = Vector6::zeros();
        let mut iterations = 0;
        let mut restarts = 0;
        let mut converged = false;
        loop {
            self.q_ref.copy_from_slice(&self.q);
            let (cost, error, done, its) = self.attempt(target, &weights, options);
            iterations += its;
            if cost < best_cost {
                best_cost = cost;
                best_error = error;
                self.q_best.copy_from_slice(&self.q);
            }
            if done {
                converged = true;
                break;
            }
            if restarts >= options.max_restarts {
                break;
            }
            restarts += 1;
            for i in 0..n {
                if self.free[i] {
                    let (lo, hi) = self.chain.sampling_range(i);
                    self.q[i] = rng.uniform(lo, hi);
                }
            }
        }
        let (position_error_m, rotation_error_rad) = split_errors(&best_error);
        IkResult {
            q: self.q_best.clone(),
            converged,
            position_error_m,
            rotation_error_rad,
            iterations,
            restarts,
            time_us: start.elapsed().as_secs_f64() * 1e6,
        }
    }

    /// One Levenberg-Marquardt descent from `self.q`. Returns the weighted
    /// cost, the error, whether it converged, and the iterations used.
    fn attempt(
        &mut self,
        target: &Transform,
        weights: &Vector6<f64>,
        options: &IkOptions,
    ) -> (f64, Vector6<f64>, bool, usize) {
        let n = self.chain.dof();
        let task_rows = if options.position_only { 3 } else { 6 };
        let redundant = self.free.iter().filter(|f| **f).count() > task_rows;
        let sqrt_w = weights.map(f64::sqrt);
        let pose = self
            .chain
            .jacobian(&mut self.data, &self.q, &mut self.jacobian);
        let mut error = pose_error(target, &pose);
        let mut cost = error.component_mul(weights).dot(&error);
        let mut mu = 1.0;
        let mut stalled = 0;
        for it in 0..options.max_iterations {
            if self.converged(&error, options) {
                return (cost, error, true, it);
            }
            // Weighted Jacobian columns: Jw = W^(1/2) J.
            for c in 0..n {
                let col = self.column(c).component_mul(&sqrt_w);
                self.jacobian.fixed_view_mut::<6, 1>(0, c).copy_from(&col);
            }
            let ew = error.component_mul(&sqrt_w);
            let mut accepted = false;
            for _ in 0..8 {
                let lambda = mu * 0.5 * cost + 1e-10;
                if !self.step(&ew, lambda, redundant, options) {
                    mu *= 10.0;
                    continue;
                }
                // The trial's Jacobian comes with its pose: if the step is
                // accepted it is the next iteration's Jacobian.
                let trial_pose =
                    self.chain
                        .jacobian(&mut self.data, &self.q_trial, &mut self.trial_jacobian);
                let trial_error = pose_error(target, &trial_pose);
                let trial_cost = trial_error.component_mul(weights).dot(&trial_error);
                if trial_cost < cost {
                    std::mem::swap(&mut self.q, &mut self.q_trial);
                    std::mem::swap(&mut self.jacobian, &mut self.trial_jacobian);
                    stalled = if trial_cost > 0.999 * cost {
                        stalled + 1
                    } else {
                        0
                    };
                    cost = trial_cost;
                    error = trial_error;
                    mu = (mu * 0.5).max(1e-6);
                    accepted = true;
                    break;
                }
                mu *= 10.0;
            }
            if !accepted || stalled > 3 {
                return (cost, error, self.converged(&error, options), it + 1);
            }
        }
        (
            cost,
            error,
            self.converged(&error, options),
            options.max_iterations,
        )
    }

    /// Forms the trial configuration `q_trial = project(q + dq)` for damping
    /// `lambda`, with the weighted Jacobian in `self.jacobian`. Joints that sit
    /// on a limit and would be pushed past it are taken out of the step (an
    /// active set), so the others make up for them instead of the step being
    /// cut by the projection. False if the system is singular.
    fn step(
        &mut self,
        ew: &Vector6<f64>,
        lambda: f64,
        redundant: bool,
        options: &IkOptions,
    ) -> bool {
        let n = self.chain.dof();
        self.blocked.copy_from_slice(&self.free);
        self.blocked.iter_mut().for_each(|b| *b = !*b);
        for _pass in 0..3 {
            let mut a = Matrix6::identity() * lambda;
            for c in (0..n).filter(|&c| !self.blocked[c]) {
                let col = self.column(c);
                a += col * col.transpose();
            }
            let Some(chol) = a.cholesky() else {
                return false;
            };
            let y = chol.solve(ew);
            for c in 0..n {
                self.dq[c] = if self.blocked[c] {
                    0.0
                } else {
                    self.column(c).dot(&y)
                };
            }
            if redundant && options.null_space_gain > 0.0 {
                self.add_null_space(&chol, options.null_space_gain);
            }
            let mut changed = false;
            for c in 0..n {
                if self.blocked[c] || !self.chain.bounded[c] {
                    continue;
                }
                let at_lower = self.q[c] <= self.chain.lower[c] && self.dq[c] < 0.0;
                let at_upper = self.q[c] >= self.chain.upper[c] && self.dq[c] > 0.0;
                if at_lower || at_upper {
                    self.blocked[c] = true;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        for c in 0..n {
            self.q_trial[c] = self.q[c] + self.dq[c];
        }
        let mut trial = std::mem::take(&mut self.q_trial);
        self.project(&mut trial);
        self.q_trial = trial;
        true
    }

    /// Adds `(I - Jw^T A^-1 Jw) z` to `dq`, with `z` pulling toward the
    /// attempt's start and away from the joint limits (`self.jacobian` holds
    /// the weighted Jacobian).
    fn add_null_space(&mut self, chol: &nalgebra::Cholesky<f64, nalgebra::U6>, gain: f64) {
        let n = self.chain.dof();
        let mut jz = Vector6::zeros();
        for c in 0..n {
            self.z[c] = 0.0;
            if self.blocked[c] {
                continue;
            }
            let mut z = self.q_ref[c] - self.q[c];
            if self.chain.bounded[c] {
                let (l, u) = (self.chain.lower[c], self.chain.upper[c]);
                let range = (u - l).max(1e-9);
                z += (0.5 * (l + u) - self.q[c]) / range;
            }
            self.z[c] = gain * z;
            jz += self.column(c) * self.z[c];
        }
        let y = chol.solve(&jz);
        for c in (0..n).filter(|&c| !self.blocked[c]) {
            self.dq[c] += self.z[c] - self.column(c).dot(&y);
        }
    }
}

/// Wraps an angle into [-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if (-PI..=PI).contains(&a) {
        a
    } else {
        a - TAU * ((a + PI) / TAU).floor()
    }
}
