//! The report's figures as SVG text (plotters' SVG backend), one function
//! per figure. Sizes are in SVG pixels, which the PDF places 1:1 as points.
//! Text uses the family name `DejaVuSans`, which only the font embedded by
//! `pdf.rs` answers to (a system DejaVu registers as "DejaVu Sans"), so a
//! figure renders the same on every machine.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{BoldPoints, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor;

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

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
enum Glyph {
    /// A line of this colour and width.
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor),
    /// A filled circle.
    Dot(RGBColor),
    /// A filled square.
    Square(RGBColor),
    /// A filled area with an outline.
    Area(RGBColor, RGBColor),
    /// A filled triangle.
    Triangle(RGBColor),
}

/// Legend rows, px apart, when there is room.
const LEGEND_ROW: i32 = 12;

/// A legend in `area` (pixel coordinates from its top-left corner):
/// `entries` in `columns` columns, filled row by row, rows 12 px apart or
/// closer (down to 8 px, the text smaller) to fit the area's height.
fn legend(
    area: &Area<'_>,
    entries: &[(Glyph, String)],
    columns: usize,
    figure: &str,
) -> Result<(), FigureError> {
    let (w, h) = area.dim_in_pixel();
    let column_w = (w as usize / columns.max(1)) as i32;
    let rows = entries.len().div_ceil(columns.max(1)).max(1) as i32;
    let row = ((h as i32 - 2) / rows).clamp(8, LEGEND_ROW);
    let font = (FONT, (row - 3).clamp(7, 9) as u32).into_font();
    let style = font.color(&BLACK).pos(text_anchor::Pos::new(
        text_anchor::HPos::Left,
        text_anchor::VPos::Center,
    ));
    for (k, (glyph, label)) in entries.iter().enumerate() {
        let x = 4 + (k % columns.max(1)) as i32 * column_w;
        let y = row / 2 + (k / columns.max(1)) as i32 * row;
        match *glyph {
            Glyph::Line(c, width) => area
                .draw(&PathElement::new(
                    vec![(x, y), (x + 16, y)],
                    c.stroke_width(width),
                ))
                .drawn(figure)?,
            Glyph::Dashed(c) => {
                for x0 in [x, x + 7, x + 14] {
                    area.draw(&PathElement::new(
                        vec![(x0, y), ((x0 + 4).min(x + 16), y)],
                        c.stroke_width(1),
                    ))
                    .drawn(figure)?;
                }
            }
            Glyph::Dot(c) => area
                .draw(&Circle::new((x + 8, y), 4, c.filled()))
                .drawn(figure)?,
            Glyph::Square(c) => area
                .draw(&Rectangle::new(
                    [(x + 4, y - 4), (x + 12, y + 4)],
                    c.filled(),
                ))
                .drawn(figure)?,
            Glyph::Area(fill, line) => {
                area.draw(&Rectangle::new(
                    [(x + 1, y - 4), (x + 15, y + 4)],
                    fill.filled(),
                ))
                .drawn(figure)?;
                area.draw(&Rectangle::new([(x + 1, y - 4), (x + 15, y + 4)], line))
                    .drawn(figure)?;
            }
            Glyph::Triangle(c) => area
                .draw(&TriangleMarker::new((x + 8, y), 5, c.filled()))
                .drawn(figure)?,
        }
        area.draw(&Text::new(label.clone(), (x + 21, y), style.clone()))
            .drawn(figure)?;
    }
    Ok(())
}

/// The parts of the segment `a`-`b` inside the rectangle `x`, `y`
/// (Liang-Barsky); None when it misses it.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<[(f64, f64); 2]> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x.0),
        (dx, x.1 - a.0),
        (-dy, a.1 - y.0),
        (dy, y.1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some([
        (a.0 + t0 * dx, a.1 + t0 * dy),
        (a.0 + t1 * dx, a.1 + t1 * dy),
    ])
}

/// Line segments, each from one end to the other.
type Edges = Vec<[(f64, f64); 2]>;

/// The edges of the closed polygon `points` that are inside the rectangle
/// `x`, `y`, clipped to it: its outline without the rectangle's sides.
fn clipped_edges(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Edges {
    (0..points.len())
        .filter_map(|i| clip_segment(points[i], points[(i + 1) % points.len()], x, y))
        .collect()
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

/// Width of the joint legend right of a time plot, px.
const TIME_LEGEND: u32 = 120;

/// A limit is drawn when the axis holding it and the motion spans at most
/// this many times the motion's own range; farther limits would flatten
/// the motion to a line, so they are named as off the scale instead.
pub(super) const LIMIT_SCALE: f64 = 1.5;

/// Which limits fit the axis of a motion over `lo`..`hi`: per joint,
/// lower and upper, each kept when the axis spanning the motion and it is
/// at most [`LIMIT_SCALE`] times the motion's range.
fn limits_in_scale(limits: &JointLimits, lo: f64, hi: f64) -> Vec<[Option<f64>; 2]> {
    let range = (hi - lo).max(1e-3 * lo.abs().max(hi.abs()).max(1.0));
    let fits = |v: f64| v.max(hi) - v.min(lo) <= LIMIT_SCALE * range;
    limits
        .iter()
        .map(|l| match l {
            Some((a, b)) => [Some(*a).filter(|v| fits(*v)), Some(*b).filter(|v| fits(*v))],
            None => [None, None],
        })
        .collect()
}

/// Joint numbers (1-based) as a short list: "1, 2, 4" or "1-6".
fn joint_numbers(joints: &[usize]) -> String {
    let contiguous = joints.windows(2).all(|w| w[1] == w[0] + 1);
    match joints {
        [] => String::new(),
        [a] => (a + 1).to_string(),
        [a, .., b] if contiguous && joints.len() > 2 => format!("{}-{}", a + 1, b + 1),
        _ => joints
            .iter()
            .map(|k| (k + 1).to_string())
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// One quantity of every joint against time, with the joints' limits
/// that fit the motion's scale dashed in each joint's colour and labelled
/// with its number at the right end (a limit shared by several joints
/// alternates their colours); the joint legend inside the figure, right of
/// the plot; limits off the scale named in the caption.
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
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (-1.0, 1.0);
    }
    let drawn = limits_in_scale(limits, lo, hi);
    let off_scale: Vec<usize> = limits
        .iter()
        .zip(&drawn)
        .enumerate()
        .filter(|(_, (l, d))| l.is_some() && d.iter().any(Option::is_none))
        .map(|(k, _)| k)
        .collect();
    for v in drawn.iter().flatten().flatten() {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    let pad = 0.05 * (hi - lo).max(1e-6);
    // The limit labels need a little room above the highest line.
    let (y0, y1) = (lo - 2.0 * pad, hi + 2.0 * pad);
    let caption = if off_scale.is_empty() {
        format!("{} against time", quantity.title())
    } else {
        format!(
            "{} (limits of {} off the scale)",
            quantity.title(),
            joint_numbers(&off_scale)
        )
    };
    let frame = Frame {
        caption,
        caption_size: 12,
        label_areas: (36, 62),
        margin_right: 8,
        x: (t0, t1),
        y: (y0, y1),
        x_desc: "t (s)".into(),
        y_desc: quantity.axis(any_prismatic).into(),
        labels: (8, 6),
        decimals: (tick_decimals(t0, t1, 8), tick_decimals(y0, y1, 6)),
        grid: true,
    };
    // Limits by value, each with the joints that share it.
    let mut groups: Vec<(f64, bool, Vec<usize>)> = Vec::new();
    for (k, d) in drawn.iter().enumerate() {
        for (side, v) in d.iter().enumerate() {
            let Some(v) = *v else { continue };
            let upper = side == 1;
            match groups
                .iter_mut()
                .find(|g| g.1 == upper && (g.0 - v).abs() <= 1e-9 * v.abs().max(1.0))
            {
                Some(g) => g.2.push(k),
                None => groups.push((v, upper, vec![k])),
            }
        }
    }
    groups.sort_by(|a, b| b.0.total_cmp(&a.0));
    svg(figure, size, |root| {
        let (plot, key) = root.split_horizontally(size.0 - TIME_LEGEND);
        let mut chart = chart(&plot, &frame, figure)?;
        let coords = chart.as_coord_spec().clone();
        let px = |t: f64, v: f64| coords.translate(&(t, v));
        let s_per_px = (t1 - t0) / f64::from((px(t1, 0.0).0 - px(t0, 0.0).0).max(1));
        let v_per_px = (y1 - y0) / f64::from((px(t0, y0).1 - px(t0, y1).1).max(1));
        // Label tops already used, px, to move a label that would overlap.
        let mut labels: Vec<(i32, i32)> = Vec::new();
        for (v, upper, joints) in &groups {
            // Dashes of 6 px every 10 px, each joint's colour in turn.
            let n = joints.len() as u32;
            for (i, &k) in joints.iter().enumerate() {
                let start = t0 + 10.0 * i as f64 * s_per_px;
                chart
                    .draw_series(DashedLineSeries::new(
                        [(start, *v), (t1, *v)],
                        6,
                        10 * n - 6,
                        joint_colour(k).stroke_width(1),
                    ))
                    .drawn(figure)?;
            }
            // The joint numbers at the right end, above an upper limit and
            // below a lower one, each in its joint's colour.
            let font = (FONT, 9).into_font();
            let measured: TextStyle<'_> = font.clone().into();
            let parts: Vec<(String, RGBColor)> = joints
                .iter()
                .map(|&k| ((k + 1).to_string(), joint_colour(k)))
                .collect();
            let widths: Vec<i32> = parts
                .iter()
                .map(|(t, _)| {
                    chart
                        .plotting_area()
                        .estimate_text_size(t, &measured)
                        .map(|(w, _)| w as i32)
                })
                .collect::<Result<_, _>>()
                .drawn(figure)?;
            let total: i32 = widths.iter().sum::<i32>() + 3 * (widths.len() as i32 - 1);
            let (x_end, y_line) = px(t1, *v);
            let y_top = if *upper { y_line - 11 } else { y_line + 2 };
            let mut x = x_end - 3 - total;
            while labels
                .iter()
                .any(|&(lx, ly)| (ly - y_top).abs() < 10 && x < lx + 4 && x + total + 4 > lx)
            {
                x -= total + 8;
            }
            labels.push((x, y_top));
            for ((text, colour), w) in parts.iter().zip(&widths) {
                let at = (
                    t0 + f64::from(x - px(t0, 0.0).0) * s_per_px,
                    y1 - f64::from(y_top - px(t0, y1).1) * v_per_px,
                );
                chart
                    .draw_series(std::iter::once(Text::new(
                        text.clone(),
                        at,
                        font.color(colour),
                    )))
                    .drawn(figure)?;
                x += w + 3;
            }
        }
        // The plot area is about 330 px wide: per half pixel of time, the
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
        let mut entries: Vec<(Glyph, String)> = trajectory
            .joints
            .iter()
            .enumerate()
            .map(|(k, name)| (Glyph::Line(joint_colour(k), 2), format!("{} {name}", k + 1)))
            .collect();
        if !groups.is_empty() {
            entries.push((Glyph::Dashed(GREY_TEXT), "limit (joint nos.)".into()));
        }
        legend(&key.margin(14, 0, 0, 0), &entries, 1, figure)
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
const START: RGBColor = RGBColor(0, 150, 60);
const GREY_TEXT: RGBColor = RGBColor(100, 100, 100);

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

/// The axes of a cell view of a `w` x `h` px plot: the TCP path and the
/// closest approach's witness points (the hull when there is no path),
/// with a margin of 15 % of their extent and at least 30 mm, at equal
/// scale on both axes.
fn cell_view_ranges(view: &CellView<'_>, w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let mut shown: Vec<(f64, f64)> = view.path.clone();
    if let Some(c) = &view.closest {
        shown.extend([c.a, c.b]);
    }
    if shown.is_empty() {
        shown.clone_from(&view.hull_outline);
    }
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for &(a, b) in &shown {
        lo = (lo.0.min(a), lo.1.min(b));
        hi = (hi.0.max(a), hi.1.max(b));
    }
    if !(lo.0.is_finite() && hi.0.is_finite()) {
        (lo, hi) = ((-0.5, -0.5), (0.5, 0.5));
    }
    let margin = (0.15 * (hi.0 - lo.0).max(hi.1 - lo.1)).max(0.03);
    equal_ranges(
        (lo.0 - margin, lo.1 - margin),
        (hi.0 + margin, hi.1 + margin),
        w,
        h,
    )
}

/// Height of the legend below a cell view, px.
pub(super) const CELL_VIEW_LEGEND: u32 = 66;

/// The TCP path, zoomed to its extent (and the closest approach's) with a
/// margin at equal scale on both axes, over what of the workspace hull,
/// the scene's obstacles and the mounting plane falls in that view;
/// high-risk spans in red, the closest approach marked, start and end
/// marked apart, and a legend below the plot. `size`: SVG px, legend
/// ([`CELL_VIEW_LEGEND`]) included.
pub(super) fn cell_view(view: &CellView<'_>, size: (u32, u32)) -> Result<String, FigureError> {
    let name = format!("cell view {}", view.plane.to_uppercase());
    let figure = name.as_str();
    let axes: [usize; 2] = if view.plane == "xy" { [0, 1] } else { [0, 2] };
    let (left, bottom, top, right) = (52u32, 40u32, 24u32, 10u32);
    let chart_h = size.1 - CELL_VIEW_LEGEND;
    let (xr, yr) = cell_view_ranges(
        view,
        f64::from(size.0 - left - right),
        f64::from(chart_h - bottom - top),
    );
    let inside = |p: &(f64, f64)| p.0 >= xr.0 && p.0 <= xr.1 && p.1 >= yr.0 && p.1 <= yr.1;
    let rect = [(xr.0, yr.0), (xr.1, yr.0), (xr.1, yr.1), (xr.0, yr.1)];
    let frame = Frame {
        caption: format!("TCP path {}, base frame", view.plane.to_uppercase()),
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
    let hull_edges = clipped_edges(&view.hull_outline, xr, yr);
    let obstacle_polygons: Vec<(Vec<(f64, f64)>, Edges)> = view
        .obstacles
        .iter()
        .map(|o| (clip(&o.points, xr, yr), clipped_edges(&o.points, xr, yr)))
        .filter(|(poly, _)| poly.len() >= 3)
        .collect();
    let boundary_lines: Vec<(bool, [(f64, f64); 2])> = view
        .boundaries
        .iter()
        .filter_map(|b| boundary_segment(b, xr, yr).map(|ends| (b.solid, ends)))
        .collect();
    let risky = view.risky.iter().any(|&r| r);
    let base_seen = inside(&(0.0, 0.0));
    svg(figure, size, |root| {
        let (upper, lower) = root.split_vertically(chart_h);
        let mut chart = chart(&upper, &frame, figure)?;
        // Solid sides of half-spaces seen edge-on, then obstacle outlines.
        for b in view.boundaries.iter().filter(|b| b.solid) {
            let (n, d) = (b.normal, b.offset);
            // The view's rectangle clipped to n . p <= d.
            let mut poly = Vec::new();
            for (i, a) in rect.iter().enumerate() {
                let c = &rect[(i + 1) % rect.len()];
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
        for (poly, edges) in &obstacle_polygons {
            chart
                .draw_series(std::iter::once(Polygon::new(
                    poly.clone(),
                    OBSTACLE_FILL.filled(),
                )))
                .drawn(figure)?;
            chart
                .draw_series(
                    edges
                        .iter()
                        .map(|e| PathElement::new(e.to_vec(), OBSTACLE.stroke_width(1))),
                )
                .drawn(figure)?;
        }
        // Boundary lines: obstacles solid grey, the mounting plane dashed.
        for (solid, ends) in &boundary_lines {
            if *solid {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        ends.to_vec(),
                        OBSTACLE.stroke_width(2),
                    )))
                    .drawn(figure)?;
            } else {
                chart
                    .draw_series(DashedLineSeries::new(*ends, 6, 4, MOUNTING.stroke_width(2)))
                    .drawn(figure)?;
            }
        }
        chart
            .draw_series(
                hull_edges
                    .iter()
                    .map(|e| PathElement::new(e.to_vec(), HULL.stroke_width(1))),
            )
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
        // The end as a square under the start's circle: a closed cycle
        // shows both.
        if let (Some(&first), Some(&last)) = (view.path.first(), view.path.last()) {
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(last) + Rectangle::new([(-5, -5), (5, 5)], BLACK.filled()),
                ))
                .drawn(figure)?;
            chart
                .draw_series(std::iter::once(Circle::new(first, 4, START.filled())))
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
        if base_seen {
            chart
                .draw_series(std::iter::once(TriangleMarker::new(
                    (0.0, 0.0),
                    5,
                    BLACK.filled(),
                )))
                .drawn(figure)?;
        }
        let mut entries = vec![
            (Glyph::Line(TCP_PATH, 2), "TCP path".to_string()),
            (Glyph::Dot(START), "start".into()),
            (Glyph::Square(BLACK), "end".into()),
        ];
        if risky {
            entries.push((Glyph::Line(CUBE, 3), "high-risk span".into()));
        }
        if view.closest.is_some() {
            entries.push((Glyph::Line(CLOSEST, 2), "closest approach".into()));
        }
        if !hull_edges.is_empty() {
            entries.push((Glyph::Line(HULL, 1), "workspace hull".into()));
        }
        if !obstacle_polygons.is_empty() || boundary_lines.iter().any(|(solid, _)| *solid) {
            entries.push((Glyph::Area(OBSTACLE_FILL, OBSTACLE), "obstacle".into()));
        }
        if boundary_lines.iter().any(|(solid, _)| !solid) {
            entries.push((Glyph::Dashed(MOUNTING), "mounting plane".into()));
        }
        if base_seen {
            entries.push((Glyph::Triangle(BLACK), "base origin".into()));
        }
        legend(
            &lower.margin(4, 0, left as i32 - 20, 0),
            &entries,
            2,
            figure,
        )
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

    /// A cell view of `path` over a hull 2.5 m across.
    fn view(path: Vec<(f64, f64)>) -> CellView<'static> {
        CellView {
            plane: "xy",
            hull_outline: vec![(-1.25, -1.25), (1.25, -1.25), (1.25, 1.25), (-1.25, 1.25)],
            obstacles: Vec::new(),
            boundaries: Vec::new(),
            risky: vec![false; path.len()],
            path,
            closest: None,
        }
    }

    #[test]
    fn the_cell_view_zooms_to_the_path_at_equal_scale() {
        // A path 100 mm x 40 mm inside a hull 2.5 m across.
        let v = view(vec![(0.40, 0.20), (0.50, 0.22), (0.45, 0.24)]);
        let (w, h) = (188.0, 105.0);
        let (x, y) = cell_view_ranges(&v, w, h);
        assert!(
            x.0 < 0.40 && x.1 > 0.50 && y.0 < 0.20 && y.1 > 0.24,
            "{x:?} {y:?}"
        );
        // The path fills about half of the x axis (0.1 m of under 0.2 m:
        // the 30 mm margins, then widened to the plot's aspect), not 4 %
        // of the hull's 2.5 m.
        assert!(0.1 / (x.1 - x.0) > 0.45, "{x:?}");
        assert!((((x.1 - x.0) / w) / ((y.1 - y.0) / h) - 1.0).abs() < 1e-9);
        // A path that does not move still gets a view of at least 60 mm.
        let (x, _) = cell_view_ranges(&view(vec![(0.4, 0.2)]), w, h);
        assert!(x.1 - x.0 >= 0.06, "{x:?}");
        let svg = cell_view(&v, (250, 235 + CELL_VIEW_LEGEND)).unwrap();
        // plotters writes each text on a line of its own.
        let has_text = |t: &str| svg.lines().any(|l| l == t);
        for entry in ["TCP path", "start", "end"] {
            assert!(has_text(entry), "legend {entry}");
        }
        // The hull's edges and the base are outside the view: neither is
        // drawn nor in the legend.
        assert!(!has_text("workspace hull"));
        assert!(!has_text("base origin"));
        // With the hull in view, it is in the legend.
        let mut wide = view(vec![(-1.0, -1.0), (1.0, 1.0)]);
        wide.plane = "xz";
        let svg = cell_view(&wide, (250, 235 + CELL_VIEW_LEGEND)).unwrap();
        assert!(svg.lines().any(|l| l == "workspace hull"));
        assert!(svg.lines().any(|l| l == "base origin"));
    }

    #[test]
    fn limits_far_outside_the_motion_are_left_out() {
        // A motion of +-0.3 rad: +-6 rad limits would flatten it; +-0.5 fit.
        let limits = vec![Some((-6.0, 6.0)), Some((-0.5, 0.5)), None];
        let kept = limits_in_scale(&limits, -0.3, 0.3);
        assert_eq!(
            kept,
            vec![[None, None], [Some(-0.5), Some(0.5)], [None, None]]
        );
        // A velocity at its limit keeps it.
        let kept = limits_in_scale(&vec![Some((-2.0, 2.0))], -2.0, 1.9);
        assert_eq!(kept, vec![[Some(-2.0), Some(2.0)]]);
        assert_eq!(joint_numbers(&[0, 1, 2, 3, 4, 5]), "1-6");
        assert_eq!(joint_numbers(&[0, 2]), "1, 3");
        assert_eq!(joint_numbers(&[0, 1]), "1, 2");
    }

    #[test]
    fn segments_are_clipped_to_the_view() {
        let x = (0.0, 1.0);
        assert_eq!(
            clip_segment((-1.0, 0.5), (2.0, 0.5), x, x),
            Some([(0.0, 0.5), (1.0, 0.5)])
        );
        assert_eq!(clip_segment((-1.0, 2.0), (2.0, 2.0), x, x), None);
        let square = [(-2.0, -2.0), (2.0, -2.0), (2.0, 2.0), (-2.0, 2.0)];
        assert!(
            clipped_edges(&square, x, x).is_empty(),
            "a hull around the view"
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
