//! Building the [`Model`] from a [`Document`], one phase per function, in
//! the order [`Model::build_lenient`] runs them: the links and their names
//! ([`links`], [`names`], [`geometry`]); the joints, attached to the tree as
//! they are read ([`joints`]); the root and the closed loops ([`tree`]); the
//! bodies, fixed joints merged and inertia lumped ([`bodies`]); the mimic
//! tags resolved into coordinates ([`mimic`]). Each phase takes what the
//! earlier ones built as arguments and returns what it adds (the mimic phase
//! and the inertia lumping, which runs last, fill in the joints' coordinates
//! and the bodies' inertia in place);
//! diagnostics come out in phase order, and within a phase in file order.
//!
//! Owns the checks that need names, the tree or the mimic leaders resolved;
//! each phase's doc names the rule codes it emits, whose explanations are in
//! `lint::rules` (above the model, so never imported here). Does not own the
//! checks that decide whether the file can be read at all: those run before,
//! in [`Document::parse`].

mod bodies;
mod geometry;
mod joints;
mod links;
mod mimic;
mod names;
mod tree;

use std::ops::Range;

use super::{Document, Model, Transform, origin_transform};
use crate::diagnostic::Diagnostic;
use crate::packages::PackageResolver;
use crate::xml::Element;

/// What the builder needs besides the document.
#[derive(Debug, Clone, Default)]
pub struct BuildOptions {
    /// Resolves `package://` and relative mesh paths.
    pub packages: PackageResolver,
}

impl Model {
    /// Builds the model, or returns every located reason it cannot be built.
    pub fn build(doc: &Document, options: &BuildOptions) -> Result<Model, Vec<Diagnostic>> {
        match Self::build_lenient(doc, options) {
            (Some(model), errors) if errors.is_empty() => Ok(model),
            (_, errors) => Err(errors),
        }
    }

    /// Builds what can be built, as urdfdom and Pinocchio read it, and
    /// returns every error found on the way: a joint naming a link that
    /// does not exist, a second parent, a duplicate name or a closed loop
    /// leaves that joint out of the tree; a `<mimic>` naming no usable
    /// leader is ignored (the joint is independent, as Pinocchio reads it);
    /// links not connected to the root are left out. No model only when
    /// there is no link or no root at all. `validate` runs every rule on
    /// this model so one defect does not hide the others; the other commands
    /// refuse a file with errors ([`Model::build`]).
    pub fn build_lenient(
        doc: &Document,
        options: &BuildOptions,
    ) -> (Option<Model>, Vec<Diagnostic>) {
        let mut errors = Vec::new();
        let mut notes = Vec::new();
        let resolver = options.packages.for_file(doc.source.path());

        let (links, link_by_name) = links::read_links(doc, &resolver, &mut errors);
        let joints::Joints {
            mut joints,
            joint_by_name,
            tree,
        } = joints::read_joints(doc, &link_by_name, &mut errors, &mut notes);
        if links.is_empty() {
            errors.push(links::no_links(doc));
            return (None, errors);
        }
        let Some(tree::Rooted { root_link, roots }) =
            tree::choose_root(doc, &links, &joints, &tree, &mut errors, &mut notes)
        else {
            return (None, errors);
        };
        let bodies::Merged {
            mut bodies,
            link_in_body,
            moving_joints,
        } = bodies::merge_fixed_joints(&joints, &tree, links.len(), root_link);
        tree::report_closed_loops(&joints, &tree, &roots, &mut errors);
        let coordinates = mimic::resolve_coordinates(
            doc,
            &mut joints,
            &joint_by_name,
            &moving_joints,
            &mut errors,
        );
        bodies::lump_inertia(&links, &link_in_body, &mut bodies);

        let model = Model {
            name: doc.robot.name.clone(),
            path: doc.source.path().to_path_buf(),
            links,
            joints,
            root_link,
            parent_joint: tree.parent_joint,
            child_joints: tree.child_joints,
            moving_joints,
            coordinates,
            bodies,
            link_in_body,
            notes,
        };
        (Some(model), errors)
    }
}

/// The span of attribute `attr` of `e`, else `fallback` (when the element or
/// the attribute is absent).
fn attr_span(e: Option<Element<'_>>, attr: &str, fallback: Range<usize>) -> Range<usize> {
    e.and_then(|e| e.attr(attr))
        .map(|a| a.value_range.clone())
        .unwrap_or(fallback)
}

/// An `<origin>` as the frame it places: `parent_from_child`.
fn pose(p: &urdf_rs::Pose) -> Transform {
    origin_transform(*p.xyz, *p.rpy)
}
