//! `urdf-tool xacro`: expands a xacro file to URDF (stdout, or `-o`), and
//! with `--source-map` writes where every element and attribute came from.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;

use super::common::{Exit, Failure, given_args, open_options, parse_mapping};
use urdf_tool::source::DEFAULT_MAX_FILE_SIZE;
use urdf_tool::xacro::{self, XacroOptions};

#[derive(Debug, Args)]
pub struct XacroArgs {
    /// The top-level xacro file.
    #[arg(value_name = "TOP")]
    top: PathBuf,
    /// Arguments as xacro takes them: NAME:=VALUE (`<xacro:arg>` values).
    #[arg(value_name = "NAME:=VALUE", value_parser = parse_mapping)]
    mappings: Vec<(String, String)>,
    /// An argument, as NAME:=VALUE, spelled as every other command takes
    /// it (the same as a NAME:=VALUE after the file). Repeatable.
    #[arg(long = "arg", value_name = "NAME:=VALUE", value_parser = parse_mapping)]
    args: Vec<(String, String)>,
    /// A ROS package root or a folder holding package roots, for
    /// `$(find pkg)` (repeatable; then ROS_PACKAGE_PATH, AMENT_PREFIX_PATH).
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// Open no included or loaded file outside this folder.
    #[arg(long, value_name = "DIR")]
    sandbox: Option<PathBuf>,
    /// Refuse `$(env NAME)` and `$(optenv NAME)` (implied by --sandbox): an
    /// untrusted file cannot copy the environment into the output or its
    /// messages.
    #[arg(long)]
    no_env: bool,
    /// Resolve TOP, when relative, and `$(cwd)` against this folder, as
    /// xacro's --root-dir does (the output path stays relative to the
    /// current folder).
    #[arg(long = "root-dir", value_name = "DIR")]
    root_dir: Option<PathBuf>,
    /// Write the URDF here instead of stdout (`-` for stdout).
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Also write the source map (JSON): every element and attribute of
    /// the output with the file, line and column it came from.
    #[arg(long = "source-map", value_name = "FILE.json")]
    source_map: Option<PathBuf>,
    /// Refuse files larger than this many bytes.
    #[arg(long, value_name = "BYTES", default_value_t = DEFAULT_MAX_FILE_SIZE)]
    max_file_size: u64,
    /// No warnings on stderr.
    #[arg(long, short)]
    quiet: bool,
}

pub fn run(args: XacroArgs) -> Result<Exit, Failure> {
    let top = match &args.root_dir {
        Some(root) if args.top.is_relative() && args.top.as_os_str() != "-" => root.join(&args.top),
        _ => args.top.clone(),
    };
    let open = open_options(
        &top,
        &args.package_path,
        given_args(&args.mappings, &args.args),
        args.sandbox.as_deref(),
    )?;
    let options = XacroOptions {
        root_dir: args.root_dir.clone(),
        no_env: args.no_env || args.sandbox.is_some(),
        ..open.xacro(args.max_file_size)
    };
    let (urdf, expansion) = xacro::expand(&top, &options)?;
    if !args.quiet {
        for w in expansion.warning_lines() {
            eprintln!("{w}");
        }
    }
    // The URDF and its source map are written as a set: a source map that
    // cannot be written leaves no URDF behind (and prints none).
    let json = match &args.source_map {
        Some(_) => Some(serde_json::to_string_pretty(&expansion.to_json(&urdf))?),
        None => None,
    };
    let mut files: Vec<(&std::path::Path, &[u8])> = Vec::new();
    let to_file = args
        .output
        .as_deref()
        .filter(|out| *out != std::path::Path::new("-"));
    if let Some(out) = to_file {
        // As xacro does, a missing output folder is made.
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| anyhow!("cannot make the folder {}: {e}", dir.display()))?;
        }
        files.push((out, urdf.text().as_bytes()));
    }
    if let (Some(map), Some(json)) = (&args.source_map, &json) {
        files.push((map, json.as_bytes()));
    }
    urdf_tool::atomic::write_set(&files).map_err(|e| {
        anyhow!(
            "cannot write {}: {}{}",
            e.path.display(),
            e.error,
            match e.written {
                0 if files.len() > 1 => " (nothing was written)",
                0 => "",
                _ => " (the files before it were written)",
            }
        )
    })?;
    if to_file.is_none() {
        super::common::write_stdout(urdf.text().as_bytes());
    }
    Ok(Exit::Clean)
}
