//! Calling a builtin: the keyword arguments each accepts, the dispatch
//! to the function's group (`python`, `math`), and the functions of the
//! `xacro` namespace and of `$(eval ...)`, which reach the [`Env`].
//!
//! Owns the dispatch and the xacro functions; the names are the table in
//! `value::builtin`, the Python and math functions their own files'.

use std::rc::Rc;

use super::args::{Call, expect_str};
use super::{Evaluator, Result, fail, math, python};
use crate::xacro::value::{Builtin, Dict, Value};

/// The keyword arguments `b` takes (`dict` takes any).
fn allowed_keywords(b: Builtin) -> &'static [&'static str] {
    use Builtin as B;
    match b {
        B::Sorted => &["key", "reverse"],
        B::Min | B::Max => &["default"],
        B::Round => &["ndigits"],
        B::Isclose => &["rel_tol", "abs_tol"],
        B::Sum => &["start"],
        _ => &[],
    }
}

impl Evaluator<'_> {
    /// Calls the builtin `b`.
    pub(super) fn builtin(
        &mut self,
        b: Builtin,
        args: Vec<Value>,
        keywords: Vec<(String, Value)>,
    ) -> Result<Value> {
        use Builtin as B;
        let name = b.name();
        let allowed = allowed_keywords(b);
        if b != B::Dict
            && let Some((k, _)) = keywords
                .iter()
                .find(|(k, _)| !allowed.contains(&k.as_str()))
        {
            return fail(format!("{name}() got an unexpected keyword argument '{k}'"));
        }
        let call = Call {
            name,
            args,
            keywords,
        };
        match b {
            B::List | B::Tuple | B::Set => python::collection(b, &call),
            B::Dict => python::dict(call),
            B::Map => self.map(&call),
            B::Filter => self.filter(&call),
            B::Len => python::len(&call),
            B::Str => python::str(&call),
            B::Repr => python::repr(&call),
            B::Float => python::float(&call),
            B::Int => python::int(&call),
            B::Bool => python::bool(&call),
            B::Min | B::Max => python::min_max(b == B::Min, call),
            B::Round => python::round_builtin(&call),
            B::Sorted => python::sorted(&call),
            B::Range => python::range(&call),
            B::Abs => python::abs(&call),
            B::All | B::Any => python::all_any(b == B::All, &call),
            B::Divmod => python::divmod(&call),
            B::Enumerate => python::enumerate(&call),
            B::Ord => python::ord(&call),
            B::Reversed => python::reversed(&call),
            B::Sum => self.sum(&call),
            B::Zip => python::zip(&call),
            B::Sin => math::unary(&call, f64::sin),
            B::Cos => math::unary(&call, f64::cos),
            B::Tan => math::unary(&call, f64::tan),
            B::Asin => math::unary(&call, f64::asin),
            B::Acos => math::unary(&call, f64::acos),
            B::Atan => math::unary(&call, f64::atan),
            B::Sinh => math::unary(&call, f64::sinh),
            B::Cosh => math::unary(&call, f64::cosh),
            B::Tanh => math::unary(&call, f64::tanh),
            B::Asinh => math::unary(&call, f64::asinh),
            B::Acosh => math::unary(&call, f64::acosh),
            B::Atanh => math::unary(&call, f64::atanh),
            B::Sqrt => math::unary(&call, f64::sqrt),
            B::Cbrt => math::unary(&call, f64::cbrt),
            B::Exp => math::unary(&call, f64::exp),
            B::Exp2 => math::unary(&call, f64::exp2),
            B::Expm1 => math::unary(&call, f64::exp_m1),
            B::Log10 => math::unary(&call, f64::log10),
            B::Log2 => math::unary(&call, f64::log2),
            B::Log1p => math::unary(&call, f64::ln_1p),
            B::Fabs => math::unary(&call, f64::abs),
            B::Degrees => math::unary(&call, f64::to_degrees),
            B::Radians => math::unary(&call, f64::to_radians),
            B::Log => math::log(&call),
            B::Atan2 | B::Pow | B::Fmod | B::Copysign => math::binary_float(b, &call),
            B::Hypot => math::hypot(&call),
            B::Dist => math::dist(&call),
            B::Floor | B::Ceil | B::Trunc => math::to_integer(b, &call),
            B::Modf => math::modf(&call),
            B::Isnan | B::Isinf | B::Isfinite => math::classify(b, &call),
            B::Factorial => math::factorial(&call),
            B::Gcd => math::gcd(&call),
            B::Isclose => math::isclose(&call),
            B::Fsum => math::fsum(&call),
            B::Prod => math::prod(&call),
            B::LoadYaml => {
                call.arity(1, 1)?;
                let path = expect_str(&call.args[0], name)?;
                self.env.load_yaml(&path)
            }
            B::AbsFilename => {
                call.arity(1, 1)?;
                let path = expect_str(&call.args[0], name)?;
                Ok(Value::str(&self.env.abs_filename(&path)))
            }
            B::Dotify => dotify(&call),
            B::Arg => {
                call.arity(1, 1)?;
                let key = expect_str(&call.args[0], name)?;
                self.env.arg(&key)
            }
            B::Message | B::Warning | B::Error | B::PrintLocation => {
                self.env.message(name, &joined(&call.args));
                Ok(Value::str(""))
            }
            B::Fatal => fail(joined(&call.args)),
            B::ExtArg | B::ExtDirname | B::ExtEnv | B::ExtOptenv | B::ExtFind => {
                self.env.extension(b, &call.args)
            }
            B::Tokenize => tokenize(&call),
        }
    }
}

/// The `str()` of each argument, joined by spaces (as `print` does).
fn joined(args: &[Value]) -> String {
    let text: Vec<String> = args.iter().map(Value::to_py_str).collect();
    text.join(" ")
}

/// `xacro.dotify(d)`: the dict, answering attribute access by key.
fn dotify(call: &Call) -> Result<Value> {
    call.arity(1, 1)?;
    match &call.args[0] {
        Value::Dict(d) => Ok(Value::Dict(Rc::new(Dict {
            origin: d.origin.clone(),
            items: d.items.clone(),
            dotted: true,
        }))),
        other => fail(format!("dotify() needs a dict, not {}", other.type_name())),
    }
}

/// `xacro.tokenize(s[, sep[, skip_empty]])`.
fn tokenize(call: &Call) -> Result<Value> {
    call.arity(1, 3)?;
    let (name, args) = (call.name, &call.args);
    let s = expect_str(&args[0], name)?;
    let sep = match args.get(1) {
        Some(v) => expect_str(v, name)?,
        None => ",; ".to_string(),
    };
    let skip_empty = args.get(2).is_none_or(Value::truthy);
    let parts = s
        .split(|c| sep.contains(c))
        .filter(|p| !skip_empty || !p.is_empty())
        .map(Value::str)
        .collect();
    Ok(Value::list(parts))
}
