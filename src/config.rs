//! `urdf-tool.toml`: a repository's settings, found as ruff finds its
//! configuration, and the resolved settings of one input file with where
//! each came from.
//!
//! Owns discovery (from the input's folder up to the repository root, the
//! first folder holding `.git`; or one named file; or none), parsing with
//! located errors (unknown keys and rules are `file:line:column`), and the
//! precedence of command-line flags over the file over defaults. It does
//! not run anything: `validate`, `fix` and the robot loaders take the
//! resolved [`Settings`].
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

use std::collections::{BTreeMap, HashMap};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use ignore::gitignore::{Gitignore, GitignoreBuilder};
use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::diagnostic::{Rule, Severity};
use crate::kinematics::ik::DEFAULT_MAX_RESTARTS;
use crate::lint::LintOptions;
use crate::lint::round_trip::RoundTripOptions;
use crate::located::{self, LocatedError};
use crate::source::Source;

/// The configuration file's name.
pub const FILE_NAME: &str = "urdf-tool.toml";

/// Configuration files are small; a larger one is refused.
const MAX_CONFIG_SIZE: u64 = 1024 * 1024;

/// Which configuration applies.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum Choice {
    /// The nearest `urdf-tool.toml` from each input's folder up to the
    /// repository root.
    #[default]
    Discover,
    /// This file, for every input (`--config FILE`).
    File(PathBuf),
    /// None (`--isolated`).
    Isolated,
}

/// Finds and parses configuration files, each folder and file once.
#[derive(Debug, Default)]
pub struct Configs {
    choice: Choice,
    /// Folder -> the configuration that governs it (discovery).
    by_folder: Mutex<HashMap<PathBuf, Option<Arc<Config>>>>,
    /// The named file, parsed once.
    named: Mutex<Option<Arc<Config>>>,
}

impl Configs {
    /// Finds configurations as `choice` says; nothing is read until asked for.
    pub fn new(choice: Choice) -> Self {
        Self {
            choice,
            ..Self::default()
        }
    }

    /// The configuration that governs the input file `path`, if any.
    pub fn for_file(&self, path: &Path) -> Result<Option<Arc<Config>>, LocatedError> {
        let folder = absolute(path)
            .parent()
            .map_or_else(|| PathBuf::from("/"), Path::to_path_buf);
        self.for_folder(&folder)
    }

    /// The configuration that governs the files of `folder`.
    pub fn for_folder(&self, folder: &Path) -> Result<Option<Arc<Config>>, LocatedError> {
        match &self.choice {
            Choice::Isolated => Ok(None),
            Choice::File(file) => {
                let mut named = self.named.lock().unwrap_or_else(|e| e.into_inner());
                if let Some(c) = named.as_ref() {
                    return Ok(Some(c.clone()));
                }
                let c = Arc::new(Config::read(file)?);
                *named = Some(c.clone());
                Ok(Some(c))
            }
            Choice::Discover => self.discover(&absolute(folder)),
        }
    }

    fn discover(&self, folder: &Path) -> Result<Option<Arc<Config>>, LocatedError> {
        if let Some(found) = self.cached(folder) {
            return Ok(found);
        }
        // Walk up, remembering the folders passed, so each is looked at once.
        let mut passed = Vec::new();
        let mut dir = Some(folder);
        let mut found = None;
        while let Some(d) = dir {
            if let Some(cached) = self.cached(d) {
                found = cached;
                break;
            }
            passed.push(d.to_path_buf());
            let candidate = d.join(FILE_NAME);
            if candidate.is_file() {
                found = Some(Arc::new(Config::read(&display_path(&candidate))?));
                break;
            }
            if d.join(".git").exists() {
                break;
            }
            dir = d.parent();
        }
        let mut map = self.by_folder.lock().unwrap_or_else(|e| e.into_inner());
        for d in passed {
            map.insert(d, found.clone());
        }
        Ok(found)
    }

    fn cached(&self, folder: &Path) -> Option<Option<Arc<Config>>> {
        self.by_folder
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(folder)
            .cloned()
    }
}

/// `path` made absolute against the working folder (no symbolic link is
/// resolved, so a path stays as the user sees it).
fn absolute(path: &Path) -> PathBuf {
    let p = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    // `a/./b` and `a/../b` as the user means them.
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// `path` relative to the working folder when it lies below it, so
/// messages print `robots/urdf-tool.toml:3:1` rather than an absolute path.
fn display_path(path: &Path) -> PathBuf {
    let Ok(cwd) = std::env::current_dir() else {
        return path.to_path_buf();
    };
    match path.strip_prefix(&cwd) {
        Ok(rel) if !rel.as_os_str().is_empty() => rel.to_path_buf(),
        _ => path.to_path_buf(),
    }
}

type List = Spanned<Vec<Spanned<String>>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawConfig {
    exclude: Option<List>,
    lint: Option<RawLint>,
    packages: Option<RawPackages>,
    round_trip: Option<RawRoundTrip>,
    xacro: Option<RawXacro>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawLint {
    select: Option<List>,
    extend_select: Option<List>,
    ignore: Option<List>,
    fail_on: Option<Spanned<String>>,
    severity: Option<BTreeMap<Spanned<String>, Spanned<String>>>,
    per_file_ignores: Option<BTreeMap<Spanned<String>, List>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawPackages {
    paths: Option<List>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawRoundTrip {
    enabled: Option<Spanned<bool>>,
    samples: Option<Spanned<usize>>,
    seed: Option<Spanned<u64>>,
    pos_tol: Option<Spanned<f64>>,
    rot_tol: Option<Spanned<f64>>,
    max_restarts: Option<Spanned<usize>>,
    min_success: Option<Spanned<f64>>,
}

type RawArgs = BTreeMap<Spanned<String>, Spanned<toml::Value>>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawXacro {
    args: Option<RawArgs>,
    per_file_args: Option<BTreeMap<Spanned<String>, Spanned<RawArgs>>>,
}

/// A value and the place in the configuration file that set it.
#[derive(Debug, Clone)]
pub struct At<T> {
    /// The value.
    pub value: T,
    /// `file:line:column` of the value.
    pub at: String,
}

/// Rules named in the file, and where.
type RuleList = Vec<At<Vec<Rule>>>;

/// Xacro arguments (name, value) named in the file, and where.
type ArgList = Vec<At<(String, String)>>;

/// One parsed `urdf-tool.toml`.
#[derive(Debug)]
pub struct Config {
    /// The file, as it is displayed.
    pub path: PathBuf,
    /// Its folder, absolute: globs and package paths are relative to it.
    pub dir: PathBuf,
    exclude: Vec<At<String>>,
    exclude_matcher: Gitignore,
    select: Option<(RuleList, String)>,
    extend_select: RuleList,
    ignore: RuleList,
    fail_on: Option<At<Severity>>,
    severity: Vec<(Rule, At<Severity>)>,
    per_file_ignores: Vec<PerFile<Vec<Rule>>>,
    package_paths: Vec<At<PathBuf>>,
    round_trip: RawRoundTripAt,
    xacro_args: ArgList,
    per_file_args: Vec<PerFile<ArgList>>,
}

/// Settings for the files a glob matches.
#[derive(Debug)]
struct PerFile<T> {
    glob: At<String>,
    matcher: Gitignore,
    value: T,
}

#[derive(Debug, Default)]
struct RawRoundTripAt {
    enabled: Option<At<bool>>,
    samples: Option<At<usize>>,
    seed: Option<At<u64>>,
    pos_tol: Option<At<f64>>,
    rot_tol: Option<At<f64>>,
    max_restarts: Option<At<usize>>,
    min_success: Option<At<f64>>,
}

/// The rules a selector names: `ALL`, a code (`U101`), a name
/// (`missing-inertial`) or a code prefix (`U1`, `U20`); None when it names
/// none.
pub fn rules_named(selector: &str) -> Option<Vec<Rule>> {
    let s = selector.trim();
    if s.eq_ignore_ascii_case("all") {
        return Some(Rule::ALL.to_vec());
    }
    if let Some(r) = Rule::from_code_or_name(s) {
        return Some(vec![r]);
    }
    let is_prefix = s.len() >= 2
        && s.len() < 4
        && s.as_bytes()[0].eq_ignore_ascii_case(&b'u')
        && s[1..].bytes().all(|b| b.is_ascii_digit());
    if !is_prefix {
        return None;
    }
    let rules: Vec<Rule> = Rule::ALL
        .iter()
        .copied()
        .filter(|r| r.code()[1..].starts_with(&s[1..]))
        .collect();
    (!rules.is_empty()).then_some(rules)
}

/// `error`, `warning` or `info`.
pub fn parse_severity(s: &str) -> Option<Severity> {
    match s {
        "error" => Some(Severity::Error),
        "warning" => Some(Severity::Warning),
        "info" => Some(Severity::Info),
        _ => None,
    }
}

impl Config {
    /// Reads and checks `path`; every problem is located in it.
    pub fn read(path: &Path) -> Result<Self, LocatedError> {
        let source = Source::read(path, MAX_CONFIG_SIZE)
            .map_err(|e| LocatedError::file(path, strip_path(&e.to_string(), path)))?;
        Self::parse(&source, &absolute(path))
    }

    /// Parses a configuration held in `source`; `file` is its absolute path.
    pub fn parse(source: &Source, file: &Path) -> Result<Self, LocatedError> {
        let raw: RawConfig = located::parse_as(source, located::Format::Toml)?;
        let dir = file
            .parent()
            .map_or_else(|| PathBuf::from("/"), Path::to_path_buf);
        let at = |span: Range<usize>| source.locate(span.start);
        let err = |span: Range<usize>, m: String| LocatedError::at(source, span.start, m);
        let rule_list = |list: &List| -> Result<RuleList, LocatedError> {
            list.get_ref()
                .iter()
                .map(|s| match rules_named(s.get_ref()) {
                    Some(rules) => Ok(At {
                        value: rules,
                        at: at(s.span()),
                    }),
                    None => Err(err(s.span(), no_rule(s.get_ref()))),
                })
                .collect()
        };
        let glob_matcher = |glob: &Spanned<String>| -> Result<Gitignore, LocatedError> {
            let mut b = GitignoreBuilder::new(&dir);
            b.add_line(None, glob.get_ref())
                .map_err(|e| err(glob.span(), format!("not a glob: {e}")))?;
            b.build()
                .map_err(|e| err(glob.span(), format!("not a glob: {e}")))
        };
        let mut config = Config {
            path: source.path().to_path_buf(),
            dir: dir.clone(),
            exclude: Vec::new(),
            exclude_matcher: Gitignore::empty(),
            select: None,
            extend_select: Vec::new(),
            ignore: Vec::new(),
            fail_on: None,
            severity: Vec::new(),
            per_file_ignores: Vec::new(),
            package_paths: Vec::new(),
            round_trip: RawRoundTripAt::default(),
            xacro_args: Vec::new(),
            per_file_args: Vec::new(),
        };
        if let Some(list) = &raw.exclude {
            let mut b = GitignoreBuilder::new(&dir);
            for g in list.get_ref() {
                glob_matcher(g)?;
                let _ = b.add_line(None, g.get_ref());
                config.exclude.push(At {
                    value: g.get_ref().clone(),
                    at: at(g.span()),
                });
            }
            config.exclude_matcher = b.build().map_err(|e| err(list.span(), e.to_string()))?;
        }
        if let Some(lint) = &raw.lint {
            if let Some(list) = &lint.select {
                config.select = Some((rule_list(list)?, at(list.span())));
            }
            if let Some(list) = &lint.extend_select {
                config.extend_select = rule_list(list)?;
            }
            if let Some(list) = &lint.ignore {
                config.ignore = rule_list(list)?;
            }
            if let Some(f) = &lint.fail_on {
                let value = parse_severity(f.get_ref()).ok_or_else(|| {
                    err(
                        f.span(),
                        format!(
                            "fail-on `{}` is not a severity: error, warning or info",
                            f.get_ref()
                        ),
                    )
                })?;
                config.fail_on = Some(At {
                    value,
                    at: at(f.span()),
                });
            }
            for (rule, severity) in lint.severity.iter().flatten() {
                let r = Rule::from_code_or_name(rule.get_ref())
                    .ok_or_else(|| err(rule.span(), no_rule(rule.get_ref())))?;
                let value = parse_severity(severity.get_ref()).ok_or_else(|| {
                    err(
                        severity.span(),
                        format!(
                            "`{}` is not a severity: error, warning or info",
                            severity.get_ref()
                        ),
                    )
                })?;
                config.severity.push((
                    r,
                    At {
                        value,
                        at: at(rule.span()),
                    },
                ));
            }
            for (glob, list) in lint.per_file_ignores.iter().flatten() {
                let rules = rule_list(list)?.into_iter().flat_map(|a| a.value).collect();
                config.per_file_ignores.push(PerFile {
                    matcher: glob_matcher(glob)?,
                    glob: At {
                        value: glob.get_ref().clone(),
                        at: at(glob.span()),
                    },
                    value: rules,
                });
            }
        }
        if let Some(packages) = &raw.packages {
            for p in packages.paths.iter().flat_map(|l| l.get_ref()) {
                let path = absolute(&dir.join(p.get_ref()));
                config.package_paths.push(At {
                    value: path,
                    at: at(p.span()),
                });
            }
        }
        if let Some(rt) = &raw.round_trip {
            fn take<T: Copy>(v: &Option<Spanned<T>>, source: &Source) -> Option<At<T>> {
                v.as_ref().map(|s| At {
                    value: *s.get_ref(),
                    at: source.locate(s.span().start),
                })
            }
            let positive = |v: &Option<Spanned<f64>>, key: &str| match v {
                Some(s) if !(s.get_ref().is_finite() && *s.get_ref() > 0.0) => Err(err(
                    s.span(),
                    format!("round-trip.{key} must be a positive number"),
                )),
                _ => Ok(()),
            };
            positive(&rt.pos_tol, "pos-tol")?;
            positive(&rt.rot_tol, "rot-tol")?;
            if let Some(s) = &rt.min_success
                && !(0.0..=1.0).contains(s.get_ref())
            {
                return Err(err(
                    s.span(),
                    "round-trip.min-success must be between 0 and 1".into(),
                ));
            }
            config.round_trip = RawRoundTripAt {
                enabled: take(&rt.enabled, source),
                samples: take(&rt.samples, source),
                seed: take(&rt.seed, source),
                pos_tol: take(&rt.pos_tol, source),
                rot_tol: take(&rt.rot_tol, source),
                max_restarts: take(&rt.max_restarts, source),
                min_success: take(&rt.min_success, source),
            };
        }
        if let Some(x) = &raw.xacro {
            let args = |table: &RawArgs| -> Result<ArgList, LocatedError> {
                table
                    .iter()
                    .map(|(name, value)| {
                        let text = match value.get_ref() {
                            toml::Value::String(s) => s.clone(),
                            toml::Value::Integer(i) => i.to_string(),
                            toml::Value::Float(f) => f.to_string(),
                            toml::Value::Boolean(b) => b.to_string(),
                            _ => {
                                return Err(err(
                                    value.span(),
                                    format!(
                                        "xacro argument `{}` must be a string, number or boolean",
                                        name.get_ref()
                                    ),
                                ));
                            }
                        };
                        Ok(At {
                            value: (name.get_ref().clone(), text),
                            at: at(name.span()),
                        })
                    })
                    .collect()
            };
            if let Some(table) = &x.args {
                config.xacro_args = args(table)?;
            }
            for (glob, table) in x.per_file_args.iter().flatten() {
                config.per_file_args.push(PerFile {
                    matcher: glob_matcher(glob)?,
                    glob: At {
                        value: glob.get_ref().clone(),
                        at: at(glob.span()),
                    },
                    value: args(table.get_ref())?,
                });
            }
        }
        Ok(config)
    }

    /// The `exclude` glob that leaves `path` out of a folder walk, if any.
    pub fn excluded(&self, path: &Path, is_dir: bool) -> Option<&str> {
        let path = absolute(path);
        if self.exclude.is_empty() || !path.starts_with(&self.dir) || path == self.dir {
            return None;
        }
        match self
            .exclude_matcher
            .matched_path_or_any_parents(&path, is_dir)
        {
            ignore::Match::Ignore(glob) => Some(glob.original()),
            _ => None,
        }
    }
}

/// Whether `matcher` (rooted at its config's folder) takes the file `path`.
fn matches(matcher: &Gitignore, dir: &Path, path: &Path) -> bool {
    path.starts_with(dir)
        && path != dir
        && matcher.matched_path_or_any_parents(path, false).is_ignore()
}

fn no_rule(s: &str) -> String {
    format!(
        "no rule `{s}`{} (`urdf-tool rules` lists them; a code prefix such as U1, or ALL, selects several)",
        rule_hint(s)
    )
}

/// `"; did you mean 'missing-inertial'?"` for a mistyped rule name or
/// code, or nothing.
pub fn rule_hint(typed: &str) -> String {
    let typed = typed.trim();
    let names = Rule::ALL.iter().map(|r| r.name());
    let codes = Rule::ALL.iter().map(|r| r.code());
    if typed.starts_with(['U', 'u']) && typed[1..].bytes().all(|b| b.is_ascii_digit()) {
        crate::names::hint(&typed.to_ascii_uppercase(), "rules", codes)
    } else {
        crate::names::hint(typed, "rules", names)
    }
}

/// An I/O message without the path in front (the located error prints it).
fn strip_path(message: &str, path: &Path) -> String {
    let p = format!("{}: ", path.display());
    message.strip_prefix(&p).unwrap_or(message).to_string()
}

/// Where a resolved setting came from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Origin {
    /// The built-in default.
    Default,
    /// A command-line flag, e.g. `--fail-on`.
    Flag {
        /// The flag, e.g. `--fail-on`.
        flag: String,
    },
    /// A configuration file, at `file:line:column`.
    Config {
        /// `file:line:column` of the value.
        at: String,
    },
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Origin::Default => f.write_str("default"),
            Origin::Flag { flag } => write!(f, "flag {flag}"),
            Origin::Config { at } => f.write_str(at),
        }
    }
}

/// A resolved value and where it came from.
#[derive(Debug, Clone)]
pub struct Setting<T> {
    /// The value.
    pub value: T,
    /// Where it came from.
    pub origin: Origin,
}

impl<T> Setting<T> {
    fn default(value: T) -> Self {
        Self {
            value,
            origin: Origin::Default,
        }
    }

    fn flag(value: T, flag: &str) -> Self {
        Self {
            value,
            origin: Origin::Flag { flag: flag.into() },
        }
    }

    fn config(at: &At<T>) -> Self
    where
        T: Clone,
    {
        Self {
            value: at.value.clone(),
            origin: Origin::Config { at: at.at.clone() },
        }
    }
}

/// What the command line said; `None` and empty lists: not given.
#[derive(Debug, Clone, Default)]
pub struct Flags {
    /// `--select`: replaces the file's `select` and `extend-select`.
    pub select: Option<Vec<String>>,
    /// `--extend-select`: enabled on top of the file's selection.
    pub extend_select: Vec<String>,
    /// `--ignore`: added to the file's.
    pub ignore: Vec<String>,
    /// `--fail-on`: replaces the file's `fail-on`.
    pub fail_on: Option<Severity>,
    /// `--package-path`: searched before the file's `[packages] paths`.
    pub package_paths: Vec<PathBuf>,
    /// `--arg NAME:=VALUE`: each wins over the file's argument of that name.
    pub xacro_args: Vec<(String, String)>,
    /// `--exclude`: with the file's.
    pub exclude: Vec<String>,
    /// `--samples`, `--seed`, `--pos-tol` and the other round-trip flags.
    pub round_trip: RoundTripFlags,
}

/// The round-trip flags.
#[derive(Debug, Clone, Default)]
pub struct RoundTripFlags {
    /// `--no-round-trip` gives `Some(false)`.
    pub enabled: Option<bool>,
    /// `--samples`: how many random configurations to try.
    pub samples: Option<usize>,
    /// `--seed`: the seed the samples are drawn from.
    pub seed: Option<u64>,
    /// `--pos-tol`: position tolerance, m.
    pub pos_tol: Option<f64>,
    /// `--rot-tol`: rotation tolerance, rad.
    pub rot_tol: Option<f64>,
    /// `--max-restarts`: most IK restarts per sample.
    pub max_restarts: Option<usize>,
    /// `--min-success`: fraction of samples that must pass (0..=1).
    pub min_success: Option<f64>,
}

/// One rule's resolved state.
#[derive(Debug, Clone)]
pub struct RuleSetting {
    /// The rule.
    pub rule: Rule,
    /// Whether it is reported.
    pub enabled: Setting<bool>,
    /// The severity of its findings.
    pub severity: Setting<Severity>,
}

/// The round trip's resolved options.
#[derive(Debug, Clone)]
pub struct RoundTripSettings {
    /// Whether the round trip runs.
    pub enabled: Setting<bool>,
    /// How many random configurations to try.
    pub samples: Setting<usize>,
    /// The seed the samples are drawn from.
    pub seed: Setting<u64>,
    /// m
    pub pos_tol: Setting<f64>,
    /// rad
    pub rot_tol: Setting<f64>,
    /// Most IK restarts per sample.
    pub max_restarts: Setting<usize>,
    /// Fraction of samples that must pass (0..=1).
    pub min_success: Setting<f64>,
}

/// Everything that applies to one input file.
#[derive(Debug, Clone)]
pub struct Settings {
    /// The configuration file used, if any.
    pub config: Option<PathBuf>,
    /// Every rule, in code order.
    pub rules: Vec<RuleSetting>,
    /// Lowest severity that fails the file.
    pub fail_on: Setting<Severity>,
    /// Flags' folders first, then the file's.
    pub package_paths: Vec<Setting<PathBuf>>,
    /// Globs leaving paths out of folder walks: the flags', then the file's.
    pub exclude: Vec<Setting<String>>,
    /// The round trip's options.
    pub round_trip: RoundTripSettings,
    /// In the order given to the expander; one per name.
    pub xacro_args: Vec<Setting<(String, String)>>,
}

/// A flag that names no rule.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{flag} {value}: no such rule{hint} (see `urdf-tool rules`)")]
pub struct FlagError {
    /// The flag, e.g. `--select`.
    pub flag: &'static str,
    /// The value that names no rule.
    pub value: String,
    /// A "did you mean", or empty.
    pub hint: String,
}

/// The rules a `--select`/`--ignore`-style flag names (codes, names,
/// prefixes such as `U2`, or `ALL`), or the first value that names none.
pub fn flag_rules(list: &[String], flag: &'static str) -> Result<Vec<Rule>, FlagError> {
    let mut out = Vec::new();
    for s in list {
        out.extend(rules_named(s).ok_or_else(|| FlagError {
            flag,
            value: s.clone(),
            hint: rule_hint(s),
        })?);
    }
    Ok(out)
}

impl Settings {
    /// The settings of input `file` under `config` (None: defaults) and
    /// the command line's `flags`.
    pub fn resolve(
        config: Option<&Config>,
        file: &Path,
        flags: &Flags,
    ) -> Result<Settings, FlagError> {
        let file = absolute(file);
        let mut rules: Vec<RuleSetting> = Rule::ALL
            .iter()
            .map(|&rule| RuleSetting {
                rule,
                enabled: Setting::default(true),
                severity: Setting::default(rule.default_severity()),
            })
            .collect();
        let set = |rules: &mut Vec<RuleSetting>, which: &[Rule], on: bool, origin: &Origin| {
            for r in rules.iter_mut().filter(|r| which.contains(&r.rule)) {
                r.enabled = Setting {
                    value: on,
                    origin: origin.clone(),
                };
            }
        };
        let from = |at: &str| Origin::Config { at: at.to_string() };
        if let Some(c) = config {
            if let Some((select, at)) = &c.select {
                set(&mut rules, Rule::ALL, false, &from(at));
                for s in select {
                    set(&mut rules, &s.value, true, &from(&s.at));
                }
            }
            for s in &c.extend_select {
                set(&mut rules, &s.value, true, &from(&s.at));
            }
            for s in &c.ignore {
                set(&mut rules, &s.value, false, &from(&s.at));
            }
        }
        if let Some(select) = &flags.select {
            let flag = Origin::Flag {
                flag: "--select".into(),
            };
            set(&mut rules, Rule::ALL, false, &flag);
            set(&mut rules, &flag_rules(select, "--select")?, true, &flag);
        }
        let extend = flag_rules(&flags.extend_select, "--extend-select")?;
        set(
            &mut rules,
            &extend,
            true,
            &Origin::Flag {
                flag: "--extend-select".into(),
            },
        );
        let ignore = flag_rules(&flags.ignore, "--ignore")?;
        set(
            &mut rules,
            &ignore,
            false,
            &Origin::Flag {
                flag: "--ignore".into(),
            },
        );
        let mut fail_on = Setting::default(Severity::Error);
        let mut package_paths: Vec<Setting<PathBuf>> = flags
            .package_paths
            .iter()
            .map(|p| Setting::flag(p.clone(), "--package-path"))
            .collect();
        let mut exclude: Vec<Setting<String>> = flags
            .exclude
            .iter()
            .map(|g| Setting::flag(g.clone(), "--exclude"))
            .collect();
        let rt = &flags.round_trip;
        let defaults = RoundTripOptions::default();
        fn pick<T: Clone>(
            flag: Option<T>,
            name: &str,
            file: &Option<At<T>>,
            default: T,
        ) -> Setting<T> {
            match (flag, file) {
                (Some(v), _) => Setting::flag(v, name),
                (None, Some(at)) => Setting::config(at),
                (None, None) => Setting::default(default),
            }
        }
        let empty = RawRoundTripAt::default();
        let crt = config.map_or(&empty, |c| &c.round_trip);
        let round_trip = RoundTripSettings {
            enabled: pick(rt.enabled, "--no-round-trip", &crt.enabled, true),
            samples: pick(rt.samples, "--samples", &crt.samples, defaults.samples),
            seed: pick(rt.seed, "--seed", &crt.seed, defaults.seed),
            pos_tol: pick(
                rt.pos_tol,
                "--pos-tol",
                &crt.pos_tol,
                defaults.position_tolerance,
            ),
            rot_tol: pick(
                rt.rot_tol,
                "--rot-tol",
                &crt.rot_tol,
                defaults.rotation_tolerance,
            ),
            max_restarts: pick(
                rt.max_restarts,
                "--max-restarts",
                &crt.max_restarts,
                DEFAULT_MAX_RESTARTS,
            ),
            min_success: pick(rt.min_success, "--min-success", &crt.min_success, 1.0),
        };
        let mut xacro_args: Vec<Setting<(String, String)>> = Vec::new();
        let mut put = |arg: Setting<(String, String)>| match xacro_args
            .iter_mut()
            .find(|a| a.value.0 == arg.value.0)
        {
            Some(old) => *old = arg,
            None => xacro_args.push(arg),
        };
        if let Some(c) = config {
            for (r, at) in &c.severity {
                if let Some(s) = rules.iter_mut().find(|s| s.rule == *r) {
                    s.severity = Setting::config(at);
                }
            }
            for pf in &c.per_file_ignores {
                if matches(&pf.matcher, &c.dir, &file) {
                    set(&mut rules, &pf.value, false, &from(&pf.glob.at));
                }
            }
            if let Some(f) = &c.fail_on {
                fail_on = Setting::config(f);
            }
            package_paths.extend(c.package_paths.iter().map(Setting::config));
            exclude.extend(c.exclude.iter().map(Setting::config));
            for a in &c.xacro_args {
                put(Setting::config(a));
            }
            for pf in &c.per_file_args {
                if matches(&pf.matcher, &c.dir, &file) {
                    for a in &pf.value {
                        put(Setting::config(a));
                    }
                }
            }
        }
        for a in &flags.xacro_args {
            put(Setting::flag(a.clone(), "--arg"));
        }
        if let Some(f) = flags.fail_on {
            fail_on = Setting::flag(f, "--fail-on");
        }
        Ok(Settings {
            config: config.map(|c| c.path.clone()),
            rules,
            fail_on,
            package_paths,
            exclude,
            round_trip,
            xacro_args,
        })
    }

    /// The lint options: rules not enabled are ignored, severities
    /// overridden.
    pub fn lint_options(&self) -> LintOptions {
        LintOptions {
            ignore: self
                .rules
                .iter()
                .filter(|r| !r.enabled.value)
                .map(|r| r.rule)
                .collect(),
            severity: self
                .rules
                .iter()
                .filter(|r| r.severity.value != r.rule.default_severity())
                .map(|r| (r.rule, r.severity.value))
                .collect(),
        }
    }

    /// The round trip's options, None when it is off.
    pub fn round_trip_options(&self) -> Option<RoundTripOptions> {
        let rt = &self.round_trip;
        rt.enabled.value.then_some(RoundTripOptions {
            samples: rt.samples.value,
            seed: rt.seed.value,
            position_tolerance: rt.pos_tol.value,
            rotation_tolerance: rt.rot_tol.value,
            max_restarts: rt.max_restarts.value,
        })
    }

    /// The package search folders, in search order.
    pub fn package_paths(&self) -> Vec<PathBuf> {
        self.package_paths.iter().map(|p| p.value.clone()).collect()
    }

    /// The xacro arguments as (name, value), in the order given to the expander.
    pub fn xacro_args(&self) -> Vec<(String, String)> {
        self.xacro_args.iter().map(|a| a.value.clone()).collect()
    }

    /// Every setting as `(key, value, origin)`, in a fixed order, for
    /// `urdf-tool config`. Lists give one entry per item; rules one entry
    /// each that is off or not at its default severity, after the count of
    /// rules on.
    pub fn entries(&self) -> Vec<Entry> {
        use serde_json::json;
        let mut out = Vec::new();
        let mut push = |key: String, value: serde_json::Value, origin: &Origin| {
            out.push(Entry {
                key,
                value,
                origin: origin.clone(),
            });
        };
        let on = self.rules.iter().filter(|r| r.enabled.value).count();
        push(
            "lint.rules-enabled".into(),
            json!(on),
            &if self
                .rules
                .iter()
                .all(|r| r.enabled.origin == Origin::Default)
            {
                Origin::Default
            } else {
                self.rules
                    .iter()
                    .find(|r| r.enabled.origin != Origin::Default)
                    .map_or(Origin::Default, |r| r.enabled.origin.clone())
            },
        );
        // The rules that are off, each with what turned it off.
        for r in &self.rules {
            if !r.enabled.value {
                push(
                    format!("lint.rule.{}", r.rule.code()),
                    json!("off"),
                    &r.enabled.origin,
                );
            }
        }
        for r in &self.rules {
            if r.severity.origin != Origin::Default {
                push(
                    format!("lint.severity.{}", r.rule.code()),
                    json!(r.severity.value.as_str()),
                    &r.severity.origin,
                );
            }
        }
        push(
            "lint.fail-on".into(),
            json!(self.fail_on.value.as_str()),
            &self.fail_on.origin,
        );
        for p in &self.package_paths {
            push(
                "packages.paths".into(),
                json!(p.value.display().to_string()),
                &p.origin,
            );
        }
        for g in &self.exclude {
            push("exclude".into(), json!(g.value), &g.origin);
        }
        let rt = &self.round_trip;
        push(
            "round-trip.enabled".into(),
            json!(rt.enabled.value),
            &rt.enabled.origin,
        );
        push(
            "round-trip.samples".into(),
            json!(rt.samples.value),
            &rt.samples.origin,
        );
        push(
            "round-trip.seed".into(),
            json!(rt.seed.value),
            &rt.seed.origin,
        );
        push(
            "round-trip.pos-tol".into(),
            json!(rt.pos_tol.value),
            &rt.pos_tol.origin,
        );
        push(
            "round-trip.rot-tol".into(),
            json!(rt.rot_tol.value),
            &rt.rot_tol.origin,
        );
        push(
            "round-trip.max-restarts".into(),
            json!(rt.max_restarts.value),
            &rt.max_restarts.origin,
        );
        push(
            "round-trip.min-success".into(),
            json!(rt.min_success.value),
            &rt.min_success.origin,
        );
        for a in &self.xacro_args {
            push(
                format!("xacro.args.{}", a.value.0),
                json!(a.value.1),
                &a.origin,
            );
        }
        out
    }
}

/// One line of `urdf-tool config`.
#[derive(Debug, Clone, Serialize)]
pub struct Entry {
    /// The key, e.g. `lint.fail-on` or `round-trip.samples`.
    pub key: String,
    /// The value, as JSON.
    pub value: serde_json::Value,
    /// Where it came from.
    pub origin: Origin,
}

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

impl Settings {
    /// `urdf-tool config` as text: the file used, then one `key = value`
    /// line per setting with where it came from.
    pub fn render_text(&self) -> String {
        let entries = self.entries();
        let lines: Vec<(String, String)> = entries
            .iter()
            .map(|e| (format!("{} = {}", e.key, e.value), e.origin.to_string()))
            .collect();
        let width = lines
            .iter()
            .map(|(l, _)| l.chars().count())
            .max()
            .unwrap_or(0);
        let mut out = match &self.config {
            Some(p) => format!("config: {}\n", p.display()),
            None => "config: none (defaults and flags only)\n".to_string(),
        };
        for (line, origin) in lines {
            let pad = width - line.chars().count();
            out.push_str(&format!("{line}{:pad$}  # {origin}\n", ""));
        }
        out
    }

    /// `urdf-tool config --format json`: `{"config": PATH or null,
    /// "settings": [{"key", "value", "origin": {"kind", ...}}]}`.
    pub fn render_json(&self) -> String {
        let json = serde_json::json!({
            "config": self.config.as_ref().map(|p| p.display().to_string()),
            "settings": self.entries(),
        });
        serde_json::to_string_pretty(&json).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Config, LocatedError> {
        let source = Source::new(Path::new("urdf-tool.toml"), text.to_string());
        Config::parse(&source, Path::new("/repo/urdf-tool.toml"))
    }

    #[test]
    fn selectors_name_codes_names_prefixes_and_all() {
        assert_eq!(rules_named("U101"), Some(vec![Rule::MissingInertial]));
        assert_eq!(rules_named("u101"), Some(vec![Rule::MissingInertial]));
        assert_eq!(
            rules_named("missing-inertial"),
            Some(vec![Rule::MissingInertial])
        );
        let inertia = rules_named("U1").unwrap();
        assert!(inertia.iter().all(|r| r.code().starts_with("U1")));
        assert_eq!(inertia.len(), 6);
        assert_eq!(rules_named("ALL").unwrap().len(), Rule::ALL.len());
        assert_eq!(rules_named("U9999"), None);
        assert_eq!(rules_named("U8"), None);
        assert_eq!(rules_named("missing"), None);
    }

    #[test]
    fn unknown_keys_are_located_at_the_key() {
        let e = parse("[lint]\nselect = [\"U1\"]\nignroe = [\"U207\"]\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:3:1", "{e}");
        assert!(e.message.contains("unknown field `ignroe`"), "{e}");
        let e = parse("[round-trip]\nsample = 3\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:1", "{e}");
        let e = parse("[lnt]\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:1:2", "{e}");
    }

    #[test]
    fn unknown_rules_and_bad_values_are_located_at_the_value() {
        let e = parse("[lint]\nignore = [\"U207\", \"U999\"]\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:19", "{e}");
        assert!(e.message.starts_with("no rule `U999`"), "{e}");
        let e = parse("[lint.severity]\nU207 = \"fatal\"\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:8", "{e}");
        let e = parse("[lint.severity]\nnope = \"error\"\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:1", "{e}");
        let e = parse("[round-trip]\nmin-success = 2.0\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:15", "{e}");
        let e = parse("[round-trip]\nsamples = \"many\"\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:11", "{e}");
        let e = parse("[xacro.args]\nlist = [1]\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:8", "{e}");
    }

    #[test]
    fn flags_override_the_file_and_the_file_overrides_defaults() {
        let c = parse(
            "[lint]\nfail-on = \"warning\"\nignore = [\"U207\"]\n[round-trip]\nsamples = 7\nseed = 3\n",
        )
        .unwrap();
        let flags = Flags {
            fail_on: Some(Severity::Info),
            round_trip: RoundTripFlags {
                seed: Some(9),
                ..RoundTripFlags::default()
            },
            ..Flags::default()
        };
        let s = Settings::resolve(Some(&c), Path::new("/repo/a.urdf"), &flags).unwrap();
        assert_eq!(s.fail_on.value, Severity::Info);
        assert_eq!(s.round_trip.samples.value, 7);
        assert_eq!(
            s.round_trip.samples.origin,
            Origin::Config {
                at: "urdf-tool.toml:5:11".into()
            }
        );
        assert_eq!(s.round_trip.seed.value, 9);
        assert_eq!(s.round_trip.max_restarts.origin, Origin::Default);
        assert!(
            s.lint_options()
                .ignore
                .contains(&Rule::ZeroConfigurationOutsideLimits)
        );
        // --select replaces the file's selection.
        let flags = Flags {
            select: Some(vec!["U2".into()]),
            ..Flags::default()
        };
        let s = Settings::resolve(Some(&c), Path::new("/repo/a.urdf"), &flags).unwrap();
        let ignored = s.lint_options().ignore;
        assert!(!ignored.contains(&Rule::ZeroConfigurationOutsideLimits));
        assert!(ignored.contains(&Rule::MissingInertial));
    }

    #[test]
    fn per_file_settings_follow_their_globs() {
        let c = parse(
            "[lint.per-file-ignores]\n\"sim/*.urdf\" = [\"U405\"]\n[xacro]\nargs = { a = \"1\", b = 2 }\nper-file-args = { \"ur.urdf.xacro\" = { a = \"x\", c = true } }\n",
        )
        .unwrap();
        let f = Flags {
            xacro_args: vec![("c".into(), "flag".into())],
            ..Flags::default()
        };
        let s = Settings::resolve(Some(&c), Path::new("/repo/sim/arm.urdf"), &f).unwrap();
        assert!(s.lint_options().ignore.contains(&Rule::MissingCollision));
        assert_eq!(
            s.xacro_args(),
            vec![
                ("a".into(), "1".into()),
                ("b".into(), "2".into()),
                ("c".into(), "flag".into())
            ]
        );
        let s = Settings::resolve(Some(&c), Path::new("/repo/x/ur.urdf.xacro"), &f).unwrap();
        assert!(!s.lint_options().ignore.contains(&Rule::MissingCollision));
        assert_eq!(
            s.xacro_args(),
            vec![
                ("a".into(), "x".into()),
                ("b".into(), "2".into()),
                ("c".into(), "flag".into())
            ]
        );
        // Outside the config's folder no glob matches.
        let s = Settings::resolve(Some(&c), Path::new("/elsewhere/sim/arm.urdf"), &f).unwrap();
        assert!(!s.lint_options().ignore.contains(&Rule::MissingCollision));
    }
}
