//! `urdf-tool fix`: repairs as byte edits; a diff by default (exit 1 when
//! anything would change), `-o OUT` or `--in-place` to write.

use std::fmt::Write;
use std::path::PathBuf;

use anyhow::{anyhow, bail};
use clap::{Args, ValueEnum};
use serde::Serialize;

use super::common::{Exit, Failure, given_args, open_options, print};
use urdf_tool::diagnostic::Rule;
use urdf_tool::fix::{Applied, FileChange, FixRun, STRIPPABLE, Unfixed, fix, fix_xacro};
use urdf_tool::lint::{DEFAULT_DENSITY, FixOptions};
use urdf_tool::source::{DEFAULT_MAX_FILE_SIZE, Source};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum FixFormat {
    Text,
    Json,
}

#[derive(Debug, Args)]
pub struct FixArgs {
    /// The URDF file to repair, or a xacro file (its sources are edited).
    #[arg(value_name = "ROBOT")]
    robot: PathBuf,
    /// Arguments of a xacro input after the file, as xacro and ROS write
    /// them: NAME:=VALUE (the same as --arg).
    #[arg(value_name = "NAME:=VALUE", value_parser = super::common::parse_mapping)]
    mappings: Vec<(String, String)>,
    /// Write the repaired file here (refused if it exists, unless --force).
    #[arg(short, long, value_name = "OUT", conflicts_with = "in_place")]
    output: Option<PathBuf>,
    /// Rewrite ROBOT itself (atomically; a ROBOT.bak copy unless --no-backup).
    #[arg(long)]
    in_place: bool,
    /// With --in-place: keep no ROBOT.bak copy.
    #[arg(long, requires = "in_place")]
    no_backup: bool,
    /// Overwrite an existing -o OUT.
    #[arg(long)]
    force: bool,
    /// Only these rules, by code or name (comma separated, repeatable).
    #[arg(long, value_name = "RULES", value_delimiter = ',')]
    select: Vec<String>,
    /// Not these rules.
    #[arg(long, value_name = "RULES", value_delimiter = ',')]
    ignore: Vec<String>,
    /// Also apply fixes that change kinematics or invent data (listed as
    /// unsafe-fix by `urdf-tool rules`).
    #[arg(long = "unsafe")]
    unsafe_fixes: bool,
    /// Density for masses computed from collision geometry, kg/m³.
    #[arg(long, default_value_t = DEFAULT_DENSITY)]
    density: f64,
    /// Effort limit written for a zero effort (with --unsafe), N·m or N.
    #[arg(long, value_name = "EFFORT")]
    default_effort: Option<f64>,
    /// Remove these blocks: gazebo, transmission, ros2_control (comma separated).
    #[arg(long, value_name = "BLOCKS", value_delimiter = ',')]
    strip: Vec<String>,
    /// A ROS package root, or a folder holding package roots (repeatable).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Read no mesh, and no file a xacro input includes or loads, outside
    /// this folder (for CI on untrusted files).
    #[arg(long, value_name = "DIR")]
    sandbox: Option<PathBuf>,
    /// An argument of a xacro input (`<xacro:arg>`), as NAME:=VALUE. Repeatable.
    #[arg(long = "arg", value_name = "NAME:=VALUE", value_parser = super::common::parse_mapping)]
    args: Vec<(String, String)>,
    #[arg(long, value_enum, default_value = "text")]
    format: FixFormat,
    /// Refuse files larger than this many bytes.
    #[arg(long, value_name = "BYTES", default_value_t = DEFAULT_MAX_FILE_SIZE)]
    max_file_size: u64,
    /// Nothing on stderr but errors (no summary of the fixes).
    #[arg(long, short)]
    quiet: bool,
}

fn rules(list: &[String], flag: &'static str) -> Result<Vec<Rule>, Failure> {
    Ok(urdf_tool::lint::selector::flag_rules(list, flag)?)
}

#[derive(Serialize)]
struct JsonOutput<'a> {
    path: String,
    changed: bool,
    written: Option<String>,
    density_kg_m3: f64,
    applied: &'a [Applied],
    unfixed: &'a [Unfixed],
}

pub fn run(args: FixArgs) -> Result<Exit, Failure> {
    for s in &args.strip {
        if !STRIPPABLE.contains(&s.as_str()) {
            bail!(
                "--strip {s}: only {} can be stripped",
                STRIPPABLE.join(", ")
            );
        }
    }
    if !(args.density.is_finite() && args.density > 0.0) {
        bail!("--density must be a positive number of kg/m³");
    }
    let run = FixRun {
        open: open_options(
            &args.robot,
            &args.package_path,
            given_args(&args.mappings, &args.args),
            args.sandbox.as_deref(),
        )?,
        fix: FixOptions {
            density: args.density,
            default_effort: args.default_effort,
        },
        select: (!args.select.is_empty())
            .then(|| rules(&args.select, "--select"))
            .transpose()?,
        ignore: rules(&args.ignore, "--ignore")?,
        unsafe_fixes: args.unsafe_fixes,
        strip: args.strip.clone(),
    };
    let source = Source::read(&args.robot, args.max_file_size)?;
    if urdf_tool::xacro::is_xacro(&args.robot, source.text()) {
        return run_xacro(&args, &source, &run);
    }
    let outcome = fix(&source, &run).map_err(|u| {
        let rendered: Vec<String> = u
            .diagnostics
            .iter()
            .map(|d| d.render_short(&u.source))
            .collect();
        anyhow!(
            "cannot fix a file that cannot be read:\n{}",
            rendered.join("\n")
        )
    })?;
    let target = if args.in_place {
        Some(args.robot.clone())
    } else {
        args.output.clone()
    };
    if let Some(out) = &target {
        if !args.in_place && out.exists() && !args.force {
            bail!("{} exists; pass --force to overwrite it", out.display());
        }
        if args.in_place && !args.no_backup && outcome.changed() {
            let mut backup = args.robot.clone().into_os_string();
            backup.push(".bak");
            urdf_tool::atomic::write(&PathBuf::from(backup), outcome.original.as_bytes())?;
        }
        if outcome.changed() || !args.in_place {
            urdf_tool::atomic::write(out, outcome.fixed.as_bytes()).map_err(|e| {
                anyhow!("cannot write {}: {e} (nothing was changed)", out.display())
            })?;
        }
    }
    match args.format {
        FixFormat::Json => {
            let json = JsonOutput {
                path: args.robot.display().to_string(),
                changed: outcome.changed(),
                written: target.as_ref().map(|p| p.display().to_string()),
                density_kg_m3: args.density,
                applied: &outcome.applied,
                unfixed: &outcome.unfixed,
            };
            print(&serde_json::to_string_pretty(&json)?);
        }
        FixFormat::Text => {
            if target.is_none() && outcome.changed() {
                let name = args.robot.display().to_string();
                let diff = similar::TextDiff::from_lines(&outcome.original, &outcome.fixed);
                print(
                    &diff
                        .unified_diff()
                        .context_radius(3)
                        .header(&name, &format!("{name} (fixed)"))
                        .to_string(),
                );
            }
            if !args.quiet {
                eprint!(
                    "{}",
                    summary(
                        &outcome.applied,
                        &outcome.unfixed,
                        target.as_ref(),
                        outcome.changed()
                    )
                );
            }
        }
    }
    Ok(if target.is_none() && outcome.changed() {
        Exit::Findings
    } else {
        Exit::Clean
    })
}

/// `fix` on a xacro input: the edits land in the .xacro (and YAML) sources.
fn run_xacro(args: &FixArgs, source: &Source, run: &FixRun) -> Result<Exit, Failure> {
    let outcome = fix_xacro(source, run, args.max_file_size).map_err(|u| {
        let rendered: Vec<String> = u
            .diagnostics
            .iter()
            .map(|d| d.render_short(&u.source))
            .collect();
        anyhow!(
            "cannot fix a file that cannot be expanded:\n{}",
            rendered.join("\n")
        )
    })?;
    let changed: Vec<&FileChange> = outcome
        .files
        .iter()
        .filter(|f| f.original != f.fixed)
        .collect();
    let target = if args.in_place {
        // The files written: the top file, or the sources it includes and
        // the YAML files it loads.
        Some(match changed.as_slice() {
            [] => args.robot.clone(),
            files => PathBuf::from(
                files
                    .iter()
                    .map(|f| f.path.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
        })
    } else {
        args.output.clone()
    };
    if let Some(out) = &args.output {
        if changed.iter().any(|f| f.path != args.robot) {
            bail!(
                "the fixes change {} (files the top file includes); -o writes one file: use --in-place, or read the diff",
                changed
                    .iter()
                    .map(|f| f.path.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        if out.exists() && !args.force {
            bail!("{} exists; pass --force to overwrite it", out.display());
        }
        let text = changed
            .first()
            .map_or_else(|| source.text().to_string(), |f| f.fixed.clone());
        urdf_tool::atomic::write(out, text.as_bytes())
            .map_err(|e| anyhow!("cannot write {}: {e} (nothing was changed)", out.display()))?;
    } else if args.in_place {
        for f in &changed {
            if !args.no_backup {
                let mut backup = f.path.clone().into_os_string();
                backup.push(".bak");
                urdf_tool::atomic::write(&PathBuf::from(backup), f.original.as_bytes())?;
            }
            urdf_tool::atomic::write(&f.path, f.fixed.as_bytes())
                .map_err(|e| anyhow!("cannot write {}: {e}", f.path.display()))?;
        }
    }
    match args.format {
        FixFormat::Json => {
            let json = JsonOutput {
                path: args.robot.display().to_string(),
                changed: outcome.changed(),
                written: target.as_ref().map(|p| p.display().to_string()),
                density_kg_m3: args.density,
                applied: &outcome.applied,
                unfixed: &outcome.unfixed,
            };
            print(&serde_json::to_string_pretty(&json)?);
        }
        FixFormat::Text => {
            if target.is_none() {
                let mut diffs = String::new();
                for f in &changed {
                    let name = f.path.display().to_string();
                    let diff = similar::TextDiff::from_lines(&f.original, &f.fixed);
                    diffs.push_str(
                        &diff
                            .unified_diff()
                            .context_radius(3)
                            .header(&name, &format!("{name} (fixed)"))
                            .to_string(),
                    );
                }
                if !diffs.is_empty() {
                    print(&diffs);
                }
            }
            if !args.quiet {
                eprint!(
                    "{}",
                    summary(
                        &outcome.applied,
                        &outcome.unfixed,
                        target.as_ref(),
                        outcome.changed()
                    )
                );
            }
        }
    }
    Ok(if target.is_none() && outcome.changed() {
        Exit::Findings
    } else {
        Exit::Clean
    })
}

fn summary(
    applied: &[Applied],
    unfixed: &[Unfixed],
    target: Option<&PathBuf>,
    changed: bool,
) -> String {
    let mut s = String::new();
    for a in applied {
        let file = a
            .file
            .as_ref()
            .map_or_else(String::new, |f| format!("{f}:"));
        let _ = writeln!(
            s,
            "fixed {file}{}:{} [{}/{}] {}: {}",
            a.line, a.column, a.code, a.rule, a.element, a.title
        );
    }
    for u in unfixed {
        let file = u
            .file
            .as_ref()
            .map_or_else(String::new, |f| format!("{f}:"));
        let _ = writeln!(
            s,
            "left  {file}{}:{} [{}/{}] {} ({})",
            u.line, u.column, u.code, u.rule, u.message, u.reason
        );
    }
    let verb = match (target, changed) {
        (Some(p), true) => format!("wrote {}", p.display()),
        (Some(_), false) => "nothing to change".to_string(),
        (None, true) => {
            "would change the file (diff above); write it with -o OUT or --in-place".to_string()
        }
        (None, false) => "nothing to change".to_string(),
    };
    let _ = writeln!(
        s,
        "{} fix{} applied, {} finding{} left; {verb}",
        applied.len(),
        if applied.len() == 1 { "" } else { "es" },
        unfixed.len(),
        if unfixed.len() == 1 { "" } else { "s" }
    );
    s
}
