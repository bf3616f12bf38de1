//! `urdf-tool.toml`: a repository's settings, found as ruff finds its
//! configuration, and the resolved settings of one input file with where
//! each came from.
//!
//! Owns discovery (from the input's folder up to the repository root, the
//! first folder holding `.git`; or one named file; or none), parsing with
//! located errors (unknown keys and rules are `file:line:column`), and the
//! precedence of command-line flags over the file over defaults. It does
//! not run anything: `validate`, `fix` and the robot loaders take the
//! resolved [`Settings`]. The rules a selector names (`U1`, `ALL`,
//! `missing-inertial`) are [`lint::selector`](crate::lint::selector)'s.
//!
//! Lowest first: `paths` (absolute and displayed paths), `schema` (the
//! tables serde reads), `file` (one [`Config`], checked and located),
//! `discovery` (which file governs a folder), `resolve` (flags over the
//! file over defaults) and `show` (what `urdf-tool config` prints).
//!
//! The file:
//!
//! ```toml
//! exclude = ["build/", "legacy/*.urdf"]      # folder walks, gitignore syntax
//!
//! [lint]
//! select = ["ALL"]                           # codes, names, code prefixes (U1), ALL
//! extend-select = []
//! ignore = ["U208"]
//! fail-on = "warning"
//! severity = { U207 = "error" }
//! per-file-ignores = { "sim/*.urdf" = ["missing-collision"] }
//!
//! [packages]
//! paths = ["../deps"]                        # relative to this file
//!
//! [round-trip]
//! enabled = true
//! samples = 100
//! seed = 0
//! pos-tol = 1e-5                             # m
//! rot-tol = 1e-5                             # rad
//! max-restarts = 200
//! min-success = 1.0
//!
//! [xacro]
//! args = { prefix = "" }                     # every xacro input
//! per-file-args = { "urdf/ur.urdf.xacro" = { ur_type = "ur5e" } }
//! ```

mod discovery;
mod file;
mod paths;
mod resolve;
mod schema;
mod show;

use std::path::Path;

pub use discovery::{Choice, Configs, FILE_NAME};
pub use file::Config;
pub use resolve::{
    Flags, Origin, RoundTripFlags, RoundTripSettings, RuleSetting, Setting, Settings,
};

use crate::diagnostic::LocatedError;
use crate::lint::selector::FlagError;
use paths::absolute;

/// Why the settings of a path cannot be resolved.
#[derive(Debug, thiserror::Error)]
pub enum ResolveError {
    /// A configuration file that cannot be read or is wrong, located.
    #[error(transparent)]
    Config(#[from] LocatedError),
    /// A flag that names no rule.
    #[error(transparent)]
    Flag(#[from] FlagError),
}

/// The settings that apply to `path`: an input file, or a folder (those
/// of a file directly in it).
pub fn settings_for(path: &Path, choice: Choice, flags: &Flags) -> Result<Settings, ResolveError> {
    let configs = Configs::new(choice);
    let (config, file) = if path.is_dir() {
        (configs.for_folder(path)?, absolute(path).join(FILE_NAME))
    } else {
        (configs.for_file(path)?, absolute(path))
    };
    Ok(Settings::resolve(config.as_deref(), &file, flags)?)
}
