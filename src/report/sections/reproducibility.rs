//! The reproducibility block: tool version, platform, seeds and sample
//! counts, the command line, the thresholds, every input file's SHA-256
//! and, when the template asks, the step times.

use super::text::threshold_text;
use crate::report::model::{Direction, Report};
use crate::report::pdf::{Align, BLACK, Cell, Face, WIDTH, Writer, col};

pub(super) fn reproducibility(w: &mut Writer, r: &Report) {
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
                "Report date".into(),
                match (&r.title.date, r.template.date.is_empty(), p.source_date_epoch) {
                    (None, _, _) => "none: undated (a draft)".into(),
                    (Some(d), false, _) => format!("{d}, as the template gives it"),
                    (Some(d), true, Some(t)) => format!(
                        "{d}, fixed for this run by the environment (Unix time {t} s): the same date gives the same bytes"
                    ),
                    (Some(d), true, None) => d.clone(),
                },
            ),
        ],
        110.0,
    );
    w.subheading("Command line");
    w.pairs(&[("Run in".into(), p.working_directory.clone())], 110.0);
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
                    Direction::LowerIsBetter => "lower",
                    Direction::HigherIsBetter => "higher",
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
                "validate {:.1} ms, workspace {:.1} ms, ISO cube {:.1} ms (the rendering time is in the JSON report only)",
                t.validate_ms, t.workspace_ms, t.iso_cube_ms
            ),
        );
    }
}
