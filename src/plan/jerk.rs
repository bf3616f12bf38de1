//! Jerk-limited time parameterisation of one rest-to-rest spline piece:
//! third-order TOPP by successive convexification of the jerk constraint
//! over the TOPP-RA grid (docs/plan.md says why this approach).
//!
//! Unknowns at every grid point: x_i = ṡ² and u_i = s̈. Between grid points
//! u runs from u_i to u_i+1 as u_i + (u_i+1 - u_i) w(ζ), ζ = (s - s_i)/Δ_i,
//! where w is the fraction of the interval's time elapsed at ζ when x runs
//! linearly between the previous iterate's values ([`Basis`]): at the
//! solution u is close to linear in time, a constant path jerk, which is the
//! shape of the optimum (bang-bang in jerk). u linear in s instead wastes
//! jerk wherever ṡ changes much across an interval: 2 to 3 % of the
//! seven-phase time on a straight line, where half the grid did not help.
//! x' = 2u makes x_i+1 = x_i + 2 Δ_i ((1 - β) u_i + β u_i+1) an equality
//! (β from the basis); the path acceleration is continuous and the path jerk
//! s⃛ = ṡ du/ds is bounded. The first and the last interval are a constant
//! path jerk from and to rest (s = j t³/6), which ties their inner point by
//! x_1 = 1.5 Δ_0 u_1 and gives it the jerk x_1^{3/2} (2q'/(9Δ²) + 2q''/Δ + q''').
//!
//! Joint jerk is q⃛ = ṡ (q' du/ds + 3 q'' u + q''' x): the factor ṡ = √x makes
//! the constraint |q⃛_j| <= J_j non-convex. Written as |L(u, x)| <= J_j / √x
//! with L linear, the right side is convex in x, so its tangent at the current
//! profile x̄, J (3 x̄ - x) / (2 x̄^{3/2}), lies below it: every program of the
//! sequence is an inner approximation, every iterate is jerk-feasible, and
//! each re-linearisation at the last solution can only widen the set around
//! it (the convex-concave procedure). Velocity, acceleration and torque are
//! linear in (u, x) and held at every grid point (velocity and acceleration
//! also at interval middles), jerk at both ends and the middle of every
//! interval. Each program is a banded LP solved by [`super::ipm`]; the first
//! is linearised at the TOPP-RA profile of the same grid, which also bounds
//! x from above (no feasible profile is faster at any s) and lets the rows
//! that cannot bind be dropped.

// Band factorisations and per-joint, per-interval rows index several
// arrays by the same position; iterators would hide which.
#![allow(clippy::needless_range_loop)]

use super::ipm::{self, Program, Row};
use super::lp2::{self, HalfPlane};
use super::path::Spline;
use super::topp::{self, Limits, Station, ToppError};

/// Linearisations of the jerk constraint, at most.
pub const MAX_ITERATIONS: usize = 6;
/// Stop re-linearising when the duration improves by less than this
/// fraction.
pub const CONVERGED: f64 = 1e-5;
/// Points added in the first and the last grid interval, graded towards
/// the rest ends by [`END_RATIO`] (the constant-jerk start and stop are then
/// short, and ṡ changes little across each interval: with ratio 2 a
/// straight move took 0.14 % more than the seven-phase time, with √2 0.1 %,
/// with 2^{1/3} less).
pub const END_REFINEMENT: usize = 18;
/// The velocity rows hold the limits less this too (on top of the LP
/// margin): x bulges between the points where it is held (grid points,
/// quarters, middles) by up to 2e-4 of the limit on the panda benchmark,
/// and each refinement round re-solves a program.
pub const VELOCITY_MARGIN: f64 = 3e-4;
/// Ratio of consecutive interval lengths there (2^{1/3}).
pub const END_RATIO: f64 = 1.259_921_049_894_873_2;

/// The parameterisation: x and u at each grid point, times.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Path parameter at each grid point.
    pub grid: Vec<f64>,
    /// x = ṡ² at each grid point.
    pub x: Vec<f64>,
    /// u = s̈ at each grid point.
    pub u: Vec<f64>,
    /// Time at each grid point, s.
    pub t: Vec<f64>,
    /// How u runs across each interval (unused on the two end intervals).
    pub basis: Vec<Basis>,
    /// Programs solved and interior-point iterations in all.
    pub programs: usize,
    /// Interior-point iterations over all programs.
    pub ipm_iterations: usize,
}

/// The 16-point Gauss-Legendre rule on [-1, 1]: its 8 positive nodes and
/// their weights (each node is used with its mirror, -node).
const GL: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_7, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

/// How u runs across one interval: u = u_i + (u_i+1 - u_i) w(ζ), with w the
/// time fraction elapsed at ζ when ṡ² runs linearly from a² to b² (a, b:
/// ṡ at the interval's ends in the profile the program is linearised at).
/// Written without differences of a and b, so a = b (u linear in s) is no
/// special case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basis {
    a: f64,
    b: f64,
}

impl Basis {
    /// From the previous profile's x at both ends.
    fn of(x0: f64, x1: f64) -> Self {
        let (a, b) = (x0.max(0.0).sqrt(), x1.max(0.0).sqrt());
        if a + b <= 0.0 {
            return Basis { a: 1.0, b: 1.0 };
        }
        let floor = 1e-6 * (a + b);
        Basis {
            a: a.max(floor),
            b: b.max(floor),
        }
    }

    fn r(&self, z: f64) -> f64 {
        let (a, b) = (self.a, self.b);
        (a * a + (b * b - a * a) * z).max(0.0).sqrt()
    }

    /// w(ζ): 0 at ζ = 0, 1 at ζ = 1.
    pub fn w(&self, z: f64) -> f64 {
        (self.a + self.b) * z / (self.a + self.r(z))
    }

    /// dw/dζ.
    pub fn dw(&self, z: f64) -> f64 {
        (self.a + self.b) / (2.0 * self.r(z))
    }

    /// ∫_0^ζ w.
    pub fn integral(&self, z: f64) -> f64 {
        let r = self.r(z);
        (self.a + self.b) * z * z * (2.0 * r + self.a) / (3.0 * (r + self.a) * (r + self.a))
    }
}

/// x at ζ of an interior interval: x_i + 2 Δ ((ζ - W) u_i + W u_i+1).
fn x_at(x0: f64, u0: f64, u1: f64, delta: f64, basis: &Basis, z: f64) -> f64 {
    let w = basis.integral(z);
    x0 + 2.0 * delta * ((z - w) * u0 + w * u1)
}

/// Time from s_i to s_i + ζ Δ on an interior interval.
fn elapsed(x0: f64, u0: f64, u1: f64, delta: f64, basis: &Basis, z: f64) -> f64 {
    let half = 0.5 * z;
    let mut sum = 0.0;
    for &(node, w) in &GL {
        for eta in [half * (1.0 - node), half * (1.0 + node)] {
            let x = x_at(x0, u0, u1, delta, basis, eta).max(1e-300);
            sum += w / x.sqrt();
        }
    }
    sum * half * delta
}

impl Profile {
    /// Time at the last grid point, s.
    pub fn duration(&self) -> f64 {
        self.t[self.t.len() - 1]
    }

    /// The basis of the interval [a, b] when it is one of this grid's.
    fn basis_of(&self, a: f64, b: f64) -> Option<Basis> {
        let i = self.grid.binary_search_by(|v| v.total_cmp(&a)).ok()?;
        (self.grid.get(i + 1) == Some(&b)).then(|| self.basis[i])
    }

    /// (x, u) at path parameter `s` (clamped to the piece).
    pub fn state_at(&self, s: f64) -> (f64, f64) {
        let n = self.grid.len();
        let last = n - 2;
        let i = match self.grid.binary_search_by(|v| v.total_cmp(&s)) {
            Ok(i) => i.min(last),
            Err(i) => i.saturating_sub(1).min(last),
        };
        let delta = self.grid[i + 1] - self.grid[i];
        let z = ((s - self.grid[i]) / delta).clamp(0.0, 1.0);
        if i == 0 || i == last {
            // s ∝ t³ from rest: x ∝ t⁴ ∝ σ^{4/3}, u ∝ t ∝ σ^{1/3}, σ the
            // distance to the rest end.
            let (k, f) = if i == 0 { (1, z) } else { (last, 1.0 - z) };
            return (self.x[k] * f.powf(4.0 / 3.0), self.u[k] * f.cbrt());
        }
        let b = &self.basis[i];
        let (u0, u1) = (self.u[i], self.u[i + 1]);
        (
            x_at(self.x[i], u0, u1, delta, b, z).max(0.0),
            u0 + (u1 - u0) * b.w(z),
        )
    }

    /// (s, ṡ, s̈, s⃛, interval) at time `t` (clamped to the profile).
    pub fn at(&self, t: f64) -> (f64, f64, f64, f64, usize) {
        let n = self.grid.len();
        let last = n - 2;
        let i = match self.t.binary_search_by(|v| v.total_cmp(&t)) {
            Ok(i) => i.min(last),
            Err(i) => i.saturating_sub(1).min(last),
        };
        let tau = (t - self.t[i]).clamp(0.0, self.t[i + 1] - self.t[i]);
        if i == 0 || i == last {
            // Constant path jerk j from or to rest: s = j τ³ / 6.
            let (k, delta) = if i == 0 {
                (1, self.grid[1] - self.grid[0])
            } else {
                (last, self.grid[n - 1] - self.grid[last])
            };
            let xk = self.x[k].max(0.0);
            let j = 2.0 * xk * xk.sqrt() / (9.0 * delta * delta);
            let r = if i == 0 {
                tau
            } else {
                self.t[i + 1] - self.t[i] - tau
            };
            let ds = j * r * r * r / 6.0;
            let sd = 0.5 * j * r * r;
            return if i == 0 {
                (self.grid[0] + ds.min(delta), sd, j * r, j, i)
            } else {
                (self.grid[n - 1] - ds.min(delta), sd, -j * r, j, i)
            };
        }
        let (x0, u0, u1) = (self.x[i], self.u[i], self.u[i + 1]);
        let basis = &self.basis[i];
        let delta = self.grid[i + 1] - self.grid[i];
        // Newton on the elapsed time, bracketed, in ζ = σ / Δ.
        let (mut lo, mut hi) = (0.0, 1.0);
        // Start from the Taylor expansion at s_i (error O(τ³)).
        let sd0 = x0.max(0.0).sqrt();
        let mut z = ((sd0 * tau + 0.5 * u0 * tau * tau) / delta).clamp(0.0, 1.0);
        for _ in 0..60 {
            let f = elapsed(x0, u0, u1, delta, basis, z) - tau;
            if f > 0.0 {
                hi = z;
            } else {
                lo = z;
            }
            let x = x_at(x0, u0, u1, delta, basis, z).max(0.0);
            let next = z - f * x.sqrt() / delta;
            let next = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if (next - z).abs() <= 1e-15 {
                z = next;
                break;
            }
            z = next;
        }
        let sd = x_at(x0, u0, u1, delta, basis, z).max(0.0).sqrt();
        let u = u0 + (u1 - u0) * basis.w(z);
        let sddd = (u1 - u0) * basis.dw(z) / delta * sd;
        (self.grid[i] + z * delta, sd, u, sddd, i)
    }
}

fn times(grid: &[f64], x: &[f64], u: &[f64], basis: &[Basis]) -> Vec<f64> {
    let n = grid.len();
    let mut t = vec![0.0; n];
    for i in 0..n - 1 {
        let delta = grid[i + 1] - grid[i];
        let dt = if i == 0 {
            3.0 * delta / x[1].max(1e-300).sqrt()
        } else if i == n - 2 {
            3.0 * delta / x[n - 2].max(1e-300).sqrt()
        } else {
            elapsed(x[i], u[i], u[i + 1], delta, &basis[i], 1.0)
        };
        t[i + 1] = t[i] + dt;
    }
    t
}

/// The grid with `END_REFINEMENT` points added in its first and last
/// interval, the intervals shrinking by `END_RATIO` towards the rest points.
pub fn refine_ends(grid: &[f64]) -> Vec<f64> {
    let n = grid.len();
    let (a, b) = (grid[0], grid[1]);
    let (c, d) = (grid[n - 2], grid[n - 1]);
    let mut out = Vec::with_capacity(n + 2 * END_REFINEMENT);
    out.push(a);
    for m in (1..=END_REFINEMENT).rev() {
        out.push(a + (b - a) * END_RATIO.powi(-(m as i32)));
    }
    out.extend_from_slice(&grid[1..n - 1]);
    for m in 1..=END_REFINEMENT {
        out.push(d - (d - c) * END_RATIO.powi(-(m as i32)));
    }
    out.push(d);
    out
}

/// Third derivative dq³/ds³ on each grid interval (constant there: the
/// grid contains the knots).
pub fn thirds(piece: &Spline, grid: &[f64]) -> Vec<Vec<f64>> {
    let mut out = Vec::with_capacity(grid.len() - 1);
    let mut v = vec![0.0; piece.dof()];
    for w in grid.windows(2) {
        piece.third(0.5 * (w[0] + w[1]), &mut v);
        out.push(v.clone());
    }
    out
}

/// Unknown index of x_i and u_i (grid points 1 ..= N - 1).
fn xv(i: usize) -> usize {
    2 * (i - 1)
}
fn uv(i: usize) -> usize {
    2 * (i - 1) + 1
}

/// Bounds that every admissible (u, x) at a station satisfies, given
/// x <= x_cap: (u_lo, u_hi).
fn u_range(st: &Station, limits: &Limits, scale: f64, x_cap: f64) -> (f64, f64) {
    let mut planes = Vec::new();
    topp::station_rows(st, limits, scale, 0.0, &mut planes);
    planes.push(HalfPlane {
        a: 0.0,
        b: 1.0,
        c: x_cap,
    });
    let hi = lp2::maximize(1.0, 0.0, &planes).map_or(0.0, |p| p.0);
    let lo = lp2::maximize(-1.0, 0.0, &planes).map_or(0.0, |p| p.0);
    (lo.min(0.0), hi.max(0.0))
}

/// What the rows of a program are written against.
struct Frame<'a> {
    stations: &'a [Station],
    mids: &'a [Station],
    thirds: &'a [Vec<f64>],
    limits: &'a Limits,
    scale: &'a [f64],
    x_cap: Vec<f64>,
    u_lo: Vec<f64>,
    u_hi: Vec<f64>,
    /// The path at a quarter and three quarters of each interval, where
    /// the velocity limit is held too: x between grid points is no longer
    /// linear in s and bulged above it by up to 1.6e-3 on the panda
    /// benchmark (two refinement rounds) with the middle alone.
    quarters: Vec<[Station; 2]>,
}

/// A sparse linear expression over the unknowns.
#[derive(Default, Clone)]
struct Expr {
    e: Vec<(usize, f64)>,
}

impl Expr {
    fn add(&mut self, var: usize, c: f64) {
        if c == 0.0 {
            return;
        }
        if let Some(t) = self.e.iter_mut().find(|t| t.0 == var) {
            t.1 += c;
        } else {
            self.e.push((var, c));
        }
    }
}

/// The grid point's u and x as expressions (zero at the rest ends).
fn u_of(i: usize, n: usize, c: f64, e: &mut Expr) {
    if i != 0 && i != n - 1 {
        e.add(uv(i), c);
    }
}
fn x_of(i: usize, n: usize, c: f64, e: &mut Expr) {
    if i != 0 && i != n - 1 {
        e.add(xv(i), c);
    }
}

/// Largest value of `e` over the boxes.
fn box_max(e: &Expr, f: &Frame) -> f64 {
    e.e.iter()
        .map(|&(v, c)| {
            let i = v / 2 + 1;
            if v % 2 == 1 {
                (c * f.u_lo[i]).max(c * f.u_hi[i])
            } else {
                (c * f.x_cap[i]).max(0.0)
            }
        })
        .sum()
}

fn row_of(e: &Expr) -> Row {
    Row::new(&e.e)
}

fn negated(e: &Expr) -> Expr {
    Expr {
        e: e.e.iter().map(|&(v, c)| (v, -c)).collect(),
    }
}

/// lo <= e <= hi, each side kept only when it can bind over the boxes.
fn bound(p: &mut Program, f: &Frame, e: &Expr, lo: f64, hi: f64) {
    let tol = |v: f64| 1e-12 * v.abs().max(1.0);
    if box_max(e, f) > hi - tol(hi) {
        p.at_most(row_of(e), hi);
    }
    let n = negated(e);
    if lo.is_finite() && box_max(&n, f) > -lo - tol(lo) {
        p.at_most(row_of(&n), -lo);
    }
}

/// The program linearised at x̄ (at grid points and interval middles).
fn program(f: &Frame, x_bar: &[f64], x_bar_mid: &[f64], basis: &[Basis]) -> Program {
    let st = f.stations;
    let n = st.len();
    let dof = f.limits.acceleration.len();
    let mut p = Program::new(2 * (n - 2));
    let delta = |k: usize| st[k + 1].s - st[k].s;
    // Objective: the duration, linearised at x̄ (∂T/∂x_i ≈ -Δ̄_i / (2 x̄_i^{3/2})),
    // so that the slow parts near rest weigh as much as the time they take.
    let mut weight: Vec<f64> = (1..n - 1)
        .map(|i| 0.5 * (delta(i - 1) + delta(i)) / x_bar[i].max(1e-12).powf(1.5))
        .collect();
    let top = weight.iter().fold(0.0f64, |m, w| m.max(*w));
    for (i, w) in (1..n - 1).zip(&mut weight) {
        p.c[xv(i)] = -*w / top;
    }
    // Interval relations.
    for k in 0..n - 1 {
        let d = delta(k);
        let row = if k == 0 {
            Row::new(&[(xv(1), 1.0), (uv(1), -1.5 * d)])
        } else if k == n - 2 {
            Row::new(&[(xv(n - 2), 1.0), (uv(n - 2), 1.5 * d)])
        } else {
            let beta = basis[k].integral(1.0);
            Row::new(&[
                (xv(k + 1), 1.0),
                (xv(k), -1.0),
                (uv(k), -2.0 * d * (1.0 - beta)),
                (uv(k + 1), -2.0 * d * beta),
            ])
        };
        p.equal(row, 0.0);
    }
    let jerk = f.limits.jerk.as_deref();
    // Stations.
    for i in 1..n - 1 {
        let s = &st[i];
        let sc = f.scale[i];
        p.at_most(
            Row::new(&[(xv(i), 1.0)]),
            f.x_cap[i].min(topp::x_velocity(s, f.limits, sc * (1.0 - VELOCITY_MARGIN))),
        );
        p.at_most(Row::new(&[(xv(i), -1.0)]), 0.0);
        p.at_most(Row::new(&[(uv(i), 1.0)]), f.u_hi[i]);
        p.at_most(Row::new(&[(uv(i), -1.0)]), -f.u_lo[i]);
        for j in 0..dof {
            let a = sc * f.limits.acceleration[j];
            let mut e = Expr::default();
            u_of(i, n, s.dq[j], &mut e);
            x_of(i, n, s.ddq[j], &mut e);
            bound(&mut p, f, &e, -a, a);
            if let Some(effort) = f.limits.effort.as_ref().filter(|_| !s.a.is_empty()) {
                let t = sc * effort[j];
                let mut e = Expr::default();
                u_of(i, n, s.a[j], &mut e);
                x_of(i, n, s.b[j], &mut e);
                bound(&mut p, f, &e, -t - s.c[j], t - s.c[j]);
            }
        }
    }
    // Interval middles and jerk.
    let c13 = f64::powf(2.0, -1.0 / 3.0);
    let c43 = f64::powf(2.0, -4.0 / 3.0);
    for k in 0..n - 1 {
        let d = delta(k);
        let m = &f.mids[k];
        let sc = f.scale[k].min(f.scale[k + 1]);
        // u_m and x_m as expressions.
        let (mut um, mut xm) = (Expr::default(), Expr::default());
        if k == 0 || k == n - 2 {
            let i = if k == 0 { 1 } else { n - 2 };
            u_of(i, n, c13, &mut um);
            x_of(i, n, c43, &mut xm);
        } else {
            let (wh, ih) = (basis[k].w(0.5), basis[k].integral(0.5));
            u_of(k, n, 1.0 - wh, &mut um);
            u_of(k + 1, n, wh, &mut um);
            x_of(k, n, 1.0, &mut xm);
            u_of(k, n, 2.0 * d * (0.5 - ih), &mut xm);
            u_of(k + 1, n, 2.0 * d * ih, &mut xm);
        }
        let vsc = sc * (1.0 - VELOCITY_MARGIN);
        let xv_mid = topp::x_velocity(m, f.limits, vsc);
        bound(&mut p, f, &xm, 0.0, xv_mid);
        if k != 0 && k != n - 2 {
            for (q, z) in f.quarters[k].iter().zip([0.25, 0.75]) {
                let ih = basis[k].integral(z);
                let mut xq = Expr::default();
                x_of(k, n, 1.0, &mut xq);
                u_of(k, n, 2.0 * d * (z - ih), &mut xq);
                u_of(k + 1, n, 2.0 * d * ih, &mut xq);
                bound(
                    &mut p,
                    f,
                    &xq,
                    f64::NEG_INFINITY,
                    topp::x_velocity(q, f.limits, vsc),
                );
            }
        }
        for j in 0..dof {
            let a = sc * f.limits.acceleration[j];
            let mut e = Expr::default();
            for &(v, c) in &um.e {
                e.add(v, m.dq[j] * c);
            }
            for &(v, c) in &xm.e {
                e.add(v, m.ddq[j] * c);
            }
            bound(&mut p, f, &e, -a, a);
        }
        let Some(jerk) = jerk else { continue };
        if k == 0 || k == n - 2 {
            // x^{3/2} C <= J at the inner point: a bound on x there.
            let i = if k == 0 { 1 } else { n - 2 };
            let mut cap = f64::INFINITY;
            for j in 0..dof {
                let lim = sc * jerk[j];
                if !lim.is_finite() {
                    continue;
                }
                let dq = st[k].dq[j].abs().max(st[k + 1].dq[j].abs());
                let ddq = st[k].ddq[j].abs().max(st[k + 1].ddq[j].abs());
                let c = 2.0 * dq / (9.0 * d * d) + 2.0 * ddq / d + f.thirds[k][j].abs();
                if c > 0.0 {
                    cap = cap.min((lim / c).powf(2.0 / 3.0));
                }
            }
            if cap.is_finite() {
                p.at_most(Row::new(&[(xv(i), 1.0)]), cap);
            }
            continue;
        }
        // Interior interval: at s_k, s_k+1 and the middle.
        for (where_, ue, xe, xb, z) in [
            (0u8, Some(k), Some(k), x_bar[k], 0.0),
            (1, Some(k + 1), Some(k + 1), x_bar[k + 1], 1.0),
            (2, None, None, x_bar_mid[k], 0.5),
        ] {
            let g = basis[k].dw(z) / d;
            let geo = match where_ {
                0 => &st[k],
                1 => &st[k + 1],
                _ => m,
            };
            let xb = xb.max(1e-12);
            let root = xb.sqrt();
            for j in 0..dof {
                let lim = sc * jerk[j];
                if !lim.is_finite() {
                    continue;
                }
                // L = q' (u_k+1 - u_k) w'/Δ + 3 q'' u_e + q''' x_e
                let mut e = Expr::default();
                u_of(k + 1, n, geo.dq[j] * g, &mut e);
                u_of(k, n, -geo.dq[j] * g, &mut e);
                match (ue, xe) {
                    (Some(i), Some(_)) => {
                        u_of(i, n, 3.0 * geo.ddq[j], &mut e);
                        x_of(i, n, f.thirds[k][j], &mut e);
                    }
                    _ => {
                        for &(v, c) in &um.e {
                            e.add(v, 3.0 * geo.ddq[j] * c);
                        }
                        for &(v, c) in &xm.e {
                            e.add(v, f.thirds[k][j] * c);
                        }
                    }
                }
                // |L| <= lim (3 x̄ - x) / (2 x̄^{3/2})
                let rhs = 1.5 * lim / root;
                let slope = 0.5 * lim / (xb * root);
                let xe_expr = match xe {
                    Some(i) => {
                        let mut x = Expr::default();
                        x_of(i, n, 1.0, &mut x);
                        x
                    }
                    None => xm.clone(),
                };
                for sign in [1.0, -1.0] {
                    let mut r = Expr::default();
                    for &(v, c) in &e.e {
                        r.add(v, sign * c);
                    }
                    for &(v, c) in &xe_expr.e {
                        r.add(v, slope * c);
                    }
                    // The row can bind only if its largest value over the
                    // boxes reaches the right side.
                    if box_max(&r, f) > rhs * (1.0 - 1e-12) {
                        p.at_most(row_of(&r), rhs);
                    }
                }
            }
        }
    }
    p
}

/// Moves z onto the interval relations (E z = 0) by the least change:
/// z -= Eᵀ (E Eᵀ)⁻¹ E z (E Eᵀ is tridiagonal).
fn project(p: &Program, z: &mut [f64]) {
    let me = p.eq.len();
    let r: Vec<f64> =
        p.eq.iter()
            .map(|row| (0..row.len).map(|t| row.coef[t] * z[row.index[t]]).sum())
            .collect();
    // (E Eᵀ)_{ab} = sum over shared unknowns.
    let dot = |a: &Row, b: &Row| -> f64 {
        let mut s = 0.0;
        for t in 0..a.len {
            for q in 0..b.len {
                if a.index[t] == b.index[q] {
                    s += a.coef[t] * b.coef[q];
                }
            }
        }
        s
    };
    let mut diag: Vec<f64> = p.eq.iter().map(|a| dot(a, a)).collect();
    let off: Vec<f64> = (1..me).map(|k| dot(&p.eq[k], &p.eq[k - 1])).collect();
    // Thomas algorithm.
    let mut rhs = r;
    for k in 1..me {
        let w = off[k - 1] / diag[k - 1];
        diag[k] -= w * off[k - 1];
        rhs[k] -= w * rhs[k - 1];
    }
    let mut w = vec![0.0; me];
    for k in (0..me).rev() {
        let next = if k + 1 < me { off[k] * w[k + 1] } else { 0.0 };
        w[k] = (rhs[k] - next) / diag[k];
    }
    for (k, row) in p.eq.iter().enumerate() {
        for t in 0..row.len {
            z[row.index[t]] -= row.coef[t] * w[k];
        }
    }
}

/// Programs solved per piece when starting from an earlier profile (after
/// the feasibility loop refined the grid, which moves the optimum little).
pub const WARM_ITERATIONS: usize = 1;

/// Solves the rest-to-rest problem on `stations` of `piece`, linearised
/// first at `warm` (a profile of the same piece on a coarser grid) when
/// given, else at the TOPP-RA profile.
pub fn solve(
    piece: &Spline,
    stations: &[Station],
    mids: &[Station],
    limits: &Limits,
    scale: &[f64],
    warm: Option<&Profile>,
) -> Result<Profile, ToppError> {
    let n = stations.len();
    assert!(n >= 5 && scale.len() == n && mids.len() == n - 1);
    let grid: Vec<f64> = stations.iter().map(|s| s.s).collect();
    let second = topp::solve(stations, mids, limits, scale)?;
    let thirds = thirds(piece, &grid);
    let x_cap: Vec<f64> = second.x.iter().map(|x| x * (1.0 + 1e-9)).collect();
    let mut u_lo = vec![0.0; n];
    let mut u_hi = vec![0.0; n];
    for i in 1..n - 1 {
        (u_lo[i], u_hi[i]) = u_range(&stations[i], limits, scale[i], x_cap[i]);
    }
    let frame = Frame {
        stations,
        mids,
        thirds: &thirds,
        limits,
        scale,
        x_cap,
        u_lo,
        u_hi,
        quarters: {
            let at = |z: f64| -> Vec<f64> {
                grid.windows(2).map(|w| w[0] + z * (w[1] - w[0])).collect()
            };
            let (a, b) = (
                topp::stations(piece, &at(0.25), None),
                topp::stations(piece, &at(0.75), None),
            );
            a.into_iter().zip(b).map(|(a, b)| [a, b]).collect()
        },
    };
    // The KKT ordering y_0, x_1, u_1, y_1, x_2, ...: every row spans at
    // most five consecutive positions.
    let var_slot: Vec<usize> = (0..2 * (n - 2))
        .map(|v| {
            let i = v / 2 + 1;
            3 * i - 2 + v % 2
        })
        .collect();
    let eq_slot: Vec<usize> = (0..n - 1).map(|k| 3 * k).collect();
    let (mut x_bar, u_bar) = match warm {
        Some(w) => grid.iter().map(|&s| w.state_at(s)).unzip(),
        None => (second.x.clone(), vec![0.0; n]),
    };
    // An interval of the warm profile's grid keeps its basis: the program
    // then contains the warm profile itself.
    let mut basis: Vec<Basis> = (0..n - 1)
        .map(|k| {
            warm.and_then(|w| w.basis_of(grid[k], grid[k + 1]))
                .unwrap_or_else(|| Basis::of(x_bar[k], x_bar[k + 1]))
        })
        .collect();
    let mut x_bar_mid: Vec<f64> = (0..n - 1)
        .map(|k| match warm {
            Some(w) => w.state_at(0.5 * (grid[k] + grid[k + 1])).0,
            None => 0.5 * (x_bar[k] + x_bar[k + 1]),
        })
        .collect();
    let mut best: Option<Profile> = None;
    let mut start = vec![0.0; 2 * (n - 2)];
    if warm.is_some() {
        for i in 1..n - 1 {
            start[xv(i)] = x_bar[i];
            start[uv(i)] = u_bar[i];
        }
    }
    let mut programs = 0;
    let mut iterations = 0;
    let cap = if warm.is_some() {
        WARM_ITERATIONS
    } else {
        MAX_ITERATIONS
    };
    for _ in 0..cap {
        let p = program(&frame, &x_bar, &x_bar_mid, &basis);
        let sol = ipm::solve(&p, &start, &var_slot, &eq_slot, 4);
        programs += 1;
        iterations += sol.iterations;
        let mut z = sol.z;
        project(&p, &mut z);
        let mut x = vec![0.0; n];
        let mut u = vec![0.0; n];
        for i in 1..n - 1 {
            x[i] = z[xv(i)].max(0.0);
            u[i] = z[uv(i)];
        }
        let t = times(&grid, &x, &u, &basis);
        let duration = t[n - 1];
        let candidate = Profile {
            grid: grid.clone(),
            x: x.clone(),
            u: u.clone(),
            t,
            basis: basis.clone(),
            programs,
            ipm_iterations: iterations,
        };
        let improved = best
            .as_ref()
            .is_none_or(|b| duration < b.duration() * (1.0 - CONVERGED));
        let better = best.as_ref().is_none_or(|b| duration < b.duration());
        if better {
            best = Some(candidate);
        }
        if !improved {
            break;
        }
        for k in 0..n - 1 {
            let d = grid[k + 1] - grid[k];
            x_bar_mid[k] = if k == 0 {
                x[1] * f64::powf(2.0, -4.0 / 3.0)
            } else if k == n - 2 {
                x[n - 2] * f64::powf(2.0, -4.0 / 3.0)
            } else {
                x_at(x[k], u[k], u[k + 1], d, &basis[k], 0.5)
            };
        }
        for k in 0..n - 1 {
            basis[k] = Basis::of(x[k], x[k + 1]);
        }
        x_bar = x;
        start = z;
    }
    let mut best = best.expect("one program was solved");
    best.programs = programs;
    best.ipm_iterations = iterations;
    if best.x[1..n - 1].iter().any(|&x| x <= 0.0) {
        let i = best.x[1..n - 1].iter().position(|&x| x <= 0.0).unwrap_or(0) + 1;
        return Err(ToppError::Infeasible { s: grid[i] });
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rest-to-rest time optimum of a 1-D move of length `l` under speed,
    /// acceleration and jerk limits (the seven-phase profile or its
    /// degenerate forms).
    fn seven_phase(l: f64, v: f64, a: f64, j: f64) -> f64 {
        let ramp = |v: f64| {
            if v * j >= a * a {
                (v * (v / a + a / j) / 2.0, v / a + a / j)
            } else {
                let tj = (v / j).sqrt();
                (v * tj, 2.0 * tj)
            }
        };
        let (d, t) = ramp(v);
        if 2.0 * d <= l {
            return 2.0 * t + (l - 2.0 * d) / v;
        }
        let peak = (-a / j + ((a / j).powi(2) + 4.0 * l / a).sqrt()) * a / 2.0;
        if peak * j >= a * a {
            return 2.0 * (peak / a + a / j);
        }
        let peak = (l * j.sqrt() / 2.0).powf(2.0 / 3.0);
        4.0 * (peak / j).sqrt()
    }

    fn line(l: f64, v: f64, a: f64, j: f64, intervals: usize) -> Profile {
        let piece = Spline::through(vec![vec![0.0], vec![l]]);
        let grid: Vec<f64> = (0..=intervals)
            .map(|k| l * k as f64 / intervals as f64)
            .collect();
        let grid = refine_ends(&grid);
        let stations = topp::stations(&piece, &grid, None);
        let mids = topp::midpoints(&piece, &stations);
        let limits = Limits {
            velocity: vec![v],
            acceleration: vec![a],
            effort: None,
            jerk: Some(vec![j]),
        };
        let scale = vec![1.0; grid.len()];
        solve(&piece, &stations, &mids, &limits, &scale, None).unwrap()
    }

    fn solve_line_warm(p: &Profile, l: f64, v: f64, a: f64, j: f64) -> Profile {
        let piece = Spline::through(vec![vec![0.0], vec![l]]);
        let stations = topp::stations(&piece, &p.grid, None);
        let mids = topp::midpoints(&piece, &stations);
        let limits = Limits {
            velocity: vec![v],
            acceleration: vec![a],
            effort: None,
            jerk: Some(vec![j]),
        };
        let scale = vec![1.0; p.grid.len()];
        solve(&piece, &stations, &mids, &limits, &scale, Some(p)).unwrap()
    }

    #[test]
    fn a_straight_move_takes_the_seven_phase_time() {
        // Long (cruise), medium (no cruise) and short moves.
        for (l, v, a, j) in [
            (3.0, 2.0, 2.0, 5.0),
            (1.0, 2.0, 2.0, 5.0),
            (0.1, 2.0, 2.0, 5.0),
        ] {
            let p = line(l, v, a, j, 100);
            // A warm start from the solution on the same grid stays close
            // (one program, linearised at the solution itself).
            let again = solve_line_warm(&p, l, v, a, j);
            assert!(
                (again.duration() - p.duration()).abs() < 5e-4 * p.duration(),
                "warm {} vs {}",
                again.duration(),
                p.duration()
            );
            let want = seven_phase(l, v, a, j);
            let got = p.duration();
            assert!(
                got >= want * (1.0 - 1e-9) && got <= want * (1.0 + 1e-3),
                "l = {l}: {got} s vs the seven-phase {want} s ({:+.4} %)",
                100.0 * (got / want - 1.0)
            );
        }
    }

    #[test]
    fn the_profile_is_consistent_in_time() {
        // s, ṡ, s̈ against central differences of each other, over the
        // whole move (interior and end intervals).
        let p = line(1.0, 2.0, 2.0, 5.0, 100);
        let h = 1e-5;
        let mut t = h;
        while t < p.duration() - h {
            let (s0, _, u0, _, _) = p.at(t - h);
            let (_, sd, u, j, i) = p.at(t);
            let (s1, _, u1, _, i1) = p.at(t + h);
            assert!(((s1 - s0) / (2.0 * h) - sd).abs() < 1e-6, "ṡ at {t}");
            assert!(u.abs() <= 2.0 * (1.0 + 1e-6) && j.abs() <= 5.0 * (1.0 + 1e-6));
            if i1 == i {
                assert!(((u1 - u0) / (2.0 * h) - j).abs() < 1e-3, "s⃛ at {t}");
            }
            t += 1.3e-3;
        }
        let end = p.at(p.duration());
        assert!((end.0 - 1.0).abs() < 1e-12 && end.1.abs() < 1e-12 && end.2.abs() < 1e-12);
    }
}
