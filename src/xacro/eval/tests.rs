//! Expressions evaluated as Python xacro 2.1.1 evaluates them.

use super::*;
use crate::xacro::expr::parse;

struct NoEnv;

impl Env for NoEnv {
    fn lookup(&mut self, name: &str) -> Result<Value> {
        global(name).ok_or_else(|| EvalError::new(format!("name '{name}' is not defined")))
    }
    fn scope_lookup(&mut self, _: &Namespace, name: &str) -> Result<Value> {
        self.lookup(name)
    }
    fn load_yaml(&mut self, _: &str) -> Result<Value> {
        fail("no files here")
    }
    fn arg(&mut self, name: &str) -> Result<Value> {
        fail(format!("no arg {name}"))
    }
    fn abs_filename(&mut self, path: &str) -> String {
        path.to_string()
    }
    fn message(&mut self, _: &str, _: &str) {}
    fn extension(&mut self, _: Builtin, _: &[Value]) -> Result<Value> {
        fail("no extensions here")
    }
}

fn run(text: &str) -> String {
    let e = parse(text).unwrap_or_else(|e| panic!("{text}: {e}"));
    let mut env = NoEnv;
    match Evaluator::new(&mut env).eval(&e) {
        Ok(v) => v.to_py_str(),
        Err(e) => format!("error: {}", e.message),
    }
}

/// Each line: the expression and what Python xacro 2.1.1 writes for it
/// (checked with `xacro` from PyPI on this machine).
#[test]
fn expressions_evaluate_as_python_xacro_does() {
    for (text, expected) in [
        (
            "'%.3f %s %d %5.2f|%-4d|%r' % (1.23456, 'a', 3.9, 2, 7, 'x')",
            "1.235 a 3  2.00|7   |'x'",
        ),
        ("7 // -2", "-4"),
        ("-7 % 3", "2"),
        ("7.5 // 2", "3.0"),
        ("-7.5 % 2", "0.5"),
        ("2**0.5", "1.4142135623730951"),
        ("10/4", "2.5"),
        ("round(0.5)", "0"),
        ("round(1.5)", "2"),
        ("round(-2.5)", "-2"),
        ("round(2.5, 0)", "2.0"),
        ("round(2.675, 2)", "2.67"),
        ("int(-2.7)", "-2"),
        ("int('  12 ')", "12"),
        ("float('1e3')", "1000.0"),
        ("str(1e100)", "1e+100"),
        ("'%g' % 1e-5", "1e-05"),
        (
            "'%g %g %G' % (123456789.0, 0.0001, 1e20)",
            "1.23457e+08 0.0001 1E+20",
        ),
        ("'%e' % 12345.678", "1.234568e+04"),
        ("'%x %o %05d %+d' % (255, 8, 42, 5)", "ff 10 00042 +5"),
        ("'%s' % [1,2]", "[1, 2]"),
        ("max([1,3,2])", "3"),
        ("max(1, 2.0)", "2.0"),
        ("min('b','a')", "a"),
        ("sorted([3,1,2], reverse=True)", "[3, 2, 1]"),
        ("list(map(str, [1,2]))", "['1', '2']"),
        ("'a,b'.split(',')", "['a', 'b']"),
        ("' x '.strip()", "x"),
        ("'abc'[::-1]", "cba"),
        ("[1,2,3][-1]", "3"),
        ("'abc'[1:]", "bc"),
        ("3 in [1,2,3]", "True"),
        ("'x' in 'xyz'", "True"),
        ("not 0", "True"),
        ("1 and 2", "2"),
        ("0 or 'z'", "z"),
        ("1 < 2 < 3", "True"),
        ("True + 1", "2"),
        ("2 * 'ab'", "abab"),
        ("[1] * 3", "[1, 1, 1]"),
        ("[1] + [2]", "[1, 2]"),
        ("abs(-1)", "error: name 'abs' is not defined"),
        ("math.pi", "3.141592653589793"),
        ("pi/2", "1.5707963267948966"),
        ("e", "2.718281828459045"),
        ("math.floor(-2.5)", "-3"),
        ("math.ceil(2.1)", "3"),
        ("radians(180)", "3.141592653589793"),
        ("degrees(pi)", "180.0"),
        ("math.log(8, 2)", "3.0"),
        ("math.pow(2, 3)", "8.0"),
        ("math.fmod(-7, 3)", "-1.0"),
        ("math.factorial(5)", "120"),
        ("math.hypot(3,4)", "5.0"),
        ("math.isclose(1, 1.0000000001)", "True"),
        ("math.trunc(-2.5)", "-2"),
        ("float('nan')", "nan"),
        ("-0.0", "-0.0"),
        ("1e308*10", "inf"),
        ("int(True)", "1"),
        ("bool('')", "False"),
        ("str(None)", "None"),
        ("python.sum([1,2.5])", "3.5"),
        ("python.abs(-3)", "3"),
        ("list(python.zip([1,2],[3,4]))", "[(1, 3), (2, 4)]"),
        ("list(python.enumerate('ab'))", "[(0, 'a'), (1, 'b')]"),
        ("list(python.reversed([1,2]))", "[2, 1]"),
        ("python.any([0,1])", "True"),
        ("python.tuple([1])", "(1,)"),
        ("range(1,10,3)", "range(1, 10, 3)"),
        ("list(range(3))", "[0, 1, 2]"),
        ("dict(a=1)", "{'a': 1}"),
        ("list('ab')", "['a', 'b']"),
        ("xacro.tokenize('a b,c;d')", "['a', 'b', 'c', 'd']"),
        ("python.ord('a')", "97"),
        ("(1,2) + (3,)", "(1, 2, 3)"),
        ("'x'.upper()", "X"),
        ("'%%'%()", "%"),
        ("'%s'%1.0", "1.0"),
        ("'%d'%2.5", "2"),
        ("str(0.1+0.2)", "0.30000000000000004"),
        ("1 if 0 else 2", "2"),
        ("None", "None"),
        ("1==1.0", "True"),
        ("[x*2 for x in range(3)]", "[0, 2, 4]"),
        ("python.sum(x for x in [1,2])", "3"),
        ("sum(x for x in [1,2])", "error: name 'sum' is not defined"),
        ("repr('a')", "error: name 'repr' is not defined"),
        ("-2**62", "-4611686018427387904"),
        ("'xyz'.split(' ')[0]", "xyz"),
        ("'0 0 1'.split()", "['0', '0', '1']"),
        ("1/0", "error: division by zero"),
        ("[1][5]", "error: list index out of range"),
        (
            "1 + 'a'",
            "error: unsupported operand type(s) for +: 'int' and 'str'",
        ),
    ] {
        assert_eq!(run(text), expected, "{text}");
    }
}
