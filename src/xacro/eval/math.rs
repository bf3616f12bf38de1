//! The functions of Python's `math` module: floats in, floats out (a NaN
//! result is Python's "math domain error"), and the integer ones
//! (`floor`, `factorial`, `gcd`) in 64 bits.
//!
//! Owns what each computes; the names are the table in `value::builtin`.

use std::rc::Rc;

use super::args::{Call, OVERFLOW, as_index, float_to_int, iterate, math_result, to_float_arg};
use super::ops::binary;
use super::{EvalError, Result, fail};
use crate::xacro::expr::BinaryOp;
use crate::xacro::value::{Builtin, Number, Value};

/// A function of one float (`sin`, `sqrt`, `degrees`, ...).
pub(super) fn unary(call: &Call, f: fn(f64) -> f64) -> Result<Value> {
    call.arity(1, 1)?;
    let r = f(call.float(0)?);
    math_result(r, call.name)
}

/// `log(x[, base])`.
pub(super) fn log(call: &Call) -> Result<Value> {
    call.arity(1, 2)?;
    let x = call.float(0)?;
    let r = if call.args.len() == 2 {
        x.ln() / call.float(1)?.ln()
    } else {
        x.ln()
    };
    math_result(r, call.name)
}

/// `atan2`, `pow`, `fmod` and `copysign`.
pub(super) fn binary_float(b: Builtin, call: &Call) -> Result<Value> {
    call.arity(2, 2)?;
    let (x, y) = (call.float(0)?, call.float(1)?);
    let r = match b {
        Builtin::Atan2 => x.atan2(y),
        Builtin::Pow => x.powf(y),
        Builtin::Fmod => {
            if y == 0.0 {
                return fail("math domain error");
            }
            x % y
        }
        _ => x.copysign(y),
    };
    math_result(r, call.name)
}

/// `hypot(x, ...)`.
pub(super) fn hypot(call: &Call) -> Result<Value> {
    let mut sum = 0.0f64;
    for i in 0..call.args.len() {
        sum = sum.hypot(call.float(i)?);
    }
    Ok(Value::Float(sum))
}

/// `dist(p, q)`.
pub(super) fn dist(call: &Call) -> Result<Value> {
    call.arity(2, 2)?;
    let name = call.name;
    let p = iterate(&call.args[0])?;
    let q = iterate(&call.args[1])?;
    if p.len() != q.len() {
        return fail("both points must have the same number of dimensions");
    }
    let mut sum = 0.0f64;
    for (a, c) in p.iter().zip(&q) {
        sum = sum.hypot(to_float_arg(a, name)? - to_float_arg(c, name)?);
    }
    Ok(Value::Float(sum))
}

/// `floor`, `ceil` and `trunc`, to an int.
pub(super) fn to_integer(b: Builtin, call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    if let Some(Number::Int(i)) = call.args[0].as_number() {
        return Ok(Value::Int(i));
    }
    let x = call.float(0)?;
    float_to_int(match b {
        Builtin::Floor => x.floor(),
        Builtin::Ceil => x.ceil(),
        _ => x.trunc(),
    })
}

/// `modf(x)`: the fractional and integral parts.
pub(super) fn modf(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    let x = call.float(0)?;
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

/// `isnan`, `isinf` and `isfinite`.
pub(super) fn classify(b: Builtin, call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    let x = call.float(0)?;
    Ok(Value::Bool(match b {
        Builtin::Isnan => x.is_nan(),
        Builtin::Isinf => x.is_infinite(),
        _ => x.is_finite(),
    }))
}

/// `factorial(k)`.
pub(super) fn factorial(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    let k = as_index(&call.args[0])?;
    if k < 0 {
        return fail("factorial() not defined for negative values");
    }
    let mut r: i64 = 1;
    for i in 2..=k {
        r = r.checked_mul(i).ok_or_else(|| EvalError::new(OVERFLOW))?;
    }
    Ok(Value::Int(r))
}

/// `gcd(a, ...)`.
pub(super) fn gcd(call: &Call) -> Result<Value> {
    let mut g: i64 = 0;
    for v in &call.args {
        let mut a = as_index(v)?.abs();
        let mut c = g;
        while c != 0 {
            (a, c) = (c, a % c);
        }
        g = a;
    }
    Ok(Value::Int(g))
}

/// `isclose(a, b, rel_tol=1e-9, abs_tol=0.0)`.
pub(super) fn isclose(call: &Call) -> Result<Value> {
    call.arity(2, 2)?;
    let name = call.name;
    let (a, c) = (call.float(0)?, call.float(1)?);
    let rel = call
        .keyword("rel_tol")
        .map(|v| to_float_arg(&v, name))
        .transpose()?
        .unwrap_or(1e-9);
    let abs = call
        .keyword("abs_tol")
        .map(|v| to_float_arg(&v, name))
        .transpose()?
        .unwrap_or(0.0);
    let close = a == c
        || ((a - c).abs() <= (rel * a.abs().max(c.abs())).max(abs)
            && a.is_finite()
            && c.is_finite());
    Ok(Value::Bool(close))
}

/// `fsum(iterable)`.
pub(super) fn fsum(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    // Neumaier's compensated sum: exact for the sums URDFs hold.
    let (mut s, mut c) = (0.0f64, 0.0f64);
    for v in iterate(&call.args[0])? {
        let x = to_float_arg(&v, call.name)?;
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

/// `prod(iterable)`.
pub(super) fn prod(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    let mut total = Value::Int(1);
    for v in iterate(&call.args[0])? {
        total = binary(BinaryOp::Mul, &total, &v)?;
    }
    Ok(total)
}
