//! The arguments of a call as Python checks them: counts, keywords, and
//! the conversions every function applies to its arguments (an index, a
//! float, a str, an iterable), with Python's messages.
//!
//! Owns those checks and conversions; what the functions compute is theirs.

use super::{EvalError, Result, fail};
use crate::xacro::value::Value;

/// A builtin's arguments, with its name for the messages.
pub(super) struct Call {
    pub name: &'static str,
    pub args: Vec<Value>,
    pub keywords: Vec<(String, Value)>,
}

impl Call {
    /// The keyword argument `k`, if given.
    pub fn keyword(&self, k: &str) -> Option<Value> {
        self.keywords
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.clone())
    }

    /// Python's TypeError unless `lo..=hi` positional arguments were given.
    pub fn arity(&self, lo: usize, hi: usize) -> Result<()> {
        let (name, n) = (self.name, self.args.len());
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
    }

    /// Positional argument `i` as a float.
    pub fn float(&self, i: usize) -> Result<f64> {
        to_float_arg(&self.args[i], self.name)
    }
}

/// A method's arguments, with its name for the messages.
pub(super) struct MethodCall<'a> {
    pub name: &'static str,
    pub args: &'a [Value],
    pub keywords: &'a [(String, Value)],
}

impl MethodCall<'_> {
    /// Python's TypeError unless `lo..=hi` positional arguments were given.
    pub fn arity(&self, lo: usize, hi: usize) -> Result<()> {
        let (name, n) = (self.name, self.args.len());
        if n < lo || n > hi {
            fail(format!("{name}() takes {lo} to {hi} arguments ({n} given)"))
        } else {
            Ok(())
        }
    }

    /// Positional argument `i` as a str.
    pub fn str_arg(&self, i: usize) -> Result<String> {
        expect_str(&self.args[i], self.name)
    }

    /// The keyword argument `k`, if given.
    pub fn keyword(&self, k: &str) -> Option<Value> {
        self.keywords
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.clone())
    }
}

/// Where Python's unbounded ints go beyond ours.
pub(super) const OVERFLOW: &str =
    "integer result beyond 64 bits (Python has unbounded integers; urdf-tool does not)";

/// `v` as a str argument of `what`.
pub(super) fn expect_str(v: &Value, what: &str) -> Result<String> {
    match v {
        Value::Str(s) => Ok(s.to_string()),
        other => fail(format!(
            "{what}() argument must be str, not {}",
            other.type_name()
        )),
    }
}

/// `v` as a float argument of `what`.
pub(super) fn to_float_arg(v: &Value, what: &str) -> Result<f64> {
    match v.as_number() {
        Some(n) => Ok(n.to_f64()),
        None => fail(format!(
            "must be real number, not {} (in {what}())",
            v.type_name()
        )),
    }
}

/// A math function's result: NaN is Python's domain error.
pub(super) fn math_result(r: f64, name: &str) -> Result<Value> {
    if r.is_nan() {
        return fail(format!("math domain error (in {name}())"));
    }
    Ok(Value::Float(r))
}

/// `int(f)` of an integral float, within 64 bits.
pub(super) fn float_to_int(f: f64) -> Result<Value> {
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

/// Python's TypeError for a dict key or set item that is not hashable.
pub(super) fn check_hashable(v: &Value) -> Result<()> {
    match v {
        Value::List(_) | Value::Dict(_) => fail(format!("unhashable type: '{}'", v.type_name())),
        Value::Tuple(items) => items.iter().try_for_each(check_hashable),
        _ => Ok(()),
    }
}

/// The items of an iterable, or Python's TypeError.
pub(super) fn iterate(v: &Value) -> Result<Vec<Value>> {
    v.iterate()
        .ok_or_else(|| EvalError::new(format!("'{}' object is not iterable", v.type_name())))
}

/// `v` as an index (`__index__`: an int or a bool).
pub(super) fn as_index(v: &Value) -> Result<i64> {
    match v {
        Value::Int(i) => Ok(*i),
        Value::Bool(b) => Ok(i64::from(*b)),
        other => fail(format!(
            "'{}' object cannot be interpreted as an integer",
            other.type_name()
        )),
    }
}
