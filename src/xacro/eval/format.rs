//! printf-style `%` formatting of strings (`'%.3f' % x`), as Python 3
//! formats: flags, width and precision (`*` too), mapping keys, and the
//! conversions `s r a d i u x X o c f F e E g G`.
//!
//! Owns the format language and the number texts it makes; `repr` of a
//! value is the value layer's.

use super::args::{as_index, float_to_int};
use super::{EvalError, Result, fail};
use crate::xacro::value::{Number, Value};

/// printf-style `%` formatting of strings (`'%.3f' % x`).
pub(super) fn percent_format(fmt: &str, args: &Value) -> Result<String> {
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
