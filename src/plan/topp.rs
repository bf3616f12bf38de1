//! Time-optimal path parameterisation by reachability analysis (TOPP-RA,
//! Pham & Pham 2018), on one rest-to-rest spline piece.
//!
//! On a grid s_0 < ... < s_N the unknowns are x_i = ṡ² at s_i and the path
//! acceleration u_i = s̈, constant on [s_i, s_i+1], so
//! x_i+1 = x_i + 2 Δ_i u_i. Every limit is linear in (u, x):
//!
//! - velocity: |q'_j| ṡ <= v_j, i.e. x <= (v_j / |q'_j|)²;
//! - acceleration: q̈ = q' u + q'' x, |q̈_j| <= a_j;
//! - torque: τ = a(s) u + b(s) x + c(s) <= τ_j in size, with
//!   c = RNEA(q, 0, 0), a = RNEA(q, 0, q') - c, b = RNEA(q, q', q'') - c.
//!
//! Stage i holds the limits at s_i on (u_i, x_i) and at s_i+1 on
//! (u_i, x_i + 2 Δ_i u_i) (toppra's "interpolation" discretisation), and
//! the velocity and acceleration limits at the interval's middle too. A
//! backward pass computes the controllable sets K_i (two 2-variable LPs
//! per stage), a forward pass takes the largest u_i that keeps x_i+1 in
//! K_i+1. Each grid point carries a limit scale (1 unless the feasibility
//! loop in `mod.rs` had to tighten it).

use rayon::prelude::*;

use super::lp2::{self, HalfPlane};
use super::path::{PathPoint, Spline};
use crate::dynamics::{Dynamics, DynamicsData};

/// Limits of the chain coordinates, in chain order.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// rad/s or m/s, already scaled by the velocity scale.
    pub velocity: Vec<f64>,
    /// rad/s² or m/s².
    pub acceleration: Vec<f64>,
    /// N·m or N; None: no torque constraint.
    pub effort: Option<Vec<f64>>,
    /// rad/s³ or m/s³ (infinite for a joint without one); None: no jerk
    /// constraint, the second-order parameterisation.
    pub jerk: Option<Vec<f64>>,
}

/// Generalized forces of the chain coordinates for a chain configuration:
/// the model's RNEA with the other coordinates held still.
pub struct Torques<'a> {
    /// The model's dynamics (gravity and payload included).
    pub dynamics: &'a Dynamics,
    /// Model coordinate index of each chain coordinate.
    pub coordinates: &'a [usize],
    /// Model configuration the chain values are written into.
    pub q_rest: &'a [f64],
}

/// Per-thread buffers for [`Torques`].
#[derive(Debug, Clone)]
pub struct TorqueData {
    data: DynamicsData,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl Torques<'_> {
    /// Buffers for [`Torques::rnea`], holding the other coordinates at `q_rest`.
    pub fn data(&self) -> TorqueData {
        let n = self.q_rest.len();
        TorqueData {
            data: DynamicsData::new(self.dynamics),
            q: self.q_rest.to_vec(),
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// τ of the chain coordinates at (q, qd, qdd) (chain vectors), into `out`.
    pub fn rnea(&self, d: &mut TorqueData, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        for (k, &c) in self.coordinates.iter().enumerate() {
            d.q[c] = q[k];
            d.qd[c] = qd[k];
            d.qdd[c] = qdd[k];
        }
        let tau = self.dynamics.rnea(&mut d.data, &d.q, &d.qd, &d.qdd);
        for (k, &c) in self.coordinates.iter().enumerate() {
            out[k] = tau[c];
        }
    }
}

/// The path and dynamics at one grid point.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Path parameter (joint-space chord length).
    pub s: f64,
    /// q'(s), one per chain coordinate.
    pub dq: Vec<f64>,
    /// q''(s), one per chain coordinate.
    pub ddq: Vec<f64>,
    /// Torque decomposition `tau = a s̈ + b ṡ² + c` (N·m or N; empty
    /// without torque limits): `a = M q'`.
    pub a: Vec<f64>,
    /// `b = M q'' + C(q, q') q'`.
    pub b: Vec<f64>,
    /// `c`: gravity (and payload) torques at rest.
    pub c: Vec<f64>,
}

/// Evaluates the path (and torque decomposition) at every grid point, in
/// parallel; the result does not depend on the thread count.
pub fn stations(piece: &Spline, grid: &[f64], torques: Option<&Torques>) -> Vec<Station> {
    let n = piece.dof();
    grid.par_iter()
        .map_init(
            || {
                (
                    PathPoint::zeros(n),
                    torques.map(Torques::data),
                    vec![0.0; n],
                )
            },
            |(p, td, zeros), &s| {
                piece.eval(s, p);
                let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
                if let (Some(t), Some(td)) = (torques, td.as_mut()) {
                    a = vec![0.0; n];
                    b = vec![0.0; n];
                    c = vec![0.0; n];
                    t.rnea(td, &p.q, zeros, zeros, &mut c);
                    t.rnea(td, &p.q, zeros, &p.dq, &mut a);
                    t.rnea(td, &p.q, &p.dq, &p.ddq, &mut b);
                    for j in 0..n {
                        a[j] -= c[j];
                        b[j] -= c[j];
                    }
                }
                Station {
                    s,
                    dq: p.dq.clone(),
                    ddq: p.ddq.clone(),
                    a,
                    b,
                    c,
                }
            },
        )
        .collect()
}

/// The parameterisation: x_i at each grid point, u_i on each interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Path parameter at each grid point.
    pub grid: Vec<f64>,
    /// x = ṡ² at each grid point.
    pub x: Vec<f64>,
    /// u = s̈ on each interval (constant there).
    pub u: Vec<f64>,
    /// Time at each grid point, s.
    pub t: Vec<f64>,
}

impl Profile {
    /// Time at the last grid point, s.
    pub fn duration(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// (s, ṡ, s̈, interval) at time `t` (clamped to the profile).
    pub fn at(&self, t: f64) -> (f64, f64, f64, usize) {
        let last = self.u.len() - 1;
        let i = match self.t.binary_search_by(|v| v.total_cmp(&t)) {
            Ok(i) => i.min(last),
            Err(i) => i.saturating_sub(1).min(last),
        };
        let tau = (t - self.t[i]).clamp(0.0, self.t[i + 1] - self.t[i]);
        let sd0 = self.x[i].max(0.0).sqrt();
        let u = self.u[i];
        let s =
            (self.grid[i] + sd0 * tau + 0.5 * u * tau * tau).clamp(self.grid[i], self.grid[i + 1]);
        let sd = (sd0 + u * tau).max(0.0);
        (s, sd, u, i)
    }
}

/// Why a piece cannot be parameterised.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ToppError {
    /// No admissible motion at (or from) this grid point: typically a torque
    /// limit below gravity's.
    #[error("no admissible motion at s = {s:.6} (path parameter)")]
    Infeasible {
        /// The path parameter of the grid point.
        s: f64,
    },
}

/// Half-planes `lo <= alpha u + beta x <= hi` in (u, x).
fn push_two_sided(out: &mut Vec<HalfPlane>, alpha: f64, beta: f64, lo: f64, hi: f64) {
    out.push(HalfPlane {
        a: alpha,
        b: beta,
        c: hi,
    });
    out.push(HalfPlane {
        a: -alpha,
        b: -beta,
        c: -lo,
    });
}

/// Largest x allowed by the velocity limits at a station.
pub(crate) fn x_velocity(st: &Station, limits: &Limits, scale: f64) -> f64 {
    let mut x = lp2::X_MAX;
    for (j, &v) in limits.velocity.iter().enumerate() {
        let d = st.dq[j].abs();
        if d > 0.0 {
            let r = scale * v / d;
            x = x.min(r * r);
        }
    }
    x
}

/// Rows of one station's limits as half-planes in (u, x') where the
/// station's x = x' + shift * u (shift = 0 at s_i, 2 Δ at s_i+1).
pub(crate) fn station_rows(
    st: &Station,
    limits: &Limits,
    scale: f64,
    shift: f64,
    out: &mut Vec<HalfPlane>,
) {
    for (j, &amax) in limits.acceleration.iter().enumerate() {
        let a = scale * amax;
        push_two_sided(out, st.dq[j] + shift * st.ddq[j], st.ddq[j], -a, a);
    }
    if let Some(effort) = limits.effort.as_ref().filter(|_| !st.a.is_empty()) {
        for (j, &e) in effort.iter().enumerate() {
            let e = scale * e;
            push_two_sided(
                out,
                st.a[j] + shift * st.b[j],
                st.b[j],
                -e - st.c[j],
                e - st.c[j],
            );
        }
    }
}

/// 0 <= x' + shift * u <= the velocity bound of a station.
fn velocity_rows(st: &Station, limits: &Limits, scale: f64, shift: f64, out: &mut Vec<HalfPlane>) {
    out.push(HalfPlane {
        a: shift,
        b: 1.0,
        c: x_velocity(st, limits, scale),
    });
    out.push(HalfPlane {
        a: -shift,
        b: -1.0,
        c: 0.0,
    });
}

/// The path at the middle of each grid interval (no torque terms): the
/// velocity and acceleration limits are also held there, where x is
/// x_i + Δ_i u_i, which removes most overshoot between grid points.
pub fn midpoints(piece: &Spline, stations: &[Station]) -> Vec<Station> {
    let grid: Vec<f64> = stations
        .windows(2)
        .map(|w| 0.5 * (w[0].s + w[1].s))
        .collect();
    self::stations(piece, &grid, None)
}

/// The bounds on u that the half-planes leave at a given x (lo > hi when
/// none is left).
fn u_bounds(planes: &[HalfPlane], x: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for h in planes {
        let rhs = h.c - h.b * x;
        if h.a > 0.0 {
            hi = hi.min(rhs / h.a);
        } else if h.a < 0.0 {
            lo = lo.max(rhs / h.a);
        }
    }
    (lo, hi)
}

/// The admissible u at x, if any (rows without u must hold too).
fn u_interval(planes: &[HalfPlane], x: f64) -> Option<(f64, f64)> {
    if planes
        .iter()
        .any(|h| h.a == 0.0 && h.b * x > h.c + 1e-12 * h.c.abs().max(1.0))
    {
        return None;
    }
    let (lo, hi) = u_bounds(planes, x);
    (lo <= hi).then_some((lo, hi))
}

/// Solves the rest-to-rest problem on `stations` (the grid, with `mids`
/// from [`midpoints`]) with a limit scale per grid point.
pub fn solve(
    stations: &[Station],
    mids: &[Station],
    limits: &Limits,
    scale: &[f64],
) -> Result<Profile, ToppError> {
    let n = stations.len();
    assert!(n >= 2 && scale.len() == n && mids.len() == n - 1);
    // Controllable sets, backwards from rest at the end.
    let mut k_lo = vec![0.0; n];
    let mut k_hi = vec![0.0; n];
    let mut planes = Vec::with_capacity(4 * limits.acceleration.len() * 2 + 8);
    // Stage i's half-planes. The ones that bind most often come first (the
    // next set, then the velocity bounds), so the incremental LP rarely
    // has to move its optimum for the rest.
    let stage = |i: usize, k_lo: f64, k_hi: f64, planes: &mut Vec<HalfPlane>| {
        planes.clear();
        let delta = stations[i + 1].s - stations[i].s;
        // k_lo <= x + 2 Δ u <= k_hi
        push_two_sided(planes, 2.0 * delta, 1.0, k_lo, k_hi);
        let mid_scale = scale[i].min(scale[i + 1]);
        velocity_rows(&stations[i], limits, scale[i], 0.0, planes);
        velocity_rows(&mids[i], limits, mid_scale, delta, planes);
        velocity_rows(&stations[i + 1], limits, scale[i + 1], 2.0 * delta, planes);
        station_rows(&stations[i], limits, scale[i], 0.0, planes);
        station_rows(&mids[i], limits, mid_scale, delta, planes);
        station_rows(&stations[i + 1], limits, scale[i + 1], 2.0 * delta, planes);
        delta
    };
    for i in (0..n - 1).rev() {
        stage(i, k_lo[i + 1], k_hi[i + 1], &mut planes);
        let hi =
            lp2::maximize(0.0, 1.0, &planes).ok_or(ToppError::Infeasible { s: stations[i].s })?;
        k_hi[i] = hi.1;
        // Usually the robot may be at rest at s_i: then the lower end is 0
        // without a second LP.
        k_lo[i] = match u_interval(&planes, 0.0) {
            Some(_) => 0.0,
            None => lp2::maximize(0.0, -1.0, &planes)
                .ok_or(ToppError::Infeasible { s: stations[i].s })?
                .1
                .max(0.0),
        };
    }
    if k_lo[0] > 0.0 {
        return Err(ToppError::Infeasible { s: stations[0].s });
    }
    // Forward: the largest admissible u at each stage.
    let mut x = vec![0.0; n];
    let mut u = vec![0.0; n - 1];
    for i in 0..n - 1 {
        let delta = stage(i, k_lo[i + 1], k_hi[i + 1], &mut planes);
        let xi = x[i];
        let (lo, hi) = u_bounds(&planes, xi);
        // Rounding may leave a sliver-thin empty interval; the reachable
        // side (hi) keeps x inside K_i+1.
        let ui = if hi.is_finite() { hi } else { lo.max(0.0) };
        u[i] = ui;
        x[i + 1] = (xi + 2.0 * delta * ui)
            .clamp(k_lo[i + 1], k_hi[i + 1])
            .max(0.0);
        if i + 1 < n - 1 && x[i + 1] <= 0.0 && xi <= 0.0 {
            return Err(ToppError::Infeasible { s: stations[i].s });
        }
        // Keep u consistent with the clamped x.
        u[i] = (x[i + 1] - xi) / (2.0 * delta);
    }
    let mut t = vec![0.0; n];
    for i in 0..n - 1 {
        let delta = stations[i + 1].s - stations[i].s;
        let v = x[i].sqrt() + x[i + 1].sqrt();
        t[i + 1] = t[i] + 2.0 * delta / v;
    }
    Ok(Profile {
        grid: stations.iter().map(|s| s.s).collect(),
        x,
        u,
        t,
    })
}

/// Fewest grid intervals on a piece.
pub const MIN_INTERVALS: f64 = 100.0;

/// A grid on `piece`: its knots, intervals bisected until each is at most
/// `max_step` long (and at most 1/100 of the piece) and the chord error
/// |q''| Δ² / 8 is at most `chord_error`.
pub fn initial_grid(piece: &Spline, max_step: f64, chord_error: f64) -> Vec<f64> {
    let knots = piece.knots();
    let max_step = max_step.min(piece.length() / MIN_INTERVALS);
    let mut grid = vec![knots[0]];
    for i in 0..knots.len() - 1 {
        let h = knots[i + 1] - knots[i];
        let curvature = piece.interval_curvature(i);
        let mut parts = (h / max_step).ceil().max(1.0);
        if curvature > 0.0 {
            parts = parts.max((h * (curvature / (8.0 * chord_error)).sqrt()).ceil());
        }
        let parts = parts as usize;
        for k in 1..=parts {
            grid.push(knots[i] + h * k as f64 / parts as f64);
        }
    }
    *grid.last_mut().expect("grid has a start") = piece.length();
    grid
}
