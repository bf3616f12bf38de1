//! The `urdf-tool` binary: parse flags, run, exit with the documented code.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    urdf_tool::cli::run(urdf_tool::cli::Cli::parse())
}
