//! The expanded document: an element tree whose every element, attribute
//! and text remembers where in the xacro sources it came from, written out
//! as URDF text together with the [`SourceMap`] from that text back to the
//! sources.
//!
//! Owns the output tree, its serialisation (escaping, namespace
//! declarations for every prefix used) and the map's layout and lookup.
//! What an origin means to a user (notes, fixes) is `map`'s concern.

use std::collections::BTreeMap;
use std::ops::Range;

/// Where a piece of an output value came from.
#[derive(Debug, Clone, PartialEq)]
pub enum SegKind {
    /// Text copied from the source starting at `start`; `exact` when the
    /// output bytes are those source bytes (no entity, no `$$` escape).
    Literal { file: u32, start: u32, exact: bool },
    /// The result of `${...}` or `$(...)` at `span`; `literal` is where its
    /// value was written as a literal, when it is a bare name (or argument)
    /// whose value was never computed.
    Expr {
        file: u32,
        span: Range<u32>,
        literal: Option<Literal>,
    },
}

/// A literal text in a source file that a value was read from.
#[derive(Debug, Clone, PartialEq)]
pub struct Literal {
    pub file: u32,
    pub span: Range<u32>,
    /// The frame in which the literal was written (a call site's frame).
    pub frame: u32,
    /// The property, parameter or argument it was bound to.
    pub name: String,
    /// `span` is the expression that computed the value, not a literal.
    pub computed: bool,
}

/// `len` bytes of an output value and where they came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Seg {
    pub len: u32,
    pub kind: SegKind,
}

#[derive(Debug, Clone)]
pub struct OutAttribute {
    pub name: String,
    pub namespace: Option<Box<str>>,
    pub value: String,
    /// The source attribute (`name="value"`) and its value; for
    /// `<xacro:attribute>`, that element's `value` attribute.
    pub file: u32,
    pub span: Range<u32>,
    pub value_span: Range<u32>,
    pub frame: u32,
    pub segs: Vec<Seg>,
}

#[derive(Debug, Clone)]
pub struct OutElement {
    pub name: String,
    pub namespace: Option<Box<str>>,
    pub attributes: Vec<OutAttribute>,
    pub children: Vec<OutNode>,
    /// The source element (a literal element, or `<xacro:element>`).
    pub file: u32,
    pub node: u32,
    pub frame: u32,
    /// The tag was written literally (not computed by `xacro:element`).
    pub literal_tag: bool,
}

#[derive(Debug, Clone)]
pub enum OutNode {
    Element(Box<OutElement>),
    Text {
        text: String,
        segs: Vec<Seg>,
        frame: u32,
    },
    Comment(String),
    /// Where Python xacro's empty text node (`_empty_text_node`) sits: it
    /// stops `remove_previous_comments` while it is the current one
    /// (`Expander::barrier`); it writes nothing.
    Barrier(u64),
}

/// One output element in the map.
#[derive(Debug, Clone)]
pub struct MapElement {
    /// Output bytes of the whole element and of its name.
    pub range: Range<u32>,
    pub name_range: Range<u32>,
    pub start_tag_end: u32,
    pub end_tag: Option<Range<u32>>,
    pub file: u32,
    pub node: u32,
    pub frame: u32,
    pub literal_tag: bool,
    /// Indices into `Layout::attributes`.
    pub attributes: Range<u32>,
    /// Indices into `Layout::elements` of the children (contiguous,
    /// in output order).
    pub children: Range<u32>,
}

#[derive(Debug, Clone)]
pub struct MapAttribute {
    pub range: Range<u32>,
    pub value_range: Range<u32>,
    pub file: u32,
    pub span: Range<u32>,
    pub value_span: Range<u32>,
    pub frame: u32,
    /// The output bytes are the value as is (no escape was written).
    pub raw: bool,
    pub segs: Vec<Seg>,
}

#[derive(Debug, Clone)]
pub struct MapText {
    pub range: Range<u32>,
    pub frame: u32,
    pub raw: bool,
    pub segs: Vec<Seg>,
}

/// The element tree of the output text, laid out for lookup by offset.
#[derive(Debug, Clone, Default)]
pub struct Layout {
    /// Every output element, children of one element contiguous.
    pub elements: Vec<MapElement>,
    /// Every output attribute, those of one element contiguous.
    pub attributes: Vec<MapAttribute>,
    /// Every output text node.
    pub texts: Vec<MapText>,
    /// Index in `elements` of the root element.
    pub root: u32,
}

impl Layout {
    /// The innermost element whose output range holds `range`.
    pub fn element_at(&self, range: &Range<usize>) -> Option<u32> {
        let contains = |e: &MapElement| {
            (e.range.start as usize) <= range.start && range.end <= e.range.end as usize
        };
        let mut at = self.root;
        if !contains(self.elements.get(at as usize)?) {
            return None;
        }
        loop {
            let e = &self.elements[at as usize];
            let kids = &self.elements[e.children.start as usize..e.children.end as usize];
            let i = kids.partition_point(|k| (k.range.start as usize) <= range.start);
            match i.checked_sub(1).map(|j| (j, &kids[j])) {
                Some((j, k)) if contains(k) => at = e.children.start + j as u32,
                _ => return Some(at),
            }
        }
    }
}

fn escape_text(s: &str, out: &mut String) {
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c => out.push(c),
        }
    }
}

fn escape_attribute(s: &str, out: &mut String) {
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
}

fn needs_escape(s: &str, attribute: bool) -> bool {
    s.contains(['&', '<', '>']) || (attribute && s.contains(['"', '\n', '\r', '\t']))
}

struct Writer {
    out: String,
    layout: Layout,
    /// Children of each element, gathered while writing, laid out after.
    pending: Vec<Vec<MapElement>>,
}

/// Every prefix the tree uses, with the URI it was declared with.
fn used_prefixes(e: &OutElement, out: &mut BTreeMap<String, String>) {
    let mut note = |name: &str, ns: &Option<Box<str>>| {
        if let (Some((prefix, _)), Some(uri)) = (name.split_once(':'), ns)
            && prefix != "xml"
            && prefix != "xmlns"
        {
            out.entry(prefix.to_string())
                .or_insert_with(|| uri.to_string());
        }
    };
    note(&e.name, &e.namespace);
    for a in &e.attributes {
        note(&a.name, &a.namespace);
    }
    for c in &e.children {
        if let OutNode::Element(child) = c {
            used_prefixes(child, out);
        }
    }
}

/// Writes `root` as a document: the XML declaration, `banner` as a
/// comment, then the element. Returns the text and its layout.
/// Attributes and texts are laid out in output order.
pub fn write(root: &OutElement, banner: &str) -> (String, Layout) {
    let mut w = Writer {
        out: String::with_capacity(64 * 1024),
        layout: Layout::default(),
        pending: vec![Vec::new()],
    };
    w.out.push_str("<?xml version=\"1.0\"?>\n<!-- ");
    w.out.push_str(&banner.replace("--", "- -"));
    w.out.push_str(" -->\n");
    // Declare on the root every prefix used below and not declared there.
    let mut prefixes = BTreeMap::new();
    used_prefixes(root, &mut prefixes);
    let declared: Vec<&str> = root
        .attributes
        .iter()
        .filter_map(|a| a.name.strip_prefix("xmlns:"))
        .collect();
    let extra: Vec<(String, String)> = prefixes
        .into_iter()
        .filter(|(p, _)| !declared.contains(&p.as_str()))
        .collect();
    w.element(root, &extra);
    w.out.push('\n');
    let mut top = w.pending.pop().unwrap_or_default();
    let root_map = top.pop();
    if let Some(m) = root_map {
        w.layout.root = w.layout.elements.len() as u32;
        w.layout.elements.push(m);
    }
    (w.out, w.layout)
}

impl Writer {
    fn pos(&self) -> u32 {
        self.out.len() as u32
    }

    fn element(&mut self, e: &OutElement, extra_namespaces: &[(String, String)]) {
        let start = self.pos();
        self.out.push('<');
        let name_start = self.pos();
        self.out.push_str(&e.name);
        let name_range = name_start..self.pos();
        let attributes_start = self.layout.attributes.len() as u32;
        for (prefix, uri) in extra_namespaces {
            self.out.push_str(" xmlns:");
            self.out.push_str(prefix);
            self.out.push_str("=\"");
            escape_attribute(uri, &mut self.out);
            self.out.push('"');
        }
        for a in &e.attributes {
            self.out.push(' ');
            let a_start = self.pos();
            self.out.push_str(&a.name);
            self.out.push_str("=\"");
            let v_start = self.pos();
            let raw = !needs_escape(&a.value, true);
            if raw {
                self.out.push_str(&a.value);
            } else {
                escape_attribute(&a.value, &mut self.out);
            }
            let v_end = self.pos();
            self.out.push('"');
            self.layout.attributes.push(MapAttribute {
                range: a_start..self.pos(),
                value_range: v_start..v_end,
                file: a.file,
                span: a.span.clone(),
                value_span: a.value_span.clone(),
                frame: a.frame,
                raw,
                segs: a.segs.clone(),
            });
        }
        let attributes = attributes_start..self.layout.attributes.len() as u32;
        self.pending.push(Vec::new());
        let end_tag;
        let start_tag_end;
        if e.children.is_empty() {
            self.out.push_str("/>");
            start_tag_end = self.pos();
            end_tag = None;
        } else {
            self.out.push('>');
            start_tag_end = self.pos();
            let mut i = 0;
            while i < e.children.len() {
                match &e.children[i] {
                    OutNode::Element(child) => self.element(child, &[]),
                    OutNode::Text { text, segs, frame } => {
                        // Of a run of white-space-only texts (what removed
                        // xacro elements leave), keep the last.
                        let blank = |n: &OutNode| matches!(n, OutNode::Text { text, .. } if text.trim().is_empty());
                        // Markers write nothing: the next node is past them.
                        let next = e.children[i + 1..]
                            .iter()
                            .find(|n| !matches!(n, OutNode::Barrier(_)));
                        if blank(&e.children[i]) && next.is_some_and(blank) {
                            i += 1;
                            continue;
                        }
                        let t_start = self.pos();
                        let raw = !needs_escape(text, false);
                        if raw {
                            self.out.push_str(text);
                        } else {
                            escape_text(text, &mut self.out);
                        }
                        if !text.trim().is_empty() {
                            self.layout.texts.push(MapText {
                                range: t_start..self.pos(),
                                frame: *frame,
                                raw,
                                segs: segs.clone(),
                            });
                        }
                    }
                    OutNode::Barrier(_) => {}
                    OutNode::Comment(c) => {
                        self.out.push_str("<!--");
                        self.out.push_str(&c.replace("--", "- -"));
                        if c.ends_with('-') {
                            self.out.push(' ');
                        }
                        self.out.push_str("-->");
                    }
                }
                i += 1;
            }
            let close = self.pos();
            self.out.push_str("</");
            self.out.push_str(&e.name);
            self.out.push('>');
            end_tag = Some(close..self.pos());
        }
        let kids = self.pending.pop().unwrap_or_default();
        let children_start = self.layout.elements.len() as u32;
        self.layout.elements.extend(kids);
        let children = children_start..self.layout.elements.len() as u32;
        let m = MapElement {
            range: start..self.pos(),
            name_range,
            start_tag_end,
            end_tag,
            file: e.file,
            node: e.node,
            frame: e.frame,
            literal_tag: e.literal_tag,
            attributes,
            children,
        };
        if let Some(siblings) = self.pending.last_mut() {
            siblings.push(m);
        }
    }
}
