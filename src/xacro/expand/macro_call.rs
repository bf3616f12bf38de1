//! Calling a macro (`<xacro:name>`, `xacro:call`) and inserting a block
//! (`xacro:insert_block`): the macro found through namespaces, its
//! parameters bound from the call's attributes, blocks and defaults, and
//! its body expanded in a scope of its own, as Python xacro's
//! `handle_macro_call` does.
//!
//! Owns the call, its limits (depth and count) and block insertion; the
//! definition is `macro_def`'s.

use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::Range;
use std::rc::Rc;

use super::scope::{Block, Macro, MacroEntry, Macros, MacrosRef, Scope, ScopeRef, namespace_scope};
use super::{Expander, R, XErr};
use crate::xacro::FrameKind;
use crate::xacro::input::{Element, Node};
use crate::xacro::output::{Literal, OutAttribute, OutNode};
use crate::xacro::value::Value;

impl Expander<'_> {
    /// `xacro:insert_block`: a block parameter (`*name`: the element,
    /// `**name`: its children) or a block property, inserted here.
    pub(super) fn insert_block(
        &mut self,
        file: u32,
        e: &Element,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        self.check_attrs(file, e, &["name"]);
        let name = self.required(file, e, "name")?.value.to_string();
        let (block, content_only) = match self.block(scope, &format!("**{name}")) {
            Some(b) => (b, true),
            None => match self.block(scope, &format!("*{name}")) {
                Some(b) => (b, false),
                None => {
                    return Err(self.err(
                        file,
                        e.name_span.clone(),
                        format!("undefined block \"{name}\""),
                    ));
                }
            },
        };
        match block {
            Block::Source { file: bf, node } => {
                let saved = self.push_frame(FrameKind::Block(name), file, e.name_span.clone());
                let bfile = self.files[bf as usize].clone();
                let r = match &bfile.nodes[node as usize] {
                    Node::Element(be) => {
                        let mut inner = Vec::new();
                        let mut ignored = Vec::new();
                        self.children(bf, &be.children, scope, macros, &mut inner, &mut ignored)
                            .map(|()| inner)
                    }
                    _ => Ok(Vec::new()),
                };
                self.frame = saved;
                out.extend(r?);
            }
            Block::Expanded(el) => {
                if content_only {
                    out.extend(el.children.iter().cloned());
                } else {
                    out.push(OutNode::Element(Box::new((*el).clone())));
                }
            }
        }
        Ok(())
    }

    /// `resolve_macro`: the macro, and the macro table and scope of the
    /// namespace it was found in (the caller's, for a plain name).
    pub(super) fn resolve_macro(
        &mut self,
        full: &str,
        macros: &MacrosRef,
        scope: &ScopeRef,
    ) -> R<Option<(MacrosRef, ScopeRef, Rc<Macro>)>> {
        fn find(table: &MacrosRef, name: &str) -> Option<MacroEntry> {
            let mut cur = table.clone();
            loop {
                if let Some(e) = cur.borrow().map.get(name) {
                    return Some(e.clone());
                }
                let parent = cur.borrow().parent.clone();
                cur = parent?;
            }
        }
        if let Some(MacroEntry::Macro(m)) = find(macros, full) {
            return Ok(Some((macros.clone(), scope.clone(), m)));
        }
        let mut parts: Vec<&str> = full.split('.').collect();
        let Some(name) = parts.pop() else {
            return Ok(None);
        };
        if parts.is_empty() {
            return Ok(None);
        }
        let (mut m, mut s) = (macros.clone(), scope.clone());
        for ns in parts {
            let Some(MacroEntry::Namespace(next)) = find(&m, ns) else {
                return Ok(None);
            };
            m = next;
            match self.lookup(&s, ns)? {
                Some((Value::Scope(ns), _)) => match namespace_scope(&ns) {
                    Some(next) => s = next,
                    None => return Ok(None),
                },
                _ => return Ok(None),
            }
        }
        match find(&m, name) {
            Some(MacroEntry::Macro(mac)) => Ok(Some((m, s, mac))),
            _ => Ok(None),
        }
    }

    /// `handle_macro_call` (and `handle_dynamic_macro_call`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn call(
        &mut self,
        file: u32,
        e: &Element,
        tag: &str,
        renamed: bool,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
        parent_attributes: &mut Vec<OutAttribute>,
    ) -> R<()> {
        let mut skip: Vec<&str> = Vec::new();
        if renamed {
            skip.push("xacro:name");
        }
        let name = if tag == "xacro:call" {
            let m = self.required(file, e, "macro")?;
            skip.push("macro");
            let n = self.eval_attr(file, m, scope)?.value.to_py_str();
            if n.is_empty() {
                return Err(self.err(
                    file,
                    m.value_span.clone(),
                    "xacro:call is missing the 'macro' attribute",
                ));
            }
            n
        } else {
            tag["xacro:".len()..].to_string()
        };
        let Some((m_macros, m_scope, m)) = self.resolve_macro(&name, macros, scope)? else {
            return Err(self.err(
                file,
                e.name_span.clone(),
                format!("unknown macro name: xacro:{name}"),
            ));
        };
        self.count_call(file, e)?;
        let local: ScopeRef = Rc::new(RefCell::new(Scope {
            vars: HashMap::new(),
            parent: Some(m_scope),
            namespace: false,
        }));
        let local_macros: MacrosRef = Rc::new(RefCell::new(Macros {
            map: HashMap::new(),
            parent: Some(m_macros),
        }));
        let site = CallSite { file, e, m: &m };
        let mut params = m.params.clone();
        self.bind_attributes(&site, &skip, scope, &local, &mut params)?;
        self.bind_blocks(&site, scope, macros, &local, &mut params)?;
        self.bind_defaults(&site, scope, &local, &mut params)?;
        if !params.is_empty() {
            return Err(self.in_macro(
                &site,
                e.name_span.clone(),
                format!(
                    "undefined parameters [{}] in the call of macro '{}'",
                    params.join(","),
                    m.name
                ),
            ));
        }
        let (inner, body_attributes) = self.expand_body(&site, &local, &local_macros)?;
        let barrier = self.remove_previous_comments(out);
        // Namespaces the body gathered (from includes in it) go up a level.
        self.import_namespaces(body_attributes, parent_attributes);
        out.extend(inner);
        Self::place_barrier(out, barrier);
        Ok(())
    }

    /// Counts a call against the limits on calls and on their nesting.
    fn count_call(&mut self, file: u32, e: &Element) -> R<()> {
        self.macro_calls += 1;
        if self.macro_calls > self.limits().max_macro_calls {
            return Err(self.err(
                file,
                e.name_span.clone(),
                format!(
                    "more than {} macro calls (a macro that multiplies without end?); stopped here",
                    self.limits().max_macro_calls
                ),
            ));
        }
        if self.macro_depth >= self.limits().max_macro_depth {
            return Err(self.err(
                file,
                e.name_span.clone(),
                format!(
                    "macros nested more than {} deep (a macro that calls itself without end?); stopped here",
                    self.limits().max_macro_depth
                ),
            ));
        }
        Ok(())
    }

    /// An error at `span` of the call, noting where the macro is defined.
    fn in_macro(&self, site: &CallSite<'_>, span: Range<u32>, msg: String) -> XErr {
        let m = site.m;
        let mut err = self.err(site.file, span, msg);
        err.context.push((
            format!("macro '{}' is defined here", m.name),
            m.file,
            match &self.files[m.file as usize].nodes[m.node as usize] {
                Node::Element(d) => d.name_span.clone(),
                _ => 0..0,
            },
        ));
        err
    }

    /// The parameters the call's attributes give (evaluated in the
    /// caller's scope), taken off `params`.
    fn bind_attributes(
        &mut self,
        site: &CallSite<'_>,
        skip: &[&str],
        scope: &ScopeRef,
        local: &ScopeRef,
        params: &mut Vec<String>,
    ) -> R<()> {
        let (file, m) = (site.file, site.m);
        for a in &site.e.attributes {
            if skip.contains(&&*a.name) {
                continue;
            }
            let Some(i) = params.iter().position(|p| **p == *a.name) else {
                return Err(self.in_macro(
                    site,
                    a.span.clone(),
                    format!(
                        "invalid parameter \"{}\" (macro '{}' takes {})",
                        a.name,
                        m.name,
                        m.params.join(", ")
                    ),
                ));
            };
            params.remove(i);
            let ev = self.eval_attr(file, a, scope)?;
            let lit = ev.lit.map(|l| Literal {
                name: format!("parameter '{}' of macro '{}'", a.name, m.name),
                ..l
            });
            self.set(local, &a.name, ev.value, lit, None, (file, a.span.clone()));
        }
        Ok(())
    }

    /// The block parameters (`*name`): the call's child elements, expanded
    /// in the caller's scope, one each, in order; taken off `params`.
    fn bind_blocks(
        &mut self,
        site: &CallSite<'_>,
        scope: &ScopeRef,
        macros: &MacrosRef,
        local: &ScopeRef,
        params: &mut Vec<String>,
    ) -> R<()> {
        let (file, e, m) = (site.file, site.e, site.m);
        let mut blocks = Vec::new();
        let mut ignored = Vec::new();
        self.children(file, &e.children, scope, macros, &mut blocks, &mut ignored)?;
        let mut block_elements = blocks.into_iter().filter_map(|n| match n {
            OutNode::Element(el) => Some(el),
            _ => None,
        });
        for p in params.clone() {
            if p.starts_with('*') {
                let Some(block) = block_elements.next() else {
                    return Err(self.in_macro(
                        site,
                        e.name_span.clone(),
                        format!("not enough blocks for macro '{}' (missing {p})", m.name),
                    ));
                };
                params.retain(|q| *q != p);
                self.set_block(local, &p, Block::Expanded(Rc::new(*block)));
            }
        }
        if let Some(extra) = block_elements.next() {
            return Err(self.in_macro(
                site,
                e.name_span.clone(),
                format!(
                    "unused block \"{}\" in the call of macro '{}'",
                    extra.name, m.name
                ),
            ));
        }
        Ok(())
    }

    /// The parameters left that have a default or forward a property
    /// (`^`), taken off `params`.
    fn bind_defaults(
        &mut self,
        site: &CallSite<'_>,
        scope: &ScopeRef,
        local: &ScopeRef,
        params: &mut Vec<String>,
    ) -> R<()> {
        let (file, e, m) = (site.file, site.e, site.m);
        for p in params.clone() {
            if p.starts_with('*') {
                continue;
            }
            let Some((forward, default)) = m.defaults.get(&p) else {
                continue;
            };
            let value = match forward {
                Some(f) => self.lookup(scope, f)?,
                None => None,
            };
            let (v, lit) = match (value, default) {
                (Some(found), _) => found,
                (None, Some((text, origin))) => {
                    let ev = self.eval_text(text, origin, scope)?;
                    (ev.value, ev.lit)
                }
                (None, None) if forward.is_some() => {
                    return Err(self.in_macro(
                        site,
                        e.name_span.clone(),
                        format!("undefined property to forward: {p}"),
                    ));
                }
                (None, None) => (Value::str(""), None),
            };
            let lit = lit.map(|l| Literal {
                name: format!("parameter '{p}' of macro '{}'", m.name),
                ..l
            });
            self.set(local, &p, v, lit, None, (file, e.name_span.clone()));
            params.retain(|q| *q != p);
        }
        Ok(())
    }

    /// The macro's body expanded in its local tables, in a frame of its own.
    fn expand_body(
        &mut self,
        site: &CallSite<'_>,
        local: &ScopeRef,
        local_macros: &MacrosRef,
    ) -> R<(Vec<OutNode>, Vec<OutAttribute>)> {
        let m = site.m;
        let saved = self.push_frame(
            FrameKind::Macro(m.name.clone()),
            site.file,
            site.e.name_span.clone(),
        );
        self.macro_depth += 1;
        let body = self.files[m.file as usize].clone();
        let r = match &body.nodes[m.node as usize] {
            Node::Element(def) => {
                let mut inner = Vec::new();
                let mut attributes = Vec::new();
                self.children(
                    m.file,
                    &def.children,
                    local,
                    local_macros,
                    &mut inner,
                    &mut attributes,
                )
                .map(|()| (inner, attributes))
            }
            _ => Ok((Vec::new(), Vec::new())),
        };
        self.macro_depth -= 1;
        self.frame = saved;
        r
    }
}

/// A macro call: the calling element (in `file`) and the macro called.
struct CallSite<'a> {
    file: u32,
    e: &'a Element,
    m: &'a Macro,
}
