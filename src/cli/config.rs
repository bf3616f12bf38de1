//! `urdf-tool config`: the settings that apply to a file, and where each
//! came from (a flag, a line of `urdf-tool.toml`, or the default).

use std::path::PathBuf;

use anyhow::anyhow;
use clap::{Args, ValueEnum};

use super::common::{Exit, Failure, print};
use super::validate::SettingsArgs;
use urdf_tool::config::{ResolveError, settings_for};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ConfigFormat {
    Text,
    Json,
}

#[derive(Debug, Args)]
pub struct ConfigArgs {
    /// An input file, or a folder (the settings of a file in it).
    #[arg(value_name = "PATH", default_value = ".")]
    path: PathBuf,
    #[command(flatten)]
    settings: SettingsArgs,
    #[arg(long, value_enum, default_value = "text")]
    format: ConfigFormat,
}

pub fn run(args: ConfigArgs) -> Result<Exit, Failure> {
    // The settings of a file that is not there would describe nothing: a
    // typo must not read as "defaults apply".
    if let Err(e) = std::fs::metadata(&args.path) {
        return Err(anyhow!("{}: {e}", args.path.display()));
    }
    let settings = settings_for(&args.path, args.settings.choice(), &args.settings.flags()?)
        .map_err(|e| match e {
            // Printed as a located diagnostic, without an `error:` prefix.
            ResolveError::Config(e) => Failure::from(e),
            other => anyhow!(other),
        })?;
    print(&match args.format {
        ConfigFormat::Text => settings.render_text(),
        ConfigFormat::Json => settings.render_json(),
    });
    Ok(Exit::Clean)
}
