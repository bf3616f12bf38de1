//! Helpers shared by the integration tests.

use std::path::{Path, PathBuf};

use urdf_tool::model::{self, BuildOptions, Document, Model};

pub const ROBOTS: &[&str] = &["ur5", "ur5e", "panda", "xarm7", "tiago"];

/// `../shared/robots`, or None (with the reason printed) when it is absent.
pub fn shared_robots() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/robots");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipped: {} is absent (the shared reference robots)",
            dir.display()
        );
        None
    }
}

pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

pub fn load(path: &Path) -> (Document, Model) {
    let options = BuildOptions {
        packages: urdf_tool::packages::PackageResolver::new(&[], false),
        ..BuildOptions::default()
    };
    model::load(path, u64::MAX, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A shared robot's URDF and its oracle.
pub fn shared_robot(name: &str) -> Option<(PathBuf, serde_json::Value)> {
    let dir = shared_robots()?.join(name);
    let oracle: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("oracle.json")).unwrap()).unwrap();
    let urdf = dir.join(oracle["urdf"].as_str().unwrap());
    Some((urdf, oracle))
}

pub fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

pub fn matrix(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(f64s).collect()
}

/// The oracle's joint names, after checking that they are our model order
/// (Pinocchio's: depth first, child joints in name order).
pub fn oracle_joint_names(oracle: &serde_json::Value, model: &Model, robot: &str) -> Vec<String> {
    let names: Vec<String> = oracle["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .collect();
    let moving: Vec<&str> = model
        .moving_joints
        .iter()
        .map(|&j| model.joints[j].name.as_str())
        .collect();
    assert_eq!(moving, names, "{robot}: joint order");
    names
}

/// The package root of example-robot-data 6.0.0 (69 real URDFs): the
/// `URDF_TOOL_CORPUS` folder, else where `../shared/tools/get-example-robot-data.sh`
/// caches it; None (with the reason printed) when it is absent.
pub fn example_robot_data() -> Option<PathBuf> {
    let cached = || {
        let cache = std::env::var_os("XDG_CACHE_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
        Some(cache.join(
            "urdf-tool-corpus/example-robot-data-6.0.0/cmeel.prefix/share/example-robot-data",
        ))
    };
    let root = std::env::var_os("URDF_TOOL_CORPUS")
        .map(PathBuf::from)
        .or_else(cached)?;
    if root.join("package.xml").is_file() {
        Some(root)
    } else {
        eprintln!(
            "skipped: example-robot-data 6.0.0 is absent at {} (fetch it with ../shared/tools/get-example-robot-data.sh, or set URDF_TOOL_CORPUS)",
            root.display()
        );
        None
    }
}
