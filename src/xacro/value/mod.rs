//! Python values as xacro's expressions see them.
//!
//! Owns the value type, truth, equality and ordering, and iteration; how
//! values print (`repr`) and how text reads as numbers (`parse`) are its
//! children, the closed list of builtin functions is `builtin`. Operators
//! and the functions' behaviour are in `eval`; this layer names nothing
//! above it (an include namespace is an opaque [`Namespace`]).

mod builtin;
mod parse;
mod repr;

use std::any::Any;
use std::cmp::Ordering;
use std::rc::Rc;

pub use builtin::{Builtin, Space};
pub use parse::{eval_literal, parse_py_float, parse_py_int};
pub use repr::float_repr;

/// A Python value. Containers are shared (`Rc`): xacro never mutates a value
/// once made, so sharing is copying.
#[derive(Clone, Debug)]
pub enum Value {
    None,
    Bool(bool),
    /// Python's int, within i64 (beyond it, arithmetic is an error).
    Int(i64),
    Float(f64),
    Str(Rc<str>),
    List(Rc<Vec<Value>>),
    Tuple(Rc<Vec<Value>>),
    Dict(Rc<Dict>),
    /// `range(start, stop, step)`.
    Range(i64, i64, i64),
    /// A builtin function (`len`, `math.sin`, `xacro.load_yaml`, ...).
    Builtin(Builtin),
    /// A method bound to its receiver: `'a b'.split`.
    Method(Rc<(Value, &'static str)>),
    /// The namespaces xacro exposes: `math`, `python`, `xacro`.
    Module(Module),
    /// A namespace made by `<xacro:include ns="...">`: its properties by
    /// attribute (`ns.prop`).
    Scope(Namespace),
}

/// A namespace of names xacro defines (`math.pi`, `python.len`,
/// `xacro.load_yaml`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Module {
    Math,
    Python,
    Xacro,
}

impl Module {
    /// The name a program writes for it.
    pub fn name(self) -> &'static str {
        match self {
            Module::Math => "math",
            Module::Python => "python",
            Module::Xacro => "xacro",
        }
    }
}

/// An include namespace's table, opaque here: the expander that made it is
/// the only one that looks inside (`Namespace::table`), so values need not
/// know what a scope is.
#[derive(Clone)]
pub struct Namespace(Rc<dyn Any>);

impl Namespace {
    /// Wraps a table, shared with whoever else holds it.
    pub fn new<T: Any>(table: Rc<T>) -> Self {
        Self(table)
    }

    /// The table, when it is a `T` (the expander's scope type).
    pub fn table<T: Any>(&self) -> Option<Rc<T>> {
        self.0.clone().downcast().ok()
    }
}

impl std::fmt::Debug for Namespace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Namespace(..)")
    }
}

/// A Python dict: insertion-ordered pairs. `dotted` dicts (YAML documents)
/// also answer attribute access by key, as xacro's YamlDictWrapper does.
#[derive(Debug, Default)]
pub struct Dict {
    pub items: Vec<(Value, Value)>,
    pub dotted: bool,
    /// For a mapping of a YAML file: where its scalar values are written.
    pub origin: Option<Rc<YamlOrigin>>,
}

/// Where the scalar values of one YAML mapping are written: its file (an
/// expansion file id, set by the loader) and, per key, the value's byte
/// range and whether a unit tag converted it (then it is computed, not
/// written as used).
#[derive(Debug, Default)]
pub struct YamlOrigin {
    pub file: u32,
    pub values: Vec<(String, std::ops::Range<u32>, bool)>,
}

impl YamlOrigin {
    /// The written value of key `key`, and whether a unit tag converted it.
    pub fn value(&self, key: &str) -> Option<(std::ops::Range<u32>, bool)> {
        self.values
            .iter()
            .rev()
            .find(|(k, _, _)| k == key)
            .map(|(_, span, tagged)| (span.clone(), *tagged))
    }
}

impl Dict {
    /// The value at `key` (Python equality).
    pub fn get(&self, key: &Value) -> Option<&Value> {
        self.items
            .iter()
            .find(|(k, _)| k.py_eq(key))
            .map(|(_, v)| v)
    }

    /// The value at the str key `key`.
    pub fn get_str(&self, key: &str) -> Option<&Value> {
        self.items
            .iter()
            .find(|(k, _)| matches!(k, Value::Str(s) if &**s == key))
            .map(|(_, v)| v)
    }

    /// Sets `key`, keeping the position of an existing key.
    pub fn insert(&mut self, key: Value, value: Value) {
        match self.items.iter_mut().find(|(k, _)| k.py_eq(&key)) {
            Some(slot) => slot.1 = value,
            None => self.items.push((key, value)),
        }
    }
}

impl Value {
    /// A str value.
    pub fn str(s: &str) -> Self {
        Value::Str(Rc::from(s))
    }

    /// A list value.
    pub fn list(items: Vec<Value>) -> Self {
        Value::List(Rc::new(items))
    }

    /// Python's `type(v).__name__`, as messages name it.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::None => "NoneType",
            Value::Bool(_) => "bool",
            Value::Int(_) => "int",
            Value::Float(_) => "float",
            Value::Str(_) => "str",
            Value::List(_) => "list",
            Value::Tuple(_) => "tuple",
            Value::Dict(_) => "dict",
            Value::Range(..) => "range",
            Value::Builtin(_) => "builtin_function_or_method",
            Value::Method(_) => "builtin_function_or_method",
            Value::Module(_) | Value::Scope(_) => "module",
        }
    }

    /// Python's truth value.
    pub fn truthy(&self) -> bool {
        match self {
            Value::None => false,
            Value::Bool(b) => *b,
            Value::Int(i) => *i != 0,
            Value::Float(f) => *f != 0.0,
            Value::Str(s) => !s.is_empty(),
            Value::List(l) | Value::Tuple(l) => !l.is_empty(),
            Value::Dict(d) => !d.items.is_empty(),
            Value::Range(start, stop, step) => range_len(*start, *stop, *step) > 0,
            _ => true,
        }
    }

    /// The number, for arithmetic (bool counts as int, as in Python).
    pub fn as_number(&self) -> Option<Number> {
        match self {
            Value::Bool(b) => Some(Number::Int(i64::from(*b))),
            Value::Int(i) => Some(Number::Int(*i)),
            Value::Float(f) => Some(Number::Float(*f)),
            _ => None,
        }
    }

    /// Python's `==`.
    pub fn py_eq(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::None, Value::None) => true,
            (Value::Str(a), Value::Str(b)) => a == b,
            (Value::List(a), Value::List(b)) | (Value::Tuple(a), Value::Tuple(b)) => {
                a.len() == b.len() && a.iter().zip(b.iter()).all(|(x, y)| x.py_eq(y))
            }
            (Value::Dict(a), Value::Dict(b)) => {
                a.items.len() == b.items.len()
                    && a.items
                        .iter()
                        .all(|(k, v)| b.get(k).is_some_and(|w| v.py_eq(w)))
            }
            (Value::Range(a, b, c), Value::Range(d, e, f)) => (a, b, c) == (d, e, f),
            (Value::Module(a), Value::Module(b)) => a == b,
            (Value::Builtin(a), Value::Builtin(b)) => a == b,
            _ => match (self.as_number(), other.as_number()) {
                (Some(a), Some(b)) => a.cmp_num(b) == Some(Ordering::Equal),
                _ => false,
            },
        }
    }

    /// Python's ordering (`<`), or None where Python raises TypeError.
    pub fn py_cmp(&self, other: &Value) -> Option<Ordering> {
        match (self, other) {
            (Value::Str(a), Value::Str(b)) => Some(a.cmp(b)),
            (Value::List(a), Value::List(b)) | (Value::Tuple(a), Value::Tuple(b)) => {
                for (x, y) in a.iter().zip(b.iter()) {
                    if !x.py_eq(y) {
                        return x.py_cmp(y);
                    }
                }
                Some(a.len().cmp(&b.len()))
            }
            _ => self.as_number()?.cmp_num(other.as_number()?),
        }
    }

    /// The items of an iterable (list, tuple, str, dict keys, range).
    pub fn iterate(&self) -> Option<Vec<Value>> {
        Some(match self {
            Value::List(l) | Value::Tuple(l) => l.as_ref().clone(),
            Value::Str(s) => s
                .chars()
                .map(|c| Value::str(c.encode_utf8(&mut [0; 4])))
                .collect(),
            Value::Dict(d) => d.items.iter().map(|(k, _)| k.clone()).collect(),
            Value::Range(start, stop, step) => {
                let n = range_len(*start, *stop, *step);
                (0..n).map(|i| Value::Int(start + i * step)).collect()
            }
            _ => return None,
        })
    }
}

/// The number of items of `range(start, stop, step)` (`step != 0`).
pub fn range_len(start: i64, stop: i64, step: i64) -> i64 {
    if step > 0 && start < stop {
        (stop - start - 1) / step + 1
    } else if step < 0 && start > stop {
        (start - stop - 1) / (-step) + 1
    } else {
        0
    }
}

/// An int or a float, for arithmetic.
#[derive(Clone, Copy, Debug)]
pub enum Number {
    Int(i64),
    Float(f64),
}

impl Number {
    /// The number as a float.
    pub fn to_f64(self) -> f64 {
        match self {
            Number::Int(i) => i as f64,
            Number::Float(f) => f,
        }
    }

    /// Exact comparison across int and float, as Python compares them.
    pub fn cmp_num(self, other: Number) -> Option<Ordering> {
        match (self, other) {
            (Number::Int(a), Number::Int(b)) => Some(a.cmp(&b)),
            (Number::Int(a), Number::Float(b)) => cmp_int_float(a, b),
            (Number::Float(a), Number::Int(b)) => cmp_int_float(b, a).map(Ordering::reverse),
            (Number::Float(a), Number::Float(b)) => a.partial_cmp(&b),
        }
    }
}

fn cmp_int_float(i: i64, f: f64) -> Option<Ordering> {
    if f.is_nan() {
        return None;
    }
    // Every i64 within 2^53 is exact as f64; beyond, compare via i128.
    if i.unsigned_abs() < (1u64 << 53) {
        return (i as f64).partial_cmp(&f);
    }
    if f.is_infinite() {
        return Some(if f > 0.0 {
            Ordering::Less
        } else {
            Ordering::Greater
        });
    }
    let t = f.trunc();
    match (i as i128).cmp(&(t as i128)) {
        Ordering::Equal => 0.0f64.partial_cmp(&(f - t)),
        o => Some(o),
    }
}
