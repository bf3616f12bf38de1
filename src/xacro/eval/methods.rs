//! The methods values have (`'a b'.split()`, `[1, 2].index(2)`,
//! `d.items()`, `x.is_integer()`): which names each type answers, and the
//! calls of those bound to lists, tuples, dicts and floats.
//!
//! Owns the method table and the methods of lists, dicts and floats; the
//! string methods are `strings`'.

use std::rc::Rc;

use super::args::MethodCall;
use super::strings::str_method;
use super::{EvalError, Result, fail};
use crate::xacro::value::{Dict, Value};

/// The string methods expressions may call.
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

/// The name of `v`'s method `name`, if it has one.
pub(super) fn method_name(v: &Value, name: &str) -> Option<&'static str> {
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

/// Calls `recv.name(args)`.
pub(super) fn call_method(
    recv: &Value,
    name: &'static str,
    args: Vec<Value>,
    keywords: Vec<(String, Value)>,
) -> Result<Value> {
    let call = MethodCall {
        name,
        args: &args,
        keywords: &keywords,
    };
    match recv {
        Value::Str(s) => str_method(s, &call),
        Value::List(items) | Value::Tuple(items) => sequence_method(items, &call),
        Value::Dict(d) => dict_method(d, &call),
        Value::Float(f) => Ok(Value::Bool(f.is_finite() && f.fract() == 0.0)),
        other => fail(format!(
            "'{}' object has no attribute '{name}'",
            other.type_name()
        )),
    }
}

/// `index` and `count` of a list or tuple.
fn sequence_method(items: &[Value], call: &MethodCall<'_>) -> Result<Value> {
    call.arity(1, 1)?;
    let args = call.args;
    match call.name {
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

/// `keys`, `values`, `items` and `get` of a dict.
fn dict_method(d: &Dict, call: &MethodCall<'_>) -> Result<Value> {
    match call.name {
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
            call.arity(1, 2)?;
            let args = call.args;
            Ok(d.get(&args[0])
                .cloned()
                .unwrap_or_else(|| args.get(1).cloned().unwrap_or(Value::None)))
        }
    }
}
