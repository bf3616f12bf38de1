//! One `urdf-tool.toml`, read and checked: every value in range, every
//! rule and glob valid, each kept with the `file:line:column` that set it.
//!
//! Owns the checks on values and the errors located in the file; what the
//! file may contain is `schema`, the rules a selector names are
//! [`lint::selector`](crate::lint::selector)'s, and merging the file with
//! flags and defaults is `resolve`.

use std::ops::Range;
use std::path::{Path, PathBuf};

use ignore::gitignore::{Gitignore, GitignoreBuilder};
use toml::Spanned;

use super::paths::absolute;
use super::schema::{List, RawArgs, RawConfig};
use crate::diagnostic::LocatedError;
use crate::diagnostic::{Rule, Severity};
use crate::lint::selector::{no_rule, rules_named};
use crate::located;
use crate::source::Source;

/// Configuration files are small; a larger one is refused.
const MAX_CONFIG_SIZE: u64 = 1024 * 1024;

/// A value and the place in the configuration file that set it.
#[derive(Debug, Clone)]
pub(super) struct At<T> {
    /// The value.
    pub(super) value: T,
    /// `file:line:column` of the value.
    pub(super) at: String,
}

/// Rules named in the file, and where.
pub(super) type RuleList = Vec<At<Vec<Rule>>>;

/// Xacro arguments (name, value) named in the file, and where.
pub(super) type ArgList = Vec<At<(String, String)>>;

/// One parsed `urdf-tool.toml`.
#[derive(Debug)]
pub struct Config {
    /// The file, as it is displayed.
    pub path: PathBuf,
    /// Its folder, absolute: globs and package paths are relative to it.
    pub(super) dir: PathBuf,
    pub(super) exclude: Vec<At<String>>,
    exclude_matcher: Gitignore,
    /// `select`, and where the list stands (it turns every other rule off).
    pub(super) select: Option<(RuleList, String)>,
    pub(super) extend_select: RuleList,
    pub(super) ignore: RuleList,
    pub(super) fail_on: Option<At<Severity>>,
    pub(super) severity: Vec<(Rule, At<Severity>)>,
    pub(super) per_file_ignores: Vec<PerFile<Vec<Rule>>>,
    pub(super) package_paths: Vec<At<PathBuf>>,
    pub(super) round_trip: RoundTripAt,
    pub(super) xacro_args: ArgList,
    pub(super) per_file_args: Vec<PerFile<ArgList>>,
}

/// Settings for the files a glob matches.
#[derive(Debug)]
pub(super) struct PerFile<T> {
    pub(super) glob: At<String>,
    pub(super) matcher: Gitignore,
    pub(super) value: T,
}

/// `[round-trip]`, each value with where it was set.
#[derive(Debug, Default)]
pub(super) struct RoundTripAt {
    pub(super) enabled: Option<At<bool>>,
    pub(super) samples: Option<At<usize>>,
    pub(super) seed: Option<At<u64>>,
    pub(super) pos_tol: Option<At<f64>>,
    pub(super) rot_tol: Option<At<f64>>,
    pub(super) max_restarts: Option<At<usize>>,
    pub(super) min_success: Option<At<f64>>,
}

/// `error`, `warning` or `info`.
fn parse_severity(s: &str) -> Option<Severity> {
    match s {
        "error" => Some(Severity::Error),
        "warning" => Some(Severity::Warning),
        "info" => Some(Severity::Info),
        _ => None,
    }
}

impl Config {
    /// Reads and checks `path`; every problem is located in it.
    pub fn read(path: &Path) -> Result<Self, LocatedError> {
        let source = Source::read(path, MAX_CONFIG_SIZE)
            .map_err(|e| LocatedError::file(path, strip_path(&e.to_string(), path)))?;
        Self::parse(&source, &absolute(path))
    }

    /// Parses a configuration held in `source`; `file` is its absolute path.
    pub fn parse(source: &Source, file: &Path) -> Result<Self, LocatedError> {
        let raw: RawConfig = located::parse_as(source, located::Format::Toml)?;
        let dir = file
            .parent()
            .map_or_else(|| PathBuf::from("/"), Path::to_path_buf);
        let at = |span: Range<usize>| source.locate(span.start);
        let err = |span: Range<usize>, m: String| LocatedError::at(source, span.start, m);
        let rule_list = |list: &List| -> Result<RuleList, LocatedError> {
            list.get_ref()
                .iter()
                .map(|s| match rules_named(s.get_ref()) {
                    Some(rules) => Ok(At {
                        value: rules,
                        at: at(s.span()),
                    }),
                    None => Err(err(s.span(), no_rule(s.get_ref()))),
                })
                .collect()
        };
        let glob_matcher = |glob: &Spanned<String>| -> Result<Gitignore, LocatedError> {
            let mut b = GitignoreBuilder::new(&dir);
            b.add_line(None, glob.get_ref())
                .map_err(|e| err(glob.span(), format!("not a glob: {e}")))?;
            b.build()
                .map_err(|e| err(glob.span(), format!("not a glob: {e}")))
        };
        let mut config = Config {
            path: source.path().to_path_buf(),
            dir: dir.clone(),
            exclude: Vec::new(),
            exclude_matcher: Gitignore::empty(),
            select: None,
            extend_select: Vec::new(),
            ignore: Vec::new(),
            fail_on: None,
            severity: Vec::new(),
            per_file_ignores: Vec::new(),
            package_paths: Vec::new(),
            round_trip: RoundTripAt::default(),
            xacro_args: Vec::new(),
            per_file_args: Vec::new(),
        };
        if let Some(list) = &raw.exclude {
            let mut b = GitignoreBuilder::new(&dir);
            for g in list.get_ref() {
                glob_matcher(g)?;
                let _ = b.add_line(None, g.get_ref());
                config.exclude.push(At {
                    value: g.get_ref().clone(),
                    at: at(g.span()),
                });
            }
            config.exclude_matcher = b.build().map_err(|e| err(list.span(), e.to_string()))?;
        }
        if let Some(lint) = &raw.lint {
            if let Some(list) = &lint.select {
                config.select = Some((rule_list(list)?, at(list.span())));
            }
            if let Some(list) = &lint.extend_select {
                config.extend_select = rule_list(list)?;
            }
            if let Some(list) = &lint.ignore {
                config.ignore = rule_list(list)?;
            }
            if let Some(f) = &lint.fail_on {
                let value = parse_severity(f.get_ref()).ok_or_else(|| {
                    err(
                        f.span(),
                        format!(
                            "fail-on `{}` is not a severity: error, warning or info",
                            f.get_ref()
                        ),
                    )
                })?;
                config.fail_on = Some(At {
                    value,
                    at: at(f.span()),
                });
            }
            for (rule, severity) in lint.severity.iter().flatten() {
                let r = Rule::from_code_or_name(rule.get_ref())
                    .ok_or_else(|| err(rule.span(), no_rule(rule.get_ref())))?;
                let value = parse_severity(severity.get_ref()).ok_or_else(|| {
                    err(
                        severity.span(),
                        format!(
                            "`{}` is not a severity: error, warning or info",
                            severity.get_ref()
                        ),
                    )
                })?;
                config.severity.push((
                    r,
                    At {
                        value,
                        at: at(rule.span()),
                    },
                ));
            }
            for (glob, list) in lint.per_file_ignores.iter().flatten() {
                let rules = rule_list(list)?.into_iter().flat_map(|a| a.value).collect();
                config.per_file_ignores.push(PerFile {
                    matcher: glob_matcher(glob)?,
                    glob: At {
                        value: glob.get_ref().clone(),
                        at: at(glob.span()),
                    },
                    value: rules,
                });
            }
        }
        if let Some(packages) = &raw.packages {
            for p in packages.paths.iter().flat_map(|l| l.get_ref()) {
                let path = absolute(&dir.join(p.get_ref()));
                config.package_paths.push(At {
                    value: path,
                    at: at(p.span()),
                });
            }
        }
        if let Some(rt) = &raw.round_trip {
            fn take<T: Copy>(v: &Option<Spanned<T>>, source: &Source) -> Option<At<T>> {
                v.as_ref().map(|s| At {
                    value: *s.get_ref(),
                    at: source.locate(s.span().start),
                })
            }
            let positive = |v: &Option<Spanned<f64>>, key: &str| match v {
                Some(s) if !(s.get_ref().is_finite() && *s.get_ref() > 0.0) => Err(err(
                    s.span(),
                    format!("round-trip.{key} must be a positive number"),
                )),
                _ => Ok(()),
            };
            positive(&rt.pos_tol, "pos-tol")?;
            positive(&rt.rot_tol, "rot-tol")?;
            if let Some(s) = &rt.min_success
                && !(0.0..=1.0).contains(s.get_ref())
            {
                return Err(err(
                    s.span(),
                    "round-trip.min-success must be between 0 and 1".into(),
                ));
            }
            config.round_trip = RoundTripAt {
                enabled: take(&rt.enabled, source),
                samples: take(&rt.samples, source),
                seed: take(&rt.seed, source),
                pos_tol: take(&rt.pos_tol, source),
                rot_tol: take(&rt.rot_tol, source),
                max_restarts: take(&rt.max_restarts, source),
                min_success: take(&rt.min_success, source),
            };
        }
        if let Some(x) = &raw.xacro {
            let args = |table: &RawArgs| -> Result<ArgList, LocatedError> {
                table
                    .iter()
                    .map(|(name, value)| {
                        let text = match value.get_ref() {
                            toml::Value::String(s) => s.clone(),
                            toml::Value::Integer(i) => i.to_string(),
                            toml::Value::Float(f) => f.to_string(),
                            toml::Value::Boolean(b) => b.to_string(),
                            _ => {
                                return Err(err(
                                    value.span(),
                                    format!(
                                        "xacro argument `{}` must be a string, number or boolean",
                                        name.get_ref()
                                    ),
                                ));
                            }
                        };
                        Ok(At {
                            value: (name.get_ref().clone(), text),
                            at: at(name.span()),
                        })
                    })
                    .collect()
            };
            if let Some(table) = &x.args {
                config.xacro_args = args(table)?;
            }
            for (glob, table) in x.per_file_args.iter().flatten() {
                config.per_file_args.push(PerFile {
                    matcher: glob_matcher(glob)?,
                    glob: At {
                        value: glob.get_ref().clone(),
                        at: at(glob.span()),
                    },
                    value: args(table.get_ref())?,
                });
            }
        }
        Ok(config)
    }

    /// The `exclude` glob that leaves `path` out of a folder walk, if any.
    pub fn excluded(&self, path: &Path, is_dir: bool) -> Option<&str> {
        let path = absolute(path);
        if self.exclude.is_empty() || !path.starts_with(&self.dir) || path == self.dir {
            return None;
        }
        match self
            .exclude_matcher
            .matched_path_or_any_parents(&path, is_dir)
        {
            ignore::Match::Ignore(glob) => Some(glob.original()),
            _ => None,
        }
    }
}

/// Whether `matcher` (rooted at its config's folder) takes the file `path`.
pub(super) fn matches(matcher: &Gitignore, dir: &Path, path: &Path) -> bool {
    path.starts_with(dir)
        && path != dir
        && matcher.matched_path_or_any_parents(path, false).is_ignore()
}

/// An I/O message without the path in front (the located error prints it).
fn strip_path(message: &str, path: &Path) -> String {
    let p = format!("{}: ", path.display());
    message.strip_prefix(&p).unwrap_or(message).to_string()
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// `text` as the file `/repo/urdf-tool.toml`, shown as `urdf-tool.toml`.
    pub(in crate::config) fn parse(text: &str) -> Result<Config, LocatedError> {
        let source = Source::new(Path::new("urdf-tool.toml"), text.to_string());
        Config::parse(&source, Path::new("/repo/urdf-tool.toml"))
    }

    #[test]
    fn unknown_keys_are_located_at_the_key() {
        let e = parse("[lint]\nselect = [\"U1\"]\nignroe = [\"U207\"]\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:3:1", "{e}");
        assert!(e.message.contains("unknown field `ignroe`"), "{e}");
        let e = parse("[round-trip]\nsample = 3\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:1", "{e}");
        let e = parse("[lnt]\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:1:2", "{e}");
    }

    #[test]
    fn unknown_rules_and_bad_values_are_located_at_the_value() {
        let e = parse("[lint]\nignore = [\"U207\", \"U999\"]\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:19", "{e}");
        assert!(e.message.starts_with("no rule `U999`"), "{e}");
        let e = parse("[lint.severity]\nU207 = \"fatal\"\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:8", "{e}");
        let e = parse("[lint.severity]\nnope = \"error\"\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:1", "{e}");
        let e = parse("[round-trip]\nmin-success = 2.0\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:15", "{e}");
        let e = parse("[round-trip]\nsamples = \"many\"\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:11", "{e}");
        let e = parse("[xacro.args]\nlist = [1]\n").unwrap_err();
        assert_eq!(e.place(), "urdf-tool.toml:2:8", "{e}");
    }
}
