//! Whether a mesh file's content differs between the two sides, by SHA-256.
//!
//! A side read from disk finds its meshes as every command does (relative
//! paths, `file://`, `package://` through the package roots). A side read
//! at a git revision reads its meshes at that revision too: the URI is
//! resolved against where the URDF sits in the repository (package roots
//! are the ones found on disk now, mapped into the repository), and the
//! file is read from the commit, all in one `git cat-file` process. A mesh
//! outside the repository is not versioned, so it is read from disk, and a
//! note says so. The same file on disk on both sides is the same content
//! and is not read.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::PathBuf;

use super::git::{Blob, GitError};
use super::side::{Origin, Side};
use crate::located::sha256_hex;
use crate::model::Shape;
use crate::packages::MeshResolution;

/// Where a side's mesh URI leads.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum Location {
    Disk(PathBuf),
    Git { commit: String, path: String },
    Unavailable(String),
}

/// The content of one mesh file: its SHA-256 (lowercase hex), or why not.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Content {
    Sha256(String),
    Unavailable(String),
}

/// What comparing two meshes found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Comparison {
    /// Same bytes (or the same file).
    Same,
    /// Different bytes: the SHA-256 of each, lowercase hex.
    Changed {
        /// SHA-256 of the old file, lowercase hex.
        old: String,
        /// SHA-256 of the new file, lowercase hex.
        new: String,
    },
    /// One side could not be read: why, and which side.
    Unknown(String),
}

/// Mesh locations of both sides and their digests, read once.
pub struct Meshes {
    old: HashMap<String, Location>,
    new: HashMap<String, Location>,
    git: HashMap<(String, String), Content>,
    disk: RefCell<HashMap<PathBuf, Content>>,
    /// Meshes read from disk for a side at a git revision.
    pub notes: Vec<String>,
}

fn mesh_uris(side: &Side) -> Vec<(&str, &MeshResolution)> {
    let mut out: Vec<(&str, &MeshResolution)> = side
        .model
        .links
        .iter()
        .flat_map(|l| l.visuals.iter().chain(&l.collisions))
        .filter_map(|g| match &g.shape {
            Shape::Mesh {
                filename,
                resolution,
                ..
            } => Some((filename.as_str(), resolution)),
            _ => None,
        })
        .collect();
    out.sort_by(|a, b| a.0.cmp(b.0));
    out.dedup_by(|a, b| a.0 == b.0);
    out
}

fn unavailable(resolution: &MeshResolution) -> String {
    match resolution {
        MeshResolution::Found(p) => format!("{} could not be read", p.display()),
        MeshResolution::NotFound(p) => format!("no file at {}", p.display()),
        MeshResolution::UnresolvedPackage { name, searched } => {
            format!("package '{name}' not found: {searched}")
        }
        MeshResolution::UnsupportedUri(uri) => format!("`{uri}` is not a file URI"),
        MeshResolution::OutsideSandbox(p) => {
            format!("{} is outside --sandbox: not read", p.display())
        }
    }
}

/// Where each mesh URI of `side` leads, with notes for meshes a git side
/// reads from disk.
fn locations(side: &Side, notes: &mut Vec<String>) -> HashMap<String, Location> {
    let mut out = HashMap::new();
    // A side at a revision resolves from where the file is in the working
    // tree: its folder and the packages around it are the revision's layout.
    let git_resolver = match &side.origin {
        Origin::Git {
            repo, path_in_repo, ..
        } => Some(side.packages.for_file(&repo.toplevel.join(path_in_repo))),
        Origin::File(_) => None,
    };
    for (uri, resolution) in mesh_uris(side) {
        let location = match &side.origin {
            Origin::File(_) => match resolution {
                MeshResolution::Found(p) => {
                    Location::Disk(p.canonicalize().unwrap_or_else(|_| p.clone()))
                }
                other => Location::Unavailable(unavailable(other)),
            },
            Origin::Git {
                repo, commit, rev, ..
            } => {
                let Some(resolver) = &git_resolver else {
                    continue;
                };
                match resolver.resolve(uri) {
                    MeshResolution::Found(p) | MeshResolution::NotFound(p)
                        if repo.path_in_repo(&p).is_ok() =>
                    {
                        Location::Git {
                            commit: commit.clone(),
                            path: repo.path_in_repo(&p).unwrap_or_default(),
                        }
                    }
                    MeshResolution::Found(p) => {
                        notes.push(format!(
                            "mesh `{uri}` of {rev} is outside the repository ({}): read from disk",
                            p.display()
                        ));
                        Location::Disk(p.canonicalize().unwrap_or(p))
                    }
                    other => Location::Unavailable(unavailable(&other)),
                }
            }
        };
        out.insert(uri.to_string(), location);
    }
    out
}

impl Meshes {
    /// Finds both sides' meshes and reads the ones at git revisions.
    pub fn new(old: &Side, new: &Side, max_file_size: u64) -> Result<Self, GitError> {
        let mut notes = Vec::new();
        let old_locations = locations(old, &mut notes);
        let new_locations = locations(new, &mut notes);
        let mut git = HashMap::new();
        for side in [old, new] {
            let Origin::Git { repo, commit, .. } = &side.origin else {
                continue;
            };
            let which = if std::ptr::eq(side, old) {
                &old_locations
            } else {
                &new_locations
            };
            let mut paths: Vec<String> = which
                .values()
                .filter_map(|l| match l {
                    Location::Git { commit: c, path } if c == commit => Some(path.clone()),
                    _ => None,
                })
                .collect();
            paths.sort();
            paths.dedup();
            let blobs = repo.read(commit, &paths, max_file_size)?;
            for (path, blob) in paths.into_iter().zip(blobs) {
                let content = match blob {
                    Blob::Content(bytes) => Content::Sha256(sha256_hex(&bytes)),
                    Blob::Missing => Content::Unavailable(format!("no file {path} at {commit}")),
                    Blob::NotInStore(why) => Content::Unavailable(format!(
                        "{path} at {commit} is not in the object store ({why})"
                    )),
                    Blob::OutsideTree => {
                        // Through a symbolic link out of the repository:
                        // unversioned, so what is on disk now.
                        let on_disk = repo.toplevel.join(&path);
                        notes.push(format!(
                            "mesh {path} at {commit} leads out of the repository through a symbolic link: read from disk"
                        ));
                        match std::fs::read(&on_disk) {
                            Ok(bytes) => Content::Sha256(sha256_hex(&bytes)),
                            Err(e) => Content::Unavailable(format!("{}: {e}", on_disk.display())),
                        }
                    }
                };
                git.insert((commit.clone(), path), content);
            }
        }
        notes.sort();
        notes.dedup();
        Ok(Self {
            old: old_locations,
            new: new_locations,
            git,
            disk: RefCell::new(HashMap::new()),
            notes,
        })
    }

    fn content(&self, location: &Location) -> Content {
        match location {
            Location::Unavailable(why) => Content::Unavailable(why.clone()),
            Location::Git { commit, path } => self
                .git
                .get(&(commit.clone(), path.clone()))
                .cloned()
                .unwrap_or_else(|| Content::Unavailable(format!("{path} was not read"))),
            Location::Disk(path) => self
                .disk
                .borrow_mut()
                .entry(path.clone())
                .or_insert_with(|| match std::fs::read(path) {
                    Ok(bytes) => Content::Sha256(sha256_hex(&bytes)),
                    Err(e) => Content::Unavailable(format!("{}: {e}", path.display())),
                })
                .clone(),
        }
    }

    /// Compares the mesh `old_uri` of the old side with `new_uri` of the new.
    pub fn compare(&self, old_uri: &str, new_uri: &str) -> Comparison {
        let missing = Location::Unavailable("not a mesh of this file".into());
        let a = self.old.get(old_uri).unwrap_or(&missing);
        let b = self.new.get(new_uri).unwrap_or(&missing);
        if let (Location::Disk(x), Location::Disk(y)) = (a, b)
            && x == y
        {
            return Comparison::Same;
        }
        match (self.content(a), self.content(b)) {
            (Content::Sha256(x), Content::Sha256(y)) if x == y => Comparison::Same,
            (Content::Sha256(old), Content::Sha256(new)) => Comparison::Changed { old, new },
            (Content::Unavailable(why), _) => Comparison::Unknown(format!("old: {why}")),
            (_, Content::Unavailable(why)) => Comparison::Unknown(format!("new: {why}")),
        }
    }
}
