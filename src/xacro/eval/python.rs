//! Python's builtin functions over values: containers (`list`, `dict`,
//! `set`, `zip`, ...), conversions (`int`, `float`, `str`, ...), ordering
//! (`min`, `max`, `sorted`), `range`, `round`, and the ones that call
//! back into the evaluator (`map`, `filter`, `sum`).
//!
//! Owns what each computes, with Python's messages; the dispatch and the
//! keyword check are `builtins`'.

use std::cmp::Ordering;
use std::rc::Rc;

use super::args::{Call, OVERFLOW, as_index, check_hashable, float_to_int, iterate};
use super::ops::binary;
use super::{EvalError, Evaluator, Result, fail};
use crate::xacro::expr::BinaryOp;
use crate::xacro::value::{Builtin, Dict, Number, Value, parse_py_float, parse_py_int, range_len};

/// `list()`, `tuple()` and `set()` (a set is a list of the distinct items).
pub(super) fn collection(b: Builtin, call: &Call) -> Result<Value> {
    call.arity(0, 1)?;
    let items = match call.args.first() {
        Some(v) => iterate(v)?,
        None => Vec::new(),
    };
    Ok(match b {
        Builtin::Tuple => Value::Tuple(Rc::new(items)),
        Builtin::Set => {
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

/// `dict()`: of a dict, of pairs, and of keyword arguments.
pub(super) fn dict(call: Call) -> Result<Value> {
    call.arity(0, 1)?;
    let mut d = Dict::default();
    if let Some(v) = call.args.first() {
        match v {
            Value::Dict(src) => d.items = src.items.clone(),
            other => {
                for pair in iterate(other)? {
                    let kv = iterate(&pair)?;
                    if kv.len() != 2 {
                        return fail("dictionary update sequence element has wrong length");
                    }
                    check_hashable(&kv[0])?;
                    d.insert(kv[0].clone(), kv[1].clone());
                }
            }
        }
    }
    for (k, v) in call.keywords {
        d.insert(Value::str(&k), v);
    }
    Ok(Value::Dict(Rc::new(d)))
}

impl Evaluator<'_> {
    /// `map(f, iterable, ...)`.
    pub(super) fn map(&mut self, call: &Call) -> Result<Value> {
        let args = &call.args;
        if args.len() < 2 {
            return fail("map() must have at least two arguments.");
        }
        let lists: Vec<Vec<Value>> = args[1..].iter().map(iterate).collect::<Result<_>>()?;
        let len = lists.iter().map(Vec::len).min().unwrap_or(0);
        let mut out = Vec::with_capacity(len);
        for i in 0..len {
            self.step()?;
            let call_args = lists.iter().map(|l| l[i].clone()).collect();
            out.push(self.call(&args[0], call_args, Vec::new())?);
        }
        Ok(Value::list(out))
    }

    /// `filter(f, iterable)` (`f` None: the true items).
    pub(super) fn filter(&mut self, call: &Call) -> Result<Value> {
        call.arity(2, 2)?;
        let args = &call.args;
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

    /// `sum(iterable[, start])`.
    pub(super) fn sum(&mut self, call: &Call) -> Result<Value> {
        call.arity(1, 2)?;
        let mut total = call
            .args
            .get(1)
            .cloned()
            .or_else(|| call.keyword("start"))
            .unwrap_or(Value::Int(0));
        if matches!(total, Value::Str(_)) {
            return fail("sum() can't sum strings [use ''.join(seq) instead]");
        }
        for v in iterate(&call.args[0])? {
            self.step()?;
            total = binary(BinaryOp::Add, &total, &v)?;
        }
        Ok(total)
    }
}

/// `len(x)`.
pub(super) fn len(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    let len = match &call.args[0] {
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

/// `str(x)`.
pub(super) fn str(call: &Call) -> Result<Value> {
    call.arity(0, 1)?;
    Ok(Value::str(
        &call.args.first().map(Value::to_py_str).unwrap_or_default(),
    ))
}

/// `repr(x)`.
pub(super) fn repr(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    Ok(Value::str(&call.args[0].repr()))
}

/// `bool(x)`.
pub(super) fn bool(call: &Call) -> Result<Value> {
    call.arity(0, 1)?;
    Ok(Value::Bool(call.args.first().is_some_and(Value::truthy)))
}

/// `float(x)`: of a number or of a text.
pub(super) fn float(call: &Call) -> Result<Value> {
    call.arity(0, 1)?;
    match call.args.first() {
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

/// `int(x[, base])`: of a number (truncated) or of a text.
pub(super) fn int(call: &Call) -> Result<Value> {
    call.arity(0, 2)?;
    let args = &call.args;
    match args.first() {
        None => Ok(Value::Int(0)),
        Some(Value::Str(s)) => {
            if args.len() == 2 {
                return int_in_base(s, &args[1]);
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

/// `int(text, base)`.
fn int_in_base(s: &Rc<str>, base: &Value) -> Result<Value> {
    let base = as_index(base)?;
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
    i64::from_str_radix(&t, base.clamp(2, 36) as u32)
        .map(Value::Int)
        .map_err(|_| {
            EvalError::new(format!(
                "invalid literal for int() with base {base}: {}",
                Value::Str(s.clone()).repr()
            ))
        })
}

/// `min(...)` (`least`) and `max(...)`: of the arguments, or of one
/// iterable with an optional `default`.
pub(super) fn min_max(least: bool, call: Call) -> Result<Value> {
    let name = call.name;
    let default = call.keyword("default");
    let n = call.args.len();
    let items = if n == 1 {
        iterate(&call.args[0])?
    } else if n == 0 {
        return fail(format!("{name} expected at least 1 argument, got 0"));
    } else {
        call.args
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
                let better = if least {
                    o == Ordering::Less
                } else {
                    o == Ordering::Greater
                };
                if better { v } else { cur }
            }
        });
    }
    match (best, default) {
        (Some(v), _) => Ok(v),
        (None, Some(d)) => Ok(d),
        (None, None) => fail(format!("{name}() arg is an empty sequence")),
    }
}

/// `round(x[, ndigits])`.
pub(super) fn round_builtin(call: &Call) -> Result<Value> {
    call.arity(1, 2)?;
    let ndigits = call
        .args
        .get(1)
        .cloned()
        .or_else(|| call.keyword("ndigits"));
    round(&call.args[0], ndigits.as_ref())
}

/// `sorted(iterable, reverse=...)` (no key functions).
pub(super) fn sorted(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    if call
        .keyword("key")
        .is_some_and(|k| !matches!(k, Value::None))
    {
        return fail("sorted() with a key function is not supported");
    }
    let mut items = iterate(&call.args[0])?;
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
    if call.keyword("reverse").is_some_and(|r| r.truthy()) {
        items.reverse();
    }
    Ok(Value::list(items))
}

/// `range(stop)`, `range(start, stop[, step])`.
pub(super) fn range(call: &Call) -> Result<Value> {
    call.arity(1, 3)?;
    let v: Vec<i64> = call.args.iter().map(as_index).collect::<Result<_>>()?;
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

/// `abs(x)`.
pub(super) fn abs(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    let x = &call.args[0];
    match x.as_number() {
        Some(Number::Int(i)) => i
            .checked_abs()
            .map(Value::Int)
            .ok_or_else(|| EvalError::new(OVERFLOW)),
        Some(Number::Float(f)) => Ok(Value::Float(f.abs())),
        None => fail(format!("bad operand type for abs(): '{}'", x.type_name())),
    }
}

/// `all(iterable)` (`every`) and `any(iterable)`.
pub(super) fn all_any(every: bool, call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    let items = iterate(&call.args[0])?;
    Ok(Value::Bool(if every {
        items.iter().all(Value::truthy)
    } else {
        items.iter().any(Value::truthy)
    }))
}

/// `divmod(a, b)`.
pub(super) fn divmod(call: &Call) -> Result<Value> {
    call.arity(2, 2)?;
    let (a, b) = (&call.args[0], &call.args[1]);
    let q = binary(BinaryOp::FloorDiv, a, b)?;
    let r = binary(BinaryOp::Mod, a, b)?;
    Ok(Value::Tuple(Rc::new(vec![q, r])))
}

/// `enumerate(iterable[, start])`.
pub(super) fn enumerate(call: &Call) -> Result<Value> {
    call.arity(1, 2)?;
    let start = call.args.get(1).map(as_index).transpose()?.unwrap_or(0);
    Ok(Value::list(
        iterate(&call.args[0])?
            .into_iter()
            .enumerate()
            .map(|(i, v)| Value::Tuple(Rc::new(vec![Value::Int(start + i as i64), v])))
            .collect(),
    ))
}

/// `ord(c)`.
pub(super) fn ord(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    match &call.args[0] {
        Value::Str(s) if s.chars().count() == 1 => {
            Ok(Value::Int(s.chars().next().map_or(0, |c| c as i64)))
        }
        other => fail(format!(
            "ord() expected a character, but got {}",
            other.repr()
        )),
    }
}

/// `reversed(iterable)`, as a list.
pub(super) fn reversed(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    let mut items = iterate(&call.args[0])?;
    items.reverse();
    Ok(Value::list(items))
}

/// `zip(iterable, ...)`, as a list of tuples.
pub(super) fn zip(call: &Call) -> Result<Value> {
    let lists: Vec<Vec<Value>> = call.args.iter().map(iterate).collect::<Result<_>>()?;
    let len = lists.iter().map(Vec::len).min().unwrap_or(0);
    Ok(Value::list(
        (0..len)
            .map(|i| Value::Tuple(Rc::new(lists.iter().map(|l| l[i].clone()).collect())))
            .collect(),
    ))
}

/// Python's `round`: ties to even, `ndigits` negative too.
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
