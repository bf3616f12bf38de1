//! The environments expressions are evaluated in: `${...}` sees the scope
//! chain and xacro's globals, `$(eval ...)` the arguments and roslaunch's
//! functions, and a YAML unit tag only the globals. Also `load_yaml`,
//! which `${...}` reaches through its environment.
//!
//! Owns the [`Env`] impls and how a located error raised below an
//! expression (in a lazy property, a YAML file) is carried past the
//! evaluator; the evaluator itself is `eval`'s.

use std::path::{Path, PathBuf};

use super::Expander;
use super::files::absolute;
use super::scope::{ScopeRef, namespace_scope};
use crate::xacro::eval::{self, Env, EvalError, Evaluator};
use crate::xacro::expr;
use crate::xacro::value::{Builtin, Namespace, Value, parse_py_float, parse_py_int};
use crate::xacro::{Warning, yaml};

const PENDING: &str = "\u{0}pending";

/// roslaunch's `convert_value(value, 'auto')`, as `$(eval)` reads arguments.
fn convert_auto(value: &str) -> Value {
    if value.contains('.') {
        if let Some(f) = parse_py_float(value) {
            return Value::Float(f);
        }
    } else if let Some(i) = parse_py_int(value) {
        return Value::Int(i);
    }
    match value.to_lowercase().as_str() {
        "true" => Value::Bool(true),
        "false" => Value::Bool(false),
        _ => Value::str(value),
    }
}

impl Expander<'_> {
    /// `xacro.load_yaml(spec)`: the file read (once per path) and
    /// converted; a YAML error is located in the YAML file.
    pub(super) fn load_yaml(&mut self, spec: &str) -> Result<Value, EvalError> {
        let path = PathBuf::from(crate::source::display_path(&self.abs_filename(spec)));
        if let Some(v) = self.yaml.get(&path) {
            return Ok(v.clone());
        }
        let source = self
            .read(&path)
            .map_err(|e| EvalError::new(format!("cannot load YAML: {e}")))?;
        let text = source.text().to_string();
        let file = self.add_text_file(source);
        let mut unit = |expression: &str| -> Result<f64, String> {
            let parsed = expr::parse(expression.trim()).map_err(|e| e.message)?;
            let mut env = GlobalEnv;
            match Evaluator::new(&mut env).eval(&parsed) {
                Ok(v) => v
                    .as_number()
                    .map(|n| n.to_f64())
                    .ok_or_else(|| format!("'{expression}' is not a number")),
                Err(e) => Err(e.message),
            }
        };
        let mut lists = Vec::new();
        let parsed = yaml::parse(&text, file, &mut lists, &mut unit);
        for (address, items) in lists {
            self.yaml_lists.insert(address, (file, items));
        }
        match parsed {
            Ok(v) => {
                self.yaml.insert(path, v.clone());
                Ok(v)
            }
            Err(e) => {
                let at = e.offset.unwrap_or(0) as u32;
                self.pending = Some(self.err(file, at..at, format!("YAML: {}", e.message)));
                Err(EvalError::new(PENDING))
            }
        }
    }
}

/// Names in `${...}`: the scope chain of the expansion.
pub(super) struct ScopeEnv<'x, 'o> {
    pub(super) ex: &'x mut Expander<'o>,
    /// The scope the expression is in.
    pub(super) scope: ScopeRef,
}

/// Python's NameError.
pub(super) fn undefined(name: &str) -> EvalError {
    EvalError::new(format!("name '{name}' is not defined"))
}

impl ScopeEnv<'_, '_> {
    fn get(&mut self, scope: &ScopeRef, name: &str) -> Result<Value, EvalError> {
        if name.starts_with("__") {
            return Err(EvalError::new(format!("use of invalid name '{name}'")));
        }
        match self.ex.lookup(scope, name) {
            Ok(Some((v, _))) => Ok(v),
            Ok(None) => Err(undefined(name)),
            Err(e) => {
                self.ex.pending = Some(e);
                Err(EvalError::new(PENDING))
            }
        }
    }
}

impl Env for ScopeEnv<'_, '_> {
    fn lookup(&mut self, name: &str) -> Result<Value, EvalError> {
        let scope = self.scope.clone();
        self.get(&scope, name)
    }

    fn scope_lookup(&mut self, ns: &Namespace, name: &str) -> Result<Value, EvalError> {
        match namespace_scope(ns) {
            Some(scope) => self.get(&scope, name),
            None => Err(undefined(name)),
        }
    }

    fn load_yaml(&mut self, path: &str) -> Result<Value, EvalError> {
        self.ex.load_yaml(path)
    }

    fn arg(&mut self, name: &str) -> Result<Value, EvalError> {
        self.ex
            .args
            .get(name)
            .map(|(v, _)| Value::str(v))
            .ok_or_else(|| EvalError::new(format!("KeyError: '{name}' (no such xacro argument)")))
    }

    fn abs_filename(&mut self, path: &str) -> String {
        self.ex.abs_filename(path).display().to_string()
    }

    fn message(&mut self, kind: &str, text: &str) {
        let file = self.ex.current_file();
        let message = if kind == "print_location" {
            self.ex.location_lines()
        } else {
            format!("{kind}: {text}")
        };
        self.ex.warnings.push(Warning {
            message,
            file,
            span: 0..0,
            frame: self.ex.frame,
        });
    }

    fn extension(&mut self, _: Builtin, _: &[Value]) -> Result<Value, EvalError> {
        Err(EvalError::new("only available in $(eval ...)"))
    }
}

/// Names in `$(eval ...)`: the arguments, read as numbers or booleans where
/// they are ones, and roslaunch's functions.
pub(super) struct ExtensionEnv<'x, 'o> {
    pub(super) ex: &'x mut Expander<'o>,
}

impl Env for ExtensionEnv<'_, '_> {
    fn lookup(&mut self, name: &str) -> Result<Value, EvalError> {
        if let Some(f) = eval::eval_function(name) {
            return Ok(f);
        }
        if let Some(v) = eval::eval_extension_global(name) {
            return Ok(v);
        }
        if let Some((v, _)) = self.ex.args.get(name) {
            return Ok(convert_auto(v));
        }
        eval::python_builtin(name).ok_or_else(|| undefined(name))
    }

    fn scope_lookup(&mut self, _: &Namespace, name: &str) -> Result<Value, EvalError> {
        Err(undefined(name))
    }

    fn load_yaml(&mut self, _: &str) -> Result<Value, EvalError> {
        Err(undefined("load_yaml"))
    }

    fn arg(&mut self, name: &str) -> Result<Value, EvalError> {
        Err(undefined(name))
    }

    fn abs_filename(&mut self, path: &str) -> String {
        path.to_string()
    }

    fn message(&mut self, _: &str, _: &str) {}

    fn extension(&mut self, f: Builtin, args: &[Value]) -> Result<Value, EvalError> {
        let text = |i: usize| -> Result<String, EvalError> {
            match args.get(i) {
                Some(Value::Str(s)) => Ok(s.to_string()),
                Some(other) => Ok(other.to_py_str()),
                None => Err(EvalError::new(format!("{}() needs an argument", f.name()))),
            }
        };
        match f {
            Builtin::ExtArg => {
                let name = text(0)?;
                self.ex
                    .args
                    .get(&name)
                    .map(|(v, _)| convert_auto(v))
                    .ok_or_else(|| {
                        EvalError::new(format!("undefined substitution argument {name}"))
                    })
            }
            Builtin::ExtDirname => {
                let file = &self.ex.files[self.ex.current_file() as usize];
                let dir = file.source.path().parent().unwrap_or(Path::new(""));
                Ok(Value::str(&absolute(dir).display().to_string()))
            }
            Builtin::ExtEnv | Builtin::ExtOptenv if self.ex.options.no_env => Err(EvalError::new(
                format!("{}(): {}", f.name(), crate::xacro::NO_ENV),
            )),
            Builtin::ExtEnv => {
                let name = text(0)?;
                std::env::var(&name)
                    .map(|v| Value::str(&v))
                    .map_err(|_| EvalError::new(format!("environment variable {name} is not set")))
            }
            Builtin::ExtOptenv => {
                let name = text(0)?;
                let default = if args.len() > 1 {
                    text(1)?
                } else {
                    String::new()
                };
                Ok(Value::str(&std::env::var(&name).unwrap_or(default)))
            }
            _ => {
                let name = text(0)?;
                self.ex
                    .find(&name)
                    .map(|p| Value::str(&p))
                    .map_err(EvalError::new)
            }
        }
    }
}

/// Only xacro's globals (the expressions of YAML unit tags).
pub(super) struct GlobalEnv;

impl Env for GlobalEnv {
    fn lookup(&mut self, name: &str) -> Result<Value, EvalError> {
        eval::global(name).ok_or_else(|| undefined(name))
    }
    fn scope_lookup(&mut self, _: &Namespace, name: &str) -> Result<Value, EvalError> {
        Err(undefined(name))
    }
    fn load_yaml(&mut self, _: &str) -> Result<Value, EvalError> {
        Err(undefined("load_yaml"))
    }
    fn arg(&mut self, name: &str) -> Result<Value, EvalError> {
        Err(undefined(name))
    }
    fn abs_filename(&mut self, path: &str) -> String {
        path.to_string()
    }
    fn message(&mut self, _: &str, _: &str) {}
    fn extension(&mut self, _: Builtin, _: &[Value]) -> Result<Value, EvalError> {
        Err(EvalError::new("only available in $(eval ...)"))
    }
}
