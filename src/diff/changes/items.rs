//! The changes of a link's `<visual>` and `<collision>` items: which old
//! item is which new one, then origin, geometry, mesh content and (when
//! asked) material of each pair; items with no partner are added or
//! removed.

use super::fields::Fields;
use super::materials::{self, Material};
use super::{Change, Ctx, Value};
use crate::diff::meshes::Comparison;
use crate::diff::side::Side;
use crate::units::shortest;
use crate::xml::Element;

/// A `<visual>` or `<collision>` as compared.
struct Item<'a> {
    origin: &'a urdf_rs::Pose,
    geometry: &'a urdf_rs::Geometry,
    /// Resolved colour and texture, for visuals that have either.
    material: Option<Material>,
    name: Option<&'a str>,
    element: Element<'a>,
}

/// The `kind` (`visual` or `collision`) items of `link`, in file order.
fn collect<'a>(side: &'a Side, link: usize, kind: &'static str) -> Vec<Item<'a>> {
    let l = &side.file.doc.robot.links[link];
    let elements: Vec<Element<'a>> = side.file.doc.link(link).children_named(kind).collect();
    if kind == "visual" {
        l.visual
            .iter()
            .zip(elements)
            .map(|(v, e)| Item {
                origin: &v.origin,
                geometry: &v.geometry,
                material: materials::resolve(&side.file.doc.robot.materials, &v.material),
                name: v.name.as_deref(),
                element: e,
            })
            .collect()
    } else {
        l.collision
            .iter()
            .zip(elements)
            .map(|(c, e)| Item {
                origin: &c.origin,
                geometry: &c.geometry,
                material: None,
                name: c.name.as_deref(),
                element: e,
            })
            .collect()
    }
}

/// The geometry's tag name.
fn shape_name(g: &urdf_rs::Geometry) -> &'static str {
    match g {
        urdf_rs::Geometry::Box { .. } => "box",
        urdf_rs::Geometry::Cylinder { .. } => "cylinder",
        urdf_rs::Geometry::Capsule { .. } => "capsule",
        urdf_rs::Geometry::Sphere { .. } => "sphere",
        urdf_rs::Geometry::Mesh { .. } => "mesh",
    }
}

/// An added or removed item, in one line.
fn describe_item(item: &Item<'_>) -> Value {
    let shape = match item.geometry {
        urdf_rs::Geometry::Box { size } => format!("box {}", Value::Numbers(size.to_vec(), "m")),
        urdf_rs::Geometry::Cylinder { radius, length } => {
            format!(
                "cylinder radius {} m, length {} m",
                shortest(*radius),
                shortest(*length)
            )
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            format!(
                "capsule radius {} m, length {} m",
                shortest(*radius),
                shortest(*length)
            )
        }
        urdf_rs::Geometry::Sphere { radius } => format!("sphere radius {} m", shortest(*radius)),
        urdf_rs::Geometry::Mesh { filename, .. } => format!("mesh {filename}"),
    };
    Value::Text(shape)
}

/// The changes of one geometry item pair (empty when they are the same).
fn item_changes(ctx: &Ctx<'_>, a: &Item<'_>, b: &Item<'_>, prefix: String) -> Vec<Change> {
    let mut f = Fields::new(a.element, b.element, prefix);
    f.origin("origin", a.origin, b.origin, &[]);
    let g = ["geometry"];
    match (a.geometry, b.geometry) {
        (urdf_rs::Geometry::Box { size: x }, urdf_rs::Geometry::Box { size: y }) => {
            if x.0 != y.0 {
                f.push(
                    "box size",
                    Value::Numbers(x.to_vec(), "m"),
                    Value::Numbers(y.to_vec(), "m"),
                    None,
                    &["geometry", "box"],
                    Some("size"),
                );
            }
        }
        (
            urdf_rs::Geometry::Cylinder {
                radius: r1,
                length: l1,
            },
            urdf_rs::Geometry::Cylinder {
                radius: r2,
                length: l2,
            },
        ) => {
            f.scalar(
                "cylinder radius",
                *r1,
                *r2,
                "m",
                &["geometry", "cylinder"],
                "radius",
            );
            f.scalar(
                "cylinder length",
                *l1,
                *l2,
                "m",
                &["geometry", "cylinder"],
                "length",
            );
        }
        (
            urdf_rs::Geometry::Capsule {
                radius: r1,
                length: l1,
            },
            urdf_rs::Geometry::Capsule {
                radius: r2,
                length: l2,
            },
        ) => {
            f.scalar(
                "capsule radius",
                *r1,
                *r2,
                "m",
                &["geometry", "capsule"],
                "radius",
            );
            f.scalar(
                "capsule length",
                *l1,
                *l2,
                "m",
                &["geometry", "capsule"],
                "length",
            );
        }
        (urdf_rs::Geometry::Sphere { radius: r1 }, urdf_rs::Geometry::Sphere { radius: r2 }) => {
            f.scalar(
                "sphere radius",
                *r1,
                *r2,
                "m",
                &["geometry", "sphere"],
                "radius",
            );
        }
        (
            urdf_rs::Geometry::Mesh {
                filename: m1,
                scale: s1,
            },
            urdf_rs::Geometry::Mesh {
                filename: m2,
                scale: s2,
            },
        ) => {
            let mesh = ["geometry", "mesh"];
            let content = ctx.meshes.compare(m1, m2);
            if let Comparison::Unknown(why) = &content
                && !ctx.tentative
            {
                ctx.notes
                    .borrow_mut()
                    .push(format!("mesh content of `{m2}` not compared: {why}"));
            }
            if m1 != m2 {
                let detail = match &content {
                    Comparison::Same => Some("same content".to_string()),
                    _ => None,
                };
                f.push(
                    "mesh filename",
                    Value::Text(m1.clone()),
                    Value::Text(m2.clone()),
                    detail,
                    &mesh,
                    Some("filename"),
                );
            }
            let scale = |s: &Option<urdf_rs::Vec3>| s.map_or([1.0; 3], |s| s.0);
            if scale(s1) != scale(s2) {
                f.push(
                    "mesh scale",
                    Value::Numbers(scale(s1).to_vec(), ""),
                    Value::Numbers(scale(s2).to_vec(), ""),
                    None,
                    &mesh,
                    Some("scale"),
                );
            }
            if let Comparison::Changed { old, new } = content {
                f.push(
                    "mesh content",
                    Value::Text(format!("sha256 {old}")),
                    Value::Text(format!("sha256 {new}")),
                    Some("the mesh file's bytes differ".into()),
                    &mesh,
                    Some("filename"),
                );
            }
        }
        (x, y) => {
            f.push(
                "geometry",
                Value::Text(shape_name(x).into()),
                Value::Text(shape_name(y).into()),
                None,
                &g,
                None,
            );
        }
    }
    if ctx.materials && a.material != b.material {
        f.push(
            "material",
            materials::describe(&a.material),
            materials::describe(&b.material),
            None,
            &["material"],
            None,
        );
    }
    f.out
}

/// Pairs old and new items: identical ones first (order does not matter),
/// then same-named, then the rest in order; leftovers are added or removed.
fn pair_items(
    ctx: &Ctx<'_>,
    a: &[Item<'_>],
    b: &[Item<'_>],
) -> Vec<(Option<usize>, Option<usize>)> {
    let mut used_a = vec![false; a.len()];
    let mut used_b = vec![false; b.len()];
    let mut pairs = Vec::new();
    for (i, x) in a.iter().enumerate() {
        if let Some(j) = (0..b.len())
            .find(|&j| !used_b[j] && item_changes(ctx, x, &b[j], String::new()).is_empty())
        {
            used_a[i] = true;
            used_b[j] = true;
            pairs.push((Some(i), Some(j)));
        }
    }
    for (i, x) in a.iter().enumerate() {
        if used_a[i] || x.name.is_none() {
            continue;
        }
        if let Some(j) = (0..b.len()).find(|&j| !used_b[j] && b[j].name == x.name) {
            used_a[i] = true;
            used_b[j] = true;
            pairs.push((Some(i), Some(j)));
        }
    }
    let rest_b: Vec<usize> = (0..b.len()).filter(|&j| !used_b[j]).collect();
    let rest_a: Vec<usize> = (0..a.len()).filter(|&i| !used_a[i]).collect();
    for k in 0..rest_a.len().max(rest_b.len()) {
        pairs.push((rest_a.get(k).copied(), rest_b.get(k).copied()));
    }
    pairs
}

/// `visual 'name'`, or `visual[index]` for an unnamed one.
fn item_label(kind: &str, index: usize, item: &Item<'_>) -> String {
    match item.name {
        Some(name) => format!("{kind} '{name}'"),
        None => format!("{kind}[{index}]"),
    }
}

/// Adds to `out` the changes of link `o`'s (old) `kind` items against link
/// `n`'s (new): `kind` is `visual` or `collision`.
pub(super) fn items(ctx: &Ctx<'_>, o: usize, n: usize, kind: &'static str, out: &mut Vec<Change>) {
    let (ae, be) = (ctx.old.file.doc.link(o), ctx.new.file.doc.link(n));
    let (xs, ys) = (collect(ctx.old, o, kind), collect(ctx.new, n, kind));
    for (i, j) in pair_items(ctx, &xs, &ys) {
        match (i, j) {
            (Some(i), Some(j)) => {
                let label = item_label(kind, j, &ys[j]);
                out.extend(item_changes(ctx, &xs[i], &ys[j], format!("{label} ")));
            }
            (Some(i), None) => out.push(Change {
                field: item_label(kind, i, &xs[i]),
                old: describe_item(&xs[i]),
                new: Value::Absent,
                detail: Some("removed".into()),
                old_span: Some(xs[i].element.name_range()),
                new_span: Some(be.name_range()),
            }),
            (None, Some(j)) => out.push(Change {
                field: item_label(kind, j, &ys[j]),
                old: Value::Absent,
                new: describe_item(&ys[j]),
                detail: Some("added".into()),
                old_span: Some(ae.name_range()),
                new_span: Some(ys[j].element.name_range()),
            }),
            (None, None) => {}
        }
    }
}
