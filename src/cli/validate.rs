//! `urdf-tool validate`: located checks and the FK/IK round trip.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::{anyhow, bail};
use clap::{Args, ValueEnum};

use super::common::{Exit, Failure, TIMEOUT_IGNORED, print};
use urdf_tool::diagnostic::{Rule, Severity};
use urdf_tool::kinematics::ik::DEFAULT_MAX_RESTARTS;
use urdf_tool::lint::LintOptions;
use urdf_tool::lint::round_trip::RoundTripOptions;
use urdf_tool::model::{BuildOptions, PackageResolver};
use urdf_tool::render;
use urdf_tool::source::DEFAULT_MAX_FILE_SIZE;
use urdf_tool::validate::{ValidateOptions, collect_files, validate};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum OutputFormat {
    Text,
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

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Color {
    Auto,
    Always,
    Never,
}

#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// URDF or xacro files, or folders searched recursively for *.urdf and
    /// *.urdf.xacro.
    #[arg(value_name = "PATH", required = true)]
    paths: Vec<PathBuf>,
    /// A ROS package root, or a folder holding package roots (repeatable).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Read no mesh, and no file a xacro input includes or loads, outside
    /// this folder (for CI on untrusted files).
    #[arg(long, value_name = "DIR")]
    sandbox: Option<PathBuf>,
    /// An argument of xacro inputs (`<xacro:arg>`), as NAME:=VALUE. Repeatable.
    #[arg(long = "arg", value_name = "NAME:=VALUE", value_parser = super::common::parse_mapping)]
    args: Vec<(String, String)>,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: OutputFormat,
    /// Lowest severity that makes the exit code 1.
    #[arg(long, value_enum, default_value = "error")]
    fail_on: FailOn,
    /// Rules not to report, by code or name (comma separated, repeatable).
    #[arg(long, value_name = "RULES", value_delimiter = ',')]
    ignore: Vec<String>,
    /// Round-trip samples.
    #[arg(long, default_value_t = 100)]
    samples: usize,
    /// Seed of the round-trip samples.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Round-trip position tolerance, m.
    #[arg(long, default_value_t = 1e-5)]
    pos_tol: f64,
    /// Round-trip rotation tolerance, rad.
    #[arg(long, default_value_t = 1e-5)]
    rot_tol: f64,
    /// IK restarts per round-trip sample before it counts as failed (a count,
    /// not a time: verdicts do not depend on the machine's load).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_RESTARTS)]
    max_restarts: usize,
    /// Ignored (with a warning): the round trip is capped by --max-restarts.
    #[arg(long, hide = true, value_name = "MS")]
    timeout_ms: Option<f64>,
    /// Fraction of round-trip samples that must pass (ik-round-trip below it).
    #[arg(long, default_value_t = 1.0)]
    min_success: f64,
    /// Skip the FK/IK round trip.
    #[arg(long)]
    no_round_trip: bool,
    /// Round trip on the chain to every leaf link, not just --tip.
    #[arg(long)]
    all_chains: bool,
    /// Base link of the round-trip chain [default: the root].
    #[arg(long, value_name = "LINK")]
    base: Option<String>,
    /// Tip link of the round-trip chain [default: the end of the longest chain].
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// Refuse files larger than this many bytes.
    #[arg(long, value_name = "BYTES", default_value_t = DEFAULT_MAX_FILE_SIZE)]
    max_file_size: u64,
    /// Leave out files and folders matching GLOB (gitignore syntax) when
    /// walking folders. Repeatable; .gitignore, .ignore and hidden names are
    /// left out anyway.
    #[arg(long, value_name = "GLOB")]
    exclude: Vec<String>,
    /// Print nothing on stderr but errors (no note of skipped paths).
    #[arg(short, long)]
    quiet: bool,
    /// Colour in text output.
    #[arg(long, value_enum, default_value = "auto")]
    color: Color,
}

pub fn run(args: ValidateArgs) -> Result<Exit, Failure> {
    let ignore = args
        .ignore
        .iter()
        .map(|r| {
            Rule::from_code_or_name(r.trim())
                .ok_or_else(|| anyhow!("--ignore {r}: no such rule (see `urdf-tool rules`)"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    if !(0.0..=1.0).contains(&args.min_success) {
        bail!("--min-success must be between 0 and 1");
    }
    if args.timeout_ms.is_some() {
        eprintln!("{TIMEOUT_IGNORED}");
    }
    let options = ValidateOptions {
        build: BuildOptions {
            packages: PackageResolver::new(&args.package_path, true)
                .with_sandbox(args.sandbox.as_deref()),
            xacro_args: args.args.clone(),
        },
        max_file_size: args.max_file_size,
        round_trip: (!args.no_round_trip).then_some(RoundTripOptions {
            samples: args.samples,
            seed: args.seed,
            position_tolerance: args.pos_tol,
            rotation_tolerance: args.rot_tol,
            max_restarts: args.max_restarts,
        }),
        min_success: args.min_success,
        base: args.base.clone(),
        tip: args.tip.clone(),
        all_chains: args.all_chains,
        lint: LintOptions {
            ignore,
            severity: Vec::new(),
        },
    };
    let collected = collect_files(&args.paths, &args.exclude).map_err(|e| anyhow!(e))?;
    if !args.quiet && !collected.skipped.is_empty() {
        eprintln!("{}", skipped_note(&collected.skipped));
    }
    let files = collected.files;
    if files.is_empty() {
        bail!(
            "no *.urdf or *.urdf.xacro files under {}",
            args.paths
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let reports = validate(&files, &options);
    let fixable = |rule: Rule| urdf_tool::lint::spec(rule).fix.is_some();
    let text = match args.format {
        OutputFormat::Text => {
            let color = match args.color {
                Color::Always => true,
                Color::Never => false,
                Color::Auto => {
                    std::io::stdout().is_terminal() && std::env::var_os("NO_COLOR").is_none()
                }
            };
            render::text::render(&reports, render::text::Style { color })
        }
        OutputFormat::Json => render::json::render(&reports, &fixable),
        OutputFormat::Sarif => render::sarif::render(&reports),
        OutputFormat::Github => render::github::render(&reports),
    };
    if !text.is_empty() {
        print(&text);
    }
    let fail_on = match args.fail_on {
        FailOn::Error => Severity::Error,
        FailOn::Warning => Severity::Warning,
        FailOn::Info => Severity::Info,
    };
    Ok(if reports.iter().any(|r| r.fatal) {
        Exit::Failure
    } else if reports.iter().any(|r| r.fails(fail_on)) {
        Exit::Findings
    } else {
        Exit::Clean
    })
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
