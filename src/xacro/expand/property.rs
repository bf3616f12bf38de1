//! `xacro:property`: a value, a default, a block, or a removal, in the
//! local, parent or global scope, lazily evaluated unless told otherwise,
//! as Python xacro's `grab_property` does.
//!
//! Owns the property element and the rules for its name; the tables it
//! writes into are `scope`'s.

use super::scope::{Block, ScopeRef, global_scope, parent_scope, remove_everywhere};
use super::{Expander, R};
use crate::xacro::input::Element;
use crate::xacro::output::{Literal, OutNode};
use crate::xacro::value::Value;

/// Python's `str.isidentifier() and not keyword` (xacro's `is_valid_name`).
fn is_valid_name(name: &str) -> bool {
    const KEYWORDS: &[&str] = &[
        "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class",
        "continue", "def", "del", "elif", "else", "except", "finally", "for", "from", "global",
        "if", "import", "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return",
        "try", "while", "with", "yield",
    ];
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c == '_' || c.is_alphabetic())
        && chars.all(|c| c == '_' || c.is_alphanumeric())
        && !KEYWORDS.contains(&name)
}

impl Expander<'_> {
    /// `xacro:property` (`grab_property`).
    pub(super) fn property(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        scope: &ScopeRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        let barrier = self.remove_previous_comments(out);
        Self::place_barrier(out, barrier);
        self.check_attrs(
            file,
            e,
            &["name", "value", "default", "remove", "scope", "lazy_eval"],
        );
        let name_attr = self.required(file, e, "name")?;
        let name = self.eval_attr(file, name_attr, scope)?.value.to_py_str();
        let bad_name = |ex: &Self, m: String| ex.err(file, name_attr.value_span.clone(), m);
        if !is_valid_name(&name) {
            return Err(bad_name(
                self,
                format!("property names must be valid Python identifiers: {name}"),
            ));
        }
        if name.starts_with("__") {
            return Err(bad_name(
                self,
                format!("property names must not start with a double underscore: {name}"),
            ));
        }
        let remove = self.flag(file, e, "remove", false, scope)?;
        let value_attr = e.attr("value");
        let default_attr = e.attr("default");
        if usize::from(value_attr.is_some())
            + usize::from(default_attr.is_some())
            + usize::from(remove)
            > 1
        {
            return Err(bad_name(
                self,
                format!(
                    "property attributes default, value and remove are mutually exclusive: {name}"
                ),
            ));
        }
        if remove {
            if self.contains(scope, &name) {
                remove_everywhere(scope, &name);
            }
            return Ok(());
        }
        let scope_attr = e.attr("scope").map(|s| s.value.to_string());
        let mut text_attr = value_attr;
        if let Some(d) = default_attr {
            if scope_attr.is_some() {
                self.warn(
                    file,
                    d.span.clone(),
                    format!(
                        "{name}: a default property value can only be defined in the local scope"
                    ),
                );
            }
            if self.contains(scope, &name) {
                return Ok(());
            }
            text_attr = Some(d);
        }
        let mut lazy = self.flag(file, e, "lazy_eval", true, scope)?;
        let target = match scope_attr.as_deref() {
            Some("global") => {
                lazy = false;
                global_scope(scope)
            }
            Some("parent") => {
                lazy = false;
                let Some(t) = parent_scope(scope) else {
                    self.warn(
                        file,
                        e.name_span.clone(),
                        format!("{name}: no parent scope at global scope"),
                    );
                    return Ok(());
                };
                t
            }
            _ => scope.clone(),
        };
        let at = (file, name_attr.value_span.clone());
        let Some(text_attr) = text_attr else {
            // A block property: its content, evaluated where inserted.
            self.set_block(&target, &format!("**{name}"), Block::Source { file, node });
            return Ok(());
        };
        let origin = self.attr_origin(file, text_attr);
        if lazy {
            let lit = origin.exact.then(|| Literal {
                file,
                span: text_attr.value_span.clone(),
                frame: self.frame,
                name: format!("property '{name}'"),
                computed: false,
            });
            let frame = self.frame;
            self.set(
                &target,
                &name,
                Value::str(&text_attr.value),
                lit,
                Some((origin, frame)),
                at,
            );
        } else {
            let ev = self.eval_text(&text_attr.value, &origin, scope)?;
            let lit = ev.lit.map(|l| Literal {
                name: format!("property '{name}'"),
                ..l
            });
            self.set(&target, &name, ev.value, lit, None, at);
        }
        Ok(())
    }
}
