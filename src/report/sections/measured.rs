//! Measured performance: ISO 9283 pose accuracy (AP) and repeatability
//! (RP) of P1..P5, with the formulas, the sequence check and the
//! orientation errors when measured. The numbers are `report/measure.rs`'s.

use super::text::{mm, xyz_mm};
use crate::report::measure::{ISO_CYCLES, ISO_SEQUENCE};
use crate::report::model::Report;
use crate::report::pdf::{Align, BLACK, Cell, Face, WIDTH, Writer, col};
use crate::units::fixed;

pub(super) fn measured(w: &mut Writer, r: &Report) {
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
             the commanded poses of the test cube (6.8).",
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
    if m.synthetic {
        w.paragraph(
            Face::Bold,
            9.0,
            crate::report::pdf::FAIL,
            "The measurement file says it is synthetic: these numbers are not a measurement of a physical robot.",
        );
    }
    w.paragraph(
        Face::Regular,
        8.5,
        BLACK,
        &if m.provenance.is_empty() {
            "Provenance: not stated in the file (no leading # lines).".to_string()
        } else {
            format!(
                "Provenance, as the file states it: {}",
                m.provenance.join(" ")
            )
        },
    );
    w.paragraph(Face::Regular, 9.0, BLACK, "The formulas:");
    w.y += 2.0;
    for f in [
        "AP = sqrt((xm - xc)² + (ym - yc)² + (zm - zc)²), xm = (1/n) Σ xj (the same for y, z)",
        "RP = lm + 3 S_l, l_j = sqrt((xj - xm)² + (yj - ym)² + (zj - zm)²), lm = (1/n) Σ l_j,",
        "S_l = sqrt(Σ (l_j - lm)² / (n - 1)) (no RP for n = 1)",
    ] {
        w.paragraph(Face::Mono, 7.5, BLACK, f);
    }
    w.y += 4.0;
    let order: Vec<String> = ISO_SEQUENCE.iter().map(|k| format!("P{}", k + 1)).collect();
    w.pairs(
        &[
            (
                "Cycles".into(),
                if m.fewest_cycles >= ISO_CYCLES {
                    format!(
                        "{} in the file, at least {} per pose, as ISO 9283:1998, 6.9 asks",
                        m.cycles_total, m.fewest_cycles
                    )
                } else {
                    format!(
                        "{} in the file, fewest per pose {}: non-conforming, ISO 9283:1998, 6.9 \
                         asks for {ISO_CYCLES}",
                        m.cycles_total, m.fewest_cycles
                    )
                },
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
