//! Evaluating `${...}` expressions with Python 3 semantics: int and float
//! arithmetic (true and floor division, `%`, `**`), string and sequence
//! operators, comparisons, indexing and slicing, and the names xacro 2.1.1
//! exposes (its builtins, `math`, `python`, `xacro`).
//!
//! Owns the walk over an expression (names, attributes, calls,
//! comprehensions) and the bound on its steps; its children own the
//! operators (`ops`, `index`, `format`), the builtins (`builtins`,
//! `python`, `math`), the methods (`methods`, `strings`) and the names
//! seen without a definition (`names`). Names, YAML files and arguments
//! come from an [`Env`] (the expander's scopes). Nothing here runs code:
//! the builtins are a closed list, and an unknown name is an error as in
//! xacro.

mod args;
mod builtins;
mod format;
mod index;
mod math;
mod methods;
mod names;
mod ops;
mod python;
mod strings;
#[cfg(test)]
mod tests;

use std::rc::Rc;

use crate::xacro::expr::{Arg, Comprehension, Expr};
use crate::xacro::value::{Builtin, Dict, Namespace, Value};
use args::{as_index, check_hashable, iterate};
use index::{index_value, slice_value};
use methods::{call_method, method_name};
pub use names::{eval_extension_global, eval_function, global, python_builtin};
use ops::{binary, compare, unary};

/// Why an expression could not be evaluated (Python's message, mostly).
#[derive(Debug, Clone, PartialEq)]
pub struct EvalError {
    pub message: String,
}

impl EvalError {
    /// An error with `message`.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

type Result<T> = std::result::Result<T, EvalError>;

fn fail<T>(message: impl Into<String>) -> Result<T> {
    Err(EvalError::new(message))
}

/// What expressions read from outside: names, namespaces, files, arguments.
pub trait Env {
    /// A name in the current scope (properties, then xacro's globals).
    fn lookup(&mut self, name: &str) -> Result<Value>;
    /// A name inside an include namespace.
    fn scope_lookup(&mut self, scope: &Namespace, name: &str) -> Result<Value>;
    /// `xacro.load_yaml(path)`.
    fn load_yaml(&mut self, path: &str) -> Result<Value>;
    /// `xacro.arg(name)`.
    fn arg(&mut self, name: &str) -> Result<Value>;
    /// `xacro.abs_filename(path)`: relative to the current file's folder.
    fn abs_filename(&mut self, path: &str) -> String;
    /// `xacro.message/warning/error(...)`: printed on stderr.
    fn message(&mut self, kind: &str, text: &str);
    /// The functions only `$(eval ...)` has (`arg`, `find`, `env`, ...).
    fn extension(&mut self, f: Builtin, args: &[Value]) -> Result<Value>;
}

/// An evaluation: the environment, and the comprehension variables in scope.
pub struct Evaluator<'e> {
    pub env: &'e mut dyn Env,
    locals: Vec<(String, Value)>,
    steps: u64,
}

/// Operations per expression before it is refused (a comprehension over a
/// huge range would otherwise run for as long as it likes).
const MAX_STEPS: u64 = 10_000_000;

impl<'e> Evaluator<'e> {
    /// An evaluation in `env`.
    pub fn new(env: &'e mut dyn Env) -> Self {
        Self {
            env,
            locals: Vec::new(),
            steps: 0,
        }
    }

    fn step(&mut self) -> Result<()> {
        self.steps += 1;
        if self.steps > MAX_STEPS {
            return fail(format!(
                "the expression took more than {MAX_STEPS} steps; refusing to go on"
            ));
        }
        Ok(())
    }

    /// The value of `e`.
    pub fn eval(&mut self, e: &Expr) -> Result<Value> {
        self.step()?;
        match e {
            Expr::Const(v) => Ok(v.clone()),
            Expr::Name(n) => {
                if let Some((_, v)) = self.locals.iter().rev().find(|(k, _)| k == n) {
                    return Ok(v.clone());
                }
                self.env.lookup(n)
            }
            Expr::Attr(target, name) => {
                let t = self.eval(target)?;
                self.attr(t, name)
            }
            Expr::Index(target, index) => {
                let t = self.eval(target)?;
                let i = self.eval(index)?;
                index_value(&t, &i)
            }
            Expr::Slice(target, parts) => {
                let t = self.eval(target)?;
                let mut bounds = [None, None, None];
                for (slot, part) in bounds.iter_mut().zip(parts) {
                    if let Some(p) = part {
                        *slot = match self.eval(p)? {
                            Value::None => None,
                            v => Some(as_index(&v)?),
                        };
                    }
                }
                slice_value(&t, bounds)
            }
            Expr::Call(f, args) => {
                let f = self.eval(f)?;
                let mut positional = Vec::new();
                let mut keywords = Vec::new();
                for a in args {
                    match a {
                        Arg::Positional(e) => positional.push(self.eval(e)?),
                        Arg::Keyword(k, e) => keywords.push((k.clone(), self.eval(e)?)),
                        Arg::Star(e) => {
                            let v = self.eval(e)?;
                            match v.iterate() {
                                Some(items) => positional.extend(items),
                                None => {
                                    return fail(format!(
                                        "argument after * must be an iterable, not {}",
                                        v.type_name()
                                    ));
                                }
                            }
                        }
                    }
                }
                self.call(&f, positional, keywords)
            }
            Expr::Unary(op, a) => {
                let v = self.eval(a)?;
                unary(*op, &v)
            }
            Expr::Binary(op, a, b) => {
                let x = self.eval(a)?;
                let y = self.eval(b)?;
                binary(*op, &x, &y)
            }
            Expr::Compare(first, rest) => {
                let mut left = self.eval(first)?;
                for (op, e) in rest {
                    let right = self.eval(e)?;
                    if !compare(*op, &left, &right)? {
                        return Ok(Value::Bool(false));
                    }
                    left = right;
                }
                Ok(Value::Bool(true))
            }
            Expr::And(a, b) => {
                let x = self.eval(a)?;
                if x.truthy() { self.eval(b) } else { Ok(x) }
            }
            Expr::Or(a, b) => {
                let x = self.eval(a)?;
                if x.truthy() { Ok(x) } else { self.eval(b) }
            }
            Expr::Not(a) => Ok(Value::Bool(!self.eval(a)?.truthy())),
            Expr::IfElse(c, a, b) => {
                if self.eval(c)?.truthy() {
                    self.eval(a)
                } else {
                    self.eval(b)
                }
            }
            Expr::List(items) => Ok(Value::list(
                items.iter().map(|e| self.eval(e)).collect::<Result<_>>()?,
            )),
            Expr::Tuple(items) => Ok(Value::Tuple(Rc::new(
                items.iter().map(|e| self.eval(e)).collect::<Result<_>>()?,
            ))),
            Expr::Dict(items) => {
                let mut d = Dict::default();
                for (k, v) in items {
                    let k = self.eval(k)?;
                    check_hashable(&k)?;
                    let v = self.eval(v)?;
                    d.insert(k, v);
                }
                Ok(Value::Dict(Rc::new(d)))
            }
            Expr::Comprehension(c) => {
                let mut out = Vec::new();
                let depth = self.locals.len();
                let r = self.comprehend(c, 0, &mut out);
                self.locals.truncate(depth);
                r?;
                Ok(Value::list(out))
            }
        }
    }

    fn comprehend(&mut self, c: &Comprehension, clause: usize, out: &mut Vec<Value>) -> Result<()> {
        let Some((targets, iter, conds)) = c.clauses.get(clause) else {
            out.push(self.eval(&c.element)?);
            return Ok(());
        };
        let items = iterate(&self.eval(iter)?)?;
        'items: for item in items {
            self.step()?;
            let depth = self.locals.len();
            if targets.len() == 1 {
                self.locals.push((targets[0].clone(), item));
            } else {
                let parts = iterate(&item)?;
                if parts.len() != targets.len() {
                    return fail(format!(
                        "cannot unpack {} values into {} names",
                        parts.len(),
                        targets.len()
                    ));
                }
                for (t, v) in targets.iter().zip(parts) {
                    self.locals.push((t.clone(), v));
                }
            }
            for cond in conds {
                if !self.eval(cond)?.truthy() {
                    self.locals.truncate(depth);
                    continue 'items;
                }
            }
            self.comprehend(c, clause + 1, out)?;
            self.locals.truncate(depth);
        }
        Ok(())
    }

    fn attr(&mut self, target: Value, name: &str) -> Result<Value> {
        if name.starts_with("__") {
            return fail(format!("use of invalid name '{name}'"));
        }
        match &target {
            Value::Module(m) => names::module_attr(*m, name).ok_or_else(|| {
                EvalError::new(format!("module '{}' has no attribute '{name}'", m.name()))
            }),
            Value::Scope(scope) => self.env.scope_lookup(scope, name),
            _ => {
                if let Some(method) = method_name(&target, name) {
                    return Ok(Value::Method(Rc::new((target, method))));
                }
                if let Value::Dict(d) = &target
                    && d.dotted
                {
                    return d.get_str(name).cloned().ok_or_else(|| {
                        EvalError::new(format!("The yaml dictionary has no key '{name}'"))
                    });
                }
                if let Value::Float(f) = target {
                    match name {
                        "real" => return Ok(Value::Float(f)),
                        "imag" => return Ok(Value::Float(0.0)),
                        _ => {}
                    }
                }
                fail(format!(
                    "'{}' object has no attribute '{name}'",
                    target.type_name()
                ))
            }
        }
    }

    /// Calls `f` (a builtin or a bound method).
    pub fn call(
        &mut self,
        f: &Value,
        args: Vec<Value>,
        keywords: Vec<(String, Value)>,
    ) -> Result<Value> {
        match f {
            Value::Builtin(b) => self.builtin(*b, args, keywords),
            Value::Method(m) => {
                if !keywords.is_empty() && m.1 != "split" && m.1 != "rsplit" {
                    return fail(format!("{}() takes no keyword arguments", m.1));
                }
                call_method(&m.0, m.1, args, keywords)
            }
            other => fail(format!("'{}' object is not callable", other.type_name())),
        }
    }
}
