//! The effective settings of one input file: the command line's flags
//! over its configuration file over the defaults, each value kept with
//! where it came from ([`Origin`]).
//!
//! Owns the precedence (`--select` replaces the file's selection, lists
//! add up, per-file globs apply to the files they match) and the options
//! handed to lint, the round trip and the package resolver. Finding and
//! reading the file is `discovery` and `file`; printing the result is
//! `show`.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::file::{At, Config, RoundTripAt, matches};
use super::paths::absolute;
use crate::diagnostic::{Rule, Severity};
use crate::kinematics::ik::DEFAULT_MAX_RESTARTS;
use crate::lint::LintOptions;
use crate::lint::round_trip::RoundTripOptions;
use crate::lint::selector::{FlagError, flag_rules};

/// Where a resolved setting came from.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Origin {
    /// The built-in default.
    Default,
    /// A command-line flag, e.g. `--fail-on`.
    Flag {
        /// The flag, e.g. `--fail-on`.
        flag: String,
    },
    /// A configuration file, at `file:line:column`.
    Config {
        /// `file:line:column` of the value.
        at: String,
    },
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Origin::Default => f.write_str("default"),
            Origin::Flag { flag } => write!(f, "flag {flag}"),
            Origin::Config { at } => f.write_str(at),
        }
    }
}

/// A resolved value and where it came from.
#[derive(Debug, Clone)]
pub struct Setting<T> {
    /// The value.
    pub value: T,
    /// Where it came from.
    pub origin: Origin,
}

impl<T> Setting<T> {
    fn default(value: T) -> Self {
        Self {
            value,
            origin: Origin::Default,
        }
    }

    fn flag(value: T, flag: &str) -> Self {
        Self {
            value,
            origin: Origin::Flag { flag: flag.into() },
        }
    }

    fn config(at: &At<T>) -> Self
    where
        T: Clone,
    {
        Self {
            value: at.value.clone(),
            origin: Origin::Config { at: at.at.clone() },
        }
    }
}

/// What the command line said; `None` and empty lists: not given.
#[derive(Debug, Clone, Default)]
pub struct Flags {
    /// `--select`: replaces the file's `select` and `extend-select`.
    pub select: Option<Vec<String>>,
    /// `--extend-select`: enabled on top of the file's selection.
    pub extend_select: Vec<String>,
    /// `--ignore`: added to the file's.
    pub ignore: Vec<String>,
    /// `--fail-on`: replaces the file's `fail-on`.
    pub fail_on: Option<Severity>,
    /// `--package-path`: searched before the file's `[packages] paths`.
    pub package_paths: Vec<PathBuf>,
    /// `--arg NAME:=VALUE`: each wins over the file's argument of that name.
    pub xacro_args: Vec<(String, String)>,
    /// `--exclude`: with the file's.
    pub exclude: Vec<String>,
    /// `--samples`, `--seed`, `--pos-tol` and the other round-trip flags.
    pub round_trip: RoundTripFlags,
}

/// The round-trip flags.
#[derive(Debug, Clone, Default)]
pub struct RoundTripFlags {
    /// `--no-round-trip` gives `Some(false)`.
    pub enabled: Option<bool>,
    /// `--samples`: how many random configurations to try.
    pub samples: Option<usize>,
    /// `--seed`: the seed the samples are drawn from.
    pub seed: Option<u64>,
    /// `--pos-tol`: position tolerance, m.
    pub pos_tol: Option<f64>,
    /// `--rot-tol`: rotation tolerance, rad.
    pub rot_tol: Option<f64>,
    /// `--max-restarts`: most IK restarts per sample.
    pub max_restarts: Option<usize>,
    /// `--min-success`: fraction of samples that must pass (0..=1).
    pub min_success: Option<f64>,
}

/// One rule's resolved state.
#[derive(Debug, Clone)]
pub struct RuleSetting {
    /// The rule.
    pub rule: Rule,
    /// Whether it is reported.
    pub enabled: Setting<bool>,
    /// The severity of its findings.
    pub severity: Setting<Severity>,
}

/// The round trip's resolved options.
#[derive(Debug, Clone)]
pub struct RoundTripSettings {
    /// Whether the round trip runs.
    pub enabled: Setting<bool>,
    /// How many random configurations to try.
    pub samples: Setting<usize>,
    /// The seed the samples are drawn from.
    pub seed: Setting<u64>,
    /// m
    pub pos_tol: Setting<f64>,
    /// rad
    pub rot_tol: Setting<f64>,
    /// Most IK restarts per sample.
    pub max_restarts: Setting<usize>,
    /// Fraction of samples that must pass (0..=1).
    pub min_success: Setting<f64>,
}

/// Everything that applies to one input file.
#[derive(Debug, Clone)]
pub struct Settings {
    /// The configuration file used, if any.
    pub config: Option<PathBuf>,
    /// Every rule, in code order.
    pub rules: Vec<RuleSetting>,
    /// Lowest severity that fails the file.
    pub fail_on: Setting<Severity>,
    /// Flags' folders first, then the file's.
    pub package_paths: Vec<Setting<PathBuf>>,
    /// Globs leaving paths out of folder walks: the flags', then the file's.
    pub exclude: Vec<Setting<String>>,
    /// The round trip's options.
    pub round_trip: RoundTripSettings,
    /// In the order given to the expander; one per name.
    pub xacro_args: Vec<Setting<(String, String)>>,
}

impl Settings {
    /// The settings of input `file` under `config` (None: defaults) and
    /// the command line's `flags`.
    pub fn resolve(
        config: Option<&Config>,
        file: &Path,
        flags: &Flags,
    ) -> Result<Settings, FlagError> {
        let file = absolute(file);
        let mut rules: Vec<RuleSetting> = Rule::ALL
            .iter()
            .map(|&rule| RuleSetting {
                rule,
                enabled: Setting::default(true),
                severity: Setting::default(rule.default_severity()),
            })
            .collect();
        let set = |rules: &mut Vec<RuleSetting>, which: &[Rule], on: bool, origin: &Origin| {
            for r in rules.iter_mut().filter(|r| which.contains(&r.rule)) {
                r.enabled = Setting {
                    value: on,
                    origin: origin.clone(),
                };
            }
        };
        let from = |at: &str| Origin::Config { at: at.to_string() };
        if let Some(c) = config {
            if let Some((select, at)) = &c.select {
                set(&mut rules, Rule::ALL, false, &from(at));
                for s in select {
                    set(&mut rules, &s.value, true, &from(&s.at));
                }
            }
            for s in &c.extend_select {
                set(&mut rules, &s.value, true, &from(&s.at));
            }
            for s in &c.ignore {
                set(&mut rules, &s.value, false, &from(&s.at));
            }
        }
        if let Some(select) = &flags.select {
            let flag = Origin::Flag {
                flag: "--select".into(),
            };
            set(&mut rules, Rule::ALL, false, &flag);
            set(&mut rules, &flag_rules(select, "--select")?, true, &flag);
        }
        let extend = flag_rules(&flags.extend_select, "--extend-select")?;
        set(
            &mut rules,
            &extend,
            true,
            &Origin::Flag {
                flag: "--extend-select".into(),
            },
        );
        let ignore = flag_rules(&flags.ignore, "--ignore")?;
        set(
            &mut rules,
            &ignore,
            false,
            &Origin::Flag {
                flag: "--ignore".into(),
            },
        );
        let mut fail_on = Setting::default(Severity::Error);
        let mut package_paths: Vec<Setting<PathBuf>> = flags
            .package_paths
            .iter()
            .map(|p| Setting::flag(p.clone(), "--package-path"))
            .collect();
        let mut exclude: Vec<Setting<String>> = flags
            .exclude
            .iter()
            .map(|g| Setting::flag(g.clone(), "--exclude"))
            .collect();
        let rt = &flags.round_trip;
        let defaults = RoundTripOptions::default();
        fn pick<T: Clone>(
            flag: Option<T>,
            name: &str,
            file: &Option<At<T>>,
            default: T,
        ) -> Setting<T> {
            match (flag, file) {
                (Some(v), _) => Setting::flag(v, name),
                (None, Some(at)) => Setting::config(at),
                (None, None) => Setting::default(default),
            }
        }
        let empty = RoundTripAt::default();
        let crt = config.map_or(&empty, |c| &c.round_trip);
        let round_trip = RoundTripSettings {
            enabled: pick(rt.enabled, "--no-round-trip", &crt.enabled, true),
            samples: pick(rt.samples, "--samples", &crt.samples, defaults.samples),
            seed: pick(rt.seed, "--seed", &crt.seed, defaults.seed),
            pos_tol: pick(
                rt.pos_tol,
                "--pos-tol",
                &crt.pos_tol,
                defaults.position_tolerance,
            ),
            rot_tol: pick(
                rt.rot_tol,
                "--rot-tol",
                &crt.rot_tol,
                defaults.rotation_tolerance,
            ),
            max_restarts: pick(
                rt.max_restarts,
                "--max-restarts",
                &crt.max_restarts,
                DEFAULT_MAX_RESTARTS,
            ),
            min_success: pick(rt.min_success, "--min-success", &crt.min_success, 1.0),
        };
        let mut xacro_args: Vec<Setting<(String, String)>> = Vec::new();
        let mut put = |arg: Setting<(String, String)>| match xacro_args
            .iter_mut()
            .find(|a| a.value.0 == arg.value.0)
        {
            Some(old) => *old = arg,
            None => xacro_args.push(arg),
        };
        if let Some(c) = config {
            for (r, at) in &c.severity {
                if let Some(s) = rules.iter_mut().find(|s| s.rule == *r) {
                    s.severity = Setting::config(at);
                }
            }
            for pf in &c.per_file_ignores {
                if matches(&pf.matcher, &c.dir, &file) {
                    set(&mut rules, &pf.value, false, &from(&pf.glob.at));
                }
            }
            if let Some(f) = &c.fail_on {
                fail_on = Setting::config(f);
            }
            package_paths.extend(c.package_paths.iter().map(Setting::config));
            exclude.extend(c.exclude.iter().map(Setting::config));
            for a in &c.xacro_args {
                put(Setting::config(a));
            }
            for pf in &c.per_file_args {
                if matches(&pf.matcher, &c.dir, &file) {
                    for a in &pf.value {
                        put(Setting::config(a));
                    }
                }
            }
        }
        for a in &flags.xacro_args {
            put(Setting::flag(a.clone(), "--arg"));
        }
        if let Some(f) = flags.fail_on {
            fail_on = Setting::flag(f, "--fail-on");
        }
        Ok(Settings {
            config: config.map(|c| c.path.clone()),
            rules,
            fail_on,
            package_paths,
            exclude,
            round_trip,
            xacro_args,
        })
    }

    /// The lint options: rules not enabled are ignored, severities
    /// overridden.
    pub fn lint_options(&self) -> LintOptions {
        LintOptions {
            ignore: self
                .rules
                .iter()
                .filter(|r| !r.enabled.value)
                .map(|r| r.rule)
                .collect(),
            severity: self
                .rules
                .iter()
                .filter(|r| r.severity.value != r.rule.default_severity())
                .map(|r| (r.rule, r.severity.value))
                .collect(),
        }
    }

    /// The round trip's options, None when it is off.
    pub fn round_trip_options(&self) -> Option<RoundTripOptions> {
        let rt = &self.round_trip;
        rt.enabled.value.then_some(RoundTripOptions {
            samples: rt.samples.value,
            seed: rt.seed.value,
            position_tolerance: rt.pos_tol.value,
            rotation_tolerance: rt.rot_tol.value,
            max_restarts: rt.max_restarts.value,
        })
    }

    /// The package search folders, in search order.
    pub fn package_paths(&self) -> Vec<PathBuf> {
        self.package_paths.iter().map(|p| p.value.clone()).collect()
    }

    /// The xacro arguments as (name, value), in the order given to the expander.
    pub fn xacro_args(&self) -> Vec<(String, String)> {
        self.xacro_args.iter().map(|a| a.value.clone()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::file::tests::parse;

    #[test]
    fn flags_override_the_file_and_the_file_overrides_defaults() {
        let c = parse(
            "[lint]\nfail-on = \"warning\"\nignore = [\"U207\"]\n[round-trip]\nsamples = 7\nseed = 3\n",
        )
        .unwrap();
        let flags = Flags {
            fail_on: Some(Severity::Info),
            round_trip: RoundTripFlags {
                seed: Some(9),
                ..RoundTripFlags::default()
            },
            ..Flags::default()
        };
        let s = Settings::resolve(Some(&c), Path::new("/repo/a.urdf"), &flags).unwrap();
        assert_eq!(s.fail_on.value, Severity::Info);
        assert_eq!(s.round_trip.samples.value, 7);
        assert_eq!(
            s.round_trip.samples.origin,
            Origin::Config {
                at: "urdf-tool.toml:5:11".into()
            }
        );
        assert_eq!(s.round_trip.seed.value, 9);
        assert_eq!(s.round_trip.max_restarts.origin, Origin::Default);
        assert!(
            s.lint_options()
                .ignore
                .contains(&Rule::ZeroConfigurationOutsideLimits)
        );
        // --select replaces the file's selection.
        let flags = Flags {
            select: Some(vec!["U2".into()]),
            ..Flags::default()
        };
        let s = Settings::resolve(Some(&c), Path::new("/repo/a.urdf"), &flags).unwrap();
        let ignored = s.lint_options().ignore;
        assert!(!ignored.contains(&Rule::ZeroConfigurationOutsideLimits));
        assert!(ignored.contains(&Rule::MissingInertial));
    }

    #[test]
    fn per_file_settings_follow_their_globs() {
        let c = parse(
            "[lint.per-file-ignores]\n\"sim/*.urdf\" = [\"U405\"]\n[xacro]\nargs = { a = \"1\", b = 2 }\nper-file-args = { \"ur.urdf.xacro\" = { a = \"x\", c = true } }\n",
        )
        .unwrap();
        let f = Flags {
            xacro_args: vec![("c".into(), "flag".into())],
            ..Flags::default()
        };
        let s = Settings::resolve(Some(&c), Path::new("/repo/sim/arm.urdf"), &f).unwrap();
        assert!(s.lint_options().ignore.contains(&Rule::MissingCollision));
        assert_eq!(
            s.xacro_args(),
            vec![
                ("a".into(), "1".into()),
                ("b".into(), "2".into()),
                ("c".into(), "flag".into())
            ]
        );
        let s = Settings::resolve(Some(&c), Path::new("/repo/x/ur.urdf.xacro"), &f).unwrap();
        assert!(!s.lint_options().ignore.contains(&Rule::MissingCollision));
        assert_eq!(
            s.xacro_args(),
            vec![
                ("a".into(), "x".into()),
                ("b".into(), "2".into()),
                ("c".into(), "flag".into())
            ]
        );
        // Outside the config's folder no glob matches.
        let s = Settings::resolve(Some(&c), Path::new("/elsewhere/sim/arm.urdf"), &f).unwrap();
        assert!(!s.lint_options().ignore.contains(&Rule::MissingCollision));
    }
}
