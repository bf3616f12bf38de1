//! The `urdf-tool` binary: parse flags, run, exit with the documented code.

use std::process::ExitCode;

use clap::Parser;

mod cli;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    // A mesh parser panic becomes a diagnostic on its <mesh>; say nothing
    // else about it.
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        if !urdf_tool::mesh::parsing_mesh() {
            report(info);
        }
    }));
    // Interrupted mid-write: drop the temporary file (the target is never
    // touched before its atomic rename) and exit as shells expect.
    let _ = ctrlc::set_handler(|| {
        urdf_tool::atomic::remove_in_flight();
        std::process::exit(130);
    });
    // Bad input is reported, never a panic; should a bug panic anyway, exit 2
    // ("could not run") rather than 101, so CI jobs read it correctly.
    std::panic::catch_unwind(|| cli::run(cli)).unwrap_or_else(|_| {
        eprintln!(
            "error: internal error in urdf-tool (a bug: please report it with the input file)"
        );
        ExitCode::from(2)
    })
}
