//! An owned view of the XML tree with the byte span of every element and
//! attribute, built once with roxmltree.
//!
//! Owns the XML parse (with DTDs refused, so no external entity is ever
//! resolved, and a bound on the node count) and the spans that lint rules,
//! fixes and the model builder use to point at the text. It does not know
//! what a URDF means.

use std::ops::Range;

use crate::source::{LineColumn, Source};

/// One attribute with the span of the whole `name="value"` and of the value
/// between the quotes.
#[derive(Debug, Clone)]
pub struct Attribute {
    /// Qualified name as written (`xacro:foo`, `drake:bar`, `name`).
    pub name: String,
    /// The value with entities decoded.
    pub value: String,
    pub range: Range<usize>,
    pub value_range: Range<usize>,
}

/// One element with its attributes and element children (text and comments
/// are not kept: spans into the source reach them when needed).
#[derive(Debug, Clone)]
pub struct Element {
    /// Qualified name as written, e.g. `link` or `xacro:macro`.
    pub name: String,
    /// Namespace URI of the element, if any.
    pub namespace: Option<String>,
    /// From `<` of the start tag to the end of the end tag.
    pub range: Range<usize>,
    pub attributes: Vec<Attribute>,
    pub children: Vec<Element>,
    /// The concatenated direct text content (trimmed), used for elements like
    /// `<package><name>..</name></package>`.
    pub text: String,
}

impl Element {
    pub fn attr(&self, name: &str) -> Option<&Attribute> {
        self.attributes.iter().find(|a| a.name == name)
    }

    pub fn attr_value(&self, name: &str) -> Option<&str> {
        self.attr(name).map(|a| a.value.as_str())
    }

    /// Element children with this local name (no namespace prefix).
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// The span of the start tag's name (`<link` minus the `<`), a compact
    /// place to point at.
    pub fn name_range(&self) -> Range<usize> {
        let start = self.range.start + 1;
        start..start + self.name.len()
    }

    /// Visits this element and all descendants in document order.
    pub fn walk<'a>(&'a self, f: &mut impl FnMut(&'a Element)) {
        f(self);
        for c in &self.children {
            c.walk(f);
        }
    }
}

/// Why the text is not a well-formed XML document we accept.
#[derive(Debug, Clone)]
pub struct XmlError {
    pub message: String,
    pub at: LineColumn,
    /// The undeclared namespace prefix, when that is the error (`xacro`).
    pub unknown_prefix: Option<String>,
}

/// Limits on what the XML parser accepts.
#[derive(Debug, Clone, Copy)]
pub struct XmlLimits {
    pub max_nodes: u32,
    pub max_depth: usize,
}

impl Default for XmlLimits {
    fn default() -> Self {
        Self {
            max_nodes: 4_000_000,
            max_depth: 256,
        }
    }
}

/// Parses `source` into an owned element tree rooted at the document element.
pub fn parse(source: &Source, limits: XmlLimits) -> Result<Element, XmlError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: limits.max_nodes,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(source.text(), options).map_err(|e| {
        let pos = e.pos();
        let unknown_prefix = match &e {
            roxmltree::Error::UnknownNamespace(prefix, _) => Some(prefix.clone()),
            _ => None,
        };
        let message = match &e {
            roxmltree::Error::DtdDetected => {
                "a <!DOCTYPE> declaration is not allowed (DTDs and external entities are refused for safety; URDF never needs one)".to_string()
            }
            roxmltree::Error::NodesLimitReached => format!(
                "the document has more than {} XML nodes; refusing to parse it",
                limits.max_nodes
            ),
            other => strip_position(&other.to_string()),
        };
        // roxmltree reports a DTD at the document start; point at it instead.
        let at = match (&e, source.text().find("<!DOCTYPE")) {
            (roxmltree::Error::DtdDetected, Some(offset)) => source.line_column(offset),
            _ => LineColumn {
                line: pos.row as usize,
                column: pos.col as usize,
            },
        };
        XmlError {
            message,
            at,
            unknown_prefix,
        }
    })?;
    convert(source, doc.root_element(), 0, limits.max_depth)
}

/// roxmltree appends " at 1:2" to its messages; we print our own location.
fn strip_position(message: &str) -> String {
    match message.rfind(" at ") {
        Some(i)
            if message[i + 4..]
                .chars()
                .all(|c| c.is_ascii_digit() || c == ':') =>
        {
            message[..i].to_string()
        }
        _ => message.to_string(),
    }
}

fn convert(
    source: &Source,
    node: roxmltree::Node<'_, '_>,
    depth: usize,
    max_depth: usize,
) -> Result<Element, XmlError> {
    let range = node.range();
    if depth > max_depth {
        return Err(XmlError {
            message: format!("elements are nested more than {max_depth} levels deep"),
            at: source.line_column(range.start),
            unknown_prefix: None,
        });
    }
    let text_bytes = source.slice(range.clone());
    let name = qualified_name(text_bytes);
    let mut attributes: Vec<Attribute> = node
        .attributes()
        .map(|a| {
            let range = a.range();
            Attribute {
                name: source.slice(a.range_qname()).to_string(),
                value: a.value().to_string(),
                value_range: a.range_value(),
                range,
            }
        })
        .collect();
    let mut children = Vec::new();
    let mut text = String::new();
    for child in node.children() {
        if child.is_element() {
            children.push(convert(source, child, depth + 1, max_depth)?);
        } else if child.is_text() {
            text.push_str(child.text().unwrap_or(""));
        }
    }
    // roxmltree's attribute iterator reserves four, and children are pushed
    // one by one: drop the spare capacity (most elements have one or two).
    attributes.shrink_to_fit();
    children.shrink_to_fit();
    Ok(Element {
        name,
        namespace: node.tag_name().namespace().map(str::to_string),
        range,
        attributes,
        children,
        text: text.trim().to_string(),
    })
}

/// The qualified tag name as written, read from the start tag's text.
fn qualified_name(element_text: &str) -> String {
    element_text
        .trim_start_matches('<')
        .split(|c: char| c.is_whitespace() || c == '/' || c == '>')
        .next()
        .unwrap_or("")
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn keeps_attribute_spans_and_qualified_names() {
        let text = r#"<robot name="r" xmlns:drake="x"><link name="a" drake:foo="1"/></robot>"#;
        let source = Source::new(Path::new("t"), text.to_string());
        let root = parse(&source, XmlLimits::default()).unwrap();
        assert_eq!(root.name, "robot");
        let link = &root.children[0];
        assert_eq!(link.name, "link");
        let foo = link.attr("drake:foo").unwrap();
        assert_eq!(&text[foo.value_range.clone()], "1");
        assert_eq!(&text[link.name_range()], "link");
    }

    #[test]
    fn doctype_is_refused_with_a_position() {
        let text = "<?xml version=\"1.0\"?>\n<!DOCTYPE r [<!ENTITY a \"b\">]>\n<robot/>";
        let source = Source::new(Path::new("t"), text.to_string());
        let err = parse(&source, XmlLimits::default()).unwrap_err();
        assert!(err.message.contains("DOCTYPE"), "{}", err.message);
    }

    #[test]
    fn nesting_depth_is_bounded() {
        let text = format!("{}{}", "<a>".repeat(300), "</a>".repeat(300));
        let source = Source::new(Path::new("t"), text);
        let err = parse(&source, XmlLimits::default()).unwrap_err();
        assert!(err.message.contains("nested"));
    }
}
