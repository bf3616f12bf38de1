//! Mesh URI resolution: relative paths, `file://` URIs and `package://NAME/`
//! found as ROS 2, ROS 1 and Pinocchio find packages.
//!
//! `package://NAME/rest` resolves to `ROOT/rest`, where ROOT is the first of:
//! 1. **ROS 2**: `PREFIX/share/NAME` for the first prefix holding the ament
//!    index marker `PREFIX/share/ament_index/resource_index/packages/NAME`;
//!    prefixes are the `--package-path` folders that are prefixes, then
//!    `AMENT_PREFIX_PATH`, then the prefixes enclosing the URDF.
//! 2. **ROS 1**: the folder whose `package.xml` says `<name>NAME</name>`,
//!    under the `--package-path` folders, then `ROS_PACKAGE_PATH` (searched
//!    as rospack does: recursively, stopping at a package, skipping
//!    `CATKIN_IGNORE`/`COLCON_IGNORE`/`AMENT_IGNORE` folders), then the
//!    package enclosing the URDF (the first folder above it with a
//!    `package.xml`).
//! 3. **Pinocchio**: a folder named NAME: `DIR/NAME` for each package folder
//!    (`--package-path`, `ROS_PACKAGE_PATH`, `PREFIX/share`), then a folder
//!    named NAME above the URDF or beside one of the folders above it, up to
//!    the repository root (the first folder holding `.git`).
//!
//! So a checkout of a description repository needs no flag, and a package
//! whose `package.xml` name differs from its folder and URI name
//! (example-robot-data says `example_robot_descriptions`) resolves as ROS 2
//! and Pinocchio resolve it. `package:///NAME/...` (three slashes) resolves
//! as `package://NAME/...`; the `malformed-package-uri` rule warns about it.
//!
//! Owns the search; it only looks at the file system (and reads
//! `package.xml` names), never loads a mesh, and reads nothing outside
//! `--sandbox`.

use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// Where a mesh URI led.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MeshResolution {
    /// The file exists at this path.
    Found(PathBuf),
    /// The URI was understood but no file is there.
    NotFound(PathBuf),
    /// `package://NAME/...` and no package NAME was found; `searched` says
    /// where the resolver looked, in one line.
    UnresolvedPackage {
        /// The package name in the URI.
        name: String,
        /// Where the resolver looked, in one line.
        searched: String,
    },
    /// A scheme we do not read (`http://`, `model://`, ...).
    UnsupportedUri(String),
    /// The path lies outside `--sandbox`: not looked at.
    OutsideSandbox(PathBuf),
}

impl MeshResolution {
    /// The file's path when it was found; None otherwise.
    pub fn path(&self) -> Option<&Path> {
        match self {
            MeshResolution::Found(p) => Some(p),
            _ => None,
        }
    }
}

/// `package://NAME/rest` split into NAME and rest; `package:///NAME/rest`
/// (an empty authority, which ROS's resource retriever reads as an empty
/// package name) is read as `package://NAME/rest`.
pub fn split_package_uri(uri: &str) -> Option<(&str, &str)> {
    let rest = uri.strip_prefix("package://")?;
    let rest = rest.trim_start_matches('/');
    Some(rest.split_once('/').unwrap_or((rest, "")))
}

/// The ament index marker folder of a prefix.
const AMENT_MARKERS: &str = "share/ament_index/resource_index/packages";
/// Folders below which rospack and colcon look for no package.
const IGNORE_MARKERS: &[&str] = &["CATKIN_IGNORE", "COLCON_IGNORE", "AMENT_IGNORE"];
/// How deep below a search folder package manifests are looked for.
const SCAN_DEPTH: usize = 4;

/// Finds ROS packages for `package://` URIs and `$(find ...)`.
#[derive(Debug, Clone, Default)]
pub struct PackageResolver {
    /// `--package-path` folders, in order.
    dirs: Vec<PathBuf>,
    /// `AMENT_PREFIX_PATH`, when the environment is read.
    ament_prefixes: Option<Vec<PathBuf>>,
    /// `ROS_PACKAGE_PATH`, when the environment is read.
    ros_package_path: Option<Vec<PathBuf>>,
    /// `package.xml` names under `dirs` then `ROS_PACKAGE_PATH`: the first
    /// root found for a name wins.
    manifests: BTreeMap<String, PathBuf>,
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
    /// Explicit `dirs` first (each a package root, a folder holding package
    /// roots at any depth up to four, a ROS 2 install prefix, or a folder
    /// whose subfolders are named as the packages), then, when `use_env`,
    /// `AMENT_PREFIX_PATH` and `ROS_PACKAGE_PATH`.
    pub fn new(dirs: &[PathBuf], use_env: bool) -> Self {
        let env_paths = |var: &str| {
            std::env::var_os(var).map(|v| {
                std::env::split_paths(&v)
                    .filter(|p| !p.as_os_str().is_empty())
                    .collect::<Vec<_>>()
            })
        };
        let mut r = Self {
            dirs: dirs.to_vec(),
            ament_prefixes: use_env.then(|| env_paths("AMENT_PREFIX_PATH").unwrap_or_default()),
            ros_package_path: use_env.then(|| env_paths("ROS_PACKAGE_PATH").unwrap_or_default()),
            ..Self::default()
        };
        let roots: Vec<PathBuf> = r
            .dirs
            .iter()
            .chain(r.ros_package_path.iter().flatten())
            .cloned()
            .collect();
        for d in roots {
            r.scan(&d, SCAN_DEPTH);
        }
        r
    }

    /// Registers the package at `dir` (if it is one) and, `depth` levels
    /// down, the packages below it.
    fn scan(&mut self, dir: &Path, depth: usize) {
        let manifest = dir.join("package.xml");
        if manifest.is_file() {
            if let Some(name) = package_name(&manifest) {
                self.manifests
                    .entry(name)
                    .or_insert_with(|| dir.to_path_buf());
            }
            return;
        }
        if depth == 0 || IGNORE_MARKERS.iter().any(|m| dir.join(m).exists()) {
            return;
        }
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        let mut subdirs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok())
            .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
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

    /// The sandbox folder (canonical); None without `--sandbox`.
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

    /// The resolver for files read by the file at `path` (a URDF or xacro
    /// file): it also finds the packages that enclose it. Caches lookups,
    /// so make one per file.
    pub fn for_file(&self, path: &Path) -> FileResolver<'_> {
        let dir = path.parent().unwrap_or(Path::new(""));
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        FileResolver {
            packages: self,
            dir: dir.to_path_buf(),
            enclosing: RefCell::new(None),
            cache: RefCell::new(HashMap::new()),
        }
    }

    /// The ament prefixes among the explicit folders, then `AMENT_PREFIX_PATH`.
    fn prefixes(&self) -> impl Iterator<Item = &Path> {
        self.dirs
            .iter()
            .filter(|d| d.join(AMENT_MARKERS).is_dir())
            .chain(self.ament_prefixes.iter().flatten())
            .map(PathBuf::as_path)
    }

    /// The folders searched for a subfolder named as the package.
    fn folder_roots(&self) -> impl Iterator<Item = PathBuf> + '_ {
        self.dirs
            .iter()
            .chain(self.ros_package_path.iter().flatten())
            .cloned()
            .chain(
                self.ament_prefixes
                    .iter()
                    .flatten()
                    .map(|p| p.join("share")),
            )
    }

    /// One line saying where a package was looked for.
    fn searched(&self, name: &str, enclosing: &Enclosing) -> String {
        let list = |v: &[PathBuf]| {
            v.iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let env = |v: &Option<Vec<PathBuf>>, var: &str| match v {
            None => format!("{var} (not read)"),
            Some(v) if v.is_empty() => format!("{var} (not set)"),
            Some(v) => format!("{var} ({})", list(v)),
        };
        let explicit = if self.dirs.is_empty() {
            "--package-path (none given)".to_string()
        } else {
            format!("--package-path ({})", list(&self.dirs))
        };
        let above = match &enclosing.top {
            Some(top) => format!("above the file up to {}", top.display()),
            None => "above the file".to_string(),
        };
        format!(
            "looked in {}, {}, {explicit}, and {above} (for an install prefix, an enclosing package.xml and a folder named '{name}')",
            env(&self.ament_prefixes, "AMENT_PREFIX_PATH"),
            env(&self.ros_package_path, "ROS_PACKAGE_PATH"),
        )
    }
}

/// What lies above one file: install prefixes, the enclosing package, and
/// the folders a package named by folder may be found in.
#[derive(Debug, Clone, Default)]
struct Enclosing {
    /// Ancestors (nearest first) that are ROS 2 install prefixes.
    prefixes: Vec<PathBuf>,
    /// The nearest ancestor with a `package.xml`, and its name.
    package: Option<(String, PathBuf)>,
    /// Ancestors, nearest first, up to and including `top`.
    ancestors: Vec<PathBuf>,
    /// Where the walk stopped: the repository root or the sandbox.
    top: Option<PathBuf>,
}

/// A [`PackageResolver`] seen from one file, with the packages enclosing it.
#[derive(Debug)]
pub struct FileResolver<'r> {
    packages: &'r PackageResolver,
    /// The folder of the file; relative URIs start here.
    dir: PathBuf,
    enclosing: RefCell<Option<Enclosing>>,
    cache: RefCell<HashMap<String, PackageLookup>>,
}

/// A package's root and how it was found, or where it was looked for.
pub type PackageLookup = Result<(PathBuf, Found), String>;

/// How a package was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Found {
    /// In the ament index of a ROS 2 install prefix.
    AmentIndex,
    /// By the name a package.xml gives.
    Manifest,
    /// Only by a folder's name (no package.xml names it): Pinocchio's way,
    /// which ROS does not follow.
    FolderName,
}

impl FileResolver<'_> {
    /// The folder relative paths are resolved against.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The package resolver this file resolver uses.
    pub fn packages(&self) -> &PackageResolver {
        self.packages
    }

    fn enclosing(&self) -> std::cell::Ref<'_, Enclosing> {
        if self.enclosing.borrow().is_none() {
            *self.enclosing.borrow_mut() = Some(self.walk_up());
        }
        std::cell::Ref::map(self.enclosing.borrow(), |e| {
            e.as_ref().expect("filled above")
        })
    }

    fn walk_up(&self) -> Enclosing {
        let mut out = Enclosing::default();
        let start = normalize(&absolute(&self.dir));
        let sandbox = self.packages.sandbox();
        for dir in start.ancestors() {
            if sandbox.is_some_and(|s| !dir.starts_with(s)) {
                break;
            }
            out.ancestors.push(dir.to_path_buf());
            if dir.join(AMENT_MARKERS).is_dir() {
                out.prefixes.push(dir.to_path_buf());
            }
            if out.package.is_none() {
                let manifest = dir.join("package.xml");
                if let Some(name) = manifest
                    .is_file()
                    .then(|| package_name(&manifest))
                    .flatten()
                {
                    out.package = Some((name, dir.to_path_buf()));
                }
            }
            if dir.join(".git").exists() {
                out.top = Some(dir.to_path_buf());
                break;
            }
        }
        if out.top.is_none() {
            out.top = out.ancestors.last().cloned();
        }
        out
    }

    /// The root folder of package `name`, or where it was looked for.
    pub fn package(&self, name: &str) -> Result<PathBuf, String> {
        self.package_found(name).map(|(root, _)| root)
    }

    /// The root folder of package `name` and how it was found, or where
    /// it was looked for.
    pub fn package_found(&self, name: &str) -> PackageLookup {
        if let Some(hit) = self.cache.borrow().get(name) {
            return hit.clone();
        }
        let found = self.find(name);
        self.cache
            .borrow_mut()
            .insert(name.to_string(), found.clone());
        found
    }

    fn find(&self, name: &str) -> PackageLookup {
        let p = self.packages;
        let enclosing = self.enclosing();
        let valid = !name.is_empty() && name != "." && name != ".." && !name.contains('\\');
        if valid {
            // 1. ROS 2: the ament index.
            let ament = p
                .prefixes()
                .chain(enclosing.prefixes.iter().map(PathBuf::as_path));
            for prefix in ament {
                if prefix.join(AMENT_MARKERS).join(name).is_file() {
                    return Ok((prefix.join("share").join(name), Found::AmentIndex));
                }
            }
            // 2. ROS 1: package.xml names.
            if let Some(root) = p.manifests.get(name) {
                return Ok((root.clone(), Found::Manifest));
            }
            if let Some((_, root)) = enclosing.package.as_ref().filter(|(n, _)| n == name) {
                return Ok((root.clone(), Found::Manifest));
            }
            // 3. Pinocchio: folders named as the package (a manifest's
            // still, when the folder holds a package.xml).
            let by_folder = |d: PathBuf| {
                let how = if d.join("package.xml").is_file() {
                    Found::Manifest
                } else {
                    Found::FolderName
                };
                Ok((d, how))
            };
            for d in p.folder_roots() {
                if d.file_name().is_some_and(|f| f == name) && d.is_dir() {
                    return by_folder(d);
                }
                let candidate = d.join(name);
                if candidate.is_dir() {
                    return by_folder(candidate);
                }
            }
            for d in &enclosing.ancestors {
                if d.file_name().is_some_and(|f| f == name) {
                    return by_folder(d.clone());
                }
                let candidate = d.join(name);
                if candidate.is_dir() {
                    return by_folder(candidate);
                }
            }
        }
        Err(p.searched(name, &enclosing))
    }

    /// Resolves a mesh `uri` written in the file.
    pub fn resolve(&self, uri: &str) -> MeshResolution {
        let path = if let Some((name, rel)) = split_package_uri(uri) {
            match self.package(name) {
                // `package://NAME//abs/path` is NAME's root + "//abs/path"
                // for ROS 2's resource retriever, a path inside the package:
                // never the absolute path a join would make of it.
                Ok(root) => root.join(rel.trim_start_matches('/')),
                Err(searched) => {
                    return MeshResolution::UnresolvedPackage {
                        name: name.to_string(),
                        searched,
                    };
                }
            }
        } else if let Some(rest) = uri.strip_prefix("file://") {
            PathBuf::from(rest)
        } else if uri.contains("://") {
            return MeshResolution::UnsupportedUri(uri.to_string());
        } else {
            self.dir.join(uri)
        };
        if !self.packages.allows(&path) {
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

    fn write(path: &Path, text: &str) {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }

    fn manifest(name: &str) -> String {
        format!("<package format=\"3\"><name>{name}</name></package>")
    }

    #[test]
    fn package_roots_relative_and_file_uris() {
        let dir = tempfile::tempdir().unwrap();
        let pkg = dir.path().join("some_folder");
        write(&pkg.join("package.xml"), &manifest("my_pkg"));
        write(&pkg.join("meshes/a.stl"), "solid");
        let r = PackageResolver::new(&[dir.path().to_path_buf()], false);
        let f = r.for_file(Path::new("/nowhere/robot.urdf"));
        assert_eq!(
            f.resolve("package://my_pkg/meshes/a.stl"),
            MeshResolution::Found(pkg.join("meshes/a.stl"))
        );
        assert!(matches!(
            f.resolve("package://other/a.stl"),
            MeshResolution::UnresolvedPackage { name, .. } if name == "other"
        ));
        // A doubled slash stays in the package, as ROS 2 reads it.
        assert_eq!(
            f.resolve("package://my_pkg//meshes/a.stl"),
            MeshResolution::Found(pkg.join("meshes/a.stl"))
        );
        assert_eq!(
            f.resolve(&format!(
                "package://my_pkg/{}",
                pkg.join("meshes/a.stl").display()
            )),
            MeshResolution::NotFound(pkg.join(pkg.join("meshes/a.stl").strip_prefix("/").unwrap()))
        );
        let f = r.for_file(&pkg.join("robot.urdf"));
        assert_eq!(
            f.resolve("meshes/a.stl"),
            MeshResolution::Found(pkg.join("meshes/a.stl"))
        );
        let abs = format!("file://{}", pkg.join("meshes/a.stl").display());
        assert!(matches!(f.resolve(&abs), MeshResolution::Found(_)));
        assert!(matches!(
            f.resolve("http://x/a.stl"),
            MeshResolution::UnsupportedUri(_)
        ));
        // The root itself may be passed directly.
        let r2 = PackageResolver::new(std::slice::from_ref(&pkg), false);
        assert_eq!(
            r2.for_file(Path::new("/x.urdf")).package("my_pkg"),
            Ok(pkg.clone())
        );
    }

    /// The layout of example-robot-data as pip installs it: a ROS 2 prefix
    /// whose ament index names the package by its folder, while its
    /// package.xml says another name.
    fn ament_layout(root: &Path) -> PathBuf {
        let prefix = root.join("prefix");
        write(
            &prefix.join("share/ament_index/resource_index/packages/example-robot-data"),
            "",
        );
        let pkg = prefix.join("share/example-robot-data");
        write(
            &pkg.join("package.xml"),
            &manifest("example_robot_descriptions"),
        );
        write(&pkg.join("robots/arm/meshes/a.stl"), "solid");
        write(&pkg.join("robots/arm/urdf/arm.urdf"), "<robot/>");
        prefix
    }

    #[test]
    fn ros2_ament_index_from_a_prefix_and_from_the_enclosing_prefix() {
        let dir = tempfile::tempdir().unwrap();
        let prefix = ament_layout(dir.path());
        let mesh = prefix.join("share/example-robot-data/robots/arm/meshes/a.stl");
        let urdf = prefix.join("share/example-robot-data/robots/arm/urdf/arm.urdf");
        let uri = "package://example-robot-data/robots/arm/meshes/a.stl";
        // A prefix given explicitly, the URDF elsewhere.
        let r = PackageResolver::new(std::slice::from_ref(&prefix), false);
        assert_eq!(
            r.for_file(Path::new("/elsewhere/x.urdf")).resolve(uri),
            MeshResolution::Found(mesh.clone())
        );
        // No flag: the prefix enclosing the URDF.
        let r = PackageResolver::new(&[], false);
        assert_eq!(
            r.for_file(&urdf).resolve(uri),
            MeshResolution::Found(mesh.clone())
        );
        // Three slashes read as two.
        assert_eq!(
            r.for_file(&urdf)
                .resolve("package:///example-robot-data/robots/arm/meshes/a.stl"),
            MeshResolution::Found(mesh)
        );
    }

    #[test]
    fn the_enclosing_package_by_name_and_folders_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let repo = dir.path().join("repo");
        std::fs::create_dir_all(repo.join(".git")).unwrap();
        write(
            &repo.join("desc/package.xml"),
            &manifest("my_robot_description"),
        );
        write(&repo.join("desc/meshes/a.stl"), "solid");
        write(&repo.join("b1_description/meshes/b.stl"), "solid");
        write(&repo.join("desc/urdf/robot.urdf"), "<robot/>");
        // Outside the repository: never found from inside it.
        write(&dir.path().join("outside_pkg/c.stl"), "solid");
        let r = PackageResolver::new(&[], false);
        let f = r.for_file(&repo.join("desc/urdf/robot.urdf"));
        assert_eq!(
            f.resolve("package://my_robot_description/meshes/a.stl"),
            MeshResolution::Found(repo.join("desc/meshes/a.stl"))
        );
        // By folder name: the enclosing folder, or a sibling above.
        assert_eq!(
            f.resolve("package://desc/meshes/a.stl"),
            MeshResolution::Found(repo.join("desc/meshes/a.stl"))
        );
        assert_eq!(
            f.resolve("package://b1_description/meshes/b.stl"),
            MeshResolution::Found(repo.join("b1_description/meshes/b.stl"))
        );
        match f.resolve("package://outside_pkg/c.stl") {
            MeshResolution::UnresolvedPackage { name, searched } => {
                assert_eq!(name, "outside_pkg");
                assert!(
                    searched.contains("AMENT_PREFIX_PATH (not read)"),
                    "{searched}"
                );
                assert!(
                    searched.contains("--package-path (none given)"),
                    "{searched}"
                );
                assert!(
                    searched.contains(&format!("up to {}", repo.display())),
                    "{searched}"
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn ros_package_path_is_searched_recursively_and_ignore_markers_hold() {
        let dir = tempfile::tempdir().unwrap();
        write(
            &dir.path().join("src/repo/pkg_a/package.xml"),
            &manifest("a"),
        );
        write(&dir.path().join("src/skip/COLCON_IGNORE"), "");
        write(
            &dir.path().join("src/skip/pkg_b/package.xml"),
            &manifest("b"),
        );
        let r = PackageResolver::new(&[dir.path().join("src")], false);
        let f = r.for_file(Path::new("/x.urdf"));
        assert_eq!(f.package("a"), Ok(dir.path().join("src/repo/pkg_a")));
        // pkg_b is ignored as a manifest; by folder name it is not a child of src.
        assert!(f.package("b").is_err());
    }

    #[test]
    fn the_sandbox_reads_nothing_outside() {
        let dir = tempfile::tempdir().unwrap();
        let inside = dir.path().join("repo");
        write(&inside.join("meshes/a.stl"), "solid");
        write(&dir.path().join("secret.stl"), "solid");
        write(&dir.path().join("pkg/x.stl"), "solid");
        #[cfg(unix)]
        std::os::unix::fs::symlink(
            dir.path().join("secret.stl"),
            inside.join("meshes/link.stl"),
        )
        .unwrap();
        let r = PackageResolver::new(&[], false).with_sandbox(Some(&inside));
        let f = r.for_file(&inside.join("robot.urdf"));
        assert!(matches!(
            f.resolve("meshes/a.stl"),
            MeshResolution::Found(_)
        ));
        assert!(matches!(
            f.resolve("../secret.stl"),
            MeshResolution::OutsideSandbox(_)
        ));
        let abs = format!("file://{}", dir.path().join("secret.stl").display());
        assert!(matches!(f.resolve(&abs), MeshResolution::OutsideSandbox(_)));
        #[cfg(unix)]
        assert!(matches!(
            f.resolve("meshes/link.stl"),
            MeshResolution::OutsideSandbox(_)
        ));
        // The walk for packages by folder name stays inside the sandbox.
        assert!(matches!(
            f.resolve("package://pkg/x.stl"),
            MeshResolution::UnresolvedPackage { .. }
        ));
        assert_eq!(
            normalize(Path::new("a/b/../../../c")),
            PathBuf::from("../c")
        );
    }
}
