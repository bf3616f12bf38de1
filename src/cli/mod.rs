//! Command-line front end: clap argument types, one file per subcommand.
//!
//! Each subcommand turns its arguments into library calls and renders the
//! result. Nothing here computes kinematics or checks URDFs itself.

mod collide;
mod common;
mod completions;
mod config;
mod diff;
mod dynamics;
mod fix;
mod fk;
mod ik;
mod info;
mod input;
mod plan;
mod report;
mod rules;
mod validate;
mod workspace;
mod xacro;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use common::Exit;

/// Audits robot descriptions (URDF): located checks, kinematics, workspace
/// and acceptance reports.
///
/// Exit codes: 0 clean, 1 findings (or a target not reached), 2 could not run.
#[derive(Debug, Parser)]
#[command(name = "urdf-tool", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// The robot at a glance: root, chain, joints, limits, mass, meshes.
    Info(info::InfoArgs),
    /// Forward kinematics (and the Jacobian) of the base->tip chain.
    Fk(fk::FkArgs),
    /// Inverse kinematics of the base->tip chain for pose targets.
    Ik(ik::IkArgs),
    /// Joint torques of the whole tree (RNEA), payload, margins against effort limits.
    Dynamics(dynamics::DynamicsArgs),
    /// Self- and scene-collision: contact, minimum distance, pairs within a margin (exit 1 on contact).
    Collide(collide::CollideArgs),
    /// Located checks of URDF files and the FK/IK round trip (exit 1 on findings).
    Validate(validate::ValidateArgs),
    /// List the rules, or explain one.
    Rules(rules::RulesArgs),
    /// Repair what the rules can: a diff by default (exit 1 if anything would change).
    Fix(fix::FixArgs),
    /// Monte Carlo workspace of the chain: convex hull (STL), voxels, reach,
    /// dexterity, convergence.
    Workspace(workspace::WorkspaceArgs),
    /// Time-optimal trajectory through waypoints under velocity, acceleration
    /// and torque limits, checked for clearance (exit 1 on a violation).
    Plan(plan::PlanArgs),
    /// The ISO 9283 style acceptance PDF: audit, workspace, test cube,
    /// trajectory, measured accuracy (exit 1 when a criterion fails).
    Report(report::ReportArgs),
    /// What a change to a robot description does to the robot: semantic
    /// changes located in both files, tip displacement, ranges, mass and
    /// gravity torques (exit 1 on a change, or above --fail-above).
    Diff(diff::DiffArgs),
    /// Expand a xacro file to URDF natively (no ROS, no Python), with an
    /// optional source map.
    Xacro(xacro::XacroArgs),
    /// The settings that apply to a file (urdf-tool.toml, flags, defaults)
    /// and where each came from.
    Config(config::ConfigArgs),
    /// Shell completions (bash, zsh, fish, powershell, elvish) on stdout.
    Completions(completions::CompletionsArgs),
    /// The man page on stdout, or every page written to a folder.
    Man(completions::ManArgs),
}

/// Runs the parsed command line and returns the process exit code.
pub fn run(cli: Cli) -> ExitCode {
    let result = match cli.command {
        Command::Info(args) => info::run(args),
        Command::Fk(args) => fk::run(args),
        Command::Ik(args) => ik::run(args),
        Command::Dynamics(args) => dynamics::run(args),
        Command::Collide(args) => collide::run(args),
        Command::Validate(args) => validate::run(args),
        Command::Rules(args) => rules::run(args),
        Command::Fix(args) => fix::run(args),
        Command::Workspace(args) => workspace::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Report(args) => report::run(args),
        Command::Diff(args) => diff::run(args),
        Command::Xacro(args) => xacro::run(args),
        Command::Config(args) => config::run(args),
        Command::Completions(args) => completions::completions(args),
        Command::Man(args) => completions::man(args),
    };
    // Whatever the verdict, an output cut short (a full disk, `> /dev/full`)
    // means the run did not do its job.
    if let Some(e) = common::stdout_failure() {
        if let Err(failure) = &result {
            eprintln!("error: {failure:#}");
        }
        eprintln!("error: cannot write standard output: {e}");
        return ExitCode::from(2);
    }
    match result {
        Ok(exit) => exit.into(),
        Err(failure) => {
            // Located errors print as diagnostics; the rest get a prefix.
            use urdf_tool::model::{LoadError, ModelError};
            let located_model = matches!(
                failure.downcast_ref::<ModelError>(),
                Some(ModelError::Build { .. } | ModelError::Load(LoadError::Invalid(_)))
            );
            if located_model
                || failure
                    .downcast_ref::<urdf_tool::diagnostic::LocatedError>()
                    .is_some()
                || failure
                    .downcast_ref::<urdf_tool::xacro::XacroError>()
                    .is_some()
                || matches!(
                    failure.downcast_ref::<urdf_tool::plan::PlanError>(),
                    Some(urdf_tool::plan::PlanError::Input(_))
                )
            {
                eprintln!("{failure}");
            } else if let Some(ModelError::Load(LoadError::Source(e))) = failure.downcast_ref() {
                // Its message already names the I/O error it comes from.
                eprintln!("error: {e}");
            } else {
                eprintln!("error: {failure:#}");
            }
            Exit::Failure.into()
        }
    }
}
