//! `urdf-tool completions SHELL` and `urdf-tool man`: generated from the
//! clap definitions by clap's own crates, so they never drift from `--help`.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::{Args, CommandFactory};
use clap_complete::Shell;

use super::Cli;
use super::common::{Exit, Failure, write_stdout};

#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell: bash, zsh, fish, powershell or elvish.
    #[arg(value_name = "SHELL")]
    shell: Shell,
}

#[derive(Debug, Args)]
pub struct ManArgs {
    /// Write `urdf-tool.1` and one `urdf-tool-COMMAND.1` per subcommand in
    /// this folder (created if missing) instead of printing `urdf-tool.1`.
    #[arg(short, long, value_name = "DIR")]
    output: Option<PathBuf>,
}

pub fn completions(args: CompletionsArgs) -> Result<Exit, Failure> {
    let mut cmd = Cli::command();
    // Into memory first: the generator panics on a write error, and a
    // closed pipe (`| head`) is not worth one.
    let mut bytes = Vec::new();
    clap_complete::generate(args.shell, &mut cmd, "urdf-tool", &mut bytes);
    if args.shell == Shell::Bash {
        bytes = bash_states_fixed(&bytes);
    }
    write_stdout(&bytes);
    Ok(Exit::Clean)
}

/// clap's bash script names the subcommand states of a hyphenated binary
/// two ways (`cmd="urdf__tool__subcmd__validate"` where it walks the words,
/// `urdf__subcmd__tool__subcmd__validate)` where it completes), so no
/// subcommand's flags ever complete (clap-rs/clap#6421). The walk's
/// spelling is made the only one.
fn bash_states_fixed(script: &[u8]) -> Vec<u8> {
    String::from_utf8_lossy(script)
        .replace("urdf__subcmd__tool", "urdf__tool")
        .into_bytes()
}

pub fn man(args: ManArgs) -> Result<Exit, Failure> {
    let mut cmd = Cli::command().disable_help_subcommand(true);
    cmd.build();
    let Some(dir) = args.output else {
        let mut bytes = Vec::new();
        clap_mangen::Man::new(cmd).render(&mut bytes)?;
        write_stdout(&bytes);
        return Ok(Exit::Clean);
    };
    std::fs::create_dir_all(&dir).map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
    // The top page, then one per visible subcommand (`urdf-tool-fk.1`: the
    // display names `build` gave them).
    let commands = std::iter::once(cmd.clone())
        .chain(cmd.get_subcommands().filter(|s| !s.is_hide_set()).cloned());
    for c in commands {
        let man = clap_mangen::Man::new(c);
        let mut bytes = Vec::new();
        man.render(&mut bytes)?;
        let path = dir.join(man.get_filename());
        urdf_tool::atomic::write(&path, &bytes)
            .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
    }
    Ok(Exit::Clean)
}
