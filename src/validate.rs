//! `validate` as a library call: read each file, build its model, run the
//! rules and the round trip, and collect one report per file.
//!
//! Owns the per-file pipeline and the exit-code policy; rendering is in
//! `render`, the rules in `lint`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;

use crate::config::{Choice, Configs, Flags, Settings};
use crate::diagnostic::LocatedError;
use crate::diagnostic::{Diagnostic, Rule, Severity};
use crate::fix::FixRun;
use crate::kinematics::{Chain, default_tip};
use crate::lint::round_trip::{self, RoundTripOptions, RoundTripReport};
use crate::lint::selector::FlagError;
use crate::lint::{self, Context, LintOptions};
use crate::mesh::MeshCache;
use crate::model::{BuildOptions, Document, LoadError, Model};
use crate::packages::PackageResolver;
use crate::robot_file::{OpenOptions, RobotFile};
use crate::source::Source;

/// How to check one file: building the model, the file size limit, the round
/// trip and the lint rules.
#[derive(Debug, Clone)]
pub struct ValidateOptions {
    /// The packages and xacro arguments the file is opened with.
    pub open: OpenOptions,
    /// Largest file read, bytes (larger files are refused).
    pub max_file_size: u64,
    /// None: no round trip.
    pub round_trip: Option<RoundTripOptions>,
    /// Fraction of round-trip samples that must pass (0..1).
    pub min_success: f64,
    /// The round trip's base link; None: the root link.
    pub base: Option<String>,
    /// The round trip's tip link; None: the leaf below the base with the most
    /// moving joints on its path (see `Chain::select`).
    pub tip: Option<String>,
    /// Round trip on the chain to every leaf below the base.
    pub all_chains: bool,
    /// Which rules not to report and which severities to change.
    pub lint: LintOptions,
}

impl Default for ValidateOptions {
    /// What `urdf-tool validate` does without flags or configuration: the
    /// default file size limit, the default round trip, every sample must
    /// pass, on the default chain.
    fn default() -> Self {
        Self {
            open: OpenOptions::default(),
            max_file_size: crate::source::DEFAULT_MAX_FILE_SIZE,
            round_trip: Some(RoundTripOptions::default()),
            min_success: 1.0,
            base: None,
            tip: None,
            all_chains: false,
            lint: LintOptions::default(),
        }
    }
}

/// What `validate` found in one file.
#[derive(Debug)]
pub struct FileReport {
    /// The file, as given.
    pub path: PathBuf,
    /// The text, when the file could be read (diagnostics point into it).
    pub source: Option<Source>,
    /// The robot's name, when the file could be parsed.
    pub robot: Option<String>,
    /// The findings, rules' and loader's alike (empty: none).
    pub diagnostics: Vec<Diagnostic>,
    /// One report per chain the round trip ran on (empty when it did not run).
    pub round_trips: Vec<RoundTripReport>,
    /// The file could not be checked (unreadable, not a URDF, bad options):
    /// exit code 2.
    pub fatal: bool,
    /// An error with no place in the file (I/O, size, a chain that does not exist).
    pub error: Option<String>,
    /// Why the file is no robot, when it is none (a xacro library of
    /// macros or properties): nothing was checked, and the output formats
    /// count it apart from the robots.
    pub library: Option<String>,
}

impl FileReport {
    fn failed(
        path: &Path,
        source: Option<Source>,
        diagnostics: Vec<Diagnostic>,
        error: Option<String>,
    ) -> Self {
        Self {
            path: path.to_path_buf(),
            source,
            robot: None,
            diagnostics,
            round_trips: Vec::new(),
            fatal: true,
            error,
            library: None,
        }
    }

    /// Whether any finding reaches `fail_on`.
    pub fn fails(&self, fail_on: Severity) -> bool {
        self.diagnostics.iter().any(|d| d.severity >= fail_on)
    }
}

/// What [`collect_files`] found.
#[derive(Debug, Clone, Default)]
pub struct Collected {
    /// Robot files: files named as given, then each folder's in path order.
    pub files: Vec<PathBuf>,
    /// Files and folders a folder walk left out, each with why; folders are
    /// listed, not what is inside them.
    pub skipped: Vec<Skipped>,
}

/// A path a folder walk did not enter or take.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Skipped {
    /// The file or folder left out.
    pub path: PathBuf,
    /// Why it was left out.
    pub why: SkipReason,
}

/// Why a folder walk left a path out.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SkipReason {
    /// A name starting with `.` (`.git/`, editor files).
    Hidden,
    /// Matched by `.gitignore`, `.ignore` or git's exclude files.
    Ignored,
    /// Matched by `--exclude GLOB`.
    Excluded(String),
    /// A folder holding one of [`IGNORE_MARKERS`] (colcon, ament and catkin
    /// leave such folders out of a workspace; so does the walk).
    Marker(&'static str),
    /// Matched by a glob of the `exclude` list of a configuration file.
    Config {
        /// The glob that matched.
        glob: String,
        /// The configuration file that lists it.
        config: PathBuf,
    },
}

impl SkipReason {
    /// A short name of the reason: `hidden`, `.gitignore`, `--exclude`,
    /// `exclude` or the marker file's name.
    pub fn as_str(&self) -> &str {
        match self {
            SkipReason::Hidden => "hidden",
            SkipReason::Ignored => ".gitignore",
            SkipReason::Marker(name) => name,
            SkipReason::Excluded(_) => "--exclude",
            SkipReason::Config { .. } => "exclude",
        }
    }
}

/// Whether a walked file may be a robot: `*.urdf` and `*.xacro` (any
/// case), but not MoveIt's semantic descriptions (`*.srdf.xacro`: a
/// `<robot>` of groups, not of links). Each is opened; a xacro file whose
/// expansion is no robot (a library of macros or properties, see
/// [`crate::robot_file`]) is counted apart and not checked, since the
/// robots that include it are.
pub fn is_description_file(path: &Path) -> bool {
    path.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
        let n = n.to_ascii_lowercase();
        (n.ends_with(".urdf") || n.ends_with(".xacro")) && !n.ends_with(".srdf.xacro")
    })
}

/// Files that leave the folder holding them out of a colcon, ament or
/// catkin workspace; a folder walk leaves it out too (a workspace root
/// would otherwise show each finding of `src/` again in `build/` and
/// `install/`).
pub const IGNORE_MARKERS: &[&str] = &["COLCON_IGNORE", "AMENT_IGNORE", "CATKIN_IGNORE"];

/// The ignore marker `dir` holds, if any.
fn ignore_marker(dir: &Path) -> Option<&'static str> {
    IGNORE_MARKERS
        .iter()
        .find(|m| dir.join(m).is_file())
        .copied()
}

/// The robot files named by `paths`: files as given (whatever their name,
/// ignored or not), folders walked as ripgrep walks them: `.gitignore`,
/// `.ignore` and hidden names are skipped, and so is anything matching an
/// `exclude` glob (gitignore syntax, relative to the folder) or an
/// `exclude` glob of the configuration governing a folder (`configs`; a
/// configuration that cannot be read excludes nothing here, and its error
/// is reported when a file under it is checked). Output order is stable:
/// as given, each folder's files sorted by path.
pub fn collect_files(
    paths: &[PathBuf],
    exclude: &[String],
    configs: Option<&Arc<Configs>>,
) -> Result<Collected, String> {
    let config_excludes = |path: &Path, is_dir: bool| -> Option<SkipReason> {
        let c = configs?.for_folder(path.parent()?).ok()??;
        let glob = c.excluded(path, is_dir)?;
        Some(SkipReason::Config {
            glob: glob.to_string(),
            config: c.path.clone(),
        })
    };
    let mut out = Collected::default();
    for p in paths {
        if !p.is_dir() {
            out.files.push(p.clone());
            continue;
        }
        let matcher = |globs: &[String]| {
            let mut b = ignore::overrides::OverrideBuilder::new(p);
            for glob in globs {
                b.add(&format!("!{glob}"))
                    .map_err(|e| format!("--exclude {glob}: {e}"))?;
            }
            b.build().map_err(|e| e.to_string())
        };
        let overrides = matcher(exclude)?;
        // One matcher per glob, to name the glob that left a path out.
        let each: Vec<(&String, ignore::overrides::Override)> = exclude
            .iter()
            .map(|g| Ok((g, matcher(std::slice::from_ref(g))?)))
            .collect::<Result<_, String>>()?;
        let mut walker = ignore::WalkBuilder::new(p);
        walker
            .overrides(overrides.clone())
            .sort_by_file_name(|a, b| a.cmp(b));
        let configs = configs.cloned();
        walker.filter_entry(move |e| {
            let is_dir = e.file_type().is_some_and(|t| t.is_dir());
            if e.depth() == 0 {
                return true;
            }
            if is_dir && ignore_marker(e.path()).is_some() {
                return false;
            }
            let Some(configs) = &configs else {
                return true;
            };
            !e.path().parent().is_some_and(|parent| {
                configs
                    .for_folder(parent)
                    .ok()
                    .flatten()
                    .is_some_and(|c| c.excluded(e.path(), is_dir).is_some())
            })
        });
        let walker = walker.build();
        let mut visited_dirs = std::collections::BTreeSet::new();
        let mut found = Vec::new();
        for entry in walker.flatten() {
            let path = entry.path().to_path_buf();
            if entry.file_type().is_some_and(|t| t.is_dir()) {
                visited_dirs.insert(path);
            } else if is_description_file(&path) {
                found.push(path);
            }
        }
        // What the walk left out: the children of the folders it entered
        // that it neither entered nor took.
        let taken: std::collections::BTreeSet<&PathBuf> = found.iter().collect();
        for dir in &visited_dirs {
            let Ok(children) = std::fs::read_dir(dir) else {
                continue;
            };
            let mut children: Vec<(PathBuf, bool)> = children
                .flatten()
                .map(|e| (e.path(), e.file_type().is_ok_and(|t| t.is_dir())))
                .collect();
            children.sort();
            for (child, is_dir) in children {
                let left_out = if is_dir {
                    !visited_dirs.contains(&child)
                } else {
                    is_description_file(&child) && !taken.contains(&child)
                };
                // A VCS folder is never a robot: not worth a word.
                if !left_out || (is_dir && child.file_name().is_some_and(|n| n == ".git")) {
                    continue;
                }
                let hidden = child
                    .file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with('.'));
                let excluded_by = each
                    .iter()
                    .find(|(_, m)| m.matched(&child, is_dir).is_ignore())
                    .map(|(g, _)| (*g).clone());
                let marker = is_dir.then(|| ignore_marker(&child)).flatten();
                let why = match (excluded_by, marker) {
                    (Some(glob), _) => SkipReason::Excluded(glob),
                    (None, Some(marker)) => SkipReason::Marker(marker),
                    (None, None) if hidden => SkipReason::Hidden,
                    (None, None) => config_excludes(&child, is_dir).unwrap_or(SkipReason::Ignored),
                };
                out.skipped.push(Skipped { path: child, why });
            }
        }
        found.sort();
        out.files.extend(found);
    }
    Ok(out)
}

/// Validates every file, in parallel; reports come back in input order.
pub fn validate(paths: &[PathBuf], options: &ValidateOptions) -> Vec<FileReport> {
    paths
        .par_iter()
        .map(|p| validate_file(p, options))
        .collect()
}

/// How a run chooses each file's settings: the configuration files, the
/// command line, and what no configuration file sets.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Which configuration files to read.
    pub config: Choice,
    /// The command line's settings, over the configuration files'.
    pub flags: Flags,
    /// Read no file outside this folder.
    pub sandbox: Option<PathBuf>,
    /// Largest file read, bytes.
    pub max_file_size: u64,
    /// The round trip's base link; None: the root link.
    pub base: Option<String>,
    /// The round trip's tip link; None: chosen as `Chain::select` does.
    pub tip: Option<String>,
    /// Round trip on the chain to every leaf below the base.
    pub all_chains: bool,
    /// `--no-env`: xacro inputs may not read environment variables.
    pub no_env: bool,
}

/// One file to check, with the options that apply to it.
#[derive(Debug, Clone)]
pub struct Job {
    /// The file.
    pub path: PathBuf,
    /// The options it is checked with.
    pub options: Arc<ValidateOptions>,
    /// Lowest severity that fails this file.
    pub fail_on: Severity,
}

/// The files of a run and their settings.
#[derive(Debug, Clone, Default)]
pub struct Jobs {
    /// The files to check, in collection order.
    pub jobs: Vec<Job>,
    /// What the folder walks left out, and why.
    pub skipped: Vec<Skipped>,
}

/// Why a run cannot start (exit 2).
#[derive(Debug, thiserror::Error)]
pub enum CollectError {
    /// A configuration file that cannot be read or is wrong, located.
    #[error(transparent)]
    Config(#[from] LocatedError),
    /// A flag that names no rule.
    #[error(transparent)]
    Flag(#[from] FlagError),
    /// A bad `--exclude` glob.
    #[error("{0}")]
    Walk(String),
    /// No robot file under the paths (listed, joined with `, `).
    #[error("no *.urdf or *.xacro files under {0}")]
    NoFiles(String),
}

/// Finds the files under `paths` and resolves each one's settings: the
/// configuration that governs it (found from its folder up to the
/// repository root, as `run.config` says) under the command line's flags.
/// One package resolver is built per configuration.
pub fn collect_jobs(paths: &[PathBuf], run: &RunOptions) -> Result<Jobs, CollectError> {
    let configs = Arc::new(Configs::new(run.config.clone()));
    let collected =
        collect_files(paths, &run.flags.exclude, Some(&configs)).map_err(CollectError::Walk)?;
    if collected.files.is_empty() {
        return Err(CollectError::NoFiles(
            paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        ));
    }
    let mut resolvers: HashMap<Option<PathBuf>, PackageResolver> = HashMap::new();
    let mut jobs = Vec::with_capacity(collected.files.len());
    for path in collected.files {
        let config = configs.for_file(&path)?;
        let settings = Settings::resolve(config.as_deref(), &path, &run.flags)?;
        let packages = resolvers
            .entry(settings.config.clone())
            .or_insert_with(|| {
                PackageResolver::new(&settings.package_paths(), true)
                    .with_sandbox(run.sandbox.as_deref())
            })
            .clone();
        let options = ValidateOptions {
            open: OpenOptions {
                build: BuildOptions { packages },
                xacro_args: settings.xacro_args(),
                no_env: run.no_env,
            },
            max_file_size: run.max_file_size,
            round_trip: settings.round_trip_options(),
            min_success: settings.round_trip.min_success.value,
            base: run.base.clone(),
            tip: run.tip.clone(),
            all_chains: run.all_chains,
            lint: settings.lint_options(),
        };
        jobs.push(Job {
            path,
            options: Arc::new(options),
            fail_on: settings.fail_on.value,
        });
    }
    Ok(Jobs {
        jobs,
        skipped: collected.skipped,
    })
}

/// Validates every job with its own options (a configuration file's
/// settings differ from folder to folder), in parallel, in input order.
pub fn validate_each(jobs: &[Job]) -> Vec<FileReport> {
    jobs.par_iter()
        .map(|job| validate_file(&job.path, &job.options))
        .collect()
}

/// The `fix` run that applies a job's safe fixes: the rules its settings
/// enable, with its packages and xacro arguments.
pub fn fix_run(options: &ValidateOptions) -> FixRun {
    FixRun {
        open: options.open.clone(),
        ignore: options.lint.ignore.clone(),
        ..FixRun::default()
    }
}

/// Checks one file: reads it, builds what it can of the model, runs the rules
/// and (when `options` asks) the round trip, and applies the suppressions.
pub fn validate_file(path: &Path, options: &ValidateOptions) -> FileReport {
    let file = match RobotFile::open(path, options.max_file_size, &options.open) {
        Ok(file) => file,
        Err(LoadError::Source(e)) => {
            return FileReport::failed(path, None, Vec::new(), Some(e.to_string()));
        }
        Err(LoadError::Invalid(u)) => {
            let u = *u;
            return FileReport::failed(path, Some(u.source), u.diagnostics, None);
        }
        Err(LoadError::NotARobot { why, .. }) => {
            return FileReport {
                fatal: false,
                library: Some(why),
                ..FileReport::failed(path, None, Vec::new(), None)
            };
        }
    };
    let doc = &file.doc;
    // Every rule runs on what could be built: one loader error does not
    // hide the rest of the file's findings.
    let (model, build_errors) = Model::build_lenient(doc, &options.open.build);
    let meshes = model
        .as_ref()
        .map(|m| MeshCache::load(lint::mesh_paths(m, true).iter().map(PathBuf::as_path)))
        .unwrap_or_default();
    let fix_options = lint::FixOptions::default();
    let ctx = Context {
        doc,
        model: model.as_ref(),
        meshes: &meshes,
        fix: &fix_options,
    };
    let mut diagnostics = lint::check(&ctx, &build_errors, &options.lint);
    let mut round_trips = Vec::new();
    let mut error = None;
    if let (Some(model), Some(rt)) = (&model, &options.round_trip) {
        match chains(model, options) {
            Ok(chains) => {
                for chain in chains {
                    let names = chain
                        .coordinate_names(model)
                        .iter()
                        .map(|s| s.to_string())
                        .collect();
                    let base = &model.links[chain.base_link].name;
                    let tip = &model.links[chain.tip_link].name;
                    let report = round_trip::run(&chain, names, base, tip, rt);
                    let rate = report.passed as f64 / report.samples.max(1) as f64;
                    if rate < options.min_success
                        && !options.lint.ignore.contains(&Rule::IkRoundTrip)
                    {
                        diagnostics.push(round_trip_finding(
                            doc,
                            &chain,
                            &report,
                            options.min_success,
                        ));
                    }
                    round_trips.push(report);
                }
            }
            Err(e) => error = Some(e),
        }
    }
    // On a xacro input, every finding points into the .xacro sources.
    let diagnostics = diagnostics.into_iter().map(|d| file.relocate(d)).collect();
    let round_trip_ran = model.is_some() && options.round_trip.is_some() && error.is_none();
    let diagnostics = lint::finish(&file, diagnostics, &options.lint, |rule| {
        lint::rule_ran(rule, model.is_some(), round_trip_ran)
    });
    FileReport {
        path: path.to_path_buf(),
        robot: Some(doc.robot.name.clone()),
        source: Some(file.doc.source),
        diagnostics,
        round_trips,
        fatal: error.is_some(),
        error,
        library: None,
    }
}

fn chains(model: &Model, options: &ValidateOptions) -> Result<Vec<Chain>, String> {
    let selected = Chain::select(model, options.base.as_deref(), options.tip.as_deref())
        .map_err(|e| e.to_string())?;
    if !options.all_chains {
        return Ok(vec![selected]);
    }
    let base = selected.base_link;
    let mut leaves: Vec<usize> = model
        .leaves()
        .into_iter()
        .filter(|&l| model.path_to_root(l).contains(&base))
        .collect();
    if leaves.is_empty() {
        leaves.push(default_tip(model, base));
    }
    leaves
        .into_iter()
        .map(|tip| Chain::new(model, base, tip).map_err(|e| e.to_string()))
        .filter(|c| c.as_ref().map_or(true, |c| c.dof() > 0))
        .collect()
}

fn round_trip_finding(
    doc: &Document,
    chain: &Chain,
    r: &RoundTripReport,
    min_success: f64,
) -> Diagnostic {
    let span = doc.link(chain.tip_link).attr("name").map_or_else(
        || doc.link(chain.tip_link).name_range(),
        |a| a.value_range.clone(),
    );
    // Six decimals, as `fk --q` takes them; beyond 1e6, significant digits.
    let q: Vec<String> = r
        .worst_q
        .iter()
        .map(|v| {
            if v.abs() < 1e6 {
                format!("{v:.6}")
            } else {
                format!("{v:.6e}")
            }
        })
        .collect();
    let head = format!(
        "round trip {} -> {}: {} of {} samples passed, below --min-success {:.1} %",
        r.base,
        r.tip,
        r.passed,
        r.samples,
        100.0 * min_success
    );
    let worst = format!(
        "worst sample q = [{}] ({}); try `urdf-tool fk --q` and `urdf-tool ik` on it",
        q.join(", "),
        r.joints.join(", ")
    );
    if r.model_failures == 0 {
        // Every failure was reachable from next to its configuration: the
        // search missed, the model is not at fault.
        let mut d = Diagnostic::new(
            Rule::IkRoundTrip,
            span,
            format!(
                "{head}; IK reached each of the {} that failed when started next to its configuration: the search missed, the model is not at fault",
                r.search_failures
            ),
        )
        .with_help(format!("more --max-restarts may find them; {worst}"));
        d.severity = Severity::Info;
        return d;
    }
    let (p, a) = r.near_start_error;
    let why = if p.is_finite() && a.is_finite() {
        format!(
            "{} fail even with IK started {} from the sampled configuration (left {} m, {} rad): the chain's kinematics cannot be resolved to the tolerances there",
            r.model_failures,
            round_trip::NEAR_START_OFFSET,
            crate::units::significant(p, 3),
            crate::units::significant(a, 3),
        )
    } else {
        format!(
            "{} fail with a non-finite error: forward kinematics overflows in the chain's range",
            r.model_failures
        )
    };
    Diagnostic::new(Rule::IkRoundTrip, span, format!("{head}; {why}"))
    .with_help(format!(
        "check the chain's scale, axes and origins (a length far beyond the robot's, an origin far from the base); {worst}"
    ))
}
