//! The ISO 9283 test cube: its placement and search, P1..P5 with their IK
//! errors and margins, and the joint values of the one IK branch.

use super::text::{mm, unit_of, xyz, xyz_mm};
use crate::report::model::Report;
use crate::report::pdf::{self, Align, BLACK, Cell, Face, GREY, WIDTH, Writer, col, coloured};
use crate::units::fixed;

pub(super) fn iso_cube(w: &mut Writer, r: &Report) {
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
                "{} workspace samples at seed {} (fixed: the cube does not move with the workspace seed); lattice step {} mm, {} points inside the hull and above the mounting plane tested, {} reached",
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
        if c.payload_kg > 0.0 {
            format!(
                "{} kg at {} mm in the {} frame",
                fixed(c.payload_kg, 3),
                xyz_mm(&c.payload_com_m),
                r.title.tip_link
            )
        } else {
            "none (tested unloaded)".into()
        },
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
                match (p.reached, &p.collision) {
                    (true, _) => Cell::from("yes"),
                    (false, Some(_)) => coloured("no: collides", pdf::FAIL),
                    (false, None) => coloured("no", pdf::FAIL),
                },
                match (p.ik_position_error_m, p.ik_rotation_error_rad) {
                    (Some(e), Some(r)) => format!("{} / {}", fixed(1e6 * e, 3), fixed(1e6 * r, 3)),
                    _ => "-".into(),
                }
                .into(),
                p.min_singular_value
                    .map_or("-".into(), |s| fixed(s, 4))
                    .into(),
                match (&p.joint_limit_margin, &p.joint_limit_joint) {
                    (Some(m), Some(j)) => format!("{m:.3} ({j})"),
                    _ if !p.reached => "-".into(),
                    _ => "n/a".into(),
                }
                .into(),
                match (&p.gravity_torque_ratio, &p.gravity_torque_joint) {
                    (Some(m), Some(j)) => format!("{m:.3} ({j})"),
                    _ if !p.reached => "-".into(),
                    _ => "n/a (no effort limits)".into(),
                }
                .into(),
            ]
        })
        .collect();
    w.table(&columns, &rows, 8.0);
    for p in c.poses.iter().filter(|p| p.collision.is_some()) {
        w.paragraph(
            Face::Regular,
            8.5,
            pdf::FAIL,
            &format!(
                "{}: its IK solution on the branch is in collision ({}), so the pose is not reached.",
                p.name,
                p.collision.as_deref().unwrap_or_default()
            ),
        );
    }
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
            row.extend(
                c.poses
                    .iter()
                    .map(|p| Cell::from(p.q.as_ref().map_or("-".into(), |q| fixed(q[k], 4)))),
            );
            row
        })
        .collect();
    w.table(&columns, &rows, 8.0);
    let change: Vec<String> = c
        .poses
        .iter()
        .skip(1)
        .map(|p| {
            let change = p.joint_change_from_p1.map_or("-".into(), |c| fixed(c, 3));
            format!("{} {change}", p.name)
        })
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
