//! The substitution of a text: each `${expression}` evaluated in the
//! scope, each `$(command ...)` run (`arg`, `find`, `env`, `optenv`,
//! `dirname`, `eval`, `cwd`), the pieces joined (or the one value kept
//! typed), and where in the sources every piece of the result came from.
//!
//! Owns Python xacro's `eval_text` and `resolve_args`; the names an
//! expression sees are `env`'s.

use std::ops::Range;
use std::path::Path;
use std::rc::Rc;

use super::env::{ExtensionEnv, ScopeEnv};
use super::files::absolute;
use super::lex::{Token, lex};
use super::scope::ScopeRef;
use super::{Expander, R, TextOrigin};
use crate::xacro::eval::Evaluator;
use crate::xacro::expr::{self, Expr};
use crate::xacro::output::{Literal, Seg, SegKind};
use crate::xacro::value::Value;

/// The result of evaluating a text: the typed value (one token) or the
/// joined string, the pieces it is made of, and the literal it was read
/// from when it is a literal or a bare name bound to one.
pub(super) struct Evaluated {
    pub value: Value,
    pub segs: Vec<Seg>,
    pub lit: Option<Literal>,
}

impl Expander<'_> {
    /// The parsed expression of `text`, parsed once per text.
    pub(super) fn parsed(&mut self, text: &str) -> Result<Rc<Expr>, expr::SyntaxError> {
        if let Some(e) = self.exprs.get(text) {
            return Ok(e.clone());
        }
        let e = Rc::new(expr::parse(text.trim())?);
        self.exprs.insert(text.to_string(), e.clone());
        Ok(e)
    }

    /// Python xacro's `eval_text`.
    pub(super) fn eval_text(
        &mut self,
        text: &str,
        origin: &TextOrigin,
        scope: &ScopeRef,
    ) -> R<Evaluated> {
        let tokens = lex(text).map_err(|at| {
            self.err(
                origin.file,
                origin.sub(at..text.len()),
                format!("invalid expression: {}", &text[at..]),
            )
        })?;
        let single = tokens.len() == 1;
        let mut values = Vec::with_capacity(tokens.len());
        let mut segs = Vec::with_capacity(tokens.len());
        let mut lit = None;
        for t in &tokens {
            match t {
                Token::Text(r) => {
                    let piece = &text[r.clone()];
                    segs.push(Seg {
                        len: piece.len() as u32,
                        kind: SegKind::Literal {
                            file: origin.file,
                            start: origin.sub(r.clone()).start,
                            exact: origin.exact,
                        },
                    });
                    if single && origin.exact {
                        lit = Some(Literal {
                            file: origin.file,
                            span: origin.sub(r.clone()),
                            frame: self.frame,
                            name: String::new(),
                            computed: false,
                        });
                    }
                    values.push(Value::str(piece));
                }
                Token::Escaped(r) => {
                    let piece = &text[r.clone()];
                    segs.push(Seg {
                        len: piece.len() as u32,
                        kind: SegKind::Literal {
                            file: origin.file,
                            start: origin.sub(r.clone()).start,
                            exact: false,
                        },
                    });
                    values.push(Value::str(piece));
                }
                Token::Expr(r) => {
                    let span = origin.sub(r.start - 2..r.end + 1);
                    let (v, l) = self.eval_expr(&text[r.clone()], origin, r.clone(), scope)?;
                    let s = v.to_py_str();
                    segs.push(Seg {
                        len: s.len() as u32,
                        kind: SegKind::Expr {
                            file: origin.file,
                            span,
                            literal: l.clone(),
                        },
                    });
                    if single {
                        lit = l;
                    }
                    values.push(v);
                }
                Token::Extension(r) => {
                    let span = origin.sub(r.start - 2..r.end + 1);
                    let (v, l) = self.eval_extension(&text[r.clone()], origin, r.clone(), scope)?;
                    segs.push(Seg {
                        len: v.len() as u32,
                        kind: SegKind::Expr {
                            file: origin.file,
                            span,
                            literal: l.clone(),
                        },
                    });
                    if single {
                        lit = l;
                    }
                    values.push(Value::str(&v));
                }
            }
        }
        if !single && origin.exact && !tokens.is_empty() {
            // Text and expressions together: computed by the whole text.
            lit = Some(Literal {
                file: origin.file,
                span: origin.span.clone(),
                frame: self.frame,
                name: String::new(),
                computed: true,
            });
        }
        let value = if single {
            values.pop().unwrap_or(Value::str(""))
        } else {
            let mut s = String::new();
            for v in &values {
                match v {
                    Value::Str(t) => s.push_str(t),
                    other => s.push_str(&other.to_py_str()),
                }
            }
            Value::str(&s)
        };
        Ok(Evaluated { value, segs, lit })
    }

    /// `${inner}`: the inner text substituted first (it may hold `$(...)`),
    /// then parsed and evaluated in `scope`.
    pub(super) fn eval_expr(
        &mut self,
        inner: &str,
        origin: &TextOrigin,
        range: Range<usize>,
        scope: &ScopeRef,
    ) -> R<(Value, Option<Literal>)> {
        let whole = origin.sub(range.start - 2..range.end + 1);
        let expression = if inner.contains('$') {
            let o = TextOrigin {
                file: origin.file,
                span: origin.sub(range.clone()),
                exact: origin.exact,
            };
            self.eval_text(inner, &o, scope)?.value.to_py_str()
        } else {
            inner.to_string()
        };
        let parsed = self.parsed(&expression).map_err(|e| {
            let exact = origin.exact && expression == inner;
            let leading = expression.len() - expression.trim_start().len();
            let at = if exact {
                let o = range.start + leading + e.at;
                origin.sub(o..(o + 1).min(range.end).max(o))
            } else {
                whole.clone()
            };
            self.err(
                origin.file,
                at,
                format!("invalid expression ${{{inner}}}: {}", e.message),
            )
        })?;
        // A bare name: its value and where that was written, looked up once
        // (an error inside a lazy property comes back located).
        if let Expr::Name(n) = &*parsed
            && !n.starts_with("__")
        {
            return match self.lookup(scope, n) {
                Ok(Some(found)) => Ok(found),
                Ok(None) => Err(self.err(
                    origin.file,
                    whole,
                    format!("cannot evaluate ${{{inner}}}: name '{n}' is not defined"),
                )),
                Err(mut p) => {
                    p.context
                        .push((format!("while evaluating ${{{inner}}}"), origin.file, whole));
                    Err(p)
                }
            };
        }
        let lit = origin.exact.then(|| Literal {
            file: origin.file,
            span: whole.clone(),
            frame: self.frame,
            name: accessed_name(&parsed).unwrap_or_default(),
            computed: true,
        });
        let mut env = ScopeEnv {
            ex: self,
            scope: scope.clone(),
        };
        let result = Evaluator::new(&mut env).eval(&parsed);
        match result {
            Ok(v) => {
                // A value read from a YAML mapping is written in the YAML.
                let lit = self.yaml_literal(&parsed, scope).or(lit);
                Ok((v, lit))
            }
            Err(e) => {
                if let Some(mut p) = self.pending.take() {
                    p.context
                        .push((format!("while evaluating ${{{inner}}}"), origin.file, whole));
                    return Err(p);
                }
                Err(self.err(
                    origin.file,
                    whole,
                    format!("cannot evaluate ${{{inner}}}: {}", e.message),
                ))
            }
        }
    }

    /// `$(inner)`: the substitution arguments (`resolve_args`).
    pub(super) fn eval_extension(
        &mut self,
        inner: &str,
        origin: &TextOrigin,
        range: Range<usize>,
        scope: &ScopeRef,
    ) -> R<(String, Option<Literal>)> {
        let whole = origin.sub(range.start - 2..range.end + 1);
        let text = if inner.contains('$') {
            let o = TextOrigin {
                file: origin.file,
                span: origin.sub(range.clone()),
                exact: origin.exact,
            };
            self.eval_text(inner, &o, scope)?.value.to_py_str()
        } else {
            inner.to_string()
        };
        let fail = |ex: &Self, m: String| ex.err(origin.file, whole.clone(), m);
        if text == "cwd" {
            let cwd = match &self.options.root_dir {
                Some(root) => Ok(absolute(root)),
                None => std::env::current_dir(),
            }
            .map_err(|e| fail(self, e.to_string()))?;
            return Ok((cwd.display().to_string(), None));
        }
        if let Some(expression) = text.strip_prefix("eval ") {
            if expression.contains("__") {
                return Err(fail(
                    self,
                    "$(eval ...) may not contain double underscore expressions".into(),
                ));
            }
            let parsed = self
                .parsed(expression)
                .map_err(|e| fail(self, format!("invalid expression in $({text}): {e}")))?;
            let mut env = ExtensionEnv { ex: self };
            let result = Evaluator::new(&mut env).eval(&parsed);
            return match result {
                Ok(v) => Ok((v.to_py_str(), None)),
                Err(e) => Err(fail(
                    self,
                    format!("cannot evaluate $({text}): {}", e.message),
                )),
            };
        }
        self.command(&text, origin.file, whole)
    }

    /// A substitution command (`$(arg x)`, `$(find pkg)`, `$(env V)`,
    /// `$(optenv V default)`, `$(dirname)`) of the text `text` at `whole`.
    fn command(
        &mut self,
        text: &str,
        file: u32,
        whole: Range<u32>,
    ) -> R<(String, Option<Literal>)> {
        let fail = |ex: &Self, m: String| ex.err(file, whole.clone(), m);
        let words: Vec<&str> = text.split(' ').filter(|w| !w.is_empty()).collect();
        let (command, args) = words.split_first().map_or(("", &[][..]), |(c, a)| (*c, a));
        let exactly_one = |ex: &Self| -> R<()> {
            if args.len() == 1 {
                Ok(())
            } else {
                Err(fail(
                    ex,
                    format!("$({command} ...) takes exactly one argument: $({text})"),
                ))
            }
        };
        match command {
            "arg" => {
                exactly_one(self)?;
                match self.args.get(args[0]) {
                    Some((v, lit)) => Ok((v.clone(), lit.clone())),
                    None => Err(fail(
                        self,
                        format!(
                            "undefined substitution argument {} (pass {}:=VALUE, or declare <xacro:arg name=\"{}\" default=\"...\"/> before its use)",
                            args[0], args[0], args[0]
                        ),
                    )),
                }
            }
            "find" => {
                exactly_one(self)?;
                self.find(args[0])
                    .map(|p| (p, None))
                    .map_err(|m| fail(self, m))
            }
            "env" | "optenv" if self.options.no_env => {
                Err(fail(self, format!("$({text}): {}", crate::xacro::NO_ENV)))
            }
            "env" => {
                exactly_one(self)?;
                std::env::var(args[0])
                    .map(|v| (v, None))
                    .map_err(|_| fail(self, format!("environment variable {} is not set", args[0])))
            }
            "optenv" => {
                if args.is_empty() {
                    return Err(fail(self, "$(optenv var) must name a variable".into()));
                }
                Ok((
                    std::env::var(args[0]).unwrap_or_else(|_| args[1..].join(" ")),
                    None,
                ))
            }
            "dirname" => {
                let file = &self.files[self.current_file() as usize];
                let dir = file.source.path().parent().unwrap_or(Path::new(""));
                Ok((absolute(dir).display().to_string(), None))
            }
            _ => Err(fail(
                self,
                format!(
                    "unknown substitution command [{text}]; valid commands are arg, find, env, optenv, dirname, eval, cwd"
                ),
            )),
        }
    }
}

impl Expander<'_> {
    /// Where a dotted or subscript access (`arm.mass`, `p['arm']['mass']`)
    /// reads a scalar of a YAML mapping: that value in the YAML file,
    /// written (or computed, where a unit tag converted it).
    fn yaml_literal(&mut self, e: &Expr, scope: &ScopeRef) -> Option<Literal> {
        // No YAML loaded, nothing to locate: no second evaluation.
        if self.yaml.is_empty() {
            return None;
        }
        let (base, key) = match e {
            Expr::Attr(base, key) => (base, Value::str(key)),
            Expr::Index(base, key) => match &**key {
                Expr::Const(k @ (Value::Str(_) | Value::Int(_))) => (base, k.clone()),
                // `[-1]` parses as a negation.
                Expr::Unary(expr::UnaryOp::Neg, k) => match &**k {
                    Expr::Const(Value::Int(i)) => (base, Value::Int(-i)),
                    _ => return None,
                },
                _ => return None,
            },
            _ => return None,
        };
        let mut env = ScopeEnv {
            ex: self,
            scope: scope.clone(),
        };
        let (file, span, tagged) = match (Evaluator::new(&mut env).eval(base), &key) {
            (Ok(Value::Dict(d)), Value::Str(k)) => {
                let origin = d.origin.as_ref()?;
                let (span, tagged) = origin.value(k)?;
                (origin.file, span, tagged)
            }
            (Ok(Value::List(items)), Value::Int(i)) => {
                let (file, spans) = self.yaml_lists.get(&(Rc::as_ptr(&items) as usize))?;
                // Python's negative indices count from the end.
                let i = if *i < 0 { *i + spans.len() as i64 } else { *i };
                let (span, tagged) = spans.get(usize::try_from(i).ok()?)?.clone()?;
                (*file, span, tagged)
            }
            (Err(_), _) => {
                self.pending = None;
                return None;
            }
            _ => return None,
        };
        let fallback = match &key {
            Value::Int(i) => format!("item {i} of a YAML list"),
            k => format!("key '{}' of a YAML mapping", k.to_py_str()),
        };
        Some(Literal {
            file,
            span,
            frame: crate::xacro::NO_FRAME,
            name: accessed_name(e).unwrap_or(fallback),
            computed: tagged,
        })
    }
}

/// What a dotted or subscript access of a property reads, for notes:
/// `key 'mass' of property 'arm'` (`arm.mass`, `arm['mass']`), `item 0 of
/// property 'masses'` (`masses[0]`), `` `arm.link.mass` of property 'arm' ``
/// deeper. None for any other expression.
fn accessed_name(e: &Expr) -> Option<String> {
    fn path(e: &Expr, out: &mut String) -> Option<String> {
        match e {
            Expr::Name(n) => Some(n.clone()),
            Expr::Attr(base, attr) => {
                let root = path(base, out)?;
                out.push('.');
                out.push_str(attr);
                Some(root)
            }
            Expr::Index(base, key) => {
                let root = path(base, out)?;
                let Expr::Const(k) = &**key else {
                    return None;
                };
                out.push('[');
                out.push_str(&k.repr());
                out.push(']');
                Some(root)
            }
            _ => None,
        }
    }
    let mut access = String::new();
    let root = path(e, &mut access)?;
    let depth = access.matches(['.', '[']).count();
    match e {
        _ if depth == 0 => None,
        Expr::Attr(_, attr) if depth == 1 => Some(format!("key '{attr}' of property '{root}'")),
        Expr::Index(_, key) if depth == 1 => match &**key {
            Expr::Const(k @ Value::Str(_)) => {
                Some(format!("key {} of property '{root}'", k.repr()))
            }
            Expr::Const(k) => Some(format!("item {} of property '{root}'", k.repr())),
            _ => None,
        },
        _ => Some(format!("`{root}{access}` of property '{root}'")),
    }
}
