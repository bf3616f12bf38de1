//! The workspace page: three voxel projections with the hull, the
//! near-singular region and the ISO cube, the sampling convergence, and the
//! workspace's numbers.

use nalgebra::Vector3;

use super::text::xyz;
use crate::report::ReportError;
use crate::report::figures::{self, ProjectionOverlay};
use crate::report::iso::iso_points;
use crate::report::model::Report;
use crate::report::pdf::{BLACK, Face, GREY, LEFT, WIDTH, Writer};
use crate::workspace::{Point, Workspace};

pub(super) fn workspace(w: &mut Writer, r: &Report, ws: &Workspace) -> Result<(), ReportError> {
    let n = &r.workspace;
    w.heading("Workspace", true);
    w.paragraph(
        Face::Regular,
        9.0,
        BLACK,
        &format!(
            "{} configurations sampled uniformly in the joint ranges (seed {}); TCP positions in the \
             base frame of {}. Shaded: occupied {} m voxels; blue: convex hull outline; red: ISO \
             test cube and P1..P5; grey dots: near-singular configurations; triangle: the base origin.",
            n.samples, n.seed, r.title.base_link, n.voxel_edge_m
        ),
    );
    w.y += 2.0;
    let cube = r.iso_cube.as_ref().and_then(|c| {
        let centre = Vector3::from(c.centre_m?);
        let edge = c.edge_m?;
        Some((centre, edge, iso_points(&centre, edge)))
    });
    // At most 1500 dots: enough to show where the region lies.
    let s = &ws.dexterity.singular_positions;
    let step = s.len().div_ceil(1500).max(1);
    let singular: Vec<Point> = s.iter().step_by(step).copied().collect();
    let overlay = ProjectionOverlay {
        hull_vertices: &ws.hull.vertices,
        singular: &singular,
        cube,
    };
    let size = (250u32, 235u32);
    let fig_w = 250.0;
    let [xy, xz, yz] = &ws.voxels.projections;
    w.room(2.0 * 240.0 + 12.0);
    let top = w.y;
    w.figure(
        &figures::projection(xy, &overlay, size)?,
        LEFT,
        250.0,
        fig_w,
    )?;
    w.figure(
        &figures::projection(xz, &overlay, size)?,
        LEFT + WIDTH - fig_w,
        250.0,
        fig_w,
    )?;
    w.y = top + 240.0;
    w.figure(
        &figures::projection(yz, &overlay, size)?,
        LEFT,
        250.0,
        fig_w,
    )?;
    // Sampling convergence beside the YZ figure.
    let x = LEFT + WIDTH - fig_w + 8.0;
    let mut y = w.y + 30.0;
    w.text_at(x, y, Face::Bold, 9.5, BLACK, "Sampling convergence");
    y += 15.0;
    for c in &n.convergence {
        let line = format!(
            "{:>3} % ({} samples): hull {:.5} m³",
            c.percent, c.samples, c.hull_volume_m3
        );
        w.text_at(x, y, Face::Regular, 8.5, BLACK, &line);
        y += 11.0;
        let line = format!(
            "      area {:.5} m², voxels {:.5} m³",
            c.hull_area_m2, c.occupied_volume_m3
        );
        w.text_at(x, y, Face::Regular, 8.5, GREY, &line);
        y += 14.0;
    }
    w.text_at(
        x,
        y,
        Face::Regular,
        8.0,
        GREY,
        "The voxel volume grows with the samples:",
    );
    w.text_at(
        x,
        y + 10.0,
        Face::Regular,
        8.0,
        GREY,
        "a sampling result, not a property of the robot.",
    );
    // Clear of the YZ figure's axis labels.
    w.y = top + 2.0 * 240.0 + 12.0;
    let d = |s: Option<crate::workspace::dexterity::Stats>| {
        s.map_or("n/a".into(), |s| {
            format!("min {:.4}, median {:.4}, max {:.4}", s.min, s.median, s.max)
        })
    };
    let mut rows = vec![
        (
            "Hull".into(),
            format!(
                "volume {:.4} m³, area {:.4} m², {} vertices (dimension {})",
                n.hull_volume_m3, n.hull_area_m2, n.hull_vertices, n.hull_dimension
            ),
        ),
        (
            "Occupied voxels".into(),
            format!(
                "sampling result at {} samples: {} voxels of {} m, {:.4} m³; projected areas XY {:.4}, XZ {:.4}, YZ {:.4} m² (all grow with the sample count)",
                n.samples,
                n.occupied_voxels,
                n.voxel_edge_m,
                n.occupied_volume_m3,
                n.projected_area_xy_m2,
                n.projected_area_xz_m2,
                n.projected_area_yz_m2
            ),
        ),
        (
            "Bounding box".into(),
            format!(
                "x {:.3} .. {:.3}, y {:.3} .. {:.3}, z {:.3} .. {:.3} m",
                n.bbox_min_m[0],
                n.bbox_max_m[0],
                n.bbox_min_m[1],
                n.bbox_max_m[1],
                n.bbox_min_m[2],
                n.bbox_max_m[2]
            ),
        ),
        (
            "Reach".into(),
            format!(
                "from the base origin {:.4} .. {:.4} m; from the first joint axis {:.4} .. {:.4} m",
                n.min_reach_m,
                n.max_reach_m,
                n.min_reach_from_first_axis_m,
                n.max_reach_from_first_axis_m
            ),
        ),
        (
            "Manipulability".into(),
            format!(
                "sqrt(det(J Jᵀ)) over {} configurations: {}",
                n.dexterity_samples,
                d(n.manipulability)
            ),
        ),
        (
            "Inverse condition".into(),
            format!("σmin/σmax of J: {}", d(n.inverse_condition)),
        ),
    ];
    rows.push((
        "Near-singular".into(),
        match &n.singular_region {
            Some(s) => format!(
                "{:.2} % below {} ({} configurations); TCP centroid {} m, box {} .. {} m, median distance from the base z axis {:.3} m",
                100.0 * n.singular_fraction,
                n.singular_threshold,
                s.count,
                xyz(&s.centroid_m, 3),
                xyz(&s.bbox_min_m, 3),
                xyz(&s.bbox_max_m, 3),
                s.median_radius_m
            ),
            None => format!("none below {}", n.singular_threshold),
        },
    ));
    w.pairs(&rows, 95.0);
    Ok(())
}
