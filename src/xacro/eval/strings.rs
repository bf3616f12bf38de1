//! Python's string methods on `str` values: case, classification,
//! stripping, splitting and joining, searching, replacing, padding and
//! partitioning, with Python's results at the edges (`'a'.split(None)`,
//! `''.count('')`, `center`'s odd padding).
//!
//! Owns those methods only; which names are methods is `methods`'.

use std::rc::Rc;

use super::args::{MethodCall, as_index, expect_str, iterate};
use super::{Result, fail};
use crate::xacro::value::Value;

/// Calls the string method `call.name` on `s`.
pub(super) fn str_method(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    let name = call.name;
    match name {
        "upper" | "lower" | "swapcase" | "title" | "capitalize" => Ok(Value::str(&case(s, name))),
        "isdigit" | "isalpha" | "isalnum" | "isspace" | "isupper" | "islower" => {
            Ok(Value::Bool(classify(s, name)))
        }
        "strip" | "lstrip" | "rstrip" => strip(s, call),
        "split" | "rsplit" => split_method(s, call),
        "splitlines" => Ok(Value::list(s.lines().map(Value::str).collect())),
        "join" => join(s, call),
        "replace" => replace(s, call),
        "startswith" | "endswith" => affix(s, call),
        "find" | "rfind" | "index" | "count" => search(s, call),
        "zfill" | "ljust" | "rjust" | "center" => pad(s, call),
        "partition" | "rpartition" => partition(s, call),
        _ => fail(format!("'str' object has no attribute '{name}'")),
    }
}

/// `upper`, `lower`, `swapcase`, `title` and `capitalize`.
fn case(s: &str, name: &str) -> String {
    match name {
        "upper" => s.to_uppercase(),
        "lower" => s.to_lowercase(),
        "swapcase" => s
            .chars()
            .map(|c| {
                if c.is_uppercase() {
                    c.to_lowercase().collect::<String>()
                } else {
                    c.to_uppercase().collect::<String>()
                }
            })
            .collect::<String>(),
        _ => {
            let mut out = String::new();
            let mut start = true;
            for c in s.chars() {
                if start {
                    out.extend(c.to_uppercase());
                } else {
                    out.extend(c.to_lowercase());
                }
                start = if name == "title" {
                    !c.is_alphabetic()
                } else {
                    false
                };
            }
            out
        }
    }
}

/// `isdigit`, `isalpha`, `isalnum`, `isspace`, `isupper` and `islower`.
fn classify(s: &str, name: &str) -> bool {
    match name {
        "isdigit" => !s.is_empty() && s.chars().all(|c| c.is_ascii_digit()),
        "isalpha" => !s.is_empty() && s.chars().all(char::is_alphabetic),
        "isalnum" => !s.is_empty() && s.chars().all(char::is_alphanumeric),
        "isspace" => !s.is_empty() && s.chars().all(char::is_whitespace),
        "isupper" => s.chars().any(char::is_alphabetic) && !s.chars().any(char::is_lowercase),
        _ => s.chars().any(char::is_alphabetic) && !s.chars().any(char::is_uppercase),
    }
}

/// `strip`, `lstrip` and `rstrip`, of white space or of the given chars.
fn strip(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    call.arity(0, 1)?;
    let chars = match call.args.first() {
        None | Some(Value::None) => None,
        Some(v) => Some(expect_str(v, call.name)?),
    };
    let is_strip = |c: char| match &chars {
        Some(set) => set.contains(c),
        None => c.is_whitespace(),
    };
    let t = if call.name != "rstrip" {
        s.trim_start_matches(is_strip)
    } else {
        s
    };
    let t = if call.name != "lstrip" {
        t.trim_end_matches(is_strip)
    } else {
        t
    };
    Ok(Value::str(t))
}

/// `split` and `rsplit`, with `sep` and `maxsplit` also by keyword.
fn split_method(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    call.arity(0, 2)?;
    let sep = match call.args.first().cloned().or_else(|| call.keyword("sep")) {
        None | Some(Value::None) => None,
        Some(v) => Some(expect_str(&v, call.name)?),
    };
    let maxsplit = match call
        .args
        .get(1)
        .cloned()
        .or_else(|| call.keyword("maxsplit"))
    {
        None => -1,
        Some(v) => as_index(&v)?,
    };
    let parts = split(s, sep.as_deref(), maxsplit, call.name == "rsplit")?;
    Ok(Value::list(
        parts.into_iter().map(|p| Value::str(&p)).collect(),
    ))
}

/// `sep.join(items)`.
fn join(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    call.arity(1, 1)?;
    let mut out = String::new();
    for (i, item) in iterate(&call.args[0])?.iter().enumerate() {
        if i > 0 {
            out.push_str(s);
        }
        match item {
            Value::Str(t) => out.push_str(t),
            other => {
                return fail(format!(
                    "sequence item {i}: expected str instance, {} found",
                    other.type_name()
                ));
            }
        }
    }
    Ok(Value::str(&out))
}

/// `replace(old, new[, count])`.
fn replace(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    call.arity(2, 3)?;
    let (from, to) = (call.str_arg(0)?, call.str_arg(1)?);
    let count = call.args.get(2).map(as_index).transpose()?.unwrap_or(-1);
    Ok(if count < 0 {
        Value::str(&s.replace(&from, &to))
    } else {
        Value::str(&s.replacen(&from, &to, count as usize))
    })
}

/// `startswith` and `endswith`, of one text or a tuple of them.
fn affix(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    call.arity(1, 1)?;
    let name = call.name;
    let options = match &call.args[0] {
        Value::Tuple(items) => items
            .iter()
            .map(|v| expect_str(v, name))
            .collect::<Result<Vec<_>>>()?,
        v => vec![expect_str(v, name)?],
    };
    Ok(Value::Bool(options.iter().any(|o| {
        if name == "startswith" {
            s.starts_with(o.as_str())
        } else {
            s.ends_with(o.as_str())
        }
    })))
}

/// `find`, `rfind` and `index` (positions in characters), and `count`.
fn search(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    call.arity(1, 1)?;
    let needle = call.str_arg(0)?;
    let name = call.name;
    if name == "count" {
        return Ok(Value::Int(if needle.is_empty() {
            s.chars().count() as i64 + 1
        } else {
            s.matches(&needle).count() as i64
        }));
    }
    let at = if name == "rfind" {
        s.rfind(&needle)
    } else {
        s.find(&needle)
    };
    match at {
        Some(b) => Ok(Value::Int(s[..b].chars().count() as i64)),
        None if name == "index" => fail("substring not found"),
        None => Ok(Value::Int(-1)),
    }
}

/// `zfill`, `ljust`, `rjust` and `center`.
fn pad(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    call.arity(1, 2)?;
    let name = call.name;
    let width = as_index(&call.args[0])?.max(0) as usize;
    let fill = match call.args.get(1) {
        Some(v) => expect_str(v, name)?.chars().next().unwrap_or(' '),
        None if name == "zfill" => '0',
        None => ' ',
    };
    let len = s.chars().count();
    let pad = width.saturating_sub(len);
    let fills = |k: usize| std::iter::repeat_n(fill, k).collect::<String>();
    Ok(Value::str(&match name {
        "zfill" => {
            let (sign, rest) = match s.strip_prefix(['+', '-']) {
                Some(rest) => (&s[..1], rest),
                None => ("", s),
            };
            format!("{sign}{}{rest}", fills(pad))
        }
        "ljust" => format!("{s}{}", fills(pad)),
        "rjust" => format!("{}{s}", fills(pad)),
        _ => {
            let left = pad / 2 + (pad & width & 1);
            format!("{}{s}{}", fills(left), fills(pad - left))
        }
    }))
}

/// `partition` and `rpartition`.
fn partition(s: &str, call: &MethodCall<'_>) -> Result<Value> {
    call.arity(1, 1)?;
    let sep = call.str_arg(0)?;
    let first = call.name == "partition";
    let at = if first { s.find(&sep) } else { s.rfind(&sep) };
    let parts = match at {
        Some(i) => [&s[..i], &sep[..], &s[i + sep.len()..]],
        None if first => [s, "", ""],
        None => ["", "", s],
    };
    Ok(Value::Tuple(Rc::new(
        parts.iter().map(|p| Value::str(p)).collect(),
    )))
}

/// `str.split` / `str.rsplit`.
fn split(s: &str, sep: Option<&str>, maxsplit: i64, from_right: bool) -> Result<Vec<String>> {
    let limit = if maxsplit < 0 {
        usize::MAX
    } else {
        maxsplit as usize
    };
    match sep {
        Some("") => fail("empty separator"),
        Some(sep) => {
            let mut parts: Vec<String> = if from_right {
                let mut v: Vec<String> = s
                    .rsplitn(limit.saturating_add(1), sep)
                    .map(String::from)
                    .collect();
                v.reverse();
                v
            } else {
                s.splitn(limit.saturating_add(1), sep)
                    .map(String::from)
                    .collect()
            };
            if parts.is_empty() {
                parts.push(String::new());
            }
            Ok(parts)
        }
        None => {
            // Runs of white space separate; leading and trailing are dropped.
            let words: Vec<&str> = s.split_whitespace().collect();
            if words.len() <= limit.saturating_add(1) {
                return Ok(words.into_iter().map(String::from).collect());
            }
            if from_right {
                let keep = words.len() - limit;
                let head_end = {
                    // Position of the start of word `keep` counted in the text.
                    let mut count = 0;
                    let mut pos = s.len();
                    for (i, _) in s.match_indices(|c: char| !c.is_whitespace()) {
                        let starts_word = i == 0 || s[..i].ends_with(char::is_whitespace);
                        if starts_word {
                            if count == keep {
                                pos = i;
                                break;
                            }
                            count += 1;
                        }
                    }
                    pos
                };
                let mut out = vec![s[..head_end].trim().to_string()];
                out.extend(words[keep..].iter().map(|w| w.to_string()));
                Ok(out)
            } else {
                let mut out: Vec<String> = words[..limit].iter().map(|w| w.to_string()).collect();
                let mut rest = s.trim_start();
                for _ in 0..limit {
                    let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
                    rest = rest[end..].trim_start();
                }
                out.push(rest.to_string());
                Ok(out)
            }
        }
    }
}
