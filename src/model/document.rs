//! A parsed URDF file: its text, its XML tree with spans, and urdf-rs's typed
//! robot read from that tree (see `typed`).
//!
//! Owns the checks that decide whether a file can be read at all (XML
//! syntax, the `<robot>` root, required elements, numbers that do not parse,
//! unknown joint types, unexpanded xacro). Those are fatal: they come back as
//! located diagnostics and the caller exits 2. Everything a usable file can
//! still get wrong is left to the model builder and the lint rules.

use crate::diagnostic::{Diagnostic, Rule};
use crate::source::{Source, SourceError};
use crate::xml::{self, Element, Tree, XmlLimits};

/// A URDF file that parsed.
#[derive(Debug, Clone)]
pub struct Document {
    /// The URDF text (for a xacro input: its expansion, see
    /// [`crate::robot_file`]).
    pub source: Source,
    /// The XML tree of `source`; [`Document::root`] reads it.
    pub tree: Tree,
    /// urdf-rs's typed view, built from the tree; `robot.links[i]` is
    /// `self.link(i)`.
    pub robot: urdf_rs::Robot,
    /// Tree indices of the `<link>` and `<joint>` children of `<robot>`.
    link_children: Vec<u32>,
    joint_children: Vec<u32>,
}

/// A file that could not be read as a URDF, with why, located.
#[derive(Debug)]
pub struct Unreadable {
    /// The text the diagnostics point into.
    pub source: Source,
    /// Why the file cannot be read, each located in `source`.
    pub diagnostics: Vec<Diagnostic>,
}

/// Why a file could not be loaded as a [`Document`].
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read as text (I/O, size limit, UTF-8).
    #[error(transparent)]
    Source(#[from] SourceError),
    /// The text is not a readable URDF (fatal diagnostics).
    #[error("{}", render_unreadable(.0))]
    Invalid(Box<Unreadable>),
    /// The file is well formed but describes no robot: an expanded xacro
    /// file with no `<robot>` root or no `<link>`, a library of macros or
    /// properties that robot files include.
    #[error(
        "{}: not a robot: {why}; check the robot files that include it",
        crate::source::display_path(path)
    )]
    NotARobot {
        /// The file.
        path: std::path::PathBuf,
        /// Why it is none.
        why: String,
    },
}

fn render_unreadable(u: &Unreadable) -> String {
    u.diagnostics
        .iter()
        .map(|d| d.render_short(&u.source))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The joint `type` values URDF defines; any other is fatal.
pub const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
];

impl Document {
    /// Parses a source already in memory.
    pub fn parse(source: Source) -> Result<Self, Unreadable> {
        let fail = |source: Source, diagnostics| Unreadable {
            source,
            diagnostics,
        };
        let tree = match xml::parse(&source, XmlLimits::default()) {
            Ok(tree) => tree,
            Err(e) => {
                let offset = offset_of(&source, e.at.line, e.at.column);
                let d = if e.unknown_prefix.as_deref() == Some("xacro") {
                    Diagnostic::new(
                        Rule::XacroNotExpanded,
                        offset..offset,
                        "this is a xacro file: the `xacro:` prefix is used but not declared",
                    )
                    .with_help(XACRO_HELP)
                } else {
                    Diagnostic::new(Rule::XmlSyntax, offset..offset, e.message).with_help(
                        "the file must be well-formed XML with a <robot name=\"...\"> root element",
                    )
                };
                return Err(fail(source, vec![d]));
            }
        };
        let root = tree.root(&source);
        if root.name() != "robot" {
            let d = Diagnostic::new(
                Rule::XmlSyntax,
                root.name_range(),
                format!("the root element is <{}>, not <robot>", root.name()),
            )
            .with_help("a URDF file has a single <robot name=\"...\"> root element");
            return Err(fail(source, vec![d]));
        }
        let mut diagnostics = Vec::new();
        check_robot(root, &mut diagnostics);
        if !diagnostics.is_empty() {
            return Err(fail(source, diagnostics));
        }
        let robot = match super::typed::robot(root) {
            Ok(robot) => robot,
            Err(d) => return Err(fail(source, vec![d])),
        };
        let link_children = child_indices(root, "link");
        let joint_children = child_indices(root, "joint");
        Ok(Self {
            source,
            tree,
            robot,
            link_children,
            joint_children,
        })
    }

    /// The `<robot>` element.
    pub fn root(&self) -> Element<'_> {
        self.tree.root(&self.source)
    }

    /// The `<link>` element of `robot.links[i]`.
    pub fn link(&self, i: usize) -> Element<'_> {
        self.tree.element(&self.source, self.link_children[i])
    }

    /// The `<joint>` element of `robot.joints[i]`.
    pub fn joint(&self, i: usize) -> Element<'_> {
        self.tree.element(&self.source, self.joint_children[i])
    }

    /// Number of `<link>` children of `<robot>`.
    pub fn link_count(&self) -> usize {
        self.link_children.len()
    }

    /// Number of `<joint>` children of `<robot>`.
    pub fn joint_count(&self) -> usize {
        self.joint_children.len()
    }
}

/// The help line of diagnostics about unexpanded xacro.
pub const XACRO_HELP: &str = "urdf-tool expands xacro itself: name the file *.xacro or declare xmlns:xacro=\"http://www.ros.org/wiki/xacro\" on <robot> (`urdf-tool xacro FILE` shows the expansion)";

fn child_indices(root: Element<'_>, name: &str) -> Vec<u32> {
    root.children_named(name).map(Element::id).collect()
}

/// Byte offset of a 1-based line/column, for errors reported by position.
fn offset_of(source: &Source, line: usize, column: usize) -> usize {
    let text = source.text();
    let mut offset = 0;
    for _ in 1..line {
        match text[offset..].find('\n') {
            Some(i) => offset += i + 1,
            None => return text.len(),
        }
    }
    let line_text = &text[offset..];
    let skip_bom = usize::from(line == 1 && line_text.starts_with('\u{feff}'));
    line_text
        .char_indices()
        .nth(column.saturating_sub(1) + skip_bom)
        .map_or(text.len(), |(i, _)| offset + i)
}

/// Parses a whitespace-separated list of exactly `n` numbers.
pub fn parse_numbers(value: &str, n: usize) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = value.split_whitespace().collect();
    if parts.len() != n {
        return Err(format!(
            "expected {n} number{}, found {} component{}",
            if n == 1 { "" } else { "s" },
            parts.len(),
            if parts.len() == 1 { "" } else { "s" }
        ));
    }
    parts
        .iter()
        .map(|p| {
            p.parse::<f64>().map_err(|_| {
                if p.contains(',') {
                    format!("`{p}` is not a number (use `.` as the decimal separator and spaces between components)")
                } else {
                    format!("`{p}` is not a number")
                }
            })
        })
        .collect()
}

fn looks_like_xacro(value: &str) -> bool {
    value.contains("${") || value.contains("$(")
}

/// Checks one numeric attribute if present (or, with `required`, that it is).
fn check_numbers(e: Element<'_>, attr: &str, n: usize, required: bool, out: &mut Vec<Diagnostic>) {
    match e.attr(attr) {
        None if required => out.push(
            Diagnostic::new(
                Rule::MissingElement,
                e.name_range(),
                format!("<{}> has no `{attr}` attribute", e.name()),
            )
            .with_help(format!(
                "add {attr}=\"...\" (see the URDF specification of <{}>)",
                e.name()
            )),
        ),
        None => {}
        Some(a) if looks_like_xacro(a.value) => out.push(
            Diagnostic::new(
                Rule::XacroNotExpanded,
                a.value_range.clone(),
                format!("`{attr}` holds the xacro expression `{}`", a.value),
            )
            .with_help(XACRO_HELP),
        ),
        Some(a) => {
            if let Err(why) = parse_numbers(a.value, n) {
                out.push(
                    Diagnostic::new(
                        Rule::MalformedValue,
                        a.value_range.clone(),
                        format!("<{} {attr}=\"{}\">: {why}", e.name(), a.value),
                    )
                    .with_help(format!(
                        "write {n} decimal number{} separated by spaces, e.g. {attr}=\"{}\"",
                        if n == 1 { "" } else { "s" },
                        vec!["0"; n].join(" ")
                    )),
                );
            }
        }
    }
}

fn require_child<'a>(
    e: Element<'a>,
    child: &str,
    out: &mut Vec<Diagnostic>,
) -> Option<Element<'a>> {
    let c = e.child(child);
    if c.is_none() {
        out.push(
            Diagnostic::new(
                Rule::MissingElement,
                e.name_range(),
                format!("<{}{}> has no <{child}>", e.name(), name_suffix(e)),
            )
            .with_help(format!("<{}> requires a <{child}> element", e.name())),
        );
    }
    c
}

fn require_attr<'a>(e: Element<'a>, attr: &str, out: &mut Vec<Diagnostic>) -> Option<&'a str> {
    let v = e.attr_value(attr);
    if v.is_none() {
        out.push(
            Diagnostic::new(
                Rule::MissingElement,
                e.name_range(),
                format!("<{}{}> has no `{attr}` attribute", e.name(), name_suffix(e)),
            )
            .with_help(format!("<{}> requires {attr}=\"...\"", e.name())),
        );
    }
    v
}

fn name_suffix(e: Element<'_>) -> String {
    e.attr_value("name")
        .map(|n| format!(" name=\"{n}\""))
        .unwrap_or_default()
}

fn check_origin(parent: Element<'_>, out: &mut Vec<Diagnostic>) {
    if let Some(o) = parent.child("origin") {
        check_numbers(o, "xyz", 3, false, out);
        check_numbers(o, "rpy", 3, false, out);
    }
}

fn check_geometry(owner: Element<'_>, out: &mut Vec<Diagnostic>) {
    let Some(g) = require_child(owner, "geometry", out) else {
        return;
    };
    let Some(shape) = g.children().next() else {
        out.push(Diagnostic::new(
            Rule::MissingElement,
            g.name_range(),
            "<geometry> has no shape (box, cylinder, sphere or mesh)",
        ));
        return;
    };
    match shape.name() {
        "box" => check_numbers(shape, "size", 3, true, out),
        "cylinder" | "capsule" => {
            check_numbers(shape, "radius", 1, true, out);
            check_numbers(shape, "length", 1, true, out);
        }
        "sphere" => check_numbers(shape, "radius", 1, true, out),
        "mesh" => {
            require_attr(shape, "filename", out);
            check_numbers(shape, "scale", 3, false, out);
        }
        other => out.push(Diagnostic::new(
            Rule::MalformedValue,
            shape.name_range(),
            format!("<{other}> is not a URDF geometry (box, cylinder, sphere or mesh)"),
        )),
    }
}

/// The fatal checks: what urdfdom and urdf-rs would refuse to read.
fn check_robot(root: Element<'_>, out: &mut Vec<Diagnostic>) {
    require_attr(root, "name", out);
    for e in root.children() {
        match e.name() {
            "link" => check_link(e, out),
            "joint" => check_joint(e, out),
            "material" => {
                require_attr(e, "name", out);
                if let Some(c) = e.child("color") {
                    check_numbers(c, "rgba", 4, true, out);
                }
            }
            _ => {}
        }
    }
}

fn check_link(e: Element<'_>, out: &mut Vec<Diagnostic>) {
    require_attr(e, "name", out);
    if let Some(inertial) = e.child("inertial") {
        check_origin(inertial, out);
        if let Some(mass) = require_child(inertial, "mass", out) {
            check_numbers(mass, "value", 1, true, out);
        }
        if let Some(inertia) = require_child(inertial, "inertia", out) {
            for a in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
                check_numbers(inertia, a, 1, true, out);
            }
        }
    }
    for v in e
        .children()
        .filter(|c| c.name() == "visual" || c.name() == "collision")
    {
        check_origin(v, out);
        check_geometry(v, out);
        if let Some(c) = v.child("material").and_then(|m| m.child("color")) {
            check_numbers(c, "rgba", 4, true, out);
        }
    }
}

fn check_joint(e: Element<'_>, out: &mut Vec<Diagnostic>) {
    require_attr(e, "name", out);
    match e.attr("type") {
        None => {
            require_attr(e, "type", out);
        }
        Some(t) if looks_like_xacro(t.value) => out.push(
            Diagnostic::new(
                Rule::XacroNotExpanded,
                t.value_range.clone(),
                format!("joint type holds the xacro expression `{}`", t.value),
            )
            .with_help(XACRO_HELP),
        ),
        Some(t) if !JOINT_TYPES.contains(&t.value) => out.push(
            Diagnostic::new(
                Rule::UnknownJointType,
                t.value_range.clone(),
                format!(
                    "joint '{}' has unknown type `{}`",
                    e.attr_value("name").unwrap_or("?"),
                    t.value
                ),
            )
            .with_help(
                "URDF joint types are revolute, continuous, prismatic, fixed, floating and planar",
            ),
        ),
        Some(_) => {}
    }
    for end in ["parent", "child"] {
        if let Some(p) = require_child(e, end, out) {
            require_attr(p, "link", out);
        }
    }
    check_origin(e, out);
    if let Some(axis) = e.child("axis") {
        check_numbers(axis, "xyz", 3, true, out);
    }
    let moving_with_limit = matches!(e.attr_value("type"), Some("revolute" | "prismatic"));
    if let Some(limit) = e.child("limit") {
        for a in ["lower", "upper"] {
            check_numbers(limit, a, 1, false, out);
        }
        for a in ["effort", "velocity"] {
            check_numbers(limit, a, 1, moving_with_limit, out);
        }
    }
    if let Some(mimic) = e.child("mimic") {
        require_attr(mimic, "joint", out);
        check_numbers(mimic, "multiplier", 1, false, out);
        check_numbers(mimic, "offset", 1, false, out);
    }
    if let Some(d) = e.child("dynamics") {
        check_numbers(d, "damping", 1, false, out);
        check_numbers(d, "friction", 1, false, out);
    }
    if let Some(s) = e.child("safety_controller") {
        for a in ["soft_lower_limit", "soft_upper_limit", "k_position"] {
            check_numbers(s, a, 1, false, out);
        }
        check_numbers(s, "k_velocity", 1, true, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Document, Unreadable> {
        Document::parse(Source::new(
            std::path::Path::new("t.urdf"),
            text.to_string(),
        ))
    }

    fn first_error(text: &str) -> (Rule, String, String) {
        let u = parse(text).unwrap_err();
        let d = &u.diagnostics[0];
        (
            d.rule,
            u.source.line_column(d.span.start).to_string(),
            d.message.clone(),
        )
    }

    #[test]
    fn malformed_rpy_is_located_on_the_value() {
        let text = "<robot name=\"r\">\n<link name=\"a\"/><link name=\"b\"/>\n<joint name=\"j\" type=\"fixed\">\n  <origin rpy=\"1 0\"/>\n  <parent link=\"a\"/><child link=\"b\"/>\n</joint>\n</robot>";
        let (rule, at, msg) = first_error(text);
        assert_eq!(rule, Rule::MalformedValue);
        assert_eq!(at, "4:16");
        assert!(msg.contains("expected 3 numbers, found 2"), "{msg}");
    }

    #[test]
    fn extra_component_is_malformed_even_where_urdf_rs_drops_it() {
        let text = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"fixed\"><origin xyz=\"1 0 0 x\"/><parent link=\"a\"/><child link=\"b\"/></joint></robot>";
        assert_eq!(first_error(text).0, Rule::MalformedValue);
    }

    #[test]
    fn unknown_joint_type_and_not_a_robot() {
        let text = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"hinge\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>";
        assert_eq!(first_error(text).0, Rule::UnknownJointType);
        assert_eq!(first_error("<sdf/>").0, Rule::XmlSyntax);
        assert_eq!(
            first_error("<robot name='x'><link></robot>").0,
            Rule::XmlSyntax
        );
    }

    #[test]
    fn undeclared_xacro_prefix_says_how_to_expand() {
        let (rule, _, _) = first_error("<robot name=\"r\"><xacro:include filename=\"a\"/></robot>");
        assert_eq!(rule, Rule::XacroNotExpanded);
    }

    #[test]
    fn dynamics_with_damping_only_is_readable() {
        let text = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><dynamics damping=\"0.1\"/></joint></robot>";
        parse(text).unwrap();
    }
}
