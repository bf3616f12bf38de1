//! The files an expansion reads: xacro files parsed once per path, other
//! texts (YAML) kept for their positions, every path checked against the
//! sandbox and the size limit (or read from the overlay, the only source
//! inside a snapshot), and relative
//! names and `$(find pkg)` resolved as Python xacro resolves them.
//!
//! Owns reading and naming files; what is done with them is the caller's.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::{Expander, OpenError};
use crate::packages::{Found, normalize};
use crate::source::Source;
use crate::xacro::input::{self, InputFile};
use crate::xacro::{Snapshot, Warning};

impl Expander<'_> {
    /// xacro's `abs_filename_spec`: relative to the current file's folder.
    pub(super) fn abs_filename(&self, spec: &str) -> PathBuf {
        let p = Path::new(spec);
        if p.is_absolute() {
            return normalize(p);
        }
        let current = self.files.get(self.current_file() as usize);
        let dir = current
            .and_then(|f| f.source.path().parent())
            .unwrap_or(Path::new(""));
        normalize(&dir.join(p))
    }

    /// The snapshot `path` is in, and `path` relative to its root.
    fn in_snapshot(&self, path: &Path) -> Option<(&Snapshot, PathBuf)> {
        let snapshot = self.options.snapshot.as_deref()?;
        let rel = normalize(&absolute(path))
            .strip_prefix(&snapshot.root)
            .ok()?
            .to_path_buf();
        Some((snapshot, rel))
    }

    /// The files of the snapshot directly in folder `dir`, or None when
    /// `dir` is not in a snapshot (it is on disk).
    pub(super) fn snapshot_files_in(&self, dir: &Path) -> Option<Vec<PathBuf>> {
        let (snapshot, _) = self.in_snapshot(dir)?;
        let dir = normalize(&absolute(dir));
        Some(
            self.options
                .overlay
                .keys()
                .chain(snapshot.withheld.keys())
                .filter(|p| normalize(&absolute(p)).parent() == Some(dir.as_path()))
                .cloned()
                .collect(),
        )
    }

    /// Reads a file (within the sandbox and the size limit), from the
    /// overlay when it holds it; never from disk inside a snapshot.
    pub(super) fn read(&self, path: &Path) -> Result<Source, String> {
        if let Some(text) = self.options.overlay.get(path) {
            return Ok(Source::new(path, text.clone()));
        }
        if let Some((snapshot, rel)) = self.in_snapshot(path) {
            let name = format!("{}:{}", snapshot.name, rel.display());
            return Err(match snapshot.withheld.get(path) {
                Some(why) => format!("{name}: {why}"),
                None => format!("{name} is not at {}", snapshot.name),
            });
        }
        let packages = &self.options.packages;
        if !packages.allows(path) {
            return Err(format!(
                "{} is outside the sandbox {}; not opened",
                path.display(),
                packages
                    .sandbox()
                    .map_or(String::new(), |s| s.display().to_string())
            ));
        }
        Source::read(path, self.options.max_file_size).map_err(|e| e.to_string())
    }

    /// Opens and parses a xacro file (once per path).
    pub fn open(&mut self, path: &Path) -> Result<u32, OpenError> {
        // Messages name files as the user sees them: relative to the
        // current folder when inside it.
        let path = PathBuf::from(crate::source::display_path(&normalize(path)));
        if let Some(&id) = self.file_ids.get(&path) {
            return Ok(id);
        }
        let source = self.read(&path).map_err(OpenError::Io)?;
        self.add_source(source)
    }

    /// Parses a source already read (the top file may come from memory).
    pub fn add_source(&mut self, source: Source) -> Result<u32, OpenError> {
        let path = source.path().to_path_buf();
        let id = self.files.len() as u32;
        match input::parse(source, self.limits().max_nodes) {
            Ok(f) => {
                self.files.push(Arc::new(f));
                self.file_ids.insert(path, id);
                Ok(id)
            }
            Err((source, e)) => {
                self.files.push(Arc::new(InputFile {
                    source: Arc::new(source),
                    nodes: Vec::new(),
                }));
                Err(OpenError::Xml {
                    file: id,
                    offset: e.offset,
                    message: e.message,
                })
            }
        }
    }

    /// Records a file read as text (YAML), for locating errors in it.
    pub(super) fn add_text_file(&mut self, source: Source) -> u32 {
        let id = self.files.len() as u32;
        self.files.push(Arc::new(InputFile {
            source: Arc::new(source),
            nodes: Vec::new(),
        }));
        id
    }

    /// `$(find pkg)`: the package's root folder, absolute, found as
    /// `package://` URIs are (the ament index, package.xml names, folder
    /// names, and the packages enclosing the file that names it).
    pub(super) fn find(&mut self, package: &str) -> Result<String, String> {
        let file = self.current_file();
        let options = self.options;
        let path = self.files[file as usize].source.path().to_path_buf();
        let resolver = self
            .resolvers
            .entry(file)
            .or_insert_with(|| options.packages.for_file(&path));
        match resolver.package_found(package) {
            Ok((root, how)) => {
                let root = normalize(&absolute(&root)).display().to_string();
                if how == Found::FolderName && !self.folder_named.iter().any(|p| p == package) {
                    self.folder_named.push(package.to_string());
                    self.warnings.push(Warning {
                        message: format!(
                            "$(find {package}) is {root}, found by its folder name only: no package.xml names it there, so ROS would not find it"
                        ),
                        file,
                        span: 0..0,
                        frame: self.frame,
                    });
                }
                Ok(root)
            }
            Err(searched) => Err(format!("package '{package}' not found: {searched}")),
        }
    }
}

/// `path` against the current folder.
pub(super) fn absolute(path: &Path) -> PathBuf {
    if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().map_or_else(|_| path.to_path_buf(), |d| d.join(path))
    }
}
