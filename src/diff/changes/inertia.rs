//! The changes of a link's `<inertial>`: mass, centre of mass and the
//! inertia tensor, all in the link frame, an absent `<inertial>` being
//! urdfdom's zeros.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::Value;
use super::fields::{Fields, SAME_ANGLE_RAD, delta};
use crate::model::origin_transform;
use crate::units::{angle, length, written};

/// Relative tolerance on link-frame inertia tensors, which are computed
/// (`R I R^T`) and so carry rounding.
const SAME_TENSOR: f64 = 1e-12;

/// Adds the mass, centre of mass and inertia changes of link `old` against
/// link `new`; `f` is over their `<link>` elements.
pub(super) fn inertial(f: &mut Fields<'_>, old: &urdf_rs::Link, new: &urdf_rs::Link) {
    let (am, bm) = (
        mass_properties(old, f.old.child("inertial").is_some()),
        mass_properties(new, f.new.child("inertial").is_some()),
    );
    f.scalar(
        "mass",
        am.mass,
        bm.mass,
        "kg",
        &["inertial", "mass"],
        "value",
    );
    if am.com != bm.com {
        let moved = (Vector3::from(bm.com) - Vector3::from(am.com)).norm();
        f.push(
            "centre of mass",
            Value::Numbers(am.com.to_vec(), "m"),
            Value::Numbers(bm.com.to_vec(), "m"),
            Some(format!("moved {} (link frame)", length(moved))),
            &["inertial", "origin"],
            Some("xyz"),
        );
    }
    if let Some((old, new, detail)) = inertia_change(&am.tensor, &bm.tensor) {
        f.push(
            "inertia",
            old,
            new,
            Some(detail),
            &["inertial", "inertia"],
            None,
        );
    }
}

/// Mass properties in the link frame: mass, centre of mass, tensor about it.
struct MassProperties {
    mass: f64,
    com: [f64; 3],
    tensor: Matrix3<f64>,
}

/// `present`: whether the link has an `<inertial>` (urdf-rs fills in
/// one either way).
fn mass_properties(l: &urdf_rs::Link, present: bool) -> MassProperties {
    if !present {
        return MassProperties {
            mass: 0.0,
            com: [0.0; 3],
            tensor: Matrix3::zeros(),
        };
    }
    let i = &l.inertial.inertia;
    let inertial = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let r = origin_transform(*l.inertial.origin.xyz, *l.inertial.origin.rpy).rotation;
    let rm = r.matrix();
    MassProperties {
        mass: l.inertial.mass.value,
        com: l.inertial.origin.xyz.0,
        tensor: rm * inertial * rm.transpose(),
    }
}

/// Principal moments (ascending, kg·m²) and the matching unit axes. The
/// moments are rounded to the 12 significant digits a computed number is
/// written with, which drops the decomposition's rounding (a diagonal
/// `0.00666` is 0.00666, not 0.006659999999999999).
fn principal(tensor: &Matrix3<f64>) -> ([f64; 3], [Vector3<f64>; 3]) {
    let eigen = SymmetricEigen::new(*tensor);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    let moments = order.map(|i| {
        let m = eigen.eigenvalues[i];
        written(m).parse().unwrap_or(m)
    });
    let axes = order.map(|i| eigen.eigenvectors.column(i).into_owned());
    (moments, axes)
}

/// The old and new principal moments and what the change amounts to; None
/// when the tensors agree within `SAME_TENSOR`.
fn inertia_change(old: &Matrix3<f64>, new: &Matrix3<f64>) -> Option<(Value, Value, String)> {
    let scale = old.abs().max().max(new.abs().max());
    if (old - new).abs().max() <= SAME_TENSOR * scale {
        return None;
    }
    let (om, oa) = principal(old);
    let (nm, na) = principal(new);
    let mut detail = format!(
        "principal moments {}, {}, {} kg·m²",
        delta(om[0], nm[0], ""),
        delta(om[1], nm[1], ""),
        delta(om[2], nm[2], "")
    );
    // An axis is defined only where its moment stands apart from the others.
    let distinct = |m: &[f64; 3], k: usize| {
        let tol = 1e-9 * m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        (0..3).all(|j| j == k || (m[j] - m[k]).abs() > tol)
    };
    let turned: Vec<f64> = (0..3)
        .filter(|&k| distinct(&om, k) && distinct(&nm, k))
        // atan2 rather than acos: exact near 0, where acos of a rounded
        // cosine reads 1.5e-8 rad for parallel axes.
        .map(|k| {
            let (a, b) = (oa[k], na[k]);
            a.cross(&b).norm().atan2(a.dot(&b).abs())
        })
        .collect();
    if let Some(max) = turned.iter().copied().reduce(f64::max)
        && max > SAME_ANGLE_RAD
    {
        detail.push_str(&format!("; principal axes turned up to {}", angle(max)));
    }
    Some((
        Value::Numbers(om.to_vec(), "kg·m²"),
        Value::Numbers(nm.to_vec(), "kg·m²"),
        detail,
    ))
}
