//! The element walk: each element of a source tree expanded in its scope
//! (a literal element with its attributes substituted, or a xacro
//! element handed to its handler), texts substituted, comments kept or
//! dropped as Python xacro's `eval_all` keeps them.
//!
//! Owns the walk, the output depth limit and the small xacro elements
//! (`arg`, `element`, `attribute`, `if`/`unless`); includes, properties
//! and macros have their own files.

use std::cell::RefCell;
use std::rc::Rc;

use super::scope::{Macros, MacrosRef, Scope, ScopeRef};
use super::{Expander, R, TextOrigin, boolean};
use crate::xacro::NO_FRAME;
use crate::xacro::input::{Element, Node};
use crate::xacro::output::{Literal, OutAttribute, OutElement, OutNode, Seg, SegKind};

/// Output elements nested deeper than this are refused (as the URDF
/// reader refuses them), where the expansion reaches it.
const MAX_DEPTH: usize = 256;

fn is_space(s: &str) -> bool {
    !s.is_empty() && s.chars().all(char::is_whitespace)
}

impl Expander<'_> {
    /// The whole expansion of the top file's root element.
    pub fn expand_root(&mut self, file: u32) -> R<OutElement> {
        let f = self.files[file as usize].clone();
        let Some(Node::Element(root)) = f.nodes.first() else {
            return Err(self.err(file, 0..0, "the file has no root element"));
        };
        self.file_stack.push(file);
        let scope: ScopeRef = Rc::new(RefCell::new(Scope::default()));
        let macros: MacrosRef = Rc::new(RefCell::new(Macros::default()));
        let mut out = self.regular(file, 0, root, &root.name, true, &scope, &macros)?;
        if let Some(ns) = root.attr("xacro:targetNamespace") {
            out.attributes.push(OutAttribute {
                name: "xmlns".into(),
                namespace: None,
                value: ns.value.to_string(),
                file,
                span: ns.span.clone(),
                value_span: ns.value_span.clone(),
                frame: NO_FRAME,
                segs: Vec::new(),
            });
        }
        self.file_stack.pop();
        Ok(out)
    }

    /// A literal element (or one renamed by `xacro:element`): attributes
    /// evaluated, `xacro:` attributes dropped, children expanded.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn regular(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        name: &str,
        literal_tag: bool,
        scope: &ScopeRef,
        macros: &MacrosRef,
    ) -> R<OutElement> {
        let mut attributes = Vec::with_capacity(e.attributes.len() + e.namespaces.len());
        for (prefix, uri) in &e.namespaces {
            if &**prefix == "xacro" {
                continue;
            }
            attributes.push(OutAttribute {
                name: if prefix.is_empty() {
                    "xmlns".into()
                } else {
                    format!("xmlns:{prefix}")
                },
                namespace: None,
                value: uri.to_string(),
                file,
                span: e.name_span.clone(),
                value_span: e.name_span.clone(),
                frame: self.frame,
                segs: Vec::new(),
            });
        }
        for a in &e.attributes {
            if a.name.starts_with("xacro:") {
                continue;
            }
            let ev = self.eval_attr(file, a, scope)?;
            let value = ev.value.to_py_str();
            self.count_output(a.name.len() + value.len() + 4, file, &a.span)?;
            attributes.push(OutAttribute {
                name: a.name.to_string(),
                namespace: a.namespace.clone(),
                value,
                file,
                span: a.span.clone(),
                value_span: a.value_span.clone(),
                frame: self.frame,
                segs: ev.segs,
            });
        }
        self.count_output(2 * name.len() + 5, file, &e.name_span)?;
        if self.depth >= MAX_DEPTH {
            return Err(self.err(
                file,
                e.name_span.clone(),
                format!(
                    "elements nested more than {MAX_DEPTH} deep in the expansion; stopped here"
                ),
            ));
        }
        self.depth += 1;
        let mut children = Vec::with_capacity(e.children.len());
        let r = self.children(
            file,
            &e.children,
            scope,
            macros,
            &mut children,
            &mut attributes,
        );
        self.depth -= 1;
        r?;
        Ok(OutElement {
            name: name.to_string(),
            namespace: if literal_tag {
                e.namespace.clone()
            } else {
                None
            },
            attributes,
            children,
            file,
            node,
            frame: self.frame,
            literal_tag,
        })
    }

    /// Python xacro's `eval_all` loop over the children of an element.
    pub(super) fn children(
        &mut self,
        file: u32,
        children: &[u32],
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
        parent_attributes: &mut Vec<OutAttribute>,
    ) -> R<()> {
        let f = self.files[file as usize].clone();
        let mut eval_comments = false;
        // The enclosing element's, restored for its handler after these.
        let has_next = self.has_next;
        for (k, &c) in children.iter().enumerate() {
            match &f.nodes[c as usize] {
                Node::Element(e) => {
                    eval_comments = false;
                    self.has_next = k + 1 < children.len();
                    self.element(file, c, e, None, scope, macros, out, parent_attributes)?;
                }
                Node::Text { text, span, exact } => {
                    let origin = TextOrigin {
                        file,
                        span: span.clone(),
                        exact: *exact,
                    };
                    let (value, segs) = if text.contains('$') {
                        let ev = self.eval_text(text, &origin, scope)?;
                        (ev.value.to_py_str(), ev.segs)
                    } else {
                        let segs = vec![Seg {
                            len: text.len() as u32,
                            kind: SegKind::Literal {
                                file,
                                start: span.start,
                                exact: *exact,
                            },
                        }];
                        (text.to_string(), segs)
                    };
                    if !value.trim().is_empty() {
                        eval_comments = false;
                    }
                    self.count_output(value.len(), file, span)?;
                    out.push(OutNode::Text {
                        text: value,
                        segs,
                        frame: self.frame,
                    });
                }
                Node::Comment(text) => {
                    if text.contains("xacro:eval-comments") {
                        eval_comments = !text.contains("xacro:eval-comments:off");
                    } else if eval_comments {
                        let origin = TextOrigin {
                            file,
                            span: 0..0,
                            exact: false,
                        };
                        let v = self.eval_text(text, &origin, scope)?.value.to_py_str();
                        out.push(OutNode::Comment(v));
                    } else {
                        out.push(OutNode::Comment(text.to_string()));
                    }
                }
            }
        }
        self.has_next = has_next;
        Ok(())
    }

    /// `remove_previous_comments`: comments just before a xacro element
    /// describe it, and go with it. Stopped by anything else (white space
    /// of at most one line break is passed over), after which Python moves
    /// its empty-text marker behind the element when the element has a
    /// next sibling: then this returns the marker's new id, and the caller
    /// pushes [`OutNode::Barrier`] with it after the element's output, so
    /// comments its expansion ends with stay.
    pub(super) fn remove_previous_comments(&mut self, out: &mut Vec<OutNode>) -> Option<u64> {
        let mut i = out.len();
        while i > 0 {
            match &out[i - 1] {
                // A marker that has moved on is not there any more.
                OutNode::Barrier(id) if *id != self.barrier => i -= 1,
                OutNode::Text { text, .. } if is_space(text) && text.matches('\n').count() <= 1 => {
                    i -= 1;
                }
                OutNode::Comment(c) => {
                    let eval_comments = c.contains("xacro:eval-comments");
                    out.remove(i - 1);
                    i -= 1;
                    if eval_comments {
                        return None;
                    }
                }
                _ => {
                    if !self.has_next {
                        return None;
                    }
                    self.barrier += 1;
                    return Some(self.barrier);
                }
            }
        }
        None
    }

    /// Pushes the marker [`Self::remove_previous_comments`] placed, if any.
    pub(super) fn place_barrier(out: &mut Vec<OutNode>, barrier: Option<u64>) {
        if let Some(id) = barrier {
            out.push(OutNode::Barrier(id));
        }
    }

    #[allow(clippy::too_many_arguments)]
    /// One element: a xacro element to its handler, any other copied with
    /// its attributes and children expanded.
    pub(super) fn element(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        renamed: Option<&str>,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
        parent_attributes: &mut Vec<OutAttribute>,
    ) -> R<()> {
        let name = renamed.unwrap_or(&e.name);
        match name {
            "xacro:insert_block" => self.insert_block(file, e, scope, macros, out),
            "xacro:include" => self.include(file, e, scope, macros, out, parent_attributes),
            "xacro:property" => self.property(file, node, e, scope, out),
            "xacro:macro" => self.define_macro(file, node, e, macros, out),
            "xacro:arg" => self.declare_arg(file, e, scope, out),
            "xacro:element" => self.renamed_element(
                file,
                node,
                e,
                renamed,
                scope,
                macros,
                out,
                parent_attributes,
            ),
            "xacro:attribute" => self.attribute(file, e, scope, parent_attributes),
            "xacro:if" | "xacro:unless" => {
                self.conditional(file, e, name == "xacro:if", scope, macros, out)
            }
            n if n.starts_with("xacro:") => self.call(
                file,
                e,
                n,
                renamed.is_some(),
                scope,
                macros,
                out,
                parent_attributes,
            ),
            _ => {
                let el = self.regular(file, node, e, name, true, scope, macros)?;
                out.push(OutNode::Element(Box::new(el)));
                Ok(())
            }
        }
    }

    /// `xacro:arg`: declares an argument with its default, unless given.
    fn declare_arg(
        &mut self,
        file: u32,
        e: &Element,
        scope: &ScopeRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        let barrier = self.remove_previous_comments(out);
        Self::place_barrier(out, barrier);
        self.check_attrs(file, e, &["name", "default"]);
        let name = self.required(file, e, "name")?;
        let default = self.required(file, e, "default")?;
        if !self.args.contains_key(&*name.value) {
            let ev = self.eval_attr(file, default, scope)?;
            let lit = ev.lit.map(|l| Literal {
                name: format!("xacro:arg '{}'", name.value),
                ..l
            });
            self.args
                .insert(name.value.to_string(), (ev.value.to_py_str(), lit));
        }
        Ok(())
    }

    /// `xacro:element`: a literal element with a computed name (or a xacro
    /// element, when the name computed is one).
    #[allow(clippy::too_many_arguments)]
    fn renamed_element(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        renamed: Option<&str>,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
        parent_attributes: &mut Vec<OutAttribute>,
    ) -> R<()> {
        let Some(a) = e.attr("xacro:name").filter(|_| renamed.is_none()) else {
            return Err(self.err(
                file,
                e.name_span.clone(),
                "xacro:element: missing attribute 'xacro:name'",
            ));
        };
        let new_name = self.eval_attr(file, a, scope)?.value.to_py_str();
        if new_name.is_empty() {
            return Err(self.err(file, a.value_span.clone(), "xacro:element: empty name"));
        }
        if new_name.starts_with("xacro:") {
            return self.element(
                file,
                node,
                e,
                Some(&new_name),
                scope,
                macros,
                out,
                parent_attributes,
            );
        }
        let el = self.regular(file, node, e, &new_name, false, scope, macros)?;
        out.push(OutNode::Element(Box::new(el)));
        Ok(())
    }

    /// `xacro:attribute`: sets an attribute of the enclosing element.
    fn attribute(
        &mut self,
        file: u32,
        e: &Element,
        scope: &ScopeRef,
        parent_attributes: &mut Vec<OutAttribute>,
    ) -> R<()> {
        let name_attr = self.required(file, e, "name")?;
        let value_attr = self.required(file, e, "value")?;
        let name = self.eval_attr(file, name_attr, scope)?.value.to_py_str();
        if name.is_empty() {
            return Err(self.err(
                file,
                name_attr.value_span.clone(),
                "xacro:attribute: empty name",
            ));
        }
        let ev = self.eval_attr(file, value_attr, scope)?;
        let attribute = OutAttribute {
            name: name.clone(),
            namespace: None,
            value: ev.value.to_py_str(),
            file,
            span: value_attr.span.clone(),
            value_span: value_attr.value_span.clone(),
            frame: self.frame,
            segs: ev.segs,
        };
        match parent_attributes.iter_mut().find(|a| a.name == name) {
            Some(existing) => *existing = attribute,
            None => parent_attributes.push(attribute),
        }
        Ok(())
    }

    /// `xacro:if` (`keep_when` true) and `xacro:unless`: the children,
    /// when the condition is `keep_when`.
    fn conditional(
        &mut self,
        file: u32,
        e: &Element,
        keep_when: bool,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        let barrier = self.remove_previous_comments(out);
        self.check_attrs(file, e, &["value"]);
        let cond = self.required(file, e, "value")?;
        let v = self.eval_attr(file, cond, scope)?.value;
        let keep =
            boolean(&v, &cond.value).map_err(|m| self.err(file, cond.value_span.clone(), m))?;
        if keep == keep_when {
            let mut inner = Vec::new();
            let mut ignored = Vec::new();
            self.children(file, &e.children, scope, macros, &mut inner, &mut ignored)?;
            out.extend(inner);
        }
        // Placed before the body was expanded: the body may have moved it.
        Self::place_barrier(out, barrier);
        Ok(())
    }
}
