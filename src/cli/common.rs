//! Arguments and helpers shared by the subcommands.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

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
    /// An argument of a xacro input (`<xacro:arg>`), as NAME:=VALUE.
    /// Repeatable.
    #[arg(long = "arg", value_name = "NAME:=VALUE", value_parser = parse_mapping)]
    pub args: Vec<(String, String)>,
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
    pub fn open_options(&self) -> OpenOptions {
        OpenOptions {
            build: BuildOptions {
                packages: PackageResolver::new(&self.package_path, true)
                    .with_sandbox(self.sandbox.as_deref()),
            },
            xacro_args: self.args.clone(),
        }
    }

    /// Reads and builds the model; notes (joints treated as fixed, extra
    /// roots) go to stderr.
    pub fn load(&self, quiet: bool) -> Result<(RobotFile, Model), Failure> {
        let (file, model) =
            robot_file::load(&self.robot, self.max_file_size, &self.open_options())?;
        if !quiet {
            if let Some(x) = &file.xacro {
                for w in x.warning_lines() {
                    eprintln!("{w}");
                }
            }
            for note in &model.notes {
                eprintln!("{}", file.render_short(note));
            }
        }
        Ok((file, model))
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

/// Writes `text` to stdout, ending with a newline.
pub fn print(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    // A closed pipe (`| head`) is not an error worth a message.
    let _ = out.write_all(text.as_bytes());
    if !text.ends_with('\n') {
        let _ = out.write_all(b"\n");
    }
}
