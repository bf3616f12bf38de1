//! `report`: the ISO 9283 style acceptance PDF of a robot, and every number
//! in it as JSON.
//!
//! One call runs validate (findings and the FK/IK round trip), the Monte
//! Carlo workspace, the ISO test cube and its poses, reads a plan's summary
//! and trajectory and pose measurements when given, judges the criteria
//! against the template's thresholds and lays out the PDF.
//!
//! Split by concern: [`model`] holds the numbers (the `--json` file),
//! [`template`] the template, `criteria` the summary's verdicts, [`iso`]
//! the cube and P1..P5, [`measure`] AP and RP, `motion` the plan's numbers
//! as the report judges them (TCP path, region, lin deviation), `figures`
//! the plotters SVG figures, `surface` the points an obstacle's outline is
//! drawn from, `pdf` the layout primitives and deterministic
//! serialisation, `sections` what goes on each page (one file per
//! section). Command-line parsing is in `cli/report.rs`.

mod criteria;
mod figures;
pub mod iso;
pub mod measure;
pub mod model;
mod motion;
mod pdf;
mod sections;
mod surface;
pub mod template;

use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

pub use figures::FigureError;
pub use model::{HashedFile, Report, Status};
pub use pdf::PdfError;
pub use template::Template;

use model::{
    Audit, Finding, Measured, Reproducibility, RoundTrip, SingularRegion, StepTimes,
    TestConditions, TitleBlock, WorkspaceNumbers,
};

use crate::diagnostic::Severity;
use crate::kinematics::Chain;
use crate::lint::round_trip::RoundTripOptions;
use crate::model::Model;
use crate::plan::{Summary, Trajectory};
use crate::robot_file::{OpenOptions, RobotFile};
use crate::validate::{FileReport, ValidateOptions};
use crate::workspace::{self, Workspace};

/// Round-trip samples of the model audit.
pub const ROUND_TRIP_SAMPLES: usize = 100;

/// Why a report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error(transparent)]
    /// The workspace could not be computed.
    Workspace(#[from] workspace::WorkspaceError),
    #[error(transparent)]
    /// A figure could not be drawn.
    Figure(#[from] figures::FigureError),
    #[error(transparent)]
    /// The PDF could not be written.
    Pdf(#[from] pdf::PdfError),
    #[error("{0}")]
    /// An input (template, plan, measurements) does not fit the robot.
    Input(String),
}

/// A plan's outputs, read from `--plan-json` and `--trajectory`.
#[derive(Debug, Clone, Default)]
pub struct PlanInput {
    /// The plan summary and the name of its file; None without `--plan-json`.
    pub summary: Option<(String, Summary)>,
    /// The trajectory and the name of its file; None without `--trajectory`.
    pub trajectory: Option<(String, Trajectory)>,
}

/// Everything a report is made from.
pub struct Inputs<'a> {
    /// The robot file as given (a URDF or a xacro file).
    pub urdf: &'a Path,
    /// That file read: its text, or for a xacro input its expansion and
    /// the files the expansion read.
    pub robot_file: &'a RobotFile,
    /// The robot.
    pub model: &'a Model,
    /// The base->tip chain (the template's TCP is appended to it here).
    pub chain: &'a Chain,
    /// How the robot file was opened (packages, xacro arguments).
    pub open: OpenOptions,
    /// Largest file read, bytes.
    pub max_file_size: u64,
    /// The report template.
    pub template: Template,
    /// How the workspace is sampled.
    pub workspace: workspace::Options,
    /// A plan's outputs, when given.
    pub plan: PlanInput,
    /// The scene of an in-process plan (its obstacles are drawn, its cell
    /// is a work region).
    pub scene: Option<&'a crate::collision::scene::Scene>,
    /// Measurement file name and its measurements.
    pub measurements: Option<(String, Vec<measure::Measurement>, measure::Provenance)>,
    /// Input files besides the URDF and its meshes (template, plan, ...).
    pub files: Vec<HashedFile>,
    /// The command line as given (for the reproducibility block).
    pub command_line: Vec<String>,
    /// The directory the command was run in (its relative paths start
    /// there).
    pub working_directory: String,
    /// SOURCE_DATE_EPOCH, s since 1970 UTC; None when unset.
    pub source_date_epoch: Option<i64>,
}

/// A finished report.
pub struct Rendered {
    /// The report's numbers (the `--json` file).
    pub report: Report,
    /// The PDF bytes.
    pub pdf: Vec<u8>,
    /// Pages of the PDF.
    pub pages: usize,
}

/// `YYYY-MM-DD` (UTC) of a Unix time.
pub fn civil_date(epoch_s: i64) -> String {
    // Howard Hinnant's days-to-civil algorithm.
    let z = epoch_s.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// The Unix time of 00:00 UTC on `date`, a `YYYY-MM-DD` date of the
/// Gregorian calendar; None for any other text.
pub fn epoch_of_date(date: &str) -> Option<i64> {
    let b = date.as_bytes();
    let digits = |r: std::ops::Range<usize>| -> Option<i64> {
        let part = date.get(r)?;
        if part.bytes().all(|c| c.is_ascii_digit()) {
            part.parse().ok()
        } else {
            None
        }
    };
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' {
        return None;
    }
    let (y, m, d) = (digits(0..4)?, digits(5..7)?, digits(8..10)?);
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let days_in_month = match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return None,
    };
    if !(1..=days_in_month).contains(&d) {
        return None;
    }
    // Howard Hinnant's days-from-civil algorithm.
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    Some((era * 146_097 + doe - 719_468) * 86_400)
}

fn audit(file: &FileReport, rt_options: &RoundTripOptions) -> Audit {
    let mut findings: Vec<(Severity, usize, Finding)> = file
        .diagnostics
        .iter()
        .map(|d| {
            let location = file.source.as_ref().map_or_else(
                || file.path.display().to_string(),
                |s| s.locate(d.span.start),
            );
            (
                d.severity,
                d.span.start,
                Finding {
                    severity: d.severity.as_str().to_string(),
                    code: d.rule.code().to_string(),
                    rule: d.rule.name().to_string(),
                    location,
                    message: d.message.clone(),
                },
            )
        })
        .collect();
    findings.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    let (errors, warnings, infos) = crate::lint::count(&file.diagnostics);
    Audit {
        errors,
        warnings,
        infos,
        findings: findings.into_iter().map(|f| f.2).collect(),
        round_trip: file.round_trips.first().map(|r| RoundTrip {
            base: r.base.clone(),
            tip: r.tip.clone(),
            samples: r.samples,
            passed: r.passed,
            seed: r.seed,
            max_restarts: rt_options.max_restarts,
            position_tolerance_m: rt_options.position_tolerance,
            rotation_tolerance_rad: rt_options.rotation_tolerance,
            max_position_error_m: r.max_position_error_m,
            median_position_error_m: r.median_position_error_m,
            max_rotation_error_rad: r.max_rotation_error_rad,
            median_rotation_error_rad: r.median_rotation_error_rad,
        }),
    }
}

fn workspace_numbers(ws: &Workspace) -> WorkspaceNumbers {
    let v3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
    let s = &ws.dexterity.singular_positions;
    let singular_region = (!s.is_empty()).then(|| {
        let mut lo = s[0];
        let mut hi = s[0];
        for p in s {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let centroid = s.iter().sum::<Vector3<f64>>() / s.len() as f64;
        let mut radii: Vec<f64> = s.iter().map(|p| p.xy().norm()).collect();
        radii.sort_by(f64::total_cmp);
        SingularRegion {
            count: s.len(),
            centroid_m: v3(&centroid),
            bbox_min_m: v3(&lo),
            bbox_max_m: v3(&hi),
            median_radius_m: radii[radii.len() / 2],
        }
    });
    let [xy, xz, yz] = &ws.voxels.projections;
    WorkspaceNumbers {
        samples: ws.samples,
        seed: ws.seed,
        voxel_edge_m: ws.voxels.edge_m,
        hull_dimension: ws.hull.dimension,
        hull_volume_m3: ws.hull.volume_m3,
        hull_area_m2: ws.hull.area_m2,
        hull_vertices: ws.hull.vertices.len(),
        occupied_voxels: ws.voxels.occupied,
        occupied_volume_m3: ws.voxels.occupied_volume_m3,
        projected_area_xy_m2: xy.area_m2(),
        projected_area_xz_m2: xz.area_m2(),
        projected_area_yz_m2: yz.area_m2(),
        bbox_min_m: v3(&ws.reach.bbox_min_m),
        bbox_max_m: v3(&ws.reach.bbox_max_m),
        max_reach_m: ws.reach.max_from_base_m,
        min_reach_m: ws.reach.min_from_base_m,
        max_reach_from_first_axis_m: ws.reach.max_from_first_axis_m,
        min_reach_from_first_axis_m: ws.reach.min_from_first_axis_m,
        dexterity_samples: ws.dexterity.samples,
        manipulability: ws.dexterity.manipulability,
        inverse_condition: ws.dexterity.inverse_condition,
        singular_threshold: ws.dexterity.singular_threshold,
        singular_fraction: ws.dexterity.singular_fraction,
        singular_region,
        convergence: ws.convergence.clone(),
    }
}

/// The cube's options from the template: placement, test load, mounting
/// plane and the reference configuration in chain order.
fn cube_options(
    model: &Model,
    chain: &Chain,
    template: &Template,
) -> Result<iso::CubeOptions, ReportError> {
    let c = &template.cube;
    let names = chain.coordinate_names(model);
    if let Some(unknown) = c.reference_q.keys().find(|k| !names.contains(&k.as_str())) {
        return Err(ReportError::Input(format!(
            "template: cube.reference_q names '{unknown}', not a joint of the chain (its joints: {})",
            names.join(", ")
        )));
    }
    let mut reference_q = chain.midpoint();
    for (k, name) in names.iter().enumerate() {
        if let Some(v) = c.reference_q.get(*name) {
            reference_q[k] = *v;
        }
    }
    Ok(iso::CubeOptions {
        orientation_rpy_rad: c.orientation_rpy_rad,
        lattice_cells: c.lattice_cells,
        payload: template.test_load(),
        given: c.centre_m.zip(c.edge_m),
        search_box: c.search_min_m.zip(c.search_max_m),
        mounting: template.mounting.clone(),
        reference_q,
        reference_source: if c.reference_q.is_empty() {
            "the middle of each joint's range".into()
        } else {
            "the template's cube.reference_q, mid-range for the joints it leaves out".into()
        },
    })
}

/// The robot's text first (for a xacro input: its expansion, the text the
/// model was built from), then for a xacro input every xacro and YAML file
/// the expansion read, the top file first: an include changed on disk
/// changes the block even where the expansion comes out the same.
fn robot_files(path: &str, robot_file: &RobotFile) -> Vec<HashedFile> {
    let text = robot_file.doc.source.text().as_bytes();
    let Some(expansion) = &robot_file.xacro else {
        return vec![HashedFile {
            role: "urdf".into(),
            path: path.to_string(),
            sha256: crate::located::sha256_hex(text),
        }];
    };
    let mut files = vec![HashedFile {
        role: "urdf".into(),
        path: format!("{path} (expanded)"),
        sha256: crate::located::sha256_hex(text),
    }];
    files.extend(expansion.files.iter().enumerate().map(|(k, f)| {
        let p = f.source.path();
        let yaml = p
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"));
        HashedFile {
            role: match (k, yaml) {
                (0, _) => "xacro",
                (_, true) => "xacro yaml",
                (_, false) => "xacro include",
            }
            .into(),
            path: crate::source::display_path(p),
            sha256: crate::located::sha256_hex(f.source.text().as_bytes()),
        }
    }));
    files
}

fn mesh_files(model: &Model) -> Vec<HashedFile> {
    let mut paths: Vec<PathBuf> = crate::lint::mesh_paths(model, false);
    paths.sort();
    paths.dedup();
    paths
        .into_iter()
        .map(|p| HashedFile {
            role: "mesh".into(),
            path: p.display().to_string(),
            sha256: std::fs::read(&p).map_or_else(
                |_| "unreadable".to_string(),
                |b| crate::located::sha256_hex(&b),
            ),
        })
        .collect()
}

/// Random configurations of the disabled-pair matrix the cube's poses are
/// checked with (seed 0: the cube does not depend on `--seed`).
const CUBE_ACM_SAMPLES: usize = 2000;

/// What the cube's poses are checked against for collision: the scene's
/// obstacles and the robot's own links, less the pairs MoveIt's setup
/// assistant disables (adjacent, always or never in contact). None without
/// collision geometry.
fn cube_collision(
    model: &Model,
    scene: Option<&crate::collision::scene::Scene>,
) -> Option<crate::collision::CollisionModel> {
    use crate::collision::{CollisionModel, CollisionOptions, acm};
    let mut cm = CollisionModel::new(model, scene, &CollisionOptions::default()).ok()?;
    let matrix = acm::compute(model, &cm, CUBE_ACM_SAMPLES, 0);
    cm.disable(&matrix.link_pairs(model));
    Some(cm)
}

/// Builds the report and its PDF.
pub fn run(inputs: Inputs<'_>) -> Result<Rendered, ReportError> {
    let mut times = StepTimes::default();
    let (model, chain, template) = (inputs.model, inputs.chain, &inputs.template);

    let started = Instant::now();
    let rt_options = RoundTripOptions {
        samples: ROUND_TRIP_SAMPLES,
        seed: inputs.workspace.seed,
        ..RoundTripOptions::default()
    };
    let validate_options = ValidateOptions {
        open: inputs.open.clone(),
        max_file_size: inputs.max_file_size,
        round_trip: (chain.dof() > 0).then(|| rt_options.clone()),
        // The round trip is judged by its own criterion, not as an audit error.
        min_success: 0.0,
        base: Some(model.links[chain.base_link].name.clone()),
        tip: Some(model.links[chain.tip_link].name.clone()),
        ..ValidateOptions::default()
    };
    let file = crate::validate::validate_file(inputs.urdf, &validate_options);
    if let Some(e) = &file.error {
        return Err(ReportError::Input(e.clone()));
    }
    let audit = audit(&file, &rt_options);
    times.validate_ms = ms(started);

    // Every pose, figure and AP/RP is of the TCP.
    let tool = chain.with_tool(&template.tool.tip_from_tcp());
    let started = Instant::now();
    let ws = workspace::analyse(&tool, &inputs.workspace, &mut workspace::Silent)?;
    times.workspace_ms = ms(started);

    let started = Instant::now();
    let collision = cube_collision(model, inputs.scene);
    let cube = iso::cube(
        model,
        &tool,
        &cube_options(model, chain, template)?,
        collision.as_ref(),
    );
    times.iso_cube_ms = ms(started);

    let measured = match &inputs.measurements {
        Some((source, ms, provenance)) => {
            if cube.poses.is_empty() {
                return Err(ReportError::Input(format!(
                    "{source}: measurements given, but no ISO cube was found at the tool orientation, so there are no commanded poses to compare with"
                )));
            }
            let [r, p, y] = cube.orientation_rpy_rad;
            let rotation =
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_euler_angles(r, p, y));
            let sequence = measure::sequence(ms);
            Some(Measured {
                source: source.clone(),
                poses: measure::accuracy(ms, &cube.poses, &rotation),
                fewest_cycles: sequence.fewest_cycles,
                missing_poses: sequence
                    .missing
                    .iter()
                    .map(|k| format!("P{}", k + 1))
                    .collect(),
                cycles_out_of_sequence: sequence.out_of_sequence,
                cycles_total: sequence.cycles,
                provenance: provenance.lines.clone(),
                synthetic: provenance.synthetic,
            })
        }
        None => None,
    };
    let trajectory = motion::trajectory_numbers(&motion::MotionInputs {
        model,
        chain,
        tool: &tool,
        template,
        scene: inputs.scene,
        plan: &inputs.plan,
    });
    let criteria = criteria::criteria(&criteria::Context {
        template,
        audit: &audit,
        cube: Some(&cube),
        trajectory: trajectory.as_ref(),
        measured: measured.as_ref(),
    });
    let overall = criteria::overall(&criteria);
    let c = &template.conditions;
    let conditions = TestConditions {
        speed_percent: c.speed_percent,
        load_percent: c.load_percent,
        rated_payload_kg: template.robot.rated_payload_kg,
        tool_mass_kg: template.tool.mass_kg,
        test_load_kg: template.test_load().map_or(0.0, |l| l.0),
        test_load_com_m: template.test_load().map_or([0.0; 3], |l| l.1),
        ambient_temperature_c: c.ambient_temperature_c,
        warm_up: c.warm_up.clone(),
        sequence: measure::ISO_SEQUENCE
            .iter()
            .map(|k| format!("P{}", k + 1))
            .collect(),
        cycles: measure::ISO_CYCLES,
        measured_cycles: measured.as_ref().map(|m| m.fewest_cycles),
    };
    let o = &template.organisation;
    let urdf = inputs.urdf.display().to_string();
    let mut files = robot_files(&urdf, inputs.robot_file);
    let urdf_sha256 = files[0].sha256.clone();
    let xacro_sources = files.len() - 1;
    files.extend(mesh_files(model));
    files.extend(inputs.files.iter().cloned());
    // Template::parse checked that a template date is a date.
    let date_epoch_s = match epoch_of_date(&template.date) {
        Some(t) => Some(t),
        None => inputs.source_date_epoch,
    };
    let mut report = Report {
        tool: format!("{} {}", env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION")),
        overall,
        title: TitleBlock {
            title: template.title.clone(),
            robot: model.name.clone(),
            urdf,
            urdf_sha256,
            xacro_sources,
            customer: o.customer.clone(),
            project: o.project.clone(),
            author: o.author.clone(),
            organisation: o.organisation.clone(),
            date: date_epoch_s.map(civil_date),
            date_epoch_s,
            base_link: model.links[chain.base_link].name.clone(),
            tip_link: model.links[chain.tip_link].name.clone(),
            joints: chain
                .coordinate_names(model)
                .iter()
                .map(|s| s.to_string())
                .collect(),
            prismatic: chain
                .coordinate_joints
                .iter()
                .map(|&j| !model.joints[j].joint_type.is_angular())
                .collect(),
        },
        summary: criteria,
        audit,
        workspace: workspace_numbers(&ws),
        iso_cube: Some(cube),
        trajectory,
        measured,
        conditions,
        reproducibility: Reproducibility {
            tool_version: env!("CARGO_PKG_VERSION").into(),
            git_commit: env!("URDF_TOOL_GIT_COMMIT").into(),
            platform: format!("{}-{}", std::env::consts::ARCH, std::env::consts::OS),
            command_line: inputs.command_line.clone(),
            working_directory: inputs.working_directory.clone(),
            files,
            workspace_seed: inputs.workspace.seed,
            workspace_samples: inputs.workspace.samples,
            round_trip_seed: rt_options.seed,
            round_trip_samples: rt_options.samples,
            cube_lattice_cells: template.cube.lattice_cells,
            ik_max_restarts: iso::IK_MAX_RESTARTS,
            source_date_epoch: inputs.source_date_epoch,
        },
        template: template.clone(),
        step_times_ms: times,
    };
    let started = Instant::now();
    let (pdf, pages) = sections::render(&sections::Scene {
        report: &report,
        ws: &ws,
        model,
        chain,
        tool: &tool,
        plan: &inputs.plan,
        scene: inputs.scene,
    })?;
    report.step_times_ms.render_ms = ms(started);
    Ok(Rendered { report, pdf, pages })
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates() {
        assert_eq!(civil_date(0), "1970-01-01");
        assert_eq!(civil_date(951_782_400), "2000-02-29");
        assert_eq!(civil_date(1_798_675_200), "2026-12-31");
    }

    #[test]
    fn dates_read_back_as_the_unix_times_they_print() {
        for t in [0, 951_782_400, 1_798_675_200, -86_400] {
            assert_eq!(epoch_of_date(&civil_date(t)), Some(t));
        }
        for bad in [
            "2026-02-29",
            "2026-13-01",
            "2026-1-01",
            "31.12.2026",
            "",
            "2026-12-3x",
        ] {
            assert_eq!(epoch_of_date(bad), None, "{bad}");
        }
        assert_eq!(epoch_of_date("2024-02-29"), Some(1_709_164_800));
    }
}
