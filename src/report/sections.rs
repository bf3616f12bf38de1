//! What goes on each page: the title block, summary and approval block,
//! the test setup, the model audit, the workspace, the ISO cube, the
//! trajectory, measured performance and the reproducibility block, in that
//! order. Lengths that accuracy is judged by (ISO poses, AP, RP) are in mm
//! with three decimals (1 µm) everywhere; workspace extents in m.

use nalgebra::Vector3;

use super::figures::{self, Boundary, CellView, Outline, ProjectionOverlay, Quantity};
use super::model::{Criterion, Report, Status};
use super::motion;
use super::pdf::{
    self, Align, BLACK, Cell, Face, GREY, LEFT, PdfError, WIDTH, Writer, col, coloured,
};
use super::{PlanInput, ReportError};
use crate::collision::Primitive;
use crate::collision::scene::Scene as Obstacles;
use crate::kinematics::Chain;
use crate::model::{Model, Transform};
use crate::units::fixed;
use crate::workspace::{Point, Workspace};

/// Everything the pages are drawn from.
pub(super) struct Scene<'a> {
    pub report: &'a Report,
    pub ws: &'a Workspace,
    pub model: &'a Model,
    pub chain: &'a Chain,
    /// The chain ending at the TCP.
    pub tool: &'a Chain,
    pub plan: &'a PlanInput,
    pub scene: Option<&'a Obstacles>,
}

fn status_colour(s: Status) -> pdf::Rgb8 {
    match s {
        Status::NotRun => GREY,
        Status::Pass => pdf::PASS,
        Status::Warn => pdf::WARN,
        Status::Incomplete => pdf::INCOMPLETE,
        Status::Fail => pdf::FAIL,
    }
}

fn status_cell(s: Status) -> Cell {
    coloured(s.label(), status_colour(s))
}

fn xyz(v: &[f64; 3], decimals: usize) -> String {
    format!(
        "{}, {}, {}",
        fixed(v[0], decimals),
        fixed(v[1], decimals),
        fixed(v[2], decimals)
    )
}

/// A length in m as mm with three decimals (1 µm).
fn mm(v: f64) -> String {
    fixed(1e3 * v, 3)
}

fn xyz_mm(v: &[f64; 3]) -> String {
    format!("{}, {}, {}", mm(v[0]), mm(v[1]), mm(v[2]))
}

/// A value's decimals by its unit: mm and mrad to 1 µm and 1 µrad, m to
/// 0.1 mm, counts whole, ratios to four decimals.
fn decimals(unit: &str) -> usize {
    match unit {
        "count" => 0,
        "mm" | "mrad" => 3,
        _ => 4,
    }
}

/// A threshold as the template wrote it: exact to 1e-6, no trailing
/// zeros ("0.99", "1", not a rounded "1.000" for 0.9995).
fn threshold_text(v: f64) -> String {
    let s = fixed(v, 6);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn value_text(c: &Criterion) -> String {
    c.value
        .map_or("n/a".into(), |v| fixed(v, decimals(&c.unit)))
}

fn or_unrecorded(s: &str) -> String {
    if s.is_empty() {
        "not recorded".into()
    } else {
        s.to_string()
    }
}

fn dash(s: &str) -> String {
    if s.is_empty() {
        "-".to_string()
    } else {
        s.to_string()
    }
}

fn rgb(c: plotters::style::RGBColor) -> pdf::Rgb8 {
    (c.0, c.1, c.2)
}

/// The TCP in words.
fn tcp_text(r: &Report) -> String {
    let t = &r.template.tool;
    let name = if t.name.is_empty() {
        String::new()
    } else {
        format!("{}: ", t.name)
    };
    if t.has_offset() {
        format!(
            "{name}TCP at {} mm, rpy {} rad in the {} frame",
            xyz_mm(&t.tcp_xyz_m),
            xyz(&t.tcp_rpy_rad, 4),
            r.title.tip_link
        )
    } else {
        format!("{name}the {} frame (no TCP offset given)", r.title.tip_link)
    }
}

fn title_and_summary(w: &mut Writer, r: &Report) {
    let t = &r.title;
    let tm = &r.template;
    w.new_page();
    w.y += 6.0;
    let y = w.y;
    w.text_at(LEFT, y, Face::Bold, 20.0, BLACK, &t.title);
    w.y += 18.0;
    let y = w.y;
    w.text_at(
        LEFT,
        y,
        Face::Regular,
        10.5,
        GREY,
        "ISO 9283 style acceptance report of a robot and its description (URDF)",
    );
    w.y += 20.0;
    let d = &tm.document;
    let robot = &tm.robot;
    let make = [robot.manufacturer.as_str(), robot.model.as_str()]
        .iter()
        .filter(|s| !s.is_empty())
        .copied()
        .collect::<Vec<_>>()
        .join(" ");
    let controller = [robot.controller.as_str(), robot.controller_version.as_str()]
        .iter()
        .filter(|s| !s.is_empty())
        .copied()
        .collect::<Vec<_>>()
        .join(", version ");
    let date = t
        .date
        .clone()
        .unwrap_or_else(|| "undated (SOURCE_DATE_EPOCH unset, no template date)".into());
    w.pairs(
        &[
            (
                "Document".into(),
                format!(
                    "{}, revision {}, {date}",
                    if d.id.is_empty() { "no id" } else { &d.id },
                    if d.revision.is_empty() {
                        "-"
                    } else {
                        &d.revision
                    }
                ),
            ),
            (
                "Robot".into(),
                format!(
                    "{}{}; controller {}",
                    if make.is_empty() { "-" } else { &make },
                    if robot.serial_number.is_empty() {
                        ", serial number not recorded".to_string()
                    } else {
                        format!(", serial number {}", robot.serial_number)
                    },
                    or_unrecorded(&controller)
                ),
            ),
            (
                "URDF".into(),
                if t.xacro_sources == 0 {
                    format!(
                        "{} (robot '{}'), SHA-256 {}",
                        t.urdf, t.robot, t.urdf_sha256
                    )
                } else {
                    format!(
                        "{} (robot '{}'), expanded from xacro: SHA-256 of the expansion {}; {} under Reproducibility",
                        t.urdf,
                        t.robot,
                        t.urdf_sha256,
                        match t.xacro_sources {
                            1 => "its one source file is hashed".to_string(),
                            n => format!("its {n} source files are hashed"),
                        }
                    )
                },
            ),
            (
                "Chain".into(),
                format!(
                    "{} -> {}, {} coordinates: {}",
                    t.base_link,
                    t.tip_link,
                    t.joints.len(),
                    t.joints.join(", ")
                ),
            ),
            ("Tool".into(), tcp_text(r)),
            (
                "Customer".into(),
                format!(
                    "{}, project {}; by {}, {}",
                    dash(&t.customer),
                    dash(&t.project),
                    dash(&t.author),
                    dash(&t.organisation)
                ),
            ),
        ],
        80.0,
    );
    w.heading("Summary", false);
    let y = w.y;
    w.text_at(LEFT, y, Face::Bold, 12.0, BLACK, "Overall:");
    let colour = status_colour(r.overall);
    w.text_at(LEFT + 55.0, y, Face::Bold, 12.0, colour, r.overall.label());
    w.y += 16.0;
    let required: Vec<&Criterion> = r.summary.iter().filter(|c| c.required).collect();
    let count = |s: Status| required.iter().filter(|c| c.status == s).count();
    w.paragraph(
        Face::Regular,
        9.0,
        BLACK,
        &format!(
            "The acceptance covers {} of {} criteria: {} passed, {} warned, {} failed, {} not run.",
            required.len(),
            r.summary.len(),
            count(Status::Pass),
            count(Status::Warn),
            count(Status::Fail),
            count(Status::NotRun)
        ),
    );
    w.y += 4.0;
    let columns = [
        col("Criterion", 92.0, Align::Left),
        col("Covered", 44.0, Align::Left),
        col("Value", 44.0, Align::Right),
        col("Unit", 54.0, Align::Left),
        col("Pass", 42.0, Align::Right),
        col("Warn", 42.0, Align::Right),
        col("Status", 50.0, Align::Left),
        col("Note", WIDTH - 368.0, Align::Left),
    ];
    let rows: Vec<Vec<Cell>> = r
        .summary
        .iter()
        .map(|c| {
            let bound = |v: f64| {
                let s = threshold_text(v);
                match c.direction {
                    super::Direction::LowerIsBetter => format!("≤ {s}"),
                    super::Direction::HigherIsBetter => format!("≥ {s}"),
                }
            };
            vec![
                c.name.as_str().into(),
                if c.required { "yes" } else { "info" }.into(),
                value_text(c).into(),
                c.unit.as_str().into(),
                bound(c.pass).into(),
                bound(c.warn).into(),
                status_cell(c.status),
                c.note.as_str().into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 7.5);
    w.paragraph(
        Face::Regular,
        7.5,
        GREY,
        "Overall: FAIL if a covered criterion failed, else INCOMPLETE if one did not run, else \
         WARN if one warned, else PASS. \"info\": not covered by this acceptance (template \
         acceptance.criteria). Clauses: ISO 9283:1998. docs/report.md defines every criterion.",
    );
    approval(w, r);
}

/// Names, dates and signature lines of whoever prepared, checked and
/// approved the document.
fn approval(w: &mut Writer, r: &Report) {
    let a = &r.template.approval;
    w.room(30.0 + 3.0 * 30.0);
    w.subheading("Approval");
    let x = [LEFT, LEFT + 95.0, LEFT + 270.0, LEFT + 360.0];
    let y = w.y;
    for (k, title) in ["", "Name", "Date", "Signature"].iter().enumerate() {
        w.text_at(x[k], y, Face::Bold, 8.5, GREY, title);
    }
    w.y += 8.0;
    for (role, name) in [
        ("Prepared by", &a.prepared_by),
        ("Checked by", &a.checked_by),
        ("Approved by", &a.approved_by),
    ] {
        w.y += 20.0;
        let y = w.y;
        w.text_at(x[0], y, Face::Bold, 9.5, BLACK, role);
        w.text_at(x[1], y, Face::Regular, 9.5, BLACK, name);
        w.hline(x[1], x[2] - 12.0, y + 3.0, GREY);
        w.hline(x[2], x[3] - 12.0, y + 3.0, GREY);
        w.hline(x[3], pdf::RIGHT, y + 3.0, GREY);
    }
    w.y += 14.0;
}

/// The robot, tool, mounting, test conditions and the instrument.
fn setup(w: &mut Writer, r: &Report, scene: Option<&Obstacles>) {
    let tm = &r.template;
    let c = &r.conditions;
    w.heading("Test setup and conditions", true);
    let region = match (&tm.region, scene.and_then(|s| s.cell)) {
        (Some(g), _) => format!(
            "the template's box x {}..{}, y {}..{}, z {}..{} m (base frame)",
            g.min_m[0], g.max_m[0], g.min_m[1], g.max_m[1], g.min_m[2], g.max_m[2]
        ),
        (None, Some(cell)) => format!(
            "the scene's cell {} .. {} m (root frame)",
            xyz(&[cell.min.x, cell.min.y, cell.min.z], 3),
            xyz(&[cell.max.x, cell.max.y, cell.max.z], 3)
        ),
        (None, None) => "none given: constraint satisfaction is not judged".into(),
    };
    let load = if c.rated_payload_kg > 0.0 {
        format!(
            "{} kg = {} % of the rated payload of {} kg, centre of mass at {} mm in the {} frame",
            fixed(c.test_load_kg, 3),
            fixed(c.load_percent, 1),
            fixed(c.rated_payload_kg, 3),
            xyz_mm(&tm.cube.payload_com_m),
            r.title.tip_link
        )
    } else {
        format!(
            "no rated payload given (cube.payload_kg = 0): tested unloaded ({} % of nothing)",
            fixed(c.load_percent, 1)
        )
    };
    let speed = match &r.trajectory {
        Some(_) => format!(
            "{} % of the rated speed (recorded; the plan's own scale is in its waypoint file)",
            fixed(c.speed_percent, 1)
        ),
        None => format!("{} % of the rated speed", fixed(c.speed_percent, 1)),
    };
    let m = &tm.mounting;
    w.pairs(
        &[
            ("Tool".into(), tcp_text(r)),
            (
                "Mounting plane".into(),
                format!(
                    "through {} m with normal {} (base frame); the robot works on the normal's side",
                    xyz(&m.point_m, 3),
                    xyz(&m.normal, 3)
                ),
            ),
            ("Work region".into(), region),
            ("Test load".into(), load),
            ("Speed".into(), speed),
            (
                "Ambient temperature".into(),
                c.ambient_temperature_c
                    .map_or("not recorded".into(), |t| format!("{} °C", fixed(t, 1))),
            ),
            ("Warm-up".into(), or_unrecorded(&c.warm_up)),
            (
                "Test sequence".into(),
                format!(
                    "{} per cycle, {} cycles (ISO 9283:1998, 6.9 and 7.2.1)",
                    c.sequence.join(", "),
                    c.cycles
                ),
            ),
        ],
        110.0,
    );
    let i = &tm.instrument;
    w.subheading("Measuring instrument");
    w.pairs(
        &[
            (
                "Instrument".into(),
                format!(
                    "{}{}",
                    or_unrecorded(&i.name),
                    if i.serial_number.is_empty() {
                        String::new()
                    } else {
                        format!(", serial number {}", i.serial_number)
                    }
                ),
            ),
            (
                "Uncertainty".into(),
                i.uncertainty_mm
                    .map_or("not stated".into(), |u| format!("{} mm", fixed(u, 3))),
            ),
            ("Calibration".into(), or_unrecorded(&i.calibration)),
            ("Registration".into(), or_unrecorded(&i.registration)),
        ],
        110.0,
    );
}

/// Findings shown on the page; the rest are in --json.
const MAX_FINDINGS: usize = 40;

fn audit(w: &mut Writer, r: &Report) {
    let a = &r.audit;
    w.heading("Model audit", true);
    w.paragraph(
        Face::Regular,
        9.5,
        BLACK,
        &format!(
            "validate's {} rules on {}: {} errors, {} warnings, {} infos.",
            crate::diagnostic::Rule::ALL.len(),
            r.title.urdf,
            a.errors,
            a.warnings,
            a.infos
        ),
    );
    w.y += 4.0;
    if !a.findings.is_empty() {
        let columns = [
            col("Severity", 50.0, Align::Left),
            col("Rule", 110.0, Align::Left),
            col("Location", 130.0, Align::Left),
            col("Message", WIDTH - 290.0, Align::Left),
        ];
        let rows: Vec<Vec<Cell>> = a
            .findings
            .iter()
            .take(MAX_FINDINGS)
            .map(|f| {
                let c = match f.severity.as_str() {
                    "error" => pdf::FAIL,
                    "warning" => pdf::WARN,
                    _ => GREY,
                };
                vec![
                    coloured(&f.severity, c),
                    format!("{} {}", f.code, f.rule).into(),
                    f.location.as_str().into(),
                    f.message.as_str().into(),
                ]
            })
            .collect();
        w.table(&columns, &rows, 8.0);
        if a.findings.len() > MAX_FINDINGS {
            w.paragraph(
                Face::Regular,
                8.5,
                GREY,
                &format!(
                    "{} more findings are in --json (audit.findings).",
                    a.findings.len() - MAX_FINDINGS
                ),
            );
        }
    }
    w.subheading("FK -> IK -> FK round trip");
    match &a.round_trip {
        Some(rt) => w.pairs(
            &[
                ("Chain".into(), format!("{} -> {}", rt.base, rt.tip)),
                (
                    "Samples".into(),
                    format!(
                        "{} of {} reached within {} m and {} rad (seed {}, at most {} IK restarts each)",
                        rt.passed,
                        rt.samples,
                        rt.position_tolerance_m,
                        rt.rotation_tolerance_rad,
                        rt.seed,
                        rt.max_restarts
                    ),
                ),
                (
                    "Position error".into(),
                    format!(
                        "median {:.3e} m, max {:.3e} m (base frame)",
                        rt.median_position_error_m, rt.max_position_error_m
                    ),
                ),
                (
                    "Rotation error".into(),
                    format!(
                        "median {:.3e} rad, max {:.3e} rad",
                        rt.median_rotation_error_rad, rt.max_rotation_error_rad
                    ),
                ),
            ],
            95.0,
        ),
        None => w.paragraph(Face::Regular, 9.5, BLACK, "Not run: the chain has no moving joint."),
    }
}

fn workspace(w: &mut Writer, r: &Report, ws: &Workspace) -> Result<(), ReportError> {
    let n = &r.workspace;
    w.heading("Workspace", true);
    w.paragraph(
        Face::Regular,
        9.0,
        BLACK,
        &format!(
            "{} configurations sampled uniformly in the joint ranges (seed {}); TCP positions in the \
             base frame of {}. Shaded: occupied {} m voxels; blue: convex hull outline; red: ISO \
             test cube and P1..P5; grey dots: near-singular configurations; triangle: the base origin.",
            n.samples, n.seed, r.title.base_link, n.voxel_edge_m
        ),
    );
    w.y += 2.0;
    let cube = r.iso_cube.as_ref().and_then(|c| {
        let centre = Vector3::from(c.centre_m?);
        let edge = c.edge_m?;
        Some((centre, edge, super::iso::iso_points(&centre, edge)))
    });
    // At most 1500 dots: enough to show where the region lies.
    let s = &ws.dexterity.singular_positions;
    let step = s.len().div_ceil(1500).max(1);
    let singular: Vec<Point> = s.iter().step_by(step).copied().collect();
    let overlay = ProjectionOverlay {
        hull_vertices: &ws.hull.vertices,
        singular: &singular,
        cube,
    };
    let size = (250u32, 235u32);
    let fig_w = 250.0;
    let [xy, xz, yz] = &ws.voxels.projections;
    w.room(2.0 * 235.0 + 10.0);
    let top = w.y;
    w.figure(
        &figures::projection(xy, &overlay, size)?,
        LEFT,
        250.0,
        fig_w,
    )?;
    w.figure(
        &figures::projection(xz, &overlay, size)?,
        LEFT + WIDTH - fig_w,
        250.0,
        fig_w,
    )?;
    w.y = top + 240.0;
    w.figure(
        &figures::projection(yz, &overlay, size)?,
        LEFT,
        250.0,
        fig_w,
    )?;
    // Sampling convergence beside the YZ figure.
    let x = LEFT + WIDTH - fig_w + 8.0;
    let mut y = w.y + 30.0;
    w.text_at(x, y, Face::Bold, 9.5, BLACK, "Sampling convergence");
    y += 15.0;
    for c in &n.convergence {
        let line = format!(
            "{:>3} % ({} samples): hull {:.5} m³",
            c.percent, c.samples, c.hull_volume_m3
        );
        w.text_at(x, y, Face::Regular, 8.5, BLACK, &line);
        y += 11.0;
        let line = format!(
            "      area {:.5} m², voxels {:.5} m³",
            c.hull_area_m2, c.occupied_volume_m3
        );
        w.text_at(x, y, Face::Regular, 8.5, GREY, &line);
        y += 14.0;
    }
    w.text_at(
        x,
        y,
        Face::Regular,
        8.0,
        GREY,
        "The voxel volume grows with the samples:",
    );
    w.text_at(
        x,
        y + 10.0,
        Face::Regular,
        8.0,
        GREY,
        "a sampling result, not a property of the robot.",
    );
    w.y = top + 2.0 * 240.0 + 6.0;
    let d = |s: Option<crate::workspace::dexterity::Stats>| {
        s.map_or("n/a".into(), |s| {
            format!("min {:.4}, median {:.4}, max {:.4}", s.min, s.median, s.max)
        })
    };
    let mut rows = vec![
        (
            "Hull".into(),
            format!(
                "volume {:.4} m³, area {:.4} m², {} vertices (dimension {})",
                n.hull_volume_m3, n.hull_area_m2, n.hull_vertices, n.hull_dimension
            ),
        ),
        (
            "Occupied voxels".into(),
            format!(
                "sampling result at {} samples: {} voxels of {} m, {:.4} m³; projected areas XY {:.4}, XZ {:.4}, YZ {:.4} m² (all grow with the sample count)",
                n.samples,
                n.occupied_voxels,
                n.voxel_edge_m,
                n.occupied_volume_m3,
                n.projected_area_xy_m2,
                n.projected_area_xz_m2,
                n.projected_area_yz_m2
            ),
        ),
        (
            "Bounding box".into(),
            format!(
                "x {:.3} .. {:.3}, y {:.3} .. {:.3}, z {:.3} .. {:.3} m",
                n.bbox_min_m[0],
                n.bbox_max_m[0],
                n.bbox_min_m[1],
                n.bbox_max_m[1],
                n.bbox_min_m[2],
                n.bbox_max_m[2]
            ),
        ),
        (
            "Reach".into(),
            format!(
                "from the base origin {:.4} .. {:.4} m; from the first joint axis {:.4} .. {:.4} m",
                n.min_reach_m,
                n.max_reach_m,
                n.min_reach_from_first_axis_m,
                n.max_reach_from_first_axis_m
            ),
        ),
        (
            "Manipulability".into(),
            format!(
                "sqrt(det(J Jᵀ)) over {} configurations: {}",
                n.dexterity_samples,
                d(n.manipulability)
            ),
        ),
        (
            "Inverse condition".into(),
            format!("σmin/σmax of J: {}", d(n.inverse_condition)),
        ),
    ];
    rows.push((
        "Near-singular".into(),
        match &n.singular_region {
            Some(s) => format!(
                "{:.2} % below {} ({} configurations); TCP centroid {} m, box {} .. {} m, median distance from the base z axis {:.3} m",
                100.0 * n.singular_fraction,
                n.singular_threshold,
                s.count,
                xyz(&s.centroid_m, 3),
                xyz(&s.bbox_min_m, 3),
                xyz(&s.bbox_max_m, 3),
                s.median_radius_m
            ),
            None => format!("none below {}", n.singular_threshold),
        },
    ));
    w.pairs(&rows, 95.0);
    Ok(())
}

fn iso_cube(w: &mut Writer, r: &Report) {
    let Some(c) = &r.iso_cube else {
        return;
    };
    w.heading("ISO 9283 test cube", true);
    w.paragraph(
        Face::Regular,
        9.0,
        BLACK,
        "The test cube and its poses (ISO 9283:1998, 6.8): P1 is the centre; P2..P5 lie on the \
         diagonals of the plane C1-C2-C7-C8 at 10 % of the diagonal from the corners. The TCP holds \
         one orientation over the cube. Positions in the base frame, mm.",
    );
    w.y += 2.0;
    let [qx, qy, qz, qw] = c.orientation_quat_xyzw;
    let mut rows = vec![
        ("Placement".into(), c.placement.clone()),
        (
            "TCP orientation".into(),
            format!(
                "rpy {} rad (quaternion xyzw {:.4}, {:.4}, {:.4}, {:.4}), base frame",
                xyz(&c.orientation_rpy_rad, 4),
                qx,
                qy,
                qz,
                qw
            ),
        ),
    ];
    if c.search_samples > 0 {
        rows.push((
            "Search".into(),
            format!(
                "{} workspace samples at seed {} (fixed: the cube does not move with --seed); lattice step {} mm, {} points inside the hull and above the mounting plane tested, {} reached",
                c.search_samples,
                c.search_seed,
                fixed(1e3 * c.lattice_step_m, 1),
                c.lattice_tested,
                c.lattice_reached
            ),
        ));
    }
    match (c.centre_m, c.edge_m) {
        (Some(centre), Some(edge)) => {
            rows.push(("Centre".into(), format!("{} mm", xyz_mm(&centre))));
            rows.push((
                "Edge".into(),
                format!("{} mm (diagonal {} mm)", mm(edge), mm(edge * 3f64.sqrt())),
            ));
        }
        _ => rows.push(("Cube".into(), "none".into())),
    }
    if let Some(h) = c.mounting_clearance_m {
        rows.push((
            "Mounting plane".into(),
            format!("lowest corner {} mm above it", mm(h)),
        ));
    }
    rows.push((
        "Test load".into(),
        format!(
            "{} kg at {} mm in the {} frame",
            fixed(c.payload_kg, 3),
            xyz_mm(&c.payload_com_m),
            r.title.tip_link
        ),
    ));
    rows.push((
        "Reference".into(),
        format!(
            "{} ({})",
            c.reference_q
                .iter()
                .map(|v| fixed(*v, 3))
                .collect::<Vec<_>>()
                .join(", "),
            c.reference_source
        ),
    ));
    rows.push(("IK branch".into(), c.branch.clone()));
    w.pairs(&rows, 95.0);
    if c.poses.is_empty() {
        return;
    }
    w.subheading("Poses");
    let columns = [
        col("Pose", 28.0, Align::Left),
        col("Position x, y, z (mm)", 130.0, Align::Left),
        col("Reached", 46.0, Align::Left),
        col("IK error (µm / µrad)", 80.0, Align::Left),
        col("σmin of J", 50.0, Align::Right),
        col("Joint-limit margin", 86.0, Align::Left),
        col("Gravity |tau|/effort", WIDTH - 420.0, Align::Left),
    ];
    let rows: Vec<Vec<Cell>> = c
        .poses
        .iter()
        .map(|p| {
            vec![
                p.name.as_str().into(),
                xyz_mm(&p.position_m).into(),
                if p.reached {
                    Cell::from("yes")
                } else {
                    coloured("no", pdf::FAIL)
                },
                format!(
                    "{} / {}",
                    fixed(1e6 * p.ik_position_error_m, 3),
                    fixed(1e6 * p.ik_rotation_error_rad, 3)
                )
                .into(),
                fixed(p.min_singular_value, 4).into(),
                match (&p.joint_limit_margin, &p.joint_limit_joint) {
                    (Some(m), Some(j)) => format!("{m:.3} ({j})"),
                    _ => "n/a".into(),
                }
                .into(),
                match (&p.gravity_torque_ratio, &p.gravity_torque_joint) {
                    (Some(m), Some(j)) => format!("{m:.3} ({j})"),
                    _ if !p.reached => "n/a (not reached)".into(),
                    _ => "n/a (no effort limits)".into(),
                }
                .into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.0);
    w.subheading("IK solutions (one branch: P2..P5 followed from P1)");
    let mut columns = vec![
        col("Joint", 150.0, Align::Left),
        col("Unit", 30.0, Align::Left),
    ];
    let pw = (WIDTH - 180.0) / c.poses.len().max(1) as f32;
    columns.extend(c.poses.iter().map(|p| col(&p.name, pw, Align::Right)));
    let rows: Vec<Vec<Cell>> = r
        .title
        .joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let mut row: Vec<Cell> = vec![j.as_str().into(), unit_of(r, k).into()];
            row.extend(c.poses.iter().map(|p| Cell::from(fixed(p.q[k], 4))));
            row
        })
        .collect();
    w.table(&columns, &rows, 8.0);
    let change: Vec<String> = c
        .poses
        .iter()
        .skip(1)
        .map(|p| format!("{} {}", p.name, fixed(p.joint_change_from_p1, 3)))
        .collect();
    w.paragraph(
        Face::Regular,
        8.5,
        GREY,
        &format!(
            "Largest joint change from P1 (rad or m): {}.",
            change.join(", ")
        ),
    );
}

/// "rad" or "m" for chain coordinate `k`.
fn unit_of(r: &Report, k: usize) -> &'static str {
    if r.title.prismatic.get(k).copied().unwrap_or(false) {
        "m"
    } else {
        "rad"
    }
}

fn joint_limits(
    model: &Model,
    names: &[String],
    f: impl Fn(usize) -> Option<(f64, f64)>,
) -> figures::JointLimits {
    names
        .iter()
        .enumerate()
        .map(|(k, n)| model.joint_index(n).and(f(k)))
        .collect()
}

fn trajectory(w: &mut Writer, s: &Scene<'_>) -> Result<(), ReportError> {
    let (r, model, chain, plan) = (s.report, s.model, s.chain, s.plan);
    if plan.summary.is_none() && plan.trajectory.is_none() {
        return Ok(());
    }
    w.heading("Trajectory", true);
    if let Some((source, traj)) = &plan.trajectory {
        let any_prismatic = traj.joints.iter().any(|n| {
            model
                .joint_index(n)
                .is_some_and(|j| !model.joints[j].joint_type.is_angular())
        });
        let margins = r.trajectory.as_ref().map(|t| &t.joint_margins);
        let margin = |k: usize| margins.and_then(|m| m.iter().find(|m| m.joint == traj.joints[k]));
        let position = joint_limits(model, &traj.joints, |k| {
            let j = model.joint_index(&traj.joints[k])?;
            let c = chain.coordinate_joints.iter().position(|&cj| cj == j)?;
            chain.bounded[c].then(|| (chain.lower[c], chain.upper[c]))
        });
        let velocity = joint_limits(model, &traj.joints, |k| {
            margin(k).map(|m| (-m.velocity_limit, m.velocity_limit))
        });
        let acceleration = joint_limits(model, &traj.joints, |k| {
            margin(k).map(|m| (-m.acceleration_limit, m.acceleration_limit))
        });
        // The drives' ratings: the URDF effort, whatever the plan held.
        let torque = joint_limits(model, &traj.joints, |k| {
            motion::effort_of(model, &traj.joints[k]).map(|e| (-e, e))
        });
        let jerk = joint_limits(model, &traj.joints, |k| {
            margin(k).and_then(|m| m.jerk_limit.map(|l| (-l, l)))
        });
        // Jerk only for jerk-limited plans: a second-order plan has none.
        let has_jerk = traj.samples.iter().any(|s| !s.qddd.is_empty());
        w.paragraph(
            Face::Regular,
            8.5,
            GREY,
            &format!(
                "{} samples from {source}; solid: the joint's value, dashed: its limits (torque: the URDF effort). Joints:",
                traj.samples.len()
            ),
        );
        legend(w, &traj.joints);
        // Every plot on the page of the legend, the plan's numbers below
        // them: the plots as tall as that leaves room for, 146 pt at most.
        let numbers = plan_numbers(r);
        let plots = if has_jerk { 5.0 } else { 4.0 };
        let left = w.remaining() - w.pairs_height(&numbers, 110.0);
        let step = (left / plots).clamp(96.0, 146.0).floor();
        let size = (510u32, (step - 6.0) as u32);
        for (q, limits) in [
            (Quantity::Position, &position),
            (Quantity::Velocity, &velocity),
            (Quantity::Acceleration, &acceleration),
            (Quantity::Jerk, &jerk),
            (Quantity::Torque, &torque),
        ] {
            if q == Quantity::Jerk && !has_jerk {
                continue;
            }
            w.room(step);
            w.figure(
                &figures::time_plot(traj, q, limits, any_prismatic, size)?,
                LEFT,
                510.0,
                WIDTH,
            )?;
            w.y += step;
        }
        w.pairs(&numbers, 110.0);
        cell_views(w, s, traj)?;
        lin_segments(w, s, traj)?;
    } else {
        w.pairs(&plan_numbers(r), 110.0);
    }
    if let Some(t) = &r.trajectory {
        w.subheading("Joint utilisation (peak over the trajectory / limit)");
        let jerk = t.joint_margins.iter().any(|m| m.max_abs_jerk.is_some());
        let mut columns = vec![
            col("Joint", 100.0, Align::Left),
            col("|qd| (rad/s or m/s)", 0.0, Align::Right),
            col("|qdd| (rad/s² or m/s²)", 0.0, Align::Right),
        ];
        if jerk {
            columns.push(col("|qddd| (rad/s³ or m/s³)", 0.0, Align::Right));
        }
        columns.push(col("|tau| / URDF effort (N·m or N)", 0.0, Align::Right));
        columns.push(col("Binding", 56.0, Align::Left));
        let free = (WIDTH - 156.0) / (columns.len() - 2) as f32;
        for c in columns.iter_mut().filter(|c| c.width == 0.0) {
            c.width = free;
        }
        let rows: Vec<Vec<Cell>> = t
            .joint_margins
            .iter()
            .zip(&t.joint_torques)
            .map(|(m, tq)| {
                let mut row: Vec<Cell> = vec![
                    m.joint.as_str().into(),
                    format!(
                        "{:.3} / {:.3} = {:.3}",
                        m.max_abs_velocity, m.velocity_limit, m.velocity_ratio
                    )
                    .into(),
                    format!(
                        "{:.3} / {:.3} = {:.3}",
                        m.max_abs_acceleration, m.acceleration_limit, m.acceleration_ratio
                    )
                    .into(),
                ];
                if jerk {
                    row.push(
                        match (m.max_abs_jerk, m.jerk_limit, m.jerk_ratio) {
                            (Some(p), Some(l), Some(r)) => format!("{p:.0} / {l:.0} = {r:.3}"),
                            (Some(p), _, _) => format!("{p:.0} / none"),
                            _ => "-".into(),
                        }
                        .into(),
                    );
                }
                row.push(
                    match (tq.effort, tq.ratio) {
                        (Some(e), Some(r)) => format!("{:.2} / {e:.2} = {r:.3}", tq.max_abs_torque),
                        _ => format!("{:.2} / none in the URDF", tq.max_abs_torque),
                    }
                    .into(),
                );
                row.push(format!("{:?}", m.binding).to_lowercase().into());
                row
            })
            .collect();
        w.table(&columns, &rows, 8.0);
        w.subheading("Violations");
        if t.violations.is_empty() {
            w.paragraph(
                Face::Regular,
                9.0,
                BLACK,
                "None: every sample meets every limit.",
            );
        } else {
            let columns = [
                col("Kind", 70.0, Align::Left),
                col("t (s)", 50.0, Align::Right),
                col("What", WIDTH - 120.0, Align::Left),
            ];
            let rows: Vec<Vec<Cell>> = t
                .violations
                .iter()
                .map(|v| {
                    vec![
                        coloured(&v.kind, pdf::FAIL),
                        fixed(v.t_s, 3).into(),
                        v.what.as_str().into(),
                    ]
                })
                .collect();
            w.table(&columns, &rows, 8.0);
        }
        w.subheading("High-risk spans (closer than 5 mm for more than 0.1 s)");
        if t.high_risk_spans.is_empty() {
            w.paragraph(Face::Regular, 9.0, BLACK, "None.");
        } else {
            let columns = [
                col("Start (s)", 46.0, Align::Right),
                col("End (s)", 46.0, Align::Right),
                col("Closest (mm)", 56.0, Align::Right),
                col("Pair", 150.0, Align::Left),
                col(
                    "Joints at the closest instant (rad or m)",
                    WIDTH - 298.0,
                    Align::Left,
                ),
            ];
            let rows: Vec<Vec<Cell>> = t
                .high_risk_spans
                .iter()
                .map(|s| {
                    vec![
                        fixed(s.start_s, 3).into(),
                        fixed(s.end_s, 3).into(),
                        fixed(1e3 * s.min_distance_m, 2).into(),
                        format!("{} / {}", s.a, s.b).into(),
                        s.q.iter()
                            .map(|v| fixed(*v, 3))
                            .collect::<Vec<_>>()
                            .join(", ")
                            .into(),
                    ]
                })
                .collect();
            w.table(&columns, &rows, 8.0);
        }
        w.subheading("Collision pairs not checked");
        if t.excluded_pairs.is_empty() {
            w.paragraph(
                Face::Regular,
                9.0,
                BLACK,
                "None listed (a plan summary from before excluded pairs were recorded, or no collision geometry).",
            );
        } else {
            let columns = [
                col("Link or obstacle", 140.0, Align::Left),
                col("Link or obstacle", 140.0, Align::Left),
                col("Why", WIDTH - 280.0, Align::Left),
            ];
            let rows: Vec<Vec<Cell>> = t
                .excluded_pairs
                .iter()
                .map(|p| {
                    vec![
                        p.a.as_str().into(),
                        p.b.as_str().into(),
                        p.reason.as_str().into(),
                    ]
                })
                .collect();
            w.table(&columns, &rows, 7.5);
        }
    }
    Ok(())
}

/// The plan's numbers: duration, takt, region, mounting plane, clearance
/// (none without the plan's summary).
fn plan_numbers(r: &Report) -> Vec<(String, String)> {
    let Some(t) = &r.trajectory else {
        return Vec::new();
    };
    let closest = t
        .min_distance
        .as_ref()
        .map_or("n/a (no collision geometry)".to_string(), |c| {
            format!(
                "{} mm between {} and {} at t = {:.3} s",
                fixed(1e3 * c.distance_m, 1),
                c.a,
                c.b,
                c.t_s
            )
        });
    vec![
        (
            "Plan".into(),
            format!("{} ({} waypoints)", t.source, t.waypoints),
        ),
        (
            "Duration".into(),
            format!("{:.3} s, sampled every {:.4} s", t.duration_s, t.dt_s),
        ),
        (
            "Takt".into(),
            match (t.takt_target_s, t.takt_margin) {
                (Some(target), Some(m)) => {
                    format!("target {target:.3} s, margin {:.1} %", 100.0 * m)
                }
                _ => "no takt target".into(),
            },
        ),
        (
            "Constraint satisfaction".into(),
            match (t.constraint_satisfaction_rate, &t.workspace_region) {
                (Some(v), Some(region)) => {
                    format!("{:.2} % of samples with the TCP inside {region}", 100.0 * v)
                }
                _ => "not judged: no work region given (template [region] or a scene cell)".into(),
            },
        ),
        (
            "Mounting plane".into(),
            match t.tcp_min_height_m {
                Some(h) if t.tcp_samples_below_plane > 0 => format!(
                    "the TCP leaves it: {} samples below, lowest {} mm",
                    t.tcp_samples_below_plane,
                    mm(h)
                ),
                Some(h) => format!("the TCP stays above it, lowest {} mm", mm(h)),
                None => "n/a (no trajectory samples)".into(),
            },
        ),
        ("Minimum distance".into(), closest),
        (
            "Collision risk index".into(),
            format!(
                "{:.4} s/mm (sum of dt/d over samples closer than {} mm); safety margin {} mm",
                t.cri_s_per_mm,
                fixed(1e3 * t.cri_distance_m, 1),
                fixed(1e3 * t.safety_margin_m, 1)
            ),
        ),
        (
            "Violations".into(),
            format!(
                "{} in the final trajectory (listed below)",
                t.violations.len()
            ),
        ),
    ]
}

/// Points sampled on an obstacle's surface (its frame), for its outline;
/// None for shapes drawn otherwise (half-spaces) or not at all (meshes).
fn surface_points(primitive: &Primitive) -> Option<Vec<Vector3<f64>>> {
    // A Fibonacci sphere: directions covering the unit sphere evenly.
    let sphere = |n: usize| -> Vec<Vector3<f64>> {
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let a = golden * i as f64;
                Vector3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    let circle = |r: f64, z: f64| -> Vec<Vector3<f64>> {
        (0..48)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 48.0;
                Vector3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    Some(match primitive {
        Primitive::Box(size) => (0..8)
            .map(|k| {
                let s = |b: usize| if k & b == 0 { -0.5 } else { 0.5 };
                Vector3::new(s(1) * size.x, s(2) * size.y, s(4) * size.z)
            })
            .collect(),
        Primitive::Sphere(r) => sphere(400).into_iter().map(|d| d * *r).collect(),
        Primitive::Cylinder { radius, length } => {
            let mut p = circle(*radius, -0.5 * length);
            p.extend(circle(*radius, 0.5 * length));
            p
        }
        Primitive::Capsule { radius, length } => sphere(400)
            .into_iter()
            .flat_map(|d| [-0.5, 0.5].map(|e| d * *radius + Vector3::new(0.0, 0.0, e * length)))
            .collect(),
        Primitive::Mesh { .. } | Primitive::HalfSpace(_) => return None,
    })
}

/// The TCP path in XY and XZ over the workspace hull, the obstacles and
/// the mounting plane, with the closest approach marked.
fn cell_views(
    w: &mut Writer,
    s: &Scene<'_>,
    traj: &crate::plan::Trajectory,
) -> Result<(), ReportError> {
    let r = s.report;
    let world_from_base = motion::world_from_base(s.model, s.chain);
    let base_from_world = world_from_base.inverse();
    let tcp: Vec<Point> = motion::tcp_poses(s.tool, traj)
        .iter()
        .map(|p| p.translation.vector)
        .collect();
    let spans: Vec<(f64, f64)> = r.trajectory.as_ref().map_or(Vec::new(), |t| {
        t.high_risk_spans
            .iter()
            .map(|s| (s.start_s, s.end_s))
            .collect()
    });
    let risky: Vec<bool> = traj
        .samples
        .iter()
        .map(|x| spans.iter().any(|&(a, b)| x.t_s >= a && x.t_s <= b))
        .collect();
    let closest = r.trajectory.as_ref().and_then(|t| t.min_distance.as_ref());
    let mut skipped = Vec::new();
    let mut views = Vec::new();
    for (plane, axes) in [("xy", [0usize, 1usize]), ("xz", [0, 2])] {
        let seen = 3 - axes[0] - axes[1];
        let project = |p: &Vector3<f64>| (p[axes[0]], p[axes[1]]);
        let hull_outline = figures::outline(s.ws.hull.vertices.iter().map(project));
        let mut obstacles = Vec::new();
        let mut boundaries = Vec::new();
        for o in s.scene.iter().flat_map(|sc| &sc.obstacles) {
            let base_from_obstacle: Transform = base_from_world * o.world_from_obstacle;
            match (&o.primitive, surface_points(&o.primitive)) {
                (Primitive::HalfSpace(normal), _) => {
                    let n = base_from_obstacle.rotation * normal.normalize();
                    if n[seen].abs() < 1e-6 {
                        let at = base_from_obstacle.translation.vector;
                        boundaries.push(Boundary {
                            normal: (n[axes[0]], n[axes[1]]),
                            offset: n.dot(&at),
                            name: o.name.clone(),
                            solid: true,
                        });
                    }
                }
                (_, Some(points)) => obstacles.push(Outline {
                    points: figures::outline(points.iter().map(|p| {
                        project(&(base_from_obstacle * nalgebra::Point3::from(*p)).coords)
                    })),
                    name: o.name.clone(),
                }),
                (_, None) => {
                    if plane == "xy" {
                        skipped.push(o.name.clone());
                    }
                }
            }
        }
        let m = &r.template.mounting;
        let n = Vector3::from(m.normal).normalize();
        if n[seen].abs() < 1e-6 {
            boundaries.push(Boundary {
                normal: (n[axes[0]], n[axes[1]]),
                offset: n.dot(&Vector3::from(m.point_m)),
                name: "mounting plane".into(),
                solid: false,
            });
        }
        let closest = closest.and_then(|c| {
            let (a, b) = (c.point_a_m?, c.point_b_m?);
            Some(figures::ClosestMark {
                a: project(&Vector3::from(a)),
                b: project(&Vector3::from(b)),
                label: format!("closest {} mm", fixed(1e3 * c.distance_m, 1)),
            })
        });
        views.push(CellView {
            plane,
            hull_outline,
            obstacles,
            boundaries,
            path: tcp.iter().map(project).collect(),
            risky: risky.clone(),
            closest,
        });
    }
    w.room(250.0 + 40.0);
    let top = w.y;
    w.figure(
        &figures::cell_view(&views[0], (250, 235))?,
        LEFT,
        250.0,
        250.0,
    )?;
    w.figure(
        &figures::cell_view(&views[1], (250, 235))?,
        LEFT + WIDTH - 250.0,
        250.0,
        250.0,
    )?;
    w.y = top + 248.0;
    let mut caption = String::from(
        "TCP path (blue; green dot start, black dot end; red: high-risk spans) over the workspace \
         hull (dark blue outline), the scene's obstacles (grey) and the mounting plane (brown, \
         dashed, where seen edge-on); orange: the closest approach between its witness points",
    );
    if let Some(c) = closest {
        caption.push_str(&format!(
            " ({} - {}, {} mm at t = {:.3} s)",
            c.a,
            c.b,
            fixed(1e3 * c.distance_m, 1),
            c.t_s
        ));
    }
    caption.push('.');
    if !skipped.is_empty() {
        caption.push_str(&format!(
            " Mesh obstacles not drawn: {}.",
            skipped.join(", ")
        ));
    }
    w.paragraph(Face::Regular, 8.5, GREY, &caption);
    Ok(())
}

/// Most `lin` segments drawn (the table lists every one).
const MAX_LIN_PLOTS: usize = 10;

fn lin_segments(
    w: &mut Writer,
    s: &Scene<'_>,
    traj: &crate::plan::Trajectory,
) -> Result<(), ReportError> {
    let (Some(t), Some((_, summary))) = (&s.report.trajectory, &s.plan.summary) else {
        return Ok(());
    };
    if summary.lin_segments.is_empty() {
        return Ok(());
    }
    w.subheading("Linear motions: deviation from the straight line");
    w.paragraph(
        Face::Regular,
        8.5,
        GREY,
        "For each lin segment, the TCP's distance from the straight line between its first and \
         last samples, and the angle between its orientation and the slerp between theirs, \
         against the fraction of the line (ISO 9283:1998, 8 describes path accuracy; this is the \
         planned path, not a measured one). The plan moves the tip link frame on the line: with \
         a TCP offset and an orientation change the TCP leaves it.",
    );
    let tcp = motion::tcp_poses(s.tool, traj);
    let drawn: Vec<(String, Vec<motion::LinPoint>)> = summary
        .lin_segments
        .iter()
        .take(MAX_LIN_PLOTS)
        .map(|seg| {
            (
                format!("to waypoint {}", seg.waypoint),
                motion::lin_deviation(traj, &tcp, seg),
            )
        })
        .collect();
    // The figure and its table together.
    w.room(146.0 + 30.0 + 12.0 * t.lin_segments.len().min(12) as f32);
    w.figure(
        &figures::lin_deviation(&drawn, (510, 140))?,
        LEFT,
        510.0,
        WIDTH,
    )?;
    w.y += 146.0;
    let columns = [
        col("", 14.0, Align::Left),
        col("Segment", 110.0, Align::Left),
        col("Time (s)", 100.0, Align::Left),
        col("Length (mm)", 80.0, Align::Right),
        col("Largest deviation (mm)", 100.0, Align::Right),
        col("(mrad)", WIDTH - 404.0, Align::Right),
    ];
    let rows: Vec<Vec<Cell>> = t
        .lin_segments
        .iter()
        .enumerate()
        .map(|(k, d)| {
            vec![
                if k < MAX_LIN_PLOTS {
                    coloured("■", rgb(figures::joint_colour(k)))
                } else {
                    Cell::from("")
                },
                format!("lin to waypoint {}", d.waypoint).into(),
                format!("{:.3} .. {:.3}", d.start_s, d.end_s).into(),
                fixed(1e3 * d.length_m, 1).into(),
                mm(d.max_position_deviation_m).into(),
                fixed(1e3 * d.max_orientation_deviation_rad, 3).into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.0);
    Ok(())
}

fn legend(w: &mut Writer, joints: &[String]) {
    w.room(14.0);
    let mut x = LEFT;
    for (k, j) in joints.iter().enumerate() {
        let width = w.width(Face::Regular, 9.0, j) + 36.0;
        if x + width > LEFT + WIDTH {
            w.y += 13.0;
            x = LEFT;
        }
        x = w.swatch(x, rgb(figures::joint_colour(k)), j);
    }
    w.y += 8.0;
}

fn measured(w: &mut Writer, r: &Report) {
    let Some(m) = &r.measured else {
        return;
    };
    w.heading("Measured performance", true);
    let i = &r.template.instrument;
    w.paragraph(
        Face::Regular,
        9.0,
        BLACK,
        &format!(
            "Pose accuracy AP (ISO 9283:1998, 7.2.1) and pose repeatability RP (7.2.2) of P1..P5 \
             from {}, measured with {} (uncertainty {}), TCP positions in the base frame, against \
             the commanded poses of the test cube (6.8). The formulas:",
            m.source,
            if i.name.is_empty() {
                "an instrument not recorded"
            } else {
                &i.name
            },
            i.uncertainty_mm
                .map_or("not stated".into(), |u| format!("{} mm", fixed(u, 3)))
        ),
    );
    w.y += 2.0;
    for f in [
        "AP = sqrt((xm - xc)² + (ym - yc)² + (zm - zc)²), xm = (1/n) Σ xj (the same for y, z)",
        "RP = lm + 3 S_l, l_j = sqrt((xj - xm)² + (yj - ym)² + (zj - zm)²), lm = (1/n) Σ l_j,",
        "S_l = sqrt(Σ (l_j - lm)² / (n - 1)) (no RP for n = 1)",
    ] {
        w.paragraph(Face::Mono, 7.5, BLACK, f);
    }
    w.y += 4.0;
    let order: Vec<String> = super::measure::ISO_SEQUENCE
        .iter()
        .map(|k| format!("P{}", k + 1))
        .collect();
    w.pairs(
        &[
            (
                "Cycles".into(),
                format!(
                    "{} in the file, fewest per pose {} (ISO 9283 6.9 asks for {})",
                    m.cycles_total,
                    m.fewest_cycles,
                    super::measure::ISO_CYCLES
                ),
            ),
            (
                "Sequence".into(),
                if m.cycles_out_of_sequence == 0 {
                    format!("every cycle measured in the order {}", order.join(", "))
                } else {
                    format!(
                        "{} of {} cycles not measured in the order {}",
                        m.cycles_out_of_sequence,
                        m.cycles_total,
                        order.join(", ")
                    )
                },
            ),
            (
                "Missing poses".into(),
                if m.missing_poses.is_empty() {
                    "none".into()
                } else {
                    m.missing_poses.join(", ")
                },
            ),
        ],
        95.0,
    );
    let columns = [
        col("Pose", 30.0, Align::Left),
        col("n", 24.0, Align::Right),
        col("Commanded x, y, z (mm)", 140.0, Align::Left),
        col("APx, APy, APz (mm)", 120.0, Align::Left),
        col("AP (mm)", 48.0, Align::Right),
        col("lm (mm)", 48.0, Align::Right),
        col("S_l (mm)", 48.0, Align::Right),
        col("RP (mm)", WIDTH - 458.0, Align::Right),
    ];
    let rows: Vec<Vec<Cell>> = m
        .poses
        .iter()
        .map(|p| {
            vec![
                p.pose.as_str().into(),
                p.cycles.to_string().into(),
                xyz_mm(&p.commanded_m).into(),
                xyz_mm(&p.ap_xyz_m).into(),
                mm(p.ap_m).into(),
                mm(p.l_mean_m).into(),
                p.s_l_m.map_or("n/a".into(), mm).into(),
                p.rp_m.map_or("n/a (n = 1)".into(), mm).into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.0);
    if m.poses.iter().any(|p| p.ap_abc_rad.is_some()) {
        w.subheading("Orientation (rotation error about base x, y, z: a, b, c)");
        let columns = [
            col("Pose", 40.0, Align::Left),
            col("APa, APb, APc (mrad)", (WIDTH - 40.0) / 2.0, Align::Left),
            col(
                "RPa, RPb, RPc = 3 S (mrad)",
                (WIDTH - 40.0) / 2.0,
                Align::Left,
            ),
        ];
        let mr = |v: [f64; 3]| {
            format!(
                "{}, {}, {}",
                fixed(1e3 * v[0], 3),
                fixed(1e3 * v[1], 3),
                fixed(1e3 * v[2], 3)
            )
        };
        let rows: Vec<Vec<Cell>> = m
            .poses
            .iter()
            .filter_map(|p| {
                let a = p.ap_abc_rad?;
                Some(vec![
                    p.pose.as_str().into(),
                    mr(a).into(),
                    p.rp_abc_rad.map_or("n/a (n = 1)".into(), mr).into(),
                ])
            })
            .collect();
        w.table(&columns, &rows, 8.0);
    }
}

fn reproducibility(w: &mut Writer, r: &Report) {
    let p = &r.reproducibility;
    w.heading("Reproducibility", true);
    let cube_search = r.iso_cube.as_ref().map_or(String::new(), |c| {
        if c.search_samples > 0 {
            format!(
                "; searched on its own {} samples at seed {}",
                c.search_samples, c.search_seed
            )
        } else {
            String::new()
        }
    });
    w.pairs(
        &[
            ("Tool".into(), format!("urdf-tool {} (git {})", p.tool_version, p.git_commit)),
            ("Platform".into(), p.platform.clone()),
            (
                "Workspace".into(),
                format!("{} samples, seed {}", p.workspace_samples, p.workspace_seed),
            ),
            (
                "Round trip".into(),
                format!("{} samples, seed {}", p.round_trip_samples, p.round_trip_seed),
            ),
            (
                "ISO cube".into(),
                format!(
                    "{} lattice cells along the longest side, at most {} IK restarts per point, fixed IK seeds{cube_search}",
                    p.cube_lattice_cells, p.ik_max_restarts
                ),
            ),
            (
                "SOURCE_DATE_EPOCH".into(),
                p.source_date_epoch.map_or("unset".into(), |s| format!("{s} s")),
            ),
        ],
        110.0,
    );
    w.subheading("Command line");
    w.paragraph(Face::Mono, 7.5, BLACK, &p.command_line.join(" "));
    w.subheading("Thresholds");
    let columns = [
        col("Criterion", 170.0, Align::Left),
        col("Covered", 60.0, Align::Left),
        col("Unit", 80.0, Align::Left),
        col("Better", 60.0, Align::Left),
        col("Pass", 67.0, Align::Right),
        col("Warn", WIDTH - 437.0, Align::Right),
    ];
    let rows: Vec<Vec<Cell>> = r
        .summary
        .iter()
        .map(|c| {
            vec![
                c.name.as_str().into(),
                if c.required { "yes" } else { "info" }.into(),
                c.unit.as_str().into(),
                match c.direction {
                    super::Direction::LowerIsBetter => "lower",
                    super::Direction::HigherIsBetter => "higher",
                }
                .into(),
                threshold_text(c.pass).into(),
                threshold_text(c.warn).into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.0);
    w.subheading("Input files (SHA-256)");
    let columns = [
        col("Role", 56.0, Align::Left),
        col("Path", 155.0, Align::Left),
        col("SHA-256", WIDTH - 211.0, Align::Left),
    ];
    let rows: Vec<Vec<Cell>> = p
        .files
        .iter()
        .map(|f| {
            vec![
                f.role.as_str().into(),
                f.path.as_str().into(),
                Cell {
                    text: f.sha256.clone(),
                    colour: BLACK,
                    face: Face::Mono,
                },
            ]
        })
        .collect();
    w.table(&columns, &rows, 7.0);
    if r.template.sections.step_times {
        let t = &r.step_times_ms;
        w.subheading("Step times (wall, this run)");
        w.paragraph(
            Face::Regular,
            9.0,
            BLACK,
            &format!(
                "validate {:.1} ms, workspace {:.1} ms, ISO cube {:.1} ms (rendering is in --json only)",
                t.validate_ms, t.workspace_ms, t.iso_cube_ms
            ),
        );
    }
}

/// Lays out every section the template asks for and returns the PDF and
/// its page count.
pub(super) fn render(s: &Scene<'_>) -> Result<(Vec<u8>, usize), ReportError> {
    let r = s.report;
    let mut w = Writer::new()?;
    let sections = &r.template.sections;
    title_and_summary(&mut w, r);
    setup(&mut w, r, s.scene);
    if sections.audit {
        audit(&mut w, r);
    }
    if sections.workspace {
        workspace(&mut w, r, s.ws)?;
    }
    if sections.iso_cube {
        iso_cube(&mut w, r);
    }
    if sections.trajectory {
        trajectory(&mut w, s)?;
    }
    if sections.measured {
        measured(&mut w, r);
    }
    if sections.reproducibility {
        reproducibility(&mut w, r);
    }
    let json = serde_json::to_string(&(&r.title, &r.summary, &r.workspace, &r.iso_cube))
        .map_err(|e| PdfError::Printpdf(e.to_string()))?;
    let info = pdf::DocumentInfo {
        title: format!("{}: {}", r.title.title, r.title.robot),
        author: r.title.author.clone(),
        subject: format!("ISO 9283 style acceptance report of {}", r.title.urdf),
        creator: r.tool.clone(),
        date_epoch_s: r.reproducibility.source_date_epoch,
    };
    let d = &r.template.document;
    let header_left = match (d.id.is_empty(), d.revision.is_empty()) {
        (false, false) => format!("{} rev. {}", d.id, d.revision),
        (false, true) => d.id.clone(),
        _ => format!("{} (no document id)", r.title.title),
    };
    let serial = &r.template.robot.serial_number;
    let header_right = format!(
        "{}{} · {}",
        r.title.robot,
        if serial.is_empty() {
            String::new()
        } else {
            format!(" s/n {serial}")
        },
        r.title.date.as_deref().unwrap_or("undated")
    );
    let footer = format!("{} · {} · {}", r.title.title, r.title.robot, r.tool);
    let pages = w.page_count();
    Ok((
        w.finish((&header_left, &header_right), &footer, info, &json)?,
        pages,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_print_as_written() {
        assert_eq!(threshold_text(0.9995), "0.9995");
        assert_eq!(threshold_text(0.99), "0.99");
        assert_eq!(threshold_text(1.0), "1");
        assert_eq!(threshold_text(0.0), "0");
        assert_eq!(threshold_text(-0.0), "0");
        assert_eq!(threshold_text(0.005), "0.005");
    }
}
