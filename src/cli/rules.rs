//! `urdf-tool rules`: the rule table, or one rule explained.

use std::fmt::Write;

use anyhow::anyhow;
use clap::Args;

use super::common::{Exit, Failure, print};
use urdf_tool::diagnostic::{Rule, Safety};
use urdf_tool::lint::{REGISTRY, spec};

#[derive(Debug, Args)]
pub struct RulesArgs {
    /// A rule code (U101) or name (missing-inertial) to explain.
    #[arg(value_name = "CODE-OR-NAME")]
    rule: Option<String>,
    /// Accepted by every subcommand; `rules` writes nothing on stderr.
    #[arg(long, short)]
    quiet: bool,
}

pub fn run(args: RulesArgs) -> Result<Exit, Failure> {
    let mut s = String::new();
    match args.rule {
        None => {
            let width = REGISTRY
                .iter()
                .map(|r| r.rule.name().len())
                .max()
                .unwrap_or(0);
            for r in REGISTRY {
                let fix = match r.fix {
                    Some((Safety::Safe, _)) => "fix",
                    Some((Safety::Unsafe, _)) => "unsafe-fix",
                    None => "-",
                };
                let _ = writeln!(
                    s,
                    "{}  {:<width$}  {:<7}  {:<10}  {}",
                    r.rule.code(),
                    r.rule.name(),
                    r.rule.default_severity().to_string(),
                    fix,
                    r.summary
                );
            }
        }
        Some(name) => {
            let rule = Rule::from_code_or_name(name.trim()).ok_or_else(|| {
                anyhow!(
                    "no rule `{name}`{} (`urdf-tool rules` lists them)",
                    urdf_tool::names::hint(
                        name.trim(),
                        "rules",
                        Rule::ALL.iter().map(|r| r.name())
                    )
                )
            })?;
            let r = spec(rule);
            let _ = writeln!(
                s,
                "{} {} ({})\n",
                rule.code(),
                rule.name(),
                rule.default_severity()
            );
            let _ = writeln!(s, "{}\n", r.summary);
            let _ = writeln!(s, "{}\n", r.explanation);
            match r.fix {
                Some((safety, what)) => {
                    let kind = if safety == Safety::Safe {
                        "Fix"
                    } else {
                        "Fix (unsafe: only with `fix --unsafe`)"
                    };
                    let _ = writeln!(s, "{kind}: {what}.\n");
                }
                None => {
                    let _ = writeln!(s, "No automatic fix.\n");
                }
            }
            let _ = writeln!(s, "Example:\n");
            for line in r.example.lines() {
                let _ = writeln!(s, "    {line}");
            }
        }
    }
    print(&s);
    Ok(Exit::Clean)
}
