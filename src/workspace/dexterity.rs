//! Dexterity of one configuration from its tip Jacobian, and the summary
//! statistics over many.
//!
//! Both measures come from the singular values of the 6 x n geometric
//! Jacobian `J` (rows [v; w]: m/s and rad/s per unit joint rate): Yoshikawa's
//! manipulability is their product, `sqrt(det(J J^T))` when n >= 6 (for
//! n < 6 the product of the n singular values, `sqrt(det(J^T J))`), and the
//! inverse condition number is the smallest over the largest (0 at a
//! singularity, 1 when isotropic). The translational and rotational rows
//! are mixed as they are, metres against radians, as is usual for these
//! measures.

use nalgebra::{Matrix6, Matrix6xX};

/// Manipulability and inverse condition number of `jacobian` (6 x n).
pub fn measures(jacobian: &Matrix6xX<f64>) -> (f64, f64) {
    let n = jacobian.ncols();
    let rank = n.min(6);
    if rank == 0 {
        return (0.0, 0.0);
    }
    // J J^T in place, without a heap allocation; its non-zero eigenvalues
    // are those of J^T J, the squared singular values of J.
    let mut jjt = Matrix6::<f64>::zeros();
    for r in 0..6 {
        for c in r..6 {
            let v: f64 = (0..n).map(|k| jacobian[(r, k)] * jacobian[(c, k)]).sum();
            jjt[(r, c)] = v;
            jjt[(c, r)] = v;
        }
    }
    let mut eig: [f64; 6] = jjt.symmetric_eigenvalues().into();
    eig.sort_by(|a, b| b.total_cmp(a));
    let top = &eig[..rank];
    let largest = top[0].max(0.0);
    let smallest = top[rank - 1].max(0.0);
    let manipulability = top.iter().map(|l| l.max(0.0)).product::<f64>().sqrt();
    let inverse_condition = if largest > 0.0 {
        (smallest / largest).sqrt()
    } else {
        0.0
    };
    (manipulability, inverse_condition.min(1.0))
}

/// Minimum, median and maximum of a sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stats {
    /// Smallest value.
    pub min: f64,
    /// Median (the mean of the middle two for an even count).
    pub median: f64,
    /// Largest value.
    pub max: f64,
}

impl Stats {
    /// None for an empty sample. Sorts `values`.
    pub fn of(values: &mut [f64]) -> Option<Self> {
        values.sort_by(f64::total_cmp);
        let n = values.len();
        let median = match n {
            0 => return None,
            _ if !n.is_multiple_of(2) => values[n / 2],
            _ => 0.5 * (values[n / 2 - 1] + values[n / 2]),
        };
        Some(Self {
            min: values[0],
            median,
            max: values[n - 1],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measures_follow_the_singular_values() {
        // Columns: 2 e_x, 0.5 e_y, ... a diagonal Jacobian with known
        // singular values 2, 0.5, 1, 1, 1, 1 and a seventh zero column.
        let mut j = Matrix6xX::zeros(7);
        for (k, s) in [2.0, 0.5, 1.0, 1.0, 1.0, 1.0].iter().enumerate() {
            j[(k, k)] = *s;
        }
        let (w, ic) = measures(&j);
        assert!((w - 1.0).abs() < 1e-12, "{w}");
        assert!((ic - 0.25).abs() < 1e-12, "{ic}");

        // A planar 2R stretched out: columns [0 2 0 0 0 1] and [0 1 0 0 0 1].
        let mut j = Matrix6xX::zeros(2);
        j[(1, 0)] = 2.0;
        j[(5, 0)] = 1.0;
        j[(1, 1)] = 1.0;
        j[(5, 1)] = 1.0;
        let (w, _) = measures(&j);
        // sqrt(det(J^T J)) = sqrt(det [[5, 3], [3, 2]]) = 1.
        assert!((w - 1.0).abs() < 1e-12, "{w}");

        let (w, ic) = measures(&Matrix6xX::zeros(6));
        assert_eq!((w, ic), (0.0, 0.0));
    }

    #[test]
    fn stats_take_the_middle() {
        assert_eq!(
            Stats::of(&mut [3.0, 1.0, 2.0]),
            Some(Stats {
                min: 1.0,
                median: 2.0,
                max: 3.0
            })
        );
        assert_eq!(Stats::of(&mut [4.0, 1.0]).map(|s| s.median), Some(2.5));
        assert_eq!(Stats::of(&mut []), None);
    }
}
