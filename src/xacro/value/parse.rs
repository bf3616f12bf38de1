//! How text reads as Python values: `int()` and `float()` of a string,
//! and xacro's literal reading of property and parameter texts.
//!
//! Owns those conversions only; the values themselves are the parent's.

use super::Value;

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
