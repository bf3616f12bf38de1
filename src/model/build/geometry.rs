//! A link's `<visual>` and `<collision>` elements as the model's
//! [`Geometry`]: the shape, its frame in the link, its span, and for a mesh
//! where its file resolves. Owns the conversion from urdf-rs's shapes; not
//! the checks on them (mesh rules run in `lint` on the built model).

use nalgebra::Vector3;

use super::pose;
use crate::model::{Geometry, Shape};
use crate::packages::FileResolver;
use crate::xml::Element;

/// The `kind` children (`"visual"` or `"collision"`) of `link_element`,
/// given as urdf-rs read them (origin and geometry, in file order).
pub(super) fn geometries(
    link_element: Element<'_>,
    kind: &str,
    items: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)>,
    resolver: &FileResolver<'_>,
) -> Vec<Geometry> {
    // Sized from `items`: collecting the zip with a filter would
    // reserve four per link.
    let mut out = Vec::with_capacity(items.len());
    out.extend(
        items
            .into_iter()
            .zip(link_element.children_named(kind))
            .map(|((origin, g), el)| Geometry {
                link_from_geometry: pose(origin),
                shape: shape(g, resolver),
                span: el.range(),
            }),
    );
    out
}

fn shape(g: &urdf_rs::Geometry, resolver: &FileResolver<'_>) -> Shape {
    match g {
        urdf_rs::Geometry::Box { size } => Shape::Box(Vector3::from(size.0)),
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Shape::Mesh {
            filename: filename.clone(),
            scale: scale.map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0)),
            resolution: resolver.resolve(filename),
        },
    }
}
