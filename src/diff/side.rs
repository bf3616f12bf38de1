//! The two inputs of a diff: where each text comes from (a file, or a file
//! as it is at a git revision), its document and model, and how its
//! locations print.

use std::path::{Path, PathBuf};

use super::git::{Blob, GitError, Repo};
use crate::model::{self, BuildOptions, Document, LoadError, Model, ModelError, PackageResolver};
use crate::source::Source;

/// Which robot file to read, as the command line names it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Spec {
    File(PathBuf),
    /// `path` (relative to the current folder, or absolute) as it is in
    /// the commit `rev` of the repository holding it.
    Git {
        rev: String,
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
    File(PathBuf),
    Git {
        repo: Repo,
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
    pub origin: Origin,
    pub doc: Document,
    pub model: Model,
    /// How this side's `package://` URIs resolve.
    pub packages: PackageResolver,
}

/// Why an input could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SideError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Git(#[from] GitError),
    #[error("{label}: no such file at {rev} (commit {commit})")]
    NotAtRevision {
        label: String,
        rev: String,
        commit: String,
    },
}

impl Side {
    /// Reads and builds one input; `packages` resolves its mesh URIs.
    pub fn load(
        spec: &Spec,
        max_file_size: u64,
        packages: &PackageResolver,
    ) -> Result<Self, SideError> {
        let options = BuildOptions {
            packages: packages.clone(),
        };
        match spec {
            Spec::File(path) => {
                let (doc, model) = model::load(path, max_file_size, &options)?;
                Ok(Self {
                    origin: Origin::File(path.clone()),
                    doc,
                    model,
                    packages: packages.clone(),
                })
            }
            Spec::Git { rev, path } => {
                let repo = Repo::discover(path)?;
                let commit = repo.commit(rev)?;
                let path_in_repo = repo.path_in_repo(path)?;
                let label = spec.label();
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
                let doc = Document::parse(source)
                    .map_err(|u| ModelError::Load(LoadError::Invalid(Box::new(u))))?;
                let model = match Model::build(&doc, &options) {
                    Ok(model) => model,
                    Err(diagnostics) => {
                        return Err(ModelError::Build {
                            text: doc.source,
                            diagnostics,
                        }
                        .into());
                    }
                };
                Ok(Self {
                    origin: Origin::Git {
                        repo,
                        rev: rev.clone(),
                        commit,
                        path_in_repo,
                    },
                    doc,
                    model,
                    packages: packages.clone(),
                })
            }
        }
    }

    /// The name locations in this file print with.
    pub fn label(&self) -> String {
        self.doc.source.path().display().to_string()
    }

    /// `label:line:column` of a byte offset.
    pub fn locate(&self, offset: usize) -> String {
        self.doc.source.locate(offset)
    }

    /// `line:column` of a byte offset.
    pub fn line_column(&self, offset: usize) -> crate::source::LineColumn {
        self.doc.source.line_column(offset)
    }

    /// SHA-256 of the text, lowercase hex.
    pub fn sha256(&self) -> String {
        crate::located::sha256_hex(self.doc.source.text().as_bytes())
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
