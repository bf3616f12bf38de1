//! What goes on each page: the title block and summary, the model audit,
//! the workspace, the ISO cube, the trajectory, measured performance and
//! the reproducibility block, in that order.

use nalgebra::Vector3;

use super::figures::{self, ProjectionOverlay, Quantity};
use super::model::{Criterion, Report, Status};
use super::pdf::{
    self, Align, BLACK, Cell, Face, GREY, LEFT, PdfError, WIDTH, Writer, col, coloured,
};
use super::{PlanInput, ReportError};
use crate::kinematics::Chain;
use crate::model::Model;
use crate::workspace::{Point, Workspace};

fn status_cell(s: Status) -> Cell {
    coloured(
        s.label(),
        match s {
            Status::NotRun => GREY,
            Status::Pass => pdf::PASS,
            Status::Warn => pdf::WARN,
            Status::Fail => pdf::FAIL,
        },
    )
}

/// `v` with `decimals` decimals; a value that rounds to zero prints
/// without a minus sign.
pub fn num(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

fn xyz(v: &[f64; 3], decimals: usize) -> String {
    format!(
        "{}, {}, {}",
        num(v[0], decimals),
        num(v[1], decimals),
        num(v[2], decimals)
    )
}

fn value_text(c: &Criterion) -> String {
    match c.value {
        None => "n/a".into(),
        Some(v) if c.unit == "count" => format!("{v:.0}"),
        Some(v) => num(v, 4),
    }
}

fn rgb(c: plotters::style::RGBColor) -> pdf::Rgb8 {
    (c.0, c.1, c.2)
}

fn title_and_summary(w: &mut Writer, r: &Report) {
    let t = &r.title;
    w.new_page();
    w.y += 14.0;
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
        "ISO 9283 style acceptance report of a robot description (URDF)",
    );
    w.y += 22.0;
    let dash = |s: &str| {
        if s.is_empty() {
            "-".to_string()
        } else {
            s.to_string()
        }
    };
    w.pairs(
        &[
            ("Robot".into(), t.robot.clone()),
            ("URDF file".into(), t.urdf.clone()),
            ("URDF SHA-256".into(), t.urdf_sha256.clone()),
            (
                "Chain".into(),
                format!(
                    "{} -> {} ({} coordinates: {})",
                    t.base_link,
                    t.tip_link,
                    t.joints.len(),
                    t.joints.join(", ")
                ),
            ),
            ("Customer".into(), dash(&t.customer)),
            ("Project".into(), dash(&t.project)),
            ("Author".into(), dash(&t.author)),
            ("Organisation".into(), dash(&t.organisation)),
            (
                "Date".into(),
                t.date.clone().unwrap_or_else(|| {
                    "undated (SOURCE_DATE_EPOCH unset, no template date)".into()
                }),
            ),
            ("Tool".into(), r.tool.clone()),
        ],
        95.0,
    );
    w.heading("Summary", false);
    let y = w.y;
    w.text_at(LEFT, y, Face::Bold, 12.0, BLACK, "Overall:");
    let cell = status_cell(r.overall);
    w.text_at(LEFT + 55.0, y, Face::Bold, 12.0, cell.colour, &cell.text);
    w.y += 18.0;
    let columns = [
        col("Criterion", 100.0, Align::Left),
        col("Value", 48.0, Align::Right),
        col("Unit", 62.0, Align::Left),
        col("Pass", 48.0, Align::Right),
        col("Warn", 48.0, Align::Right),
        col("Status", 56.0, Align::Left),
        col("Note", 148.0, Align::Left),
    ];
    let rows: Vec<Vec<Cell>> = r
        .summary
        .iter()
        .map(|c| {
            let bound = |v: f64| {
                let s = if c.unit == "count" {
                    format!("{v:.0}")
                } else {
                    num(v, 3)
                };
                match c.direction {
                    super::Direction::LowerIsBetter => format!("≤ {s}"),
                    super::Direction::HigherIsBetter => format!("≥ {s}"),
                }
            };
            vec![
                c.name.as_str().into(),
                value_text(c).into(),
                c.unit.as_str().into(),
                bound(c.pass).into(),
                bound(c.warn).into(),
                status_cell(c.status),
                c.note.as_str().into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.5);
    w.paragraph(
        Face::Regular,
        8.5,
        GREY,
        "PASS within the pass threshold, WARN within the warn threshold, FAIL beyond it; NOT RUN \
         when the input it needs was not given (it does not fail the report). Thresholds come from \
         the template; docs/report.md defines every criterion.",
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
            col("Message", 220.0, Align::Left),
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
            "{} configurations sampled uniformly in the joint ranges (seed {}); tip positions in the \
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
            "      area {:.5} m², occupied {:.5} m³",
            c.hull_area_m2, c.occupied_volume_m3
        );
        w.text_at(x, y, Face::Regular, 8.5, GREY, &line);
        y += 14.0;
    }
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
            "Voxels".into(),
            format!(
                "{} occupied, {:.4} m³; projected areas XY {:.4}, XZ {:.4}, YZ {:.4} m²",
                n.occupied_voxels,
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
                "{:.2} % below {} ({} configurations); tip centroid {} m, box {} .. {} m, median distance from the base z axis {:.3} m",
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
        "The largest axis-aligned cube found inside the workspace hull whose lattice points are all \
         reached by IK with the tool at one fixed orientation (ISO 9283:1998 clause 6.2). P1 is its \
         centre; P2..P5 lie on the diagonals of the plane C1-C2-C7-C8 at 10 % of the diagonal from \
         the corners. Positions in the base frame.",
    );
    w.y += 2.0;
    let [qx, qy, qz, qw] = c.orientation_quat_xyzw;
    let mut rows = vec![
        (
            "Tool orientation".into(),
            format!(
                "rpy {} rad (quaternion xyzw {:.4}, {:.4}, {:.4}, {:.4}), base frame",
                xyz(&c.orientation_rpy_rad, 4),
                qx,
                qy,
                qz,
                qw
            ),
        ),
        (
            "Lattice".into(),
            format!(
                "step {:.4} m; {} points inside the hull tested, {} reached at the orientation",
                c.lattice_step_m, c.lattice_tested, c.lattice_reached
            ),
        ),
    ];
    match (c.centre_m, c.edge_m) {
        (Some(centre), Some(edge)) => {
            rows.push(("Centre".into(), format!("{} m", xyz(&centre, 4))));
            rows.push((
                "Edge".into(),
                format!("{edge:.4} m (diagonal {:.4} m)", edge * 3f64.sqrt()),
            ));
        }
        _ => rows.push((
            "Cube".into(),
            "none: no two adjacent lattice points are reached at this orientation".into(),
        )),
    }
    rows.push((
        "Rated payload".into(),
        format!(
            "{} kg at {} m in the {} frame",
            c.payload_kg,
            xyz(&c.payload_com_m, 3),
            r.title.tip_link
        ),
    ));
    w.pairs(&rows, 95.0);
    if c.poses.is_empty() {
        return;
    }
    w.subheading("Poses");
    let columns = [
        col("Pose", 30.0, Align::Left),
        col("Position x, y, z (m)", 120.0, Align::Left),
        col("IK error (m / rad)", 82.0, Align::Left),
        col("σmin of J", 50.0, Align::Right),
        col("Joint-limit margin (of range)", 114.0, Align::Left),
        col("Gravity |tau|/effort", 114.0, Align::Left),
    ];
    let rows: Vec<Vec<Cell>> = c
        .poses
        .iter()
        .map(|p| {
            vec![
                p.name.as_str().into(),
                xyz(&p.position_m, 4).into(),
                format!(
                    "{:.1e} / {:.1e}",
                    p.ik_position_error_m, p.ik_rotation_error_rad
                )
                .into(),
                num(p.min_singular_value, 4).into(),
                match (&p.joint_limit_margin, &p.joint_limit_joint) {
                    (Some(m), Some(j)) => format!("{m:.3} ({j})"),
                    _ => "n/a".into(),
                }
                .into(),
                match (&p.gravity_torque_ratio, &p.gravity_torque_joint) {
                    (Some(m), Some(j)) => format!("{m:.3} ({j})"),
                    _ => "n/a (no effort limits)".into(),
                }
                .into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.5);
    w.subheading("IK solutions (rad; m for prismatic joints)");
    let n = r.title.joints.len();
    let jw = (WIDTH - 30.0) / n.max(1) as f32;
    let mut columns = vec![col("Pose", 30.0, Align::Left)];
    columns.extend(r.title.joints.iter().map(|j| col(j, jw, Align::Right)));
    let rows: Vec<Vec<Cell>> = c
        .poses
        .iter()
        .map(|p| {
            let mut row: Vec<Cell> = vec![p.name.as_str().into()];
            row.extend(p.q.iter().map(|v| Cell::from(num(*v, 4))));
            row
        })
        .collect();
    w.table(&columns, &rows, 8.0);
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

fn trajectory(
    w: &mut Writer,
    r: &Report,
    model: &Model,
    chain: &Chain,
    plan: &PlanInput,
) -> Result<(), ReportError> {
    if plan.summary.is_none() && plan.trajectory.is_none() {
        return Ok(());
    }
    w.heading("Trajectory", true);
    if let Some(t) = &r.trajectory {
        let closest =
            t.min_distance
                .as_ref()
                .map_or("n/a (no collision geometry)".to_string(), |c| {
                    format!(
                        "{:.4} m between {} and {} at t = {:.3} s",
                        c.distance_m, c.a, c.b, c.t_s
                    )
                });
        w.pairs(
            &[
                ("Plan".into(), format!("{} ({} waypoints)", t.source, t.waypoints)),
                ("Duration".into(), format!("{:.3} s, sampled every {:.4} s", t.duration_s, t.dt_s)),
                (
                    "Takt".into(),
                    match (t.takt_target_s, t.takt_margin) {
                        (Some(target), Some(m)) => format!("target {target:.3} s, margin {:.1} %", 100.0 * m),
                        _ => "no takt target".into(),
                    },
                ),
                (
                    "Constraint satisfaction".into(),
                    match t.constraint_satisfaction_rate {
                        Some(v) => format!(
                            "{:.2} % of samples with the tip inside {}",
                            100.0 * v,
                            t.workspace_region.as_deref().unwrap_or("the workspace")
                        ),
                        None => "n/a (no workspace region checked)".into(),
                    },
                ),
                ("Minimum distance".into(), closest),
                (
                    "Collision risk index".into(),
                    format!(
                        "{:.4} s/mm (sum of dt/d over samples closer than {:.3} m); safety margin {:.3} m",
                        t.cri_s_per_mm, t.cri_distance_m, t.safety_margin_m
                    ),
                ),
                ("Violations".into(), format!("{} constraint violations in the final trajectory", t.violations)),
            ],
            110.0,
        );
    }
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
        let torque = joint_limits(model, &traj.joints, |k| {
            margin(k).and_then(|m| m.effort_limit.map(|e| (-e, e)))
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
                "{} samples from {source}; solid: the joint's value, dashed: its limits.",
                traj.samples.len()
            ),
        );
        let size = (510u32, 140u32);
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
            w.room(146.0);
            w.figure(
                &figures::time_plot(traj, q, limits, any_prismatic, size)?,
                LEFT,
                510.0,
                WIDTH,
            )?;
            w.y += 146.0;
        }
        w.y += 4.0;
        legend(w, &traj.joints);
        w.room(250.0);
        let spans: Vec<(f64, f64)> = r
            .trajectory
            .as_ref()
            .map(|t| {
                t.high_risk_spans
                    .iter()
                    .map(|s| (s.start_s, s.end_s))
                    .collect()
            })
            .unwrap_or_default();
        let top = w.y;
        w.figure(
            &figures::tip_path(traj, "xy", &spans, (250, 235))?,
            LEFT,
            250.0,
            250.0,
        )?;
        w.figure(
            &figures::tip_path(traj, "xz", &spans, (250, 235))?,
            LEFT + WIDTH - 250.0,
            250.0,
            250.0,
        )?;
        w.y = top + 250.0;
        w.paragraph(
            Face::Regular,
            8.5,
            GREY,
            "Tip path in the base frame: green dot start, black dot end, red: high-risk spans, triangle: base origin.",
        );
    }
    if let Some(t) = &r.trajectory {
        w.subheading("Joint margins (peak over the trajectory)");
        let jerk = t.joint_margins.iter().any(|m| m.max_abs_jerk.is_some());
        let columns = if jerk {
            vec![
                col("Joint", 62.0, Align::Left),
                col("max |qd| / limit (rad/s or m/s)", 96.0, Align::Right),
                col("max |qdd| / limit (rad/s² or m/s²)", 112.0, Align::Right),
                col("max |qddd| / limit (rad/s³ or m/s³)", 98.0, Align::Right),
                col("max |tau| / effort (N·m or N)", 82.0, Align::Right),
                col("Binding", 60.0, Align::Left),
            ]
        } else {
            vec![
                col("Joint", 88.0, Align::Left),
                col("max |qd| / limit (rad/s or m/s)", 120.0, Align::Right),
                col("max |qdd| / limit (rad/s² or m/s²)", 120.0, Align::Right),
                col("max |tau| / effort (N·m or N)", 120.0, Align::Right),
                col("Binding", 62.0, Align::Left),
            ]
        };
        let rows: Vec<Vec<Cell>> = t
            .joint_margins
            .iter()
            .map(|m| {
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
                    match (m.effort_limit, m.torque_ratio) {
                        (Some(e), Some(r)) => format!("{:.2} / {e:.2} = {r:.3}", m.max_abs_torque),
                        _ => format!("{:.2} / none", m.max_abs_torque),
                    }
                    .into(),
                );
                row.push(format!("{:?}", m.binding).to_lowercase().into());
                row
            })
            .collect();
        w.table(&columns, &rows, 8.0);
        w.subheading("High-risk spans (distance below 5 mm for more than 0.1 s)");
        if t.high_risk_spans.is_empty() {
            w.paragraph(Face::Regular, 9.0, BLACK, "None.");
        } else {
            let columns = [
                col("Start (s)", 60.0, Align::Right),
                col("End (s)", 60.0, Align::Right),
                col("Min distance (m)", 90.0, Align::Right),
                col("Pair", 300.0, Align::Left),
            ];
            let rows: Vec<Vec<Cell>> = t
                .high_risk_spans
                .iter()
                .map(|s| {
                    vec![
                        num(s.start_s, 3).into(),
                        num(s.end_s, 3).into(),
                        num(s.min_distance_m, 4).into(),
                        format!("{} / {}", s.a, s.b).into(),
                    ]
                })
                .collect();
            w.table(&columns, &rows, 8.5);
        }
    }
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
    w.y += 16.0;
}

fn measured(w: &mut Writer, r: &Report) {
    let Some(m) = &r.measured else {
        return;
    };
    w.heading("Measured performance", true);
    w.paragraph(
        Face::Regular,
        9.0,
        BLACK,
        &format!(
            "Pose accuracy AP and pose repeatability RP of P1..P5 from {} (positions in the base frame), \
             against the commanded poses from forward kinematics of the IK solutions. The formulas follow \
             ISO 9283:1998 clauses 7 and 8 (7.2.1 pose accuracy, 7.2.2 pose repeatability):",
            m.source
        ),
    );
    w.y += 2.0;
    for f in [
        "AP = sqrt((xm - xc)² + (ym - yc)² + (zm - zc)²), with xm = (1/n) Σ xj the mean of the n measured x (same for y, z)",
        "RP = lm + 3 S_l, with l_j = sqrt((xj - xm)² + (yj - ym)² + (zj - zm)²) the distance of measurement j from the barycentre,",
        "lm = (1/n) Σ l_j and S_l = sqrt(Σ (l_j - lm)² / (n - 1)) the sample standard deviation",
    ] {
        w.paragraph(Face::Mono, 8.0, BLACK, f);
    }
    w.y += 4.0;
    let columns = [
        col("Pose", 30.0, Align::Left),
        col("n", 24.0, Align::Right),
        col("Commanded x, y, z (m)", 118.0, Align::Left),
        col("APx, APy, APz (mm)", 118.0, Align::Left),
        col("AP (mm)", 50.0, Align::Right),
        col("lm (mm)", 50.0, Align::Right),
        col("S_l (mm)", 50.0, Align::Right),
        col("RP (mm)", 70.0, Align::Right),
    ];
    let mm = |v: f64| num(1e3 * v, 4);
    let rows: Vec<Vec<Cell>> = m
        .poses
        .iter()
        .map(|p| {
            vec![
                p.pose.as_str().into(),
                p.cycles.to_string().into(),
                xyz(&p.commanded_m, 4).into(),
                format!(
                    "{}, {}, {}",
                    mm(p.ap_xyz_m[0]),
                    mm(p.ap_xyz_m[1]),
                    mm(p.ap_xyz_m[2])
                )
                .into(),
                mm(p.ap_m).into(),
                mm(p.l_mean_m).into(),
                mm(p.s_l_m).into(),
                mm(p.rp_m).into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.5);
    if m.poses.iter().any(|p| p.ap_abc_rad.is_some()) {
        w.subheading("Orientation (rotation error about base x, y, z: a, b, c)");
        let columns = [
            col("Pose", 40.0, Align::Left),
            col("APa, APb, APc (mrad)", 235.0, Align::Left),
            col("RPa, RPb, RPc = 3 S (mrad)", 235.0, Align::Left),
        ];
        let rows: Vec<Vec<Cell>> = m
            .poses
            .iter()
            .filter_map(|p| {
                let (a, rp) = (p.ap_abc_rad?, p.rp_abc_rad?);
                let mr = |v: [f64; 3]| {
                    format!("{:.3}, {:.3}, {:.3}", 1e3 * v[0], 1e3 * v[1], 1e3 * v[2])
                };
                Some(vec![p.pose.as_str().into(), mr(a).into(), mr(rp).into()])
            })
            .collect();
        w.table(&columns, &rows, 8.5);
    }
}

fn reproducibility(w: &mut Writer, r: &Report) {
    let p = &r.reproducibility;
    w.heading("Reproducibility", true);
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
                    "{} lattice cells along the longest side, at most {} IK restarts per point, seed {}",
                    p.cube_lattice_cells, p.ik_max_restarts, p.workspace_seed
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
        col("Criterion", 160.0, Align::Left),
        col("Unit", 100.0, Align::Left),
        col("Better", 90.0, Align::Left),
        col("Pass", 80.0, Align::Right),
        col("Warn", 80.0, Align::Right),
    ];
    let rows: Vec<Vec<Cell>> = r
        .summary
        .iter()
        .map(|c| {
            vec![
                c.name.as_str().into(),
                c.unit.as_str().into(),
                match c.direction {
                    super::Direction::LowerIsBetter => "lower",
                    super::Direction::HigherIsBetter => "higher",
                }
                .into(),
                num(c.pass, 4).into(),
                num(c.warn, 4).into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.5);
    w.subheading("Input files (SHA-256)");
    let columns = [
        col("Role", 75.0, Align::Left),
        col("Path", 140.0, Align::Left),
        col("SHA-256", 295.0, Align::Left),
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
    w.table(&columns, &rows, 7.5);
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
pub fn render(
    r: &Report,
    ws: &Workspace,
    model: &Model,
    chain: &Chain,
    plan: &PlanInput,
) -> Result<(Vec<u8>, usize), ReportError> {
    let mut w = Writer::new()?;
    let s = &r.template.sections;
    title_and_summary(&mut w, r);
    if s.audit {
        audit(&mut w, r);
    }
    if s.workspace {
        workspace(&mut w, r, ws)?;
    }
    if s.iso_cube {
        iso_cube(&mut w, r);
    }
    if s.trajectory {
        trajectory(&mut w, r, model, chain, plan)?;
    }
    if s.measured {
        measured(&mut w, r);
    }
    if s.reproducibility {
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
    let footer = format!("{} · {} · {}", r.title.title, r.title.robot, r.tool);
    let pages = w.page_count();
    Ok((w.finish(&footer, info, &json)?, pages))
}
