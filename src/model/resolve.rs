//! Mesh URI resolution: relative paths, `file://` URIs and `package://NAME/`
//! through package roots.
//!
//! Owns the search for ROS packages (explicit `--package-path` entries, then
//! `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`), reading `package.xml` names.
//! It only looks at the file system; it never loads a mesh.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Where a mesh URI led.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MeshResolution {
    /// The file exists at this path.
    Found(PathBuf),
    /// The URI was understood but no file is there.
    NotFound(PathBuf),
    /// `package://NAME/...` and no package root named NAME was found.
    UnresolvedPackage(String),
    /// A scheme we do not read (`http://`, `model://`, ...).
    UnsupportedUri(String),
    /// The path lies outside `--sandbox`: not looked at.
    OutsideSandbox(PathBuf),
}

impl MeshResolution {
    pub fn path(&self) -> Option<&Path> {
        match self {
            MeshResolution::Found(p) => Some(p),
            _ => None,
        }
    }
}

/// Maps ROS package names to their root folders.
#[derive(Debug, Clone, Default)]
pub struct PackageResolver {
    packages: BTreeMap<String, PathBuf>,
    /// When set, no file outside this folder (canonical) is read.
    sandbox: Option<PathBuf>,
}

/// `a/b/../c` -> `a/c`, without touching the file system. A path that
/// climbs above its start keeps its leading `..`.
pub fn normalize(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => out.push(c),
            },
            _ => out.push(c),
        }
    }
    out.iter().collect()
}

impl PackageResolver {
    /// Explicit `dirs` first (each a package root whose `package.xml` names
    /// the package, or a folder holding such roots, searched one level deep),
    /// then `ROS_PACKAGE_PATH` (same rule, recursive as ROS 1 does) and
    /// `AMENT_PREFIX_PATH` (`PREFIX/share/NAME`) when `use_env`.
    pub fn new(dirs: &[PathBuf], use_env: bool) -> Self {
        let mut r = Self::default();
        for d in dirs {
            r.scan(d, 1);
        }
        if use_env {
            if let Some(paths) = std::env::var_os("ROS_PACKAGE_PATH") {
                for d in std::env::split_paths(&paths) {
                    r.scan(&d, 4);
                }
            }
            if let Some(paths) = std::env::var_os("AMENT_PREFIX_PATH") {
                for prefix in std::env::split_paths(&paths) {
                    r.scan(&prefix.join("share"), 1);
                }
            }
        }
        r
    }

    /// Registers the package at `dir` (if it is one) and, `depth` levels
    /// down, the packages below it. The first root found for a name wins.
    fn scan(&mut self, dir: &Path, depth: usize) {
        let manifest = dir.join("package.xml");
        if manifest.is_file() {
            let name = package_name(&manifest)
                .or_else(|| dir.file_name().and_then(|n| n.to_str()).map(str::to_string));
            if let Some(name) = name {
                self.packages
                    .entry(name)
                    .or_insert_with(|| dir.to_path_buf());
            }
            return;
        }
        if depth == 0 {
            return;
        }
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        let mut subdirs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_dir())
            .collect();
        subdirs.sort();
        for d in subdirs {
            self.scan(&d, depth - 1);
        }
    }

    /// Refuses to read anything outside `dir` (for CI on untrusted input).
    pub fn with_sandbox(mut self, dir: Option<&Path>) -> Self {
        self.sandbox = dir.map(|d| d.canonicalize().unwrap_or_else(|_| normalize(&absolute(d))));
        self
    }

    pub fn sandbox(&self) -> Option<&Path> {
        self.sandbox.as_deref()
    }

    /// Whether `path` is inside the sandbox (always, without one). Checked
    /// lexically first, so nothing outside is ever touched, then on the
    /// canonical path, so symbolic links cannot lead out.
    pub fn allows(&self, path: &Path) -> bool {
        let Some(sandbox) = &self.sandbox else {
            return true;
        };
        let lexical = normalize(&absolute(path));
        if !lexical.starts_with(sandbox) {
            return false;
        }
        match path.canonicalize() {
            Ok(real) => real.starts_with(sandbox),
            Err(_) => true, // does not exist: nothing to read
        }
    }

    pub fn package_root(&self, name: &str) -> Option<&Path> {
        self.packages.get(name).map(PathBuf::as_path)
    }

    /// Resolves a mesh `uri` written in a URDF that lives in `urdf_dir`.
    pub fn resolve(&self, uri: &str, urdf_dir: &Path) -> MeshResolution {
        let path = if let Some(rest) = uri.strip_prefix("package://") {
            let (name, rel) = rest.split_once('/').unwrap_or((rest, ""));
            match self.package_root(name) {
                Some(root) => root.join(rel),
                None => return MeshResolution::UnresolvedPackage(name.to_string()),
            }
        } else if let Some(rest) = uri.strip_prefix("file://") {
            PathBuf::from(rest)
        } else if uri.contains("://") {
            return MeshResolution::UnsupportedUri(uri.to_string());
        } else {
            urdf_dir.join(uri)
        };
        if !self.allows(&path) {
            return MeshResolution::OutsideSandbox(path);
        }
        if path.is_file() {
            MeshResolution::Found(path)
        } else {
            MeshResolution::NotFound(path)
        }
    }
}

/// `path` made absolute against the current folder (lexically).
fn absolute(path: &Path) -> PathBuf {
    if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().map_or_else(|_| path.to_path_buf(), |d| d.join(path))
    }
}

/// The `<name>` of a `package.xml`.
fn package_name(manifest: &Path) -> Option<String> {
    let text = std::fs::read_to_string(manifest).ok()?;
    let doc = roxmltree::Document::parse(&text).ok()?;
    doc.root_element()
        .children()
        .find(|n| n.has_tag_name("name"))
        .and_then(|n| n.text())
        .map(|t| t.trim().to_string())
        .filter(|t| !t.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_roots_relative_and_file_uris() {
        let dir = tempfile::tempdir().unwrap();
        let pkg = dir.path().join("some_folder");
        std::fs::create_dir_all(pkg.join("meshes")).unwrap();
        std::fs::write(
            pkg.join("package.xml"),
            "<package format=\"3\"><name>my_pkg</name></package>",
        )
        .unwrap();
        std::fs::write(pkg.join("meshes/a.stl"), b"solid").unwrap();
        let r = PackageResolver::new(&[dir.path().to_path_buf()], false);
        assert_eq!(
            r.resolve("package://my_pkg/meshes/a.stl", Path::new("/nowhere")),
            MeshResolution::Found(pkg.join("meshes/a.stl"))
        );
        assert_eq!(
            r.resolve("package://other/a.stl", Path::new("/")),
            MeshResolution::UnresolvedPackage("other".into())
        );
        assert_eq!(
            r.resolve("meshes/a.stl", &pkg),
            MeshResolution::Found(pkg.join("meshes/a.stl"))
        );
        let abs = format!("file://{}", pkg.join("meshes/a.stl").display());
        assert!(matches!(
            r.resolve(&abs, Path::new("/")),
            MeshResolution::Found(_)
        ));
        assert!(matches!(
            r.resolve("http://x/a.stl", Path::new("/")),
            MeshResolution::UnsupportedUri(_)
        ));
        // The root itself may be passed directly.
        let r2 = PackageResolver::new(std::slice::from_ref(&pkg), false);
        assert_eq!(r2.package_root("my_pkg"), Some(pkg.as_path()));
    }

    #[test]
    fn the_sandbox_reads_nothing_outside() {
        let dir = tempfile::tempdir().unwrap();
        let inside = dir.path().join("repo");
        std::fs::create_dir_all(inside.join("meshes")).unwrap();
        std::fs::write(inside.join("meshes/a.stl"), b"solid").unwrap();
        std::fs::write(dir.path().join("secret.stl"), b"solid").unwrap();
        #[cfg(unix)]
        std::os::unix::fs::symlink(
            dir.path().join("secret.stl"),
            inside.join("meshes/link.stl"),
        )
        .unwrap();
        let r = PackageResolver::new(&[], false).with_sandbox(Some(&inside));
        assert!(matches!(
            r.resolve("meshes/a.stl", &inside),
            MeshResolution::Found(_)
        ));
        assert!(matches!(
            r.resolve("../secret.stl", &inside),
            MeshResolution::OutsideSandbox(_)
        ));
        let abs = format!("file://{}", dir.path().join("secret.stl").display());
        assert!(matches!(
            r.resolve(&abs, &inside),
            MeshResolution::OutsideSandbox(_)
        ));
        #[cfg(unix)]
        assert!(matches!(
            r.resolve("meshes/link.stl", &inside),
            MeshResolution::OutsideSandbox(_)
        ));
        assert_eq!(
            normalize(Path::new("a/b/../../../c")),
            PathBuf::from("../c")
        );
    }
}
