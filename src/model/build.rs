//! Building the [`Model`] from a [`Document`]: names to indices, the tree,
//! the merged bodies, mimic resolution, inertia lumping, mesh resolution.

use std::collections::HashMap;
use std::ops::Range;

use nalgebra::{Matrix3, Vector3};

use super::{
    Body, Coordinate, Document, Geometry, Inertial, Joint, JointType, Limits, Link, Model, Shape,
    Transform, origin_transform,
};
use crate::diagnostic::{Diagnostic, Rule};
use crate::packages::{FileResolver, PackageResolver};
use crate::xml::Element;

/// What the builder needs besides the document.
#[derive(Debug, Clone, Default)]
pub struct BuildOptions {
    /// Resolves `package://` and relative mesh paths.
    pub packages: PackageResolver,
    /// `NAME:=VALUE` arguments for a xacro input.
    pub xacro_args: Vec<(String, String)>,
}

fn attr_span(e: Option<Element<'_>>, attr: &str, fallback: Range<usize>) -> Range<usize> {
    e.and_then(|e| e.attr(attr))
        .map(|a| a.value_range.clone())
        .unwrap_or(fallback)
}

fn pose(p: &urdf_rs::Pose) -> Transform {
    origin_transform(*p.xyz, *p.rpy)
}

fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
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

impl Model {
    /// Builds the model, or returns every located reason it cannot be built.
    pub fn build(doc: &Document, options: &BuildOptions) -> Result<Model, Vec<Diagnostic>> {
        match Self::build_lenient(doc, options) {
            (Some(model), errors) if errors.is_empty() => Ok(model),
            (_, errors) => Err(errors),
        }
    }

    /// Builds what can be built, as urdfdom and Pinocchio read it, and
    /// returns every error found on the way: a joint naming a link that
    /// does not exist, a second parent, a duplicate name or a closed loop
    /// leaves that joint out of the tree; a `<mimic>` naming no usable
    /// leader is ignored (the joint is independent, as Pinocchio reads it);
    /// links not connected to the root are left out. No model only when
    /// there is no link or no root at all. `validate` runs every rule on
    /// this model so one defect does not hide the others; the other commands
    /// refuse a file with errors ([`Model::build`]).
    pub fn build_lenient(
        doc: &Document,
        options: &BuildOptions,
    ) -> (Option<Model>, Vec<Diagnostic>) {
        let mut errors = Vec::new();
        let mut notes = Vec::new();
        let robot = &doc.robot;
        let resolver = options.packages.for_file(doc.source.path());

        // Links.
        let mut link_by_name: HashMap<&str, usize> = HashMap::new();
        let mut links = Vec::with_capacity(robot.links.len());
        for (i, l) in robot.links.iter().enumerate() {
            let e = doc.link(i);
            if let Some(&first) = link_by_name.get(l.name.as_str()) {
                errors.push(
                    Diagnostic::new(
                        Rule::DuplicateName,
                        attr_span(Some(e), "name", e.name_range()),
                        format!("link '{}' is defined twice", l.name),
                    )
                    .with_help(format!(
                        "the first definition is at {}",
                        doc.source.locate(doc.link(first).range().start)
                    )),
                );
            } else {
                link_by_name.insert(&l.name, i);
            }
            let inertial = e.child("inertial").map(|_| {
                let i = &l.inertial.inertia;
                Inertial {
                    mass: l.inertial.mass.value,
                    link_from_inertial: pose(&l.inertial.origin),
                    inertia: Matrix3::new(
                        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
                    ),
                }
            });
            let geometries = |kind: &str, items: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)>| {
                // Sized from `items`: collecting the zip with a filter would
                // reserve four per link.
                let mut out = Vec::with_capacity(items.len());
                out.extend(items.into_iter().zip(e.children_named(kind)).map(
                    |((origin, g), el)| Geometry {
                        link_from_geometry: pose(origin),
                        shape: shape(g, &resolver),
                        span: el.range(),
                    },
                ));
                out
            };
            links.push(Link {
                name: l.name.clone(),
                inertial,
                visuals: geometries(
                    "visual",
                    l.visual.iter().map(|v| (&v.origin, &v.geometry)).collect(),
                ),
                collisions: geometries(
                    "collision",
                    l.collision
                        .iter()
                        .map(|c| (&c.origin, &c.geometry))
                        .collect(),
                ),
                span: e.range(),
            });
        }

        // Joints.
        let mut joint_by_name: HashMap<&str, usize> = HashMap::new();
        let mut joints = Vec::with_capacity(robot.joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
        for (i, j) in robot.joints.iter().enumerate() {
            let e = doc.joint(i);
            if let Some(&first) = joint_by_name.get(j.name.as_str()) {
                errors.push(
                    Diagnostic::new(
                        Rule::DuplicateName,
                        attr_span(Some(e), "name", e.name_range()),
                        format!("joint '{}' is defined twice", j.name),
                    )
                    .with_help(format!(
                        "the first definition is at {}",
                        doc.source.locate(doc.joint(first).range().start)
                    )),
                );
            } else {
                joint_by_name.insert(&j.name, i);
            }
            let mut end = |which: &str, name: &str| -> Option<usize> {
                let found = link_by_name.get(name).copied();
                if found.is_none() {
                    errors.push(
                        Diagnostic::new(
                            Rule::UndefinedLink,
                            attr_span(e.child(which), "link", e.name_range()),
                            format!(
                                "joint '{}' names {which} link '{name}', which is not defined",
                                j.name
                            ),
                        )
                        .with_help("define the link with <link name=\"...\"> or correct the name"),
                    );
                }
                found
            };
            let parent = end("parent", &j.parent.link);
            let child = end("child", &j.child.link);
            let joint_type = match j.joint_type {
                urdf_rs::JointType::Revolute => JointType::Revolute,
                urdf_rs::JointType::Continuous => JointType::Continuous,
                urdf_rs::JointType::Prismatic => JointType::Prismatic,
                urdf_rs::JointType::Fixed => JointType::Fixed,
                urdf_rs::JointType::Floating => JointType::Floating,
                urdf_rs::JointType::Planar => JointType::Planar,
                // The document checks refuse every other type.
                urdf_rs::JointType::Spherical => JointType::Fixed,
            };
            if matches!(joint_type, JointType::Floating | JointType::Planar) {
                notes.push(
                    Diagnostic::new(
                        Rule::FloatingOrPlanarJoint,
                        attr_span(Some(e), "type", e.name_range()),
                        format!(
                            "joint '{}' is {}; it is treated as fixed",
                            j.name,
                            joint_type.as_str()
                        ),
                    )
                    .with_help(
                        "model the free motion with prismatic and revolute joints if it matters",
                    ),
                );
            }
            let axis_written = Vector3::from(j.axis.xyz.0);
            let origin_ok = finite(&*j.origin.xyz) && finite(&*j.origin.rpy);
            if !origin_ok {
                errors.push(Diagnostic::new(
                    Rule::NonFiniteValue,
                    e.child("origin").map_or(e.name_range(), |o| o.range()),
                    format!("joint '{}' has a non-finite origin", j.name),
                ));
            }
            let norm = axis_written.norm();
            if joint_type.is_moving() && !(norm.is_finite() && norm > 1e-12) {
                errors.push(
                    Diagnostic::new(
                        Rule::ZeroJointAxis,
                        attr_span(e.child("axis"), "xyz", e.name_range()),
                        format!(
                            "joint '{}' has axis ({} {} {}), which has no direction",
                            j.name, axis_written.x, axis_written.y, axis_written.z
                        ),
                    )
                    .with_help(
                        "give the axis as a unit vector in the joint frame, e.g. xyz=\"0 0 1\"",
                    ),
                );
            }
            let axis = if norm > 0.0 && norm.is_finite() {
                axis_written / norm
            } else {
                Vector3::x()
            };
            let limits = e.child("limit").map(|_| Limits {
                lower: finite_or(j.limit.lower, 0.0),
                upper: finite_or(j.limit.upper, 0.0),
                effort: j.limit.effort,
                velocity: j.limit.velocity,
            });
            if let (Some(p), Some(c)) = (parent, child) {
                if let Some(previous) = parent_joint[c] {
                    errors.push(
                        Diagnostic::new(
                            Rule::MultipleParents,
                            attr_span(e.child("child"), "link", e.name_range()),
                            format!(
                                "link '{}' is the child of joint '{}' and of joint '{}'",
                                j.child.link, robot.joints[previous].name, j.name
                            ),
                        )
                        .with_help("a URDF is a tree: every link has at most one parent joint (closed loops cannot be expressed)"),
                    );
                } else {
                    parent_joint[c] = Some(i);
                    child_joints[p].push(i);
                }
            }
            joints.push(Joint {
                name: j.name.clone(),
                joint_type,
                parent_link: parent.unwrap_or(0),
                child_link: child.unwrap_or(0),
                parent_from_joint: pose(&j.origin),
                axis,
                axis_written,
                limits,
                coordinate: Coordinate::None,
                mimic: j.mimic.as_ref().map(|m| {
                    (
                        m.joint.clone(),
                        m.multiplier.unwrap_or(1.0),
                        m.offset.unwrap_or(0.0),
                    )
                }),
                span: e.range(),
            });
        }
        if links.is_empty() {
            errors.push(Diagnostic::new(
                Rule::MissingElement,
                doc.root().name_range(),
                "the robot has no links",
            ));
            return (None, errors);
        }

        // Roots: the largest tree wins, ties to the earlier declaration.
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let subtree_size = |root: usize| {
            let mut n = 0;
            let mut stack = vec![root];
            while let Some(l) = stack.pop() {
                n += 1;
                stack.extend(child_joints[l].iter().map(|&j| joints[j].child_link));
            }
            n
        };
        let Some(&root_link) = roots
            .iter()
            .max_by_key(|&&r| (subtree_size(r), std::cmp::Reverse(r)))
        else {
            let j = (0..joints.len()).next().unwrap_or(0);
            errors.push(
                Diagnostic::new(
                    Rule::MultipleParents,
                    joints.get(j).map_or(doc.root().name_range(), |j| j.span.clone()),
                    "every link has a parent joint: the joints form a closed loop and there is no root link",
                )
                .with_help("a URDF is a tree; remove the joint that closes the loop"),
            );
            return (None, errors);
        };
        if roots.len() > 1 {
            let others: Vec<&str> = roots
                .iter()
                .filter(|&&r| r != root_link)
                .map(|&r| links[r].name.as_str())
                .collect();
            for &r in roots.iter().filter(|&&r| r != root_link) {
                notes.push(
                    Diagnostic::new(
                        Rule::MultipleRoots,
                        attr_span(Some(doc.link(r)), "name", links[r].span.clone()),
                        format!(
                            "link '{}' is not connected to the tree rooted at '{}'",
                            links[r].name, links[root_link].name
                        ),
                    )
                    .with_help(format!(
                        "connect it with a joint; the model uses root '{}' and ignores {}",
                        links[root_link].name,
                        others.join(", ")
                    )),
                );
            }
        }

        // Depth-first over the tree: bodies and model order.
        let mut bodies = vec![Body {
            link: root_link,
            joint: None,
            parent: None,
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }];
        let mut link_in_body: Vec<Option<(usize, Transform)>> = vec![None; links.len()];
        link_in_body[root_link] = Some((0, Transform::identity()));
        let mut moving_joints = Vec::new();
        // Children in joint-name order: urdfdom keeps joints in a map keyed by
        // name and Pinocchio walks them so; matching it makes our coordinate
        // order Pinocchio's.
        let children_by_name = |l: usize| {
            let mut c = child_joints[l].clone();
            c.sort_by(|&a, &b| joints[b].name.cmp(&joints[a].name));
            c
        };
        let mut stack: Vec<usize> = children_by_name(root_link);
        while let Some(j) = stack.pop() {
            let joint = &joints[j];
            let Some((parent_body, body_from_parent)) = link_in_body[joint.parent_link] else {
                continue;
            };
            let child = joint.child_link;
            if joint.joint_type.is_moving() {
                moving_joints.push(j);
                bodies.push(Body {
                    link: child,
                    joint: Some(j),
                    parent: Some(parent_body),
                    mass: 0.0,
                    com: Vector3::zeros(),
                    inertia: Matrix3::zeros(),
                });
                link_in_body[child] = Some((bodies.len() - 1, Transform::identity()));
            } else {
                link_in_body[child] =
                    Some((parent_body, body_from_parent * joint.parent_from_joint));
            }
            stack.extend(children_by_name(child));
        }
        // Links that have a parent but hang from no root: a closed loop.
        // (Links below another root are the multiple-roots note's.)
        let mut below_a_root = vec![false; links.len()];
        let mut stack = roots.clone();
        while let Some(l) = stack.pop() {
            below_a_root[l] = true;
            stack.extend(child_joints[l].iter().map(|&j| joints[j].child_link));
        }
        let mut reported = vec![false; links.len()];
        for l in 0..links.len() {
            if below_a_root[l] || reported[l] {
                continue;
            }
            let Some(j) = parent_joint[l] else { continue };
            // Mark the whole loop, so it is reported once.
            let mut k = l;
            while !reported[k] {
                reported[k] = true;
                match parent_joint[k] {
                    Some(pj) => k = joints[pj].parent_link,
                    None => break,
                }
            }
            errors.push(
                Diagnostic::new(
                    Rule::MultipleParents,
                    joints[j].span.clone(),
                    format!(
                        "joint '{}' is part of a closed loop of joints connected to no root link",
                        joints[j].name
                    ),
                )
                .with_help("a URDF is a tree; remove the joint that closes the loop"),
            );
        }

        // Mimic tags that name no usable leader are reported and ignored
        // (the joint is then independent, as Pinocchio reads it); the rest
        // follow their independent leader.
        let moving: Vec<bool> = (0..joints.len())
            .map(|j| moving_joints.contains(&j))
            .collect();
        let broken: Vec<usize> = moving_joints
            .iter()
            .copied()
            .filter_map(|j| {
                let d = check_mimic_leader(doc, &joints, &joint_by_name, &moving, j).err()?;
                errors.push(d);
                Some(j)
            })
            .collect();
        for j in broken {
            joints[j].mimic = None;
        }
        let (cyclic, cycle_errors) = mimic_cycles(doc, &joints, &joint_by_name);
        errors.extend(cycle_errors);
        for j in cyclic {
            joints[j].mimic = None;
        }
        let mut coordinates = Vec::new();
        for &j in &moving_joints {
            if joints[j].mimic.is_none() {
                joints[j].coordinate = Coordinate::Independent(coordinates.len());
                coordinates.push(j);
            }
        }
        for &j in &moving_joints {
            if joints[j].mimic.is_some() {
                joints[j].coordinate = resolve_mimic(&joints, &joint_by_name, j);
            }
        }

        // Inertia lumped into bodies.
        for (l, link) in links.iter().enumerate() {
            let (Some(inertial), Some((b, body_from_link))) = (link.inertial, link_in_body[l])
            else {
                continue;
            };
            add_inertia(
                &mut bodies[b],
                &(body_from_link * inertial.link_from_inertial),
                inertial.mass,
                &inertial.inertia,
            );
        }

        let model = Model {
            name: robot.name.clone(),
            path: doc.source.path().to_path_buf(),
            links,
            joints,
            root_link,
            parent_joint,
            child_joints,
            moving_joints,
            coordinates,
            bodies,
            link_in_body,
            notes,
        };
        (Some(model), errors)
    }
}

fn finite_or(v: f64, default: f64) -> f64 {
    if v.is_finite() { v } else { default }
}

/// Whether the `<mimic>` of `follower` names a moving joint of the tree;
/// else why not, located.
fn check_mimic_leader(
    doc: &Document,
    joints: &[Joint],
    by_name: &HashMap<&str, usize>,
    moving: &[bool],
    follower: usize,
) -> Result<(), Diagnostic> {
    let Some((leader_name, _, _)) = &joints[follower].mimic else {
        return Ok(());
    };
    let why = match by_name.get(leader_name.as_str()) {
        Some(&l) if moving[l] => return Ok(()),
        None => "does not exist",
        Some(&l) if joints[l].joint_type.is_moving() => "is not connected to the root link",
        Some(_) => "is not a moving joint",
    };
    Err(Diagnostic::new(
        Rule::MimicUnknownJoint,
        mimic_span(doc, follower),
        format!(
            "joint '{}' mimics '{leader_name}', which {why}; the mimic is ignored",
            joints[follower].name
        ),
    )
    .with_help("name a revolute, continuous or prismatic joint of this robot"))
}

fn mimic_span(doc: &Document, j: usize) -> Range<usize> {
    let e = doc.joint(j);
    attr_span(e.child("mimic"), "joint", e.name_range())
}

/// The joints on cycles of `<mimic>` leaders (each leader already checked
/// to exist), and one located error per cycle.
fn mimic_cycles(
    doc: &Document,
    joints: &[Joint],
    by_name: &HashMap<&str, usize>,
) -> (Vec<usize>, Vec<Diagnostic>) {
    let leader = |j: usize| {
        joints[j]
            .mimic
            .as_ref()
            .and_then(|(name, _, _)| by_name.get(name.as_str()).copied())
    };
    let mut on_cycle = vec![false; joints.len()];
    let mut errors = Vec::new();
    for start in 0..joints.len() {
        let mut path = vec![start];
        while let Some(l) = leader(path[path.len() - 1]) {
            if on_cycle[l] {
                break;
            }
            let Some(at) = path.iter().position(|&p| p == l) else {
                path.push(l);
                continue;
            };
            let cycle = &path[at..];
            let mut names: Vec<&str> = cycle.iter().map(|&c| joints[c].name.as_str()).collect();
            names.push(&joints[l].name);
            for &c in cycle {
                on_cycle[c] = true;
            }
            errors.push(
                Diagnostic::new(
                    Rule::MimicCycle,
                    mimic_span(doc, l),
                    format!(
                        "mimic joints form a cycle: {}; the mimics of the cycle are ignored",
                        names.join(" -> ")
                    ),
                )
                .with_help("one joint of the cycle must be independent (no <mimic>)"),
            );
            break;
        }
    }
    let members = (0..joints.len()).filter(|&j| on_cycle[j]).collect();
    (members, errors)
}

/// Follows `<mimic>` links from a follower whose leaders were checked to its
/// independent leader, composing multipliers and offsets.
fn resolve_mimic(joints: &[Joint], by_name: &HashMap<&str, usize>, follower: usize) -> Coordinate {
    let mut multiplier = 1.0;
    let mut offset = 0.0;
    let mut current = follower;
    loop {
        match (&joints[current].mimic, joints[current].coordinate) {
            (_, Coordinate::Independent(k)) if current != follower => {
                return Coordinate::Mimic {
                    leader: k,
                    multiplier,
                    offset,
                };
            }
            (Some((leader_name, m, o)), _) => {
                // value(current) = m * value(leader) + o
                offset += multiplier * o;
                multiplier *= m;
                match by_name.get(leader_name.as_str()) {
                    Some(&l) => current = l,
                    None => return Coordinate::None,
                }
            }
            _ => return Coordinate::None,
        }
    }
}

/// Adds a mass with its centre-of-mass frame `body_from_inertial` and
/// rotational inertia (about the centre of mass, inertial axes) to a body.
fn add_inertia(body: &mut Body, body_from_inertial: &Transform, mass: f64, inertia: &Matrix3<f64>) {
    let r = body_from_inertial.rotation.matrix();
    let c = body_from_inertial.translation.vector;
    let inertia_body = r * inertia * r.transpose();
    let total = body.mass + mass;
    if total == 0.0 {
        // Massless so far: keep the (possibly nonzero) rotational inertia.
        body.inertia += inertia_body;
        return;
    }
    let com = (body.com * body.mass + c * mass) / total;
    let shift = |m: f64, p: Vector3<f64>| {
        let d = p - com;
        m * (Matrix3::identity() * d.dot(&d) - d * d.transpose())
    };
    body.inertia = body.inertia + shift(body.mass, body.com) + inertia_body + shift(mass, c);
    body.mass = total;
    body.com = com;
}
