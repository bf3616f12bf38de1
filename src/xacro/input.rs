//! One xacro source file as the expander reads it: elements (with the
//! qualified names as written, since xacro matches `xacro:` by prefix),
//! attributes, text and comments, each with its byte span in the file.
//!
//! Owns parsing (roxmltree, DTDs refused, node count bounded) and nothing
//! else; the tree is immutable once built, so a macro body is a node index,
//! never a copy.

use std::ops::Range;

use std::sync::Arc;

use crate::source::Source;

/// A parsed file: its text and its nodes (index 0 is the root element).
#[derive(Debug)]
pub struct InputFile {
    /// The file's text.
    pub source: Arc<Source>,
    /// Its XML nodes; index 0 is the root element.
    pub nodes: Vec<Node>,
}

#[derive(Debug)]
pub enum Node {
    Element(Element),
    /// Text with entities decoded; `exact` when it is the file's bytes as is.
    Text {
        text: Box<str>,
        span: Range<u32>,
        exact: bool,
    },
    Comment(Box<str>),
}

#[derive(Debug)]
pub struct Element {
    /// Qualified as written: `xacro:macro`, `link`, `gazebo:plugin`.
    pub name: Box<str>,
    /// The namespace URI of the prefix, if any.
    pub namespace: Option<Box<str>>,
    /// `<` of the start tag to the end of the end tag.
    pub span: Range<u32>,
    pub name_span: Range<u32>,
    /// Just after the start tag's `>` (or `/>`).
    pub start_tag_end: u32,
    pub self_closing: bool,
    /// `</name>`, when not self-closing.
    pub end_tag: Option<Range<u32>>,
    pub attributes: Vec<Attribute>,
    /// `xmlns:p="uri"` declared on this element (`""` for `xmlns="uri"`).
    pub namespaces: Vec<(Box<str>, Box<str>)>,
    pub children: Vec<u32>,
}

#[derive(Debug)]
pub struct Attribute {
    pub name: Box<str>,
    /// The value with entities decoded and white space normalised.
    pub value: Box<str>,
    pub span: Range<u32>,
    pub value_span: Range<u32>,
    /// The value is the file's bytes between the quotes, unchanged.
    pub exact: bool,
    /// The namespace URI of the attribute's prefix, if any.
    pub namespace: Option<Box<str>>,
}

impl Element {
    pub fn attr(&self, name: &str) -> Option<&Attribute> {
        self.attributes.iter().find(|a| &*a.name == name)
    }
}

/// Why a file is not XML we read.
#[derive(Debug)]
pub struct ParseError {
    pub message: String,
    pub offset: usize,
}

/// Elements nested deeper than this are refused (as the URDF reader does).
const MAX_DEPTH: usize = 256;

fn to_u32(r: Range<usize>) -> Range<u32> {
    r.start as u32..r.end as u32
}

/// Parses `source`; `max_nodes` bounds the XML node count.
pub fn parse(source: Source, max_nodes: u32) -> Result<InputFile, (Source, ParseError)> {
    if u32::try_from(source.text().len()).is_err() {
        return Err((
            source,
            ParseError {
                message: "the file is 4 GiB or more".into(),
                offset: 0,
            },
        ));
    }
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: max_nodes,
        ..Default::default()
    };
    let nodes = match roxmltree::Document::parse_with_options(source.text(), options) {
        Ok(doc) => {
            let depth = doc
                .descendants()
                .filter(|n| n.is_element())
                .map(|n| (n.ancestors().count(), n))
                .find(|(d, _)| *d > MAX_DEPTH + 1);
            if let Some((_, deep)) = depth {
                let offset = deep.range().start;
                return Err((
                    source,
                    ParseError {
                        message: format!("elements nested more than {MAX_DEPTH} deep"),
                        offset,
                    },
                ));
            }
            let mut nodes = Vec::new();
            build(source.text(), doc.root_element(), &mut nodes);
            nodes
        }
        Err(e) => {
            let pos = e.pos();
            let offset = offset_of(source.text(), pos.row as usize, pos.col as usize);
            let message = match &e {
                roxmltree::Error::DtdDetected => {
                    "a <!DOCTYPE> declaration is not allowed (DTDs and entities are refused)"
                        .to_string()
                }
                other => {
                    let m = other.to_string();
                    match m.rfind(" at ") {
                        Some(i) => m[..i].to_string(),
                        None => m,
                    }
                }
            };
            return Err((source, ParseError { message, offset }));
        }
    };
    Ok(InputFile {
        source: Arc::new(source),
        nodes,
    })
}

fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let mut offset = 0;
    for _ in 1..line {
        match text[offset..].find('\n') {
            Some(i) => offset += i + 1,
            None => return text.len(),
        }
    }
    text[offset..]
        .char_indices()
        .nth(column.saturating_sub(1))
        .map_or(text.len(), |(i, _)| offset + i)
}

/// The qualified name at `start` (up to white space, `/`, `>` or `=`).
fn qname_at(text: &str, start: usize) -> &str {
    let rest = &text[start..];
    let len = rest
        .find(|c: char| c.is_whitespace() || matches!(c, '/' | '>' | '='))
        .unwrap_or(rest.len());
    &rest[..len]
}

/// Adds `node` (an element) and its descendants; returns its index.
fn build(text: &str, node: roxmltree::Node<'_, '_>, out: &mut Vec<Node>) -> u32 {
    let index = out.len() as u32;
    out.push(Node::Comment("".into())); // replaced below
    let range = node.range();
    let name = qname_at(text, range.start + 1);
    let name_span = range.start + 1..range.start + 1 + name.len();
    // The start tag ends at the first `>` outside quotes.
    let mut start_tag_end = range.end;
    let mut quote = None;
    for (i, b) in text.as_bytes()[name_span.end..range.end].iter().enumerate() {
        match (quote, b) {
            (None, b'"' | b'\'') => quote = Some(*b),
            (Some(q), _) if *b == q => quote = None,
            (None, b'>') => {
                start_tag_end = name_span.end + i + 1;
                break;
            }
            _ => {}
        }
    }
    let self_closing = text.as_bytes()[..start_tag_end].ends_with(b"/>");
    let end_tag = (!self_closing).then(|| {
        let close = text[..range.end].rfind("</").unwrap_or(range.end);
        to_u32(close..range.end)
    });
    let attributes = node
        .attributes()
        .map(|a| {
            let value_span = a.range_value();
            let raw = &text[value_span.clone()];
            Attribute {
                name: text[a.range_qname()].into(),
                value: a.value().into(),
                span: to_u32(a.range()),
                exact: raw == a.value(),
                value_span: to_u32(value_span),
                namespace: a.namespace().map(Into::into),
            }
        })
        .collect();
    let parent_namespaces: Vec<(Option<&str>, &str)> = node
        .parent_element()
        .map(|p| p.namespaces().map(|n| (n.name(), n.uri())).collect())
        .unwrap_or_default();
    let namespaces = node
        .namespaces()
        .filter(|n| !parent_namespaces.contains(&(n.name(), n.uri())))
        .map(|n| (n.name().unwrap_or("").into(), n.uri().into()))
        .collect();
    let mut children = Vec::new();
    for c in node.children() {
        if c.is_element() {
            children.push(build(text, c, out));
        } else if c.is_text() {
            let r = c.range();
            let t = c.text().unwrap_or("");
            children.push(out.len() as u32);
            out.push(Node::Text {
                text: t.into(),
                exact: &text[r.clone()] == t,
                span: to_u32(r),
            });
        } else if c.is_comment() {
            children.push(out.len() as u32);
            out.push(Node::Comment(c.text().unwrap_or("").into()));
        }
    }
    out[index as usize] = Node::Element(Element {
        name: name.into(),
        namespace: node.tag_name().namespace().map(Into::into),
        span: to_u32(range.clone()),
        name_span: to_u32(name_span),
        start_tag_end: start_tag_end as u32,
        self_closing,
        end_tag,
        attributes,
        namespaces,
        children,
    });
    index
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn names_spans_and_text_are_kept() {
        let text = "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name='r'>\n  <xacro:property name=\"a\" value=\"1 &amp; 2\"/>\n  <!-- c -->\n  <link name=\"l\">t&lt;</link>\n</robot>";
        let f = parse(Source::new(Path::new("t.xacro"), text.into()), 1000).unwrap();
        let Node::Element(root) = &f.nodes[0] else {
            panic!()
        };
        assert_eq!(&*root.name, "robot");
        assert_eq!(root.namespaces.len(), 1);
        let elements: Vec<&Element> = root
            .children
            .iter()
            .filter_map(|&i| match &f.nodes[i as usize] {
                Node::Element(e) => Some(e),
                _ => None,
            })
            .collect();
        assert_eq!(&*elements[0].name, "xacro:property");
        let v = elements[0].attr("value").unwrap();
        assert_eq!(&*v.value, "1 & 2");
        assert!(!v.exact);
        assert!(elements[0].self_closing);
        let link = elements[1];
        assert_eq!(
            &text[link.name_span.start as usize..link.name_span.end as usize],
            "link"
        );
        let end = link.end_tag.clone().unwrap();
        assert_eq!(&text[end.start as usize..end.end as usize], "</link>");
        assert_eq!(
            &text[link.start_tag_end as usize - 1..link.start_tag_end as usize],
            ">"
        );
        assert!(
            root.children
                .iter()
                .any(|&i| matches!(&f.nodes[i as usize], Node::Comment(c) if &**c == " c "))
        );
    }
}
