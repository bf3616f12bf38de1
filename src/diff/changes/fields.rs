//! One field's change: its value in both files, what it amounts to, and the
//! span of the attribute it came from. Shared by the joint, link and item
//! comparisons; it knows no element kinds.

use std::ops::Range;

use super::{Change, Value};
use crate::model::{Transform, origin_transform};
use crate::units::{angle, length, shortest};
use crate::xml::Element;

/// Rotations closer than this (rad) are the same; it only absorbs the
/// rounding of rpy -> matrix (a turn of 2 pi is 2.4e-16 from the identity)
/// or of an eigen decomposition.
pub(super) const SAME_ANGLE_RAD: f64 = 1e-12;

/// The span of `attr` on the element reached by `path` below `e`, or of the
/// deepest element on the way that exists.
fn span_of(e: Element<'_>, path: &[&str], attr: Option<&str>) -> Range<usize> {
    let mut cur = e;
    for name in path {
        match cur.child(name) {
            Some(c) => cur = c,
            None => return cur.name_range(),
        }
    }
    attr.and_then(|a| cur.attr(a))
        .map_or_else(|| cur.name_range(), |a| a.value_range.clone())
}

/// Collects the changes of one element pair.
pub(super) struct Fields<'e> {
    /// The element in the old file.
    pub(super) old: Element<'e>,
    /// The element in the new file.
    pub(super) new: Element<'e>,
    /// Prefix of field names (`collision[0] `).
    prefix: String,
    /// The changes found so far.
    pub(super) out: Vec<Change>,
}

impl<'e> Fields<'e> {
    /// No changes yet; every field name will start with `prefix`.
    pub(super) fn new(old: Element<'e>, new: Element<'e>, prefix: String) -> Self {
        Self {
            old,
            new,
            prefix,
            out: Vec::new(),
        }
    }

    /// Records a change; its spans are those of `attr` below `path` in
    /// each file (see `span_of`).
    pub(super) fn push(
        &mut self,
        field: &str,
        old: Value,
        new: Value,
        detail: Option<String>,
        path: &[&str],
        attr: Option<&str>,
    ) {
        self.out.push(Change {
            field: format!("{}{field}", self.prefix),
            old,
            new,
            detail,
            old_span: Some(span_of(self.old, path, attr)),
            new_span: Some(span_of(self.new, path, attr)),
        });
    }

    /// A scalar that urdfdom defaults when absent: compared as numbers.
    pub(super) fn scalar(
        &mut self,
        field: &str,
        old: f64,
        new: f64,
        unit: &'static str,
        path: &[&str],
        attr: &str,
    ) {
        if !same_number(old, new) {
            self.push(
                field,
                Value::Numbers(vec![old], unit),
                Value::Numbers(vec![new], unit),
                Some(delta(old, new, unit)),
                path,
                Some(attr),
            );
        }
    }

    /// An optional scalar (absent is not zero).
    pub(super) fn optional(
        &mut self,
        field: &str,
        old: Option<f64>,
        new: Option<f64>,
        unit: &'static str,
        path: &[&str],
        attr: &str,
    ) {
        match (old, new) {
            (Some(a), Some(b)) => self.scalar(field, a, b, unit, path, attr),
            (None, None) => {}
            (a, b) => {
                let v = |x: Option<f64>| x.map_or(Value::Absent, |x| Value::Numbers(vec![x], unit));
                self.push(field, v(a), v(b), None, path, Some(attr));
            }
        }
    }

    /// Text compared as written.
    pub(super) fn text(&mut self, field: &str, old: &str, new: &str, path: &[&str], attr: &str) {
        if old != new {
            self.push(
                field,
                Value::Text(old.to_string()),
                Value::Text(new.to_string()),
                None,
                path,
                Some(attr),
            );
        }
    }

    /// An `<origin>` below `path`, compared as a rigid transform.
    pub(super) fn origin(
        &mut self,
        field: &str,
        old: &urdf_rs::Pose,
        new: &urdf_rs::Pose,
        path: &[&str],
    ) {
        let a = origin_transform(*old.xyz, *old.rpy);
        let b = origin_transform(*new.xyz, *new.rpy);
        let mut origin_path = path.to_vec();
        origin_path.push("origin");
        if old.xyz.0 != new.xyz.0 {
            let moved = (b.translation.vector - a.translation.vector).norm();
            self.push(
                &format!("{field} xyz"),
                Value::Numbers(old.xyz.to_vec(), "m"),
                Value::Numbers(new.xyz.to_vec(), "m"),
                Some(format!("moved {}", length(moved))),
                &origin_path,
                Some("xyz"),
            );
        }
        let turned = rotation_between(&a, &b);
        if turned > SAME_ANGLE_RAD {
            self.push(
                &format!("{field} rpy"),
                Value::Numbers(old.rpy.to_vec(), "rad"),
                Value::Numbers(new.rpy.to_vec(), "rad"),
                Some(format!("turned {}", angle(turned))),
                &origin_path,
                Some("rpy"),
            );
        }
    }
}

/// Equal, or NaN in both files (which is no change).
fn same_number(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

/// The angle of the rotation from frame `a` to frame `b`, rad.
pub(in crate::diff) fn rotation_between(a: &Transform, b: &Transform) -> f64 {
    crate::kinematics::rotation_angle((a.rotation.inverse() * b.rotation).matrix())
}

/// Decimals of `v` as [`shortest`] writes it (`0.00666`: 5, `1.5e8`: -7).
fn decimals(v: f64) -> i32 {
    let s = format!("{v:e}");
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    let fraction = mantissa.split_once('.').map_or(0, |(_, f)| f.len() as i32);
    fraction - exponent.parse::<i32>().unwrap_or(0)
}

/// `new - old` to the precision the two numbers are written with: their
/// exact difference has no more decimals than the more precise of them, so
/// `1.2 -> 1.200053` is 5.3e-5, not the subtraction's 5.30000000001e-5.
fn difference(old: f64, new: f64) -> f64 {
    let d = new - old;
    if !d.is_finite() {
        return d;
    }
    let places = decimals(old).max(decimals(new)).clamp(0, 400) as usize;
    format!("{d:.places$}").parse().unwrap_or(d)
}

/// "+0.001 m"-style signed difference of two numbers as written, to their
/// precision (see `difference`).
pub(super) fn delta(old: f64, new: f64, unit: &str) -> String {
    let d = difference(old, new);
    let sign = if d > 0.0 { "+" } else { "" };
    if unit.is_empty() {
        format!("{sign}{}", shortest(d))
    } else {
        format!("{sign}{} {unit}", shortest(d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_have_the_digits_of_their_numbers() {
        assert_eq!(difference(1.2, 1.200053), 5.3e-5);
        assert_eq!(difference(3.228604, 3.5), 0.271396);
        assert_eq!(difference(0.1, 0.3), 0.2);
        assert_eq!(difference(1.5e8, 1.50000001e8), 1.0);
        assert_eq!(difference(1e16, 2e16), 1e16);
        assert_eq!(difference(1e-300, 3e-300), 2e-300);
        assert_eq!(difference(5e-324, 0.0), -5e-324);
        assert!(difference(0.0, f64::INFINITY).is_infinite());
        assert!(difference(f64::NAN, 1.0).is_nan());
        assert_eq!(delta(1.2, 1.200053, "kg"), "+5.3e-5 kg");
        assert_eq!(delta(2.0, 1.9, "rad"), "-0.1 rad");
        assert_eq!(delta(1.0, 1.0, ""), "0");
    }
}
