//! Linear programs in two variables, the size of one TOPP-RA stage: the
//! incremental algorithm of Seidel (1991) in a fixed constraint order
//! (deterministic), O(m²) in the worst case and O(m) when, as here, most
//! constraints hold at the running optimum. toppra's fastest solver is the
//! same idea; a general solver (clarabel) would spend more time setting up
//! than solving.

/// The half-plane `a * u + b * x <= c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    /// Coefficient of u.
    pub a: f64,
    /// Coefficient of x.
    pub b: f64,
    /// Right-hand side.
    pub c: f64,
}

/// Bounds that keep every program bounded: |u| <= U_MAX, 0 <= x <= X_MAX.
pub const U_MAX: f64 = 1e9;
/// See [`U_MAX`].
pub const X_MAX: f64 = 1e9;

const BOX: [HalfPlane; 4] = [
    HalfPlane {
        a: 1.0,
        b: 0.0,
        c: U_MAX,
    },
    HalfPlane {
        a: -1.0,
        b: 0.0,
        c: U_MAX,
    },
    HalfPlane {
        a: 0.0,
        b: 1.0,
        c: X_MAX,
    },
    HalfPlane {
        a: 0.0,
        b: -1.0,
        c: 0.0,
    },
];

/// Slack, relative to the size of a constraint, below which it counts as
/// satisfied.
const EPS: f64 = 1e-12;

fn violation(h: &HalfPlane, u: f64, x: f64) -> f64 {
    let scale = h.a.abs() * u.abs().max(1.0) + h.b.abs() * x.abs().max(1.0) + h.c.abs();
    (h.a * u + h.b * x - h.c) / scale.max(f64::MIN_POSITIVE)
}

/// Maximises `cu * u + cx * x` over the half-planes (and the bounding box).
/// None when they have no common point.
pub fn maximize(cu: f64, cx: f64, planes: &[HalfPlane]) -> Option<(f64, f64)> {
    // The box corner that is optimal on its own (ties towards u = 0, x = 0).
    let mut u = if cu > 0.0 {
        U_MAX
    } else if cu < 0.0 {
        -U_MAX
    } else {
        0.0
    };
    let mut x = if cx > 0.0 { X_MAX } else { 0.0 };
    let all = || BOX.iter().chain(planes.iter());
    for (k, h) in planes.iter().enumerate() {
        if violation(h, u, x) <= EPS {
            continue;
        }
        // The new optimum is on the line a u + b x = c: z = z0 + t d.
        let norm2 = h.a * h.a + h.b * h.b;
        if norm2 == 0.0 {
            // 0 <= c violated: nothing satisfies it.
            return None;
        }
        let (z0u, z0x) = (h.a * h.c / norm2, h.b * h.c / norm2);
        let (du, dx) = (-h.b, h.a);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for g in all().take(BOX.len() + k) {
            let e = g.a * du + g.b * dx;
            let r = g.c - (g.a * z0u + g.b * z0x);
            let scale = (g.a.abs() + g.b.abs()) * (z0u.abs() + z0x.abs()).max(1.0) + g.c.abs();
            if e.abs() <= 1e-15 * (g.a.abs() + g.b.abs()) * (du.abs() + dx.abs()) {
                if r < -EPS * scale {
                    return None;
                }
                continue;
            }
            let t = r / e;
            if e > 0.0 {
                hi = hi.min(t);
            } else {
                lo = lo.max(t);
            }
        }
        if lo > hi {
            // Empty up to rounding? Accept a sliver, refuse a gap.
            let scale = lo.abs().max(hi.abs()).max(1.0);
            if lo - hi > 1e-9 * scale {
                return None;
            }
            let mid = 0.5 * (lo + hi);
            lo = mid;
            hi = mid;
        }
        let slope = cu * du + cx * dx;
        // Along the line the objective grows with t when slope > 0; when it
        // is flat any point will do, and the lower end is finite whenever
        // the upper one is not (the box bounds every line).
        let t = if slope > 0.0 || !lo.is_finite() {
            hi
        } else {
            lo
        };
        u = z0u + t * du;
        x = z0x + t * dx;
    }
    Some((u, x))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hp(a: f64, b: f64, c: f64) -> HalfPlane {
        HalfPlane { a, b, c }
    }

    #[test]
    fn square_and_triangle() {
        // u + x <= 2, u <= 1.5, x <= 1.2: max x at x = 1.2; max u + x = 2.
        let p = [hp(1.0, 1.0, 2.0), hp(1.0, 0.0, 1.5), hp(0.0, 1.0, 1.2)];
        let (_, x) = maximize(0.0, 1.0, &p).unwrap();
        assert!((x - 1.2).abs() < 1e-12);
        let (u, x) = maximize(1.0, 2.0, &p).unwrap();
        assert!((u - 0.8).abs() < 1e-12 && (x - 1.2).abs() < 1e-12);
        let (u, x) = maximize(1.0, 0.0, &p).unwrap();
        assert!((u - 1.5).abs() < 1e-12 && x <= 0.5 + 1e-12);
    }

    #[test]
    fn infeasible_is_none() {
        // x >= 2 and x <= 1.
        let p = [hp(0.0, -1.0, -2.0), hp(0.0, 1.0, 1.0)];
        assert_eq!(maximize(0.0, 1.0, &p), None);
        // x <= -1 contradicts x >= 0 from the box.
        assert_eq!(maximize(1.0, 0.0, &[hp(0.0, 1.0, -1.0)]), None);
    }

    #[test]
    fn matches_vertex_enumeration_on_random_programs() {
        let mut rng = crate::rng::Rng::new(7);
        for _ in 0..2000 {
            let m = 3 + (rng.next_u64() % 10) as usize;
            let planes: Vec<HalfPlane> = (0..m)
                .map(|_| {
                    let th = rng.uniform(0.0, std::f64::consts::TAU);
                    hp(th.cos(), th.sin(), rng.uniform(-0.5, 3.0))
                })
                .collect();
            let (cu, cx) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
            // Reference: best feasible vertex among all pairwise intersections.
            let all: Vec<HalfPlane> = BOX.iter().chain(&planes).copied().collect();
            let feasible = |u: f64, x: f64| {
                all.iter()
                    .all(|h| h.a * u + h.b * x <= h.c + 1e-7 * (1.0 + u.abs() + x.abs()))
            };
            let mut best: Option<f64> = None;
            for i in 0..all.len() {
                for j in i + 1..all.len() {
                    let (p, q) = (all[i], all[j]);
                    let det = p.a * q.b - p.b * q.a;
                    if det.abs() < 1e-12 {
                        continue;
                    }
                    let u = (p.c * q.b - p.b * q.c) / det;
                    let x = (p.a * q.c - p.c * q.a) / det;
                    if feasible(u, x) {
                        let v = cu * u + cx * x;
                        best = Some(best.map_or(v, |b: f64| b.max(v)));
                    }
                }
            }
            match (maximize(cu, cx, &planes), best) {
                (Some((u, x)), Some(b)) => {
                    assert!(
                        feasible(u, x),
                        "optimum infeasible: {u} {x} {planes:?} {cu} {cx}"
                    );
                    let v = cu * u + cx * x;
                    assert!((v - b).abs() <= 1e-6 * b.abs().max(1.0), "{v} vs {b}");
                }
                (None, None) => {}
                (got, want) => panic!("got {got:?}, reference {want:?}"),
            }
        }
    }
}
