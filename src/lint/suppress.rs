//! Inline suppressions, as XML comments in the checked files.
//!
//! `<!-- urdf-tool: ignore U207, tiny-inertia -->` silences those rules on
//! the element that follows the comment (its next sibling) and everything
//! inside it; `<!-- urdf-tool: ignore-file U106 -->` silences them in the
//! whole file. Rules are named by code or name, separated by commas or
//! white space.
//!
//! On a xacro input the comments are read in the .xacro sources, where the
//! findings are located:
//! - an `ignore` comment covers a finding located inside the next element,
//!   and a finding one of whose notes (a macro call, an include, the
//!   `${name}` that used a value) is inside it: so a comment before
//!   `<xacro:arm_link .../>` silences the rule on everything that call
//!   expands to, and one before a `<limit>` in a macro body silences it on
//!   every instance;
//! - an `ignore-file` comment covers the findings located in its file; in
//!   the top file (the one checked) it covers every finding of that robot.
//!
//! A directive that silences nothing (no finding of a rule it names, where
//! that rule ran), names something that is not a rule, or has no element
//! after it is an `unused-suppression` finding, as ruff reports unused
//! `noqa` comments; where it names rules that silence nothing its safe fix
//! deletes those names, or the whole comment when none is left. Owns
//! reading the comments and matching findings to them; the rules know
//! nothing about it.

use std::ops::Range;
use std::sync::Arc;

use crate::diagnostic::edit::removal_range;
use crate::diagnostic::{Diagnostic, Edit, Rule, Safety};
use crate::robot_file::RobotFile;
use crate::source::{LineColumn, Source};
use crate::xml::{Element, Tree};

/// What every directive starts with.
const MARKER: &str = "urdf-tool:";

/// The suppressions of a document's files.
#[derive(Debug, Default)]
pub struct Suppressions {
    files: Vec<FileDirectives>,
}

#[derive(Debug)]
struct FileDirectives {
    source: Arc<Source>,
    /// Its path, as notes print it.
    shown: String,
    /// The checked file itself: its `ignore-file` covers every finding.
    top: bool,
    directives: Vec<Directive>,
}

#[derive(Debug)]
struct Directive {
    scope: Scope,
    /// Each rule named, with the span of its name.
    rules: Vec<Named>,
    /// Words that name no rule, with their spans.
    unknown: Vec<(String, Range<usize>)>,
    /// Problems with the directive as a whole, at the comment.
    malformed: Option<String>,
    comment: Range<usize>,
}

#[derive(Debug)]
struct Named {
    rule: Rule,
    span: Range<usize>,
    used: bool,
}

#[derive(Debug, Clone, PartialEq)]
enum Scope {
    File,
    /// The byte range of the element that follows, and its positions.
    Element(Range<usize>, LineColumn, LineColumn),
    /// Nothing follows the comment in its parent.
    Nothing,
}

impl Suppressions {
    /// The directives of `doc`'s files: the file itself, or for a xacro
    /// input every .xacro source the expansion read.
    pub fn of(file: &RobotFile) -> Self {
        let doc = &file.doc;
        let mut files = Vec::new();
        match &file.xacro {
            None => {
                if doc.source.text().contains(MARKER) {
                    let source = Arc::new(doc.source.clone());
                    files.push(read(source, true, Some(&doc.tree)));
                }
            }
            Some(x) => {
                for (i, f) in x.files.iter().enumerate() {
                    if f.source.text().contains(MARKER) {
                        files.push(read(f.source.clone(), i == 0, None));
                    }
                }
            }
        }
        files.retain(|f| !f.directives.is_empty());
        Self { files }
    }

    /// Whether no checked file has a suppression directive.
    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }

    /// Whether a directive silences `d` (located where users edit it, as
    /// [`RobotFile::relocate`] places it); every directive that does is
    /// marked used.
    pub fn silences(&mut self, d: &Diagnostic, checked: &Source) -> bool {
        let primary = d.file.as_deref().unwrap_or(checked);
        let mut silenced = false;
        for f in &mut self.files {
            let in_file = primary.path() == f.source.path();
            for dir in &mut f.directives {
                let covers = match &dir.scope {
                    Scope::File => in_file || f.top,
                    Scope::Element(range, start, end) => {
                        (in_file && range.contains(&d.span.start))
                            || d.notes.iter().any(|n| {
                                n.at.as_ref().is_some_and(|at| {
                                    let p = LineColumn {
                                        line: at.line,
                                        column: at.column,
                                    };
                                    at.path == f.shown && *start <= p && p < *end
                                })
                            })
                    }
                    Scope::Nothing => false,
                };
                if !covers {
                    continue;
                }
                for n in dir.rules.iter_mut().filter(|n| n.rule == d.rule) {
                    n.used = true;
                    silenced = true;
                }
            }
        }
        silenced
    }

    /// `unused-suppression` findings for what silenced nothing; a rule for
    /// which `ran` is false is not judged (it might have fired). Each
    /// finding is placed in its file (`Diagnostic::file`).
    pub fn unused(&self, ran: impl Fn(Rule) -> bool) -> Vec<Diagnostic> {
        let mut out = Vec::new();
        for f in &self.files {
            for dir in &f.directives {
                let mut push = |span: Range<usize>, message: String, help: &str| {
                    let mut d = Diagnostic::new(Rule::UnusedSuppression, span, message)
                        .with_help(help.to_string());
                    d.file = Some(f.source.clone());
                    out.push(d);
                };
                if let Some(m) = &dir.malformed {
                    push(
                        dir.comment.clone(),
                        m.clone(),
                        "write `<!-- urdf-tool: ignore CODES -->` before an element, or `<!-- urdf-tool: ignore-file CODES -->`",
                    );
                    continue;
                }
                for (word, span) in &dir.unknown {
                    push(
                        span.clone(),
                        format!(
                            "suppression names `{word}`, which is not a rule code or name{}",
                            super::selector::rule_hint(word)
                        ),
                        "`urdf-tool rules` lists the codes and names",
                    );
                }
                if dir.scope == Scope::Nothing {
                    push(
                        dir.comment.clone(),
                        "suppression is followed by no element in its parent, so it silences nothing".into(),
                        "put the comment just before the element it is about",
                    );
                    continue;
                }
                let place = if dir.scope == Scope::File {
                    "in this file"
                } else {
                    "on the next element"
                };
                let reported =
                    |n: &Named| !n.used && ran(n.rule) && n.rule != Rule::UnusedSuppression;
                // Every name reported: the comment goes, with its line when
                // it stands alone; else only the name and a separator.
                let whole = dir.unknown.is_empty() && dir.rules.iter().all(reported);
                let mut words: Vec<&Range<usize>> = dir
                    .rules
                    .iter()
                    .map(|n| &n.span)
                    .chain(dir.unknown.iter().map(|(_, s)| s))
                    .collect();
                words.sort_by_key(|r| r.start);
                for n in dir.rules.iter().filter(|n| reported(n)) {
                    let (range, title) = if whole || words.len() < 2 {
                        (
                            removal_range(f.source.text(), dir.comment.clone()),
                            "remove the suppression comment".to_string(),
                        )
                    } else {
                        let i = words.iter().position(|w| **w == n.span).unwrap_or(0);
                        let range = match words.get(i + 1) {
                            Some(next) => n.span.start..next.start,
                            None => words[i - 1].end..n.span.end,
                        };
                        (
                            range,
                            format!("remove {} from the suppression", n.rule.code()),
                        )
                    };
                    let mut d = Diagnostic::new(
                        Rule::UnusedSuppression,
                        n.span.clone(),
                        format!(
                            "suppression of {} ({}) silences nothing {place}",
                            n.rule.code(),
                            n.rule.name()
                        ),
                    )
                    .with_help("the finding it was for is gone; left, it would hide the defect if it came back")
                    .with_fix(Safety::Safe, title, vec![Edit::delete(range)]);
                    d.file = Some(f.source.clone());
                    out.push(d);
                }
            }
        }
        out
    }
}

/// The directives of one file; `tree` is its element tree when it is
/// already parsed.
fn read(source: Arc<Source>, top: bool, tree: Option<&Tree>) -> FileDirectives {
    let text = source.text();
    let mut comments = Vec::new();
    for token in xmlparser::Tokenizer::from(text) {
        match token {
            Ok(xmlparser::Token::Comment { text: body, span }) => {
                let start = body.start();
                let trimmed = body.as_str().trim_start();
                if let Some(rest) = trimmed.strip_prefix(MARKER) {
                    let offset = start + (body.as_str().len() - trimmed.len()) + MARKER.len();
                    comments.push((span.range(), rest, offset));
                }
            }
            Ok(_) => {}
            Err(_) => break,
        }
    }
    let parsed;
    let tree = match tree {
        Some(t) => Some(t),
        None if !comments.is_empty() => {
            parsed = crate::xml::parse(&source, Default::default()).ok();
            parsed.as_ref()
        }
        None => None,
    };
    let directives = comments
        .into_iter()
        .map(|(comment, rest, offset)| {
            directive(
                comment,
                rest,
                offset,
                tree.map(|t| t.root(&source)),
                &source,
            )
        })
        .collect();
    FileDirectives {
        shown: crate::source::display_path(source.path()),
        source: source.clone(),
        top,
        directives,
    }
}

/// Parses `rest` (the comment after `urdf-tool:`, starting at byte
/// `offset`) and finds the element it applies to.
fn directive(
    comment: Range<usize>,
    rest: &str,
    offset: usize,
    root: Option<Element<'_>>,
    source: &Source,
) -> Directive {
    let mut d = Directive {
        scope: Scope::Nothing,
        rules: Vec::new(),
        unknown: Vec::new(),
        malformed: None,
        comment: comment.clone(),
    };
    let words = words(rest, offset);
    let verb = words.first().map(|(w, _)| w.as_str());
    let file = match verb {
        Some("ignore") => false,
        Some("ignore-file") => true,
        _ => {
            d.malformed = Some(format!(
                "`urdf-tool:{}` is not a directive: `ignore` or `ignore-file` follows `urdf-tool:`",
                rest.trim_end()
            ));
            return d;
        }
    };
    for (word, span) in words.into_iter().skip(1) {
        match Rule::from_code_or_name(&word) {
            Some(rule) => d.rules.push(Named {
                rule,
                span,
                used: false,
            }),
            None => d.unknown.push((word, span)),
        }
    }
    if d.rules.is_empty() && d.unknown.is_empty() {
        d.malformed =
            Some("suppression names no rule (a suppression of every rule is not accepted)".into());
        return d;
    }
    d.scope = if file {
        Scope::File
    } else {
        match root.and_then(|r| next_element(r, &comment)) {
            Some(e) => {
                let r = e.range();
                let (start, end) = (source.line_column(r.start), source.line_column(r.end));
                Scope::Element(r, start, end)
            }
            None => Scope::Nothing,
        }
    };
    d
}

/// The words of a rule list with their byte ranges: split at commas and
/// white space.
fn words(text: &str, offset: usize) -> Vec<(String, Range<usize>)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in text.char_indices().chain([(text.len(), ' ')]) {
        let sep = c == ',' || c.is_whitespace();
        match (sep, start) {
            (false, None) => start = Some(i),
            (true, Some(s)) => {
                out.push((text[s..i].to_string(), offset + s..offset + i));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// The element a comment at `comment` is about: the next sibling after it
/// (the root when the comment comes before it), if there is one.
fn next_element<'a>(root: Element<'a>, comment: &Range<usize>) -> Option<Element<'a>> {
    let r = root.range();
    if comment.end <= r.start {
        return Some(root);
    }
    if comment.start >= r.end {
        return None;
    }
    let mut parent = root;
    loop {
        let inside = parent
            .children()
            .find(|c| c.range().start < comment.start && comment.end <= c.range().end);
        match inside {
            Some(c) => parent = c,
            None => break,
        }
    }
    parent.children().find(|c| c.range().start >= comment.end)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_split_at_commas_and_spaces_with_their_ranges() {
        let w = words(" ignore U207,tiny-inertia  U106 ", 10);
        let names: Vec<&str> = w.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(names, ["ignore", "U207", "tiny-inertia", "U106"]);
        assert_eq!(w[1].1, 18..22);
    }
}
