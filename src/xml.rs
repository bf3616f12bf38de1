//! A compact XML element tree with the byte span of every element and
//! attribute, built in one streaming pass over the text.
//!
//! Owns the XML parse (with DTDs refused, so no entity is ever expanded and
//! no external file is read, and bounds on depth and node count) and the
//! spans that lint rules, fixes and the model builder use to point at the
//! text. It does not know what a URDF means.
//!
//! Why streaming: a roxmltree document of a 1.3 MB URDF takes about 10 MB
//! (every whitespace run between tags is a node), and an owned tree built
//! from it another 20 MB of small strings. Here xmlparser's tokens go
//! straight into one `Vec` of elements and one of attributes, whose names
//! and values are byte ranges into the source text; only a value that
//! entity decoding or whitespace normalisation changed is stored apart.
//! Well-formedness is checked as roxmltree checks it (tag matching,
//! namespaces, entity references, duplicate attributes); when the text is
//! refused, roxmltree parses it once more to say why, so every message and
//! position is roxmltree's, as before. The tests in `tests/robustness.rs`
//! check that both parsers accept the same texts and build the same tree,
//! on every fixture and on randomly edited ones.

use std::collections::{HashMap, HashSet};
use std::ops::Range;

use crate::source::{LineColumn, Source};

/// Why the text is not a well-formed XML document we accept.
#[derive(Debug, Clone)]
pub struct XmlError {
    /// What is wrong, without a position.
    pub message: String,
    /// Where in the text.
    pub at: LineColumn,
    /// The undeclared namespace prefix, when that is the error (`xacro`).
    pub unknown_prefix: Option<String>,
}

/// Limits on what the XML parser accepts.
#[derive(Debug, Clone, Copy)]
pub struct XmlLimits {
    /// Most XML nodes a document may have (elements, text, comments, ...).
    pub max_nodes: u32,
    /// Deepest element nesting accepted.
    pub max_depth: usize,
    /// Accept the `xacro:` prefix undeclared (an element or attribute of
    /// no namespace, its name as written), as TinyXML2, which knows no
    /// namespaces, reads a `.urdf` that still holds xacro markup.
    pub undeclared_xacro_prefix: bool,
}

impl Default for XmlLimits {
    fn default() -> Self {
        Self {
            max_nodes: 4_000_000,
            max_depth: 256,
            undeclared_xacro_prefix: false,
        }
    }
}

const NONE: u32 = u32::MAX;
const XML_URI: &str = "http://www.w3.org/XML/1998/namespace";
const XMLNS_URI: &str = "http://www.w3.org/2000/xmlns/";

/// One element: byte offsets into the text and index ranges into the
/// tree's vectors (children are stored contiguously).
#[derive(Debug, Clone, Copy)]
struct Node {
    /// `<` of the start tag; the name follows it.
    start: u32,
    end: u32,
    /// The first of its attributes in `Tree::attributes`, and how many
    /// (at most `u16::MAX`, as roxmltree allows).
    attributes_start: u32,
    children: (u32, u32),
    attribute_count: u16,
}

/// The name starts at `name_start` and ends where `=` or white space does;
/// the value starts after its opening quote and ends at the next such quote
/// (a value cannot hold its own quote character).
#[derive(Debug, Clone, Copy)]
struct AttributeData {
    name_start: u32,
    value_start: u32,
}

impl AttributeData {
    fn value_range(&self, text: &str) -> Range<usize> {
        let start = self.value_start as usize;
        let quote = text.as_bytes()[start - 1];
        let len = text[start..]
            .bytes()
            .position(|b| b == quote)
            .unwrap_or(text.len() - start);
        start..start + len
    }
}

/// The element tree of one source text; [`Tree::root`] pairs it with that
/// text to read it.
#[derive(Debug, Clone)]
pub struct Tree {
    nodes: Vec<Node>,
    attributes: Vec<AttributeData>,
    namespaces: Vec<Box<str>>,
    /// The namespace (index into `namespaces`) of each element that has
    /// one, by element index, in ascending order.
    element_namespaces: Vec<(u32, u32)>,
    /// Values that differ from their text (entities, white space), by
    /// attribute index, in ascending order.
    decoded: Vec<(u32, Box<str>)>,
    root: u32,
}

impl Tree {
    /// The document element, reading names and values from `source`, the
    /// text this tree was parsed from.
    pub fn root<'a>(&'a self, source: &'a Source) -> Element<'a> {
        self.element(source, self.root)
    }

    /// The element with index `id` (from [`Element::id`]).
    pub fn element<'a>(&'a self, source: &'a Source, id: u32) -> Element<'a> {
        Element {
            tree: self,
            text: source.text(),
            id,
        }
    }
}

/// One element of a [`Tree`], a cheap copyable handle; names and values
/// borrow from the source text.
#[derive(Clone, Copy)]
pub struct Element<'a> {
    tree: &'a Tree,
    text: &'a str,
    id: u32,
}

impl std::fmt::Debug for Element<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Element")
            .field("name", &self.name())
            .field("range", &self.range())
            .finish()
    }
}

/// One attribute with the span of the whole `name="value"` and of the value
/// between the quotes.
#[derive(Debug, Clone)]
pub struct Attribute<'a> {
    /// Qualified name as written (`xacro:foo`, `drake:bar`, `name`).
    pub name: &'a str,
    /// The value with entities decoded and whitespace normalised.
    pub value: &'a str,
    /// Byte span of `name="value"`, both quotes included.
    pub range: Range<usize>,
    /// Byte span of the raw value between the quotes.
    pub value_range: Range<usize>,
}

impl<'a> Element<'a> {
    fn node(&self) -> &'a Node {
        &self.tree.nodes[self.id as usize]
    }

    /// This element's index in its tree.
    pub fn id(self) -> u32 {
        self.id
    }

    /// Qualified name as written, e.g. `link` or `xacro:macro`.
    pub fn name(self) -> &'a str {
        let start = self.node().start as usize + 1;
        name_at(self.text, start, b"/>")
    }

    /// Namespace URI of the element, if any.
    pub fn namespace(self) -> Option<&'a str> {
        let namespaces = &self.tree.element_namespaces;
        let i = namespaces
            .binary_search_by_key(&self.id, |(id, _)| *id)
            .ok()?;
        Some(&self.tree.namespaces[namespaces[i].1 as usize])
    }

    /// From `<` of the start tag to the end of the end tag.
    pub fn range(self) -> Range<usize> {
        let n = self.node();
        n.start as usize..n.end as usize
    }

    /// The span of the start tag's name (`<link` minus the `<`), a compact
    /// place to point at.
    pub fn name_range(self) -> Range<usize> {
        let start = self.node().start as usize + 1;
        start..start + self.name().len()
    }

    /// The attributes in document order.
    pub fn attributes(self) -> impl ExactSizeIterator<Item = Attribute<'a>> + 'a {
        let n = self.node();
        let (from, to) = (
            n.attributes_start,
            n.attributes_start + u32::from(n.attribute_count),
        );
        let (tree, text) = (self.tree, self.text);
        (from..to).map(move |i| {
            let a = &tree.attributes[i as usize];
            let name_start = a.name_start as usize;
            let value_range = a.value_range(text);
            Attribute {
                name: name_at(text, name_start, b"="),
                value: match tree.decoded.binary_search_by_key(&i, |(j, _)| *j) {
                    Ok(j) => &tree.decoded[j].1,
                    Err(_) => &text[value_range.clone()],
                },
                // The closing quote follows the value.
                range: name_start..value_range.end + 1,
                value_range,
            }
        })
    }

    /// The attribute with this qualified name; None when absent.
    pub fn attr(self, name: &str) -> Option<Attribute<'a>> {
        self.attributes().find(|a| a.name == name)
    }

    /// The decoded value of the attribute `name`; None when absent.
    pub fn attr_value(self, name: &str) -> Option<&'a str> {
        self.attr(name).map(|a| a.value)
    }

    /// Element children in document order (text and comments are not kept:
    /// spans into the source reach them when needed).
    pub fn children(self) -> impl DoubleEndedIterator<Item = Element<'a>> + ExactSizeIterator + 'a {
        let (from, to) = self.node().children;
        let (tree, text) = (self.tree, self.text);
        (from..to).map(move |id| Element { tree, text, id })
    }

    /// Element children with this qualified name.
    pub fn children_named(self, name: &'a str) -> impl Iterator<Item = Element<'a>> + 'a {
        self.children().filter(move |c| c.name() == name)
    }

    /// The first element child with this qualified name; None when there
    /// is none.
    pub fn child(self, name: &str) -> Option<Element<'a>> {
        self.children().find(|c| c.name() == name)
    }

    /// Visits this element and all descendants in document order.
    pub fn walk(self, f: &mut impl FnMut(Element<'a>)) {
        f(self);
        for c in self.children() {
            c.walk(f);
        }
    }
}

/// Parses `source` into a tree rooted at the document element.
pub fn parse(source: &Source, limits: XmlLimits) -> Result<Tree, XmlError> {
    let text = source.text();
    if u32::try_from(text.len()).is_err() {
        return Err(XmlError {
            message: "the file is 4 GiB or more; the XML parser refuses it".to_string(),
            at: source.line_column(0),
            unknown_prefix: None,
        });
    }
    Builder::new(text, limits)
        .run()
        .map_err(|refusal| explain(source, limits, refusal))
}

/// Why our pass refused the text, before roxmltree is asked.
struct Refusal {
    message: String,
    at: Position,
}

enum Position {
    Offset(usize),
    LineColumn(LineColumn),
}

impl Refusal {
    fn at(offset: usize, message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            at: Position::Offset(offset),
        }
    }
}

fn dtd_message() -> String {
    "a <!DOCTYPE> declaration is not allowed (DTDs and external entities are refused for safety; URDF never needs one)".to_string()
}

/// The error for refused text: roxmltree's message and position whenever
/// roxmltree refuses it too (so they read as they always did), else ours
/// (the depth limit, which roxmltree does not have).
fn explain(source: &Source, limits: XmlLimits, ours: Refusal) -> XmlError {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: limits.max_nodes,
        ..Default::default()
    };
    let e = match roxmltree::Document::parse_with_options(source.text(), options) {
        Ok(_) => {
            return XmlError {
                message: ours.message,
                at: match ours.at {
                    Position::Offset(offset) => source.line_column(offset),
                    Position::LineColumn(at) => at,
                },
                unknown_prefix: None,
            };
        }
        Err(e) => e,
    };
    let pos = e.pos();
    let unknown_prefix = match &e {
        roxmltree::Error::UnknownNamespace(prefix, _) => Some(prefix.clone()),
        _ => None,
    };
    let message = match &e {
        roxmltree::Error::DtdDetected => dtd_message(),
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

/// An element whose start tag has been read and whose end tag has not.
struct Open<'t> {
    node: Node,
    /// Index into `Tree::namespaces`, or `NONE`.
    namespace: u32,
    prefix: &'t str,
    local: &'t str,
    /// Where its finished children start in `Builder::finished`.
    first_child: usize,
    /// Length of `Builder::scope` before its namespace declarations.
    scope_len: usize,
}

struct Builder<'t> {
    text: &'t str,
    limits: XmlLimits,
    tree: Tree,
    open: Vec<Open<'t>>,
    /// Finished elements (with their namespace) whose parent is still
    /// open, siblings contiguous.
    finished: Vec<(Node, u32)>,
    /// Namespace bindings in scope: prefix ("" for the default) and index
    /// into `tree.namespaces`.
    scope: Vec<(&'t str, u32)>,
    /// Index into `tree.namespaces` of each URI.
    uri_index: HashMap<Box<str>, u32>,
    /// Distinct (prefix, URI) declarations; roxmltree refuses more than
    /// 65 536 of them.
    declarations: HashSet<(&'t str, Box<str>)>,
    /// Attribute prefixes of the start tag being read, parallel to the
    /// attributes pushed for it.
    attribute_prefixes: Vec<&'t str>,
    nodes: u32,
    after_text: bool,
    root_done: bool,
}

impl<'t> Builder<'t> {
    fn new(text: &'t str, limits: XmlLimits) -> Self {
        // An element starts at each `<` not followed by `/`, `!` or `?` at
        // most; an attribute has one `=`.
        let elements = text
            .as_bytes()
            .windows(2)
            .filter(|w| w[0] == b'<' && !matches!(w[1], b'/' | b'!' | b'?'))
            .count();
        let equals = text.bytes().filter(|&b| b == b'=').count();
        Self {
            text,
            limits,
            tree: Tree {
                nodes: Vec::with_capacity(elements),
                attributes: Vec::with_capacity(equals),
                namespaces: Vec::new(),
                element_namespaces: Vec::new(),
                decoded: Vec::new(),
                root: 0,
            },
            open: Vec::new(),
            finished: Vec::new(),
            scope: Vec::new(),
            uri_index: HashMap::new(),
            declarations: HashSet::new(),
            attribute_prefixes: Vec::new(),
            // roxmltree counts its document node.
            nodes: 1,
            after_text: false,
            root_done: false,
        }
    }

    fn run(mut self) -> Result<Tree, Refusal> {
        if let Some(offset) = first_non_xml_char(self.text) {
            return Err(Refusal::at(
                offset,
                "a non-XML character is not allowed here",
            ));
        }
        // xmlparser checks the XML declaration more strictly than roxmltree
        // (which takes any version, encoding and standalone value): read it
        // as roxmltree does, then tokenize the rest as content, checking
        // here what may stand outside the root element.
        let start = declaration_end(self.text)?;
        let content = xmlparser::Tokenizer::from_fragment(self.text, start..self.text.len());
        for token in content {
            let token = token.map_err(|e| Refusal {
                message: e.to_string(),
                at: Position::LineColumn(LineColumn {
                    line: e.pos().row as usize,
                    column: e.pos().col as usize,
                }),
            })?;
            self.token(token)?;
        }
        if !self.root_done {
            return Err(Refusal::at(
                self.text.len(),
                "the document has no root element, or it is never closed",
            ));
        }
        let mut tree = self.tree;
        tree.nodes.shrink_to_fit();
        tree.attributes.shrink_to_fit();
        Ok(tree)
    }

    fn count_node(&mut self, at: usize) -> Result<(), Refusal> {
        if self.nodes >= self.limits.max_nodes {
            return Err(Refusal::at(
                at,
                format!(
                    "the document has more than {} XML nodes; refusing to parse it",
                    self.limits.max_nodes
                ),
            ));
        }
        self.nodes += 1;
        Ok(())
    }

    fn token(&mut self, token: xmlparser::Token<'t>) -> Result<(), Refusal> {
        use xmlparser::Token;
        let is_text = matches!(token, Token::Text { .. } | Token::Cdata { .. });
        let after_text = std::mem::replace(&mut self.after_text, is_text);
        let outside = self.open.is_empty();
        match token {
            Token::Text { text } if outside => {
                if !text.as_str().trim_matches(is_xml_space).is_empty() {
                    return Err(Refusal::at(text.start(), "text outside the root element"));
                }
            }
            Token::Cdata { span, .. } if outside => {
                return Err(Refusal::at(span.start(), "CDATA outside the root element"));
            }
            Token::Declaration { span, .. } => {
                return Err(Refusal::at(
                    span.start(),
                    "an XML declaration after the start",
                ));
            }
            // `PITarget ::= Name - (('X' | 'x') ('M' | 'm') ('L' | 'l'))`,
            // which xmlparser does not check.
            Token::ProcessingInstruction { target, span, .. } => {
                if target.as_str().eq_ignore_ascii_case("xml") {
                    return Err(Refusal::at(
                        target.start(),
                        "a reserved processing instruction target",
                    ));
                }
                self.count_node(span.start())?;
            }
            Token::Comment { span, .. } => self.count_node(span.start())?,
            Token::DtdStart { span, .. }
            | Token::EmptyDtd { span, .. }
            | Token::EntityDeclaration { span, .. }
            | Token::DtdEnd { span } => return Err(Refusal::at(span.start(), dtd_message())),
            Token::ElementStart {
                prefix,
                local,
                span,
            } => {
                if self.root_done {
                    return Err(Refusal::at(span.start(), "a second root element"));
                }
                if prefix.as_str() == "xmlns" {
                    return Err(Refusal::at(span.start(), "the 'xmlns' prefix is used"));
                }
                if self.open.len() > self.limits.max_depth {
                    return Err(Refusal::at(
                        span.start(),
                        format!(
                            "elements are nested more than {} levels deep",
                            self.limits.max_depth
                        ),
                    ));
                }
                self.attribute_prefixes.clear();
                self.open.push(Open {
                    node: Node {
                        start: span.start() as u32,
                        end: 0,
                        attributes_start: self.tree.attributes.len() as u32,
                        children: (0, 0),
                        attribute_count: 0,
                    },
                    namespace: NONE,
                    prefix: prefix.as_str(),
                    local: local.as_str(),
                    first_child: self.finished.len(),
                    scope_len: self.scope.len(),
                });
            }
            Token::Attribute {
                prefix,
                local,
                value,
                span,
            } => self.attribute(prefix.as_str(), local.as_str(), value, span.start())?,
            Token::ElementEnd { end, span } => self.element_end(end, span)?,
            Token::Text { text } => {
                if !after_text {
                    self.count_node(text.start())?;
                }
                if text.as_str().contains('&') {
                    check_references(text.as_str(), text.start())?;
                }
            }
            Token::Cdata { span, .. } => {
                if !after_text {
                    self.count_node(span.start())?;
                }
            }
        }
        Ok(())
    }

    fn attribute(
        &mut self,
        prefix: &'t str,
        local: &'t str,
        value: xmlparser::StrSpan<'t>,
        start: usize,
    ) -> Result<(), Refusal> {
        let decoded = normalize_attribute(value.as_str(), value.start())?;
        let value_str = decoded.as_deref().unwrap_or(value.as_str());
        let own_scope = self.open.last().map_or(0, |o| o.scope_len);
        let declare = match (prefix, local) {
            ("xmlns", name) => Some(name),
            ("", "xmlns") => Some(""),
            _ => None,
        };
        if let Some(name) = declare {
            let refused = value_str == XMLNS_URI
                || (name == "xml") != (value_str == XML_URI)
                || self.scope[own_scope..].iter().any(|(p, _)| *p == name);
            if refused {
                return Err(Refusal::at(start, "an invalid namespace declaration"));
            }
            // The xml namespace is never added to the bindings.
            if name != "xml" {
                if self.declarations.insert((name, value_str.into()))
                    && self.declarations.len() > usize::from(u16::MAX) + 1
                {
                    return Err(Refusal::at(start, "too many distinct namespaces"));
                }
                let next = self.tree.namespaces.len() as u32;
                let index = *self.uri_index.entry(value_str.into()).or_insert(next);
                if index == next {
                    self.tree.namespaces.push(value_str.into());
                }
                self.scope.push((name, index));
            }
            return Ok(());
        }
        if let Some(s) = decoded {
            let index = self.tree.attributes.len() as u32;
            self.tree.decoded.push((index, s.into_boxed_str()));
        }
        self.tree.attributes.push(AttributeData {
            name_start: start as u32,
            value_start: value.start() as u32,
        });
        self.attribute_prefixes.push(prefix);
        Ok(())
    }

    /// The namespace index bound to `prefix` in scope (`NONE` for no prefix
    /// and no default namespace), or a refusal for an unknown prefix.
    fn resolve(&self, prefix: &str, at: usize) -> Result<u32, Refusal> {
        match self.scope.iter().rev().find(|(p, _)| *p == prefix) {
            Some((_, i)) => Ok(*i),
            None if prefix.is_empty() => Ok(NONE),
            None if prefix == "xacro" && self.limits.undeclared_xacro_prefix => Ok(NONE),
            None => Err(Refusal::at(
                at,
                format!("an unknown namespace prefix '{prefix}'"),
            )),
        }
    }

    /// Checks the attributes of the start tag just read: known prefixes and
    /// no two with the same expanded name. Returns how many there are.
    fn check_attributes(&self, from: usize) -> Result<u16, Refusal> {
        let attributes = &self.tree.attributes[from..];
        let Ok(count) = u16::try_from(attributes.len()) else {
            return Err(Refusal::at(
                attributes[0].name_start as usize,
                "too many attributes",
            ));
        };
        let mut expanded: Vec<(u32, &str)> = Vec::with_capacity(attributes.len());
        for (a, prefix) in attributes.iter().zip(&self.attribute_prefixes) {
            let start = a.name_start as usize;
            let qname = name_at(self.text, start, b"=");
            let local = qname.rsplit(':').next().unwrap_or(qname);
            let namespace = match *prefix {
                "" => NONE,
                // Bound by definition; never among the declared bindings.
                "xml" => NONE - 1,
                p => self.resolve(p, start)?,
            };
            if expanded.contains(&(namespace, local)) {
                return Err(Refusal::at(
                    start,
                    format!("attribute '{local}' is already defined"),
                ));
            }
            expanded.push((namespace, local));
        }
        Ok(count)
    }

    fn element_end(
        &mut self,
        end: xmlparser::ElementEnd<'t>,
        span: xmlparser::StrSpan<'t>,
    ) -> Result<(), Refusal> {
        use xmlparser::ElementEnd;
        let Some(open) = self.open.last() else {
            return Err(Refusal::at(span.start(), "unexpected close tag"));
        };
        match end {
            ElementEnd::Open | ElementEnd::Empty => {
                let (start, prefix) = (open.node.start as usize, open.prefix);
                let attributes_start = open.node.attributes_start as usize;
                let attribute_count = self.check_attributes(attributes_start)?;
                let namespace = self.resolve(prefix, start + 1)?;
                self.count_node(start)?;
                if let Some(open) = self.open.last_mut() {
                    open.namespace = namespace;
                    open.node.attribute_count = attribute_count;
                }
                if matches!(end, ElementEnd::Empty) {
                    self.close(span.end());
                }
            }
            ElementEnd::Close(prefix, local) => {
                if open.prefix != prefix.as_str() || open.local != local.as_str() {
                    return Err(Refusal::at(span.start(), "a close tag that does not match"));
                }
                self.close(span.end());
            }
        }
        Ok(())
    }

    /// Finishes the innermost open element, ending at `end`.
    fn close(&mut self, end: usize) {
        let Some(open) = self.open.pop() else {
            return;
        };
        let mut node = open.node;
        node.end = end as u32;
        let first = self.tree.nodes.len() as u32;
        for (child, namespace) in self.finished.drain(open.first_child..) {
            push_node(&mut self.tree, child, namespace);
        }
        node.children = (first, self.tree.nodes.len() as u32);
        self.scope.truncate(open.scope_len);
        if self.open.is_empty() {
            self.tree.root = self.tree.nodes.len() as u32;
            push_node(&mut self.tree, node, open.namespace);
            self.root_done = true;
        } else {
            self.finished.push((node, open.namespace));
        }
    }
}

fn push_node(tree: &mut Tree, node: Node, namespace: u32) {
    if namespace != NONE {
        tree.element_namespaces
            .push((tree.nodes.len() as u32, namespace));
    }
    tree.nodes.push(node);
}

fn is_xml_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\r')
}

/// Where the XML declaration (and a byte-order mark) ends, read as
/// roxmltree reads it: `version`, then optionally `encoding` and
/// `standalone`, each `name = "any value"`, then `?>`.
fn declaration_end(text: &str) -> Result<usize, Refusal> {
    let start = if text.starts_with('\u{feff}') { 3 } else { 0 };
    if !text[start..].starts_with("<?xml ") {
        return Ok(start);
    }
    let refuse = |at: usize| Refusal::at(at, "a malformed XML declaration");
    let mut i = start + 5;
    let skip_spaces =
        |i: usize| i + text[i..].len() - text[i..].trim_start_matches(is_xml_space).len();
    // After each part: white space, or `?>`, or the end of the text.
    let spaces = |i: usize| {
        let j = skip_spaces(i);
        if j > i || text[i..].starts_with("?>") || i == text.len() {
            Ok(j)
        } else {
            Err(refuse(i))
        }
    };
    let attribute = |i: usize| {
        let name = text[i..]
            .find(|c: char| !(c.is_alphanumeric() || matches!(c, ':' | '_' | '-' | '.')))
            .unwrap_or(text.len() - i);
        // A qualified name: at most one `:`, and a name after it.
        let qname_ok = match text[i..i + name].split_once(':') {
            Some((_, local)) => {
                !local.contains(':') && local.starts_with(|c: char| c.is_alphabetic() || c == '_')
            }
            None => name > 0,
        };
        let j = skip_spaces(i + name);
        if !qname_ok || !text[j..].starts_with('=') {
            return Err(refuse(i));
        }
        let j = skip_spaces(j + 1);
        let quote = match text[j..].chars().next() {
            Some(q @ ('"' | '\'')) => q,
            _ => return Err(refuse(j)),
        };
        let value = text[j + 1..].find([quote, '<']).ok_or_else(|| refuse(j))?;
        if !text[j + 1 + value..].starts_with(quote) {
            return Err(refuse(j + 1 + value));
        }
        Ok(j + 1 + value + 1)
    };
    i = spaces(i)?;
    if !text[i..].starts_with("version") {
        return Err(refuse(i));
    }
    i = spaces(attribute(i)?)?;
    if text[i..].starts_with("encoding") {
        i = spaces(attribute(i)?)?;
    }
    if text[i..].starts_with("standalone") {
        i = attribute(i)?;
    }
    i = skip_spaces(i);
    if !text[i..].starts_with("?>") {
        return Err(refuse(i));
    }
    Ok(i + 2)
}

/// The name starting at `start`: up to white space or one of `ends`.
fn name_at<'a>(text: &'a str, start: usize, ends: &[u8]) -> &'a str {
    let rest = &text[start..];
    let len = rest
        .bytes()
        .position(|b| b.is_ascii_whitespace() || ends.contains(&b))
        .unwrap_or(rest.len());
    &rest[..len]
}

/// The offset of the first character XML does not allow anywhere (control
/// characters other than tab, line feed and carriage return; U+FFFE, U+FFFF).
fn first_non_xml_char(text: &str) -> Option<usize> {
    text.bytes()
        .position(|b| b < 0x20 && !matches!(b, b'\t' | b'\n' | b'\r'))
        .into_iter()
        .chain(text.find(['\u{fffe}', '\u{ffff}']))
        .min()
}

/// A character or predefined entity reference at the start of `s` (which
/// starts with `&`): the character and the reference's length.
fn reference(s: &str) -> Option<(char, usize)> {
    let end = s.find(';')?;
    let body = &s[1..end];
    let c = if let Some(hex) = body.strip_prefix("#x") {
        hex_or_decimal(hex, 16)?
    } else if let Some(decimal) = body.strip_prefix('#') {
        hex_or_decimal(decimal, 10)?
    } else {
        match body {
            "quot" => '"',
            "amp" => '&',
            "apos" => '\'',
            "lt" => '<',
            "gt" => '>',
            _ => return None,
        }
    };
    Some((c, end + 1))
}

fn hex_or_decimal(digits: &str, radix: u32) -> Option<char> {
    if digits.is_empty() || !digits.chars().all(|c| c.is_digit(radix)) {
        return None;
    }
    let c = char::from_u32(u32::from_str_radix(digits, radix).ok()?)?;
    let xml_char = matches!(c, '\t' | '\n' | '\r' | '\u{20}'..='\u{d7ff}' | '\u{e000}'..='\u{fffd}')
        || c >= '\u{10000}';
    xml_char.then_some(c)
}

/// Every `&` in text content starts a reference we can decode (no DTD, so
/// only character references and the five predefined entities).
fn check_references(text: &str, start: usize) -> Result<(), Refusal> {
    for (i, _) in text.match_indices('&') {
        if reference(&text[i..]).is_none() {
            return Err(Refusal::at(
                start + i,
                "malformed or unknown entity reference",
            ));
        }
    }
    Ok(())
}

/// Attribute-value normalisation as XML (and roxmltree) define it:
/// references decoded, tab, line feed and carriage return (a CRLF pair
/// counting once) read as spaces, a character reference kept as written.
/// `None` when the value is its text unchanged.
fn normalize_attribute(value: &str, start: usize) -> Result<Option<String>, Refusal> {
    if !value.contains(['&', '\t', '\n', '\r']) {
        return Ok(None);
    }
    let mut out = String::with_capacity(value.len());
    let mut rest = value;
    while let Some(c) = rest.chars().next() {
        match c {
            '&' => {
                let Some((decoded, len)) = reference(rest) else {
                    let at = start + value.len() - rest.len();
                    return Err(Refusal::at(at, "malformed or unknown entity reference"));
                };
                out.push(decoded);
                rest = &rest[len..];
                continue;
            }
            '\r' if rest[1..].starts_with('\n') => {}
            '\t' | '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
        rest = &rest[c.len_utf8()..];
    }
    Ok(Some(out))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn source(text: &str) -> Source {
        Source::new(Path::new("t"), text.to_string())
    }

    #[test]
    fn keeps_attribute_spans_and_qualified_names() {
        let text = r#"<robot name="r" xmlns:drake="x"><link name="a" drake:foo="1"/></robot>"#;
        let source = source(text);
        let tree = parse(&source, XmlLimits::default()).unwrap();
        let root = tree.root(&source);
        assert_eq!(root.name(), "robot");
        // A namespace declaration is not an attribute.
        assert_eq!(root.attributes().count(), 1);
        let link = root.children().next().unwrap();
        assert_eq!(link.name(), "link");
        let foo = link.attr("drake:foo").unwrap();
        assert_eq!(&text[foo.value_range.clone()], "1");
        assert_eq!(&text[foo.range.clone()], r#"drake:foo="1""#);
        assert_eq!(&text[link.name_range()], "link");
        assert_eq!(&text[link.range()], r#"<link name="a" drake:foo="1"/>"#);
    }

    #[test]
    fn values_are_decoded_and_normalised_as_roxmltree_does() {
        let text =
            "<r a=\"x &amp; &#x41;&#10;\" b=\"1\r\n2\t3\" c='&lt;'><!-- c --><s>&gt;</s></r>";
        let source = source(text);
        let tree = parse(&source, XmlLimits::default()).unwrap();
        let root = tree.root(&source);
        let doc = roxmltree::Document::parse(text).unwrap();
        let theirs = doc.root_element();
        for name in ["a", "b", "c"] {
            assert_eq!(root.attr_value(name), theirs.attribute(name), "{name}");
        }
        assert_eq!(root.children().len(), 1);
    }

    #[test]
    fn refusals_carry_roxmltree_messages() {
        for (text, what) in [
            ("<robot><link></robot>", "expected 'link' tag, not 'robot'"),
            (
                "<r a='1' a='2'/>",
                "attribute 'a' at 1:10 is already defined",
            ),
            ("<r>&nbsp;</r>", "unknown entity reference 'nbsp'"),
            ("<r a='&#0;'/>", "malformed entity reference"),
            ("<r>\u{1}</r>", "non-XML character"),
            ("<r/><r/>", ""),
            ("<r>", "never closed"),
        ] {
            let err = parse(&source(text), XmlLimits::default()).unwrap_err();
            assert!(err.message.contains(what), "{text}: {}", err.message);
        }
        let err = parse(&source("<r><xacro:x/></r>"), XmlLimits::default()).unwrap_err();
        assert_eq!(err.unknown_prefix.as_deref(), Some("xacro"));
        assert_eq!(err.at, LineColumn { line: 1, column: 5 });
    }

    #[test]
    fn doctype_is_refused_with_a_position() {
        let text = "<?xml version=\"1.0\"?>\n<!DOCTYPE r [<!ENTITY a \"b\">]>\n<robot/>";
        let err = parse(&source(text), XmlLimits::default()).unwrap_err();
        assert!(err.message.contains("DOCTYPE"), "{}", err.message);
        assert_eq!(err.at, LineColumn { line: 2, column: 1 });
    }

    #[test]
    fn nesting_depth_and_node_count_are_bounded() {
        let text = format!("{}{}", "<a>".repeat(300), "</a>".repeat(300));
        let err = parse(&source(&text), XmlLimits::default()).unwrap_err();
        assert!(err.message.contains("nested"));
        let limits = XmlLimits {
            max_nodes: 10,
            ..XmlLimits::default()
        };
        let text = format!("<a>{}</a>", "<b/>".repeat(20));
        let err = parse(&source(&text), limits).unwrap_err();
        assert!(
            err.message.contains("more than 10 XML nodes"),
            "{}",
            err.message
        );
    }
}
