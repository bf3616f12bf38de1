//! `mimic-zero-multiplier`: a mimic joint that never moves.

use nalgebra::Vector3;

use super::prelude::*;
use crate::diagnostic::edit::{indent_unit, indentation_at, line_ending, removal_range};
use crate::diagnostic::{Edit, Safety};
use crate::lint::fix::{set_attr, start_tag_end};
use crate::model::{JointType, joint_motion, origin_transform};
use crate::units::{written, written_xyz};

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MimicZeroMultiplier,
    summary: "A <mimic> has multiplier 0, so the joint never moves.",
    explanation: r#"`q = multiplier * q_leader + offset` with multiplier 0 is the constant
`offset`: the joint is fixed in disguise. Controllers still expect to command it, and tools
that invert the relation divide by zero. Make it a fixed joint at its offset (with the offset
folded into its origin), or give the real multiplier."#,
    example: r#"<mimic joint="finger_joint1" multiplier="0" offset="0"/>"#,
    check: Check::Document(check),
    fix: Some((
        Safety::Unsafe,
        "makes the follower a fixed joint at its offset (folded into its origin)",
    )),
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    for (j, joint) in ctx.doc.robot.joints.iter().enumerate() {
        let Some(m) = &joint.mimic else { continue };
        if m.multiplier != Some(0.0) {
            continue;
        }
        let e = ctx.doc.joint(j);
        let Some(mimic) = e.child("mimic") else {
            continue;
        };
        let span = mimic
            .attr("multiplier")
            .map_or_else(|| super::name_span(e), |a| a.value_range.clone());
        let mut d = Diagnostic::new(
            Rule::MimicZeroMultiplier,
            span,
            format!(
                "joint '{}' mimics '{}' with multiplier 0: it never moves",
                joint.name, m.joint
            ),
        )
        .with_help("make it a fixed joint at its offset, or give the real multiplier");
        if let Some(edits) = fixed_at_offset(ctx, j, joint, m.offset.unwrap_or(0.0)) {
            d = d.with_fix(
                Safety::Unsafe,
                format!(
                    "make '{}' a fixed joint at its offset {} (folded into its origin) and drop the <mimic>",
                    joint.name,
                    written(m.offset.unwrap_or(0.0))
                ),
                edits,
            );
        }
        out.push(d);
    }
}

/// Edits turning joint `j` into a fixed joint whose origin already holds
/// the motion at `offset`.
fn fixed_at_offset(
    ctx: &Context<'_>,
    j: usize,
    joint: &urdf_rs::Joint,
    offset: f64,
) -> Option<Vec<Edit>> {
    let text = ctx.doc.source.text();
    let e = ctx.doc.joint(j);
    let kind = match joint.joint_type {
        urdf_rs::JointType::Prismatic => JointType::Prismatic,
        urdf_rs::JointType::Revolute => JointType::Revolute,
        urdf_rs::JointType::Continuous => JointType::Continuous,
        _ => return None,
    };
    let axis = Vector3::from(joint.axis.xyz.0);
    let norm = axis.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return None;
    }
    let mut edits = vec![set_attr(e, "type", "fixed")];
    if offset != 0.0 {
        let origin = origin_transform(*joint.origin.xyz, *joint.origin.rpy)
            * joint_motion(kind, &(axis / norm), offset);
        let t = origin.translation.vector;
        let (roll, pitch, yaw) = origin.rotation.euler_angles();
        let xyz = written_xyz([t.x, t.y, t.z]);
        let rpy = written_xyz([roll, pitch, yaw]);
        match e.child("origin") {
            Some(o) => {
                edits.push(set_attr(o, "xyz", &xyz));
                edits.push(set_attr(o, "rpy", &rpy));
            }
            None => {
                let (at, _) = start_tag_end(text, e);
                let indent = format!(
                    "{}{}",
                    indentation_at(text, e.range().start),
                    indent_unit(text)
                );
                edits.push(Edit::insert(
                    at,
                    format!(
                        "{}{indent}<origin xyz=\"{xyz}\" rpy=\"{rpy}\"/>",
                        line_ending(text)
                    ),
                ));
            }
        }
    }
    let mimic = e.child("mimic")?;
    edits.push(Edit::delete(removal_range(text, mimic.range())));
    Some(edits)
}
