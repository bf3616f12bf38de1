//! The first phase: every `<link>` as a model [`Link`] (its inertial and
//! geometry as written) and the index from link names to link indices.
//! Owns the duplicate-link check (through [`super::names`]); not the tree
//! (links are only placed in it by the joints) nor the lumping of inertia
//! into bodies.

use std::collections::HashMap;

use nalgebra::Matrix3;

use super::names::{self, Kind};
use super::{geometry, pose};
use crate::diagnostic::{Diagnostic, Rule};
use crate::model::{Document, Inertial, Link};
use crate::packages::FileResolver;

/// Reads every link, in file order, and indexes their names (a duplicate
/// keeps the first definition). Emits U006 `duplicate-name`, one per later
/// definition, in file order.
pub(super) fn read_links<'d>(
    doc: &'d Document,
    resolver: &FileResolver<'_>,
    errors: &mut Vec<Diagnostic>,
) -> (Vec<Link>, HashMap<&'d str, usize>) {
    let mut link_by_name = HashMap::new();
    let mut links = Vec::with_capacity(doc.robot.links.len());
    for (i, l) in doc.robot.links.iter().enumerate() {
        names::register(doc, Kind::Link, &mut link_by_name, &l.name, i, errors);
        links.push(read_link(doc, i, resolver));
    }
    (links, link_by_name)
}

/// U011 `missing-element` for a robot without links, at `<robot>`: the
/// build stops there, as there is nothing to root a tree at.
pub(super) fn no_links(doc: &Document) -> Diagnostic {
    Diagnostic::new(
        Rule::MissingElement,
        doc.root().name_range(),
        "the robot has no links",
    )
}

fn read_link(doc: &Document, i: usize, resolver: &FileResolver<'_>) -> Link {
    let l = &doc.robot.links[i];
    let e = doc.link(i);
    // urdf-rs fills in a default <inertial> when there is none; the model
    // keeps the difference.
    let inertial = e.child("inertial").map(|_| inertial(&l.inertial));
    Link {
        name: l.name.clone(),
        inertial,
        visuals: geometry::geometries(
            e,
            "visual",
            l.visual.iter().map(|v| (&v.origin, &v.geometry)).collect(),
            resolver,
        ),
        collisions: geometry::geometries(
            e,
            "collision",
            l.collision
                .iter()
                .map(|c| (&c.origin, &c.geometry))
                .collect(),
            resolver,
        ),
        span: e.range(),
    }
}

fn inertial(written: &urdf_rs::Inertial) -> Inertial {
    let i = &written.inertia;
    Inertial {
        mass: written.mass.value,
        link_from_inertial: pose(&written.origin),
        inertia: Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        ),
    }
}
