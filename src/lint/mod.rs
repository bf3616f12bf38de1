//! Lint rules over a URDF document and its model.
//!
//! Owns the rule registry (one file per rule under `rules/`, one table in
//! `registry.rs`), how users name rules (`selector.rs`), the context the
//! checks read, and running them. Rendering diagnostics is `render`'s job;
//! repairing them is `fix`'s.

pub mod fix;
mod registry;
pub mod round_trip;
mod rules;
pub mod selector;
pub mod suppress;

use std::path::{Path, PathBuf};

pub use registry::{REGISTRY, spec};

use crate::diagnostic::{Diagnostic, Rule, Severity};
use crate::mesh::MeshCache;
use crate::model::{Document, Model, Shape};
use crate::packages::MeshResolution;
use crate::robot_file::RobotFile;

/// What a rule's check reads.
pub struct Context<'a> {
    /// The parsed document being checked.
    pub doc: &'a Document,
    /// None when the model could not be built (its errors are findings).
    pub model: Option<&'a Model>,
    /// The meshes the model's geometry refers to, loaded.
    pub meshes: &'a MeshCache,
    /// What fixes may assume.
    pub fix: &'a FixOptions,
}

/// What fixes may assume.
#[derive(Debug, Clone)]
pub struct FixOptions {
    /// Density for masses computed from geometry, kg/m³.
    pub density: f64,
    /// Effort written for a zero effort limit (unsafe fix), N·m or N.
    pub default_effort: Option<f64>,
}

impl Default for FixOptions {
    fn default() -> Self {
        Self {
            density: DEFAULT_DENSITY,
            default_effort: None,
        }
    }
}

/// Aluminium, kg/m³.
pub const DEFAULT_DENSITY: f64 = 2700.0;

/// How a rule is checked.
#[derive(Clone, Copy)]
pub enum Check {
    /// Reported while the file is read or the model built (`model/`).
    Loader,
    /// A check over the document (runs even when the model cannot be built).
    Document(fn(&Context<'_>, &mut Vec<Diagnostic>)),
    /// A check that needs the model.
    Model(fn(&Context<'_>, &Model, &mut Vec<Diagnostic>)),
    /// The FK/IK round trip (`round_trip.rs`).
    RoundTrip,
    /// Inline suppression comments, judged after every other rule
    /// (`suppress.rs`).
    Suppressions,
}

/// Everything known about a rule.
pub struct RuleSpec {
    /// The rule this spec describes.
    pub rule: Rule,
    /// One line: what the defect is.
    pub summary: &'static str,
    /// Why it matters and what to do, a paragraph or two.
    pub explanation: &'static str,
    /// A minimal URDF fragment that has the defect.
    pub example: &'static str,
    /// How and when the rule is checked.
    pub check: Check,
    /// The fix the rule offers, if any: safe or unsafe, and what it does.
    pub fix: Option<(crate::diagnostic::Safety, &'static str)>,
}

/// Options of a lint run.
#[derive(Debug, Clone, Default)]
pub struct LintOptions {
    /// Rules not to report.
    pub ignore: Vec<Rule>,
    /// Severities other than the rules' defaults.
    pub severity: Vec<(Rule, Severity)>,
}

/// Whether `rule` ran on a document: model rules when the model was
/// built, the round trip when it ran, every other rule always. A
/// suppression of a rule that did not run is not judged (it might have
/// silenced something).
pub fn rule_ran(rule: Rule, model_built: bool, round_trip_ran: bool) -> bool {
    match spec(rule).check {
        Check::Model(_) => model_built,
        Check::RoundTrip => round_trip_ran,
        Check::Document(_) | Check::Loader | Check::Suppressions => true,
    }
}

/// Drops what inline suppressions silence and adds `unused-suppression`
/// findings (placed in their files, `Diagnostic::file`) for those that
/// silence nothing, judging only rules for which `ran` is true and that
/// `ignore` does not name. A finding is matched where users edit it: when
/// `located` is false the findings are in the expanded text and are
/// relocated for the match (their offsets, and fixes, are kept).
pub fn apply_suppressions(
    file: &RobotFile,
    diagnostics: Vec<Diagnostic>,
    ignore: &[Rule],
    ran: impl Fn(Rule) -> bool,
    located: bool,
) -> Vec<Diagnostic> {
    let mut suppressions = suppress::Suppressions::of(file);
    if suppressions.is_empty() {
        return diagnostics;
    }
    let mut kept: Vec<Diagnostic> = diagnostics
        .into_iter()
        .filter(|d| {
            let silenced = if located || file.xacro.is_none() {
                suppressions.silences(d, &file.doc.source)
            } else {
                suppressions.silences(&file.relocate(d.clone()), &file.doc.source)
            };
            !silenced
        })
        .collect();
    if !ignore.contains(&Rule::UnusedSuppression) {
        let unused: Vec<Diagnostic> = suppressions
            .unused(|r| !ignore.contains(&r) && ran(r))
            .into_iter()
            .filter(|d| !suppressions.silences(d, &file.doc.source))
            .collect();
        if !unused.is_empty() {
            kept.extend(unused);
            // In file order, as the rules' findings are.
            let top = file.doc.source.path();
            fn key<'a>(d: &'a Diagnostic, top: &'a Path) -> (&'a Path, usize) {
                (d.file.as_ref().map_or(top, |f| f.path()), d.span.start)
            }
            kept.sort_by(|a, b| key(a, top).cmp(&key(b, top)));
        }
    }
    kept
}

/// The last step of a lint run, on findings already located where users
/// edit them ([`RobotFile::relocate`]): applies the inline suppressions
/// ([`apply_suppressions`]) and sets the severities of `options`.
pub fn finish(
    file: &RobotFile,
    diagnostics: Vec<Diagnostic>,
    options: &LintOptions,
    ran: impl Fn(Rule) -> bool,
) -> Vec<Diagnostic> {
    let mut out = apply_suppressions(file, diagnostics, &options.ignore, ran, true);
    if !options.severity.is_empty() {
        for d in &mut out {
            if let Some((_, s)) = options.severity.iter().find(|(r, _)| *r == d.rule) {
                d.severity = *s;
            }
        }
    }
    out
}

/// Runs every document and model rule; `build_errors` are the model
/// builder's findings when it failed, reported with what reading the
/// document found ([`Document::findings`]). Sorted by position, then code.
pub fn check(
    ctx: &Context<'_>,
    build_errors: &[Diagnostic],
    options: &LintOptions,
) -> Vec<Diagnostic> {
    let mut out: Vec<Diagnostic> = ctx.doc.findings.clone();
    out.extend_from_slice(build_errors);
    for spec in REGISTRY {
        match spec.check {
            Check::Document(f) => f(ctx, &mut out),
            Check::Model(f) => {
                if let Some(model) = ctx.model {
                    f(ctx, model, &mut out);
                }
            }
            Check::Loader | Check::RoundTrip | Check::Suppressions => {}
        }
    }
    out.retain(|d| !options.ignore.contains(&d.rule));
    out.sort_by(|a, b| (a.span.start, a.rule, &a.message).cmp(&(b.span.start, b.rule, &b.message)));
    out.dedup_by(|a, b| a.span == b.span && a.rule == b.rule && a.message == b.message);
    out
}

/// Every mesh file the model refers to that exists (collision meshes only
/// when `collision_only`).
pub fn mesh_paths(model: &Model, collision_only: bool) -> Vec<PathBuf> {
    let mut paths = Vec::new();
    for link in &model.links {
        let visuals = if collision_only {
            &[][..]
        } else {
            &link.visuals[..]
        };
        for g in link.collisions.iter().chain(visuals) {
            if let Shape::Mesh {
                resolution: MeshResolution::Found(p),
                ..
            } = &g.shape
            {
                paths.push(p.clone());
            }
        }
    }
    paths
}

/// Counts by severity.
pub fn count(diagnostics: &[Diagnostic]) -> (usize, usize, usize) {
    let n = |s: Severity| diagnostics.iter().filter(|d| d.severity == s).count();
    (n(Severity::Error), n(Severity::Warning), n(Severity::Info))
}
