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
    /// `json`: every rule (or the one named) as an object: code, name,
    /// default severity, fix, summary, explanation, example.
    #[arg(long, value_enum, default_value = "text")]
    format: RulesFormat,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RulesFormat {
    Text,
    Json,
}

/// One rule in `--format json`.
#[derive(serde::Serialize)]
struct JsonRule {
    code: &'static str,
    name: &'static str,
    severity: String,
    /// `safe`, `unsafe`, or null without a fix.
    fix: Option<&'static str>,
    /// What the fix does, when there is one.
    fix_title: Option<&'static str>,
    summary: &'static str,
    explanation: &'static str,
    example: &'static str,
}

fn json_rule(r: &urdf_tool::lint::RuleSpec) -> JsonRule {
    JsonRule {
        code: r.rule.code(),
        name: r.rule.name(),
        severity: r.rule.default_severity().to_string(),
        fix: r.fix.map(|(safety, _)| match safety {
            Safety::Safe => "safe",
            Safety::Unsafe => "unsafe",
        }),
        fix_title: r.fix.map(|(_, what)| what),
        summary: r.summary,
        explanation: r.explanation,
        example: r.example,
    }
}

/// The rule `name` names (a code or a name), or an error with the closest.
fn named(name: &str) -> Result<Rule, Failure> {
    Rule::from_code_or_name(name.trim()).ok_or_else(|| {
        anyhow!(
            "no rule `{name}`{} (`urdf-tool rules` lists them)",
            urdf_tool::names::hint(name.trim(), "rules", Rule::ALL.iter().map(|r| r.name()))
        )
    })
}

pub fn run(args: RulesArgs) -> Result<Exit, Failure> {
    if args.format == RulesFormat::Json {
        let json = match &args.rule {
            None => serde_json::to_string_pretty(
                &REGISTRY.iter().map(|r| json_rule(r)).collect::<Vec<_>>(),
            ),
            Some(name) => serde_json::to_string_pretty(&json_rule(spec(named(name)?))),
        }?;
        print(&json);
        return Ok(Exit::Clean);
    }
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
            let rule = named(&name)?;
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
