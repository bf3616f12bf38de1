//! `non-unit-joint-axis`: an axis that is not a unit vector.

use super::prelude::*;
use crate::diagnostic::{Edit, Safety};
use crate::units::written_xyz;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::NonUnitJointAxis,
    summary: "A moving joint's axis is not a unit vector.",
    explanation: r#"The URDF specification asks for a normalised axis. Libraries differ on what
they do otherwise: some normalise (urdf-tool does), some scale the joint value by the length
(a revolute joint then turns faster than its value says), some assert. Write the unit vector."#,
    example: r#"<axis xyz="0 0 2"/>"#,
    check: Check::Document(check),
    fix: Some((Safety::Safe, "normalises the axis")),
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        if matches!(
            joint.joint_type,
            urdf_rs::JointType::Fixed | urdf_rs::JointType::Floating | urdf_rs::JointType::Planar
        ) {
            continue;
        }
        let Some(attr) = ctx.doc.joint(j).child("axis").and_then(|a| a.attr("xyz")) else {
            continue;
        };
        let a = joint.axis.xyz.0;
        let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if norm > 0.0 && norm.is_finite() && (norm - 1.0).abs() > 1e-6 {
            let unit = written_xyz([a[0] / norm, a[1] / norm, a[2] / norm]);
            out.push(
                Diagnostic::new(
                    Rule::NonUnitJointAxis,
                    attr.value_range.clone(),
                    format!(
                        "joint '{}': axis ({} {} {}) has length {norm:.9}",
                        joint.name, a[0], a[1], a[2]
                    ),
                )
                .with_help(format!("write the unit vector xyz=\"{unit}\""))
                .with_fix(
                    Safety::Safe,
                    "normalise the axis",
                    vec![Edit::replace(attr.value_range.clone(), unit)],
                ),
            );
        }
    }
}
