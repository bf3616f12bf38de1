//! `urdf-tool validate`: located checks and the FK/IK round trip.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::{anyhow, bail};
use clap::{Args, ValueEnum};

use super::common::{Exit, Failure, TIMEOUT_IGNORED, given_args, print, split_mappings};
use urdf_tool::config::{Choice, Flags, RoundTripFlags};
use urdf_tool::diagnostic::{Rule, Severity};
use urdf_tool::fix::{FixFileError, fix_file};
use urdf_tool::render;
use urdf_tool::source::DEFAULT_MAX_FILE_SIZE;
use urdf_tool::validate::{CollectError, RunOptions, collect_jobs, fix_run, validate_each};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum OutputFormat {
    Text,
    /// One line per finding: `file:line:col: CODE message`.
    Concise,
    Json,
    Sarif,
    Github,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum FailOn {
    Error,
    Warning,
    Info,
}

impl From<FailOn> for Severity {
    fn from(f: FailOn) -> Self {
        match f {
            FailOn::Error => Severity::Error,
            FailOn::Warning => Severity::Warning,
            FailOn::Info => Severity::Info,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Color {
    Auto,
    Always,
    Never,
}

/// The flags a configuration file can also set (`urdf-tool.toml`): a flag
/// given wins over the file, which wins over the default.
#[derive(Debug, Args)]
pub struct SettingsArgs {
    /// Use this configuration file for every input, instead of the
    /// `urdf-tool.toml` found from each input's folder up to the repository
    /// root.
    #[arg(long, value_name = "FILE", conflicts_with = "isolated")]
    config: Option<PathBuf>,
    /// Read no configuration file.
    #[arg(long)]
    isolated: bool,
    /// Only these rules: codes, names, code prefixes (U1) or ALL (comma
    /// separated, repeatable); replaces the configuration's selection.
    #[arg(long, value_name = "RULES", value_delimiter = ',')]
    select: Option<Vec<String>>,
    /// Rules to add to the selection.
    #[arg(long, value_name = "RULES", value_delimiter = ',')]
    extend_select: Vec<String>,
    /// Rules not to report, by code, name or prefix (comma separated,
    /// repeatable).
    #[arg(long, value_name = "RULES", value_delimiter = ',')]
    ignore: Vec<String>,
    /// Lowest severity that makes the exit code 1 [default: error].
    #[arg(long, value_enum, value_name = "SEVERITY")]
    fail_on: Option<FailOn>,
    /// A ROS package root, a folder holding package roots, or a ROS 2
    /// install prefix (repeatable); searched before the configuration's
    /// `[packages] paths`.
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// An argument of xacro inputs (`<xacro:arg>`), as NAME:=VALUE. Repeatable.
    #[arg(long = "arg", value_name = "NAME:=VALUE", value_parser = super::common::parse_mapping)]
    args: Vec<(String, String)>,
    /// Leave out files and folders matching GLOB (gitignore syntax) when
    /// walking folders, with the configuration's `exclude`. Repeatable;
    /// .gitignore, .ignore and hidden names are left out anyway.
    #[arg(long, value_name = "GLOB")]
    exclude: Vec<String>,
    /// Round-trip samples [default: 100].
    #[arg(long, value_name = "N")]
    samples: Option<usize>,
    /// Seed of the round-trip samples [default: 0].
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
    /// Round-trip position tolerance, m [default: 1e-5].
    #[arg(long, value_name = "M")]
    pos_tol: Option<f64>,
    /// Round-trip rotation tolerance, rad [default: 1e-5].
    #[arg(long, value_name = "RAD")]
    rot_tol: Option<f64>,
    /// IK restarts per round-trip sample before it counts as failed (a count,
    /// not a time: verdicts do not depend on the machine's load) [default: 200].
    #[arg(long, value_name = "N")]
    max_restarts: Option<usize>,
    /// Fraction of round-trip samples that must pass (ik-round-trip below
    /// it) [default: 1].
    #[arg(long, value_name = "FRACTION")]
    min_success: Option<f64>,
    /// Skip the FK/IK round trip.
    #[arg(long)]
    no_round_trip: bool,
}

impl SettingsArgs {
    /// Which configuration files apply.
    pub fn choice(&self) -> Choice {
        match (&self.config, self.isolated) {
            (Some(file), _) => Choice::File(file.clone()),
            (None, true) => Choice::Isolated,
            (None, false) => Choice::Discover,
        }
    }

    /// The flags as the library resolves them against the files.
    pub fn flags(&self) -> Result<Flags, Failure> {
        if let Some(m) = self.min_success
            && !(0.0..=1.0).contains(&m)
        {
            bail!("--min-success must be between 0 and 1");
        }
        for (flag, v) in [("--pos-tol", self.pos_tol), ("--rot-tol", self.rot_tol)] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                bail!("{flag} must be a positive number");
            }
        }
        Ok(Flags {
            select: self.select.clone(),
            extend_select: self.extend_select.clone(),
            ignore: self.ignore.clone(),
            fail_on: self.fail_on.map(Severity::from),
            package_paths: self.package_path.clone(),
            xacro_args: self.args.clone(),
            exclude: self.exclude.clone(),
            round_trip: RoundTripFlags {
                enabled: self.no_round_trip.then_some(false),
                samples: self.samples,
                seed: self.seed,
                pos_tol: self.pos_tol,
                rot_tol: self.rot_tol,
                max_restarts: self.max_restarts,
                min_success: self.min_success,
            },
        })
    }
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// URDF or xacro files, or folders searched recursively for *.urdf and
    /// *.xacro [default: .]; arguments of xacro inputs may follow, as xacro
    /// and ROS write them: NAME:=VALUE (the same as --arg).
    #[arg(value_name = "PATH")]
    paths: Vec<PathBuf>,
    #[command(flatten)]
    settings: SettingsArgs,
    /// Read no mesh, and no file a xacro input includes or loads, outside
    /// this folder (for CI on untrusted files).
    #[arg(long, value_name = "DIR")]
    sandbox: Option<PathBuf>,
    /// Refuse `$(env NAME)` and `$(optenv NAME)` in xacro inputs (implied
    /// by --sandbox): an untrusted file cannot copy the environment into the
    /// output or its messages.
    #[arg(long)]
    no_env: bool,
    /// Apply the safe fixes to the files (atomically), then report what is
    /// left.
    #[arg(long)]
    fix: bool,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: OutputFormat,
    /// Also write the findings as SARIF to this file (`-`: stdout), for
    /// code scanning next to `--format github` in one run.
    #[arg(long, value_name = "FILE")]
    sarif: Option<PathBuf>,
    /// Ignored (with a warning): the round trip is capped by --max-restarts.
    #[arg(long, hide = true, value_name = "MS")]
    timeout_ms: Option<f64>,
    /// Round trip on the chain to every leaf link, not just --tip.
    #[arg(long)]
    all_chains: bool,
    /// Base link of the round-trip chain [default: the root].
    #[arg(long, value_name = "LINK")]
    base: Option<String>,
    /// Tip link of the round-trip chain [default: the tool frame, see README].
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// Refuse files larger than this many bytes.
    #[arg(long, value_name = "BYTES", default_value_t = DEFAULT_MAX_FILE_SIZE)]
    max_file_size: u64,
    /// Print nothing on stderr but errors (no note of skipped paths or
    /// fixes applied).
    #[arg(short, long)]
    quiet: bool,
    /// List on stderr each file that is no robot (a xacro library of
    /// macros or properties) and why.
    #[arg(short, long, conflicts_with = "quiet")]
    verbose: bool,
    /// Print the measured IK times of the round trip (text and JSON); they
    /// differ from run to run, so by default the output does not carry them.
    #[arg(long)]
    timings: bool,
    /// Colour in text output (auto: on a terminal, unless NO_COLOR is set
    /// and not empty or TERM is dumb).
    #[arg(long, value_enum, default_value = "auto")]
    color: Color,
    /// Print a count of findings per rule instead of the findings (text,
    /// or JSON with --format json).
    #[arg(long)]
    statistics: bool,
    /// Exit 0 even when there are findings (2 still means a file could not
    /// be checked).
    #[arg(long)]
    exit_zero: bool,
}

pub fn run(args: ValidateArgs) -> Result<Exit, Failure> {
    if args.timeout_ms.is_some() {
        eprintln!("{TIMEOUT_IGNORED}");
    }
    let (mut paths, mappings) = split_mappings(&args.paths)?;
    if paths.is_empty() {
        // As ruff does: no path checks the current folder.
        paths.push(PathBuf::from("."));
    }
    if args.fix && paths.iter().any(|p| p.as_os_str() == "-") {
        bail!(
            "--fix rewrites files, and `-` (stdin) is none: `urdf-tool fix - -o -` prints the fixed text"
        );
    }
    let run = RunOptions {
        config: args.settings.choice(),
        flags: {
            let mut flags = args.settings.flags()?;
            flags.xacro_args = given_args(&mappings, &flags.xacro_args);
            flags
        },
        sandbox: args.sandbox.clone(),
        max_file_size: args.max_file_size,
        base: args.base.clone(),
        tip: args.tip.clone(),
        all_chains: args.all_chains,
        no_env: args.no_env || args.sandbox.is_some(),
    };
    let jobs = collect_jobs(&paths, &run).map_err(|e| match e {
        // Printed as located diagnostics, without an `error:` prefix.
        CollectError::Config(e) => Failure::from(e),
        other => anyhow!(other),
    })?;
    if !args.quiet && !jobs.skipped.is_empty() {
        eprintln!("{}", skipped_note(&jobs.skipped));
    }
    if args.fix {
        let mut applied = 0;
        let mut written = Vec::new();
        for job in &jobs.jobs {
            match fix_file(&job.path, &fix_run(&job.options), args.max_file_size) {
                Ok(w) => {
                    applied += w.applied.len();
                    written.extend(w.files);
                }
                // Reported by the checks below, as without --fix.
                Err(FixFileError::Source(_) | FixFileError::Unreadable(_)) => {}
                Err(e @ FixFileError::Write { .. }) => return Err(e.into()),
            }
        }
        if !args.quiet {
            eprintln!("{}", fixed_note(applied, &written));
        }
    }
    let reports = validate_each(&jobs.jobs);
    if args.verbose {
        for r in &reports {
            if let Some(why) = &r.library {
                eprintln!("note: {}: not a robot: {why}", r.path.display());
            }
        }
    }
    let fixable = |rule: Rule| urdf_tool::lint::spec(rule).fix.is_some();
    let text = match args.format {
        _ if args.statistics => statistics(&reports, args.format),
        OutputFormat::Text => {
            let color = match args.color {
                Color::Always => true,
                Color::Never => false,
                Color::Auto => std::io::stdout().is_terminal() && colour_allowed(),
            };
            render::text::render(
                &reports,
                render::text::Style {
                    color,
                    timings: args.timings,
                },
            )
        }
        OutputFormat::Concise => render::concise::render(&reports),
        OutputFormat::Json => render::json::render(&reports, &fixable, args.timings),
        OutputFormat::Sarif => render::sarif::render(&reports),
        OutputFormat::Github => render::github::render(&reports),
    };
    if !text.is_empty() {
        print(&text);
    }
    if let Some(path) = &args.sarif {
        let sarif = render::sarif::render(&reports);
        if path.as_os_str() == "-" {
            print(&sarif);
        } else {
            urdf_tool::atomic::write(path, sarif.as_bytes())
                .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
        }
    }
    Ok(if reports.iter().any(|r| r.fatal) {
        Exit::Failure
    } else if args.exit_zero {
        Exit::Clean
    } else if reports
        .iter()
        .zip(&jobs.jobs)
        .any(|(r, job)| r.fails(job.fail_on))
    {
        Exit::Findings
    } else {
        Exit::Clean
    })
}

/// Whether the environment lets colour through: NO_COLOR counts when set
/// and not empty (no-color.org), and a dumb terminal gets none.
fn colour_allowed() -> bool {
    colour_allowed_by(
        std::env::var_os("NO_COLOR").as_deref(),
        std::env::var_os("TERM").as_deref(),
    )
}

fn colour_allowed_by(no_color: Option<&std::ffi::OsStr>, term: Option<&std::ffi::OsStr>) -> bool {
    let no_color = no_color.is_some_and(|v| !v.is_empty());
    let dumb = term.is_some_and(|t| t == "dumb");
    !no_color && !dumb
}

/// `--statistics`: findings per rule, most first (then by code), with
/// whether the rule has a safe fix; JSON objects `{code, name, count,
/// fixable}` with `--format json`, else aligned text lines.
fn statistics(reports: &[urdf_tool::validate::FileReport], format: OutputFormat) -> String {
    let mut counts: std::collections::BTreeMap<&'static str, (Rule, usize)> = Default::default();
    for d in reports.iter().flat_map(|r| &r.diagnostics) {
        counts.entry(d.rule.code()).or_insert((d.rule, 0)).1 += 1;
    }
    let mut rows: Vec<(Rule, usize)> = counts.into_values().collect();
    rows.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.code().cmp(b.0.code())));
    let fixable = |rule: Rule| urdf_tool::lint::spec(rule).fix.is_some();
    if format == OutputFormat::Json {
        let rows: Vec<serde_json::Value> = rows
            .iter()
            .map(|&(rule, count)| {
                serde_json::json!({
                    "code": rule.code(),
                    "name": rule.name(),
                    "count": count,
                    "fixable": fixable(rule),
                })
            })
            .collect();
        return serde_json::to_string_pretty(&rows).unwrap_or_default();
    }
    let width = rows
        .iter()
        .map(|r| r.1.to_string().len())
        .max()
        .unwrap_or(1);
    rows.iter()
        .map(|&(rule, count)| {
            format!(
                "{count:>width$}  {}  {}{}",
                rule.code(),
                rule.name(),
                if fixable(rule) { " [fixable]" } else { "" }
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `fixed 3 findings in 2 files (a.urdf, b.urdf)`, or that none was.
fn fixed_note(applied: usize, written: &[PathBuf]) -> String {
    let plural = |n: usize, word: &str| format!("{n} {word}{}", if n == 1 { "" } else { "s" });
    if written.is_empty() {
        return "fixed nothing: no safe fix applies".to_string();
    }
    format!(
        "fixed {} in {} ({})",
        plural(applied, "finding"),
        plural(written.len(), "file"),
        written
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// One line naming what a folder walk left out and why, e.g. `note:
/// skipped build/, install/ (.gitignore), .git/ (hidden)`.
fn skipped_note(skipped: &[urdf_tool::validate::Skipped]) -> String {
    const SHOWN: usize = 8;
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    for s in skipped.iter().take(SHOWN) {
        let why = match &s.why {
            urdf_tool::validate::SkipReason::Excluded(glob) => format!("--exclude {glob}"),
            other => other.as_str().to_string(),
        };
        let path = s.path.strip_prefix(".").unwrap_or(&s.path);
        let mut name = path.display().to_string();
        if s.path.is_dir() {
            name.push('/');
        }
        match groups.iter_mut().find(|(w, _)| *w == why) {
            Some((_, names)) => names.push(name),
            None => groups.push((why, vec![name])),
        }
    }
    let mut note = format!(
        "note: skipped {}",
        groups
            .iter()
            .map(|(why, names)| format!("{} ({why})", names.join(", ")))
            .collect::<Vec<_>>()
            .join("; ")
    );
    if skipped.len() > SHOWN {
        note.push_str(&format!(" and {} more", skipped.len() - SHOWN));
    }
    note
}

#[cfg(test)]
mod tests {
    use super::colour_allowed_by;
    use std::ffi::OsStr;

    #[test]
    fn no_color_counts_when_not_empty_and_a_dumb_terminal_gets_none() {
        let os = |s| Some(OsStr::new(s));
        assert!(colour_allowed_by(None, os("xterm-256color")));
        assert!(colour_allowed_by(os(""), None));
        assert!(!colour_allowed_by(os("1"), os("xterm")));
        assert!(!colour_allowed_by(None, os("dumb")));
    }
}
