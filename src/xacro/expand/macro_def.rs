//! `xacro:macro`: a macro's name and its `params` text read as Python
//! xacro's `re_macro_arg` reads it (defaults, `^` forwarding, `*` and `**`
//! block parameters), recorded in the macro table.
//!
//! Owns the definition; calling a macro is `macro_call`'s.

use std::collections::HashMap;
use std::ops::Range;
use std::rc::Rc;

use super::scope::{Macro, MacroEntry, MacrosRef};
use super::{Expander, R, TextOrigin};
use crate::xacro::input::Element;
use crate::xacro::output::OutNode;

/// Python xacro's `re_macro_arg`: the first parameter of a `params` text,
/// its forward flag and default (offsets into `s`), and the rest.
struct ParamSpec {
    name: String,
    forward: bool,
    default: Option<Range<usize>>,
    has_spec: bool,
}

fn parse_param(s: &str, start: usize) -> (ParamSpec, usize) {
    let b = s.as_bytes();
    let mut i = start;
    while i < b.len() && b[i].is_ascii_whitespace() {
        i += 1;
    }
    let name_start = i;
    while i < b.len() && !b[i].is_ascii_whitespace() && b[i] != b':' && b[i] != b'=' {
        i += 1;
    }
    let name_end = i;
    let mut j = i;
    while j < b.len() && b[j].is_ascii_whitespace() {
        j += 1;
    }
    if j < b.len() && b[j] == b':' {
        j += 1;
    }
    let has_default = name_end > name_start && j < b.len() && b[j] == b'=';
    let no_spec = |s: &str| {
        // `s.lstrip().split(None, 1)`
        let rest = s[start..].trim_start();
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let consumed = s.len() - rest.len() + end;
        (
            ParamSpec {
                name: rest[..end].to_string(),
                forward: false,
                default: None,
                has_spec: false,
            },
            consumed,
        )
    };
    if !has_default {
        return no_spec(s);
    }
    j += 1;
    while j < b.len() && b[j].is_ascii_whitespace() {
        j += 1;
    }
    let mut forward = false;
    if j < b.len() && b[j] == b'^' {
        forward = true;
        j += 1;
        if j < b.len() && b[j] == b'|' {
            j += 1;
        }
    }
    let followed = |k: usize| k == b.len() || b[k].is_ascii_whitespace();
    let d = j;
    // `\$\{.*?\}` and `\$\(.*?\)`, each only if white space or the end follows.
    let mut end = None;
    for (open, close) in [("${", '}'), ("$(", ')')] {
        if end.is_none()
            && s[d..].starts_with(open)
            && let Some(k) = s[d + 2..].find([close, '\n'])
        {
            let k = d + 2 + k;
            if b[k] as char == close && followed(k + 1) {
                end = Some(k + 1);
            }
        }
    }
    // `(?:'.*?'|".*?"|[^\s'"]+)+`
    if end.is_none() {
        let mut k = d;
        loop {
            if k < b.len() && (b[k] == b'\'' || b[k] == b'"') {
                match s[k + 1..].find([b[k] as char, '\n']) {
                    Some(m) if b[k + 1 + m] == b[k] => k += m + 2,
                    _ => break,
                }
            } else if k < b.len() && !b[k].is_ascii_whitespace() {
                while k < b.len() && !b[k].is_ascii_whitespace() && b[k] != b'\'' && b[k] != b'"' {
                    k += 1;
                }
            } else {
                break;
            }
        }
        if followed(k) {
            end = Some(k);
        }
    }
    let Some(end) = end else {
        return no_spec(s);
    };
    let mut rest = end;
    while rest < b.len() && b[rest].is_ascii_whitespace() {
        rest += 1;
    }
    (
        ParamSpec {
            name: s[name_start..name_end].to_string(),
            forward,
            default: (end > d).then_some(d..end),
            has_spec: true,
        },
        rest,
    )
}

impl Expander<'_> {
    /// `xacro:macro` (`grab_macro`).
    pub(super) fn define_macro(
        &mut self,
        file: u32,
        node: u32,
        e: &Element,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
    ) -> R<()> {
        let barrier = self.remove_previous_comments(out);
        Self::place_barrier(out, barrier);
        self.check_attrs(file, e, &["name", "params"]);
        let name_attr = self.required(file, e, "name")?;
        let mut name = name_attr.value.to_string();
        if name == "call" {
            return Err(self.err(
                file,
                name_attr.value_span.clone(),
                "invalid use of macro name 'call'",
            ));
        }
        if name.contains('.') {
            return Err(self.err(
                file,
                name_attr.value_span.clone(),
                format!("macro names must not contain '.' (reserved for namespaces): {name}"),
            ));
        }
        if let Some(stripped) = name.strip_prefix("xacro:") {
            self.warn(
                file,
                name_attr.value_span.clone(),
                format!("macro names must not contain prefix 'xacro:': {name}"),
            );
            name = stripped.to_string();
        }
        let mut params = Vec::new();
        let mut defaults = HashMap::new();
        if let Some(p) = e.attr("params") {
            let text = &*p.value;
            let mut at = 0;
            while at < text.len() && !text[at..].trim().is_empty() {
                let (spec, next) = parse_param(text, at);
                if spec.name.is_empty() {
                    break;
                }
                if spec.has_spec {
                    let default = spec.default.clone().map(|r| {
                        let origin = TextOrigin {
                            file,
                            span: if p.exact {
                                p.value_span.start + r.start as u32
                                    ..p.value_span.start + r.end as u32
                            } else {
                                p.value_span.clone()
                            },
                            exact: p.exact,
                        };
                        (text[r].to_string(), origin)
                    });
                    defaults.insert(
                        spec.name.clone(),
                        (spec.forward.then(|| spec.name.clone()), default),
                    );
                }
                params.push(spec.name);
                at = next.max(at + 1);
            }
        }
        macros.borrow_mut().map.insert(
            name.clone(),
            MacroEntry::Macro(Rc::new(Macro {
                name,
                params,
                defaults,
                file,
                node,
            })),
        );
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn macro_parameters_parse_as_xacro_reads_them() {
        let all = |s: &str| {
            let mut out = Vec::new();
            let mut at = 0;
            while at < s.len() && !s[at..].trim().is_empty() {
                let (p, next) = parse_param(s, at);
                out.push((
                    p.name.clone(),
                    p.forward,
                    p.default.map(|r| s[r].to_string()),
                    p.has_spec,
                ));
                at = next.max(at + 1);
            }
            out
        };
        let got = all("a b:=1 *origin c:=^ d:=^|x e:='a b' f:=${x*2} **blk g=\"q\" h:=");
        let names: Vec<&str> = got.iter().map(|g| g.0.as_str()).collect();
        assert_eq!(
            names,
            ["a", "b", "*origin", "c", "d", "e", "f", "**blk", "g", "h"]
        );
        assert_eq!(got[1].2.as_deref(), Some("1"));
        assert!(got[3].1 && got[3].2.is_none());
        assert!(got[4].1 && got[4].2.as_deref() == Some("x"));
        assert_eq!(got[5].2.as_deref(), Some("'a b'"));
        assert_eq!(got[6].2.as_deref(), Some("${x*2}"));
        assert_eq!(got[8].2.as_deref(), Some("\"q\""));
        assert!(got[9].3 && got[9].2.is_none());
    }
}
