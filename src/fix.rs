//! `fix` as a library call: lint, apply the compatible fixes as byte edits,
//! lint the result again, repeat until nothing more applies.
//!
//! Owns which fixes are taken (selection, `--unsafe`, `--strip`) and the
//! record of what was done; the fixes themselves live with their rules.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::diagnostic::edit::{apply, compatible, element_path, removal_range};
use crate::diagnostic::{Diagnostic, Edit, Rule, Safety};
use crate::lint::{self, Context, LintOptions};
use crate::mesh::MeshCache;
use crate::model::{Document, Model, Unreadable};
use crate::robot_file::{OpenOptions, RobotFile};
use crate::source::{Source, SourceError};

/// Blocks `--strip` may remove.
pub const STRIPPABLE: &[&str] = &["gazebo", "transmission", "ros2_control"];

/// How `fix` runs: how the model is built, what fixes may assume, which
/// rules' fixes are taken, and which blocks `--strip` removes.
#[derive(Debug, Clone, Default)]
pub struct FixRun {
    /// The packages and xacro arguments the file is opened with.
    pub open: OpenOptions,
    /// What fixes may assume (density, default effort).
    pub fix: lint::FixOptions,
    /// Only these rules (None: all).
    pub select: Option<Vec<Rule>>,
    /// Rules whose fixes are not taken and whose findings are not listed.
    pub ignore: Vec<Rule>,
    /// Apply fixes marked unsafe too.
    pub unsafe_fixes: bool,
    /// Top-level elements to remove (`gazebo`, `transmission`, `ros2_control`).
    pub strip: Vec<String>,
}

/// One fix that was applied.
#[derive(Debug, Clone, Serialize)]
pub struct Applied {
    /// The rule's code, or `strip` for a block removed by `--strip`.
    pub code: &'static str,
    /// The rule's name, or `strip`.
    pub rule: &'static str,
    /// Whether the fix was safe or unsafe.
    pub safety: Safety,
    /// Where it was, in the text it was applied to (1-based).
    pub line: usize,
    /// 1-based column, in Unicode scalar values.
    pub column: usize,
    /// `joint[elbow]/limit`.
    pub element: String,
    /// What the fix did.
    pub title: String,
    /// The text of the edited region before and after.
    pub before: String,
    /// The text of the edited region after the fix.
    pub after: String,
    /// The file edited, when it is not the input itself (a .xacro source).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
}

/// A finding left as it was, and why.
#[derive(Debug, Clone, Serialize)]
pub struct Unfixed {
    /// The rule's code.
    pub code: &'static str,
    /// The rule's name.
    pub rule: &'static str,
    /// 1-based line of the finding in the fixed text (or in `file`).
    pub line: usize,
    /// 1-based column, in Unicode scalar values.
    pub column: usize,
    /// The finding's message.
    pub message: String,
    /// Why it was not fixed, one line.
    pub reason: String,
    /// The file the finding points into, when it is not the input itself.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
}

/// What [`fix`] did to one text: the text before and after, the fixes
/// applied and the findings left.
#[derive(Debug)]
pub struct Outcome {
    /// The input's path.
    pub path: PathBuf,
    /// The text before.
    pub original: String,
    /// The text after every pass.
    pub fixed: String,
    /// The fixes applied, pass by pass.
    pub applied: Vec<Applied>,
    /// The selected findings the fixed text still has, each with why.
    pub unfixed: Vec<Unfixed>,
    /// Every edit applied in the first pass, in original-text offsets.
    pub first_pass_edits: Vec<Edit>,
    /// Passes that applied edits (later passes apply fixes that overlapped).
    pub passes: usize,
}

impl Outcome {
    /// Whether the fixed text differs from the original.
    pub fn changed(&self) -> bool {
        self.original != self.fixed
    }
}

const MAX_PASSES: usize = 8;

fn selected(run: &FixRun, rule: Rule) -> bool {
    run.select.as_ref().is_none_or(|s| s.contains(&rule)) && !run.ignore.contains(&rule)
}

/// Lints `text` and returns its findings.
fn lint_text(
    path: &Path,
    text: &str,
    run: &FixRun,
    meshes: &mut Option<MeshCache>,
) -> Result<Vec<Diagnostic>, Box<Unreadable>> {
    let doc = Document::parse(Source::new(path, text.to_string())).map_err(Box::new)?;
    Ok(lint_doc(&doc.into(), run, meshes))
}

/// Deletions of the top-level blocks named in `run.strip`.
fn strip_edits(
    path: &Path,
    text: &str,
    run: &FixRun,
) -> Result<Vec<(String, Edit)>, Box<Unreadable>> {
    if run.strip.is_empty() {
        return Ok(Vec::new());
    }
    let doc = Document::parse(Source::new(path, text.to_string())).map_err(Box::new)?;
    Ok(doc
        .root()
        .children()
        .filter(|e| run.strip.iter().any(|s| s == e.name()))
        .map(|e| {
            (
                e.name().to_string(),
                Edit::delete(removal_range(text, e.range())),
            )
        })
        .collect())
}

/// Why `source` is not fixed when it is ISO-8859-1: fixes are written as
/// UTF-8, which would change the encoding its declaration names.
fn latin1_refusal(source: &Source) -> Option<Box<Unreadable>> {
    source.is_latin1().then(|| {
        let d = Diagnostic::new(
            Rule::XmlSyntax,
            0..0,
            "the file is ISO-8859-1, as its XML declaration says: fix writes UTF-8 only and leaves it as it is",
        )
        .with_help("convert it (iconv -f ISO-8859-1 -t UTF-8) and declare encoding=\"UTF-8\", then fix it");
        Box::new(Unreadable {
            source: source.clone(),
            diagnostics: vec![d],
        })
    })
}

/// Repairs `source`; fails only when the file cannot be read as a URDF,
/// or is ISO-8859-1 (fixes are written as UTF-8, which would change the
/// encoding its declaration names).
pub fn fix(source: &Source, run: &FixRun) -> Result<Outcome, Box<Unreadable>> {
    if let Some(refusal) = latin1_refusal(source) {
        return Err(refusal);
    }
    let path = source.path().to_path_buf();
    let original = source.text().to_string();
    let mut text = original.clone();
    let mut meshes = None;
    let mut applied = Vec::new();
    let mut first_pass_edits = Vec::new();
    let mut passes = 0;
    for pass in 0..MAX_PASSES {
        let diagnostics = lint_text(&path, &text, run, &mut meshes)?;
        let current = Source::new(&path, text.clone());
        let candidates = diagnostics.iter().filter(|d| {
            d.fix
                .as_ref()
                .is_some_and(|f| f.safety == Safety::Safe || run.unsafe_fixes)
                && selected(run, d.rule)
        });
        let chosen = compatible(candidates);
        let stripped = if pass == 0 {
            strip_edits(&path, &text, run)?
        } else {
            Vec::new()
        };
        // A fix that touches a stripped block waits for the next pass.
        let strip_ranges: Vec<_> = stripped.iter().map(|(_, e)| e.range.clone()).collect();
        let chosen: Vec<&Diagnostic> = chosen
            .into_iter()
            .filter(|d| {
                d.fix.as_ref().is_some_and(|f| {
                    f.edits.iter().all(|e| {
                        !strip_ranges
                            .iter()
                            .any(|r| r.start < e.range.end && e.range.start < r.end)
                    })
                })
            })
            .collect();
        let mut edits: Vec<&Edit> = chosen
            .iter()
            .flat_map(|d| d.fix.iter().flat_map(|f| &f.edits))
            .collect();
        edits.extend(stripped.iter().map(|(_, e)| e));
        if edits.is_empty() {
            break;
        }
        let tree = crate::xml::parse(&current, Default::default()).ok();
        let root = tree.as_ref().map(|t| t.root(&current));
        for d in &chosen {
            let Some(fix) = &d.fix else { continue };
            applied.push(record(
                &current, root, d.rule, fix.safety, &fix.title, &fix.edits,
            ));
        }
        for (name, e) in &stripped {
            let element = root.map_or_else(|| name.clone(), |r| element_path(r, e.range.start + 1));
            let at = current.line_column(e.range.start);
            applied.push(Applied {
                code: "strip",
                rule: "strip",
                safety: Safety::Safe,
                line: at.line,
                column: at.column,
                element,
                title: format!("remove the <{name}> block (--strip)"),
                before: text[e.range.clone()].to_string(),
                after: String::new(),
                file: None,
            });
        }
        if pass == 0 {
            first_pass_edits = edits.iter().map(|e| (*e).clone()).collect();
        }
        text = apply(&text, &edits);
        passes += 1;
    }
    let remaining = lint_text(&path, &text, run, &mut meshes)?;
    let final_source = Source::new(&path, text.clone());
    let unfixed = remaining
        .iter()
        .filter(|d| selected(run, d.rule))
        .map(|d| {
            let at = final_source.line_column(d.span.start);
            let reason = match &d.fix {
                Some(f) if f.safety == Safety::Unsafe && !run.unsafe_fixes => {
                    format!("unsafe fix, not applied without --unsafe: {}", f.title)
                }
                Some(_) => "its fix could not be applied with the others".to_string(),
                None => d
                    .help
                    .as_deref()
                    .filter(|h| h.starts_with("no fix"))
                    .map_or_else(
                        || "no automatic fix for this rule".to_string(),
                        str::to_string,
                    ),
            };
            Unfixed {
                code: d.rule.code(),
                rule: d.rule.name(),
                line: at.line,
                column: at.column,
                message: d.message.clone(),
                reason,
                file: None,
            }
        })
        .collect();
    Ok(Outcome {
        path,
        original,
        fixed: text,
        applied,
        unfixed,
        first_pass_edits,
        passes,
    })
}

fn record(
    source: &Source,
    root: Option<crate::xml::Element<'_>>,
    rule: Rule,
    safety: Safety,
    title: &str,
    edits: &[Edit],
) -> Applied {
    let start = edits.iter().map(|e| e.range.start).min().unwrap_or(0);
    let end = edits.iter().map(|e| e.range.end).max().unwrap_or(start);
    let shifted: Vec<Edit> = edits
        .iter()
        .map(|e| {
            Edit::replace(
                e.range.start - start..e.range.end - start,
                e.content.clone(),
            )
        })
        .collect();
    let before = source.slice(start..end).to_string();
    let after = apply(&before, &shifted.iter().collect::<Vec<_>>());
    let at = source.line_column(start);
    let element = root.map_or_else(String::new, |root| element_path(root, start));
    Applied {
        code: rule.code(),
        rule: rule.name(),
        safety,
        line: at.line,
        column: at.column,
        element,
        title: title.to_string(),
        before,
        after,
        file: None,
    }
}

/// What [`fix_file`] did to one input.
#[derive(Debug)]
pub struct Written {
    /// The fixes applied.
    pub applied: Vec<Applied>,
    /// The files rewritten: the input, or the xacro sources it reads.
    pub files: Vec<PathBuf>,
}

/// Why [`fix_file`] left an input as it was.
#[derive(Debug, thiserror::Error)]
pub enum FixFileError {
    /// The input could not be read (I/O, or above the size limit).
    #[error(transparent)]
    Source(#[from] SourceError),
    /// Not a URDF (or xacro) that can be read: nothing to fix.
    #[error("{} cannot be read as a URDF", .0.source.path().display())]
    Unreadable(Box<Unreadable>),
    /// A fixed file could not be written; it was left as it was.
    #[error("cannot write {}: {error} (the file was not changed)", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why the write failed.
        error: std::io::Error,
    },
}

/// Applies `run`'s fixes to the input `path` in place (a xacro input: to
/// the sources its expansion reads), each changed file written atomically
/// ([`crate::atomic`]: its mode kept, a symbolic link written through).
/// Files are written one by one: should a write fail, those before it are
/// fixed and the rest untouched.
pub fn fix_file(path: &Path, run: &FixRun, max_file_size: u64) -> Result<Written, FixFileError> {
    let source = Source::read(path, max_file_size)?;
    let write = |path: &Path, text: &str| {
        crate::atomic::write(path, text.as_bytes()).map_err(|error| FixFileError::Write {
            path: path.to_path_buf(),
            error,
        })
    };
    if crate::xacro::is_xacro(path, source.text()) {
        let outcome = fix_xacro(&source, run, max_file_size).map_err(FixFileError::Unreadable)?;
        let mut files = Vec::new();
        for f in outcome.files.iter().filter(|f| f.original != f.fixed) {
            write(&f.path, &f.fixed)?;
            files.push(f.path.clone());
        }
        return Ok(Written {
            applied: outcome.applied,
            files,
        });
    }
    let outcome = fix(&source, run).map_err(FixFileError::Unreadable)?;
    let mut files = Vec::new();
    if outcome.changed() {
        write(path, &outcome.fixed)?;
        files.push(path.to_path_buf());
    }
    Ok(Written {
        applied: outcome.applied,
        files,
    })
}

/// One file a xacro fix changed.
#[derive(Debug)]
pub struct FileChange {
    /// The source file.
    pub path: PathBuf,
    /// Its text before.
    pub original: String,
    /// Its text after the fixes (may equal `original`).
    pub fixed: String,
}

/// What `fix` did to a xacro input: the source files it changed.
#[derive(Debug)]
pub struct XacroOutcome {
    /// Every source file an edit was applied to, each once (in no fixed
    /// order).
    pub files: Vec<FileChange>,
    /// The fixes applied, one entry per source edit.
    pub applied: Vec<Applied>,
    /// The selected findings the fixed expansion still has, each with why,
    /// placed in the xacro sources where they map.
    pub unfixed: Vec<Unfixed>,
}

impl XacroOutcome {
    /// Whether any source file's text differs from its original.
    pub fn changed(&self) -> bool {
        self.files.iter().any(|f| f.original != f.fixed)
    }
}

fn lint_doc(file: &RobotFile, run: &FixRun, meshes: &mut Option<MeshCache>) -> Vec<Diagnostic> {
    let doc = &file.doc;
    let (model, build_errors) = Model::build_lenient(doc, &run.open.build);
    let meshes = meshes.get_or_insert_with(|| {
        model
            .as_ref()
            .map(|m| MeshCache::load(lint::mesh_paths(m, true).iter().map(PathBuf::as_path)))
            .unwrap_or_default()
    });
    let ctx = Context {
        doc,
        model: model.as_ref(),
        meshes,
        fix: &run.fix,
    };
    let diagnostics = lint::check(&ctx, &build_errors, &LintOptions::default());
    // What an inline suppression silences is neither fixed nor listed; one
    // that silences nothing is a finding whose fix removes it (the round
    // trip does not run here, so its suppressions are not judged).
    lint::apply_suppressions(
        file,
        diagnostics,
        &[],
        |rule| lint::rule_ran(rule, model.is_some(), false),
        false,
    )
}

/// Repairs a xacro input by editing its sources: each fix's edits of the
/// expanded URDF are mapped to the literal text they came from (a macro
/// body, a property value, a call-site argument). A value computed by an
/// expression is left, and the finding says which expression computes it.
/// Identical edits from several instances of one macro are made once;
/// differing edits of the same source text are refused.
pub fn fix_xacro(
    top: &Source,
    run: &FixRun,
    max_file_size: u64,
) -> Result<XacroOutcome, Box<Unreadable>> {
    use std::collections::HashMap;
    use std::sync::Arc;

    use crate::xacro::XacroOptions;

    if let Some(refusal) = latin1_refusal(top) {
        return Err(refusal);
    }
    let mut texts: HashMap<PathBuf, String> = HashMap::new();
    let mut originals: Vec<(PathBuf, String)> = Vec::new();
    let mut applied = Vec::new();
    let mut refused: Vec<(Rule, usize, String)> = Vec::new();
    let mut meshes = None;
    let top_path = top.path().to_path_buf();
    let expand = |texts: &HashMap<PathBuf, String>| {
        let options = XacroOptions {
            overlay: Arc::new(texts.clone()),
            ..run.open.xacro(max_file_size)
        };
        let text = texts
            .get(&top_path)
            .cloned()
            .unwrap_or_else(|| top.text().to_string());
        RobotFile::expand(Source::new(&top_path, text), &options).map_err(Box::new)
    };
    for pass in 0..MAX_PASSES {
        let file = expand(&texts)?;
        let Some(expansion) = file.xacro.clone() else {
            break;
        };
        let doc = &file.doc;
        let expanded = doc.source.text();
        let diagnostics = lint_doc(&file, run, &mut meshes);
        let mut candidates: Vec<(Diagnostic, Vec<crate::xacro::SourceEdit>)> = Vec::new();
        for d in diagnostics.iter().filter(|d| {
            d.fix
                .as_ref()
                .is_some_and(|f| f.safety == Safety::Safe || run.unsafe_fixes)
                && selected(run, d.rule)
        }) {
            let Some(fix) = &d.fix else { continue };
            let mapped: Result<Vec<_>, String> = match &d.file {
                // Placed in a source already (an unused suppression), and
                // so are its edits.
                Some(file) => expansion
                    .files
                    .iter()
                    .position(|f| f.source.path() == file.path())
                    .map(|i| {
                        fix.edits
                            .iter()
                            .map(|e| crate::xacro::SourceEdit {
                                file: i as u32,
                                edit: e.clone(),
                            })
                            .collect()
                    })
                    .ok_or_else(|| "its file is not one the expansion read".to_string()),
                None => fix
                    .edits
                    .iter()
                    .map(|e| expansion.map_edit(expanded, e))
                    .collect(),
            };
            match mapped {
                Ok(edits) => candidates.push((d.clone(), edits)),
                Err(why) => refused.push((d.rule, d.span.start, why)),
            }
        }
        if pass == 0 && !run.strip.is_empty() {
            for e in doc.root().children() {
                if run.strip.iter().any(|s| s == e.name()) {
                    let edit = Edit::delete(removal_range(expanded, e.range()));
                    match expansion.map_edit(expanded, &edit) {
                        Ok(se) => {
                            let mut d = Diagnostic::new(
                                Rule::XacroNotExpanded,
                                e.name_range(),
                                format!("<{}> block", e.name()),
                            );
                            d.fix = Some(Box::new(crate::diagnostic::Fix {
                                title: format!("remove the <{}> block (--strip)", e.name()),
                                safety: Safety::Safe,
                                edits: vec![edit],
                            }));
                            candidates.push((d, vec![se]));
                        }
                        Err(why) => refused.push((Rule::XacroNotExpanded, e.range().start, why)),
                    }
                }
            }
        }
        // Take fixes whose source edits agree with those taken so far.
        let mut taken: Vec<crate::xacro::SourceEdit> = Vec::new();
        let mut any_new = false;
        for (d, edits) in &candidates {
            let clash = edits.iter().any(|e| {
                taken.iter().any(|t| {
                    t.file == e.file
                        && t != e
                        && (t.edit.range.start < e.edit.range.end
                            && e.edit.range.start < t.edit.range.end
                            || t.edit.range.start == e.edit.range.start)
                })
            });
            let self_clash = edits.iter().enumerate().any(|(i, a)| {
                edits[i + 1..].iter().any(|b| {
                    a.file == b.file
                        && a != b
                        && (a.edit.range.start < b.edit.range.end
                            && b.edit.range.start < a.edit.range.end
                            || a.edit.range.start == b.edit.range.start)
                })
            });
            if clash || self_clash {
                refused.push((
                    d.rule,
                    d.span.start,
                    "other instances of the same xacro source need a different edit".into(),
                ));
                continue;
            }
            let new: Vec<_> = edits
                .iter()
                .filter(|e| !taken.contains(e))
                .cloned()
                .collect();
            if new.is_empty() {
                continue; // the same edit, made for another instance
            }
            let Some(fix) = &d.fix else { continue };
            for e in &new {
                let source = expansion.source(e.file).map(|s| (**s).clone());
                if let Some(source) = source {
                    let at = source.line_column(e.edit.range.start);
                    let before = source.slice(e.edit.range.clone()).to_string();
                    applied.push(Applied {
                        code: if fix.title.ends_with("(--strip)") {
                            "strip"
                        } else {
                            d.rule.code()
                        },
                        rule: if fix.title.ends_with("(--strip)") {
                            "strip"
                        } else {
                            d.rule.name()
                        },
                        safety: fix.safety,
                        line: at.line,
                        column: at.column,
                        element: if d.file.is_some() {
                            "comment".to_string()
                        } else {
                            element_path(doc.root(), d.span.start)
                        },
                        title: fix.title.clone(),
                        before,
                        after: e.edit.content.clone(),
                        file: Some(crate::source::display_path(source.path())),
                    });
                }
            }
            taken.extend(new);
            any_new = true;
        }
        if !any_new {
            break;
        }
        // Apply per file.
        // In file order (the source map's), so the files are written and
        // listed in the same order on every run.
        let mut by_file: std::collections::BTreeMap<u32, Vec<&Edit>> =
            std::collections::BTreeMap::new();
        for t in &taken {
            by_file.entry(t.file).or_default().push(&t.edit);
        }
        for (file, edits) in by_file {
            let Some(source) = expansion.source(file) else {
                continue;
            };
            let path = source.path().to_path_buf();
            if !originals.iter().any(|(p, _)| *p == path) {
                originals.push((path.clone(), source.text().to_string()));
            }
            let current = texts
                .get(&path)
                .cloned()
                .unwrap_or_else(|| source.text().to_string());
            texts.insert(path, apply(&current, &edits));
        }
    }
    let file = expand(&texts)?;
    let remaining = lint_doc(&file, run, &mut meshes);
    let unfixed = remaining
        .iter()
        .filter(|d| selected(run, d.rule))
        .map(|d| {
            let reason = match &d.fix {
                Some(f) if f.safety == Safety::Unsafe && !run.unsafe_fixes => {
                    format!("unsafe fix, not applied without --unsafe: {}", f.title)
                }
                Some(_) => refused
                    .iter()
                    .find(|(r, at, _)| *r == d.rule && *at == d.span.start)
                    .map_or_else(
                        || "its fix could not be applied with the others".to_string(),
                        |(_, _, why)| format!("not fixed in the xacro source: {why}"),
                    ),
                None => d
                    .help
                    .as_deref()
                    .filter(|h| h.starts_with("no fix"))
                    .map_or_else(
                        || "no automatic fix for this rule".to_string(),
                        str::to_string,
                    ),
            };
            let placed = if d.file.is_some() {
                d.clone()
            } else {
                file.relocate(d.clone())
            };
            let at = placed.start(&file.doc.source);
            Unfixed {
                code: d.rule.code(),
                rule: d.rule.name(),
                line: at.line,
                column: at.column,
                message: d.message.clone(),
                reason,
                file: placed
                    .file
                    .as_ref()
                    .map(|f| crate::source::display_path(f.path())),
            }
        })
        .collect();
    let files = originals
        .into_iter()
        .map(|(path, original)| FileChange {
            fixed: texts
                .get(&path)
                .cloned()
                .unwrap_or_else(|| original.clone()),
            path,
            original,
        })
        .collect();
    Ok(XacroOutcome {
        files,
        applied,
        unfixed,
    })
}
