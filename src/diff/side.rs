//! The two inputs of a diff: where each text comes from (a file, or a file
//! as it is at a git revision), its document and model, and how its
//! locations print.

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::git::{Blob, GitError, Repo};
use crate::diagnostic::Diagnostic;
use crate::model::document::Unreadable;
use crate::model::{Document, LoadError, Model, ModelError};
use crate::packages::PackageResolver;
use crate::packages::normalize;
use crate::robot_file::{self, OpenOptions, RobotFile};
use crate::source::Source;
use crate::xacro::{self, Snapshot, XacroOptions};

/// Which robot file to read, as the command line names it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Spec {
    /// A file on disk (`-`: standard input).
    File(PathBuf),
    /// `path` (relative to the current folder, or absolute) as it is in
    /// the commit `rev` of the repository holding it.
    Git {
        /// The revision, as git reads it (`HEAD~1`, `origin/main`, a hash).
        rev: String,
        /// The file's path.
        path: PathBuf,
    },
}

impl Spec {
    /// `git:REV:PATH` reads PATH at revision REV; anything else is a path
    /// (write `./git:...` for a file whose name starts with `git:`).
    pub fn parse(arg: &str) -> Result<Self, String> {
        let Some(rest) = arg.strip_prefix("git:") else {
            return Ok(Spec::File(PathBuf::from(arg)));
        };
        match rest.split_once(':') {
            Some((rev, path)) if !rev.is_empty() && !path.is_empty() => Ok(Spec::Git {
                rev: rev.to_string(),
                path: PathBuf::from(path),
            }),
            _ => Err(format!(
                "`{arg}`: expected git:REV:PATH, e.g. git:origin/main:robot.urdf"
            )),
        }
    }

    /// What locations in this file print before `:line:column`.
    pub fn label(&self) -> String {
        match self {
            Spec::File(path) => path.display().to_string(),
            Spec::Git { rev, path } => format!("{rev}:{}", path.display()),
        }
    }
}

/// Where a side's text came from.
#[derive(Debug, Clone)]
pub enum Origin {
    /// Read from this file on disk.
    File(PathBuf),
    /// Read from a git revision.
    Git {
        /// The repository it was read from.
        repo: Repo,
        /// The revision as given.
        rev: String,
        /// The full commit id `rev` named when the file was read.
        commit: String,
        /// The file relative to the repository top, `/` separators.
        path_in_repo: String,
    },
}

/// One parsed input.
#[derive(Debug, Clone)]
pub struct Side {
    /// Where the text came from.
    pub origin: Origin,
    /// What locations in this file print before `:line:column`.
    pub label: String,
    /// The URDF, or for a xacro input its expansion (with the source map
    /// that locates everything in the .xacro files).
    pub file: RobotFile,
    /// The model built from `file.doc`.
    pub model: Model,
    /// How this side's `package://` URIs resolve.
    pub packages: PackageResolver,
}

/// Why an input could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SideError {
    /// The file could not be read or gives no model.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Reading from git failed.
    #[error(transparent)]
    Git(#[from] GitError),
    /// The revision has no file at that path.
    #[error("{label}: no such file at {rev} (commit {commit})")]
    NotAtRevision {
        /// The side's label (`REV:PATH`).
        label: String,
        /// The revision as given.
        rev: String,
        /// The full commit id it names.
        commit: String,
    },
}

/// Files a xacro input may include or load, read at the revision with it:
/// by name, since which ones it reads is known only after expanding.
const XACRO_SOURCE_EXTENSIONS: &[&str] = &["xacro", "urdf", "yaml", "yml", "xml"];

/// Options reading the xacro sources of `commit` (named `rev`) in their
/// places in the working tree, and nothing else inside the repository: the
/// `.xacro`, `.urdf`, `.yaml`, `.yml` and `.xml` files up to
/// `max_file_size` bytes; any other file of the commit, and a file it does
/// not have, is an error when an include or `xacro.load_yaml` reads it. A
/// file reached through a symbolic link out of the repository is not
/// versioned: read from disk (within the sandbox of `packages`).
fn snapshot(
    repo: &Repo,
    commit: &str,
    rev: &str,
    max_file_size: u64,
    packages: &PackageResolver,
) -> Result<XacroOptions, GitError> {
    let key = |p: &str| {
        PathBuf::from(crate::source::display_path(&normalize(
            &repo.toplevel.join(p),
        )))
    };
    let mut withheld = HashMap::new();
    let mut wanted = Vec::new();
    for (p, size) in repo.list(commit)? {
        let source = Path::new(&p)
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| XACRO_SOURCE_EXTENSIONS.contains(&e));
        match size {
            _ if !source => {
                withheld.insert(
                    key(&p),
                    format!(
                        "not read at a revision: only .{} files are",
                        XACRO_SOURCE_EXTENSIONS.join(", .")
                    ),
                );
            }
            Some(size) if size > max_file_size => {
                withheld.insert(
                    key(&p),
                    format!(
                        "{size} bytes, above the limit of {max_file_size} bytes (raise it with --max-file-size)"
                    ),
                );
            }
            _ => wanted.push(p),
        }
    }
    let blobs = repo.read(commit, &wanted, max_file_size)?;
    let mut overlay = HashMap::new();
    for (p, blob) in wanted.iter().zip(blobs) {
        let text = match blob {
            Blob::Content(bytes) => String::from_utf8(bytes).map_err(|_| "not UTF-8 text".into()),
            Blob::NotInStore(why) => Err(format!("not in the object store ({why})")),
            Blob::OutsideTree => {
                let on_disk = repo.toplevel.join(p);
                if packages.allows(&on_disk) {
                    Source::read(&on_disk, max_file_size)
                        .map(|s| s.text().to_string())
                        .map_err(|e| e.to_string())
                } else {
                    Err("a symbolic link to outside the sandbox; not opened".into())
                }
            }
            Blob::Missing => Err("a symbolic link that leads to no file".into()),
        };
        match text {
            Ok(text) => overlay.insert(key(p), text),
            Err(why) => withheld.insert(key(p), why),
        };
    }
    Ok(XacroOptions {
        overlay: Arc::new(overlay),
        snapshot: Some(Arc::new(Snapshot {
            root: repo.toplevel.clone(),
            name: rev.to_string(),
            withheld,
        })),
        ..XacroOptions::default()
    })
}

/// `d` located in the file at the revision: its file renamed `REV:path`.
fn at_revision(d: Diagnostic, rev: &str) -> Diagnostic {
    let mut d = d;
    if let Some(file) = &d.file {
        let label = format!("{rev}:{}", crate::source::display_path(file.path()));
        d.file = Some(Arc::new(Source::new(
            Path::new(&label),
            file.text().to_string(),
        )));
    }
    d
}

impl Side {
    /// Reads and builds one input: a URDF or a xacro file (expanded with
    /// `options.xacro_args`); `options.build.packages` resolves its URIs.
    pub fn load(spec: &Spec, max_file_size: u64, options: &OpenOptions) -> Result<Self, SideError> {
        let label = spec.label();
        match spec {
            Spec::File(path) => {
                let (file, model) = robot_file::load(path, max_file_size, options)?;
                Ok(Self {
                    origin: Origin::File(path.clone()),
                    label,
                    file,
                    model,
                    packages: options.build.packages.clone(),
                })
            }
            Spec::Git { rev, path } => {
                let repo = Repo::discover(path)?;
                let commit = repo.commit(rev)?;
                let path_in_repo = repo.path_in_repo(path)?;
                let bytes = match repo
                    .read(&commit, std::slice::from_ref(&path_in_repo), max_file_size)?
                    .pop()
                {
                    Some(Blob::Content(bytes)) => bytes,
                    _ => {
                        return Err(SideError::NotAtRevision {
                            label,
                            rev: rev.clone(),
                            commit,
                        });
                    }
                };
                let source = Source::from_bytes(Path::new(&label), bytes)
                    .map_err(|e| ModelError::Load(LoadError::Source(e)))?;
                let unreadable = |u: Unreadable| {
                    let diagnostics = u
                        .diagnostics
                        .into_iter()
                        .map(|d| at_revision(d, rev))
                        .collect();
                    ModelError::Load(LoadError::Invalid(Box::new(Unreadable {
                        source: u.source,
                        diagnostics,
                    })))
                };
                let file = if xacro::is_xacro(path, source.text()) {
                    // Expanded where the file is in the working tree, so
                    // relative includes and `$(find)` resolve, with every
                    // source file of the revision read in its place.
                    let top = repo.toplevel.join(&path_in_repo);
                    let at_rev =
                        snapshot(&repo, &commit, rev, max_file_size, &options.build.packages)?;
                    let xo = XacroOptions {
                        overlay: at_rev.overlay,
                        snapshot: at_rev.snapshot,
                        ..options.xacro(max_file_size)
                    };
                    RobotFile::expand(Source::new(&top, source.text().to_string()), &xo)
                        .map_err(unreadable)?
                } else {
                    Document::parse(source).map_err(unreadable)?.into()
                };
                let model = match Model::build(&file.doc, &options.build) {
                    Ok(model) => model,
                    Err(diagnostics) => {
                        let diagnostics = diagnostics
                            .into_iter()
                            .map(|d| at_revision(file.relocate(d), rev))
                            .collect();
                        let text = if file.xacro.is_some() {
                            // The expanded text, named as the revision.
                            Source::new(Path::new(&label), file.doc.source.text().to_string())
                        } else {
                            file.doc.source
                        };
                        return Err(ModelError::Build { text, diagnostics }.into());
                    }
                };
                Ok(Self {
                    origin: Origin::Git {
                        repo,
                        rev: rev.clone(),
                        commit,
                        path_in_repo,
                    },
                    label,
                    file,
                    model,
                    packages: options.build.packages.clone(),
                })
            }
        }
    }

    /// `file:line:column` of a span of the document: in the .xacro source
    /// it came from for a xacro input (`REV:file` at a revision).
    pub fn locate(&self, span: &Range<usize>) -> String {
        if let Some(x) = &self.file.xacro
            && let Some(mapped) = x.locate(span)
            && let Some(file) = x.source(mapped.file)
        {
            let at = file.line_column(mapped.span.start);
            let path = crate::source::display_path(file.path());
            return match &self.origin {
                Origin::Git { rev, .. } => format!("{rev}:{path}:{at}"),
                Origin::File(_) => format!("{path}:{at}"),
            };
        }
        format!(
            "{}:{}",
            self.label,
            self.file.doc.source.line_column(span.start)
        )
    }

    /// SHA-256 of the file as read (the top .xacro file for a xacro
    /// input), lowercase hex.
    pub fn sha256(&self) -> String {
        let text = match self.file.xacro.as_ref().and_then(|x| x.source(0)) {
            Some(top) => top.text(),
            None => self.file.doc.source.text(),
        };
        crate::located::sha256_hex(text.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn git_specs_parse_and_plain_paths_stay_paths() {
        assert_eq!(
            Spec::parse("git:origin/main:urdf/robot.urdf").unwrap(),
            Spec::Git {
                rev: "origin/main".into(),
                path: "urdf/robot.urdf".into()
            }
        );
        assert_eq!(
            Spec::parse("robot.urdf").unwrap(),
            Spec::File("robot.urdf".into())
        );
        assert_eq!(
            Spec::parse("./git:odd.urdf").unwrap(),
            Spec::File("./git:odd.urdf".into())
        );
        assert!(Spec::parse("git:HEAD").is_err());
        assert!(Spec::parse("git::robot.urdf").is_err());
        assert_eq!(
            Spec::parse("git:HEAD~1:a.urdf").unwrap().label(),
            "HEAD~1:a.urdf"
        );
    }
}
