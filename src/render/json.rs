//! `--format json`: the stable machine-readable schema (docs/validate.md).

use serde::Serialize;

use crate::lint::count;
use crate::lint::round_trip::RoundTripReport;
use crate::render::{display_path, placed, span_positions};
use crate::validate::FileReport;

#[derive(Serialize)]
struct JsonDiagnostic<'a> {
    code: &'a str,
    rule: &'a str,
    severity: &'a str,
    message: &'a str,
    line: usize,
    column: usize,
    end_line: usize,
    end_column: usize,
    help: Option<&'a str>,
    fixable: bool,
    /// Set when the finding is in another file than `path` (a .xacro
    /// source of a xacro input).
    #[serde(skip_serializing_if = "Option::is_none")]
    file: Option<String>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    notes: Vec<crate::diagnostic::Note>,
}

/// Every path of the JSON in one form: relative to the working folder
/// where it lies under it (a package found by absolute path, a file given
/// absolute), else absolute, so `path`, `file` and the notes' paths never
/// mix the two for files in the same checkout.
struct Paths {
    cwd: Option<std::path::PathBuf>,
}

impl Paths {
    fn new() -> Self {
        Self {
            cwd: std::env::current_dir().ok(),
        }
    }

    fn shown(&self, path: &str) -> String {
        let p = std::path::Path::new(path);
        match (&self.cwd, p.is_absolute()) {
            (Some(cwd), true) => p
                .strip_prefix(cwd)
                .map_or_else(|_| path.to_string(), display_path),
            _ => path.to_string(),
        }
    }
}

#[derive(Serialize)]
struct JsonRoundTrip<'a> {
    base: &'a str,
    tip: &'a str,
    samples: usize,
    passed: usize,
    max_position_error_m: f64,
    median_position_error_m: f64,
    max_rotation_error_rad: f64,
    median_rotation_error_rad: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    median_ik_time_us: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_ik_time_us: Option<f64>,
    joints: &'a [String],
    worst_q: &'a [f64],
    retried: usize,
    search_failures: usize,
    model_failures: usize,
    seed: u64,
}

impl<'a> JsonRoundTrip<'a> {
    /// `timings`: with the measured IK times, which differ run to run.
    fn new(r: &'a RoundTripReport, timings: bool) -> Self {
        Self {
            base: &r.base,
            tip: &r.tip,
            samples: r.samples,
            passed: r.passed,
            max_position_error_m: r.max_position_error_m,
            median_position_error_m: r.median_position_error_m,
            max_rotation_error_rad: r.max_rotation_error_rad,
            median_rotation_error_rad: r.median_rotation_error_rad,
            median_ik_time_us: timings.then_some(r.median_ik_time_us),
            max_ik_time_us: timings.then_some(r.max_ik_time_us),
            joints: &r.joints,
            worst_q: &r.worst_q,
            retried: r.retried,
            search_failures: r.search_failures,
            model_failures: r.model_failures,
            seed: r.seed,
        }
    }
}

#[derive(Serialize)]
struct JsonFile<'a> {
    path: String,
    robot: Option<&'a str>,
    error: Option<&'a str>,
    diagnostics: Vec<JsonDiagnostic<'a>>,
    round_trip: Option<JsonRoundTrip<'a>>,
    round_trips: Vec<JsonRoundTrip<'a>>,
}

/// A file that is not a robot (a xacro library of macros or properties).
#[derive(Serialize)]
struct JsonLibrary<'a> {
    path: String,
    why: &'a str,
}

#[derive(Serialize)]
struct Summary {
    files: usize,
    libraries: usize,
    errors: usize,
    warnings: usize,
    infos: usize,
}

#[derive(Serialize)]
struct Output<'a> {
    files: Vec<JsonFile<'a>>,
    libraries: Vec<JsonLibrary<'a>>,
    summary: Summary,
}

/// The reports as one JSON document (files with their findings, the files
/// that are no robot, and a summary of counts); `fixable` says whether a
/// rule offers a fix; `timings` adds the measured IK times.
pub fn render(
    reports: &[FileReport],
    fixable: &dyn Fn(crate::diagnostic::Rule) -> bool,
    timings: bool,
) -> String {
    let paths = Paths::new();
    let libraries: Vec<JsonLibrary<'_>> = reports
        .iter()
        .filter_map(|r| {
            Some(JsonLibrary {
                path: paths.shown(&display_path(&r.path)),
                why: r.library.as_deref()?,
            })
        })
        .collect();
    let mut summary = Summary {
        files: reports.len() - libraries.len(),
        libraries: libraries.len(),
        errors: 0,
        warnings: 0,
        infos: 0,
    };
    let files = reports
        .iter()
        .filter(|r| r.library.is_none())
        .map(|r| {
            let (e, w, i) = count(&r.diagnostics);
            summary.errors += e + usize::from(r.error.is_some());
            summary.warnings += w;
            summary.infos += i;
            let diagnostics = placed(r)
                .map(|(source, d)| {
                    let (start, end) = span_positions(d, source);
                    JsonDiagnostic {
                        code: d.rule.code(),
                        rule: d.rule.name(),
                        severity: d.severity.as_str(),
                        message: &d.message,
                        line: start.line,
                        column: start.column,
                        end_line: end.line,
                        end_column: end.column,
                        help: d.help.as_deref(),
                        fixable: fixable(d.rule),
                        file: d
                            .file
                            .as_ref()
                            .map(|f| paths.shown(&display_path(f.path()))),
                        notes: d
                            .notes
                            .iter()
                            .map(|n| {
                                let mut n = n.clone();
                                if let Some(at) = &mut n.at {
                                    at.path = paths.shown(&at.path);
                                }
                                n
                            })
                            .collect(),
                    }
                })
                .collect();
            JsonFile {
                path: paths.shown(&display_path(&r.path)),
                robot: r.robot.as_deref(),
                error: r.error.as_deref(),
                diagnostics,
                round_trip: r
                    .round_trips
                    .first()
                    .map(|t| JsonRoundTrip::new(t, timings)),
                round_trips: r
                    .round_trips
                    .iter()
                    .map(|t| JsonRoundTrip::new(t, timings))
                    .collect(),
            }
        })
        .collect();
    let out = Output {
        files,
        libraries,
        summary,
    };
    serde_json::to_string_pretty(&out).unwrap_or_default()
}
