//! Helpers shared by the integration tests: fixture paths, loading a URDF,
//! reading the oracles' JSON, and finding the data kept outside the
//! repository (`../shared` beside the checkout, example-robot-data).
//!
//! A test that needs outside data is `#[ignore]`d with a reason naming it, so
//! a fresh clone's `cargo test` counts it as ignored rather than passed; run
//! with `--include-ignored`, the helpers here panic naming every missing path
//! and how to get it, so absent data is a failure, never a silent pass. What
//! the data says (oracles, references) is each test's business, not this
//! file's.

use std::path::{Path, PathBuf};

use urdf_tool::model::{BuildOptions, Model};
use urdf_tool::robot_file::{self, OpenOptions, RobotFile};

/// The robots in `../shared/robots`, each in a folder of its name.
pub const ROBOTS: &[&str] = &["ur5", "ur5e", "panda", "xarm7", "tiago"];

/// How to get `../shared`, said by every panic about it.
const SHARED_HOW: &str =
    "put the shared data folder `shared` beside this checkout (README.md, \"Run the tests\")";

/// How to get example-robot-data, said by every panic about it.
const EXAMPLE_ROBOT_DATA_HOW: &str = "fetch it with `bash ../shared/tools/get-example-robot-data.sh` (or set URDF_TOOL_CORPUS to its package root)";

/// `paths`, after one check that panics naming every one that is not a file,
/// so a run reports all the missing data at once, not only the first.
fn files(paths: Vec<PathBuf>, what: &str, how: &str) -> Vec<PathBuf> {
    let missing: Vec<String> = paths
        .iter()
        .filter(|p| !p.is_file())
        .map(|p| format!("  {}", p.display()))
        .collect();
    assert!(
        missing.is_empty(),
        "{what} missing:\n{}\n{how}",
        missing.join("\n")
    );
    paths
}

/// `../shared/NAME` beside the checkout; panics naming it when it is absent.
pub fn shared_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared")
        .join(name);
    assert!(dir.is_dir(), "{} is absent: {SHARED_HOW}", dir.display());
    dir
}

/// `../shared/robots`, the five reference robots with Pinocchio's numbers.
pub fn shared_robots() -> PathBuf {
    shared_dir("robots")
}

/// `../shared/robots/REL` for each of `rels` (`"panda/panda.urdf"`), each
/// checked to be there.
pub fn shared_robot_files(rels: &[&str]) -> Vec<PathBuf> {
    let dir = shared_robots();
    files(
        rels.iter().map(|r| dir.join(r)).collect(),
        "shared robot files",
        SHARED_HOW,
    )
}

/// `../shared/robots/REL`, checked to be there.
pub fn shared_robot_file(rel: &str) -> PathBuf {
    shared_robot_files(&[rel]).remove(0)
}

/// Each named shared robot's URDF and its oracle, in the order of `names`;
/// one panic names every robot folder, oracle or URDF that is missing.
pub fn shared_robot_each<'a>(names: &[&'a str]) -> Vec<(&'a str, PathBuf, serde_json::Value)> {
    let dir = shared_robots();
    let oracles = files(
        names
            .iter()
            .map(|n| dir.join(n).join("oracle.json"))
            .collect(),
        "shared robot oracles",
        SHARED_HOW,
    );
    let robots: Vec<(&str, PathBuf, serde_json::Value)> = names
        .iter()
        .zip(oracles)
        .map(|(&name, path)| {
            let oracle = read_json(&path);
            let urdf = dir.join(name).join(oracle["urdf"].as_str().unwrap());
            (name, urdf, oracle)
        })
        .collect();
    files(
        robots.iter().map(|r| r.1.clone()).collect(),
        "shared robot URDFs",
        SHARED_HOW,
    );
    robots
}

/// Each named shared robot's `NAME/NAME.urdf` and its workspace reference
/// (`NAME/workspace_ref.json`), in the order of `names`; one panic names
/// every file that is missing.
pub fn shared_robot_references(names: &[&str]) -> Vec<(PathBuf, serde_json::Value)> {
    let rels: Vec<String> = names
        .iter()
        .flat_map(|n| [format!("{n}/{n}.urdf"), format!("{n}/workspace_ref.json")])
        .collect();
    let rels: Vec<&str> = rels.iter().map(String::as_str).collect();
    shared_robot_files(&rels)
        .chunks(2)
        .map(|pair| (pair[0].clone(), read_json(&pair[1])))
        .collect()
}

/// The JSON in `path`; panics naming the file when it is not JSON.
fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A shared robot's URDF and its oracle.
pub fn shared_robot(name: &str) -> (PathBuf, serde_json::Value) {
    let (_, urdf, oracle) = shared_robot_each(&[name]).remove(0);
    (urdf, oracle)
}

/// `fixtures/NAME`, in the repository.
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

/// Reads and builds `path` with no package path given; panics
/// with the path and error when it cannot.
pub fn load(path: &Path) -> (RobotFile, Model) {
    let options = OpenOptions {
        build: BuildOptions {
            packages: urdf_tool::packages::PackageResolver::new(&[], false),
        },
        ..OpenOptions::default()
    };
    robot_file::load(path, u64::MAX, &options).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A JSON array of numbers.
pub fn f64s(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// A JSON array of rows of numbers.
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
/// caches it; panics naming where it looked when it is absent.
pub fn example_robot_data() -> PathBuf {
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
        .or_else(cached)
        .unwrap_or_else(|| {
            panic!("example-robot-data: neither URDF_TOOL_CORPUS nor XDG_CACHE_HOME nor HOME is set; {EXAMPLE_ROBOT_DATA_HOW}")
        });
    files(
        vec![root.join("package.xml")],
        "example-robot-data 6.0.0",
        EXAMPLE_ROBOT_DATA_HOW,
    );
    root
}
