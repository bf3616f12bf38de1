//! Linear programs whose constraint matrix is banded, by a primal-dual
//! interior-point method (Mehrotra's predictor-corrector).
//!
//! The jerk-limited parameterisation ([`super::jerk`]) solves programs of a
//! few thousand unknowns in which every row touches a handful of
//! neighbouring unknowns: each Newton step is a quasidefinite system
//! `[H + ρI, Eᵀ; E, -δI]` whose band is as narrow as the rows are, factored
//! by a banded LDLᵀ without pivoting (quasidefinite matrices need none) in
//! O(n b²). The iteration count is capped, never timed, so the result does
//! not depend on the machine.

// Band factorisations and per-joint, per-interval rows index several
// arrays by the same position; iterators would hide which.
#![allow(clippy::needless_range_loop)]

/// A sparse row: `sum coef[k] * z[index[k]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Unknowns of the first `len` entries.
    pub index: [usize; 4],
    /// Coefficients of the first `len` entries.
    pub coef: [f64; 4],
    /// Entries in use (at most 4).
    pub len: usize,
}

impl Row {
    /// The row of `(index, coefficient)` pairs (at most 4), zero
    /// coefficients left out.
    pub fn new(entries: &[(usize, f64)]) -> Self {
        assert!(entries.len() <= 4);
        let mut r = Row {
            index: [0; 4],
            coef: [0.0; 4],
            len: 0,
        };
        for &(i, c) in entries {
            if c != 0.0 {
                r.index[r.len] = i;
                r.coef[r.len] = c;
                r.len += 1;
            }
        }
        r
    }

    fn dot(&self, z: &[f64]) -> f64 {
        (0..self.len).map(|k| self.coef[k] * z[self.index[k]]).sum()
    }

    fn norm(&self) -> f64 {
        self.coef[..self.len]
            .iter()
            .map(|c| c * c)
            .sum::<f64>()
            .sqrt()
    }
}

/// minimize cᵀz subject to `eq[k]·z = eq_rhs[k]` and `le[k]·z <= le_rhs[k]`.
#[derive(Debug, Clone, Default)]
pub struct Program {
    /// Number of unknowns.
    pub n: usize,
    /// Objective coefficients, one per unknown.
    pub c: Vec<f64>,
    /// Equality rows.
    pub eq: Vec<Row>,
    /// Right-hand side of each equality row.
    pub eq_rhs: Vec<f64>,
    /// Inequality rows (`<=`), scaled to unit norm.
    pub le: Vec<Row>,
    /// Right-hand side of each inequality row.
    pub le_rhs: Vec<f64>,
}

impl Program {
    /// A program of `n` unknowns with a zero objective and no constraints.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            c: vec![0.0; n],
            ..Self::default()
        }
    }

    /// Adds `row = rhs`.
    pub fn equal(&mut self, row: Row, rhs: f64) {
        self.eq.push(row);
        self.eq_rhs.push(rhs);
    }

    /// `row <= rhs`, scaled to a unit row (so every constraint weighs alike).
    pub fn at_most(&mut self, mut row: Row, mut rhs: f64) {
        let norm = row.norm();
        if norm == 0.0 {
            return;
        }
        for c in &mut row.coef[..row.len] {
            *c /= norm;
        }
        rhs /= norm;
        self.le.push(row);
        self.le_rhs.push(rhs);
    }
}

/// How a solve ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The last iterate.
    pub z: Vec<f64>,
    /// Iterations used (at most [`MAX_ITERATIONS`]).
    pub iterations: usize,
    /// Whether the solve met its tolerances.
    pub converged: bool,
}

/// A symmetric band matrix (lower band stored by rows), factored in place
/// as LDLᵀ.
struct Band {
    n: usize,
    b: usize,
    /// a[i * (b + 1) + (i - j)] holds entry (i, j) for i - b <= j <= i.
    a: Vec<f64>,
}

impl Band {
    fn new(n: usize, b: usize) -> Self {
        Self {
            n,
            b,
            a: vec![0.0; n * (b + 1)],
        }
    }

    fn clear(&mut self) {
        self.a.iter_mut().for_each(|v| *v = 0.0);
    }

    fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(i - j <= self.b, "entry ({i}, {j}) outside the band");
        self.a[i * (self.b + 1) + (i - j)] += v;
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i * (self.b + 1) + (i - j)]
    }

    /// LDLᵀ in place: the diagonal holds D, the band below it L.
    fn factor(&mut self) {
        let w = self.b + 1;
        for i in 0..self.n {
            let j0 = i.saturating_sub(self.b);
            for j in j0..i {
                // L[i][j] = (A[i][j] - sum_k L[i][k] D[k] L[j][k]) / D[j]
                let mut v = self.a[i * w + (i - j)];
                let k0 = j.saturating_sub(self.b).max(j0);
                for k in k0..j {
                    v -= self.a[i * w + (i - k)] * self.a[k * w] * self.a[j * w + (j - k)];
                }
                self.a[i * w + (i - j)] = v / self.a[j * w];
            }
            let mut d = self.a[i * w];
            for k in j0..i {
                let l = self.a[i * w + (i - k)];
                d -= l * l * self.a[k * w];
            }
            if d.abs() < 1e-300 {
                d = if d < 0.0 { -1e-300 } else { 1e-300 };
            }
            self.a[i * w] = d;
        }
    }

    fn solve(&self, rhs: &mut [f64]) {
        let w = self.b + 1;
        for i in 0..self.n {
            let j0 = i.saturating_sub(self.b);
            let mut v = rhs[i];
            for j in j0..i {
                v -= self.a[i * w + (i - j)] * rhs[j];
            }
            rhs[i] = v;
        }
        for i in 0..self.n {
            rhs[i] /= self.a[i * w];
        }
        for i in (0..self.n).rev() {
            let mut v = rhs[i];
            for k in i + 1..(i + self.b + 1).min(self.n) {
                v -= self.a[k * w + (k - i)] * rhs[k];
            }
            rhs[i] = v;
        }
    }
}

/// Iteration cap of [`solve`].
pub const MAX_ITERATIONS: usize = 80;

/// Solves `p` from `start` (any point; it need not be feasible). Equality
/// row k is placed in the KKT system at position `eq_slot[k]` and unknown
/// i at `var_slot[i]`, an ordering under which every row spans at most
/// `band + 1` consecutive positions.
pub fn solve(
    p: &Program,
    start: &[f64],
    var_slot: &[usize],
    eq_slot: &[usize],
    band: usize,
) -> Solution {
    let n = p.n;
    let me = p.eq.len();
    let mi = p.le.len();
    let dim = n + me;
    let mut z = start.to_vec();
    let mut y = vec![0.0; me];
    // Slacks and multipliers start inside, at least 1 (rows are unit).
    let mut s: Vec<f64> = (0..mi)
        .map(|k| (p.le_rhs[k] - p.le[k].dot(&z)).max(1.0))
        .collect();
    let mut lam = vec![1.0; mi];
    let scale_c = p.c.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1.0);
    let scale_b = p
        .le_rhs
        .iter()
        .chain(&p.eq_rhs)
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1.0);
    let mut kkt = Band::new(dim, band);
    let (rho, delta) = (1e-10, 1e-10);
    let mut rd = vec![0.0; n];
    let mut re = vec![0.0; me];
    let mut ri = vec![0.0; mi];
    let mut rhs = vec![0.0; dim];
    let mut dz = vec![0.0; n];
    let mut dy = vec![0.0; me];
    let mut dl = vec![0.0; mi];
    let mut ds = vec![0.0; mi];
    let mut converged = false;
    let mut iterations = 0;
    let mut z_last = z.clone();
    let mut last_gap = f64::INFINITY;
    while iterations < MAX_ITERATIONS {
        // Residuals.
        rd.copy_from_slice(&p.c);
        for (k, r) in p.eq.iter().enumerate() {
            for t in 0..r.len {
                rd[r.index[t]] += r.coef[t] * y[k];
            }
            re[k] = r.dot(&z) - p.eq_rhs[k];
        }
        for (k, r) in p.le.iter().enumerate() {
            for t in 0..r.len {
                rd[r.index[t]] += r.coef[t] * lam[k];
            }
            ri[k] = r.dot(&z) + s[k] - p.le_rhs[k];
        }
        let mu = if mi > 0 {
            s.iter().zip(&lam).map(|(a, b)| a * b).sum::<f64>() / mi as f64
        } else {
            0.0
        };
        let inf = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let primal = inf(&re).max(inf(&ri)) / scale_b;
        let dual = inf(&rd) / scale_c;
        let obj: f64 = p.c.iter().zip(&z).map(|(a, b)| a * b).sum();
        let finite = primal.is_finite() && dual.is_finite() && mu.is_finite() && obj.is_finite();
        if !finite {
            // Rounding at the very end of the path: the last finite iterate
            // is the answer, converged when it was close.
            z.copy_from_slice(&z_last);
            converged = last_gap < 1e-7;
            break;
        }
        let gap = primal.max(dual).max(mu / (1.0 + obj.abs() / scale_c));
        if gap < 1e-9 {
            converged = true;
            break;
        }
        z_last.copy_from_slice(&z);
        last_gap = gap;
        iterations += 1;
        // The KKT matrix.
        kkt.clear();
        for i in 0..n {
            kkt.add(var_slot[i], var_slot[i], rho);
        }
        for k in 0..me {
            kkt.add(eq_slot[k], eq_slot[k], -delta);
            let r = &p.eq[k];
            for t in 0..r.len {
                kkt.add(eq_slot[k], var_slot[r.index[t]], r.coef[t]);
            }
        }
        for (k, r) in p.le.iter().enumerate() {
            let w = lam[k] / s[k];
            for a in 0..r.len {
                let ia = var_slot[r.index[a]];
                for b in 0..=a {
                    let ib = var_slot[r.index[b]];
                    let v = w * r.coef[a] * r.coef[b];
                    if a == b {
                        kkt.add(ia, ia, v);
                    } else {
                        kkt.add(ia, ib, v);
                    }
                }
            }
        }
        let original = Band {
            n: kkt.n,
            b: kkt.b,
            a: kkt.a.clone(),
        };
        kkt.factor();
        // Newton direction for complementarity target `rc` (s∘λ - target).
        let mut direction =
            |rc: &[f64], dz: &mut [f64], dy: &mut [f64], dl: &mut [f64], ds: &mut [f64]| {
                rhs.iter_mut().for_each(|v| *v = 0.0);
                for i in 0..n {
                    rhs[var_slot[i]] = -rd[i];
                }
                for (k, r) in p.le.iter().enumerate() {
                    // -Gᵀ (W ri - S⁻¹ rc)
                    let v = (lam[k] * ri[k] - rc[k]) / s[k];
                    for t in 0..r.len {
                        rhs[var_slot[r.index[t]]] -= r.coef[t] * v;
                    }
                }
                for k in 0..me {
                    rhs[eq_slot[k]] = -re[k];
                }
                let mut sol = rhs.clone();
                kkt.solve(&mut sol);
                // One step of iterative refinement against the regularised
                // matrix's original entries.
                let mut res = rhs.clone();
                for i in 0..dim {
                    let j0 = i.saturating_sub(original.b);
                    for j in j0..=i {
                        let a = original.at(i, j);
                        if a != 0.0 {
                            res[i] -= a * sol[j];
                            if j != i {
                                res[j] -= a * sol[i];
                            }
                        }
                    }
                }
                kkt.solve(&mut res);
                for (a, b) in sol.iter_mut().zip(&res) {
                    *a += b;
                }
                for i in 0..n {
                    dz[i] = sol[var_slot[i]];
                }
                for k in 0..me {
                    dy[k] = sol[eq_slot[k]];
                }
                for (k, r) in p.le.iter().enumerate() {
                    let gdz = r.dot(dz);
                    dl[k] = (lam[k] * (gdz + ri[k]) - rc[k]) / s[k];
                    ds[k] = -(rc[k] + s[k] * dl[k]) / lam[k];
                }
            };
        let step = |v: &[f64], dv: &[f64]| {
            let mut a = 1.0f64;
            for (x, d) in v.iter().zip(dv) {
                if *d < 0.0 {
                    a = a.min(-x / d);
                }
            }
            a
        };
        // Predictor.
        let rc: Vec<f64> = s.iter().zip(&lam).map(|(a, b)| a * b).collect();
        direction(&rc, &mut dz, &mut dy, &mut dl, &mut ds);
        let ap = step(&s, &ds);
        let ad = step(&lam, &dl);
        let mu_aff = if mi > 0 {
            (0..mi)
                .map(|k| (s[k] + ap * ds[k]) * (lam[k] + ad * dl[k]))
                .sum::<f64>()
                / mi as f64
        } else {
            0.0
        };
        let sigma = if mu > 0.0 {
            (mu_aff / mu).clamp(0.0, 1.0).powi(3)
        } else {
            0.0
        };
        // Corrector.
        let rc: Vec<f64> = (0..mi)
            .map(|k| s[k] * lam[k] + ds[k] * dl[k] - sigma * mu)
            .collect();
        direction(&rc, &mut dz, &mut dy, &mut dl, &mut ds);
        let ap = (0.995 * step(&s, &ds)).min(1.0);
        let ad = (0.995 * step(&lam, &dl)).min(1.0);
        for i in 0..n {
            z[i] += ap * dz[i];
        }
        for k in 0..mi {
            s[k] += ap * ds[k];
            lam[k] += ad * dl[k];
        }
        for k in 0..me {
            y[k] += ad * dy[k];
        }
    }
    Solution {
        z,
        iterations,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Dense reference: the best feasible vertex of a small LP.
    fn vertex_optimum(p: &Program) -> Option<f64> {
        let n = p.n;
        let rows: Vec<(Vec<f64>, f64, bool)> =
            p.eq.iter()
                .zip(&p.eq_rhs)
                .map(|(r, b)| (r, *b, true))
                .chain(p.le.iter().zip(&p.le_rhs).map(|(r, b)| (r, *b, false)))
                .map(|(r, b, e)| {
                    let mut d = vec![0.0; n];
                    for t in 0..r.len {
                        d[r.index[t]] += r.coef[t];
                    }
                    (d, b, e)
                })
                .collect();
        let m = rows.len();
        let mut best: Option<f64> = None;
        // Every choice of n rows as active.
        let mut pick: Vec<usize> = (0..n).collect();
        loop {
            if rows
                .iter()
                .enumerate()
                .all(|(k, r)| !r.2 || pick.contains(&k))
            {
                // Solve the n x n system by Gaussian elimination.
                let mut a: Vec<Vec<f64>> = pick
                    .iter()
                    .map(|&k| {
                        let mut v = rows[k].0.clone();
                        v.push(rows[k].1);
                        v
                    })
                    .collect();
                let mut ok = true;
                for col in 0..n {
                    let piv = (col..n)
                        .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
                        .unwrap();
                    if a[piv][col].abs() < 1e-12 {
                        ok = false;
                        break;
                    }
                    a.swap(col, piv);
                    for r in 0..n {
                        if r != col {
                            let f = a[r][col] / a[col][col];
                            for c in col..=n {
                                a[r][c] -= f * a[col][c];
                            }
                        }
                    }
                }
                if ok {
                    let z: Vec<f64> = (0..n).map(|i| a[i][n] / a[i][i]).collect();
                    let feasible = rows.iter().all(|(d, b, e)| {
                        let v: f64 = d.iter().zip(&z).map(|(x, y)| x * y).sum();
                        if *e {
                            (v - b).abs() < 1e-7
                        } else {
                            v <= b + 1e-7
                        }
                    });
                    if feasible {
                        let o: f64 = p.c.iter().zip(&z).map(|(x, y)| x * y).sum();
                        best = Some(best.map_or(o, |b: f64| b.min(o)));
                    }
                }
            }
            // Next combination.
            let mut i = n;
            loop {
                if i == 0 {
                    return best;
                }
                i -= 1;
                if pick[i] < m - n + i {
                    pick[i] += 1;
                    for j in i + 1..n {
                        pick[j] = pick[j - 1] + 1;
                    }
                    break;
                }
            }
        }
    }

    #[test]
    fn matches_vertex_enumeration_on_random_banded_programs() {
        let mut rng = crate::rng::Rng::new(3);
        let mut checked = 0;
        for _ in 0..300 {
            let n = 4;
            let mut p = Program::new(n);
            for c in &mut p.c {
                *c = rng.uniform(-1.0, 1.0);
            }
            // A box keeps every program bounded.
            for i in 0..n {
                p.at_most(Row::new(&[(i, 1.0)]), 2.0);
                p.at_most(Row::new(&[(i, -1.0)]), 2.0);
            }
            for _ in 0..6 {
                let i = (rng.next_u64() % (n as u64 - 1)) as usize;
                p.at_most(
                    Row::new(&[(i, rng.uniform(-1.0, 1.0)), (i + 1, rng.uniform(-1.0, 1.0))]),
                    rng.uniform(-0.3, 1.0),
                );
            }
            if rng.uniform(0.0, 1.0) < 0.5 {
                p.equal(
                    Row::new(&[(1, 1.0), (2, rng.uniform(-1.0, 1.0))]),
                    rng.uniform(-0.5, 0.5),
                );
            }
            let Some(best) = vertex_optimum(&p) else {
                continue;
            };
            let var_slot: Vec<usize> = (0..n).collect();
            let eq_slot: Vec<usize> = (0..p.eq.len()).map(|k| n + k).collect();
            let sol = solve(&p, &vec![0.0; n], &var_slot, &eq_slot, n + p.eq.len());
            assert!(sol.converged, "not converged: {p:?}");
            let o: f64 = p.c.iter().zip(&sol.z).map(|(x, y)| x * y).sum();
            assert!((o - best).abs() < 1e-6, "{o} vs {best}");
            checked += 1;
        }
        assert!(checked > 100, "only {checked} feasible programs");
    }

    #[test]
    fn band_ldl_solves_a_tridiagonal_system() {
        let n = 6;
        let mut m = Band::new(n, 1);
        for i in 0..n {
            m.add(i, i, 4.0);
            if i > 0 {
                m.add(i, i - 1, 1.0);
            }
        }
        let x: Vec<f64> = (0..n).map(|i| i as f64 - 2.0).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| {
                4.0 * x[i]
                    + if i > 0 { x[i - 1] } else { 0.0 }
                    + if i + 1 < n { x[i + 1] } else { 0.0 }
            })
            .collect();
        m.factor();
        m.solve(&mut b);
        for (a, e) in b.iter().zip(&x) {
            assert!((a - e).abs() < 1e-12);
        }
    }
}
