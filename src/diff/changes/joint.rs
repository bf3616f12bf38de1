//! The changes of one `<joint>`: type, parent and child (through the
//! matching), origin, axis, limits, dynamics, mimic, safety controller and
//! calibration.

use super::fields::Fields;
use super::{Change, Ctx, Value};
use crate::diff::side::Side;
use crate::model::JointType;
use crate::units::{angle, shortest};

/// The changes of joint `o` (old) against joint `n` (new).
pub(in crate::diff) fn joint(ctx: &Ctx<'_>, o: usize, n: usize) -> Vec<Change> {
    let (od, nd) = (&ctx.old.file.doc, &ctx.new.file.doc);
    let (a, b) = (&od.robot.joints[o], &nd.robot.joints[n]);
    let (am, bm) = (&ctx.old.model.joints[o], &ctx.new.model.joints[n]);
    let mut f = Fields::new(od.joint(o), nd.joint(n), String::new());
    f.text(
        "type",
        am.joint_type.as_str(),
        bm.joint_type.as_str(),
        &[],
        "type",
    );
    for (which, old_link, new_link) in [
        ("parent", am.parent_link, bm.parent_link),
        ("child", am.child_link, bm.child_link),
    ] {
        if !ctx.matching.links.same(old_link, new_link, ctx.tentative) {
            f.text(
                which,
                &ctx.old.model.links[old_link].name,
                &ctx.new.model.links[new_link].name,
                &[which],
                "link",
            );
        }
    }
    f.origin("origin", &a.origin, &b.origin, &[]);
    let both_fixed = am.joint_type == JointType::Fixed && bm.joint_type == JointType::Fixed;
    if both_fixed {
        // Axis, limits, dynamics and the rest mean nothing on a fixed joint.
        return f.out;
    }
    let units = bm.joint_type.units();
    if (am.axis - bm.axis).norm() > 1e-12 {
        let turned = am.axis.angle(&bm.axis);
        f.push(
            "axis",
            Value::Numbers(a.axis.xyz.to_vec(), ""),
            Value::Numbers(b.axis.xyz.to_vec(), ""),
            Some(format!("turned {}", angle(turned))),
            &["axis"],
            Some("xyz"),
        );
    }
    // URDF ignores a continuous joint's lower and upper limits (a type
    // change to or from continuous is the change of range).
    let continuous = |t: JointType| t == JointType::Continuous;
    let positions = !continuous(am.joint_type) && !continuous(bm.joint_type);
    let (al, bl) = (f.old.child("limit"), f.new.child("limit"));
    match (al.is_some(), bl.is_some()) {
        (false, false) => {}
        (true, true) => {
            let (x, y) = (&a.limit, &b.limit);
            if positions {
                f.scalar(
                    "limit lower",
                    x.lower,
                    y.lower,
                    units.position,
                    &["limit"],
                    "lower",
                );
                f.scalar(
                    "limit upper",
                    x.upper,
                    y.upper,
                    units.position,
                    &["limit"],
                    "upper",
                );
            }
            f.scalar(
                "limit effort",
                x.effort,
                y.effort,
                units.effort,
                &["limit"],
                "effort",
            );
            f.scalar(
                "limit velocity",
                x.velocity,
                y.velocity,
                units.velocity,
                &["limit"],
                "velocity",
            );
            for (name, xa, ya, unit) in [
                (
                    "acceleration",
                    x.acceleration,
                    y.acceleration,
                    units.acceleration,
                ),
                (
                    "deceleration",
                    x.deceleration,
                    y.deceleration,
                    units.acceleration,
                ),
                ("jerk", x.jerk, y.jerk, units.jerk),
            ] {
                let finite = |v: f64| v.is_finite().then_some(v);
                f.optional(
                    &format!("limit {name}"),
                    finite(xa),
                    finite(ya),
                    unit,
                    &["limit"],
                    name,
                );
            }
        }
        (had, _) => {
            let describe = |l: &urdf_rs::JointLimit, t: JointType| {
                let range = if continuous(t) {
                    String::new()
                } else {
                    format!(
                        "lower {} upper {} {}, ",
                        shortest(l.lower),
                        shortest(l.upper),
                        units.position
                    )
                };
                Value::Text(format!(
                    "{range}effort {} {}, velocity {} {}",
                    shortest(l.effort),
                    units.effort,
                    shortest(l.velocity),
                    units.velocity
                ))
            };
            let (old, new) = if had {
                (describe(&a.limit, am.joint_type), Value::Absent)
            } else {
                (Value::Absent, describe(&b.limit, bm.joint_type))
            };
            f.push("limit", old, new, None, &["limit"], None);
        }
    }
    let dynamics =
        |d: &Option<urdf_rs::Dynamics>| d.as_ref().map_or((0.0, 0.0), |d| (d.damping, d.friction));
    let (ad, bd) = (dynamics(&a.dynamics), dynamics(&b.dynamics));
    f.scalar(
        "dynamics damping",
        ad.0,
        bd.0,
        units.damping,
        &["dynamics"],
        "damping",
    );
    f.scalar(
        "dynamics friction",
        ad.1,
        bd.1,
        units.effort,
        &["dynamics"],
        "friction",
    );
    match (&a.mimic, &b.mimic) {
        (None, None) => {}
        (Some(x), Some(y)) => {
            let leader = |side: &Side, name: &str| side.model.joint_index(name);
            let same_leader = match (leader(ctx.old, &x.joint), leader(ctx.new, &y.joint)) {
                (Some(p), Some(q)) => ctx.matching.joints.same(p, q, ctx.tentative),
                _ => x.joint == y.joint,
            };
            if !same_leader {
                f.text("mimic joint", &x.joint, &y.joint, &["mimic"], "joint");
            }
            f.scalar(
                "mimic multiplier",
                x.multiplier.unwrap_or(1.0),
                y.multiplier.unwrap_or(1.0),
                "",
                &["mimic"],
                "multiplier",
            );
            f.scalar(
                "mimic offset",
                x.offset.unwrap_or(0.0),
                y.offset.unwrap_or(0.0),
                units.position,
                &["mimic"],
                "offset",
            );
        }
        (x, y) => {
            let describe = |m: &Option<urdf_rs::Mimic>| {
                m.as_ref().map_or(Value::Absent, |m| {
                    Value::Text(format!(
                        "{} x {} + {}",
                        m.joint,
                        shortest(m.multiplier.unwrap_or(1.0)),
                        shortest(m.offset.unwrap_or(0.0))
                    ))
                })
            };
            f.push("mimic", describe(x), describe(y), None, &["mimic"], None);
        }
    }
    match (&a.safety_controller, &b.safety_controller) {
        (None, None) => {}
        (Some(x), Some(y)) => {
            let p = &["safety_controller"];
            f.scalar(
                "safety_controller soft_lower_limit",
                x.soft_lower_limit,
                y.soft_lower_limit,
                units.position,
                p,
                "soft_lower_limit",
            );
            f.scalar(
                "safety_controller soft_upper_limit",
                x.soft_upper_limit,
                y.soft_upper_limit,
                units.position,
                p,
                "soft_upper_limit",
            );
            f.scalar(
                "safety_controller k_position",
                x.k_position,
                y.k_position,
                units.k_position,
                p,
                "k_position",
            );
            f.scalar(
                "safety_controller k_velocity",
                x.k_velocity,
                y.k_velocity,
                units.damping,
                p,
                "k_velocity",
            );
        }
        (x, y) => {
            let describe = |s: &Option<urdf_rs::SafetyController>| {
                s.as_ref().map_or(Value::Absent, |s| {
                    Value::Text(format!(
                        "soft limits {} .. {} {}, k_position {}, k_velocity {}",
                        shortest(s.soft_lower_limit),
                        shortest(s.soft_upper_limit),
                        units.position,
                        shortest(s.k_position),
                        shortest(s.k_velocity)
                    ))
                })
            };
            f.push(
                "safety_controller",
                describe(x),
                describe(y),
                None,
                &["safety_controller"],
                None,
            );
        }
    }
    let calibration = |c: &Option<urdf_rs::Calibration>| {
        c.as_ref().map_or((None, None), |c| (c.rising, c.falling))
    };
    let (ac, bc) = (calibration(&a.calibration), calibration(&b.calibration));
    f.optional(
        "calibration rising",
        ac.0,
        bc.0,
        units.position,
        &["calibration"],
        "rising",
    );
    f.optional(
        "calibration falling",
        ac.1,
        bc.1,
        units.position,
        &["calibration"],
        "falling",
    );
    f.out
}
