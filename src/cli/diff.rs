//! `urdf-tool diff`: what a change to a robot description does to the robot.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::{Context, bail};
use clap::{Args, ValueEnum};

use super::common::{ChainArgs, Exit, Failure, given_args, open_options, print, split_mappings};
use urdf_tool::diff::render::Report;
use urdf_tool::diff::threshold::{self, Thresholds};
use urdf_tool::diff::{self, Chains, Side, SideError, Spec, impact};
use urdf_tool::source::DEFAULT_MAX_FILE_SIZE;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum OutputFormat {
    Text,
    /// A pull-request comment.
    Markdown,
    Json,
}

#[derive(Debug, Args)]
pub struct DiffArgs {
    /// OLD and NEW robot files. `git:REV:PATH` reads PATH (relative to the
    /// current folder) as it is at git revision REV. With --git, give NEW
    /// only. Arguments of a xacro input may follow, as xacro and ROS write
    /// them: NAME:=VALUE (the same as --arg, given to both files).
    #[arg(value_name = "FILE", num_args = 1.., required = true)]
    files: Vec<String>,
    /// Read OLD from this git revision: the same path as NEW, at REV
    /// (`--git origin/main robot.urdf`).
    #[arg(long, value_name = "REV")]
    git: Option<String>,
    /// A ROS package root (its package.xml names it) or a folder holding
    /// package roots, for `package://NAME/...` mesh URIs. Repeatable; searched
    /// before ROS_PACKAGE_PATH and AMENT_PREFIX_PATH.
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Refuse files (and meshes read from git) larger than this many bytes.
    #[arg(long, value_name = "BYTES", default_value_t = DEFAULT_MAX_FILE_SIZE)]
    max_file_size: u64,
    /// Read no mesh outside this folder (for CI on untrusted files).
    #[arg(long, value_name = "DIR")]
    sandbox: Option<PathBuf>,
    /// An argument of a xacro input (`<xacro:arg>`), as NAME:=VALUE, given
    /// to both files. Repeatable.
    #[arg(long = "arg", value_name = "NAME:=VALUE", value_parser = super::common::parse_mapping)]
    args: Vec<(String, String)>,
    #[command(flatten)]
    chain: ChainArgs,
    /// Measure the chain from the root to every leaf found in both files.
    #[arg(long, conflicts_with_all = ["base", "tip"])]
    all_chains: bool,
    /// Random configurations (the same joint values in both files).
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..))]
    samples: u64,
    /// Seed of the random configurations: the same seed gives the same
    /// results at any thread count.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads [default: one per core].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    threads: Option<u16>,
    /// Also compare each chain's workspace (convex hull volume, reach).
    #[arg(long)]
    workspace: bool,
    /// Configurations per workspace, with --workspace.
    #[arg(long, value_name = "N", default_value_t = 200_000, requires = "workspace", value_parser = clap::value_parser!(u64).range(1..))]
    workspace_samples: u64,
    /// Compare visual materials (resolved colour and texture) too.
    #[arg(long)]
    materials: bool,
    /// Exit 1 only when an impact exceeds one of these limits, e.g.
    /// `1mm,0.1deg,5%` (lengths bound the tip displacement, angles its
    /// rotation, percentages the mass, workspace and gravity torque
    /// changes; also Nm, N, kg). Without it, any semantic change exits 1.
    #[arg(long, value_name = "LIMITS")]
    fail_above: Option<Thresholds>,
    /// What to print.
    #[arg(long, value_enum, default_value = "text")]
    format: OutputFormat,
    /// Write the output to this file (atomically) instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Nothing on stderr but errors.
    #[arg(long, short)]
    quiet: bool,
}

fn specs(args: &DiffArgs, files: &[PathBuf]) -> Result<(Spec, Spec), Failure> {
    let parse = |p: &PathBuf| Spec::parse(&p.to_string_lossy()).map_err(anyhow::Error::msg);
    match (&args.git, files) {
        (Some(rev), [new]) => {
            let new = parse(new)?;
            let Spec::File(path) = &new else {
                bail!("with --git, NEW must be a file path, not a git:REV:PATH");
            };
            Ok((
                Spec::Git {
                    rev: rev.clone(),
                    path: path.clone(),
                },
                new,
            ))
        }
        (Some(_), _) => bail!("with --git REV, give only NEW (OLD is the same path at REV)"),
        (None, [old, new]) => Ok((parse(old)?, parse(new)?)),
        (None, _) => bail!("give OLD and NEW (or --git REV and NEW)"),
    }
}

/// Load errors with a place in the file print as diagnostics (main prints
/// a `ModelError` without the `error:` prefix).
fn located(e: SideError) -> Failure {
    match e {
        SideError::Model(m) => m.into(),
        other => other.into(),
    }
}

pub fn run(args: DiffArgs) -> Result<Exit, Failure> {
    let (files, mappings) = split_mappings(&args.files)?;
    let (old_spec, new_spec) = specs(&args, &files)?;
    // The new file's urdf-tool.toml governs both sides.
    let governing = match &new_spec {
        Spec::File(path) | Spec::Git { path, .. } => path.clone(),
    };
    let options = open_options(
        &governing,
        &args.package_path,
        given_args(&mappings, &args.args),
        args.sandbox.as_deref(),
    )?;
    let old = Side::load(&old_spec, args.max_file_size, &options).map_err(located)?;
    let new = Side::load(&new_spec, args.max_file_size, &options).map_err(located)?;
    if !args.quiet {
        for (side, which) in [(&old, "old"), (&new, "new")] {
            for note in &side.model.notes {
                eprintln!("{which}: {}", side.file.render_short(note));
            }
        }
    }
    let chains = if args.all_chains {
        Chains::AllLeaves
    } else if args.chain.base.is_some() || args.chain.tip.is_some() {
        Chains::Given {
            base: args.chain.base.clone(),
            tip: args.chain.tip.clone(),
        }
    } else {
        Chains::Default
    };
    let options = diff::Options {
        materials: args.materials,
        max_file_size: args.max_file_size,
        impact: impact::Options {
            samples: args.samples,
            seed: args.seed,
            chains,
            workspace: args.workspace.then(|| urdf_tool::workspace::Options {
                samples: args.workspace_samples,
                seed: args.seed,
                ..urdf_tool::workspace::Options::default()
            }),
            ..impact::Options::default()
        },
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.threads {
        pool = pool.num_threads(usize::from(n));
    }
    let pool = pool.build().context("cannot start the worker threads")?;
    // The workspaces are the one part that can take seconds (--all-chains
    // on a large tree): a spinner on a terminal.
    let spinner = (args.workspace && !args.quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new_spinner();
        bar.set_message("sampling and comparing the workspaces");
        bar.enable_steady_tick(std::time::Duration::from_millis(100));
        bar
    });
    let result = pool.install(|| diff::compare(&old, &new, &options));
    if let Some(bar) = spinner {
        bar.finish_and_clear();
    }
    let result = result?;
    let gate = args
        .fail_above
        .as_ref()
        .map(|t| (t, threshold::exceeded(&result, t)));
    let exit = match &gate {
        Some((_, exceeded)) if exceeded.is_empty() => Exit::Clean,
        Some(_) => Exit::Findings,
        None if result.changed() => Exit::Findings,
        None => Exit::Clean,
    };
    if !args.quiet
        && let Some(impact) = &result.impact
    {
        for c in &impact.chains {
            eprintln!(
                "chain: {} -> {} ({} coordinates)",
                c.new_base,
                c.new_tip,
                c.coordinates.len()
            );
        }
    }
    let report = Report {
        diff: &result,
        old: &old,
        new: &new,
        gate,
    };
    let text = match args.format {
        OutputFormat::Text => diff::render::text(&report),
        OutputFormat::Markdown => diff::render::markdown(&report),
        OutputFormat::Json => diff::json::to_json(&report)?,
    };
    match &args.output {
        Some(path) if path.as_os_str() != "-" => {
            let mut bytes = text.into_bytes();
            if !bytes.ends_with(b"\n") {
                bytes.push(b'\n');
            }
            urdf_tool::atomic::write(path, &bytes)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        _ => print(&text),
    }
    Ok(exit)
}
