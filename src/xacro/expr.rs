//! The Python expressions inside `${...}`: a tokenizer and a Pratt parser
//! for the expression grammar of Python 3 that xacro evaluates.
//!
//! Owns the syntax only (an [`Expr`] tree with byte offsets into the
//! expression text); `eval` gives it meaning. Statements, `lambda`,
//! f-strings, `await` and the walrus operator are refused with a message
//! that says so: no xacro file we know uses them, and nothing is executed.
//!
//! Why our own parser: the Python parser crates are either unmaintained
//! (rustpython-parser 0.4, archived with a LALRPOP table and a bigint
//! dependency) or an unofficial copy of ruff's full Python 3.14 grammar
//! that needs a newer Rust than ours; xacro needs one expression of about
//! fifteen precedence levels, which this file parses in a few hundred lines.

use std::fmt;

use super::value::Value;

/// A parsed expression; `at` fields are byte offsets into its text.
#[derive(Debug, Clone)]
pub enum Expr {
    Const(Value),
    Name(String),
    Attr(Box<Expr>, String),
    Index(Box<Expr>, Box<Expr>),
    Slice(Box<Expr>, [Option<Box<Expr>>; 3]),
    Call(Box<Expr>, Vec<Arg>),
    Unary(UnaryOp, Box<Expr>),
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    Compare(Box<Expr>, Vec<(CompareOp, Expr)>),
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
    Not(Box<Expr>),
    IfElse(Box<Expr>, Box<Expr>, Box<Expr>),
    List(Vec<Expr>),
    Tuple(Vec<Expr>),
    Dict(Vec<(Expr, Expr)>),
    /// `[elt for target in iter if cond ...]` (and generator expressions).
    Comprehension(Box<Comprehension>),
}

#[derive(Debug, Clone)]
pub struct Comprehension {
    pub element: Expr,
    pub clauses: Vec<(Vec<String>, Expr, Vec<Expr>)>,
}

#[derive(Debug, Clone)]
pub enum Arg {
    Positional(Expr),
    Keyword(String, Expr),
    Star(Expr),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnaryOp {
    Neg,
    Pos,
    Invert,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    FloorDiv,
    Mod,
    Pow,
    BitAnd,
    BitOr,
    BitXor,
    Shl,
    Shr,
}

impl BinaryOp {
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::FloorDiv => "//",
            BinaryOp::Mod => "%",
            BinaryOp::Pow => "**",
            BinaryOp::BitAnd => "&",
            BinaryOp::BitOr => "|",
            BinaryOp::BitXor => "^",
            BinaryOp::Shl => "<<",
            BinaryOp::Shr => ">>",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CompareOp {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
    In,
    NotIn,
    Is,
    IsNot,
}

/// A syntax error at a byte offset of the expression text.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntaxError {
    pub message: String,
    pub at: usize,
}

impl fmt::Display for SyntaxError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Name(String),
    Int(i64),
    Float(f64),
    Str(String),
    Op(&'static str),
    End,
}

const OPS: &[&str] = &[
    "**=", "//=", ">>=", "<<=", "...", "**", "//", "<<", ">>", "<=", ">=", "==", "!=", "->", ":=",
    "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "+", "-", "*", "/", "%", "@", "&", "|", "^",
    "~", "<", ">", "(", ")", "[", "]", "{", "}", ",", ":", ".", ";", "=",
];

fn err<T>(at: usize, message: impl Into<String>) -> Result<T, SyntaxError> {
    Err(SyntaxError {
        message: message.into(),
        at,
    })
}

fn tokenize(text: &str) -> Result<Vec<(Tok, usize)>, SyntaxError> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        if c == b'\\' && bytes.get(i + 1) == Some(&b'\n') {
            i += 2;
            continue;
        }
        if c == b'#' {
            // A comment runs to the end of the line.
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        let start = i;
        if c.is_ascii_digit() || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let (tok, len) = number(&text[i..]).ok_or(SyntaxError {
                message: "invalid number literal".into(),
                at: i,
            })?;
            out.push((tok, start));
            i += len;
            continue;
        }
        if c == b'_' || c.is_ascii_alphabetic() || c >= 0x80 {
            let len = text[i..]
                .char_indices()
                .find(|(_, ch)| !(ch.is_alphanumeric() || *ch == '_'))
                .map_or(text.len() - i, |(j, _)| j);
            let word = &text[i..i + len];
            let next = bytes.get(i + len).copied();
            if matches!(next, Some(b'\'' | b'"')) {
                let lower = word.to_ascii_lowercase();
                match lower.as_str() {
                    "r" | "u" => {
                        let (s, slen) = string(&text[i + len..], lower == "r", i + len)?;
                        out.push((Tok::Str(s), start));
                        i += len + slen;
                        continue;
                    }
                    "f" | "rf" | "fr" => return err(i, "f-strings are not supported"),
                    "b" | "rb" | "br" => return err(i, "bytes literals are not supported"),
                    _ => {}
                }
            }
            out.push((Tok::Name(word.to_string()), start));
            i += len;
            continue;
        }
        if c == b'\'' || c == b'"' {
            let (s, len) = string(&text[i..], false, i)?;
            out.push((Tok::Str(s), start));
            i += len;
            continue;
        }
        match OPS.iter().find(|op| text[i..].starts_with(**op)) {
            Some(op) => {
                out.push((Tok::Op(op), start));
                i += op.len();
            }
            None => {
                let ch = text[i..].chars().next().unwrap_or('?');
                return err(i, format!("invalid character '{ch}'"));
            }
        }
    }
    out.push((Tok::End, text.len()));
    Ok(out)
}

/// A number literal at the start of `s`: the token and its length.
fn number(s: &str) -> Option<(Tok, usize)> {
    let b = s.as_bytes();
    if b[0] == b'0' && b.len() > 1 && matches!(b[1] | 0x20, b'x' | b'o' | b'b') {
        let radix = match b[1] | 0x20 {
            b'x' => 16,
            b'o' => 8,
            _ => 2,
        };
        let len = 2 + s[2..]
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(s.len() - 2);
        let digits: String = s[2..len].chars().filter(|c| *c != '_').collect();
        return Some((Tok::Int(i64::from_str_radix(&digits, radix).ok()?), len));
    }
    let mut i = 0;
    let digits = |i: &mut usize| {
        while *i < b.len() && (b[*i].is_ascii_digit() || b[*i] == b'_') {
            *i += 1;
        }
    };
    digits(&mut i);
    let mut float = false;
    if i < b.len() && b[i] == b'.' {
        float = true;
        i += 1;
        digits(&mut i);
    }
    if i < b.len() && (b[i] | 0x20) == b'e' {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            float = true;
            i = j;
            digits(&mut i);
        }
    }
    if i < b.len() && (b[i] | 0x20) == b'j' {
        return None; // complex numbers
    }
    if i < b.len() && (b[i].is_ascii_alphabetic() || b[i] == b'_') {
        return None;
    }
    let text: String = s[..i].chars().filter(|c| *c != '_').collect();
    if float {
        Some((Tok::Float(text.parse().ok()?), i))
    } else {
        // Python refuses leading zeros on non-zero decimals (`012`).
        if text.len() > 1 && text.starts_with('0') && text.chars().any(|c| c != '0') {
            return None;
        }
        match text.parse::<i64>() {
            Ok(v) => Some((Tok::Int(v), i)),
            // Beyond i64: keep the value as Python would print it in a float.
            Err(_) => Some((Tok::Float(text.parse().ok()?), i)),
        }
    }
}

/// A string literal at the start of `s` (which starts with its quote):
/// the decoded text and the literal's length. `offset` locates errors.
fn string(s: &str, raw: bool, offset: usize) -> Result<(String, usize), SyntaxError> {
    let quote = s.as_bytes()[0];
    let triple = s.len() >= 3 && s.as_bytes()[1] == quote && s.as_bytes()[2] == quote;
    let open = if triple { 3 } else { 1 };
    let mut out = String::new();
    let mut chars = s[open..].char_indices().peekable();
    while let Some((i, c)) = chars.next() {
        let at = open + i;
        if c as u32 == u32::from(quote) {
            if !triple {
                return Ok((out, at + 1));
            }
            if s[at..].starts_with(&s[..3]) {
                return Ok((out, at + 3));
            }
            out.push(c);
            continue;
        }
        if c == '\n' && !triple {
            break;
        }
        if c != '\\' {
            out.push(c);
            continue;
        }
        let Some((_, e)) = chars.next() else { break };
        if raw {
            out.push('\\');
            out.push(e);
            continue;
        }
        match e {
            '\n' => {}
            '\\' => out.push('\\'),
            '\'' => out.push('\''),
            '"' => out.push('"'),
            'n' => out.push('\n'),
            't' => out.push('\t'),
            'r' => out.push('\r'),
            'a' => out.push('\x07'),
            'b' => out.push('\x08'),
            'f' => out.push('\x0c'),
            'v' => out.push('\x0b'),
            '0'..='7' => {
                let mut v = e.to_digit(8).unwrap_or(0);
                for _ in 0..2 {
                    match chars.peek() {
                        Some((_, d @ '0'..='7')) => {
                            v = v * 8 + d.to_digit(8).unwrap_or(0);
                            chars.next();
                        }
                        _ => break,
                    }
                }
                out.push(char::from_u32(v).unwrap_or('\u{fffd}'));
            }
            'x' | 'u' | 'U' => {
                let n = match e {
                    'x' => 2,
                    'u' => 4,
                    _ => 8,
                };
                let mut v = 0u32;
                for _ in 0..n {
                    match chars.next().and_then(|(_, d)| d.to_digit(16)) {
                        Some(d) => v = v * 16 + d,
                        None => return err(offset + at, "truncated \\x, \\u or \\U escape"),
                    }
                }
                match char::from_u32(v) {
                    Some(ch) => out.push(ch),
                    None => return err(offset + at, "invalid unicode escape"),
                }
            }
            other => {
                out.push('\\');
                out.push(other);
            }
        }
    }
    err(offset, "unterminated string literal")
}

struct Parser {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    depth: usize,
}

/// Nesting beyond this is refused (a bound on recursion, not a grammar rule).
const MAX_DEPTH: usize = 200;

/// Parses one expression (a bare `a, b` is a tuple, as in `eval`).
pub fn parse(text: &str) -> Result<Expr, SyntaxError> {
    let mut p = Parser {
        toks: tokenize(text)?,
        pos: 0,
        depth: 0,
    };
    if p.peek() == &Tok::End {
        return err(0, "empty expression");
    }
    let e = p.expr_list()?;
    match p.peek() {
        Tok::End => Ok(e),
        _ => err(p.at(), "invalid syntax"),
    }
}

impl Parser {
    fn peek(&self) -> &Tok {
        &self.toks[self.pos].0
    }

    fn at(&self) -> usize {
        self.toks[self.pos].1
    }

    fn next(&mut self) -> Tok {
        let t = self.toks[self.pos].0.clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    fn is_op(&self, op: &str) -> bool {
        matches!(self.peek(), Tok::Op(o) if *o == op)
    }

    fn is_word(&self, word: &str) -> bool {
        matches!(self.peek(), Tok::Name(n) if n == word)
    }

    fn eat_op(&mut self, op: &str) -> bool {
        if self.is_op(op) {
            self.next();
            true
        } else {
            false
        }
    }

    fn eat_word(&mut self, word: &str) -> bool {
        if self.is_word(word) {
            self.next();
            true
        } else {
            false
        }
    }

    fn expect_op(&mut self, op: &str) -> Result<(), SyntaxError> {
        if self.eat_op(op) {
            Ok(())
        } else {
            err(self.at(), format!("expected '{op}'"))
        }
    }

    fn enter(&mut self) -> Result<(), SyntaxError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return err(self.at(), "expression nested too deeply");
        }
        Ok(())
    }

    /// `a, b, c` (a tuple when a comma appears) or one expression.
    fn expr_list(&mut self) -> Result<Expr, SyntaxError> {
        let first = self.expr()?;
        if !self.is_op(",") {
            return Ok(first);
        }
        let mut items = vec![first];
        while self.eat_op(",") {
            if self.ends_list() {
                break;
            }
            items.push(self.expr()?);
        }
        Ok(Expr::Tuple(items))
    }

    fn ends_list(&self) -> bool {
        matches!(self.peek(), Tok::End | Tok::Op(")" | "]" | "}" | "=" | ":")) || self.is_word("in")
    }

    /// A full expression: conditional, or `lambda` (refused).
    fn expr(&mut self) -> Result<Expr, SyntaxError> {
        self.enter()?;
        if self.is_word("lambda") {
            return err(self.at(), "lambda is not supported");
        }
        let e = self.or_test()?;
        let e = if self.eat_word("if") {
            let cond = self.or_test()?;
            if !self.eat_word("else") {
                return err(self.at(), "expected 'else' after 'if' expression");
            }
            let other = self.expr()?;
            Expr::IfElse(Box::new(cond), Box::new(e), Box::new(other))
        } else {
            e
        };
        if self.is_op(":=") {
            return err(self.at(), "assignment expressions are not supported");
        }
        self.depth -= 1;
        Ok(e)
    }

    fn or_test(&mut self) -> Result<Expr, SyntaxError> {
        let mut e = self.and_test()?;
        while self.eat_word("or") {
            let r = self.and_test()?;
            e = Expr::Or(Box::new(e), Box::new(r));
        }
        Ok(e)
    }

    fn and_test(&mut self) -> Result<Expr, SyntaxError> {
        let mut e = self.not_test()?;
        while self.eat_word("and") {
            let r = self.not_test()?;
            e = Expr::And(Box::new(e), Box::new(r));
        }
        Ok(e)
    }

    fn not_test(&mut self) -> Result<Expr, SyntaxError> {
        if self.eat_word("not") {
            self.enter()?;
            let e = self.not_test()?;
            self.depth -= 1;
            return Ok(Expr::Not(Box::new(e)));
        }
        self.comparison()
    }

    fn compare_op(&mut self) -> Option<CompareOp> {
        let op = match self.peek() {
            Tok::Op("==") => CompareOp::Eq,
            Tok::Op("!=") => CompareOp::Ne,
            Tok::Op("<") => CompareOp::Lt,
            Tok::Op("<=") => CompareOp::Le,
            Tok::Op(">") => CompareOp::Gt,
            Tok::Op(">=") => CompareOp::Ge,
            Tok::Name(n) if n == "in" => CompareOp::In,
            Tok::Name(n) if n == "is" => {
                self.next();
                return Some(if self.eat_word("not") {
                    CompareOp::IsNot
                } else {
                    CompareOp::Is
                });
            }
            Tok::Name(n) if n == "not" => {
                let next = &self.toks[(self.pos + 1).min(self.toks.len() - 1)].0;
                if !matches!(next, Tok::Name(m) if m == "in") {
                    return None;
                }
                self.next();
                CompareOp::NotIn
            }
            _ => return None,
        };
        self.next();
        Some(op)
    }

    fn comparison(&mut self) -> Result<Expr, SyntaxError> {
        let first = self.binary(0)?;
        let mut rest = Vec::new();
        while let Some(op) = self.compare_op() {
            rest.push((op, self.binary(0)?));
        }
        Ok(if rest.is_empty() {
            first
        } else {
            Expr::Compare(Box::new(first), rest)
        })
    }

    /// Binary operators from `|` (level 0) to `*` (level 5), left-assoc.
    fn binary(&mut self, level: u8) -> Result<Expr, SyntaxError> {
        if level > 5 {
            return self.unary();
        }
        let mut e = self.binary(level + 1)?;
        loop {
            let at = self.at();
            let op = match (level, self.peek()) {
                (0, Tok::Op("|")) => BinaryOp::BitOr,
                (1, Tok::Op("^")) => BinaryOp::BitXor,
                (2, Tok::Op("&")) => BinaryOp::BitAnd,
                (3, Tok::Op("<<")) => BinaryOp::Shl,
                (3, Tok::Op(">>")) => BinaryOp::Shr,
                (4, Tok::Op("+")) => BinaryOp::Add,
                (4, Tok::Op("-")) => BinaryOp::Sub,
                (5, Tok::Op("*")) => BinaryOp::Mul,
                (5, Tok::Op("/")) => BinaryOp::Div,
                (5, Tok::Op("//")) => BinaryOp::FloorDiv,
                (5, Tok::Op("%")) => BinaryOp::Mod,
                (5, Tok::Op("@")) => return err(at, "the @ operator is not supported"),
                _ => return Ok(e),
            };
            self.next();
            let r = self.binary(level + 1)?;
            e = Expr::Binary(op, Box::new(e), Box::new(r));
        }
    }

    fn unary(&mut self) -> Result<Expr, SyntaxError> {
        let op = match self.peek() {
            Tok::Op("-") => UnaryOp::Neg,
            Tok::Op("+") => UnaryOp::Pos,
            Tok::Op("~") => UnaryOp::Invert,
            _ => return self.power(),
        };
        self.next();
        self.enter()?;
        let e = self.unary()?;
        self.depth -= 1;
        Ok(Expr::Unary(op, Box::new(e)))
    }

    fn power(&mut self) -> Result<Expr, SyntaxError> {
        let base = self.postfix()?;
        if self.eat_op("**") {
            self.enter()?;
            let exp = self.unary()?;
            self.depth -= 1;
            return Ok(Expr::Binary(BinaryOp::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn postfix(&mut self) -> Result<Expr, SyntaxError> {
        let mut e = self.atom()?;
        loop {
            if self.eat_op(".") {
                match self.next() {
                    Tok::Name(n) => e = Expr::Attr(Box::new(e), n),
                    _ => return err(self.at(), "expected an attribute name after '.'"),
                }
            } else if self.eat_op("(") {
                let args = self.call_args()?;
                e = Expr::Call(Box::new(e), args);
            } else if self.eat_op("[") {
                e = self.subscript(e)?;
            } else {
                return Ok(e);
            }
        }
    }

    fn call_args(&mut self) -> Result<Vec<Arg>, SyntaxError> {
        let mut args = Vec::new();
        while !self.eat_op(")") {
            if self.eat_op("*") {
                args.push(Arg::Star(self.expr()?));
            } else if self.is_op("**") {
                return err(self.at(), "**kwargs in calls is not supported");
            } else {
                let is_keyword = matches!(self.peek(), Tok::Name(_))
                    && matches!(self.toks.get(self.pos + 1), Some((Tok::Op("="), _)));
                if is_keyword {
                    let Tok::Name(name) = self.next() else {
                        unreachable!()
                    };
                    self.next();
                    args.push(Arg::Keyword(name, self.expr()?));
                } else {
                    let e = self.expr()?;
                    if self.is_word("for") {
                        let generator = self.comprehension(e)?;
                        args.push(Arg::Positional(generator));
                    } else {
                        args.push(Arg::Positional(e));
                    }
                }
            }
            if !self.eat_op(",") {
                self.expect_op(")")?;
                break;
            }
        }
        Ok(args)
    }

    fn subscript(&mut self, target: Expr) -> Result<Expr, SyntaxError> {
        let mut parts: [Option<Box<Expr>>; 3] = [None, None, None];
        let mut slot = 0;
        let mut is_slice = false;
        loop {
            if self.eat_op("]") {
                break;
            }
            if self.eat_op(":") {
                is_slice = true;
                slot += 1;
                if slot > 2 {
                    return err(self.at(), "invalid slice");
                }
                continue;
            }
            if parts[slot].is_some() {
                return err(self.at(), "expected ']'");
            }
            let e = if is_slice {
                self.expr()?
            } else {
                self.expr_list()?
            };
            parts[slot] = Some(Box::new(e));
        }
        if is_slice {
            return Ok(Expr::Slice(Box::new(target), parts));
        }
        match parts[0].take() {
            Some(index) => Ok(Expr::Index(Box::new(target), index)),
            None => err(self.at(), "empty subscript"),
        }
    }

    fn comprehension(&mut self, element: Expr) -> Result<Expr, SyntaxError> {
        let mut clauses = Vec::new();
        while self.eat_word("for") {
            let mut targets = Vec::new();
            loop {
                match self.next() {
                    Tok::Name(n) => targets.push(n),
                    _ => return err(self.at(), "expected a name after 'for'"),
                }
                if !self.eat_op(",") {
                    break;
                }
            }
            if !self.eat_word("in") {
                return err(self.at(), "expected 'in'");
            }
            let iter = self.or_test()?;
            let mut conds = Vec::new();
            while self.eat_word("if") {
                conds.push(self.or_test()?);
            }
            clauses.push((targets, iter, conds));
        }
        Ok(Expr::Comprehension(Box::new(Comprehension {
            element,
            clauses,
        })))
    }

    fn atom(&mut self) -> Result<Expr, SyntaxError> {
        let at = self.at();
        match self.next() {
            Tok::Int(i) => Ok(Expr::Const(Value::Int(i))),
            Tok::Float(f) => Ok(Expr::Const(Value::Float(f))),
            Tok::Str(s) => {
                let mut s = s;
                while let Tok::Str(more) = self.peek() {
                    s.push_str(more);
                    self.next();
                }
                Ok(Expr::Const(Value::str(&s)))
            }
            Tok::Name(n) => match n.as_str() {
                "True" => Ok(Expr::Const(Value::Bool(true))),
                "False" => Ok(Expr::Const(Value::Bool(false))),
                "None" => Ok(Expr::Const(Value::None)),
                "and" | "or" | "not" | "in" | "is" | "if" | "else" | "for" | "lambda"
                | "import" | "def" | "class" | "return" | "yield" | "await" | "async" | "del"
                | "pass" | "while" | "with" | "try" | "except" | "raise" | "from" | "global"
                | "nonlocal" | "assert" | "break" | "continue" | "elif" | "finally" => {
                    err(at, format!("invalid syntax at '{n}'"))
                }
                _ => Ok(Expr::Name(n)),
            },
            Tok::Op("(") => {
                self.enter()?;
                if self.eat_op(")") {
                    self.depth -= 1;
                    return Ok(Expr::Tuple(Vec::new()));
                }
                let first = self.expr()?;
                let e = if self.is_word("for") {
                    self.comprehension(first)?
                } else if self.is_op(",") {
                    let mut items = vec![first];
                    while self.eat_op(",") {
                        if self.is_op(")") {
                            break;
                        }
                        items.push(self.expr()?);
                    }
                    Expr::Tuple(items)
                } else {
                    first
                };
                self.expect_op(")")?;
                self.depth -= 1;
                Ok(e)
            }
            Tok::Op("[") => {
                self.enter()?;
                let mut items = Vec::new();
                if !self.eat_op("]") {
                    let first = self.expr()?;
                    if self.is_word("for") {
                        let c = self.comprehension(first)?;
                        self.expect_op("]")?;
                        self.depth -= 1;
                        return Ok(c);
                    }
                    items.push(first);
                    while self.eat_op(",") {
                        if self.is_op("]") {
                            break;
                        }
                        items.push(self.expr()?);
                    }
                    self.expect_op("]")?;
                }
                self.depth -= 1;
                Ok(Expr::List(items))
            }
            Tok::Op("{") => {
                self.enter()?;
                let mut items = Vec::new();
                while !self.eat_op("}") {
                    let k = self.expr()?;
                    if !self.eat_op(":") {
                        return err(self.at(), "set literals are not supported");
                    }
                    let v = self.expr()?;
                    items.push((k, v));
                    if !self.eat_op(",") {
                        self.expect_op("}")?;
                        break;
                    }
                }
                self.depth -= 1;
                Ok(Expr::Dict(items))
            }
            Tok::End => err(at, "unexpected end of expression"),
            Tok::Op(op) => err(at, format!("invalid syntax at '{op}'")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(e: &Expr) -> String {
        match e {
            Expr::Const(v) => v.repr(),
            Expr::Name(n) => n.clone(),
            Expr::Attr(t, n) => format!("{}.{n}", shape(t)),
            Expr::Index(t, i) => format!("{}[{}]", shape(t), shape(i)),
            Expr::Binary(op, a, b) => format!("({} {} {})", shape(a), op.symbol(), shape(b)),
            Expr::Unary(UnaryOp::Neg, a) => format!("(-{})", shape(a)),
            Expr::Compare(a, rest) => format!("cmp({} {})", shape(a), rest.len()),
            Expr::IfElse(c, a, b) => format!("({} if {} else {})", shape(a), shape(c), shape(b)),
            Expr::Tuple(items) => format!("tuple{}", items.len()),
            Expr::Call(f, args) => format!("{}({})", shape(f), args.len()),
            _ => "?".into(),
        }
    }

    #[test]
    fn precedence_follows_python() {
        for (text, expected) in [
            ("1 + 2 * 3", "(1 + (2 * 3))"),
            ("-2 ** 2", "(-(2 ** 2))"),
            ("2 ** -1", "(2 ** (-1))"),
            ("2 ** 3 ** 2", "(2 ** (3 ** 2))"),
            ("a.b[0].c", "a.b[0].c"),
            ("x if c else y", "(x if c else y)"),
            ("1, 2", "tuple2"),
            ("f(1, k=2)", "f(2)"),
            ("a < b < c", "cmp(a 2)"),
            ("10 // 3 % 2", "((10 // 3) % 2)"),
            ("1.5e-3", "0.0015"),
            ("'a' 'b'", "'ab'"),
        ] {
            assert_eq!(shape(&parse(text).unwrap()), expected, "{text}");
        }
    }

    #[test]
    fn refusals_are_located() {
        assert_eq!(parse("1 +").unwrap_err().at, 3);
        assert!(parse("lambda x: x").unwrap_err().message.contains("lambda"));
        assert!(parse("f'x'").unwrap_err().message.contains("f-strings"));
        assert!(parse("'abc").is_err());
        assert!(parse("(((((").is_err());
        assert!(parse(&"(".repeat(500)).is_err());
    }
}
