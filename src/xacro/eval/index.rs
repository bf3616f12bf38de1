//! Python's subscripts: `x[i]` on sequences, strings, ranges and dicts,
//! and `x[a:b:c]` with `slice.indices`' arithmetic.
//!
//! Owns index normalisation and the slice bounds; the operators are `ops`'.

use std::rc::Rc;

use super::args::{as_index, iterate};
use super::{EvalError, Result, fail};
use crate::xacro::value::{Value, range_len};

fn normalize_index(i: i64, len: usize) -> Option<usize> {
    let len = len as i64;
    let j = if i < 0 { i + len } else { i };
    (0..len).contains(&j).then_some(j as usize)
}

/// `t[i]`.
pub(super) fn index_value(t: &Value, i: &Value) -> Result<Value> {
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

/// `t[start:stop:step]`.
pub(super) fn slice_value(t: &Value, bounds: [Option<i64>; 3]) -> Result<Value> {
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
