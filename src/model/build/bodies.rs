//! The rigid bodies of the model: a walk down the tree from the root that
//! starts a body at every moving joint and merges the child of every other
//! joint into its parent's body, then the links' inertia lumped into their
//! bodies. Owns body order (which is coordinate order) and inertia lumping;
//! emits no diagnostics (a link the walk does not reach is the tree's to
//! report, [`super::tree`]).

use nalgebra::{Matrix3, Vector3};

use super::tree::Tree;
use crate::model::{Body, Joint, Link, Transform};

/// What [`merge_fixed_joints`] returns.
pub(super) struct Merged {
    /// The root's body first, then one per moving joint, depth-first.
    pub(super) bodies: Vec<Body>,
    /// For each link, its body and `body_from_link`; None for a link not
    /// below the root.
    pub(super) link_in_body: Vec<Option<(usize, Transform)>>,
    /// The moving joints below the root, in body order.
    pub(super) moving_joints: Vec<usize>,
}

/// Walks the tree depth-first from `root_link`, children in joint-name
/// order, making the bodies (massless until [`lump_inertia`]).
pub(super) fn merge_fixed_joints(
    joints: &[Joint],
    tree: &Tree,
    link_count: usize,
    root_link: usize,
) -> Merged {
    let mut bodies = vec![massless_body(root_link, None, None)];
    let mut link_in_body: Vec<Option<(usize, Transform)>> = vec![None; link_count];
    link_in_body[root_link] = Some((0, Transform::identity()));
    let mut moving_joints = Vec::new();
    // Children in joint-name order: urdfdom keeps joints in a map keyed by
    // name and Pinocchio walks them so; matching it makes our coordinate
    // order Pinocchio's.
    let children_by_name = |l: usize| {
        let mut c = tree.child_joints[l].clone();
        c.sort_by(|&a, &b| joints[b].name.cmp(&joints[a].name));
        c
    };
    let mut stack: Vec<usize> = children_by_name(root_link);
    while let Some(j) = stack.pop() {
        let joint = &joints[j];
        let Some((parent_body, body_from_parent)) = link_in_body[joint.parent_link] else {
            continue;
        };
        let child = joint.child_link;
        if joint.joint_type.is_moving() {
            moving_joints.push(j);
            bodies.push(massless_body(child, Some(j), Some(parent_body)));
            link_in_body[child] = Some((bodies.len() - 1, Transform::identity()));
        } else {
            link_in_body[child] = Some((parent_body, body_from_parent * joint.parent_from_joint));
        }
        stack.extend(children_by_name(child));
    }
    Merged {
        bodies,
        link_in_body,
        moving_joints,
    }
}

fn massless_body(link: usize, joint: Option<usize>, parent: Option<usize>) -> Body {
    Body {
        link,
        joint,
        parent,
        mass: 0.0,
        com: Vector3::zeros(),
        inertia: Matrix3::zeros(),
    }
}

/// Adds each link's `<inertial>` to the body it belongs to, in link order.
pub(super) fn lump_inertia(
    links: &[Link],
    link_in_body: &[Option<(usize, Transform)>],
    bodies: &mut [Body],
) {
    for (link, placed) in links.iter().zip(link_in_body) {
        let (Some(inertial), Some((b, body_from_link))) = (link.inertial, placed) else {
            continue;
        };
        add_inertia(
            &mut bodies[*b],
            &(body_from_link * inertial.link_from_inertial),
            inertial.mass,
            &inertial.inertia,
        );
    }
}

/// Adds a mass with its centre-of-mass frame `body_from_inertial` and
/// rotational inertia (about the centre of mass, inertial axes) to a body.
fn add_inertia(body: &mut Body, body_from_inertial: &Transform, mass: f64, inertia: &Matrix3<f64>) {
    let r = body_from_inertial.rotation.matrix();
    let c = body_from_inertial.translation.vector;
    let inertia_body = r * inertia * r.transpose();
    let total = body.mass + mass;
    if total == 0.0 {
        // Massless so far: keep the (possibly nonzero) rotational inertia.
        body.inertia += inertia_body;
        return;
    }
    let com = (body.com * body.mass + c * mass) / total;
    let shift = |m: f64, p: Vector3<f64>| {
        let d = p - com;
        m * (Matrix3::identity() * d.dot(&d) - d * d.transpose())
    };
    body.inertia = body.inertia + shift(body.mass, body.com) + inertia_body + shift(mass, c);
    body.mass = total;
    body.com = com;
}
