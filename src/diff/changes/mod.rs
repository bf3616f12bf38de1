//! What changed, element by element: the robot, its joints and links (with
//! their visuals and collisions), each change with its place in both files.
//!
//! Values are compared as the ecosystem reads them, never as text: numbers
//! after parsing (`0.10` and `1e-1` are one number), origins as rigid
//! transforms (an `rpy` of `0 0 6.283185307179586` is the identity), axes
//! after normalisation, inertia tensors in the link frame (a rotated
//! inertial frame with a rotated tensor is the same body), absent
//! `<dynamics>` or `<inertial>` as urdfdom's defaults (zeros). Parent,
//! child and mimic leaders are compared through the name matching, so a
//! renamed link is not also a changed joint. Materials are compared only
//! when asked, by their resolved colour and texture.
//!
//! This file owns the result types ([`Value`], [`Change`], [`ElementDiff`])
//! and what every comparison reads (`Ctx`); the comparisons live below
//! it: `fields` (one field's change and its span, shared by all), `joint`,
//! `link`, which uses `inertia` (mass properties) and `items` (visuals and
//! collisions, with `materials`). It does not decide which old element is
//! compared with which new one: that is [`super::matching`]'s job, and the
//! matching is read through `Ctx::matching`.

mod fields;
mod inertia;
mod items;
mod joint;
mod link;
mod materials;

use std::ops::Range;

use super::matching::Matching;
use super::meshes::Meshes;
use super::side::Side;
use crate::units::shortest;
use fields::Fields;

pub(in crate::diff) use fields::rotation_between;
pub(in crate::diff) use joint::joint;
pub(in crate::diff) use link::link;

/// A value as one file has it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Not in the file (an element or attribute that is not there).
    Absent,
    /// Text compared as written (a name, a filename, a type).
    Text(String),
    /// One or more numbers in `unit` ("" for pure numbers).
    Numbers(Vec<f64>, &'static str),
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Absent => f.write_str("(none)"),
            Value::Text(s) => f.write_str(s),
            Value::Numbers(v, unit) => {
                let text: Vec<String> = v.iter().map(|&x| shortest(x)).collect();
                f.write_str(&text.join(" "))?;
                if !unit.is_empty() {
                    write!(f, " {unit}")?;
                }
                Ok(())
            }
        }
    }
}

/// One field that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// What changed, e.g. `origin xyz`, `limit upper`, `collision[0] mesh content`.
    pub field: String,
    /// The value in the old file.
    pub old: Value,
    /// The value in the new file.
    pub new: Value,
    /// What the change amounts to, e.g. "moved 1 mm".
    pub detail: Option<String>,
    /// Byte spans of the value in each file (None where the element is absent).
    pub old_span: Option<Range<usize>>,
    /// Byte span of the value in the new file (None where it is absent).
    pub new_span: Option<Range<usize>>,
}

/// Which kind of element an [`ElementDiff`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ElementKind {
    /// The `<robot>` element.
    Robot,
    /// A `<joint>`.
    Joint,
    /// A `<link>`.
    Link,
}

impl ElementKind {
    /// The element's tag name (`"robot"`, `"joint"`, `"link"`).
    pub fn as_str(self) -> &'static str {
        match self {
            ElementKind::Robot => "robot",
            ElementKind::Joint => "joint",
            ElementKind::Link => "link",
        }
    }
}

/// How an element differs between the files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Only in the new file.
    Added,
    /// Only in the old file.
    Removed,
    /// Matched under another name (its `changes` may still be non-empty).
    Renamed,
    /// Matched by name, with changes.
    Changed,
}

/// One `<robot>`, `<joint>` or `<link>` that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementDiff {
    /// Robot, joint or link.
    pub kind: ElementKind,
    /// Added, removed, renamed or changed.
    pub status: Status,
    /// The name in the old file; None when added.
    pub old_name: Option<String>,
    /// The name in the new file; None when removed.
    pub new_name: Option<String>,
    /// The element's name in each file (for the start-tag location).
    pub old_span: Option<Range<usize>>,
    /// Byte span of the element's name in the new file (None when removed).
    pub new_span: Option<Range<usize>>,
    /// The fields that differ (empty for an added or removed element).
    pub changes: Vec<Change>,
}

impl ElementDiff {
    /// The name to call it by: the new one, else the old.
    pub fn name(&self) -> &str {
        self.new_name
            .as_deref()
            .or(self.old_name.as_deref())
            .unwrap_or("")
    }
}

/// Everything the comparisons read.
pub(super) struct Ctx<'a> {
    /// The old file.
    pub(super) old: &'a Side,
    /// The new file.
    pub(super) new: &'a Side,
    /// Which old link or joint is which new one.
    pub(super) matching: &'a Matching,
    /// Mesh contents of both files.
    pub(super) meshes: &'a Meshes,
    /// Whether visual materials are compared.
    pub(super) materials: bool,
    /// While looking for renames: a link or joint unmatched on both sides
    /// may still be the same one.
    pub(super) tentative: bool,
    /// Meshes whose content could not be compared.
    pub(super) notes: std::cell::RefCell<Vec<String>>,
}

/// The `<robot>` itself: its name.
pub(super) fn robot(ctx: &Ctx<'_>) -> Vec<Change> {
    let mut f = Fields::new(
        ctx.old.file.doc.root(),
        ctx.new.file.doc.root(),
        String::new(),
    );
    f.text(
        "name",
        &ctx.old.file.doc.robot.name,
        &ctx.new.file.doc.robot.name,
        &[],
        "name",
    );
    f.out
}
