//! Python values as xacro's expressions see them, and how Python prints
//! them (`str` and `repr`).
//!
//! Owns the value type, truth, equality and ordering, and the exact text
//! Python 3 gives for numbers (shortest round-trip floats, `1e-05`,
//! `True`), strings and containers, and the conversions `int()`, `float()`
//! and xacro's literal reading apply to text. Operators and functions are in
//! `eval`.

use std::cmp::Ordering;
use std::fmt::Write;
use std::rc::Rc;

use super::eval::Builtin;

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
    Scope(super::expand::ScopeRef),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Module {
    Math,
    Python,
    Xacro,
}

/// A Python dict: insertion-ordered pairs. `dotted` dicts (YAML documents)
/// also answer attribute access by key, as xacro's YamlDictWrapper does.
#[derive(Debug, Default)]
pub struct Dict {
    pub items: Vec<(Value, Value)>,
    pub dotted: bool,
}

impl Dict {
    pub fn get(&self, key: &Value) -> Option<&Value> {
        self.items
            .iter()
            .find(|(k, _)| k.py_eq(key))
            .map(|(_, v)| v)
    }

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
    pub fn str(s: &str) -> Self {
        Value::Str(Rc::from(s))
    }

    pub fn list(items: Vec<Value>) -> Self {
        Value::List(Rc::new(items))
    }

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

    /// Python's `str()`.
    pub fn to_py_str(&self) -> String {
        match self {
            Value::Str(s) => s.to_string(),
            other => other.repr(),
        }
    }

    /// Python's `repr()`.
    pub fn repr(&self) -> String {
        let mut out = String::new();
        self.write_repr(&mut out);
        out
    }

    fn write_repr(&self, out: &mut String) {
        match self {
            Value::None => out.push_str("None"),
            Value::Bool(true) => out.push_str("True"),
            Value::Bool(false) => out.push_str("False"),
            Value::Int(i) => {
                let _ = write!(out, "{i}");
            }
            Value::Float(f) => out.push_str(&float_repr(*f)),
            Value::Str(s) => out.push_str(&str_repr(s)),
            Value::List(items) => {
                out.push('[');
                for (i, v) in items.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    v.write_repr(out);
                }
                out.push(']');
            }
            Value::Tuple(items) => {
                out.push('(');
                for (i, v) in items.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    v.write_repr(out);
                }
                if items.len() == 1 {
                    out.push(',');
                }
                out.push(')');
            }
            Value::Dict(d) => {
                out.push('{');
                for (i, (k, v)) in d.items.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    k.write_repr(out);
                    out.push_str(": ");
                    v.write_repr(out);
                }
                out.push('}');
            }
            Value::Range(start, stop, step) => {
                if *step == 1 {
                    let _ = write!(out, "range({start}, {stop})");
                } else {
                    let _ = write!(out, "range({start}, {stop}, {step})");
                }
            }
            Value::Builtin(b) => {
                let _ = write!(out, "<built-in function {}>", b.name());
            }
            Value::Method(m) => {
                let _ = write!(
                    out,
                    "<built-in method {} of {} object>",
                    m.1,
                    m.0.type_name()
                );
            }
            Value::Module(m) => {
                let _ = write!(
                    out,
                    "<module '{}'>",
                    match m {
                        Module::Math => "math",
                        Module::Python => "python",
                        Module::Xacro => "xacro",
                    }
                );
            }
            Value::Scope(_) => out.push_str("<namespace>"),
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

/// Python's `repr(float)`: the shortest digits that read back to the same
/// double, in fixed notation when the decimal exponent is in -4..16, else
/// as `1e-05` / `1.5e+16`; integral values keep `.0`.
pub fn float_repr(v: f64) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.into();
    }
    if v == 0.0 {
        return if v.is_sign_negative() { "-0.0" } else { "0.0" }.into();
    }
    // Rust's `{:e}` gives the shortest round-trip digits: d.ddd e exp.
    let sci = format!("{:e}", v.abs());
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    let sign = if v < 0.0 { "-" } else { "" };
    // Python's decpt: the position of the decimal point after the first digit.
    let decpt = exp + 1;
    if !(-4 < decpt && decpt <= 16) {
        let mut m = digits[..1].to_string();
        if digits.len() > 1 {
            m.push('.');
            m.push_str(&digits[1..]);
        }
        let esign = if exp < 0 { '-' } else { '+' };
        return format!("{sign}{m}e{esign}{:02}", exp.abs());
    }
    let n = digits.len() as i32;
    let body = if decpt <= 0 {
        format!("0.{}{digits}", "0".repeat((-decpt) as usize))
    } else if decpt >= n {
        format!("{digits}{}.0", "0".repeat((decpt - n) as usize))
    } else {
        format!(
            "{}.{}",
            &digits[..decpt as usize],
            &digits[decpt as usize..]
        )
    };
    format!("{sign}{body}")
}

/// Python's `repr(str)`: single quotes unless the text holds a single quote
/// and no double quote; backslash escapes for the rest.
pub fn str_repr(s: &str) -> String {
    let quote = if s.contains('\'') && !s.contains('"') {
        '"'
    } else {
        '\''
    };
    let mut out = String::with_capacity(s.len() + 2);
    out.push(quote);
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c == quote => {
                out.push('\\');
                out.push(c);
            }
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                let _ = write!(out, "\\x{:02x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push(quote);
    out
}

fn is_py_space(c: char) -> bool {
    c.is_whitespace()
}

/// Python's `int(text)` for base 10: optional sign, digits with single
/// underscores between them, surrounding white space.
pub fn parse_py_int(text: &str) -> Option<i64> {
    let t = text.trim_matches(is_py_space);
    let (neg, digits) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    if digits.is_empty()
        || digits.starts_with('_')
        || digits.ends_with('_')
        || digits.contains("__")
        || !digits.chars().all(|c| c.is_ascii_digit() || c == '_')
    {
        return None;
    }
    let clean: String = digits.chars().filter(|c| *c != '_').collect();
    let v: i64 = clean.parse().ok()?;
    Some(if neg { -v } else { v })
}

/// Python's `float(text)`: decimal and exponent forms, `inf`, `infinity`
/// and `nan` in any case, surrounding white space.
pub fn parse_py_float(text: &str) -> Option<f64> {
    let t = text.trim_matches(is_py_space);
    let body = t.strip_prefix(['+', '-']).unwrap_or(t);
    let lower = body.to_ascii_lowercase();
    let special = match lower.as_str() {
        "inf" | "infinity" => Some(f64::INFINITY),
        "nan" => Some(f64::NAN),
        _ => None,
    };
    if let Some(v) = special {
        return Some(if t.starts_with('-') { -v } else { v });
    }
    // Digits, at most one point, an optional exponent; underscores only
    // between digits.
    let bytes = body.as_bytes();
    let mut seen_digit = false;
    let mut i = 0;
    let mut clean = String::with_capacity(t.len());
    if t.starts_with('-') {
        clean.push('-');
    }
    let digit_run = |i: &mut usize, clean: &mut String| -> bool {
        let start = *i;
        while *i < bytes.len() && (bytes[*i].is_ascii_digit() || bytes[*i] == b'_') {
            if bytes[*i] == b'_'
                && (*i == start
                    || *i + 1 >= bytes.len()
                    || !bytes[*i + 1].is_ascii_digit()
                    || !bytes[*i - 1].is_ascii_digit())
            {
                return false;
            }
            if bytes[*i] != b'_' {
                clean.push(bytes[*i] as char);
            }
            *i += 1;
        }
        true
    };
    let before = clean.len();
    if !digit_run(&mut i, &mut clean) {
        return None;
    }
    seen_digit |= clean.len() > before;
    if i < bytes.len() && bytes[i] == b'.' {
        clean.push('.');
        i += 1;
        let before = clean.len();
        if !digit_run(&mut i, &mut clean) {
            return None;
        }
        seen_digit |= clean.len() > before;
    }
    if !seen_digit {
        return None;
    }
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        clean.push('e');
        i += 1;
        if i < bytes.len() && (bytes[i] == b'+' || bytes[i] == b'-') {
            clean.push(bytes[i] as char);
            i += 1;
        }
        let before = clean.len();
        if !digit_run(&mut i, &mut clean) || clean.len() == before {
            return None;
        }
    }
    if i != bytes.len() {
        return None;
    }
    clean.parse().ok()
}

/// xacro's reading of a property or parameter text (`Table._eval_literal`):
/// `'quoted'` loses its quotes; text with an underscore stays text; else
/// an int, a float or a boolean (`true`, `True`, `false`, `False`) if it is
/// one, else the text.
pub fn eval_literal(text: &str) -> Value {
    if text.len() >= 2 && text.starts_with('\'') && text.ends_with('\'') {
        return Value::str(&text[1..text.len() - 1]);
    }
    if text.contains('_') {
        return Value::str(text);
    }
    if let Some(i) = parse_py_int(text) {
        return Value::Int(i);
    }
    if let Some(f) = parse_py_float(text) {
        return Value::Float(f);
    }
    match text {
        "true" | "True" => Value::Bool(true),
        "false" | "False" => Value::Bool(false),
        _ => Value::str(text),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_as_python_repr() {
        for (v, s) in [
            (std::f64::consts::FRAC_PI_2, "1.5707963267948966"),
            (0.1, "0.1"),
            (1.0, "1.0"),
            (100.0, "100.0"),
            (1e16, "1e+16"),
            (1.5e16, "1.5e+16"),
            (1234567890123456.0, "1234567890123456.0"),
            (1e-5, "1e-05"),
            (1.5e-7, "1.5e-07"),
            (0.0001, "0.0001"),
            (-0.0, "-0.0"),
            (-2.5, "-2.5"),
            (1e300, "1e+300"),
            (f64::INFINITY, "inf"),
            (0.1 + 0.2, "0.30000000000000004"),
        ] {
            assert_eq!(float_repr(v), s, "{v:e}");
        }
    }

    #[test]
    fn strings_and_containers_print_as_python() {
        assert_eq!(str_repr("a"), "'a'");
        assert_eq!(str_repr("it's"), "\"it's\"");
        assert_eq!(str_repr("a'\""), "'a\\'\"'");
        assert_eq!(str_repr("x\ny"), "'x\\ny'");
        let l = Value::list(vec![Value::Int(1), Value::Float(2.5), Value::str("a")]);
        assert_eq!(l.to_py_str(), "[1, 2.5, 'a']");
        let t = Value::Tuple(Rc::new(vec![Value::Int(1)]));
        assert_eq!(t.to_py_str(), "(1,)");
        assert_eq!(Value::Bool(true).to_py_str(), "True");
        assert_eq!(Value::Range(0, 3, 1).to_py_str(), "range(0, 3)");
    }

    #[test]
    fn text_reads_as_python_int_and_float() {
        assert_eq!(parse_py_int(" 42 "), Some(42));
        assert_eq!(parse_py_int("-1_000"), Some(-1000));
        assert_eq!(parse_py_int("1.0"), None);
        assert_eq!(parse_py_int("0x10"), None);
        assert_eq!(parse_py_float("1."), Some(1.0));
        assert_eq!(parse_py_float(".5"), Some(0.5));
        assert_eq!(parse_py_float("1e-3"), Some(0.001));
        assert_eq!(parse_py_float("-Infinity"), Some(f64::NEG_INFINITY));
        assert_eq!(parse_py_float("1e"), None);
        assert_eq!(parse_py_float("."), None);
        assert_eq!(parse_py_float("0 0 1"), None);
        assert!(matches!(eval_literal("'x'"), Value::Str(s) if &*s == "x"));
        assert!(matches!(eval_literal("1_0"), Value::Str(_)));
        assert!(matches!(eval_literal("3"), Value::Int(3)));
        assert!(matches!(eval_literal("0.5"), Value::Float(f) if f == 0.5));
        assert!(matches!(eval_literal("true"), Value::Bool(true)));
        assert!(matches!(eval_literal("TRUE"), Value::Str(_)));
    }
}
