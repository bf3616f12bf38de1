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
    JointType, Link, LinkName, Material, Mimic, Pose, Robot, SafetyController, Texture, Vec3, Vec4,
    Visual,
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
/// reason the file cannot be read at all. A link or global material urdfdom
/// reads past (it ignores `parseLink`'s and `parseMaterial`'s verdict and
/// keeps what it read before the failure) is read the same way, and what
/// was left out is reported in `findings`.
pub(crate) fn robot(root: Element<'_>, findings: &mut Vec<Diagnostic>) -> Result<Robot> {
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
            "link" => robot.links.push(link(e, version, findings)?),
            "joint" => robot.joints.push(joint(e, version)?),
            "material" => robot.materials.push(global_material(e, findings)?),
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

/// `d`, the reason urdfdom stops reading a link, with what it then does.
fn read_past(mut d: Diagnostic, what: &str) -> Diagnostic {
    d.message = format!("{}; urdfdom {what}, and so does urdf-tool", d.message);
    d.with_help("urdfdom reads no further in the link than this: fix the element, or remove it")
}

/// A `<link>` as urdfdom's `parseLink` reads it: name, `<inertial>`, each
/// `<visual>`, each `<collision>`, in that order. urdfdom ignores the
/// verdict of `parseLink`: the first part it cannot read ends the link
/// there, and the link keeps what came before (a link without a name is
/// a link named "" with nothing in it). Each such stop is one finding.
fn link(e: Element<'_>, version: Version, findings: &mut Vec<Diagnostic>) -> Result<Link> {
    let mut link = Link {
        name: String::new(),
        inertial: Inertial::default(),
        visual: Vec::new(),
        collision: Vec::new(),
    };
    let Some(name) = e.attr_value("name") else {
        findings.push(read_past(
            missing_attr(e, "name"),
            "reads it as a link named \"\" with no inertial, visual or collision",
        ));
        return Ok(link);
    };
    link.name = name.to_string();
    if name.trim().is_empty() {
        findings.push(
            Diagnostic::new(
                Rule::MissingElement,
                e.attr("name").map_or_else(|| e.name_range(), |a| a.value_range.clone()),
                "<link name=\"\">: the link's name is empty, which robot_state_publisher and TF cannot use as a frame",
            )
            .with_help("name the link"),
        );
    }
    if let Some(i) = single(e, "inertial")? {
        let (read, stop) = inertial(i, version)?;
        link.inertial = read;
        if let Some(d) = stop {
            findings.push(read_past(
                d,
                &format!(
                    "keeps an <inertial> of mass {} kg with a zero inertia tensor and drops the link's visuals and collisions",
                    crate::units::brief(link.inertial.mass.value)
                ),
            ));
            return Ok(link);
        }
    }
    for v in e.children_named("visual") {
        match visual(v, version, findings)? {
            Ok(visual) => link.visual.push(visual),
            Err(d) => {
                findings.push(read_past(
                    d,
                    "drops this <visual>, the link's later visuals and all its collisions",
                ));
                link.visual.shrink_to_fit();
                return Ok(link);
            }
        }
    }
    for c in e.children_named("collision") {
        let read = (|| -> Result<std::result::Result<Collision, Diagnostic>> {
            let origin = match origin(c, version) {
                Ok(o) => o,
                Err(d) => return Ok(Err(d)),
            };
            Ok(shape(c, version)?.map(|geometry| Collision {
                name: c.attr_value("name").map(str::to_string),
                origin,
                geometry,
            }))
        })()?;
        match read {
            Ok(collision) => link.collision.push(collision),
            Err(d) => {
                findings.push(read_past(
                    d,
                    "drops this <collision> and the link's later collisions",
                ));
                break;
            }
        }
    }
    link.visual = exact(link.visual);
    link.collision = exact(link.collision);
    Ok(link)
}

fn missing_attr(e: Element<'_>, attr: &str) -> Diagnostic {
    Diagnostic::new(
        Rule::MissingElement,
        e.name_range(),
        format!("<{}> has no `{attr}` attribute", e.name()),
    )
}

/// `<inertial>` as urdfdom's `parseInertial` reads it, and the reason it
/// stopped if it did: the origin, then the mass (0 until read), then the
/// six inertia entries (all 0 unless every one is read). Outer `Err`: a
/// reason the file cannot be read at all.
fn inertial(i: Element<'_>, version: Version) -> Result<(Inertial, Option<Diagnostic>)> {
    let mut read = Inertial::default();
    read.mass.value = 0.0;
    read.inertia = Inertia {
        ixx: 0.0,
        ixy: 0.0,
        ixz: 0.0,
        iyy: 0.0,
        iyz: 0.0,
        izz: 0.0,
    };
    match origin(i, version) {
        Ok(o) => read.origin = o,
        Err(d) => return Ok((read, Some(d))),
    }
    let Some(mass) = single(i, "mass")? else {
        return Ok((read, Some(missing(i, "<mass>"))));
    };
    match f64_required(mass, "value") {
        Ok(m) => read.mass.value = m,
        Err(d) => return Ok((read, Some(d))),
    }
    let Some(inertia) = single(i, "inertia")? else {
        return Ok((read, Some(missing(i, "<inertia>"))));
    };
    let mut entries = [0.0; 6];
    for (value, attr) in entries
        .iter_mut()
        .zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
    {
        match f64_required(inertia, attr) {
            Ok(v) => *value = v,
            Err(d) => return Ok((read, Some(d))),
        }
    }
    let [ixx, ixy, ixz, iyy, iyz, izz] = entries;
    read.inertia = Inertia {
        ixx,
        ixy,
        ixz,
        iyy,
        iyz,
        izz,
    };
    Ok((read, None))
}

/// One `<visual>` as urdfdom's `parseVisual` reads it, or the reason it
/// drops it (inner `Err`). A `<material>` in it must have a name; one
/// urdfdom cannot read otherwise (no colour, no texture) is kept by name.
fn visual(
    v: Element<'_>,
    version: Version,
    findings: &mut Vec<Diagnostic>,
) -> Result<std::result::Result<Visual, Diagnostic>> {
    let origin = match origin(v, version) {
        Ok(o) => o,
        Err(d) => return Ok(Err(d)),
    };
    let geometry = match shape(v, version)? {
        Ok(g) => g,
        Err(d) => return Ok(Err(d)),
    };
    let material = match single(v, "material")? {
        None => None,
        Some(m) if m.attr("name").is_none() => return Ok(Err(missing_attr(m, "name"))),
        Some(m) => Some(material(m, findings)?),
    };
    Ok(Ok(Visual {
        name: v.attr_value("name").map(str::to_string),
        origin,
        geometry,
        material,
    }))
}

/// The shape of the `<geometry>` of `owner`, or why urdfdom cannot read it
/// (inner `Err`: it then drops `owner`). From URDF 1.1 on a `<capsule>` is
/// a shape (before, urdfdom reads none); from 1.2 on, shape dimensions must
/// be positive and finite. Outer `Err`: two shapes, which urdf-rs refuses.
fn shape(
    owner: Element<'_>,
    version: Version,
) -> Result<std::result::Result<Geometry, Diagnostic>> {
    let Some(g) = single(owner, "geometry")? else {
        return Ok(Err(missing(owner, "<geometry>")));
    };
    let mut shapes = g.children();
    let shape = match (shapes.next(), shapes.next()) {
        (None, _) => return Ok(Err(missing(g, "shape"))),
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
    Ok(read_shape(shape, version))
}

fn read_shape(shape: Element<'_>, version: Version) -> Result<Geometry> {
    if version >= Version::V1_2 {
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
    Ok(match shape.name() {
        "box" => Geometry::Box {
            size: vec3_required(shape, "size")?,
        },
        "cylinder" => Geometry::Cylinder {
            radius: f64_required(shape, "radius")?,
            length: f64_required(shape, "length")?,
        },
        "capsule" if version >= Version::V1_1 => Geometry::Capsule {
            radius: f64_required(shape, "radius")?,
            length: f64_required(shape, "length")?,
        },
        "capsule" => {
            return Err(Diagnostic::new(
                Rule::MalformedValue,
                shape.name_range(),
                "<capsule> is a URDF geometry from version 1.1 on, and this file is 1.0",
            ));
        }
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
                format!("<{other}> is not a URDF geometry (box, cylinder, sphere or mesh)"),
            ));
        }
    })
}

/// A global `<material>` as urdfdom reads it: one without a name is the
/// material named "" (urdfdom ignores `parseMaterial`'s verdict there).
fn global_material(e: Element<'_>, findings: &mut Vec<Diagnostic>) -> Result<Material> {
    if e.attr("name").is_none() {
        let mut d = missing_attr(e, "name");
        d.message = format!(
            "{}; urdfdom reads it as the material named \"\", which no visual can name",
            d.message
        );
        findings.push(d.with_help("name the material, or remove it"));
    }
    material(e, findings)
}

/// A `<material>`: its colour as urdfdom reads `rgba` (four numbers, each
/// in 0..1; another count is read as opaque black, a part that is not a
/// number or is out of range as no colour), its texture when it names a
/// file. Each colour urdfdom misreads is one finding.
fn material(e: Element<'_>, findings: &mut Vec<Diagnostic>) -> Result<Material> {
    let color = match single(e, "color")? {
        None => None,
        Some(c) => match c.attr("rgba") {
            None => None,
            Some(a) => {
                let parts: Vec<&str> = a.value.split_whitespace().collect();
                let numbers: Vec<Option<f64>> = parts
                    .iter()
                    .map(|p| p.parse::<f64>().ok().filter(|v| (0.0..=1.0).contains(v)))
                    .collect();
                let span = a.value_range.clone();
                if numbers.iter().any(Option::is_none) {
                    findings.push(
                        Diagnostic::new(
                            Rule::MalformedValue,
                            span,
                            format!(
                                "<color rgba=\"{}\">: each part must be a number from 0 to 1; urdfdom reads no colour, and so does urdf-tool",
                                a.value
                            ),
                        )
                        .with_help("write four numbers from 0 to 1, e.g. rgba=\"0.5 0.5 0.5 1\""),
                    );
                    None
                } else if let Ok(rgba) =
                    <[f64; 4]>::try_from(numbers.iter().flatten().copied().collect::<Vec<f64>>())
                {
                    Some(Color { rgba: Vec4(rgba) })
                } else {
                    findings.push(
                        Diagnostic::new(
                            Rule::MalformedValue,
                            span,
                            format!(
                                "<color rgba=\"{}\">: needs 4 numbers, found {}; urdfdom reads opaque black (0 0 0 1), and so does urdf-tool",
                                a.value,
                                parts.len()
                            ),
                        )
                        .with_help("write red, green, blue and alpha, e.g. rgba=\"0.5 0.5 0.5 1\""),
                    );
                    Some(Color {
                        rgba: Vec4([0.0, 0.0, 0.0, 1.0]),
                    })
                }
            }
        },
    };
    Ok(Material {
        name: e.attr_value("name").unwrap_or_default().to_string(),
        color,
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
