//! How the pages write numbers and states: lengths in mm to 1 µm, points
//! as `x, y, z`, thresholds as the template wrote them, a status in its
//! colour, the TCP in words. Number formatting itself is `crate::units`;
//! what goes on a page is in the section files.

use crate::report::model::{Criterion, Report, Status};
use crate::report::pdf::{self, Cell, GREY, coloured};
use crate::units::fixed;

pub(super) fn status_colour(s: Status) -> pdf::Rgb8 {
    match s {
        Status::NotRun => GREY,
        Status::Pass => pdf::PASS,
        Status::Warn => pdf::WARN,
        Status::Incomplete => pdf::INCOMPLETE,
        Status::Fail => pdf::FAIL,
    }
}

pub(super) fn status_cell(s: Status) -> Cell {
    coloured(s.label(), status_colour(s))
}

pub(super) fn xyz(v: &[f64; 3], decimals: usize) -> String {
    format!(
        "{}, {}, {}",
        fixed(v[0], decimals),
        fixed(v[1], decimals),
        fixed(v[2], decimals)
    )
}

/// A length in m as mm with three decimals (1 µm).
pub(super) fn mm(v: f64) -> String {
    fixed(1e3 * v, 3)
}

pub(super) fn xyz_mm(v: &[f64; 3]) -> String {
    format!("{}, {}, {}", mm(v[0]), mm(v[1]), mm(v[2]))
}

/// A value's decimals by its unit: mm and mrad to 1 µm and 1 µrad, m to
/// 0.1 mm, counts whole, ratios to four decimals.
pub(super) fn decimals(unit: &str) -> usize {
    match unit {
        "count" => 0,
        "mm" | "mrad" => 3,
        _ => 4,
    }
}

/// A threshold as the template wrote it: exact to 1e-6, no trailing
/// zeros ("0.99", "1", not a rounded "1.000" for 0.9995).
pub(super) fn threshold_text(v: f64) -> String {
    let s = fixed(v, 6);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

pub(super) fn value_text(c: &Criterion) -> String {
    c.value
        .map_or("n/a".into(), |v| fixed(v, decimals(&c.unit)))
}

pub(super) fn or_unrecorded(s: &str) -> String {
    if s.is_empty() {
        "not recorded".into()
    } else {
        s.to_string()
    }
}

pub(super) fn dash(s: &str) -> String {
    if s.is_empty() {
        "-".to_string()
    } else {
        s.to_string()
    }
}

pub(super) fn rgb(c: plotters::style::RGBColor) -> pdf::Rgb8 {
    (c.0, c.1, c.2)
}

/// The TCP in words.
pub(super) fn tcp_text(r: &Report) -> String {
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

/// "rad" or "m" for chain coordinate `k`.
pub(super) fn unit_of(r: &Report, k: usize) -> &'static str {
    if r.title.prismatic.get(k).copied().unwrap_or(false) {
        "m"
    } else {
        "rad"
    }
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
