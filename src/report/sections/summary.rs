//! The summary: the overall verdict and one row per criterion with its
//! value, thresholds and status, the robot's criteria apart from the
//! checks of its description. The verdicts themselves are judged in
//! `report/criteria.rs`.

use super::text::{status_cell, status_colour, threshold_text, value_text};
use crate::report::model::{Criterion, Direction, Report, Status};
use crate::report::pdf::{Align, BLACK, Cell, Face, GREY, LEFT, WIDTH, Writer, col};
use crate::report::template::MODEL_CHECKS;

/// The verdict and the criteria table, below the title block.
pub(super) fn summary(w: &mut Writer, r: &Report) {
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
    let (model_checks, robot): (Vec<&Criterion>, Vec<&Criterion>) = r
        .summary
        .iter()
        .partition(|c| MODEL_CHECKS.contains(&c.key.as_str()));
    w.subheading("Acceptance criteria of the robot");
    criteria_table(w, &robot);
    w.subheading("Model checks of the description (URDF) the numbers are computed from");
    criteria_table(w, &model_checks);
    w.paragraph(
        Face::Regular,
        7.5,
        GREY,
        "Overall: FAIL if a covered criterion failed (model checks included), else INCOMPLETE if \
         one did not run, else WARN if one warned, else PASS. \"info\": shown, not covered by \
         this acceptance. Clauses: ISO 9283:1998.",
    );
}

fn criteria_table(w: &mut Writer, criteria: &[&Criterion]) {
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
    let rows: Vec<Vec<Cell>> = criteria
        .iter()
        .map(|c| {
            let bound = |v: f64| {
                let s = threshold_text(v);
                match c.direction {
                    Direction::LowerIsBetter => format!("≤ {s}"),
                    Direction::HigherIsBetter => format!("≥ {s}"),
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
}
