//! Evaluating `${...}` expressions with Python 3 semantics: int and float
//! arithmetic (true and floor division, `%`, `**`), string and sequence
//! operators, comparisons, indexing and slicing, and the names xacro 2.1.1
//! exposes (its builtins, `math`, `python`, `xacro`).
//!
//! Owns operators and functions; names, YAML files and arguments come from
//! an [`Env`] (the expander's scopes). Nothing here runs code: the builtins
//! are a closed list, and an unknown name is an error as in xacro.

use std::cmp::Ordering;
use std::rc::Rc;

use super::expr::{Arg, BinaryOp, CompareOp, Comprehension, Expr, UnaryOp};
use super::value::{Dict, Module, Number, Value, parse_py_float, parse_py_int, range_len};

/// Why an expression could not be evaluated (Python's message, mostly).
#[derive(Debug, Clone, PartialEq)]
pub struct EvalError {
    pub message: String,
}

impl EvalError {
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
    fn scope_lookup(&mut self, scope: &super::expand::ScopeRef, name: &str) -> Result<Value>;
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

macro_rules! builtins {
    ($($variant:ident => $name:literal,)*) => {
        /// The functions expressions may call, a closed list.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Builtin { $($variant,)* }

        impl Builtin {
            pub fn name(self) -> &'static str {
                match self { $(Builtin::$variant => $name,)* }
            }
        }
    };
}

builtins! {
    List => "list", Dict => "dict", Map => "map", Len => "len", Str => "str",
    Float => "float", Int => "int", Bool => "bool", Min => "min", Max => "max",
    Round => "round", Sorted => "sorted", Range => "range", Abs => "abs",
    All => "all", Any => "any", Divmod => "divmod", Enumerate => "enumerate",
    Filter => "filter", Ord => "ord", Repr => "repr",
    Reversed => "reversed", Sum => "sum", Tuple => "tuple", Zip => "zip",
    Set => "set",
    Sin => "sin", Cos => "cos", Tan => "tan", Asin => "asin", Acos => "acos",
    Atan => "atan", Atan2 => "atan2", Sinh => "sinh", Cosh => "cosh",
    Tanh => "tanh", Asinh => "asinh", Acosh => "acosh", Atanh => "atanh",
    Sqrt => "sqrt", Cbrt => "cbrt", Exp => "exp", Exp2 => "exp2", Expm1 => "expm1",
    Log => "log", Log10 => "log10", Log2 => "log2", Log1p => "log1p",
    Pow => "pow", Fabs => "fabs", Floor => "floor", Ceil => "ceil",
    Trunc => "trunc", Fmod => "fmod", Hypot => "hypot", Degrees => "degrees",
    Radians => "radians", Copysign => "copysign", Isnan => "isnan",
    Isinf => "isinf", Isfinite => "isfinite", Factorial => "factorial",
    Gcd => "gcd", Isclose => "isclose", Fsum => "fsum", Prod => "prod",
    Dist => "dist", Modf => "modf",
    LoadYaml => "load_yaml", AbsFilename => "abs_filename", Dotify => "dotify",
    Arg => "arg", Message => "message", Warning => "warning", Error => "error",
    PrintLocation => "print_location", Fatal => "fatal", Tokenize => "tokenize",
    ExtArg => "arg", ExtDirname => "dirname", ExtEnv => "env", ExtOptenv => "optenv",
    ExtFind => "find",
}

/// The names xacro 2.1.1 defines at global scope (`create_global_symbols`),
/// `math`'s among them, as Python evaluates them.
pub fn global(name: &str) -> Option<Value> {
    use Builtin as B;
    let b = match name {
        "list" => B::List,
        "dict" => B::Dict,
        "map" => B::Map,
        "len" => B::Len,
        "str" => B::Str,
        "float" => B::Float,
        "int" => B::Int,
        "bool" => B::Bool,
        "min" => B::Min,
        "max" => B::Max,
        "round" => B::Round,
        "sorted" => B::Sorted,
        "range" => B::Range,
        "load_yaml" => B::LoadYaml,
        "abs_filename" => B::AbsFilename,
        "dotify" => B::Dotify,
        "True" => return Some(Value::Bool(true)),
        "False" => return Some(Value::Bool(false)),
        "math" => return Some(Value::Module(Module::Math)),
        "python" => return Some(Value::Module(Module::Python)),
        "xacro" => return Some(Value::Module(Module::Xacro)),
        _ => return math_name(name),
    };
    Some(Value::Builtin(b))
}

fn math_name(name: &str) -> Option<Value> {
    use Builtin as B;
    let b = match name {
        "pi" => return Some(Value::Float(std::f64::consts::PI)),
        "e" => return Some(Value::Float(std::f64::consts::E)),
        "tau" => return Some(Value::Float(std::f64::consts::TAU)),
        "inf" => return Some(Value::Float(f64::INFINITY)),
        "nan" => return Some(Value::Float(f64::NAN)),
        "sin" => B::Sin,
        "cos" => B::Cos,
        "tan" => B::Tan,
        "asin" => B::Asin,
        "acos" => B::Acos,
        "atan" => B::Atan,
        "atan2" => B::Atan2,
        "sinh" => B::Sinh,
        "cosh" => B::Cosh,
        "tanh" => B::Tanh,
        "asinh" => B::Asinh,
        "acosh" => B::Acosh,
        "atanh" => B::Atanh,
        "sqrt" => B::Sqrt,
        "cbrt" => B::Cbrt,
        "exp" => B::Exp,
        "exp2" => B::Exp2,
        "expm1" => B::Expm1,
        "log" => B::Log,
        "log10" => B::Log10,
        "log2" => B::Log2,
        "log1p" => B::Log1p,
        "pow" => B::Pow,
        "fabs" => B::Fabs,
        "floor" => B::Floor,
        "ceil" => B::Ceil,
        "trunc" => B::Trunc,
        "fmod" => B::Fmod,
        "hypot" => B::Hypot,
        "degrees" => B::Degrees,
        "radians" => B::Radians,
        "copysign" => B::Copysign,
        "isnan" => B::Isnan,
        "isinf" => B::Isinf,
        "isfinite" => B::Isfinite,
        "factorial" => B::Factorial,
        "gcd" => B::Gcd,
        "isclose" => B::Isclose,
        "fsum" => B::Fsum,
        "prod" => B::Prod,
        "dist" => B::Dist,
        "modf" => B::Modf,
        _ => return None,
    };
    Some(Value::Builtin(b))
}

fn module_attr(m: Module, name: &str) -> Option<Value> {
    use Builtin as B;
    match m {
        Module::Math => math_name(name),
        Module::Python => {
            let b = match name {
                "list" => B::List,
                "dict" => B::Dict,
                "map" => B::Map,
                "len" => B::Len,
                "str" => B::Str,
                "float" => B::Float,
                "int" => B::Int,
                "bool" => B::Bool,
                "min" => B::Min,
                "max" => B::Max,
                "round" => B::Round,
                "sorted" => B::Sorted,
                "range" => B::Range,
                "abs" => B::Abs,
                "all" => B::All,
                "any" => B::Any,
                "divmod" => B::Divmod,
                "enumerate" => B::Enumerate,
                "filter" => B::Filter,
                "ord" => B::Ord,
                "repr" => B::Repr,
                "reversed" => B::Reversed,
                "sum" => B::Sum,
                "tuple" => B::Tuple,
                "zip" => B::Zip,
                "set" => B::Set,
                "True" => return Some(Value::Bool(true)),
                "False" => return Some(Value::Bool(false)),
                _ => return None,
            };
            Some(Value::Builtin(b))
        }
        Module::Xacro => {
            let b = match name {
                "load_yaml" => B::LoadYaml,
                "abs_filename" => B::AbsFilename,
                "dotify" => B::Dotify,
                "arg" => B::Arg,
                "message" => B::Message,
                "warning" => B::Warning,
                "error" => B::Error,
                "print_location" => B::PrintLocation,
                "fatal" => B::Fatal,
                "tokenize" => B::Tokenize,
                _ => return None,
            };
            Some(Value::Builtin(b))
        }
    }
}

/// A Python builtin by name (what `$(eval ...)` sees besides its own names).
pub fn python_builtin(name: &str) -> Option<Value> {
    module_attr(Module::Python, name)
}

/// The names `$(eval ...)` sees besides the arguments (roslaunch's
/// `_eval_dict`): booleans in both cases, math, and a few builtins.
pub fn eval_extension_global(name: &str) -> Option<Value> {
    match name {
        "true" | "True" => Some(Value::Bool(true)),
        "false" | "False" => Some(Value::Bool(false)),
        "list" => Some(Value::Builtin(Builtin::List)),
        "dict" => Some(Value::Builtin(Builtin::Dict)),
        "map" => Some(Value::Builtin(Builtin::Map)),
        "str" => Some(Value::Builtin(Builtin::Str)),
        "float" => Some(Value::Builtin(Builtin::Float)),
        "int" => Some(Value::Builtin(Builtin::Int)),
        _ => math_name(name),
    }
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

/// Longest string or list an operator may build (`'x' * 10**9`).
const MAX_LEN: usize = 1 << 26;

impl<'e> Evaluator<'e> {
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
            Value::Module(m) => module_attr(*m, name).ok_or_else(|| {
                EvalError::new(format!(
                    "module '{}' has no attribute '{name}'",
                    match m {
                        Module::Math => "math",
                        Module::Python => "python",
                        Module::Xacro => "xacro",
                    }
                ))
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

    fn builtin(
        &mut self,
        b: Builtin,
        args: Vec<Value>,
        keywords: Vec<(String, Value)>,
    ) -> Result<Value> {
        use Builtin as B;
        let name = b.name();
        let keyword = |k: &str| {
            keywords
                .iter()
                .find(|(n, _)| n == k)
                .map(|(_, v)| v.clone())
        };
        let allowed: &[&str] = match b {
            B::Sorted => &["key", "reverse"],
            B::Min | B::Max => &["default"],
            B::Round => &["ndigits"],
            B::Isclose => &["rel_tol", "abs_tol"],
            B::Sum => &["start"],
            B::Dict => &[],
            _ => &[],
        };
        if b != B::Dict
            && let Some((k, _)) = keywords
                .iter()
                .find(|(k, _)| !allowed.contains(&k.as_str()))
        {
            return fail(format!("{name}() got an unexpected keyword argument '{k}'"));
        }
        let n = args.len();
        let arity = |lo: usize, hi: usize| -> Result<()> {
            if n < lo || n > hi {
                if lo == hi {
                    fail(format!(
                        "{name}() takes exactly {lo} argument{} ({n} given)",
                        if lo == 1 { "" } else { "s" }
                    ))
                } else {
                    fail(format!("{name}() takes {lo} to {hi} arguments ({n} given)"))
                }
            } else {
                Ok(())
            }
        };
        let float_arg = |i: usize| -> Result<f64> { to_float_arg(&args[i], name) };
        let math1 = |f: fn(f64) -> f64| -> Result<Value> {
            arity(1, 1)?;
            let r = f(float_arg(0)?);
            math_result(r, name)
        };
        match b {
            B::List | B::Tuple | B::Set => {
                arity(0, 1)?;
                let items = match args.first() {
                    Some(v) => iterate(v)?,
                    None => Vec::new(),
                };
                Ok(match b {
                    B::Tuple => Value::Tuple(Rc::new(items)),
                    B::Set => {
                        let mut unique: Vec<Value> = Vec::new();
                        for v in items {
                            check_hashable(&v)?;
                            if !unique.iter().any(|u| u.py_eq(&v)) {
                                unique.push(v);
                            }
                        }
                        Value::list(unique)
                    }
                    _ => Value::list(items),
                })
            }
            B::Dict => {
                arity(0, 1)?;
                let mut d = Dict::default();
                if let Some(v) = args.first() {
                    match v {
                        Value::Dict(src) => d.items = src.items.clone(),
                        other => {
                            for pair in iterate(other)? {
                                let kv = iterate(&pair)?;
                                if kv.len() != 2 {
                                    return fail(
                                        "dictionary update sequence element has wrong length",
                                    );
                                }
                                check_hashable(&kv[0])?;
                                d.insert(kv[0].clone(), kv[1].clone());
                            }
                        }
                    }
                }
                for (k, v) in keywords {
                    d.insert(Value::str(&k), v);
                }
                Ok(Value::Dict(Rc::new(d)))
            }
            B::Map => {
                if n < 2 {
                    return fail("map() must have at least two arguments.");
                }
                let lists: Vec<Vec<Value>> =
                    args[1..].iter().map(iterate).collect::<Result<_>>()?;
                let len = lists.iter().map(Vec::len).min().unwrap_or(0);
                let mut out = Vec::with_capacity(len);
                for i in 0..len {
                    self.step()?;
                    let call_args = lists.iter().map(|l| l[i].clone()).collect();
                    out.push(self.call(&args[0], call_args, Vec::new())?);
                }
                Ok(Value::list(out))
            }
            B::Filter => {
                arity(2, 2)?;
                let mut out = Vec::new();
                for v in iterate(&args[1])? {
                    self.step()?;
                    let keep = match &args[0] {
                        Value::None => v.truthy(),
                        f => self.call(f, vec![v.clone()], Vec::new())?.truthy(),
                    };
                    if keep {
                        out.push(v);
                    }
                }
                Ok(Value::list(out))
            }
            B::Len => {
                arity(1, 1)?;
                let len = match &args[0] {
                    Value::Str(s) => s.chars().count(),
                    Value::List(l) | Value::Tuple(l) => l.len(),
                    Value::Dict(d) => d.items.len(),
                    Value::Range(a, b, c) => range_len(*a, *b, *c) as usize,
                    other => {
                        return fail(format!(
                            "object of type '{}' has no len()",
                            other.type_name()
                        ));
                    }
                };
                Ok(Value::Int(len as i64))
            }
            B::Str => {
                arity(0, 1)?;
                Ok(Value::str(
                    &args.first().map(Value::to_py_str).unwrap_or_default(),
                ))
            }
            B::Repr => {
                arity(1, 1)?;
                Ok(Value::str(&args[0].repr()))
            }
            B::Float => {
                arity(0, 1)?;
                match args.first() {
                    None => Ok(Value::Float(0.0)),
                    Some(Value::Str(s)) => parse_py_float(s).map(Value::Float).ok_or_else(|| {
                        EvalError::new(format!(
                            "could not convert string to float: {}",
                            Value::Str(s.clone()).repr()
                        ))
                    }),
                    Some(v) => match v.as_number() {
                        Some(x) => Ok(Value::Float(x.to_f64())),
                        None => fail(format!(
                            "float() argument must be a string or a real number, not '{}'",
                            v.type_name()
                        )),
                    },
                }
            }
            B::Int => {
                arity(0, 2)?;
                match args.first() {
                    None => Ok(Value::Int(0)),
                    Some(Value::Str(s)) => {
                        if n == 2 {
                            let base = as_index(&args[1])?;
                            let t = s.trim().replace('_', "");
                            let t = match base {
                                16 => t
                                    .trim_start_matches("0x")
                                    .trim_start_matches("0X")
                                    .to_string(),
                                8 => t.trim_start_matches("0o").to_string(),
                                2 => t.trim_start_matches("0b").to_string(),
                                _ => t,
                            };
                            return i64::from_str_radix(&t, base.clamp(2, 36) as u32)
                                .map(Value::Int)
                                .map_err(|_| {
                                    EvalError::new(format!(
                                        "invalid literal for int() with base {base}: {}",
                                        Value::Str(s.clone()).repr()
                                    ))
                                });
                        }
                        parse_py_int(s).map(Value::Int).ok_or_else(|| {
                            EvalError::new(format!(
                                "invalid literal for int() with base 10: {}",
                                Value::Str(s.clone()).repr()
                            ))
                        })
                    }
                    Some(v) => match v.as_number() {
                        Some(Number::Int(i)) => Ok(Value::Int(i)),
                        Some(Number::Float(f)) => float_to_int(f.trunc()),
                        None => fail(format!(
                            "int() argument must be a string or a real number, not '{}'",
                            v.type_name()
                        )),
                    },
                }
            }
            B::Bool => {
                arity(0, 1)?;
                Ok(Value::Bool(args.first().is_some_and(Value::truthy)))
            }
            B::Min | B::Max => {
                let items = if n == 1 {
                    iterate(&args[0])?
                } else if n == 0 {
                    return fail(format!("{name} expected at least 1 argument, got 0"));
                } else {
                    args
                };
                let mut best: Option<Value> = None;
                for v in items {
                    best = Some(match best {
                        None => v,
                        Some(cur) => {
                            let o = v.py_cmp(&cur).ok_or_else(|| {
                                EvalError::new(format!(
                                    "'<' not supported between instances of '{}' and '{}'",
                                    v.type_name(),
                                    cur.type_name()
                                ))
                            })?;
                            let better = if b == B::Min {
                                o == Ordering::Less
                            } else {
                                o == Ordering::Greater
                            };
                            if better { v } else { cur }
                        }
                    });
                }
                match (best, keyword("default")) {
                    (Some(v), _) => Ok(v),
                    (None, Some(d)) => Ok(d),
                    (None, None) => fail(format!("{name}() arg is an empty sequence")),
                }
            }
            B::Round => {
                arity(1, 2)?;
                let ndigits = args.get(1).cloned().or_else(|| keyword("ndigits"));
                round(&args[0], ndigits.as_ref())
            }
            B::Sorted => {
                arity(1, 1)?;
                if keyword("key").is_some_and(|k| !matches!(k, Value::None)) {
                    return fail("sorted() with a key function is not supported");
                }
                let mut items = iterate(&args[0])?;
                let mut error = None;
                items.sort_by(|a, b| {
                    a.py_cmp(b).unwrap_or_else(|| {
                        error = Some(format!(
                            "'<' not supported between instances of '{}' and '{}'",
                            a.type_name(),
                            b.type_name()
                        ));
                        Ordering::Equal
                    })
                });
                if let Some(e) = error {
                    return fail(e);
                }
                if keyword("reverse").is_some_and(|r| r.truthy()) {
                    items.reverse();
                }
                Ok(Value::list(items))
            }
            B::Range => {
                arity(1, 3)?;
                let v: Vec<i64> = args.iter().map(as_index).collect::<Result<_>>()?;
                let (start, stop, step) = match v.len() {
                    1 => (0, v[0], 1),
                    2 => (v[0], v[1], 1),
                    _ => (v[0], v[1], v[2]),
                };
                if step == 0 {
                    return fail("range() arg 3 must not be zero");
                }
                Ok(Value::Range(start, stop, step))
            }
            B::Abs => {
                arity(1, 1)?;
                match args[0].as_number() {
                    Some(Number::Int(i)) => i
                        .checked_abs()
                        .map(Value::Int)
                        .ok_or_else(|| EvalError::new(OVERFLOW)),
                    Some(Number::Float(f)) => Ok(Value::Float(f.abs())),
                    None => fail(format!(
                        "bad operand type for abs(): '{}'",
                        args[0].type_name()
                    )),
                }
            }
            B::All | B::Any => {
                arity(1, 1)?;
                let items = iterate(&args[0])?;
                Ok(Value::Bool(if b == B::All {
                    items.iter().all(Value::truthy)
                } else {
                    items.iter().any(Value::truthy)
                }))
            }
            B::Divmod => {
                arity(2, 2)?;
                let q = binary(BinaryOp::FloorDiv, &args[0], &args[1])?;
                let r = binary(BinaryOp::Mod, &args[0], &args[1])?;
                Ok(Value::Tuple(Rc::new(vec![q, r])))
            }
            B::Enumerate => {
                arity(1, 2)?;
                let start = args.get(1).map(as_index).transpose()?.unwrap_or(0);
                Ok(Value::list(
                    iterate(&args[0])?
                        .into_iter()
                        .enumerate()
                        .map(|(i, v)| Value::Tuple(Rc::new(vec![Value::Int(start + i as i64), v])))
                        .collect(),
                ))
            }
            B::Ord => {
                arity(1, 1)?;
                match &args[0] {
                    Value::Str(s) if s.chars().count() == 1 => {
                        Ok(Value::Int(s.chars().next().map_or(0, |c| c as i64)))
                    }
                    other => fail(format!(
                        "ord() expected a character, but got {}",
                        other.repr()
                    )),
                }
            }
            B::Reversed => {
                arity(1, 1)?;
                let mut items = iterate(&args[0])?;
                items.reverse();
                Ok(Value::list(items))
            }
            B::Sum => {
                arity(1, 2)?;
                let mut total = args
                    .get(1)
                    .cloned()
                    .or_else(|| keyword("start"))
                    .unwrap_or(Value::Int(0));
                if matches!(total, Value::Str(_)) {
                    return fail("sum() can't sum strings [use ''.join(seq) instead]");
                }
                for v in iterate(&args[0])? {
                    self.step()?;
                    total = binary(BinaryOp::Add, &total, &v)?;
                }
                Ok(total)
            }
            B::Zip => {
                let lists: Vec<Vec<Value>> = args.iter().map(iterate).collect::<Result<_>>()?;
                let len = lists.iter().map(Vec::len).min().unwrap_or(0);
                Ok(Value::list(
                    (0..len)
                        .map(|i| {
                            Value::Tuple(Rc::new(lists.iter().map(|l| l[i].clone()).collect()))
                        })
                        .collect(),
                ))
            }
            B::Sin => math1(f64::sin),
            B::Cos => math1(f64::cos),
            B::Tan => math1(f64::tan),
            B::Asin => math1(f64::asin),
            B::Acos => math1(f64::acos),
            B::Atan => math1(f64::atan),
            B::Sinh => math1(f64::sinh),
            B::Cosh => math1(f64::cosh),
            B::Tanh => math1(f64::tanh),
            B::Asinh => math1(f64::asinh),
            B::Acosh => math1(f64::acosh),
            B::Atanh => math1(f64::atanh),
            B::Sqrt => math1(f64::sqrt),
            B::Cbrt => math1(f64::cbrt),
            B::Exp => math1(f64::exp),
            B::Exp2 => math1(f64::exp2),
            B::Expm1 => math1(f64::exp_m1),
            B::Log10 => math1(f64::log10),
            B::Log2 => math1(f64::log2),
            B::Log1p => math1(f64::ln_1p),
            B::Fabs => math1(f64::abs),
            B::Degrees => math1(f64::to_degrees),
            B::Radians => math1(f64::to_radians),
            B::Log => {
                arity(1, 2)?;
                let x = float_arg(0)?;
                let r = if n == 2 {
                    x.ln() / float_arg(1)?.ln()
                } else {
                    x.ln()
                };
                math_result(r, name)
            }
            B::Atan2 | B::Pow | B::Fmod | B::Copysign => {
                arity(2, 2)?;
                let (x, y) = (float_arg(0)?, float_arg(1)?);
                let r = match b {
                    B::Atan2 => x.atan2(y),
                    B::Pow => x.powf(y),
                    B::Fmod => {
                        if y == 0.0 {
                            return fail("math domain error");
                        }
                        x % y
                    }
                    _ => x.copysign(y),
                };
                math_result(r, name)
            }
            B::Hypot => {
                let mut sum = 0.0f64;
                for i in 0..n {
                    sum = sum.hypot(float_arg(i)?);
                }
                Ok(Value::Float(sum))
            }
            B::Dist => {
                arity(2, 2)?;
                let p = iterate(&args[0])?;
                let q = iterate(&args[1])?;
                if p.len() != q.len() {
                    return fail("both points must have the same number of dimensions");
                }
                let mut sum = 0.0f64;
                for (a, c) in p.iter().zip(&q) {
                    sum = sum.hypot(to_float_arg(a, name)? - to_float_arg(c, name)?);
                }
                Ok(Value::Float(sum))
            }
            B::Floor | B::Ceil | B::Trunc => {
                arity(1, 1)?;
                if let Some(Number::Int(i)) = args[0].as_number() {
                    return Ok(Value::Int(i));
                }
                let x = float_arg(0)?;
                float_to_int(match b {
                    B::Floor => x.floor(),
                    B::Ceil => x.ceil(),
                    _ => x.trunc(),
                })
            }
            B::Modf => {
                arity(1, 1)?;
                let x = float_arg(0)?;
                let frac = if x.is_infinite() {
                    0.0f64.copysign(x)
                } else {
                    x.fract()
                };
                Ok(Value::Tuple(Rc::new(vec![
                    Value::Float(frac),
                    Value::Float(x.trunc()),
                ])))
            }
            B::Isnan | B::Isinf | B::Isfinite => {
                arity(1, 1)?;
                let x = float_arg(0)?;
                Ok(Value::Bool(match b {
                    B::Isnan => x.is_nan(),
                    B::Isinf => x.is_infinite(),
                    _ => x.is_finite(),
                }))
            }
            B::Factorial => {
                arity(1, 1)?;
                let k = as_index(&args[0])?;
                if k < 0 {
                    return fail("factorial() not defined for negative values");
                }
                let mut r: i64 = 1;
                for i in 2..=k {
                    r = r.checked_mul(i).ok_or_else(|| EvalError::new(OVERFLOW))?;
                }
                Ok(Value::Int(r))
            }
            B::Gcd => {
                let mut g: i64 = 0;
                for v in &args {
                    let mut a = as_index(v)?.abs();
                    let mut c = g;
                    while c != 0 {
                        (a, c) = (c, a % c);
                    }
                    g = a;
                }
                Ok(Value::Int(g))
            }
            B::Isclose => {
                arity(2, 2)?;
                let (a, c) = (float_arg(0)?, float_arg(1)?);
                let rel = keyword("rel_tol")
                    .map(|v| to_float_arg(&v, name))
                    .transpose()?
                    .unwrap_or(1e-9);
                let abs = keyword("abs_tol")
                    .map(|v| to_float_arg(&v, name))
                    .transpose()?
                    .unwrap_or(0.0);
                let close = a == c
                    || ((a - c).abs() <= (rel * a.abs().max(c.abs())).max(abs)
                        && a.is_finite()
                        && c.is_finite());
                Ok(Value::Bool(close))
            }
            B::Fsum => {
                arity(1, 1)?;
                // Neumaier's compensated sum: exact for the sums URDFs hold.
                let (mut s, mut c) = (0.0f64, 0.0f64);
                for v in iterate(&args[0])? {
                    let x = to_float_arg(&v, name)?;
                    let t = s + x;
                    c += if s.abs() >= x.abs() {
                        (s - t) + x
                    } else {
                        (x - t) + s
                    };
                    s = t;
                }
                Ok(Value::Float(s + c))
            }
            B::Prod => {
                arity(1, 1)?;
                let mut total = Value::Int(1);
                for v in iterate(&args[0])? {
                    total = binary(BinaryOp::Mul, &total, &v)?;
                }
                Ok(total)
            }
            B::LoadYaml => {
                arity(1, 1)?;
                let path = expect_str(&args[0], name)?;
                self.env.load_yaml(&path)
            }
            B::AbsFilename => {
                arity(1, 1)?;
                let path = expect_str(&args[0], name)?;
                Ok(Value::str(&self.env.abs_filename(&path)))
            }
            B::Dotify => {
                arity(1, 1)?;
                match &args[0] {
                    Value::Dict(d) => Ok(Value::Dict(Rc::new(Dict {
                        items: d.items.clone(),
                        dotted: true,
                    }))),
                    other => fail(format!("dotify() needs a dict, not {}", other.type_name())),
                }
            }
            B::Arg => {
                arity(1, 1)?;
                let key = expect_str(&args[0], name)?;
                self.env.arg(&key)
            }
            B::Message | B::Warning | B::Error | B::PrintLocation => {
                let text: Vec<String> = args.iter().map(Value::to_py_str).collect();
                self.env.message(name, &text.join(" "));
                Ok(Value::str(""))
            }
            B::Fatal => {
                let text: Vec<String> = args.iter().map(Value::to_py_str).collect();
                fail(text.join(" "))
            }
            B::ExtArg | B::ExtDirname | B::ExtEnv | B::ExtOptenv | B::ExtFind => {
                self.env.extension(b, &args)
            }
            B::Tokenize => {
                arity(1, 3)?;
                let s = expect_str(&args[0], name)?;
                let sep = match args.get(1) {
                    Some(v) => expect_str(v, name)?,
                    None => ",; ".to_string(),
                };
                let skip_empty = args.get(2).is_none_or(Value::truthy);
                let parts = s
                    .split(|c| sep.contains(c))
                    .filter(|p| !skip_empty || !p.is_empty())
                    .map(Value::str)
                    .collect();
                Ok(Value::list(parts))
            }
        }
    }
}

const OVERFLOW: &str =
    "integer result beyond 64 bits (Python has unbounded integers; urdf-tool does not)";

fn expect_str(v: &Value, what: &str) -> Result<String> {
    match v {
        Value::Str(s) => Ok(s.to_string()),
        other => fail(format!(
            "{what}() argument must be str, not {}",
            other.type_name()
        )),
    }
}

fn to_float_arg(v: &Value, what: &str) -> Result<f64> {
    match v.as_number() {
        Some(n) => Ok(n.to_f64()),
        None => fail(format!(
            "must be real number, not {} (in {what}())",
            v.type_name()
        )),
    }
}

fn math_result(r: f64, name: &str) -> Result<Value> {
    if r.is_nan() {
        return fail(format!("math domain error (in {name}())"));
    }
    Ok(Value::Float(r))
}

fn float_to_int(f: f64) -> Result<Value> {
    if f.is_nan() {
        return fail("cannot convert float NaN to integer");
    }
    if f.is_infinite() {
        return fail("cannot convert float infinity to integer");
    }
    if f.abs() >= 9.223_372_036_854_776e18 {
        return fail(OVERFLOW);
    }
    Ok(Value::Int(f as i64))
}

fn check_hashable(v: &Value) -> Result<()> {
    match v {
        Value::List(_) | Value::Dict(_) => fail(format!("unhashable type: '{}'", v.type_name())),
        Value::Tuple(items) => items.iter().try_for_each(check_hashable),
        _ => Ok(()),
    }
}

/// The items of an iterable, or Python's TypeError.
pub fn iterate(v: &Value) -> Result<Vec<Value>> {
    v.iterate()
        .ok_or_else(|| EvalError::new(format!("'{}' object is not iterable", v.type_name())))
}

fn as_index(v: &Value) -> Result<i64> {
    match v {
        Value::Int(i) => Ok(*i),
        Value::Bool(b) => Ok(i64::from(*b)),
        other => fail(format!(
            "'{}' object cannot be interpreted as an integer",
            other.type_name()
        )),
    }
}

fn normalize_index(i: i64, len: usize) -> Option<usize> {
    let len = len as i64;
    let j = if i < 0 { i + len } else { i };
    (0..len).contains(&j).then_some(j as usize)
}

fn index_value(t: &Value, i: &Value) -> Result<Value> {
    match t {
        Value::List(items) | Value::Tuple(items) => {
            let k = as_index(i).map_err(|_| {
                EvalError::new(format!(
                    "{} indices must be integers or slices, not {}",
                    t.type_name(),
                    i.type_name()
                ))
            })?;
            normalize_index(k, items.len())
                .map(|k| items[k].clone())
                .ok_or_else(|| EvalError::new(format!("{} index out of range", t.type_name())))
        }
        Value::Str(s) => {
            let k = as_index(i)?;
            let chars: Vec<char> = s.chars().collect();
            normalize_index(k, chars.len())
                .map(|k| Value::str(chars[k].encode_utf8(&mut [0; 4])))
                .ok_or_else(|| EvalError::new("string index out of range"))
        }
        Value::Range(start, stop, step) => {
            let k = as_index(i)?;
            normalize_index(k, range_len(*start, *stop, *step) as usize)
                .map(|k| Value::Int(start + k as i64 * step))
                .ok_or_else(|| EvalError::new("range object index out of range"))
        }
        Value::Dict(d) => match d.get(i) {
            Some(v) => Ok(v.clone()),
            None if d.dotted => match i {
                Value::Str(k) => fail(format!("The yaml dictionary has no key '{k}'")),
                other => fail(format!("KeyError: {}", other.repr())),
            },
            None => fail(format!("KeyError: {}", i.repr())),
        },
        other => fail(format!(
            "'{}' object is not subscriptable",
            other.type_name()
        )),
    }
}

/// Python's slice index arithmetic (`slice.indices`).
fn slice_indices(len: usize, [start, stop, step]: [Option<i64>; 3]) -> Result<Vec<usize>> {
    let len = len as i64;
    let step = step.unwrap_or(1);
    if step == 0 {
        return fail("slice step cannot be zero");
    }
    let clamp = |v: Option<i64>, default: i64, lo: i64, hi: i64| match v {
        None => default,
        Some(v) if v < 0 => (v + len).max(lo),
        Some(v) => v.min(hi),
    };
    let (start, stop) = if step > 0 {
        (clamp(start, 0, 0, len), clamp(stop, len, 0, len))
    } else {
        (
            clamp(start, len - 1, -1, len - 1),
            clamp(stop, -1, -1, len - 1),
        )
    };
    let mut out = Vec::new();
    let mut i = start;
    while (step > 0 && i < stop) || (step < 0 && i > stop) {
        out.push(i as usize);
        i += step;
    }
    Ok(out)
}

fn slice_value(t: &Value, bounds: [Option<i64>; 3]) -> Result<Value> {
    match t {
        Value::List(items) | Value::Tuple(items) => {
            let picked = slice_indices(items.len(), bounds)?
                .into_iter()
                .map(|i| items[i].clone())
                .collect();
            Ok(if matches!(t, Value::List(_)) {
                Value::list(picked)
            } else {
                Value::Tuple(Rc::new(picked))
            })
        }
        Value::Str(s) => {
            let chars: Vec<char> = s.chars().collect();
            let picked: String = slice_indices(chars.len(), bounds)?
                .into_iter()
                .map(|i| chars[i])
                .collect();
            Ok(Value::str(&picked))
        }
        Value::Range(..) => {
            let items = iterate(t)?;
            slice_value(&Value::list(items), bounds)
        }
        other => fail(format!(
            "'{}' object is not subscriptable",
            other.type_name()
        )),
    }
}

fn unary(op: UnaryOp, v: &Value) -> Result<Value> {
    let symbol = match op {
        UnaryOp::Neg => "-",
        UnaryOp::Pos => "+",
        UnaryOp::Invert => "~",
    };
    match (op, v.as_number()) {
        (UnaryOp::Neg, Some(Number::Int(i))) => i
            .checked_neg()
            .map(Value::Int)
            .ok_or_else(|| EvalError::new(OVERFLOW)),
        (UnaryOp::Neg, Some(Number::Float(f))) => Ok(Value::Float(-f)),
        (UnaryOp::Pos, Some(Number::Int(i))) => Ok(Value::Int(i)),
        (UnaryOp::Pos, Some(Number::Float(f))) => Ok(Value::Float(f)),
        (UnaryOp::Invert, Some(Number::Int(i))) => Ok(Value::Int(!i)),
        _ => fail(format!(
            "bad operand type for unary {symbol}: '{}'",
            v.type_name()
        )),
    }
}

fn unsupported(op: BinaryOp, a: &Value, b: &Value) -> EvalError {
    EvalError::new(format!(
        "unsupported operand type(s) for {}: '{}' and '{}'",
        op.symbol(),
        a.type_name(),
        b.type_name()
    ))
}

/// Python's float floor division and modulo (`float_divmod`).
fn float_divmod(a: f64, b: f64) -> Result<(f64, f64)> {
    if b == 0.0 {
        return fail("float division by zero");
    }
    let mut m = a % b;
    let mut div = (a - m) / b;
    if m != 0.0 {
        if (b < 0.0) != (m < 0.0) {
            m += b;
            div -= 1.0;
        }
    } else {
        m = 0.0f64.copysign(b);
    }
    let floordiv = if div != 0.0 {
        let f = div.floor();
        if div - f > 0.5 { f + 1.0 } else { f }
    } else {
        0.0f64.copysign(a / b)
    };
    Ok((floordiv, m))
}

fn repeat<T: Clone>(items: &[T], n: i64) -> Result<Vec<T>> {
    let n = n.max(0) as usize;
    if items.len().saturating_mul(n) > MAX_LEN {
        return fail("the repeated sequence would be too long");
    }
    let mut out = Vec::with_capacity(items.len() * n);
    for _ in 0..n {
        out.extend_from_slice(items);
    }
    Ok(out)
}

pub fn binary(op: BinaryOp, a: &Value, b: &Value) -> Result<Value> {
    use BinaryOp as B;
    // Sequences first.
    match (op, a, b) {
        (B::Add, Value::Str(x), Value::Str(y)) => {
            if x.len() + y.len() > MAX_LEN {
                return fail("the string would be too long");
            }
            let mut s = String::with_capacity(x.len() + y.len());
            s.push_str(x);
            s.push_str(y);
            return Ok(Value::str(&s));
        }
        (B::Add, Value::List(x), Value::List(y)) => {
            return Ok(Value::list(x.iter().chain(y.iter()).cloned().collect()));
        }
        (B::Add, Value::Tuple(x), Value::Tuple(y)) => {
            return Ok(Value::Tuple(Rc::new(
                x.iter().chain(y.iter()).cloned().collect(),
            )));
        }
        (B::Mul, Value::Str(s), n) | (B::Mul, n, Value::Str(s)) if n.as_number().is_some() => {
            let Some(Number::Int(k)) = n.as_number() else {
                return Err(unsupported(op, a, b));
            };
            let chars: Vec<char> = s.chars().collect();
            return Ok(Value::str(
                &repeat(&chars, k)?.into_iter().collect::<String>(),
            ));
        }
        (B::Mul, Value::List(l), n) | (B::Mul, n, Value::List(l)) if n.as_number().is_some() => {
            let Some(Number::Int(k)) = n.as_number() else {
                return Err(unsupported(op, a, b));
            };
            return Ok(Value::list(repeat(l, k)?));
        }
        (B::Mul, Value::Tuple(l), n) | (B::Mul, n, Value::Tuple(l)) if n.as_number().is_some() => {
            let Some(Number::Int(k)) = n.as_number() else {
                return Err(unsupported(op, a, b));
            };
            return Ok(Value::Tuple(Rc::new(repeat(l, k)?)));
        }
        (B::Mod, Value::Str(fmt), args) => {
            return percent_format(fmt, args).map(|s| Value::str(&s));
        }
        _ => {}
    }
    let (Some(x), Some(y)) = (a.as_number(), b.as_number()) else {
        return Err(unsupported(op, a, b));
    };
    let overflow = || EvalError::new(OVERFLOW);
    match (x, y) {
        (Number::Int(i), Number::Int(j)) => match op {
            B::Add => i.checked_add(j).map(Value::Int).ok_or_else(overflow),
            B::Sub => i.checked_sub(j).map(Value::Int).ok_or_else(overflow),
            B::Mul => i.checked_mul(j).map(Value::Int).ok_or_else(overflow),
            B::Div => {
                if j == 0 {
                    return fail("division by zero");
                }
                Ok(Value::Float(i as f64 / j as f64))
            }
            B::FloorDiv | B::Mod => {
                if j == 0 {
                    return fail("integer division or modulo by zero");
                }
                let q = i.checked_div_euclid(j).ok_or_else(overflow)?;
                let r = i.rem_euclid(j);
                // Python rounds the quotient down; its remainder takes the divisor's sign.
                let (q, r) = if r != 0 && j < 0 {
                    (q - 1, r + j)
                } else {
                    (q, r)
                };
                Ok(Value::Int(if op == B::FloorDiv { q } else { r }))
            }
            B::Pow => {
                if j < 0 {
                    Ok(Value::Float((i as f64).powf(j as f64)))
                } else {
                    let e = u32::try_from(j).map_err(|_| overflow())?;
                    i.checked_pow(e).map(Value::Int).ok_or_else(overflow)
                }
            }
            B::BitAnd => Ok(Value::Int(i & j)),
            B::BitOr => Ok(Value::Int(i | j)),
            B::BitXor => Ok(Value::Int(i ^ j)),
            B::Shl => {
                if j < 0 {
                    return fail("negative shift count");
                }
                let r = i.checked_shl(j.min(64) as u32).ok_or_else(overflow)?;
                if r >> j.min(63) != i {
                    return Err(overflow());
                }
                Ok(Value::Int(r))
            }
            B::Shr => {
                if j < 0 {
                    return fail("negative shift count");
                }
                Ok(Value::Int(i >> j.min(63)))
            }
        },
        _ => {
            let (p, q) = (x.to_f64(), y.to_f64());
            match op {
                B::Add => Ok(Value::Float(p + q)),
                B::Sub => Ok(Value::Float(p - q)),
                B::Mul => Ok(Value::Float(p * q)),
                B::Div => {
                    if q == 0.0 {
                        return fail("float division by zero");
                    }
                    Ok(Value::Float(p / q))
                }
                B::FloorDiv => Ok(Value::Float(float_divmod(p, q)?.0)),
                B::Mod => Ok(Value::Float(float_divmod(p, q)?.1)),
                B::Pow => {
                    if p == 0.0 && q < 0.0 {
                        return fail("0.0 cannot be raised to a negative power");
                    }
                    if p < 0.0 && q.fract() != 0.0 {
                        return fail(
                            "a negative number to a fractional power is complex (not supported)",
                        );
                    }
                    Ok(Value::Float(p.powf(q)))
                }
                _ => Err(unsupported(op, a, b)),
            }
        }
    }
}

pub fn compare(op: CompareOp, a: &Value, b: &Value) -> Result<bool> {
    let order = |want: fn(Ordering) -> bool| -> Result<bool> {
        match a.py_cmp(b) {
            Some(o) => Ok(want(o)),
            None if matches!(
                (a.as_number(), b.as_number()),
                (Some(Number::Float(_)), _) | (_, Some(Number::Float(_)))
            ) =>
            {
                Ok(false) // NaN
            }
            None => fail(format!(
                "'{}' not supported between instances of '{}' and '{}'",
                match op {
                    CompareOp::Lt => "<",
                    CompareOp::Le => "<=",
                    CompareOp::Gt => ">",
                    _ => ">=",
                },
                a.type_name(),
                b.type_name()
            )),
        }
    };
    match op {
        CompareOp::Eq => Ok(a.py_eq(b)),
        CompareOp::Ne => Ok(!a.py_eq(b)),
        CompareOp::Lt => order(|o| o == Ordering::Less),
        CompareOp::Le => order(|o| o != Ordering::Greater),
        CompareOp::Gt => order(|o| o == Ordering::Greater),
        CompareOp::Ge => order(|o| o != Ordering::Less),
        CompareOp::In | CompareOp::NotIn => {
            let found = match b {
                Value::Str(s) => match a {
                    Value::Str(needle) => s.contains(&**needle),
                    other => {
                        return fail(format!(
                            "'in <string>' requires string as left operand, not {}",
                            other.type_name()
                        ));
                    }
                },
                Value::Dict(d) => d.get(a).is_some(),
                other => iterate(other)?.iter().any(|v| v.py_eq(a)),
            };
            Ok(found == (op == CompareOp::In))
        }
        CompareOp::Is | CompareOp::IsNot => {
            let same = match (a, b) {
                (Value::None, Value::None) => true,
                (Value::Bool(x), Value::Bool(y)) => x == y,
                (Value::List(x), Value::List(y)) => Rc::ptr_eq(x, y),
                (Value::Dict(x), Value::Dict(y)) => Rc::ptr_eq(x, y),
                (Value::Str(x), Value::Str(y)) => x == y,
                (Value::Int(x), Value::Int(y)) => x == y,
                _ => false,
            };
            Ok(same == (op == CompareOp::Is))
        }
    }
}

fn round(v: &Value, ndigits: Option<&Value>) -> Result<Value> {
    let digits = match ndigits {
        None | Some(Value::None) => None,
        Some(d) => Some(as_index(d)?),
    };
    match (v.as_number(), digits) {
        (Some(Number::Int(i)), None) => Ok(Value::Int(i)),
        (Some(Number::Int(i)), Some(d)) => {
            if d >= 0 {
                return Ok(Value::Int(i));
            }
            let p = 10i64.checked_pow((-d) as u32).unwrap_or(i64::MAX);
            let r = i.rem_euclid(p);
            let down = i - r;
            let up = down + p;
            Ok(Value::Int(match (2 * r).cmp(&p) {
                Ordering::Less => down,
                Ordering::Greater => up,
                Ordering::Equal => {
                    if (down / p) % 2 == 0 {
                        down
                    } else {
                        up
                    }
                }
            }))
        }
        (Some(Number::Float(f)), None) => {
            let r = f.round_ties_even();
            float_to_int(r)
        }
        (Some(Number::Float(f)), Some(d)) => {
            if !f.is_finite() {
                return Ok(Value::Float(f));
            }
            if d > 300 {
                return Ok(Value::Float(f));
            }
            if d >= 0 {
                // Correctly rounded decimal text, as Python's round does.
                let s = format!("{f:.prec$}", prec = d as usize);
                Ok(Value::Float(s.parse().unwrap_or(f)))
            } else {
                let p = 10f64.powi((-d) as i32);
                Ok(Value::Float((f / p).round_ties_even() * p))
            }
        }
        _ => fail(format!(
            "type {} doesn't define __round__ method",
            v.type_name()
        )),
    }
}

fn method_name(v: &Value, name: &str) -> Option<&'static str> {
    const STR: &[&str] = &[
        "upper",
        "lower",
        "strip",
        "lstrip",
        "rstrip",
        "split",
        "rsplit",
        "join",
        "replace",
        "startswith",
        "endswith",
        "find",
        "rfind",
        "index",
        "count",
        "title",
        "capitalize",
        "isdigit",
        "isalpha",
        "isalnum",
        "isspace",
        "isupper",
        "islower",
        "zfill",
        "swapcase",
        "splitlines",
        "partition",
        "rpartition",
        "ljust",
        "rjust",
        "center",
    ];
    const LIST: &[&str] = &["index", "count"];
    const DICT: &[&str] = &["keys", "values", "items", "get"];
    let table = match v {
        Value::Str(_) => STR,
        Value::List(_) | Value::Tuple(_) => LIST,
        Value::Dict(_) => DICT,
        Value::Float(_) => &["is_integer"],
        _ => return None,
    };
    table.iter().copied().find(|m| *m == name)
}

fn call_method(
    recv: &Value,
    name: &'static str,
    args: Vec<Value>,
    keywords: Vec<(String, Value)>,
) -> Result<Value> {
    let n = args.len();
    let arity = |lo: usize, hi: usize| -> Result<()> {
        if n < lo || n > hi {
            fail(format!("{name}() takes {lo} to {hi} arguments ({n} given)"))
        } else {
            Ok(())
        }
    };
    let str_arg = |i: usize| -> Result<String> { expect_str(&args[i], name) };
    match recv {
        Value::Str(s) => {
            let s: &str = s;
            let chars_arg = |i: usize| -> Result<Option<String>> {
                match args.get(i) {
                    None | Some(Value::None) => Ok(None),
                    Some(v) => expect_str(v, name).map(Some),
                }
            };
            let strip = |t: &str, chars: Option<String>, left: bool, right: bool| -> String {
                let is_strip = |c: char| match &chars {
                    Some(set) => set.contains(c),
                    None => c.is_whitespace(),
                };
                let t = if left {
                    t.trim_start_matches(is_strip)
                } else {
                    t
                };
                let t = if right {
                    t.trim_end_matches(is_strip)
                } else {
                    t
                };
                t.to_string()
            };
            let v = match name {
                "upper" => Value::str(&s.to_uppercase()),
                "lower" => Value::str(&s.to_lowercase()),
                "swapcase" => Value::str(
                    &s.chars()
                        .map(|c| {
                            if c.is_uppercase() {
                                c.to_lowercase().collect::<String>()
                            } else {
                                c.to_uppercase().collect::<String>()
                            }
                        })
                        .collect::<String>(),
                ),
                "strip" => {
                    arity(0, 1)?;
                    Value::str(&strip(s, chars_arg(0)?, true, true))
                }
                "lstrip" => {
                    arity(0, 1)?;
                    Value::str(&strip(s, chars_arg(0)?, true, false))
                }
                "rstrip" => {
                    arity(0, 1)?;
                    Value::str(&strip(s, chars_arg(0)?, false, true))
                }
                "split" | "rsplit" => {
                    arity(0, 2)?;
                    let kw = |k: &str| {
                        keywords
                            .iter()
                            .find(|(n, _)| n == k)
                            .map(|(_, v)| v.clone())
                    };
                    let sep = match args.first().cloned().or_else(|| kw("sep")) {
                        None | Some(Value::None) => None,
                        Some(v) => Some(expect_str(&v, name)?),
                    };
                    let maxsplit = match args.get(1).cloned().or_else(|| kw("maxsplit")) {
                        None => -1,
                        Some(v) => as_index(&v)?,
                    };
                    let parts = split(s, sep.as_deref(), maxsplit, name == "rsplit")?;
                    Value::list(parts.into_iter().map(|p| Value::str(&p)).collect())
                }
                "splitlines" => Value::list(s.lines().map(Value::str).collect()),
                "join" => {
                    arity(1, 1)?;
                    let mut out = String::new();
                    for (i, item) in iterate(&args[0])?.iter().enumerate() {
                        if i > 0 {
                            out.push_str(s);
                        }
                        match item {
                            Value::Str(t) => out.push_str(t),
                            other => {
                                return fail(format!(
                                    "sequence item {i}: expected str instance, {} found",
                                    other.type_name()
                                ));
                            }
                        }
                    }
                    Value::str(&out)
                }
                "replace" => {
                    arity(2, 3)?;
                    let (from, to) = (str_arg(0)?, str_arg(1)?);
                    let count = args.get(2).map(as_index).transpose()?.unwrap_or(-1);
                    if count < 0 {
                        Value::str(&s.replace(&from, &to))
                    } else {
                        Value::str(&s.replacen(&from, &to, count as usize))
                    }
                }
                "startswith" | "endswith" => {
                    arity(1, 1)?;
                    let options = match &args[0] {
                        Value::Tuple(items) => items
                            .iter()
                            .map(|v| expect_str(v, name))
                            .collect::<Result<Vec<_>>>()?,
                        v => vec![expect_str(v, name)?],
                    };
                    Value::Bool(options.iter().any(|o| {
                        if name == "startswith" {
                            s.starts_with(o.as_str())
                        } else {
                            s.ends_with(o.as_str())
                        }
                    }))
                }
                "find" | "rfind" | "index" => {
                    arity(1, 1)?;
                    let needle = str_arg(0)?;
                    let at = if name == "rfind" {
                        s.rfind(&needle)
                    } else {
                        s.find(&needle)
                    };
                    match at {
                        Some(b) => Value::Int(s[..b].chars().count() as i64),
                        None if name == "index" => return fail("substring not found"),
                        None => Value::Int(-1),
                    }
                }
                "count" => {
                    arity(1, 1)?;
                    let needle = str_arg(0)?;
                    Value::Int(if needle.is_empty() {
                        s.chars().count() as i64 + 1
                    } else {
                        s.matches(&needle).count() as i64
                    })
                }
                "title" | "capitalize" => {
                    let mut out = String::new();
                    let mut start = true;
                    for c in s.chars() {
                        if start {
                            out.extend(c.to_uppercase());
                        } else {
                            out.extend(c.to_lowercase());
                        }
                        start = if name == "title" {
                            !c.is_alphabetic()
                        } else {
                            false
                        };
                    }
                    Value::str(&out)
                }
                "isdigit" => Value::Bool(!s.is_empty() && s.chars().all(|c| c.is_ascii_digit())),
                "isalpha" => Value::Bool(!s.is_empty() && s.chars().all(char::is_alphabetic)),
                "isalnum" => Value::Bool(!s.is_empty() && s.chars().all(char::is_alphanumeric)),
                "isspace" => Value::Bool(!s.is_empty() && s.chars().all(char::is_whitespace)),
                "isupper" => Value::Bool(
                    s.chars().any(char::is_alphabetic) && !s.chars().any(char::is_lowercase),
                ),
                "islower" => Value::Bool(
                    s.chars().any(char::is_alphabetic) && !s.chars().any(char::is_uppercase),
                ),
                "zfill" | "ljust" | "rjust" | "center" => {
                    arity(1, 2)?;
                    let width = as_index(&args[0])?.max(0) as usize;
                    let fill = match args.get(1) {
                        Some(v) => expect_str(v, name)?.chars().next().unwrap_or(' '),
                        None if name == "zfill" => '0',
                        None => ' ',
                    };
                    let len = s.chars().count();
                    let pad = width.saturating_sub(len);
                    let fills = |k: usize| std::iter::repeat_n(fill, k).collect::<String>();
                    Value::str(&match name {
                        "zfill" => {
                            let (sign, rest) = match s.strip_prefix(['+', '-']) {
                                Some(rest) => (&s[..1], rest),
                                None => ("", s),
                            };
                            format!("{sign}{}{rest}", fills(pad))
                        }
                        "ljust" => format!("{s}{}", fills(pad)),
                        "rjust" => format!("{}{s}", fills(pad)),
                        _ => {
                            let left = pad / 2 + (pad & width & 1);
                            format!("{}{s}{}", fills(left), fills(pad - left))
                        }
                    })
                }
                "partition" | "rpartition" => {
                    arity(1, 1)?;
                    let sep = str_arg(0)?;
                    let at = if name == "partition" {
                        s.find(&sep)
                    } else {
                        s.rfind(&sep)
                    };
                    let parts = match at {
                        Some(i) => [&s[..i], &sep[..], &s[i + sep.len()..]],
                        None if name == "partition" => [s, "", ""],
                        None => ["", "", s],
                    };
                    Value::Tuple(Rc::new(parts.iter().map(|p| Value::str(p)).collect()))
                }
                _ => return fail(format!("'str' object has no attribute '{name}'")),
            };
            Ok(v)
        }
        Value::List(items) | Value::Tuple(items) => {
            arity(1, 1)?;
            match name {
                "index" => items
                    .iter()
                    .position(|v| v.py_eq(&args[0]))
                    .map(|i| Value::Int(i as i64))
                    .ok_or_else(|| EvalError::new(format!("{} is not in list", args[0].repr()))),
                _ => Ok(Value::Int(
                    items.iter().filter(|v| v.py_eq(&args[0])).count() as i64,
                )),
            }
        }
        Value::Dict(d) => match name {
            "keys" => Ok(Value::list(
                d.items.iter().map(|(k, _)| k.clone()).collect(),
            )),
            "values" => Ok(Value::list(
                d.items.iter().map(|(_, v)| v.clone()).collect(),
            )),
            "items" => Ok(Value::list(
                d.items
                    .iter()
                    .map(|(k, v)| Value::Tuple(Rc::new(vec![k.clone(), v.clone()])))
                    .collect(),
            )),
            _ => {
                arity(1, 2)?;
                Ok(d.get(&args[0])
                    .cloned()
                    .unwrap_or_else(|| args.get(1).cloned().unwrap_or(Value::None)))
            }
        },
        Value::Float(f) => Ok(Value::Bool(f.is_finite() && f.fract() == 0.0)),
        other => fail(format!(
            "'{}' object has no attribute '{name}'",
            other.type_name()
        )),
    }
}

/// `str.split` / `str.rsplit`.
fn split(s: &str, sep: Option<&str>, maxsplit: i64, from_right: bool) -> Result<Vec<String>> {
    let limit = if maxsplit < 0 {
        usize::MAX
    } else {
        maxsplit as usize
    };
    match sep {
        Some("") => fail("empty separator"),
        Some(sep) => {
            let mut parts: Vec<String> = if from_right {
                let mut v: Vec<String> = s
                    .rsplitn(limit.saturating_add(1), sep)
                    .map(String::from)
                    .collect();
                v.reverse();
                v
            } else {
                s.splitn(limit.saturating_add(1), sep)
                    .map(String::from)
                    .collect()
            };
            if parts.is_empty() {
                parts.push(String::new());
            }
            Ok(parts)
        }
        None => {
            // Runs of white space separate; leading and trailing are dropped.
            let words: Vec<&str> = s.split_whitespace().collect();
            if words.len() <= limit.saturating_add(1) {
                return Ok(words.into_iter().map(String::from).collect());
            }
            if from_right {
                let keep = words.len() - limit;
                let head_end = {
                    // Position of the start of word `keep` counted in the text.
                    let mut count = 0;
                    let mut pos = s.len();
                    for (i, _) in s.match_indices(|c: char| !c.is_whitespace()) {
                        let starts_word = i == 0 || s[..i].ends_with(char::is_whitespace);
                        if starts_word {
                            if count == keep {
                                pos = i;
                                break;
                            }
                            count += 1;
                        }
                    }
                    pos
                };
                let mut out = vec![s[..head_end].trim().to_string()];
                out.extend(words[keep..].iter().map(|w| w.to_string()));
                Ok(out)
            } else {
                let mut out: Vec<String> = words[..limit].iter().map(|w| w.to_string()).collect();
                let mut rest = s.trim_start();
                for _ in 0..limit {
                    let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
                    rest = rest[end..].trim_start();
                }
                out.push(rest.to_string());
                Ok(out)
            }
        }
    }
}

/// printf-style `%` formatting of strings (`'%.3f' % x`).
fn percent_format(fmt: &str, args: &Value) -> Result<String> {
    let mut values: Vec<Value> = match args {
        Value::Tuple(items) => items.as_ref().clone(),
        other => vec![other.clone()],
    };
    let dict = match args {
        Value::Dict(d) => Some(d.clone()),
        _ => None,
    };
    values.reverse();
    let mut out = String::new();
    let mut chars = fmt.chars().peekable();
    let mut used_all = true;
    while let Some(c) = chars.next() {
        if c != '%' {
            out.push(c);
            continue;
        }
        let mut key: Option<String> = None;
        if chars.peek() == Some(&'(') {
            chars.next();
            let mut k = String::new();
            for ch in chars.by_ref() {
                if ch == ')' {
                    break;
                }
                k.push(ch);
            }
            key = Some(k);
        }
        let mut flags = String::new();
        while let Some(&f) = chars.peek() {
            if "-+ #0".contains(f) {
                flags.push(f);
                chars.next();
            } else {
                break;
            }
        }
        let take_number = |chars: &mut std::iter::Peekable<std::str::Chars<'_>>,
                           values: &mut Vec<Value>|
         -> Result<Option<usize>> {
            if chars.peek() == Some(&'*') {
                chars.next();
                let v = values
                    .pop()
                    .ok_or_else(|| EvalError::new("not enough arguments for format string"))?;
                return Ok(Some(as_index(&v)?.max(0) as usize));
            }
            let mut digits = String::new();
            while let Some(&d) = chars.peek() {
                if d.is_ascii_digit() {
                    digits.push(d);
                    chars.next();
                } else {
                    break;
                }
            }
            Ok(digits.parse().ok())
        };
        let width = take_number(&mut chars, &mut values)?;
        let precision = if chars.peek() == Some(&'.') {
            chars.next();
            Some(take_number(&mut chars, &mut values)?.unwrap_or(0))
        } else {
            None
        };
        while matches!(chars.peek(), Some('h' | 'l' | 'L')) {
            chars.next();
        }
        let Some(conv) = chars.next() else {
            return fail("incomplete format");
        };
        if conv == '%' {
            out.push('%');
            continue;
        }
        let value = match (&key, &dict) {
            (Some(k), Some(d)) => d
                .get_str(k)
                .cloned()
                .ok_or_else(|| EvalError::new(format!("KeyError: '{k}'")))?,
            (Some(_), None) => return fail("format requires a mapping"),
            (None, _) => {
                if dict.is_some() {
                    used_all = true;
                    args.clone()
                } else {
                    values
                        .pop()
                        .ok_or_else(|| EvalError::new("not enough arguments for format string"))?
                }
            }
        };
        let body = format_one(conv, &value, &flags, precision)?;
        let width = width.unwrap_or(0);
        let len = body.chars().count();
        if len >= width {
            out.push_str(&body);
        } else if flags.contains('-') {
            out.push_str(&body);
            out.push_str(&" ".repeat(width - len));
        } else if flags.contains('0') && "diouxXeEfFgG".contains(conv) {
            let (sign, digits) = match body.strip_prefix(['-', '+', ' ']) {
                Some(rest) => (&body[..1], rest),
                None => ("", body.as_str()),
            };
            out.push_str(sign);
            out.push_str(&"0".repeat(width - len));
            out.push_str(digits);
        } else {
            out.push_str(&" ".repeat(width - len));
            out.push_str(&body);
        }
    }
    if dict.is_none() && !values.is_empty() {
        used_all = false;
    }
    if !used_all {
        return fail("not all arguments converted during string formatting");
    }
    Ok(out)
}

fn format_one(conv: char, v: &Value, flags: &str, precision: Option<usize>) -> Result<String> {
    let sign = |negative: bool| {
        if negative {
            "-"
        } else if flags.contains('+') {
            "+"
        } else if flags.contains(' ') {
            " "
        } else {
            ""
        }
    };
    let number = || -> Result<Number> {
        v.as_number().ok_or_else(|| {
            EvalError::new(format!(
                "%{conv} format: a real number is required, not {}",
                v.type_name()
            ))
        })
    };
    Ok(match conv {
        's' => {
            let s = v.to_py_str();
            match precision {
                Some(p) => s.chars().take(p).collect(),
                None => s,
            }
        }
        'r' | 'a' => v.repr(),
        'd' | 'i' | 'u' => {
            let i = match number()? {
                Number::Int(i) => i,
                Number::Float(f) => match float_to_int(f.trunc())? {
                    Value::Int(i) => i,
                    _ => 0,
                },
            };
            format!("{}{}", sign(i < 0), i.unsigned_abs())
        }
        'x' | 'X' | 'o' => {
            let Number::Int(i) = number()? else {
                return fail(format!("%{conv} format: an integer is required, not float"));
            };
            let digits = match conv {
                'x' => format!("{:x}", i.unsigned_abs()),
                'X' => format!("{:X}", i.unsigned_abs()),
                _ => format!("{:o}", i.unsigned_abs()),
            };
            let prefix = if flags.contains('#') {
                match conv {
                    'x' => "0x",
                    'X' => "0X",
                    _ => "0o",
                }
            } else {
                ""
            };
            format!("{}{prefix}{digits}", sign(i < 0))
        }
        'c' => match v {
            Value::Str(s) if s.chars().count() == 1 => s.to_string(),
            other => {
                let i = as_index(other)?;
                u32::try_from(i)
                    .ok()
                    .and_then(char::from_u32)
                    .map(String::from)
                    .ok_or_else(|| EvalError::new("%c arg not in range(0x110000)"))?
            }
        },
        'f' | 'F' | 'e' | 'E' | 'g' | 'G' => {
            let f = number()?.to_f64();
            let p = precision.unwrap_or(6);
            let body = if !f.is_finite() {
                let s = if f.is_nan() { "nan" } else { "inf" };
                if conv.is_ascii_uppercase() {
                    s.to_uppercase()
                } else {
                    s.to_string()
                }
            } else {
                match conv {
                    'f' | 'F' => format!("{:.p$}", f.abs()),
                    'e' | 'E' => exp_format(f.abs(), p, conv == 'E'),
                    _ => general_format(f.abs(), p, conv == 'G', flags.contains('#')),
                }
            };
            format!("{}{body}", sign(f.is_sign_negative() && !f.is_nan()))
        }
        other => return fail(format!("unsupported format character '{other}'")),
    })
}

/// `%e`: `d.dddddde+XX` with at least two exponent digits.
fn exp_format(f: f64, precision: usize, upper: bool) -> String {
    let s = format!("{f:.precision$e}");
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let e: i32 = e.parse().unwrap_or(0);
    let out = format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs());
    if upper { out.to_uppercase() } else { out }
}

/// `%g`: `%e` when the exponent is below -4 or at least the precision,
/// else `%f`; trailing zeros removed unless `#`.
fn general_format(f: f64, precision: usize, upper: bool, alternate: bool) -> String {
    let p = precision.max(1);
    if f == 0.0 {
        return if alternate {
            format!("{:.prec$}", 0.0, prec = p - 1)
        } else {
            "0".into()
        };
    }
    let sci = format!("{f:.prec$e}", prec = p - 1);
    let exp: i32 = sci
        .split_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    let trim = |s: String| -> String {
        if alternate || !s.contains('.') {
            s
        } else {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        }
    };
    if exp < -4 || exp >= p as i32 {
        let s = exp_format(f, p - 1, upper);
        let (m, e) = s.split_once(['e', 'E']).unwrap_or((&s, ""));
        let m = trim(m.to_string());
        format!("{m}{}{e}", if upper { 'E' } else { 'e' })
    } else {
        let decimals = (p as i32 - 1 - exp).max(0) as usize;
        trim(format!("{f:.decimals$}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xacro::expr::parse;

    struct NoEnv;

    impl Env for NoEnv {
        fn lookup(&mut self, name: &str) -> Result<Value> {
            global(name).ok_or_else(|| EvalError::new(format!("name '{name}' is not defined")))
        }
        fn scope_lookup(
            &mut self,
            _: &crate::xacro::expand::ScopeRef,
            name: &str,
        ) -> Result<Value> {
            self.lookup(name)
        }
        fn load_yaml(&mut self, _: &str) -> Result<Value> {
            fail("no files here")
        }
        fn arg(&mut self, name: &str) -> Result<Value> {
            fail(format!("no arg {name}"))
        }
        fn abs_filename(&mut self, path: &str) -> String {
            path.to_string()
        }
        fn message(&mut self, _: &str, _: &str) {}
        fn extension(&mut self, _: Builtin, _: &[Value]) -> Result<Value> {
            fail("no extensions here")
        }
    }

    fn run(text: &str) -> String {
        let e = parse(text).unwrap_or_else(|e| panic!("{text}: {e}"));
        let mut env = NoEnv;
        match Evaluator::new(&mut env).eval(&e) {
            Ok(v) => v.to_py_str(),
            Err(e) => format!("error: {}", e.message),
        }
    }

    /// Each line: the expression and what Python xacro 2.1.1 writes for it
    /// (checked with `xacro` from PyPI on this machine).
    #[test]
    fn expressions_evaluate_as_python_xacro_does() {
        for (text, expected) in [
            (
                "'%.3f %s %d %5.2f|%-4d|%r' % (1.23456, 'a', 3.9, 2, 7, 'x')",
                "1.235 a 3  2.00|7   |'x'",
            ),
            ("7 // -2", "-4"),
            ("-7 % 3", "2"),
            ("7.5 // 2", "3.0"),
            ("-7.5 % 2", "0.5"),
            ("2**0.5", "1.4142135623730951"),
            ("10/4", "2.5"),
            ("round(0.5)", "0"),
            ("round(1.5)", "2"),
            ("round(-2.5)", "-2"),
            ("round(2.5, 0)", "2.0"),
            ("round(2.675, 2)", "2.67"),
            ("int(-2.7)", "-2"),
            ("int('  12 ')", "12"),
            ("float('1e3')", "1000.0"),
            ("str(1e100)", "1e+100"),
            ("'%g' % 1e-5", "1e-05"),
            (
                "'%g %g %G' % (123456789.0, 0.0001, 1e20)",
                "1.23457e+08 0.0001 1E+20",
            ),
            ("'%e' % 12345.678", "1.234568e+04"),
            ("'%x %o %05d %+d' % (255, 8, 42, 5)", "ff 10 00042 +5"),
            ("'%s' % [1,2]", "[1, 2]"),
            ("max([1,3,2])", "3"),
            ("max(1, 2.0)", "2.0"),
            ("min('b','a')", "a"),
            ("sorted([3,1,2], reverse=True)", "[3, 2, 1]"),
            ("list(map(str, [1,2]))", "['1', '2']"),
            ("'a,b'.split(',')", "['a', 'b']"),
            ("' x '.strip()", "x"),
            ("'abc'[::-1]", "cba"),
            ("[1,2,3][-1]", "3"),
            ("'abc'[1:]", "bc"),
            ("3 in [1,2,3]", "True"),
            ("'x' in 'xyz'", "True"),
            ("not 0", "True"),
            ("1 and 2", "2"),
            ("0 or 'z'", "z"),
            ("1 < 2 < 3", "True"),
            ("True + 1", "2"),
            ("2 * 'ab'", "abab"),
            ("[1] * 3", "[1, 1, 1]"),
            ("[1] + [2]", "[1, 2]"),
            ("abs(-1)", "error: name 'abs' is not defined"),
            ("math.pi", "3.141592653589793"),
            ("pi/2", "1.5707963267948966"),
            ("e", "2.718281828459045"),
            ("math.floor(-2.5)", "-3"),
            ("math.ceil(2.1)", "3"),
            ("radians(180)", "3.141592653589793"),
            ("degrees(pi)", "180.0"),
            ("math.log(8, 2)", "3.0"),
            ("math.pow(2, 3)", "8.0"),
            ("math.fmod(-7, 3)", "-1.0"),
            ("math.factorial(5)", "120"),
            ("math.hypot(3,4)", "5.0"),
            ("math.isclose(1, 1.0000000001)", "True"),
            ("math.trunc(-2.5)", "-2"),
            ("float('nan')", "nan"),
            ("-0.0", "-0.0"),
            ("1e308*10", "inf"),
            ("int(True)", "1"),
            ("bool('')", "False"),
            ("str(None)", "None"),
            ("python.sum([1,2.5])", "3.5"),
            ("python.abs(-3)", "3"),
            ("list(python.zip([1,2],[3,4]))", "[(1, 3), (2, 4)]"),
            ("list(python.enumerate('ab'))", "[(0, 'a'), (1, 'b')]"),
            ("list(python.reversed([1,2]))", "[2, 1]"),
            ("python.any([0,1])", "True"),
            ("python.tuple([1])", "(1,)"),
            ("range(1,10,3)", "range(1, 10, 3)"),
            ("list(range(3))", "[0, 1, 2]"),
            ("dict(a=1)", "{'a': 1}"),
            ("list('ab')", "['a', 'b']"),
            ("xacro.tokenize('a b,c;d')", "['a', 'b', 'c', 'd']"),
            ("python.ord('a')", "97"),
            ("(1,2) + (3,)", "(1, 2, 3)"),
            ("'x'.upper()", "X"),
            ("'%%'%()", "%"),
            ("'%s'%1.0", "1.0"),
            ("'%d'%2.5", "2"),
            ("str(0.1+0.2)", "0.30000000000000004"),
            ("1 if 0 else 2", "2"),
            ("None", "None"),
            ("1==1.0", "True"),
            ("[x*2 for x in range(3)]", "[0, 2, 4]"),
            ("python.sum(x for x in [1,2])", "3"),
            ("sum(x for x in [1,2])", "error: name 'sum' is not defined"),
            ("repr('a')", "error: name 'repr' is not defined"),
            ("-2**62", "-4611686018427387904"),
            ("'xyz'.split(' ')[0]", "xyz"),
            ("'0 0 1'.split()", "['0', '0', '1']"),
            ("1/0", "error: division by zero"),
            ("[1][5]", "error: list index out of range"),
            (
                "1 + 'a'",
                "error: unsupported operand type(s) for +: 'int' and 'str'",
            ),
        ] {
            assert_eq!(run(text), expected, "{text}");
        }
    }
}
