//! The model audit: validate's findings on the URDF and the FK -> IK -> FK
//! round trip.

use crate::report::model::Report;
use crate::report::pdf::{self, Align, BLACK, Cell, Face, GREY, WIDTH, Writer, col, coloured};

/// Findings shown on the page; the rest are in --json.
const MAX_FINDINGS: usize = 40;

pub(super) fn audit(w: &mut Writer, r: &Report) {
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
                    "{} more findings are in the JSON report (audit.findings).",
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
