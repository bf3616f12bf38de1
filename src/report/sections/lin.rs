//! The lin segments: how far the TCP leaves the straight line of each
//! `lin` motion, as a figure and a table.

use super::Scene;
use super::text::{mm, rgb};
use crate::report::ReportError;
use crate::report::figures;
use crate::report::motion;
use crate::report::pdf::{Align, Cell, Face, GREY, LEFT, WIDTH, Writer, col, coloured};
use crate::units::fixed;

/// Most `lin` segments drawn (the table lists every one).
const MAX_LIN_PLOTS: usize = 10;

pub(super) fn lin_segments(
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
    w.room(156.0 + 30.0 + 12.0 * t.lin_segments.len().min(12) as f32);
    w.figure(
        &figures::lin_deviation(&drawn, (510, 140))?,
        LEFT,
        510.0,
        WIDTH,
    )?;
    // Below the figure's axis labels, clear of the table's header.
    w.y += 140.0 + 16.0;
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
