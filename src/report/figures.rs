//! The report's figures as SVG text (plotters' SVG backend), one function
//! per figure. Sizes are in SVG pixels, which the PDF places 1:1 as points.
//! Text uses the family name `DejaVuSans`, which only the font embedded by
//! `pdf.rs` answers to (a system DejaVu registers as "DejaVu Sans"), so a
//! figure renders the same on every machine.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use nalgebra::Vector2;

use crate::plan::Trajectory;
use crate::workspace::hull::convex_hull_2d;
use crate::workspace::{Point, Projection};

/// The family name of the embedded font (its PostScript name).
pub(super) const FONT: &str = "DejaVuSans";

/// Joint colours, in joint order (repeat past ten); the PDF's legends use
/// the same.
pub(super) const PALETTE: [(u8, u8, u8); 10] = [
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

/// The line colour of chain coordinate `k` (a 10-colour cycle).
pub(super) fn joint_colour(k: usize) -> RGBColor {
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    RGBColor(r, g, b)
}

const VOXEL: RGBColor = RGBColor(189, 215, 238);
const HULL: RGBColor = RGBColor(8, 69, 148);
const CUBE: RGBColor = RGBColor(203, 24, 29);
const SINGULAR: RGBColor = RGBColor(120, 120, 120);
const TCP_PATH: RGBColor = RGBColor(31, 119, 180);
// Light greys instead of transparency: every translucent element becomes
// its own PDF transparency group (with a copy of the colour profile).
const AXIS: RGBColor = RGBColor(190, 190, 190);
const GRID_LIGHT: RGBColor = RGBColor(240, 240, 240);
const GRID_BOLD: RGBColor = RGBColor(224, 224, 224);

/// A figure that could not be drawn (a plotters error).
#[derive(Debug, Clone, thiserror::Error)]
#[error("drawing the {figure} figure: {message}")]
pub struct FigureError {
    /// Which figure.
    pub figure: String,
    /// plotters' error, formatted.
    pub message: String,
}

/// A plotters result as a figure's result: its error named by the figure.
trait Drawn<T> {
    fn drawn(self, figure: &str) -> Result<T, FigureError>;
}

impl<T, E: std::fmt::Display> Drawn<T> for Result<T, E> {
    fn drawn(self, figure: &str) -> Result<T, FigureError> {
        self.map_err(|e| FigureError {
            figure: figure.to_string(),
            message: e.to_string(),
        })
    }
}

/// A drawing area of an SVG figure.
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A chart with linear axes on an SVG figure.
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The SVG text of a figure of `size` px: a white canvas that `draw`
/// draws on.
fn svg(
    figure: &str,
    size: (u32, u32),
    draw: impl FnOnce(&Area<'_>) -> Result<(), FigureError>,
) -> Result<String, FigureError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).drawn(figure)?;
        draw(&root)?;
        root.present().drawn(figure)?;
    }
    Ok(svg)
}

/// How a chart is framed: its caption, the room around the plot and its
/// two labelled axes.
struct Frame {
    caption: String,
    caption_size: u32,
    /// Room for the x labels below the plot and the y labels left of it,
    /// px.
    label_areas: (u32, u32),
    margin_right: u32,
    /// The x and y ranges, in the plotted units.
    x: (f64, f64),
    y: (f64, f64),
    x_desc: String,
    y_desc: String,
    /// At most this many labels on the x and the y axis...
    labels: (usize, usize),
    /// ...printed with these decimals.
    decimals: (usize, usize),
    /// Light grid lines (plots against time or path) or none (views in a
    /// plane, where a grid would hide the voxels).
    grid: bool,
}

/// The one way every figure sets up a chart: the caption, label areas and
/// axes of `frame` on `area`, in the embedded font.
fn chart<'a, 'b>(
    area: &'a Area<'b>,
    frame: &Frame,
    figure: &str,
) -> Result<Chart<'a, 'b>, FigureError> {
    let mut chart = ChartBuilder::on(area)
        .caption(&frame.caption, (FONT, frame.caption_size))
        .margin_right(frame.margin_right)
        .x_label_area_size(frame.label_areas.0)
        .y_label_area_size(frame.label_areas.1)
        .build_cartesian_2d(frame.x.0..frame.x.1, frame.y.0..frame.y.1)
        .drawn(figure)?;
    let (x_decimals, y_decimals) = frame.decimals;
    let x_label = |v: &f64| tick(*v, x_decimals);
    let y_label = |v: &f64| tick(*v, y_decimals);
    let mut mesh = chart.configure_mesh();
    if frame.grid {
        mesh.light_line_style(GRID_LIGHT).bold_line_style(GRID_BOLD);
    } else {
        mesh.disable_mesh();
    }
    mesh.x_desc(frame.x_desc.as_str())
        .y_desc(frame.y_desc.as_str())
        .label_style((FONT, 10))
        .axis_desc_style((FONT, 11))
        .x_labels(frame.labels.0)
        .y_labels(frame.labels.1)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .draw()
        .drawn(figure)?;
    Ok(chart)
}

/// `points` closed: the first point again at the end.
fn closed(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut closed = points.to_vec();
    if let Some(&first) = points.first() {
        closed.push(first);
    }
    closed
}

/// A tick label with `decimals` decimals, without "-0.00".
fn tick(v: f64, decimals: usize) -> String {
    crate::units::fixed(v, decimals)
}

/// Decimals that print exactly the ticks plotters labels on the axis
/// `lo..hi` with at most `labels` labels (its own key points, multiples of
/// 1, 2 or 5 times a power of ten): "-100", not "-100.000"; "0.5", not "1".
fn tick_decimals(lo: f64, hi: f64, labels: usize) -> usize {
    let ticks = RangedCoordf64::from(lo..hi).key_points(BoldPoints(labels));
    (0..6)
        .find(|&d| {
            let unit = 10f64.powi(-(d as i32));
            ticks
                .iter()
                .all(|v| (v / unit - (v / unit).round()).abs() < 1e-6)
        })
        .unwrap_or(6)
}

/// The convex outline of 2-D points, counter-clockwise (the crate's one
/// 2-D hull, [`convex_hull_2d`]).
pub(super) fn outline(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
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
pub(super) struct ProjectionOverlay<'a> {
    /// Convex hull vertices, base frame, m.
    pub hull_vertices: &'a [Point],
    /// Near-singular tip positions (drawn as dots).
    pub singular: &'a [Point],
    /// Cube centre and edge, m, and P1..P5.
    pub cube: Option<(Point, f64, [Point; 5])>,
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// One voxel projection with the hull outline, the base, the near-singular
/// tip positions and the ISO cube. `size`: SVG px.
pub(super) fn projection(
    p: &Projection,
    overlay: &ProjectionOverlay<'_>,
    size: (u32, u32),
) -> Result<String, FigureError> {
    let name = format!("{} projection", p.plane.to_uppercase());
    let figure = name.as_str();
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
    let frame = Frame {
        caption: format!(
            "{} (seen along {}), base frame",
            p.plane.to_uppercase(),
            AXES[seen]
        ),
        caption_size: 13,
        label_areas: (bottom, left),
        margin_right: right,
        x: xr,
        y: yr,
        x_desc: format!("{} (m)", AXES[axes[0]]),
        y_desc: format!("{} (m)", AXES[axes[1]]),
        labels: (6, 6),
        decimals: (tick_decimals(xr.0, xr.1, 6), tick_decimals(yr.0, yr.1, 6)),
        grid: false,
    };
    svg(figure, size, |root| {
        let mut chart = chart(root, &frame, figure)?;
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
        chart.draw_series(runs).drawn(figure)?;
        chart
            .draw_series(
                overlay
                    .singular
                    .iter()
                    .map(|v| Circle::new((v[axes[0]], v[axes[1]]), 1, SINGULAR.filled())),
            )
            .drawn(figure)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                closed(&outline),
                HULL.stroke_width(2),
            )))
            .drawn(figure)?;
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
                .drawn(figure)?;
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|v| Circle::new((v[axes[0]], v[axes[1]]), 2, CUBE.filled())),
                )
                .drawn(figure)?;
        }
        // The base origin.
        chart
            .draw_series([
                PathElement::new(vec![(xr.0, 0.0), (xr.1, 0.0)], AXIS),
                PathElement::new(vec![(0.0, yr.0), (0.0, yr.1)], AXIS),
            ])
            .drawn(figure)?;
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (0.0, 0.0),
                5,
                BLACK.filled(),
            )))
            .drawn(figure)?;
        Ok(())
    })
}

/// `points` (x increasing) reduced to the first, lowest, highest and last
/// point of each of `columns` equal x intervals over `range`, in x order:
/// the same drawn line at plot resolution.
fn min_max_per_column(points: &[(f64, f64)], range: (f64, f64), columns: usize) -> Vec<(f64, f64)> {
    let width = (range.1 - range.0).max(f64::MIN_POSITIVE);
    let column = |x: f64| (((x - range.0) / width * columns as f64) as usize).min(columns);
    let mut out = Vec::new();
    let mut start = 0;
    while start < points.len() {
        let c = column(points[start].0);
        let mut end = start;
        while end < points.len() && column(points[end].0) == c {
            end += 1;
        }
        let run = &points[start..end];
        let lowest = (0..run.len()).min_by(|&a, &b| run[a].1.total_cmp(&run[b].1));
        let highest = (0..run.len()).max_by(|&a, &b| run[a].1.total_cmp(&run[b].1));
        let mut keep: Vec<usize> = [Some(0), lowest, highest, Some(run.len() - 1)]
            .into_iter()
            .flatten()
            .collect();
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep.into_iter().map(|i| run[i]));
        start = end;
    }
    out
}

/// Which quantity a time plot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Quantity {
    /// Joint positions, rad or m.
    Position,
    /// Joint velocities, rad/s or m/s.
    Velocity,
    /// Joint accelerations, rad/s² or m/s².
    Acceleration,
    /// Joint jerks, rad/s³ or m/s³.
    Jerk,
    /// Joint torques, N·m or N.
    Torque,
}

impl Quantity {
    /// The plot title (`"joint velocity"`, ...).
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
pub(super) type JointLimits = Vec<Option<(f64, f64)>>;

/// One quantity of every joint against time, limits dashed.
pub(super) fn time_plot(
    trajectory: &Trajectory,
    quantity: Quantity,
    limits: &JointLimits,
    any_prismatic: bool,
    size: (u32, u32),
) -> Result<String, FigureError> {
    let figure = quantity.title();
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
    let frame = Frame {
        caption: format!("{} against time (dashed: limits)", quantity.title()),
        caption_size: 13,
        label_areas: (36, 62),
        margin_right: 12,
        x: (t0, t1),
        y: (lo - pad, hi + pad),
        x_desc: "t (s)".into(),
        y_desc: quantity.axis(any_prismatic).into(),
        labels: (8, 6),
        decimals: (
            tick_decimals(t0, t1, 8),
            tick_decimals(lo - pad, hi + pad, 6),
        ),
        grid: true,
    };
    svg(figure, size, |root| {
        let mut chart = chart(root, &frame, figure)?;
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
                        .drawn(figure)?;
                }
            }
        }
        // The plot area is about 440 px wide: per half pixel of time, the
        // lowest and highest value in time order draw the same line as every
        // sample (plotters rounds to whole pixels) with far fewer points.
        let columns = 2 * size.0 as usize;
        for k in 0..trajectory.joints.len() {
            let series: Vec<(f64, f64)> = trajectory
                .samples
                .iter()
                .filter_map(|s| quantity.values(s).get(k).map(|v| (s.t_s, *v)))
                .collect();
            chart
                .draw_series(LineSeries::new(
                    min_max_per_column(&series, (t0, t1), columns),
                    joint_colour(k).stroke_width(2),
                ))
                .drawn(figure)?;
        }
        Ok(())
    })
}

/// A convex outline in the figure's plane, m, and how to draw it.
#[derive(Debug, Clone)]
pub(super) struct Outline {
    /// Outline vertices in the plot plane, m.
    pub points: Vec<(f64, f64)>,
}

/// The boundary of a half-space that is seen edge-on in the figure's plane:
/// `n . p <= d` is solid (n in the plane's axes).
#[derive(Debug, Clone)]
pub(super) struct Boundary {
    /// The outward normal in the plot plane.
    pub normal: (f64, f64),
    /// `d` of `n . p <= d`, m.
    pub offset: f64,
    /// Solid side shaded (an obstacle) or a dashed line (the mounting plane).
    pub solid: bool,
}

/// What the cell view draws besides the TCP path.
pub(super) struct CellView<'a> {
    /// "xy" or "xz".
    pub plane: &'a str,
    /// The workspace hull projected onto the plane, m.
    pub hull_outline: Vec<(f64, f64)>,
    /// Obstacles seen as outlines.
    pub obstacles: Vec<Outline>,
    /// Half-spaces seen edge-on.
    pub boundaries: Vec<Boundary>,
    /// The TCP path and which of its points are in high-risk spans.
    pub path: Vec<(f64, f64)>,
    /// Per path point: inside a high-risk span.
    pub risky: Vec<bool>,
    /// The closest approach; None without one.
    pub closest: Option<ClosestMark>,
}

/// The closest approach in a cell view: its witness points (plot plane,
/// m) and its label.
pub(super) struct ClosestMark {
    /// Witness point on the first object, plot plane, m.
    pub a: (f64, f64),
    /// Witness point on the second object, plot plane, m.
    pub b: (f64, f64),
    /// The label drawn beside it.
    pub label: String,
}

const OBSTACLE: RGBColor = RGBColor(150, 150, 150);
const OBSTACLE_FILL: RGBColor = RGBColor(222, 222, 222);
const MOUNTING: RGBColor = RGBColor(140, 90, 30);
const CLOSEST: RGBColor = RGBColor(230, 120, 0);

/// Sutherland-Hodgman: `polygon` clipped to the rectangle `x`, `y`.
fn clip(polygon: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<(f64, f64)> {
    let mut out = polygon.to_vec();
    let edges: [(usize, f64, f64); 4] =
        [(0, x.0, 1.0), (0, x.1, -1.0), (1, y.0, 1.0), (1, y.1, -1.0)];
    for (axis, at, sign) in edges {
        let side = |p: &(f64, f64)| sign * ((if axis == 0 { p.0 } else { p.1 }) - at);
        let input = std::mem::take(&mut out);
        for (i, a) in input.iter().enumerate() {
            let b = &input[(i + 1) % input.len()];
            let (da, db) = (side(a), side(b));
            if da >= 0.0 {
                out.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                let t = da / (da - db);
                out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

/// The part of a boundary line inside the rectangle `x`, `y`.
fn boundary_segment(b: &Boundary, x: (f64, f64), y: (f64, f64)) -> Option<[(f64, f64); 2]> {
    let (n, d) = (b.normal, b.offset);
    let line: Vec<(f64, f64)> = if n.1.abs() >= n.0.abs() {
        [x.0, x.1]
            .iter()
            .map(|&u| (u, (d - n.0 * u) / n.1))
            .collect()
    } else {
        [y.0, y.1]
            .iter()
            .map(|&v| ((d - n.1 * v) / n.0, v))
            .collect()
    };
    let inside = clip(&[line[0], line[1], line[1]], x, y);
    (inside.len() >= 2).then(|| [inside[0], inside[inside.len() - 1]])
}

/// The TCP path over the workspace hull, the scene's obstacles and the
/// mounting plane, high-risk spans in red and the closest approach marked.
pub(super) fn cell_view(view: &CellView<'_>, size: (u32, u32)) -> Result<String, FigureError> {
    let name = format!("cell view {}", view.plane.to_uppercase());
    let figure = name.as_str();
    let axes: [usize; 2] = if view.plane == "xy" { [0, 1] } else { [0, 2] };
    let bounds = |points: &mut dyn Iterator<Item = &(f64, f64)>,
                  lo: &mut (f64, f64),
                  hi: &mut (f64, f64)| {
        for &(a, b) in points {
            *lo = (lo.0.min(a), lo.1.min(b));
            *hi = (hi.0.max(a), hi.1.max(b));
        }
    };
    let (mut lo, mut hi) = ((0.0f64, 0.0f64), (0.0f64, 0.0f64));
    bounds(
        &mut view.hull_outline.iter().chain(&view.path),
        &mut lo,
        &mut hi,
    );
    // Obstacles and boundaries near the workspace widen the view (a fence
    // just outside the reach shows), up to a quarter of its size.
    let grow = (0.25 * (hi.0 - lo.0), 0.25 * (hi.1 - lo.1));
    let near_x = (lo.0 - grow.0, hi.0 + grow.0);
    let near_y = (lo.1 - grow.1, hi.1 + grow.1);
    let mut nearby: Vec<(f64, f64)> = view
        .obstacles
        .iter()
        .flat_map(|o| clip(&o.points, near_x, near_y))
        .collect();
    for b in &view.boundaries {
        nearby.extend(boundary_segment(b, near_x, near_y).into_iter().flatten());
    }
    bounds(&mut nearby.iter(), &mut lo, &mut hi);
    let (left, bottom, top, right) = (52u32, 40u32, 24u32, 10u32);
    let (xr, yr) = equal_ranges(
        lo,
        hi,
        f64::from(size.0 - left - right),
        f64::from(size.1 - bottom - top),
    );
    let rect = [(xr.0, yr.0), (xr.1, yr.0), (xr.1, yr.1), (xr.0, yr.1)];
    let frame = Frame {
        caption: format!(
            "TCP path and cell {}, base frame",
            view.plane.to_uppercase()
        ),
        caption_size: 13,
        label_areas: (bottom, left),
        margin_right: right,
        x: xr,
        y: yr,
        x_desc: format!("{} (m)", AXES[axes[0]]),
        y_desc: format!("{} (m)", AXES[axes[1]]),
        labels: (6, 6),
        decimals: (tick_decimals(xr.0, xr.1, 6), tick_decimals(yr.0, yr.1, 6)),
        grid: false,
    };
    svg(figure, size, |root| {
        let mut chart = chart(root, &frame, figure)?;
        // Solid sides of half-spaces seen edge-on, then obstacle outlines.
        for b in view.boundaries.iter().filter(|b| b.solid) {
            let (n, d) = (b.normal, b.offset);
            let solid: Vec<(f64, f64)> = clip(&rect, xr, yr).into_iter().collect::<Vec<_>>();
            // The rectangle clipped to n . p <= d.
            let mut poly = Vec::new();
            for (i, a) in solid.iter().enumerate() {
                let c = &solid[(i + 1) % solid.len()];
                let (da, dc) = (d - n.0 * a.0 - n.1 * a.1, d - n.0 * c.0 - n.1 * c.1);
                if da >= 0.0 {
                    poly.push(*a);
                }
                if (da >= 0.0) != (dc >= 0.0) {
                    let t = da / (da - dc);
                    poly.push((a.0 + t * (c.0 - a.0), a.1 + t * (c.1 - a.1)));
                }
            }
            if poly.len() >= 3 {
                chart
                    .draw_series(std::iter::once(Polygon::new(poly, OBSTACLE_FILL.filled())))
                    .drawn(figure)?;
            }
        }
        for o in &view.obstacles {
            let poly = clip(&o.points, xr, yr);
            if poly.len() >= 3 {
                let outline = closed(&poly);
                chart
                    .draw_series(std::iter::once(Polygon::new(poly, OBSTACLE_FILL.filled())))
                    .drawn(figure)?;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        outline,
                        OBSTACLE.stroke_width(1),
                    )))
                    .drawn(figure)?;
            }
        }
        // Boundary lines: obstacles solid grey, the mounting plane dashed.
        for b in &view.boundaries {
            if let Some(ends) = boundary_segment(b, xr, yr) {
                if b.solid {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            ends.to_vec(),
                            OBSTACLE.stroke_width(2),
                        )))
                        .drawn(figure)?;
                } else {
                    chart
                        .draw_series(DashedLineSeries::new(ends, 6, 4, MOUNTING.stroke_width(2)))
                        .drawn(figure)?;
                }
            }
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                closed(&view.hull_outline),
                HULL.stroke_width(1),
            )))
            .drawn(figure)?;
        chart
            .draw_series(LineSeries::new(
                view.path.iter().copied(),
                TCP_PATH.stroke_width(2),
            ))
            .drawn(figure)?;
        // High-risk runs of the path in red.
        let mut k = 0;
        while k < view.path.len() {
            if view.risky.get(k) == Some(&true) {
                let start = k;
                while k < view.path.len() && view.risky[k] {
                    k += 1;
                }
                chart
                    .draw_series(LineSeries::new(
                        view.path[start..k].iter().copied(),
                        CUBE.stroke_width(3),
                    ))
                    .drawn(figure)?;
            } else {
                k += 1;
            }
        }
        if let (Some(&first), Some(&last)) = (view.path.first(), view.path.last()) {
            chart
                .draw_series([
                    Circle::new(first, 4, GREEN.filled()),
                    Circle::new(last, 4, BLACK.filled()),
                ])
                .drawn(figure)?;
        }
        if let Some(ClosestMark { a, b, label }) = &view.closest {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![*a, *b],
                    CLOSEST.stroke_width(2),
                )))
                .drawn(figure)?;
            chart
                .draw_series([
                    Circle::new(*a, 3, CLOSEST.filled()),
                    Circle::new(*b, 3, CLOSEST.filled()),
                ])
                .drawn(figure)?;
            // The label on the side of the marker with more room.
            let x = if a.0 > 0.5 * (xr.0 + xr.1) {
                a.0 - 0.42 * (xr.1 - xr.0)
            } else {
                a.0 + 0.03 * (xr.1 - xr.0)
            };
            // On a white backing, so that the path under it does not cross
            // the text.
            let font = (FONT, 10).into_font().color(&CLOSEST);
            let (w, h) = chart
                .plotting_area()
                .estimate_text_size(label, &font)
                .drawn(figure)?;
            let (w, h) = (w as i32, h as i32);
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((x, a.1 + 0.03 * (yr.1 - yr.0)))
                        + Rectangle::new([(-2, -1), (w + 2, h + 1)], WHITE.filled())
                        + Text::new(label.clone(), (0, 0), font),
                ))
                .drawn(figure)?;
        }
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (0.0, 0.0),
                5,
                BLACK.filled(),
            )))
            .drawn(figure)?;
        Ok(())
    })
}

/// The `lin` segments' deviations from their lines against the path
/// fraction, one colour per segment: position (mm) on the left, orientation
/// (mrad) on the right. `segments`: (label, (%, m, rad) points).
pub(super) fn lin_deviation(
    segments: &[(String, Vec<super::motion::LinPoint>)],
    size: (u32, u32),
) -> Result<String, FigureError> {
    let figure = "lin deviation";
    svg(figure, size, |root| {
        let halves = root.split_evenly((1, 2));
        // Axes start at 0.01 mm and 0.01 mrad, so a line held to a
        // micrometre does not look like a large deviation.
        for (half, (what, unit, pick)) in halves
            .iter()
            .zip([("position", "mm", 1usize), ("orientation", "mrad", 2usize)])
        {
            let value = |p: &(f64, f64, f64)| 1e3 * if pick == 1 { p.1 } else { p.2 };
            let top = segments
                .iter()
                .flat_map(|(_, ps)| ps.iter().map(value))
                .fold(0.01, f64::max)
                * 1.1;
            let frame = Frame {
                caption: format!("{what} deviation from the line"),
                caption_size: 12,
                label_areas: (34, 58),
                margin_right: 12,
                x: (0.0, 100.0),
                y: (0.0, top),
                x_desc: "path (%)".into(),
                y_desc: format!("{what} ({unit})"),
                labels: (6, 5),
                decimals: (0, tick_decimals(0.0, top, 5)),
                grid: true,
            };
            let mut chart = chart(half, &frame, figure)?;
            for (k, (_, points)) in segments.iter().enumerate() {
                let series: Vec<(f64, f64)> = points.iter().map(|p| (p.0, value(p))).collect();
                chart
                    .draw_series(LineSeries::new(
                        min_max_per_column(&series, (0.0, 100.0), 400),
                        joint_colour(k).stroke_width(2),
                    ))
                    .drawn(figure)?;
            }
        }
        Ok(())
    })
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

    #[test]
    fn min_max_per_column_keeps_the_extremes_in_order() {
        let points: Vec<(f64, f64)> = (0..1000)
            .map(|i| (i as f64 / 1000.0, (i as f64 * 0.37).sin()))
            .collect();
        let kept = min_max_per_column(&points, (0.0, 1.0), 50);
        assert!(kept.len() <= 4 * 51 && kept.len() < points.len());
        assert!(kept.windows(2).all(|w| w[0].0 < w[1].0));
        for c in 0..50 {
            let (a, b) = (c as f64 / 50.0, (c + 1) as f64 / 50.0);
            let max = |ps: &[(f64, f64)]| {
                ps.iter()
                    .filter(|p| p.0 >= a && p.0 < b)
                    .map(|p| p.1)
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            assert_eq!(max(&kept), max(&points));
        }
        assert_eq!(kept.first(), points.first());
        assert_eq!(kept.last(), points.last());
    }

    #[test]
    fn tick_decimals_print_plotters_ticks_exactly() {
        // Steps of 50: "-100", not "-100.000".
        assert_eq!(tick_decimals(-150.0, 150.0, 6), 0);
        // Steps of 1 rad/s: "2", not "2.0".
        assert_eq!(tick_decimals(-2.6, 2.6, 6), 0);
        assert_eq!(tick_decimals(-0.6, 0.6, 6), 1);
        assert_eq!(tick_decimals(0.0, 0.03, 6), 2);
        assert_eq!(tick_decimals(0.0, 0.0012, 6), 4);
        // An axis of -0.9 .. 2.3 m that plotters labels every 0.5 m (six
        // labels fit between -0.5 and 2.0): one decimal. The step guessed
        // from the span alone (3.2 / 6 labels: 1 m) printed 1.5 and 0.5 as
        // "2" and "0" beside 2 and 0.
        let ticks = RangedCoordf64::from(-0.9..2.3).key_points(BoldPoints(6));
        assert_eq!(ticks.len(), 6, "{ticks:?}");
        let d = tick_decimals(-0.9, 2.3, 6);
        assert_eq!(d, 1);
        let printed: Vec<String> = ticks.iter().map(|v| tick(*v, d)).collect();
        let mut unique = printed.clone();
        unique.dedup();
        assert_eq!(printed, unique, "{ticks:?}");
        assert!(
            ticks
                .iter()
                .zip(&printed)
                .all(|(v, p)| p.parse::<f64>().unwrap() == (v * 1e6).round() / 1e6)
        );
    }

    #[test]
    fn clipping_keeps_the_part_inside() {
        let square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
        let c = clip(&square, (0.0, 2.0), (0.0, 2.0));
        let area: f64 = (0..c.len())
            .map(|i| {
                let (a, b) = (c[i], c[(i + 1) % c.len()]);
                a.0 * b.1 - a.1 * b.0
            })
            .sum::<f64>()
            * 0.5;
        assert!((area - 1.0).abs() < 1e-12, "{c:?}");
    }
}
