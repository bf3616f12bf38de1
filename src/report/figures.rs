//! The report's figures as SVG text (plotters' SVG backend), one function
//! per figure. Sizes are in SVG pixels, which the PDF places 1:1 as points.
//! Text uses the family name `DejaVuSans`, which only the font embedded by
//! `pdf.rs` answers to (a system DejaVu registers as "DejaVu Sans"), so a
//! figure renders the same on every machine.

use plotters::prelude::*;

use nalgebra::Vector2;

use crate::plan::Trajectory;
use crate::workspace::hull::convex_hull_2d;
use crate::workspace::{Point, Projection};

/// The family name of the embedded font (its PostScript name).
pub const FONT: &str = "DejaVuSans";

/// Joint colours, in joint order (repeat past ten); the PDF's legends use
/// the same.
pub const PALETTE: [(u8, u8, u8); 10] = [
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (214, 39, 40),
    (148, 103, 189),
    (140, 86, 75),
    (227, 119, 194),
    (127, 127, 127),
    (188, 189, 34),
    (23, 190, 207),
];

pub fn joint_colour(k: usize) -> RGBColor {
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    RGBColor(r, g, b)
}

const VOXEL: RGBColor = RGBColor(189, 215, 238);
const HULL: RGBColor = RGBColor(8, 69, 148);
const CUBE: RGBColor = RGBColor(203, 24, 29);
const SINGULAR: RGBColor = RGBColor(120, 120, 120);
// Light greys instead of transparency: every translucent element becomes
// its own PDF transparency group (with a copy of the colour profile).
const AXIS: RGBColor = RGBColor(190, 190, 190);
const GRID_LIGHT: RGBColor = RGBColor(240, 240, 240);
const GRID_BOLD: RGBColor = RGBColor(224, 224, 224);

/// A figure that could not be drawn (a plotters error).
#[derive(Debug, Clone, thiserror::Error)]
#[error("drawing the {figure} figure: {message}")]
pub struct FigureError {
    pub figure: String,
    pub message: String,
}

fn fail(figure: &str) -> impl Fn(String) -> FigureError + '_ {
    move |message| FigureError {
        figure: figure.to_string(),
        message,
    }
}

/// A tick label with `decimals` decimals, without "-0.00".
fn tick(v: f64, decimals: usize) -> String {
    super::sections::num(v, decimals)
}

/// The convex outline of 2-D points, counter-clockwise (the crate's one
/// 2-D hull, [`convex_hull_2d`]).
fn outline(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let uv: Vec<Vector2<f64>> = points.map(|(a, b)| Vector2::new(a, b)).collect();
    convex_hull_2d(&uv)
        .into_iter()
        .map(|i| (uv[i].x, uv[i].y))
        .collect()
}

/// Ranges with equal scale on both axes for a plot area of `w` x `h` px,
/// covering `lo`..`hi` with a 5 % border.
fn equal_ranges(lo: (f64, f64), hi: (f64, f64), w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let (cx, cy) = (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1));
    let (sx, sy) = ((hi.0 - lo.0).max(1e-3), (hi.1 - lo.1).max(1e-3));
    let per_px = (sx / w).max(sy / h) * 1.1;
    let (hw, hh) = (0.5 * per_px * w, 0.5 * per_px * h);
    ((cx - hw, cx + hw), (cy - hh, cy + hh))
}

/// What a workspace projection shows besides the voxels.
pub struct ProjectionOverlay<'a> {
    pub hull_vertices: &'a [Point],
    /// Near-singular tip positions (drawn as dots).
    pub singular: &'a [Point],
    /// Cube centre and edge, m, and P1..P5.
    pub cube: Option<(Point, f64, [Point; 5])>,
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// One voxel projection with the hull outline, the base, the near-singular
/// tip positions and the ISO cube. `size`: SVG px.
pub fn projection(
    p: &Projection,
    overlay: &ProjectionOverlay<'_>,
    size: (u32, u32),
) -> Result<String, FigureError> {
    let name = format!("{} projection", p.plane.to_uppercase());
    let f = fail(&name);
    let axes: [usize; 2] = match p.plane {
        "xy" => [0, 1],
        "xz" => [0, 2],
        _ => [1, 2],
    };
    let seen = 3 - axes[0] - axes[1];
    let outline = outline(
        overlay
            .hull_vertices
            .iter()
            .map(|v| (v[axes[0]], v[axes[1]])),
    );
    let mut lo = (0.0f64, 0.0f64);
    let mut hi = (0.0f64, 0.0f64);
    for &(a, b) in &outline {
        lo = (lo.0.min(a), lo.1.min(b));
        hi = (hi.0.max(a), hi.1.max(b));
    }
    let (left, bottom, top, right) = (52u32, 40u32, 24u32, 10u32);
    let plot_w = f64::from(size.0 - left - right);
    let plot_h = f64::from(size.1 - bottom - top);
    let (xr, yr) = equal_ranges(lo, hi, plot_w, plot_h);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| f(e.to_string()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!(
                    "{} (seen along {}), base frame",
                    p.plane.to_uppercase(),
                    AXES[seen]
                ),
                (FONT, 13),
            )
            .margin_right(right)
            .x_label_area_size(bottom)
            .y_label_area_size(left)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(|e| f(e.to_string()))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(format!("{} (m)", AXES[axes[0]]))
            .y_desc(format!("{} (m)", AXES[axes[1]]))
            .label_style((FONT, 10))
            .axis_desc_style((FONT, 11))
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&|v| tick(*v, 1))
            .y_label_formatter(&|v| tick(*v, 1))
            .draw()
            .map_err(|e| f(e.to_string()))?;
        // Runs of occupied cells along the second axis, one rectangle each.
        let mut runs = Vec::new();
        for i in 0..p.size[0] {
            let mut j = 0;
            while j < p.size[1] {
                if p.occupied[i * p.size[1] + j] {
                    let start = j;
                    while j < p.size[1] && p.occupied[i * p.size[1] + j] {
                        j += 1;
                    }
                    let x0 = p.origin_m[0] + i as f64 * p.edge_m;
                    let y0 = p.origin_m[1] + start as f64 * p.edge_m;
                    let y1 = p.origin_m[1] + j as f64 * p.edge_m;
                    runs.push(Rectangle::new(
                        [(x0, y0), (x0 + p.edge_m, y1)],
                        VOXEL.filled(),
                    ));
                } else {
                    j += 1;
                }
            }
        }
        chart.draw_series(runs).map_err(|e| f(e.to_string()))?;
        chart
            .draw_series(
                overlay
                    .singular
                    .iter()
                    .map(|v| Circle::new((v[axes[0]], v[axes[1]]), 1, SINGULAR.filled())),
            )
            .map_err(|e| f(e.to_string()))?;
        let mut closed = outline.clone();
        if let Some(&first) = outline.first() {
            closed.push(first);
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                closed,
                HULL.stroke_width(2),
            )))
            .map_err(|e| f(e.to_string()))?;
        if let Some((centre, edge, points)) = &overlay.cube {
            let h = 0.5 * edge;
            let (a, b) = (centre[axes[0]], centre[axes[1]]);
            let square = vec![
                (a - h, b - h),
                (a + h, b - h),
                (a + h, b + h),
                (a - h, b + h),
                (a - h, b - h),
            ];
            chart
                .draw_series(std::iter::once(PathElement::new(
                    square,
                    CUBE.stroke_width(2),
                )))
                .map_err(|e| f(e.to_string()))?;
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|v| Circle::new((v[axes[0]], v[axes[1]]), 2, CUBE.filled())),
                )
                .map_err(|e| f(e.to_string()))?;
        }
        // The base origin.
        chart
            .draw_series([
                PathElement::new(vec![(xr.0, 0.0), (xr.1, 0.0)], AXIS),
                PathElement::new(vec![(0.0, yr.0), (0.0, yr.1)], AXIS),
            ])
            .map_err(|e| f(e.to_string()))?;
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (0.0, 0.0),
                5,
                BLACK.filled(),
            )))
            .map_err(|e| f(e.to_string()))?;
        root.present().map_err(|e| f(e.to_string()))?;
    }
    Ok(svg)
}

/// Which quantity a time plot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Acceleration,
    Jerk,
    Torque,
}

impl Quantity {
    pub fn title(self) -> &'static str {
        match self {
            Quantity::Position => "joint position",
            Quantity::Velocity => "joint velocity",
            Quantity::Acceleration => "joint acceleration",
            Quantity::Jerk => "joint jerk",
            Quantity::Torque => "joint torque",
        }
    }

    fn axis(self, prismatic: bool) -> &'static str {
        match (self, prismatic) {
            (Quantity::Position, false) => "q (rad)",
            (Quantity::Position, true) => "q (rad; m prismatic)",
            (Quantity::Velocity, false) => "qd (rad/s)",
            (Quantity::Velocity, true) => "qd (rad/s; m/s)",
            (Quantity::Acceleration, false) => "qdd (rad/s²)",
            (Quantity::Acceleration, true) => "qdd (rad/s²; m/s²)",
            (Quantity::Jerk, false) => "qddd (rad/s³)",
            (Quantity::Jerk, true) => "qddd (rad/s³; m/s³)",
            (Quantity::Torque, false) => "tau (N·m)",
            (Quantity::Torque, true) => "tau (N·m; N)",
        }
    }

    fn values(self, s: &crate::plan::Sample) -> &[f64] {
        match self {
            Quantity::Position => &s.q,
            Quantity::Velocity => &s.qd,
            Quantity::Acceleration => &s.qdd,
            Quantity::Jerk => &s.qddd,
            Quantity::Torque => &s.tau,
        }
    }
}

/// Per joint: (lower, upper) limit drawn dashed in the joint's colour.
pub type JointLimits = Vec<Option<(f64, f64)>>;

/// One quantity of every joint against time, limits dashed.
pub fn time_plot(
    trajectory: &Trajectory,
    quantity: Quantity,
    limits: &JointLimits,
    any_prismatic: bool,
    size: (u32, u32),
) -> Result<String, FigureError> {
    let f = fail(quantity.title());
    let t0 = trajectory.samples.first().map_or(0.0, |s| s.t_s);
    let t1 = trajectory
        .samples
        .last()
        .map_or(1.0, |s| s.t_s)
        .max(t0 + 1e-6);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &trajectory.samples {
        for v in quantity.values(s) {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    for (l, u) in limits.iter().flatten() {
        lo = lo.min(*l);
        hi = hi.max(*u);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (-1.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-6);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| f(e.to_string()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("{} against time (dashed: limits)", quantity.title()),
                (FONT, 13),
            )
            .margin_right(12)
            .x_label_area_size(36)
            .y_label_area_size(62)
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
            .map_err(|e| f(e.to_string()))?;
        chart
            .configure_mesh()
            .light_line_style(GRID_LIGHT)
            .bold_line_style(GRID_BOLD)
            .x_desc("t (s)")
            .y_desc(quantity.axis(any_prismatic))
            .label_style((FONT, 10))
            .axis_desc_style((FONT, 11))
            .x_labels(8)
            .y_labels(6)
            .x_label_formatter(&|v| tick(*v, 2))
            .y_label_formatter(&|v| tick(*v, 3))
            .draw()
            .map_err(|e| f(e.to_string()))?;
        for (k, limit) in limits.iter().enumerate() {
            if let Some((l, u)) = limit {
                for v in [*l, *u] {
                    chart
                        .draw_series(DashedLineSeries::new(
                            [(t0, v), (t1, v)],
                            6,
                            4,
                            joint_colour(k).stroke_width(1),
                        ))
                        .map_err(|e| f(e.to_string()))?;
                }
            }
        }
        for k in 0..trajectory.joints.len() {
            chart
                .draw_series(LineSeries::new(
                    trajectory
                        .samples
                        .iter()
                        .filter_map(|s| quantity.values(s).get(k).map(|v| (s.t_s, *v))),
                    joint_colour(k).stroke_width(2),
                ))
                .map_err(|e| f(e.to_string()))?;
        }
        root.present().map_err(|e| f(e.to_string()))?;
    }
    Ok(svg)
}

/// The tip path in one plane ("xy" or "xz"), high-risk spans in red.
pub fn tip_path(
    trajectory: &Trajectory,
    plane: &str,
    risk_spans: &[(f64, f64)],
    size: (u32, u32),
) -> Result<String, FigureError> {
    let name = format!("tip path {}", plane.to_uppercase());
    let f = fail(&name);
    let axes: [usize; 2] = if plane == "xy" { [0, 1] } else { [0, 2] };
    let points: Vec<(f64, f64)> = trajectory
        .samples
        .iter()
        .map(|s| (s.tip_xyz_m[axes[0]], s.tip_xyz_m[axes[1]]))
        .collect();
    let mut lo = (0.0f64, 0.0f64);
    let mut hi = (0.0f64, 0.0f64);
    for &(a, b) in &points {
        lo = (lo.0.min(a), lo.1.min(b));
        hi = (hi.0.max(a), hi.1.max(b));
    }
    let (left, bottom, top, right) = (52u32, 40u32, 24u32, 10u32);
    let (xr, yr) = equal_ranges(
        lo,
        hi,
        f64::from(size.0 - left - right),
        f64::from(size.1 - bottom - top),
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| f(e.to_string()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                format!("tip path {}, base frame", plane.to_uppercase()),
                (FONT, 13),
            )
            .margin_right(right)
            .x_label_area_size(bottom)
            .y_label_area_size(left)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(|e| f(e.to_string()))?;
        chart
            .configure_mesh()
            .light_line_style(GRID_LIGHT)
            .bold_line_style(GRID_BOLD)
            .x_desc(format!("{} (m)", AXES[axes[0]]))
            .y_desc(format!("{} (m)", AXES[axes[1]]))
            .label_style((FONT, 10))
            .axis_desc_style((FONT, 11))
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&|v| tick(*v, 2))
            .y_label_formatter(&|v| tick(*v, 2))
            .draw()
            .map_err(|e| f(e.to_string()))?;
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                HULL.stroke_width(2),
            ))
            .map_err(|e| f(e.to_string()))?;
        for &(a, b) in risk_spans {
            chart
                .draw_series(LineSeries::new(
                    trajectory
                        .samples
                        .iter()
                        .filter(|s| s.t_s >= a && s.t_s <= b)
                        .map(|s| (s.tip_xyz_m[axes[0]], s.tip_xyz_m[axes[1]])),
                    CUBE.stroke_width(3),
                ))
                .map_err(|e| f(e.to_string()))?;
        }
        if let (Some(&first), Some(&last)) = (points.first(), points.last()) {
            chart
                .draw_series([
                    Circle::new(first, 4, GREEN.filled()),
                    Circle::new(last, 4, BLACK.filled()),
                ])
                .map_err(|e| f(e.to_string()))?;
        }
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (0.0, 0.0),
                5,
                BLACK.filled(),
            )))
            .map_err(|e| f(e.to_string()))?;
        root.present().map_err(|e| f(e.to_string()))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outline_keeps_the_corners_only() {
        let h = outline(
            [
                (0.0, 0.0),
                (1.0, 0.0),
                (0.5, 0.5),
                (1.0, 1.0),
                (0.0, 1.0),
                (0.5, 0.0),
            ]
            .into_iter(),
        );
        assert_eq!(h, vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    }
}
