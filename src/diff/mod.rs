//! `diff`: what a change to a robot description does to the robot.
//!
//! Compares two URDF files semantically (element order, whitespace,
//! comments, attribute order and number spelling are not changes), matches
//! links and joints by name and detects renames ([`matching`]), lists what
//! changed element by element with its place in both files ([`changes`]),
//! compares mesh contents by SHA-256 ([`meshes`]), and measures the impact
//! on the robot: tip displacement and rotation, joint ranges, workspace,
//! mass, centre of mass and gravity torques ([`impact`]). Either input may
//! be read from a git revision ([`side`], [`git`]). [`threshold`] decides
//! whether an impact is large enough to fail a CI gate; [`render`] and
//! [`json`] turn the result into text, markdown and JSON.
//!
//! Not compared: `<transmission>`, `<gazebo>`, `ros2_control` and other
//! foreign content, which the kinematic and dynamic model does not read.

pub mod changes;
pub mod git;
pub mod impact;
pub mod json;
pub mod matching;
pub mod meshes;
pub mod render;
pub mod side;
pub mod threshold;

pub use changes::{Change, ElementDiff, ElementKind, Status, Value};
pub use impact::{Chains, Impact};
pub use side::{Side, SideError, Spec};
pub use threshold::Thresholds;

use crate::diagnostic::Severity;
use changes::Ctx;
use matching::Matching;
use meshes::Meshes;

/// What to compare and measure.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Compare visual materials (resolved colour and texture) too.
    pub materials: bool,
    /// Largest mesh file read from a git revision, bytes.
    pub max_file_size: u64,
    /// How the kinematic and dynamic impact is measured.
    pub impact: impact::Options,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            materials: false,
            max_file_size: crate::source::DEFAULT_MAX_FILE_SIZE,
            impact: impact::Options::default(),
        }
    }
}

/// Why a diff could not be made.
#[derive(Debug, thiserror::Error)]
pub enum DiffError {
    /// Reading from git failed.
    #[error(transparent)]
    Git(#[from] git::GitError),
    /// The impact could not be measured.
    #[error(transparent)]
    Impact(#[from] impact::ImpactError),
}

/// The result of [`compare`].
#[derive(Debug, Clone)]
pub struct Diff {
    /// Elements that differ: the robot, then joints, then links, each in
    /// the new file's order with removed ones after.
    pub elements: Vec<ElementDiff>,
    /// Which old element each new one was compared with (renames included).
    pub matching: Matching,
    /// Things the reader should know that are not changes (meshes not
    /// compared, meshes read from disk for a git revision).
    pub notes: Vec<String>,
    /// None when nothing changed (nothing to measure).
    pub impact: Option<Impact>,
    /// Errors the loader found in either file without refusing it (a link
    /// connected to no other), located: a `--fail-above` gate fails on them.
    pub load_errors: Vec<String>,
}

impl Diff {
    /// Whether anything changed semantically.
    pub fn changed(&self) -> bool {
        !self.elements.is_empty()
    }

    /// Field-level changes plus added, removed and renamed elements.
    pub fn change_count(&self) -> usize {
        self.elements
            .iter()
            .map(|e| match e.status {
                Status::Changed => e.changes.len(),
                Status::Renamed => 1 + e.changes.len(),
                Status::Added | Status::Removed => 1,
            })
            .sum()
    }
}

/// Compares `old` with `new` and measures the impact of the difference.
pub fn compare(old: &Side, new: &Side, options: &Options) -> Result<Diff, DiffError> {
    let meshes = Meshes::new(old, new, options.max_file_size)?;
    // While looking for renames, a link or joint unmatched on both sides
    // may still be the same one (`tentative`).
    let matching = matching::build(old, new, |m, element, o, n| {
        let ctx = Ctx {
            old,
            new,
            matching: m,
            meshes: &meshes,
            materials: options.materials,
            tentative: true,
            notes: Default::default(),
        };
        match element {
            matching::Element::Link => changes::link(&ctx, o, n),
            matching::Element::Joint => changes::joint(&ctx, o, n),
        }
        .is_empty()
    });
    let ctx = Ctx {
        old,
        new,
        matching: &matching,
        meshes: &meshes,
        materials: options.materials,
        tentative: false,
        notes: Default::default(),
    };
    let mut elements = Vec::new();
    let robot = changes::robot(&ctx);
    if !robot.is_empty() {
        elements.push(ElementDiff {
            kind: ElementKind::Robot,
            status: Status::Changed,
            old_name: Some(old.file.doc.robot.name.clone()),
            new_name: Some(new.file.doc.robot.name.clone()),
            old_span: Some(old.file.doc.root().name_range()),
            new_span: Some(new.file.doc.root().name_range()),
            changes: robot,
        });
    }
    for kind in [ElementKind::Joint, ElementKind::Link] {
        let (map, count_new, count_old) = match kind {
            ElementKind::Joint => (
                &matching.joints,
                new.model.joints.len(),
                old.model.joints.len(),
            ),
            _ => (
                &matching.links,
                new.model.links.len(),
                old.model.links.len(),
            ),
        };
        let name = |side: &Side, i: usize| match kind {
            ElementKind::Joint => side.model.joints[i].name.clone(),
            _ => side.model.links[i].name.clone(),
        };
        let span = |side: &Side, i: usize| match kind {
            ElementKind::Joint => side.file.doc.joint(i).name_range(),
            _ => side.file.doc.link(i).name_range(),
        };
        for n in 0..count_new {
            let element = match map.new_to_old[n] {
                Some(o) => {
                    let changes = match kind {
                        ElementKind::Joint => changes::joint(&ctx, o, n),
                        _ => changes::link(&ctx, o, n),
                    };
                    let renamed = name(old, o) != name(new, n);
                    if !renamed && changes.is_empty() {
                        continue;
                    }
                    ElementDiff {
                        kind,
                        status: if renamed {
                            Status::Renamed
                        } else {
                            Status::Changed
                        },
                        old_name: Some(name(old, o)),
                        new_name: Some(name(new, n)),
                        old_span: Some(span(old, o)),
                        new_span: Some(span(new, n)),
                        changes,
                    }
                }
                None => ElementDiff {
                    kind,
                    status: Status::Added,
                    old_name: None,
                    new_name: Some(name(new, n)),
                    old_span: None,
                    new_span: Some(span(new, n)),
                    changes: Vec::new(),
                },
            };
            elements.push(element);
        }
        for o in (0..count_old).filter(|&o| map.old_to_new[o].is_none()) {
            elements.push(ElementDiff {
                kind,
                status: Status::Removed,
                old_name: Some(name(old, o)),
                new_name: None,
                old_span: Some(span(old, o)),
                new_span: None,
                changes: Vec::new(),
            });
        }
    }
    let mut notes = meshes.notes.clone();
    // Once per mesh, however many visuals and collisions use it.
    for note in ctx.notes.take() {
        if !notes.contains(&note) {
            notes.push(note);
        }
    }
    let impact = if elements.is_empty() {
        None
    } else {
        Some(impact::analyse(old, new, &matching, &options.impact)?)
    };
    Ok(Diff {
        elements,
        matching,
        notes,
        impact,
        load_errors: load_errors(old, "old")
            .chain(load_errors(new, "new"))
            .collect(),
    })
}

/// The error-severity findings the model of `side` was built despite, as
/// sentences naming the file (`which`: "old" or "new") and the place.
fn load_errors<'a>(side: &'a Side, which: &'a str) -> impl Iterator<Item = String> + 'a {
    side.model
        .notes
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .map(move |d| {
            format!(
                "the {which} file loads with an error: {}: {}[{}/{}]: {}",
                side.locate(&d.span),
                d.severity,
                d.rule.code(),
                d.rule.name(),
                d.message
            )
        })
}
