//! Lexing a text into its literal pieces and its `${...}` and `$(...)`
//! substitutions, as Python xacro's `QuickLexer` does with its four
//! patterns (`$$` escapes the next `{` or `(`).
//!
//! Owns the token boundaries only; what a substitution means is
//! `substitute`'s.

use std::ops::Range;

/// One token of a text (`QuickLexer` with xacro's four patterns).
pub(super) enum Token {
    Text(Range<usize>),
    /// `$$...{` or `$$...(`: the text less one `$`.
    Escaped(Range<usize>),
    Expr(Range<usize>),
    Extension(Range<usize>),
}

/// The tokens of `text`, or the offset of an unterminated `${`/`$(`
/// (or a `$$` run before something else).
pub(super) fn lex(text: &str) -> Result<Vec<Token>, usize> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'$' {
            let run = b[i..].iter().take_while(|&&c| c == b'$').count();
            if run >= 2 && matches!(b.get(i + run), Some(b'{' | b'(')) {
                out.push(Token::Escaped(i + 1..i + run + 1));
                i += run + 1;
                continue;
            }
            if run == 1 {
                match b.get(i + 1) {
                    Some(b'{') => {
                        if let Some(j) = text[i + 2..].find('}') {
                            out.push(Token::Expr(i + 2..i + 2 + j));
                            i += j + 3;
                            continue;
                        }
                        return Err(i);
                    }
                    Some(b'(') => {
                        if let Some(j) = text[i + 2..].find(')') {
                            out.push(Token::Extension(i + 2..i + 2 + j));
                            i += j + 3;
                            continue;
                        }
                        return Err(i);
                    }
                    None => {
                        out.push(Token::Text(i..i + 1));
                        i += 1;
                        continue;
                    }
                    Some(_) => {
                        let len = text[i + 1..]
                            .find(['{', '(', '$'])
                            .unwrap_or(text.len() - i - 1);
                        out.push(Token::Text(i..i + 1 + len));
                        i += 1 + len;
                        continue;
                    }
                }
            }
            return Err(i);
        }
        let len = text[i..].find('$').unwrap_or(text.len() - i);
        out.push(Token::Text(i..i + len));
        i += len;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_tokens_follow_xacro_lexer() {
        let kinds = |s: &str| -> Vec<String> {
            match lex(s) {
                Ok(t) => t
                    .iter()
                    .map(|t| match t {
                        Token::Text(r) => format!("T{}", &s[r.clone()]),
                        Token::Escaped(r) => format!("E{}", &s[r.clone()]),
                        Token::Expr(r) => format!("X{}", &s[r.clone()]),
                        Token::Extension(r) => format!("A{}", &s[r.clone()]),
                    })
                    .collect(),
                Err(at) => vec![format!("err@{at}")],
            }
        };
        assert_eq!(kinds("a ${b} $(c d)"), ["Ta ", "Xb", "T ", "Ac d"]);
        assert_eq!(kinds("$${x}"), ["E${", "Tx}"]);
        assert_eq!(kinds("5$"), ["T5", "T$"]);
        assert_eq!(kinds("$a"), ["T$a"]);
        assert_eq!(kinds("${x"), ["err@0"]);
        assert_eq!(kinds("$$a"), ["err@0"]);
    }
}
