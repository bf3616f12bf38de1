//! Arguments and helpers shared by the subcommands.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use urdf_tool::config::{Choice, Flags, ResolveError, settings_for};
use urdf_tool::kinematics::{Chain, choose_tip};
use urdf_tool::model::{BuildOptions, Model};
use urdf_tool::packages::PackageResolver;
use urdf_tool::robot_file::{self, OpenOptions, RobotFile};
use urdf_tool::source::DEFAULT_MAX_FILE_SIZE;

/// The documented exit codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// 0: ran, nothing to report.
    Clean,
    /// 1: ran, and found something (a finding, a target not reached).
    Findings,
    /// 2: could not run (bad input, unreadable file).
    Failure,
}

impl From<Exit> for ExitCode {
    fn from(e: Exit) -> Self {
        ExitCode::from(match e {
            Exit::Clean => 0,
            Exit::Findings => 1,
            Exit::Failure => 2,
        })
    }
}

/// An error that stops a command (exit 2). Located errors carry their
/// `file:line:column` in the message.
pub type Failure = anyhow::Error;

/// What `--timeout-ms` (a hidden, accepted spelling) prints.
pub const TIMEOUT_IGNORED: &str = "warning: --timeout-ms is ignored: IK stops after --max-restarts restarts, so results do not depend on the machine's speed or load";

/// What `plan` and `report` print on stdout: a text summary, or the JSON
/// their `--json FILE` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SummaryFormat {
    Text,
    Json,
}

/// Says that `--FLAG` (a list over every independent joint) is spelled
/// `--FLAG-all` now.
pub fn warn_all_joints_flag(flag: &str) {
    eprintln!(
        "warning: --{flag} is now --{flag}-all (every independent joint of the robot; fk and ik's --q is the chain's); the old spelling goes in a later release"
    );
}

/// Whether an output path is `-`, standard output.
pub fn is_stdout(path: &std::path::Path) -> bool {
    path.as_os_str() == "-"
}

/// How a robot file is found and read.
#[derive(Debug, Clone, Args)]
pub struct RobotArgs {
    /// The URDF (or xacro) file; `-` reads standard input.
    #[arg(value_name = "ROBOT")]
    pub robot: PathBuf,
    /// Arguments of a xacro input after the file, as xacro and ROS write
    /// them: NAME:=VALUE (the same as --arg).
    #[arg(value_name = "NAME:=VALUE", value_parser = parse_mapping)]
    pub mappings: Vec<(String, String)>,
    /// A ROS package root, a folder holding packages, or a ROS 2 install
    /// prefix, for `package://NAME/...` URIs (repeatable). Searched before
    /// AMENT_PREFIX_PATH, ROS_PACKAGE_PATH and the folders above the file.
    #[arg(long = "package-path", value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
    /// Refuse files larger than this many bytes.
    #[arg(long, value_name = "BYTES", default_value_t = DEFAULT_MAX_FILE_SIZE)]
    pub max_file_size: u64,
    /// Read no mesh, and no file a xacro input includes or loads, outside
    /// this folder (for CI on untrusted files).
    #[arg(long, value_name = "DIR")]
    pub sandbox: Option<PathBuf>,
    /// Refuse `$(env NAME)` and `$(optenv NAME)` in xacro inputs (implied
    /// by --sandbox): an untrusted file cannot copy the environment into the
    /// output or its messages.
    #[arg(long)]
    pub no_env: bool,
    /// An argument of a xacro input (`<xacro:arg>`), as NAME:=VALUE.
    /// Repeatable.
    #[arg(long = "arg", value_name = "NAME:=VALUE", value_parser = parse_mapping)]
    pub args: Vec<(String, String)>,
}

/// The xacro arguments of a command line: those after the file
/// (`NAME:=VALUE`, as xacro takes them), then the `--arg` ones; a later
/// one of a name wins, as in xacro.
pub fn given_args(
    mappings: &[(String, String)],
    args: &[(String, String)],
) -> Vec<(String, String)> {
    mappings.iter().chain(args).cloned().collect()
}

/// A xacro argument: (name, value).
pub type Mapping = (String, String);

/// Splits positional words into paths and `NAME:=VALUE` mappings, for
/// commands whose positionals are a list of files (validate, diff): a word
/// holding `:=` that names no existing file is a mapping.
pub fn split_mappings<T: AsRef<std::ffi::OsStr>>(
    words: &[T],
) -> Result<(Vec<PathBuf>, Vec<Mapping>), Failure> {
    let mut paths = Vec::new();
    let mut mappings = Vec::new();
    for w in words {
        let w = w.as_ref();
        match w.to_str() {
            Some(s) if s.contains(":=") && !std::path::Path::new(w).exists() => {
                mappings.push(parse_mapping(s).map_err(|e| anyhow::anyhow!(e))?);
            }
            _ => paths.push(PathBuf::from(w)),
        }
    }
    Ok((paths, mappings))
}

/// How to open `robot`: the packages and xacro arguments the command line
/// gives, over those of the `urdf-tool.toml` governing the file (its
/// `[packages] paths`, `[xacro] args` and `per-file-args`), as validate
/// reads them; standard input (`-`) has no configuration.
pub fn open_options(
    robot: &std::path::Path,
    package_paths: &[PathBuf],
    xacro_args: Vec<(String, String)>,
    sandbox: Option<&std::path::Path>,
) -> Result<OpenOptions, Failure> {
    let (package_paths, xacro_args) = if is_stdout(robot) {
        (package_paths.to_vec(), xacro_args)
    } else {
        let flags = Flags {
            package_paths: package_paths.to_vec(),
            xacro_args,
            ..Flags::default()
        };
        let settings = settings_for(robot, Choice::Discover, &flags).map_err(|e| match e {
            // Printed as a located diagnostic, without an `error:` prefix.
            ResolveError::Config(e) => Failure::from(e),
            other => anyhow::anyhow!(other),
        })?;
        (settings.package_paths(), settings.xacro_args())
    };
    Ok(OpenOptions {
        build: BuildOptions {
            packages: PackageResolver::new(&package_paths, true).with_sandbox(sandbox),
        },
        xacro_args,
        no_env: sandbox.is_some(),
    })
}

/// `NAME:=VALUE`, as xacro reads its command-line mappings.
pub fn parse_mapping(s: &str) -> Result<(String, String), String> {
    match s.split_once(":=") {
        Some((name, value)) if !name.trim().is_empty() => {
            Ok((name.trim().to_string(), value.trim().to_string()))
        }
        _ => Err(format!("`{s}` is not NAME:=VALUE")),
    }
}

/// Which chain of the tree to use.
#[derive(Debug, Clone, Args)]
pub struct ChainArgs {
    /// Base link of the chain [default: the root link].
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// Tip link of the chain [default: the tool frame, never a gripper finger].
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Text,
    Json,
    Csv,
}

impl RobotArgs {
    /// The packages and xacro arguments of the robot file: the command
    /// line's over those of the `urdf-tool.toml` that governs it.
    pub fn open_options(&self) -> Result<OpenOptions, Failure> {
        let mut options = open_options(
            &self.robot,
            &self.package_path,
            given_args(&self.mappings, &self.args),
            self.sandbox.as_deref(),
        )?;
        options.no_env |= self.no_env;
        Ok(options)
    }

    /// Reads and builds the model; notes (joints treated as fixed, extra
    /// roots) go to stderr.
    pub fn load(&self, quiet: bool) -> Result<(RobotFile, Model), Failure> {
        let (file, model) =
            robot_file::load(&self.robot, self.max_file_size, &self.open_options()?)?;
        if !quiet {
            print_notes(&file, &model);
        }
        Ok((file, model))
    }

    /// Reads the file and builds what can be built of its model, as
    /// `validate` does: what reading found and the builder's errors are
    /// printed on stderr (errors even with `quiet`), and returned.
    pub fn load_lenient(
        &self,
        quiet: bool,
    ) -> Result<(RobotFile, Model, Vec<urdf_tool::diagnostic::Diagnostic>), Failure> {
        let (file, model, findings) =
            robot_file::load_lenient(&self.robot, self.max_file_size, &self.open_options()?)?;
        if !quiet {
            print_notes(&file, &model);
        }
        for d in &findings {
            eprintln!("{}", file.render_short(d));
        }
        Ok((file, model, findings))
    }
}

/// The xacro expansion's warnings and the model's notes, on stderr.
fn print_notes(file: &RobotFile, model: &Model) {
    if let Some(x) = &file.xacro {
        for w in x.warning_lines() {
            eprintln!("{w}");
        }
    }
    for note in &model.notes {
        eprintln!("{}", file.render_short(note));
    }
}

impl ChainArgs {
    /// Selects the chain and says on stderr which base and tip were chosen.
    pub fn select(&self, model: &Model, quiet: bool) -> Result<Chain, Failure> {
        let chain = Chain::select(model, self.base.as_deref(), self.tip.as_deref())?;
        if !quiet {
            eprintln!("{}", describe_chain(model, &chain, self));
        }
        Ok(chain)
    }
}

/// "chain: base -> tool0 (6 coordinates: ...; base default, tip default = tool frame: ...)".
pub fn describe_chain(model: &Model, chain: &Chain, args: &ChainArgs) -> String {
    let how = |given: bool| if given { "given" } else { "default" };
    format!(
        "chain: {} -> {} ({} coordinate{}: {}; base {}, tip {}{})",
        model.links[chain.base_link].name,
        model.links[chain.tip_link].name,
        chain.dof(),
        if chain.dof() == 1 { "" } else { "s" },
        chain.coordinate_names(model).join(", "),
        how(args.base.is_some()),
        how(args.tip.is_some()),
        if args.tip.is_none() {
            format!(" = {}", choose_tip(model, chain.base_link).rule)
        } else {
            String::new()
        },
    )
}

/// The first error writing standard output, other than a closed pipe.
static STDOUT_ERROR: std::sync::Mutex<Option<std::io::Error>> = std::sync::Mutex::new(None);

/// Keeps a write error on stdout for the exit code (a closed pipe, `|
/// head`, is not an error worth a message).
pub fn keep_stdout_error(result: std::io::Result<()>) {
    if let Err(e) = result
        && e.kind() != std::io::ErrorKind::BrokenPipe
    {
        let mut kept = STDOUT_ERROR.lock().unwrap_or_else(|p| p.into_inner());
        kept.get_or_insert(e);
    }
}

/// Writes `bytes` to stdout; an error is kept for [`stdout_failure`].
pub fn write_stdout(bytes: &[u8]) {
    use std::io::Write;
    keep_stdout_error(std::io::stdout().lock().write_all(bytes));
}

/// Writes `text` to stdout, ending with a newline.
pub fn print(text: &str) {
    write_stdout(text.as_bytes());
    if !text.ends_with('\n') {
        write_stdout(b"\n");
    }
}

/// Flushes stdout and returns the first error writing it, if any: the
/// output is incomplete (a full disk, `> /dev/full`), so the run could not
/// do its job.
pub fn stdout_failure() -> Option<std::io::Error> {
    use std::io::Write;
    keep_stdout_error(std::io::stdout().lock().flush());
    STDOUT_ERROR
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .take()
}
