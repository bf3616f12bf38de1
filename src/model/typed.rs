//! urdf-rs's typed robot ([`urdf_rs::Robot`]) built from our XML tree,
//! without calling urdf-rs's parser.
//!
//! Why: `urdf_rs::read_from_string` parses the text with RustyXML, writes it
//! back out re-sorted and parses that again with serde-xml-rs. On a 1.3 MB,
//! 2000-link file that was 173 of the 186 ms spent reading it and most of a
//! 77 MB peak, while the element tree we build anyway (for spans) already
//! holds every value, checked and located by the document checks. So the
//! typed value is read from that tree here, with urdf-rs 0.10's semantics:
//! its defaults for absent elements and attributes, its URDF-version rules
//! (`quat_xyzw` from 1.1, unbounded limits and positive shapes from 1.2) and
//! its refusals, each turned into a located diagnostic. The integration test
//! `typed` compares the result with `urdf_rs::read_from_string` on every
//! fixture and reference robot, and lists where the two differ on purpose.
//!
//! Owns the mapping from elements to urdf-rs's types; not the checks that
//! give the friendlier messages first (those are the document checks).

use urdf_rs::{
    Axis, Calibration, Collision, Color, Dynamics, Geometry, Inertia, Inertial, Joint, JointLimit,
    JointType, Link, LinkName, Mass, Material, Mimic, Pose, Robot, SafetyController, Texture, Vec3,
    Vec4, Visual,
};

use crate::diagnostic::{Diagnostic, Rule};
use crate::xml::Element;

/// The URDF version of `<robot version="...">`, read as urdf-rs and urdfdom
/// do: `major.minor`; absent or malformed is 1.0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Version(u32, u32);

impl Version {
    /// `quat_xyzw` on `<origin>`.
    const V1_1: Self = Self(1, 1);
    /// Unbounded defaults, `acceleration`, `deceleration`, `jerk` on
    /// `<limit>`; positive finite shape dimensions.
    const V1_2: Self = Self(1, 2);

    fn of(robot: Element<'_>) -> Self {
        robot
            .attr_value("version")
            .and_then(|v| {
                let (major, minor) = v.trim().split_once('.')?;
                Some(Self(major.parse().ok()?, minor.parse().ok()?))
            })
            .unwrap_or(Self(1, 0))
    }
}

type Result<T> = std::result::Result<T, Diagnostic>;

/// Builds urdf-rs's typed robot from the `<robot>` element, or the first
/// reason urdf-rs would refuse the file.
pub(crate) fn robot(root: Element<'_>) -> Result<Robot> {
    let version = Version::of(root);
    let mut robot = Robot {
        name: root.attr_value("name").unwrap_or_default().to_string(),
        version: root.attr_value("version").map(str::to_string),
        links: Vec::with_capacity(root.children_named("link").count()),
        joints: Vec::with_capacity(root.children_named("joint").count()),
        materials: Vec::with_capacity(root.children_named("material").count()),
    };
    for e in root.children() {
        match e.name() {
            "link" => robot.links.push(link(e, version)?),
            "joint" => robot.joints.push(joint(e, version)?),
            "material" => robot.materials.push(material(e)?),
            _ => {}
        }
    }
    Ok(robot)
}

/// `v` without spare capacity: a filtered `collect` reserves four slots, and
/// a link usually has one visual and one collision.
fn exact<T>(mut v: Vec<T>) -> Vec<T> {
    v.shrink_to_fit();
    v
}

fn missing(e: Element<'_>, what: &str) -> Diagnostic {
    Diagnostic::new(
        Rule::MissingElement,
        e.name_range(),
        format!("<{}> has no {what}, which urdf-rs requires", e.name()),
    )
}

fn invalid(e: Element<'_>, attr: &str, why: String) -> Diagnostic {
    let span = e
        .attr(attr)
        .map_or_else(|| e.name_range(), |a| a.value_range.clone());
    Diagnostic::new(Rule::MalformedValue, span, format!("<{}>: {why}", e.name()))
}

/// The `<name>` child of `e` if there is one. urdf-rs (serde) refuses a
/// second one where it reads a single element; urdfdom would take the first.
fn single<'e>(e: Element<'e>, name: &str) -> Result<Option<Element<'e>>> {
    let mut found = e.children().filter(|c| c.name() == name);
    let first = found.next();
    match found.next() {
        None => Ok(first),
        Some(second) => Err(Diagnostic::new(
            Rule::MalformedValue,
            second.name_range(),
            format!(
                "<{}> has more than one <{name}>, which urdf-rs refuses",
                e.name()
            ),
        )
        .with_help(format!("keep one <{name}>"))),
    }
}

fn string(e: Element<'_>, attr: &str) -> Result<String> {
    e.attr_value(attr)
        .map(str::to_string)
        .ok_or_else(|| missing(e, &format!("`{attr}` attribute")))
}

/// One number as urdf-rs reads it (`trim`, then Rust's `f64` syntax).
fn parse_f64(e: Element<'_>, attr: &str, value: &str) -> Result<f64> {
    value
        .trim()
        .parse()
        .map_err(|_| invalid(e, attr, format!("`{attr}` is not a number: `{value}`")))
}

fn opt_f64(e: Element<'_>, attr: &str) -> Result<Option<f64>> {
    e.attr_value(attr)
        .map(|v| parse_f64(e, attr, v))
        .transpose()
}

fn f64_or(e: Element<'_>, attr: &str, default: f64) -> Result<f64> {
    Ok(opt_f64(e, attr)?.unwrap_or(default))
}

fn f64_required(e: Element<'_>, attr: &str) -> Result<f64> {
    opt_f64(e, attr)?.ok_or_else(|| missing(e, &format!("`{attr}` attribute")))
}

/// `N` numbers as urdf-rs reads a vector: the whitespace-separated parts
/// that parse, of which there must be exactly `N`.
fn numbers<const N: usize>(e: Element<'_>, attr: &str, value: &str) -> Result<[f64; N]> {
    let parsed: Vec<f64> = value
        .split_whitespace()
        .filter_map(|s| s.parse().ok())
        .collect();
    <[f64; N]>::try_from(parsed).map_err(|parsed| {
        invalid(
            e,
            attr,
            format!("`{attr}` needs {N} numbers, found {}", parsed.len()),
        )
    })
}

fn vec3(e: Element<'_>, attr: &str) -> Result<Option<Vec3>> {
    e.attr_value(attr)
        .map(|v| numbers(e, attr, v).map(Vec3))
        .transpose()
}

fn vec3_required(e: Element<'_>, attr: &str) -> Result<Vec3> {
    vec3(e, attr)?.ok_or_else(|| missing(e, &format!("`{attr}` attribute")))
}

/// `<origin>` of `parent`, the identity when absent. From URDF 1.1 on, a
/// `quat_xyzw` orientation becomes the `rpy` urdf-rs stores; before, it is
/// ignored (as urdfdom does).
fn origin(parent: Element<'_>, version: Version) -> Result<Pose> {
    let Some(o) = single(parent, "origin")? else {
        return Ok(Pose::default());
    };
    let xyz = vec3(o, "xyz")?.unwrap_or_default();
    let mut rpy = vec3(o, "rpy")?.unwrap_or_default();
    if let Some(quat) = o
        .attr_value("quat_xyzw")
        .filter(|_| version >= Version::V1_1)
    {
        if o.attr("rpy").is_some() {
            return Err(invalid(
                o,
                "quat_xyzw",
                "both `rpy` and `quat_xyzw` are given; use one or the other".to_string(),
            ));
        }
        let values = quat
            .split_whitespace()
            .map(str::parse::<f64>)
            .collect::<std::result::Result<Vec<_>, _>>()
            .ok()
            .and_then(|v| <[f64; 4]>::try_from(v).ok())
            .ok_or_else(|| {
                invalid(
                    o,
                    "quat_xyzw",
                    format!("`quat_xyzw` must be four numbers: `{quat}`"),
                )
            })?;
        rpy = Vec3(quaternion_to_rpy(values));
    }
    Ok(Pose { xyz, rpy })
}

/// Roll, pitch, yaw of a quaternion (x, y, z, w), as urdfdom_headers'
/// `urdf::Rotation::getRPY` and urdf-rs compute them (the same operations in
/// the same order, so the same bits).
fn quaternion_to_rpy([x, y, z, w]: [f64; 4]) -> [f64; 3] {
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    let [x, y, z, w] = if norm > 0.0 {
        [x / norm, y / norm, z / norm, w / norm]
    } else {
        [0.0, 0.0, 0.0, 1.0]
    };
    let sin_pitch = -2.0 * (x * z - w * y);
    if sin_pitch <= -0.99999 {
        [0.0, -std::f64::consts::FRAC_PI_2, 2.0 * x.atan2(-y)]
    } else if sin_pitch >= 0.99999 {
        [0.0, std::f64::consts::FRAC_PI_2, 2.0 * (-x).atan2(y)]
    } else {
        let (sqx, sqy, sqz, sqw) = (x * x, y * y, z * z, w * w);
        [
            (2.0 * (y * z + w * x)).atan2(sqw - sqx - sqy + sqz),
            sin_pitch.asin(),
            (2.0 * (x * y + w * z)).atan2(sqw + sqx - sqy - sqz),
        ]
    }
}

fn link(e: Element<'_>, version: Version) -> Result<Link> {
    let inertial = match single(e, "inertial")? {
        None => Inertial::default(),
        Some(i) => {
            let mass = single(i, "mass")?.ok_or_else(|| missing(i, "<mass>"))?;
            let inertia = single(i, "inertia")?.ok_or_else(|| missing(i, "<inertia>"))?;
            Inertial {
                origin: origin(i, version)?,
                mass: Mass {
                    value: f64_required(mass, "value")?,
                },
                inertia: Inertia {
                    ixx: f64_required(inertia, "ixx")?,
                    ixy: f64_required(inertia, "ixy")?,
                    ixz: f64_required(inertia, "ixz")?,
                    iyy: f64_required(inertia, "iyy")?,
                    iyz: f64_required(inertia, "iyz")?,
                    izz: f64_required(inertia, "izz")?,
                },
            }
        }
    };
    let visual = e
        .children_named("visual")
        .map(|v| {
            Ok(Visual {
                name: v.attr_value("name").map(str::to_string),
                origin: origin(v, version)?,
                geometry: geometry(v, version)?,
                material: single(v, "material")?.map(material).transpose()?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let collision = e
        .children_named("collision")
        .map(|c| {
            Ok(Collision {
                name: c.attr_value("name").map(str::to_string),
                origin: origin(c, version)?,
                geometry: geometry(c, version)?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Link {
        name: string(e, "name")?,
        inertial,
        visual: exact(visual),
        collision: exact(collision),
    })
}

/// The shape of `<geometry>`: its one element. From URDF 1.2 on, shape
/// dimensions must be positive and finite.
fn geometry(owner: Element<'_>, version: Version) -> Result<Geometry> {
    let g = single(owner, "geometry")?.ok_or_else(|| missing(owner, "<geometry>"))?;
    if version >= Version::V1_2 {
        for shape in g.children() {
            let attrs: &[&str] = match shape.name() {
                "sphere" => &["radius"],
                "box" => &["size"],
                "cylinder" | "capsule" => &["radius", "length"],
                _ => &[],
            };
            for &attr in attrs {
                let Some(value) = shape.attr_value(attr) else {
                    continue;
                };
                if !value
                    .split_whitespace()
                    .filter_map(|v| v.parse::<f64>().ok())
                    .all(|v| v.is_finite() && v > 0.0)
                {
                    return Err(invalid(
                        shape,
                        attr,
                        format!("`{attr}` must be positive and finite from URDF 1.2 on"),
                    ));
                }
            }
        }
    }
    let mut shapes = g.children();
    let shape = match (shapes.next(), shapes.next()) {
        (None, _) => return Err(missing(g, "shape")),
        (Some(shape), None) => shape,
        (Some(_), Some(second)) => {
            return Err(Diagnostic::new(
                Rule::MalformedValue,
                second.name_range(),
                "<geometry> has more than one shape, which urdf-rs refuses",
            )
            .with_help(
                "keep one shape; a link can have several <visual> or <collision> elements",
            ));
        }
    };
    Ok(match shape.name() {
        "box" => Geometry::Box {
            size: vec3_required(shape, "size")?,
        },
        "cylinder" => Geometry::Cylinder {
            radius: f64_required(shape, "radius")?,
            length: f64_required(shape, "length")?,
        },
        "capsule" => Geometry::Capsule {
            radius: f64_required(shape, "radius")?,
            length: f64_required(shape, "length")?,
        },
        "sphere" => Geometry::Sphere {
            radius: f64_required(shape, "radius")?,
        },
        "mesh" => Geometry::Mesh {
            filename: string(shape, "filename")?,
            scale: vec3(shape, "scale")?,
        },
        other => {
            return Err(Diagnostic::new(
                Rule::MalformedValue,
                shape.name_range(),
                format!("<{other}> is not a URDF geometry"),
            ));
        }
    })
}

fn material(e: Element<'_>) -> Result<Material> {
    Ok(Material {
        name: string(e, "name")?,
        color: single(e, "color")?
            .map(|c| {
                let rgba = c.attr_value("rgba").ok_or_else(|| missing(c, "`rgba`"))?;
                Ok(Color {
                    rgba: Vec4(numbers(c, "rgba", rgba)?),
                })
            })
            .transpose()?,
        // urdfdom reads a <texture> without `filename` as no texture (and
        // so does Pinocchio); urdf-rs refuses the file. Read as urdfdom
        // does: the `texture-without-filename` rule reports it.
        texture: single(e, "texture")?.and_then(|t| {
            t.attr_value("filename").map(|f| Texture {
                filename: f.to_string(),
            })
        }),
    })
}

fn joint(e: Element<'_>, version: Version) -> Result<Joint> {
    let name = string(e, "name")?;
    let joint_type = match e.attr_value("type") {
        Some("revolute") => JointType::Revolute,
        Some("continuous") => JointType::Continuous,
        Some("prismatic") => JointType::Prismatic,
        Some("fixed") => JointType::Fixed,
        Some("floating") => JointType::Floating,
        Some("planar") => JointType::Planar,
        Some("spherical") => JointType::Spherical,
        Some(other) => {
            return Err(invalid(e, "type", format!("unknown joint type `{other}`")));
        }
        None => return Err(missing(e, "`type` attribute")),
    };
    let end = |which: &str| -> Result<LinkName> {
        let c = e
            .child(which)
            .ok_or_else(|| missing(e, &format!("<{which}>")))?;
        Ok(LinkName {
            link: string(c, "link")?,
        })
    };
    Ok(Joint {
        joint_type,
        origin: origin(e, version)?,
        parent: end("parent")?,
        child: end("child")?,
        axis: match single(e, "axis")? {
            Some(a) => Axis {
                xyz: vec3_required(a, "xyz")?,
            },
            None => Axis::default(),
        },
        limit: match single(e, "limit")? {
            Some(l) => limit(l, version, &name)?,
            None => JointLimit::default(),
        },
        calibration: single(e, "calibration")?
            .map(|c| {
                Ok(Calibration {
                    rising: opt_f64(c, "rising")?,
                    falling: opt_f64(c, "falling")?,
                })
            })
            .transpose()?,
        dynamics: single(e, "dynamics")?
            .map(|d| {
                Ok(Dynamics {
                    damping: f64_or(d, "damping", 0.0)?,
                    friction: f64_or(d, "friction", 0.0)?,
                })
            })
            .transpose()?,
        mimic: single(e, "mimic")?
            .map(|m| {
                Ok(Mimic {
                    joint: string(m, "joint")?,
                    multiplier: opt_f64(m, "multiplier")?,
                    offset: opt_f64(m, "offset")?,
                })
            })
            .transpose()?,
        safety_controller: single(e, "safety_controller")?
            .map(|s| {
                Ok(SafetyController {
                    soft_lower_limit: f64_or(s, "soft_lower_limit", 0.0)?,
                    soft_upper_limit: f64_or(s, "soft_upper_limit", 0.0)?,
                    k_position: f64_or(s, "k_position", 0.0)?,
                    k_velocity: f64_required(s, "k_velocity")?,
                })
            })
            .transpose()?,
        name,
    })
}

/// `<limit>`. Before URDF 1.2: absent positions and effort are 0, velocity is
/// required, and acceleration, deceleration and jerk are ignored (infinite).
/// From 1.2 on: an absent value is unbounded, deceleration defaults to
/// acceleration, and NaN, negative rates and `upper < lower` are refused.
fn limit(l: Element<'_>, version: Version, joint: &str) -> Result<JointLimit> {
    if version < Version::V1_2 {
        return Ok(JointLimit {
            lower: f64_or(l, "lower", 0.0)?,
            upper: f64_or(l, "upper", 0.0)?,
            effort: f64_or(l, "effort", 0.0)?,
            velocity: f64_required(l, "velocity")?,
            ..JointLimit::default()
        });
    }
    let value = |attr: &str| -> Result<Option<f64>> {
        match opt_f64(l, attr)? {
            Some(v) if v.is_nan() => Err(invalid(
                l,
                attr,
                format!("joint '{joint}': `{attr}` is NaN"),
            )),
            v => Ok(v),
        }
    };
    let lower = value("lower")?;
    let upper = value("upper")?;
    if let (Some(lower), Some(upper)) = (lower, upper)
        && upper < lower
    {
        return Err(invalid(
            l,
            "upper",
            format!(
                "joint '{joint}': upper limit {upper} is below lower limit {lower} (refused from URDF 1.2 on)"
            ),
        ));
    }
    let mut rates = [f64::INFINITY; 5];
    for (rate, attr) in
        rates
            .iter_mut()
            .zip(["effort", "velocity", "acceleration", "deceleration", "jerk"])
    {
        if let Some(v) = value(attr)? {
            if v < 0.0 {
                return Err(invalid(
                    l,
                    attr,
                    format!("joint '{joint}': `{attr}` is negative (refused from URDF 1.2 on)"),
                ));
            }
            *rate = v;
        }
    }
    let [effort, velocity, acceleration, deceleration, jerk] = rates;
    Ok(JointLimit {
        lower: lower.unwrap_or(f64::NEG_INFINITY),
        upper: upper.unwrap_or(f64::INFINITY),
        effort,
        velocity,
        acceleration,
        deceleration: if l.attr("deceleration").is_some() {
            deceleration
        } else {
            acceleration
        },
        jerk,
    })
}
