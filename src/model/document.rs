//! A parsed URDF file: its text, its XML tree with spans, and urdf-rs's typed
//! robot read from that tree (see `typed`).
//!
//! Owns the checks that decide whether a file can be read at all (XML
//! syntax, the `<robot>` root, a joint's required elements, numbers that do
//! not parse, unknown joint types). Those are fatal, as they are for
//! urdfdom: they come back as located diagnostics and the caller exits 2.
//! What urdfdom reads past (a link's broken inertial, visual or collision,
//! a nameless link or material, a misread colour) is read as urdfdom reads
//! it and reported in [`Document::findings`], as are joint values urdfdom
//! refuses but which leave a model (an empty `<dynamics/>`, a `<limit>`
//! without `effort`). Everything else a usable file can still get wrong is
//! left to the model builder and the lint rules.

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
    /// What reading found in a file it could read: parts urdfdom reads
    /// past and what it then does, values it refuses. Errors, reported by
    /// every lint run (`lint::check`).
    pub findings: Vec<Diagnostic>,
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
        let (tree, read_past) = match parse_tolerant(&source) {
            Ok(read) => read,
            Err(e) => {
                let offset = offset_of(&source, e.at.line, e.at.column);
                let d = Diagnostic::new(Rule::XmlSyntax, offset..offset, e.message).with_help(
                    "the file must be well-formed XML with a <robot name=\"...\"> root element",
                );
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
        let mut findings = read_past;
        check_robot(root, &mut diagnostics, &mut findings);
        if !diagnostics.is_empty() {
            return Err(fail(source, diagnostics));
        }
        let robot = match super::typed::robot(root, &mut findings) {
            Ok(robot) => robot,
            Err(d) => return Err(fail(source, vec![d])),
        };
        findings.sort_by_key(|d| d.span.start);
        let link_children = child_indices(root, "link");
        let joint_children = child_indices(root, "joint");
        Ok(Self {
            source,
            tree,
            robot,
            findings,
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

/// The XML tree of `source`, reading past what urdfdom's TinyXML2 reads
/// past and our parser refuses: a malformed XML declaration (TinyXML2 does
/// not check it), a bare `<!DOCTYPE robot>` (no internal subset, no
/// external identifier: it declares nothing, so nothing is expanded or
/// read), and the `xacro:` prefix used undeclared (TinyXML2 knows no
/// namespaces; `xacro-not-expanded` reports each such element). The first
/// two are read with their text blanked (offsets unchanged) and reported
/// as warnings; anything else is refused as before.
fn parse_tolerant(source: &Source) -> Result<(Tree, Vec<Diagnostic>), xml::XmlError> {
    let mut limits = XmlLimits::default();
    let mut text: Option<String> = None;
    let mut read_past = Vec::new();
    loop {
        let attempt = match &text {
            None => xml::parse(source, limits),
            Some(t) => xml::parse(&Source::new(source.path(), t.clone()), limits),
        };
        let e = match attempt {
            Ok(tree) => return Ok((tree, read_past)),
            Err(e) => e,
        };
        let current = text.as_deref().unwrap_or(source.text());
        let offset = offset_of(source, e.at.line, e.at.column);
        if e.unknown_prefix.as_deref() == Some("xacro") && !limits.undeclared_xacro_prefix {
            limits.undeclared_xacro_prefix = true;
            continue;
        }
        let skip = if let Some(end) = declaration_span(current).filter(|d| offset < d.end) {
            Some((
                end,
                format!(
                    "malformed XML declaration ({}); urdfdom's XML parser reads past it, and so does urdf-tool",
                    e.message
                ),
                "write <?xml version=\"1.0\"?> (version first, then encoding, then standalone)",
            ))
        } else {
            bare_doctype(current).filter(|d| d.start == offset).map(|d| {
                (
                    d,
                    "a <!DOCTYPE> that declares nothing; urdfdom reads past it, and so does urdf-tool"
                        .to_string(),
                    "remove the <!DOCTYPE ...> line: URDF has no DTD",
                )
            })
        };
        let Some((span, message, help)) = skip else {
            return Err(e);
        };
        let mut blanked = current.to_string();
        let spaces: String = current[span.clone()]
            .chars()
            .map(|c| {
                if c == '\n' {
                    "\n".to_string()
                } else {
                    " ".repeat(c.len_utf8())
                }
            })
            .collect();
        blanked.replace_range(span.clone(), &spaces);
        let mut d = Diagnostic::new(Rule::XmlSyntax, span, message).with_help(help);
        d.severity = crate::diagnostic::Severity::Warning;
        read_past.push(d);
        text = Some(blanked);
    }
}

/// The span of the XML declaration `<?xml ...?>` at the start of `text`
/// (after a byte-order mark), if there is one.
fn declaration_span(text: &str) -> Option<std::ops::Range<usize>> {
    let start = if text.starts_with('\u{feff}') { 3 } else { 0 };
    let rest = &text[start..];
    if !rest.starts_with("<?xml") || !rest[5..].starts_with(|c: char| c.is_ascii_whitespace()) {
        return None;
    }
    let end = rest.find("?>")?;
    Some(start..start + end + 2)
}

/// The span of a `<!DOCTYPE name>` with no internal subset and no external
/// identifier, if the text has one.
fn bare_doctype(text: &str) -> Option<std::ops::Range<usize>> {
    let start = text.find("<!DOCTYPE")?;
    let rest = &text[start + 9..];
    let end = rest.find('>')?;
    let inside = &rest[..end];
    let mut words = inside.split_ascii_whitespace();
    let bare = inside.starts_with(|c: char| c.is_ascii_whitespace())
        && words.next().is_some()
        && words.next().is_none()
        && !inside.contains(['[', '"', '\'']);
    bare.then(|| start..start + 9 + end + 1)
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

/// The fatal checks: what urdfdom refuses to read (into `fatal`), and
/// joint values urdfdom refuses that still leave a model (into `findings`).
/// Links and global materials are read as urdfdom reads them, in `typed`.
fn check_robot(root: Element<'_>, fatal: &mut Vec<Diagnostic>, findings: &mut Vec<Diagnostic>) {
    require_attr(root, "name", fatal);
    let version_1_2 = root
        .attr_value("version")
        .is_some_and(|v| v.trim() == "1.2");
    for e in root.children_named("joint") {
        check_joint(e, fatal);
        check_joint_values(e, version_1_2, findings);
    }
}

/// Joint values urdfdom refuses (and with them the file) that leave a
/// model: a `<dynamics>` with neither `damping` nor `friction`, a
/// `<limit>` of a fixed, continuous, floating or planar joint without
/// `effort` or `velocity` (urdfdom asks for both on every joint before
/// URDF 1.2), and from 1.2 a revolute or prismatic `<limit>` with only one
/// of `lower` and `upper`.
fn check_joint_values(e: Element<'_>, version_1_2: bool, out: &mut Vec<Diagnostic>) {
    let name = e.attr_value("name").unwrap_or("?");
    if let Some(d) = e.child("dynamics")
        && d.attr("damping").is_none()
        && d.attr("friction").is_none()
    {
        out.push(
            Diagnostic::new(
                Rule::MissingElement,
                d.name_range(),
                format!(
                    "joint '{name}': <dynamics> has neither `damping` nor `friction`, and urdfdom refuses the file"
                ),
            )
            .with_help("write damping=\"...\" or friction=\"...\", or remove the <dynamics/> element"),
        );
    }
    let Some(limit) = e.child("limit") else {
        return;
    };
    let bounded = matches!(e.attr_value("type"), Some("revolute" | "prismatic"));
    if !bounded && !version_1_2 {
        for attr in ["effort", "velocity"] {
            if limit.attr(attr).is_none() {
                out.push(
                    Diagnostic::new(
                        Rule::MissingElement,
                        limit.name_range(),
                        format!(
                            "joint '{name}': <limit> has no `{attr}`, which urdfdom requires on every joint's <limit> and refuses the file without"
                        ),
                    )
                    .with_help(format!(
                        "add {attr}=\"...\", or remove the <limit> (a {} joint needs none)",
                        e.attr_value("type").unwrap_or("fixed")
                    )),
                );
            }
        }
    }
    if bounded && version_1_2 && (limit.attr("lower").is_none() != limit.attr("upper").is_none()) {
        out.push(
            Diagnostic::new(
                Rule::MissingElement,
                limit.name_range(),
                format!(
                    "joint '{name}': <limit> gives only one of `lower` and `upper`, which urdfdom refuses in a URDF 1.2 file"
                ),
            )
            .with_help("give both lower=\"...\" and upper=\"...\", or neither (unbounded)"),
        );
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

    /// The findings of a file that loads, as `(rule, line:column, message)`.
    fn findings(text: &str) -> (Document, Vec<(Rule, String, String)>) {
        let doc = parse(text).unwrap_or_else(|u| panic!("{:?}", u.diagnostics));
        let found = doc
            .findings
            .iter()
            .map(|d| {
                (
                    d.rule,
                    doc.source.line_column(d.span.start).to_string(),
                    d.message.clone(),
                )
            })
            .collect();
        (doc, found)
    }

    #[test]
    fn an_inertial_without_inertia_keeps_its_mass_and_ends_the_link_as_urdfdom_reads_it() {
        let text = "<robot name=\"r\"><link name=\"a\">\n<inertial><mass value=\"2\"/></inertial>\n<visual><geometry><sphere radius=\"1\"/></geometry></visual></link></robot>";
        let (doc, found) = findings(text);
        let link = &doc.robot.links[0];
        assert_eq!(link.inertial.mass.value, 2.0);
        assert_eq!(link.inertial.inertia.ixx, 0.0);
        assert!(link.visual.is_empty());
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(
            (found[0].0, found[0].1.as_str()),
            (Rule::MissingElement, "2:2")
        );
        assert!(
            found[0].2.contains("mass 2 kg with a zero inertia tensor"),
            "{}",
            found[0].2
        );
    }

    #[test]
    fn a_broken_visual_is_dropped_with_the_rest_of_the_link_and_what_came_before_is_kept() {
        let text = "<robot name=\"r\"><link name=\"a\">\
            <visual><geometry><sphere radius=\"1\"/></geometry></visual>\
            <visual><geometry><box/></geometry></visual>\
            <visual><geometry><sphere radius=\"1\"/></geometry></visual>\
            <collision><geometry><sphere radius=\"1\"/></geometry></collision>\
            </link><link name=\"b\"><visual><geometry><torus/></geometry></visual></link></robot>";
        let (doc, found) = findings(text);
        assert_eq!(doc.robot.links[0].visual.len(), 1);
        assert!(doc.robot.links[0].collision.is_empty());
        assert!(doc.robot.links[1].visual.is_empty());
        let messages: Vec<&str> = found.iter().map(|f| f.2.as_str()).collect();
        assert_eq!(messages.len(), 2, "{messages:?}");
        assert!(
            messages[0].contains("<box> has no `size`"),
            "{}",
            messages[0]
        );
        assert!(
            messages[0].contains("drops this <visual>"),
            "{}",
            messages[0]
        );
        assert!(
            messages[1].contains("<torus> is not a URDF geometry"),
            "{}",
            messages[1]
        );
    }

    #[test]
    fn a_nameless_link_and_a_three_number_colour_load_as_urdfdom_reads_them() {
        let text = "<robot name=\"r\"><material name=\"m\"><color rgba=\"1 0 0\"/></material><link/></robot>";
        let (doc, found) = findings(text);
        assert_eq!(doc.robot.links[0].name, "");
        assert_eq!(
            doc.robot.materials[0].color.as_ref().map(|c| c.rgba.0),
            Some([0.0, 0.0, 0.0, 1.0])
        );
        assert_eq!(found.len(), 2, "{found:?}");
    }

    #[test]
    fn what_tinyxml2_reads_past_is_read_past_with_a_warning() {
        for text in [
            "<?xml verison=\"1.0\"?>\n<robot name=\"r\"><link name=\"a\"/></robot>",
            "<?xml standalone=\"yes\" version=\"1.0\"?><robot name=\"r\"><link name=\"a\"/></robot>",
            "<!DOCTYPE robot>\n<robot name=\"r\"><link name=\"a\"/></robot>",
        ] {
            let (doc, found) = findings(text);
            assert_eq!(doc.link_count(), 1);
            assert_eq!(found.len(), 1, "{text}: {found:?}");
            assert_eq!(
                doc.findings[0].severity,
                crate::diagnostic::Severity::Warning
            );
        }
        let (doc, found) =
            findings("<robot name=\"r\"><link name=\"a\"/><xacro:arm prefix=\"l\"/></robot>");
        assert_eq!((doc.link_count(), found.len()), (1, 0));
        // A DTD that declares something stays refused.
        let (rule, _, _) = first_error(
            "<!DOCTYPE robot [<!ENTITY x \"y\">]><robot name=\"r\"><link name=\"a\"/></robot>",
        );
        assert_eq!(rule, Rule::XmlSyntax);
    }

    #[test]
    fn joint_values_urdfdom_refuses_are_errors_that_leave_a_model() {
        let text = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\
            <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>\
            <dynamics/><limit velocity=\"1\"/></joint></robot>";
        let (_, found) = findings(text);
        let messages: Vec<&str> = found.iter().map(|f| f.2.as_str()).collect();
        assert_eq!(messages.len(), 2, "{messages:?}");
        assert!(messages[0].contains("neither `damping` nor `friction`"));
        assert!(messages[1].contains("no `effort`"));
    }

    #[test]
    fn dynamics_with_damping_only_is_readable() {
        let text = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/><dynamics damping=\"0.1\"/></joint></robot>";
        parse(text).unwrap();
    }
}
