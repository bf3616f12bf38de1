//! The names expressions see without defining them, in each place they
//! are looked up: xacro's globals, the attributes of `math`, `python` and
//! `xacro`, and the globals of `$(eval ...)`.
//!
//! Owns the constants (`pi`, `True`, the modules) and the order in which
//! a place looks; the builtin functions come from the one table in
//! `value::builtin`.

use crate::xacro::value::{Builtin, Module, Space, Value};

/// `math`'s constants.
fn math_constant(name: &str) -> Option<Value> {
    let f = match name {
        "pi" => std::f64::consts::PI,
        "e" => std::f64::consts::E,
        "tau" => std::f64::consts::TAU,
        "inf" => f64::INFINITY,
        "nan" => f64::NAN,
        _ => return None,
    };
    Some(Value::Float(f))
}

/// A builtin of `space` as a value.
fn builtin(space: Space, name: &str) -> Option<Value> {
    Builtin::named(space, name).map(Value::Builtin)
}

/// The names xacro 2.1.1 defines at global scope (`create_global_symbols`),
/// `math`'s among them, as Python evaluates them.
pub fn global(name: &str) -> Option<Value> {
    match name {
        "True" => Some(Value::Bool(true)),
        "False" => Some(Value::Bool(false)),
        "math" => Some(Value::Module(Module::Math)),
        "python" => Some(Value::Module(Module::Python)),
        "xacro" => Some(Value::Module(Module::Xacro)),
        _ => builtin(Space::Global, name).or_else(|| math_constant(name)),
    }
}

/// `module.name`.
pub(super) fn module_attr(m: Module, name: &str) -> Option<Value> {
    match m {
        Module::Math => math_constant(name).or_else(|| builtin(Space::Math, name)),
        Module::Python => match name {
            "True" => Some(Value::Bool(true)),
            "False" => Some(Value::Bool(false)),
            _ => builtin(Space::Python, name),
        },
        Module::Xacro => builtin(Space::Xacro, name),
    }
}

/// A Python builtin by name (what `$(eval ...)` sees besides its own names).
pub fn python_builtin(name: &str) -> Option<Value> {
    module_attr(Module::Python, name)
}

/// `$(eval ...)`'s own functions (`arg`, `find`, `env`, ...).
pub fn eval_function(name: &str) -> Option<Value> {
    builtin(Space::Functions, name)
}

/// The names `$(eval ...)` sees besides the arguments (roslaunch's
/// `_eval_dict`): booleans in both cases, math, and a few builtins.
pub fn eval_extension_global(name: &str) -> Option<Value> {
    match name {
        "true" | "True" => Some(Value::Bool(true)),
        "false" | "False" => Some(Value::Bool(false)),
        _ => builtin(Space::Eval, name).or_else(|| math_constant(name)),
    }
}
