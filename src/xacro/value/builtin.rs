//! The functions expressions may call, a closed list: one table gives each
//! its variant, the name a program writes and the namespaces it is seen in,
//! and the enum, `name()` and the lookup by name are all derived from it.
//!
//! Owns the names only; what each function does is `eval`'s, and the
//! names that are not functions (`pi`, `True`, the modules) are looked up
//! there too.

/// Where a program can see a builtin by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// xacro's global symbols (`create_global_symbols`), bare in `${...}`.
    Global,
    /// `math.name`.
    Math,
    /// `python.name`.
    Python,
    /// `xacro.name`.
    Xacro,
    /// Bare in `$(eval ...)` (roslaunch's `_eval_dict`), besides `Functions`.
    Eval,
    /// roslaunch's substitution functions, which only `$(eval ...)` has.
    Functions,
}

use Space::{Eval, Functions, Global, Math, Python, Xacro};

/// Python builtins that `${...}`, `python.` and `$(eval ...)` all see.
const EVERYWHERE: &[Space] = &[Global, Python, Eval];
/// Python builtins that `${...}` and `python.` see.
const GLOBAL_PYTHON: &[Space] = &[Global, Python];
/// Python builtins seen only through `python.`.
const PYTHON: &[Space] = &[Python];
/// `math`'s functions: xacro and roslaunch put them at global scope too.
const MATH: &[Space] = &[Global, Math, Eval];
/// xacro's functions that are also (deprecated) globals.
const XACRO_GLOBAL: &[Space] = &[Global, Xacro];
/// xacro's functions seen only through `xacro.`.
const XACRO: &[Space] = &[Xacro];
/// `$(eval ...)`'s own functions.
const FUNCTIONS: &[Space] = &[Functions];

macro_rules! builtins {
    ($($variant:ident => $name:literal in $spaces:ident,)*) => {
        /// The functions expressions may call, a closed list.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Builtin { $($variant,)* }

        impl Builtin {
            /// Every builtin, in table order.
            const ALL: &'static [Builtin] = &[$(Builtin::$variant,)*];

            /// The name a program calls it by.
            pub fn name(self) -> &'static str {
                match self { $(Builtin::$variant => $name,)* }
            }

            /// Where it is seen.
            fn spaces(self) -> &'static [Space] {
                match self { $(Builtin::$variant => $spaces,)* }
            }
        }
    };
}

builtins! {
    List => "list" in EVERYWHERE,
    Dict => "dict" in EVERYWHERE,
    Map => "map" in EVERYWHERE,
    Len => "len" in GLOBAL_PYTHON,
    Str => "str" in EVERYWHERE,
    Float => "float" in EVERYWHERE,
    Int => "int" in EVERYWHERE,
    Bool => "bool" in GLOBAL_PYTHON,
    Min => "min" in GLOBAL_PYTHON,
    Max => "max" in GLOBAL_PYTHON,
    Round => "round" in GLOBAL_PYTHON,
    Sorted => "sorted" in GLOBAL_PYTHON,
    Range => "range" in GLOBAL_PYTHON,
    Abs => "abs" in PYTHON,
    All => "all" in PYTHON,
    Any => "any" in PYTHON,
    Divmod => "divmod" in PYTHON,
    Enumerate => "enumerate" in PYTHON,
    Filter => "filter" in PYTHON,
    Ord => "ord" in PYTHON,
    Repr => "repr" in PYTHON,
    Reversed => "reversed" in PYTHON,
    Sum => "sum" in PYTHON,
    Tuple => "tuple" in PYTHON,
    Zip => "zip" in PYTHON,
    Set => "set" in PYTHON,
    Sin => "sin" in MATH,
    Cos => "cos" in MATH,
    Tan => "tan" in MATH,
    Asin => "asin" in MATH,
    Acos => "acos" in MATH,
    Atan => "atan" in MATH,
    Atan2 => "atan2" in MATH,
    Sinh => "sinh" in MATH,
    Cosh => "cosh" in MATH,
    Tanh => "tanh" in MATH,
    Asinh => "asinh" in MATH,
    Acosh => "acosh" in MATH,
    Atanh => "atanh" in MATH,
    Sqrt => "sqrt" in MATH,
    Cbrt => "cbrt" in MATH,
    Exp => "exp" in MATH,
    Exp2 => "exp2" in MATH,
    Expm1 => "expm1" in MATH,
    Log => "log" in MATH,
    Log10 => "log10" in MATH,
    Log2 => "log2" in MATH,
    Log1p => "log1p" in MATH,
    Pow => "pow" in MATH,
    Fabs => "fabs" in MATH,
    Floor => "floor" in MATH,
    Ceil => "ceil" in MATH,
    Trunc => "trunc" in MATH,
    Fmod => "fmod" in MATH,
    Hypot => "hypot" in MATH,
    Degrees => "degrees" in MATH,
    Radians => "radians" in MATH,
    Copysign => "copysign" in MATH,
    Isnan => "isnan" in MATH,
    Isinf => "isinf" in MATH,
    Isfinite => "isfinite" in MATH,
    Factorial => "factorial" in MATH,
    Gcd => "gcd" in MATH,
    Isclose => "isclose" in MATH,
    Fsum => "fsum" in MATH,
    Prod => "prod" in MATH,
    Dist => "dist" in MATH,
    Modf => "modf" in MATH,
    LoadYaml => "load_yaml" in XACRO_GLOBAL,
    AbsFilename => "abs_filename" in XACRO_GLOBAL,
    Dotify => "dotify" in XACRO_GLOBAL,
    Arg => "arg" in XACRO,
    Message => "message" in XACRO,
    Warning => "warning" in XACRO,
    Error => "error" in XACRO,
    PrintLocation => "print_location" in XACRO,
    Fatal => "fatal" in XACRO,
    Tokenize => "tokenize" in XACRO,
    ExtArg => "arg" in FUNCTIONS,
    ExtDirname => "dirname" in FUNCTIONS,
    ExtEnv => "env" in FUNCTIONS,
    ExtOptenv => "optenv" in FUNCTIONS,
    ExtFind => "find" in FUNCTIONS,
}

impl Builtin {
    /// The builtin called `name` in `space` (names repeat across spaces:
    /// `xacro.arg` is not `$(eval arg(...))`).
    pub fn named(space: Space, name: &str) -> Option<Builtin> {
        Self::ALL
            .iter()
            .copied()
            .find(|b| b.name() == name && b.spaces().contains(&space))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_means_one_builtin_in_each_space() {
        for b in Builtin::ALL {
            for &space in b.spaces() {
                assert_eq!(Builtin::named(space, b.name()), Some(*b), "{}", b.name());
            }
        }
        assert_eq!(Builtin::named(Space::Xacro, "arg"), Some(Builtin::Arg));
        assert_eq!(
            Builtin::named(Space::Functions, "arg"),
            Some(Builtin::ExtArg)
        );
        assert_eq!(Builtin::named(Space::Global, "abs"), None);
    }
}
