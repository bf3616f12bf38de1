//! The symbol tables of an expansion: properties, arguments' blocks and
//! macros, chained as Python xacro chains them (a macro's local table has
//! its definer's as parent, an include namespace the includer's), and the
//! lookups through them, evaluating lazy properties at first use.
//!
//! Owns the tables and the rules of `Table` (`_setitem`, `_resolve_`,
//! circular definitions, redefined globals); what a property element
//! writes into them is `property`'s.

use std::cell::RefCell;
use std::collections::HashMap;
use std::ops::Range;
use std::rc::Rc;

use super::{Expander, R, TextOrigin};
use crate::xacro::eval;
use crate::xacro::output::{Literal, OutElement};
use crate::xacro::value::{Namespace, Value, eval_literal};

/// A symbol table; include namespaces are tables too, reached by name.
pub type ScopeRef = Rc<RefCell<Scope>>;

/// One table of properties and blocks, and the table it continues.
#[derive(Debug, Default)]
pub struct Scope {
    /// The names defined here.
    pub(super) vars: HashMap<String, Entry>,
    /// The table names not defined here are looked up in.
    pub(super) parent: Option<ScopeRef>,
    /// Made by `<xacro:include ns=...>` (Python's NameSpace).
    pub(super) namespace: bool,
}

#[derive(Debug, Clone)]
/// What a name is bound to in a table.
pub(super) enum Entry {
    Value(Value, Option<Literal>),
    /// A property whose text is evaluated at first use (`lazy_eval`).
    Lazy(Rc<LazyText>),
    Block(Block),
}

#[derive(Debug)]
/// A lazy property's text, where it was written, and in which frame.
pub(super) struct LazyText {
    pub(super) text: String,
    pub(super) origin: TextOrigin,
    pub(super) frame: u32,
    pub(super) name: String,
}

#[derive(Debug, Clone)]
/// A block bound to a name (`**name` or `*name`).
pub(super) enum Block {
    /// A block property: the children of this source element, evaluated
    /// where they are inserted.
    Source { file: u32, node: u32 },
    /// A macro's block parameter, already expanded at the call site.
    Expanded(Rc<OutElement>),
}

/// A macro table; include namespaces have their own, reached by name.
pub(super) type MacrosRef = Rc<RefCell<Macros>>;

#[derive(Debug, Default)]
/// The macros defined in one table, and the table it continues.
pub(super) struct Macros {
    pub(super) map: HashMap<String, MacroEntry>,
    pub(super) parent: Option<MacrosRef>,
}

#[derive(Debug, Clone)]
/// What a name is in a macro table.
pub(super) enum MacroEntry {
    Macro(Rc<Macro>),
    Namespace(MacrosRef),
}

/// A parameter's forwarded name (`^`) and default text with its place.
pub(super) type ParamDefault = (Option<String>, Option<(String, TextOrigin)>);

#[derive(Debug)]
/// A macro definition: its parameters and where its body is.
pub(super) struct Macro {
    pub(super) name: String,
    pub(super) params: Vec<String>,
    /// Per parameter: the name to forward (`^`) and the default text with
    /// its place in the file.
    pub(super) defaults: HashMap<String, ParamDefault>,
    pub(super) file: u32,
    pub(super) node: u32,
}

/// Lazy properties evaluated through one another, at most.
const MAX_PROPERTY_CHAIN: usize = 1000;

/// An include namespace's scope as a value (`ns` in `${ns.prop}`).
pub(super) fn namespace_value(scope: &ScopeRef) -> Value {
    Value::Scope(Namespace::new(scope.clone()))
}

/// The scope of an include namespace value.
pub(super) fn namespace_scope(ns: &Namespace) -> Option<ScopeRef> {
    ns.table()
}

/// The outermost table of `scope`'s chain (`scope="global"`).
pub(super) fn global_scope(scope: &ScopeRef) -> ScopeRef {
    let mut t = scope.clone();
    loop {
        let p = t.borrow().parent.clone();
        match p {
            Some(p) => t = p,
            None => break t,
        }
    }
}

/// The table `scope="parent"` writes into: the parent, past any include
/// namespaces unless `scope` is one. None at global scope.
pub(super) fn parent_scope(scope: &ScopeRef) -> Option<ScopeRef> {
    let mut t = scope.borrow().parent.clone()?;
    if !scope.borrow().namespace {
        loop {
            let next = if t.borrow().namespace {
                t.borrow().parent.clone()
            } else {
                None
            };
            match next {
                Some(p) => t = p,
                None => break,
            }
        }
    }
    Some(t)
}

/// Removes `name` from every table of `scope`'s chain (`remove="true"`).
pub(super) fn remove_everywhere(scope: &ScopeRef, name: &str) {
    let mut cur = Some(scope.clone());
    while let Some(t) = cur {
        t.borrow_mut().vars.remove(name);
        cur = t.borrow().parent.clone();
    }
}

impl Expander<'_> {
    /// A name through the scope chain (lazy properties evaluated in the
    /// scope that defines them), then xacro's globals. `None`: undefined.
    pub(super) fn lookup(
        &mut self,
        scope: &ScopeRef,
        name: &str,
    ) -> R<Option<(Value, Option<Literal>)>> {
        let mut cur = scope.clone();
        loop {
            let entry = cur.borrow().vars.get(name).cloned();
            match entry {
                Some(Entry::Value(v, lit)) => return Ok(Some((v, lit))),
                Some(Entry::Lazy(lazy)) => return self.resolve_lazy(&cur, name, &lazy).map(Some),
                Some(Entry::Block(_)) => return Ok(None),
                None => {}
            }
            let parent = cur.borrow().parent.clone();
            match parent {
                Some(p) => cur = p,
                None => {
                    let ns = match name {
                        "sorted" | "range" => Some("python"),
                        "load_yaml" | "abs_filename" | "dotify" => Some("xacro"),
                        _ => None,
                    };
                    if let Some(ns) = ns
                        && !self.deprecated.iter().any(|n| n == name)
                    {
                        self.deprecated.push(name.to_string());
                        let message = format!(
                            "using {name}() directly is deprecated; use {ns}.{name}() instead"
                        );
                        self.warn(u32::MAX, 0..0, message);
                    }
                    return Ok(eval::global(name).map(|v| (v, None)));
                }
            }
        }
    }

    /// Python's `Table._resolve_`.
    pub(super) fn resolve_lazy(
        &mut self,
        table: &ScopeRef,
        name: &str,
        lazy: &LazyText,
    ) -> R<(Value, Option<Literal>)> {
        let key = (Rc::as_ptr(table) as usize, name.to_string());
        if self.resolving.contains(&key) {
            let chain: Vec<&str> = self.resolving.iter().map(|(_, n)| n.as_str()).collect();
            return Err(self.err(
                lazy.origin.file,
                lazy.origin.span.clone(),
                format!(
                    "circular property definition: {} -> {name} (consider lazy_eval=\"false\")",
                    chain.join(" -> ")
                ),
            ));
        }
        if self.resolving.len() >= MAX_PROPERTY_CHAIN {
            return Err(self.err(
                lazy.origin.file,
                lazy.origin.span.clone(),
                format!(
                    "properties defined through more than {MAX_PROPERTY_CHAIN} others; stopped here"
                ),
            ));
        }
        self.resolving.push(key);
        let saved = self.frame;
        self.frame = lazy.frame;
        let r = self.eval_text(&lazy.text, &lazy.origin, table);
        self.frame = saved;
        self.resolving.pop();
        let ev = r.map_err(|mut e| {
            e.context.push((
                format!("while evaluating property '{}'", lazy.name),
                lazy.origin.file,
                lazy.origin.span.clone(),
            ));
            e
        })?;
        let value = match ev.value {
            Value::Str(s) => eval_literal(&s),
            v => v,
        };
        let lit = ev.lit.map(|l| Literal {
            name: lazy.name.clone(),
            ..l
        });
        table
            .borrow_mut()
            .vars
            .insert(name.to_string(), Entry::Value(value.clone(), lit.clone()));
        Ok((value, lit))
    }

    /// Whether `name` is defined in the chain or globally (`in` of a
    /// Table).
    pub(super) fn contains(&self, scope: &ScopeRef, name: &str) -> bool {
        let mut cur = scope.clone();
        loop {
            if cur.borrow().vars.contains_key(name) {
                return true;
            }
            let parent = cur.borrow().parent.clone();
            match parent {
                Some(p) => cur = p,
                None => return eval::global(name).is_some(),
            }
        }
    }

    /// The block bound to `key` in the chain.
    pub(super) fn block(&self, scope: &ScopeRef, key: &str) -> Option<Block> {
        let mut cur = scope.clone();
        loop {
            if let Some(Entry::Block(b)) = cur.borrow().vars.get(key) {
                return Some(b.clone());
            }
            let parent = cur.borrow().parent.clone();
            cur = parent?;
        }
    }

    /// Python's `Table._setitem`: text read as a literal; text that stays
    /// text is evaluated at first use when `lazy`.
    pub(super) fn set(
        &mut self,
        table: &ScopeRef,
        name: &str,
        value: Value,
        lit: Option<Literal>,
        lazy: Option<(TextOrigin, u32)>,
        at: (u32, Range<u32>),
    ) {
        if eval::global(name).is_some() {
            self.warn(at.0, at.1, format!("redefining global symbol: {name}"));
        }
        let entry = match value {
            Value::Str(s) => {
                let v = eval_literal(&s);
                match (v, lazy) {
                    (Value::Str(text), Some((mut origin, frame))) => {
                        if text.len() + 2 == s.len() && s.starts_with('\'') {
                            // The quotes were stripped: the text starts one later.
                            if origin.exact {
                                origin.span = origin.span.start + 1..origin.span.end - 1;
                            }
                        }
                        Entry::Lazy(Rc::new(LazyText {
                            text: text.to_string(),
                            origin,
                            frame,
                            name: name.to_string(),
                        }))
                    }
                    (v, _) => Entry::Value(v, lit),
                }
            }
            v => Entry::Value(v, lit),
        };
        table.borrow_mut().vars.insert(name.to_string(), entry);
    }

    /// Binds `key` to a block in `table`.
    pub(super) fn set_block(&mut self, table: &ScopeRef, key: &str, block: Block) {
        table
            .borrow_mut()
            .vars
            .insert(key.to_string(), Entry::Block(block));
    }
}
