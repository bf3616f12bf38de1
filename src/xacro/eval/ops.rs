//! Python's operators on values: unary `-`/`+`/`~`, the binary
//! arithmetic, bitwise and sequence operators (`%` on a string formats),
//! and the comparisons, including `in` and `is`.
//!
//! Owns int/float semantics (floor division and modulo signs, overflow
//! beyond 64 bits as an error) and the cap on sequences an operator builds.

use std::cmp::Ordering;
use std::rc::Rc;

use super::args::{OVERFLOW, iterate};
use super::format::percent_format;
use super::{EvalError, Result, fail};
use crate::xacro::expr::{BinaryOp, CompareOp, UnaryOp};
use crate::xacro::value::{Number, Value};

/// Longest string or list an operator may build (`'x' * 10**9`).
const MAX_LEN: usize = 1 << 26;

/// Python's unary operator `op`.
pub(super) fn unary(op: UnaryOp, v: &Value) -> Result<Value> {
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

/// Python's binary operator `op`.
pub(super) fn binary(op: BinaryOp, a: &Value, b: &Value) -> Result<Value> {
    if let Some(v) = sequence_binary(op, a, b)? {
        return Ok(v);
    }
    let (Some(x), Some(y)) = (a.as_number(), b.as_number()) else {
        return Err(unsupported(op, a, b));
    };
    match (x, y) {
        (Number::Int(i), Number::Int(j)) => int_binary(op, i, j),
        _ => float_binary(op, x.to_f64(), y.to_f64(), a, b),
    }
}

/// `op` on strings, lists and tuples (`+`, `*` by an int, `%` formatting);
/// None when it is not a sequence operation.
fn sequence_binary(op: BinaryOp, a: &Value, b: &Value) -> Result<Option<Value>> {
    use BinaryOp as B;
    match (op, a, b) {
        (B::Add, Value::Str(x), Value::Str(y)) => {
            if x.len() + y.len() > MAX_LEN {
                return fail("the string would be too long");
            }
            let mut s = String::with_capacity(x.len() + y.len());
            s.push_str(x);
            s.push_str(y);
            return Ok(Some(Value::str(&s)));
        }
        (B::Add, Value::List(x), Value::List(y)) => {
            return Ok(Some(Value::list(
                x.iter().chain(y.iter()).cloned().collect(),
            )));
        }
        (B::Add, Value::Tuple(x), Value::Tuple(y)) => {
            return Ok(Some(Value::Tuple(Rc::new(
                x.iter().chain(y.iter()).cloned().collect(),
            ))));
        }
        (B::Mul, Value::Str(s), n) | (B::Mul, n, Value::Str(s)) if n.as_number().is_some() => {
            let Some(Number::Int(k)) = n.as_number() else {
                return Err(unsupported(op, a, b));
            };
            let chars: Vec<char> = s.chars().collect();
            return Ok(Some(Value::str(
                &repeat(&chars, k)?.into_iter().collect::<String>(),
            )));
        }
        (B::Mul, Value::List(l), n) | (B::Mul, n, Value::List(l)) if n.as_number().is_some() => {
            let Some(Number::Int(k)) = n.as_number() else {
                return Err(unsupported(op, a, b));
            };
            return Ok(Some(Value::list(repeat(l, k)?)));
        }
        (B::Mul, Value::Tuple(l), n) | (B::Mul, n, Value::Tuple(l)) if n.as_number().is_some() => {
            let Some(Number::Int(k)) = n.as_number() else {
                return Err(unsupported(op, a, b));
            };
            return Ok(Some(Value::Tuple(Rc::new(repeat(l, k)?))));
        }
        (B::Mod, Value::Str(fmt), args) => {
            return percent_format(fmt, args).map(|s| Some(Value::str(&s)));
        }
        _ => {}
    }
    Ok(None)
}

/// `op` on two ints (beyond 64 bits is an error).
fn int_binary(op: BinaryOp, i: i64, j: i64) -> Result<Value> {
    use BinaryOp as B;
    let overflow = || EvalError::new(OVERFLOW);
    match op {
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
    }
}

/// `op` on two numbers, one of them a float (`a`, `b` as written, for the
/// message where Python has no such float operator).
fn float_binary(op: BinaryOp, p: f64, q: f64, a: &Value, b: &Value) -> Result<Value> {
    use BinaryOp as B;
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
                return fail("a negative number to a fractional power is complex (not supported)");
            }
            Ok(Value::Float(p.powf(q)))
        }
        _ => Err(unsupported(op, a, b)),
    }
}

/// Python's comparison `op` (one link of a chain).
pub(super) fn compare(op: CompareOp, a: &Value, b: &Value) -> Result<bool> {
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
