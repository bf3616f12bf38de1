//! The TCP path over the cell, in XY and XZ, zoomed to the path: the
//! workspace hull, the scene's obstacles and the mounting plane around it,
//! high-risk spans and the closest approach marked. Obstacle outlines come from
//! `report/surface.rs`, the drawing from `report/figures.rs`.

use nalgebra::Vector3;

use super::Scene;
use crate::collision::Primitive;
use crate::model::Transform;
use crate::report::ReportError;
use crate::report::figures::{self, Boundary, CellView, Outline};
use crate::report::motion;
use crate::report::pdf::{Face, GREY, LEFT, WIDTH, Writer};
use crate::report::surface::surface_points;
use crate::units::fixed;
use crate::workspace::Point;

/// The TCP path in XY and XZ over the workspace hull, the obstacles and
/// the mounting plane, with the closest approach marked.
pub(super) fn cell_views(
    w: &mut Writer,
    s: &Scene<'_>,
    traj: &crate::plan::Trajectory,
) -> Result<(), ReportError> {
    let r = s.report;
    let world_from_base = motion::world_from_base(s.model, s.chain);
    let base_from_world = world_from_base.inverse();
    let tcp: Vec<Point> = motion::tcp_poses(s.tool, traj)
        .iter()
        .map(|p| p.translation.vector)
        .collect();
    let spans: Vec<(f64, f64)> = r.trajectory.as_ref().map_or(Vec::new(), |t| {
        t.high_risk_spans
            .iter()
            .map(|s| (s.start_s, s.end_s))
            .collect()
    });
    let risky: Vec<bool> = traj
        .samples
        .iter()
        .map(|x| spans.iter().any(|&(a, b)| x.t_s >= a && x.t_s <= b))
        .collect();
    let closest = r
        .trajectory
        .as_ref()
        .and_then(|t| t.obstacle_clearance.as_ref());
    let mut skipped = Vec::new();
    let mut views = Vec::new();
    for (plane, axes) in [("xy", [0usize, 1usize]), ("xz", [0, 2])] {
        let seen = 3 - axes[0] - axes[1];
        let project = |p: &Vector3<f64>| (p[axes[0]], p[axes[1]]);
        let hull_outline = figures::outline(s.ws.hull.vertices.iter().map(project));
        let mut obstacles = Vec::new();
        let mut boundaries = Vec::new();
        for o in s.scene.iter().flat_map(|sc| &sc.obstacles) {
            let base_from_obstacle: Transform = base_from_world * o.world_from_obstacle;
            match (&o.primitive, surface_points(&o.primitive)) {
                (Primitive::HalfSpace(normal), _) => {
                    let n = base_from_obstacle.rotation * normal.normalize();
                    if n[seen].abs() < 1e-6 {
                        let at = base_from_obstacle.translation.vector;
                        boundaries.push(Boundary {
                            normal: (n[axes[0]], n[axes[1]]),
                            offset: n.dot(&at),
                            solid: true,
                        });
                    }
                }
                (_, Some(points)) => obstacles.push(Outline {
                    points: figures::outline(points.iter().map(|p| {
                        project(&(base_from_obstacle * nalgebra::Point3::from(*p)).coords)
                    })),
                }),
                (_, None) => {
                    if plane == "xy" {
                        skipped.push(o.name.clone());
                    }
                }
            }
        }
        let m = &r.template.mounting;
        let n = Vector3::from(m.normal).normalize();
        if n[seen].abs() < 1e-6 {
            boundaries.push(Boundary {
                normal: (n[axes[0]], n[axes[1]]),
                offset: n.dot(&Vector3::from(m.point_m)),
                solid: false,
            });
        }
        let closest = closest.and_then(|c| {
            let (a, b) = (c.point_a_m?, c.point_b_m?);
            Some(figures::ClosestMark {
                a: project(&Vector3::from(a)),
                b: project(&Vector3::from(b)),
                label: format!("closest {} mm", fixed(1e3 * c.distance_m, 1)),
            })
        });
        views.push(CellView {
            plane,
            hull_outline,
            obstacles,
            boundaries,
            path: tcp.iter().map(project).collect(),
            risky: risky.clone(),
            closest,
        });
    }
    let height = 235 + figures::CELL_VIEW_LEGEND;
    w.room(height as f32 + 40.0);
    let top = w.y;
    w.figure(
        &figures::cell_view(&views[0], (250, height))?,
        LEFT,
        250.0,
        250.0,
    )?;
    w.figure(
        &figures::cell_view(&views[1], (250, height))?,
        LEFT + WIDTH - 250.0,
        250.0,
        250.0,
    )?;
    w.y = top + height as f32 + 13.0;
    let mut caption = String::from(
        "The TCP path in the base frame, zoomed to its extent (equal scale on both axes), over \
         the part of the workspace hull, the scene's obstacles and the mounting plane (where \
         seen edge-on) in that view",
    );
    if let Some(c) = closest {
        caption.push_str(&format!(
            "; the closest approach to an obstacle is drawn between its witness points ({} - {}, \
             {} mm at t = {:.3} s)",
            c.a,
            c.b,
            fixed(1e3 * c.distance_m, 1),
            c.t_s
        ));
    }
    caption.push('.');
    if !skipped.is_empty() {
        caption.push_str(&format!(
            " Mesh obstacles not drawn: {}.",
            skipped.join(", ")
        ));
    }
    w.paragraph(Face::Regular, 8.5, GREY, &caption);
    Ok(())
}
