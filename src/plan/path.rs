//! Geometric paths: C2 cubic splines through joint-space points, with the
//! path parameter `s` the cumulative chord length in joint space (rad, or m
//! for prismatic coordinates; mixed when both occur).
//!
//! A [`Path`] is a list of pieces; the robot is at rest at every piece
//! boundary (a stop), so a piece boundary may be a corner.

/// A natural cubic spline (zero second derivative at both ends) through
/// `points` at parameters `knots`, one polynomial per interval and
/// coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    knots: Vec<f64>,
    /// points[k][j]: coordinate j at knot k.
    points: Vec<Vec<f64>>,
    /// Second derivatives at the knots, same shape.
    second: Vec<Vec<f64>>,
}

/// Value, first and second derivative with respect to `s`.
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    /// q(s), rad or m.
    pub q: Vec<f64>,
    /// dq/ds.
    pub dq: Vec<f64>,
    /// d²q/ds².
    pub ddq: Vec<f64>,
}

impl PathPoint {
    /// A point of `n` coordinates, all zero.
    pub fn zeros(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            dq: vec![0.0; n],
            ddq: vec![0.0; n],
        }
    }
}

/// Chord-length parameters of `points`, starting at 0. Repeated points are
/// dropped by the caller ([`dedup`]) so the knots are strictly increasing.
pub fn chord_knots(points: &[Vec<f64>]) -> Vec<f64> {
    let mut knots = Vec::with_capacity(points.len());
    let mut s = 0.0;
    knots.push(s);
    for w in points.windows(2) {
        s += distance(&w[0], &w[1]);
        knots.push(s);
    }
    knots
}

/// Euclidean distance between two joint vectors.
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Drops points closer than `tolerance` to the point kept before them.
pub fn dedup(points: Vec<Vec<f64>>, tolerance: f64) -> Vec<Vec<f64>> {
    let mut kept: Vec<Vec<f64>> = Vec::with_capacity(points.len());
    for p in points {
        if kept.last().is_none_or(|l| distance(l, &p) > tolerance) {
            kept.push(p);
        }
    }
    kept
}

impl Spline {
    /// The natural cubic spline through at least two distinct points,
    /// parameterised by chord length.
    pub fn through(points: Vec<Vec<f64>>) -> Self {
        let knots = chord_knots(&points);
        Self::with_knots(knots, points)
    }

    /// The natural cubic spline through `points` at strictly increasing
    /// `knots`.
    pub fn with_knots(knots: Vec<f64>, points: Vec<Vec<f64>>) -> Self {
        assert!(knots.len() == points.len() && knots.len() >= 2);
        let m = knots.len();
        let n = points[0].len();
        let mut second = vec![vec![0.0; n]; m];
        if m > 2 {
            // Tridiagonal system for the interior second derivatives
            // (Thomas algorithm): h[k-1] M[k-1] + 2 (h[k-1] + h[k]) M[k]
            // + h[k] M[k+1] = 6 (slope[k] - slope[k-1]).
            let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
            let interior = m - 2;
            let mut diag = vec![0.0; interior];
            let mut upper = vec![0.0; interior];
            let mut rhs = vec![vec![0.0; n]; interior];
            for i in 0..interior {
                let k = i + 1;
                diag[i] = 2.0 * (h[k - 1] + h[k]);
                upper[i] = h[k];
                for j in 0..n {
                    let right = (points[k + 1][j] - points[k][j]) / h[k];
                    let left = (points[k][j] - points[k - 1][j]) / h[k - 1];
                    rhs[i][j] = 6.0 * (right - left);
                }
            }
            for i in 1..interior {
                let lower = h[i];
                let w = lower / diag[i - 1];
                diag[i] -= w * upper[i - 1];
                let (done, rest) = rhs.split_at_mut(i);
                for (r, p) in rest[0].iter_mut().zip(&done[i - 1]) {
                    *r -= w * p;
                }
            }
            for i in (0..interior).rev() {
                for j in 0..n {
                    let next = if i + 1 < interior {
                        second[i + 2][j]
                    } else {
                        0.0
                    };
                    second[i + 1][j] = (rhs[i][j] - upper[i] * next) / diag[i];
                }
            }
        }
        Self {
            knots,
            points,
            second,
        }
    }

    /// Number of coordinates.
    pub fn dof(&self) -> usize {
        self.points[0].len()
    }

    /// Path parameter at the last knot (the piece's chord length).
    pub fn length(&self) -> f64 {
        self.knots[self.knots.len() - 1]
    }

    /// Path parameter at each knot, from 0.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The points the spline runs through, one per knot.
    pub fn points(&self) -> &[Vec<f64>] {
        &self.points
    }

    /// The interval holding `s` (clamped to the spline).
    fn interval(&self, s: f64) -> usize {
        let last = self.knots.len() - 2;
        match self.knots.binary_search_by(|k| k.total_cmp(&s)) {
            Ok(i) => i.min(last),
            Err(i) => i.saturating_sub(1).min(last),
        }
    }

    /// Largest |q''| over coordinates on each interval (the second
    /// derivative is linear on an interval, so its ends bound it).
    pub fn interval_curvature(&self, i: usize) -> f64 {
        self.second[i]
            .iter()
            .chain(&self.second[i + 1])
            .fold(0.0, |m: f64, v| m.max(v.abs()))
    }

    /// d³q/ds³ at `s` (constant on each knot interval; the interval holding
    /// `s`, the last one at the end), into `out`.
    pub fn third(&self, s: f64, out: &mut [f64]) {
        let i = self.interval(s);
        let h = self.knots[i + 1] - self.knots[i];
        for (j, o) in out.iter_mut().enumerate() {
            *o = (self.second[i + 1][j] - self.second[i][j]) / h;
        }
    }

    /// q, dq/ds and d²q/ds² at `s`, into `out`.
    pub fn eval(&self, s: f64, out: &mut PathPoint) {
        let i = self.interval(s);
        let h = self.knots[i + 1] - self.knots[i];
        let a = (self.knots[i + 1] - s) / h;
        let b = (s - self.knots[i]) / h;
        let (p0, p1) = (&self.points[i], &self.points[i + 1]);
        let (m0, m1) = (&self.second[i], &self.second[i + 1]);
        for j in 0..self.dof() {
            out.q[j] = a * p0[j]
                + b * p1[j]
                + ((a * a * a - a) * m0[j] + (b * b * b - b) * m1[j]) * h * h / 6.0;
            out.dq[j] = (p1[j] - p0[j]) / h
                + ((1.0 - 3.0 * a * a) * m0[j] + (3.0 * b * b - 1.0) * m1[j]) * h / 6.0;
            out.ddq[j] = a * m0[j] + b * m1[j];
        }
    }
}

/// Rest-to-rest pieces joined at stops.
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// The pieces, in order; each starts and ends at rest.
    pub pieces: Vec<Spline>,
}

impl Path {
    /// Total path parameter length over all pieces.
    pub fn length(&self) -> f64 {
        self.pieces.iter().map(Spline::length).sum()
    }

    /// (s, q) samples every `step` along each piece (the pieces' ends
    /// included), s counted from the start of the whole path.
    pub fn samples(&self, step: f64) -> Vec<(f64, Vec<f64>)> {
        let mut out = Vec::new();
        let mut offset = 0.0;
        for piece in &self.pieces {
            let n = (piece.length() / step).ceil().max(1.0) as usize;
            let mut p = PathPoint::zeros(piece.dof());
            for k in 0..=n {
                let s = piece.length() * k as f64 / n as f64;
                piece.eval(s, &mut p);
                out.push((offset + s, p.q.clone()));
            }
            offset += piece.length();
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_points_and_is_c2() {
        let pts = vec![
            vec![0.0, 1.0],
            vec![0.5, -0.2],
            vec![1.2, 0.3],
            vec![1.0, 1.5],
        ];
        let sp = Spline::through(pts.clone());
        let mut p = PathPoint::zeros(2);
        for (k, q) in pts.iter().enumerate() {
            sp.eval(sp.knots()[k], &mut p);
            for (a, b) in p.q.iter().zip(q) {
                assert!((a - b).abs() < 1e-12);
            }
        }
        // Continuity of q' and q'' across an interior knot.
        let s = sp.knots()[1];
        let (mut l, mut r) = (PathPoint::zeros(2), PathPoint::zeros(2));
        sp.eval(s - 1e-9, &mut l);
        sp.eval(s + 1e-9, &mut r);
        for j in 0..2 {
            assert!((l.dq[j] - r.dq[j]).abs() < 1e-7);
            assert!((l.ddq[j] - r.ddq[j]).abs() < 1e-6);
        }
        // Natural ends.
        sp.eval(0.0, &mut p);
        assert!(p.ddq.iter().all(|v| v.abs() < 1e-12));
        // Derivatives against central differences.
        let s = 0.37 * sp.length();
        let e = 1e-6;
        let (mut a, mut b, mut c) = (
            PathPoint::zeros(2),
            PathPoint::zeros(2),
            PathPoint::zeros(2),
        );
        sp.eval(s - e, &mut a);
        sp.eval(s, &mut b);
        sp.eval(s + e, &mut c);
        for j in 0..2 {
            assert!(((c.q[j] - a.q[j]) / (2.0 * e) - b.dq[j]).abs() < 1e-7);
            assert!(((c.dq[j] - a.dq[j]) / (2.0 * e) - b.ddq[j]).abs() < 1e-6);
        }
    }

    #[test]
    fn two_points_are_a_unit_speed_line() {
        let sp = Spline::through(vec![vec![0.0, 0.0], vec![3.0, 4.0]]);
        assert_eq!(sp.length(), 5.0);
        let mut p = PathPoint::zeros(2);
        sp.eval(2.5, &mut p);
        assert_eq!(p.q, vec![1.5, 2.0]);
        assert_eq!(p.dq, vec![0.6, 0.8]);
        assert_eq!(p.ddq, vec![0.0, 0.0]);
    }
}
