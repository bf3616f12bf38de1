//! `xacro:include`: the file (or the files a wildcard matches) read and
//! expanded in the includer's scope or in a namespace of its own, as
//! Python xacro's `process_include` does.
//!
//! Owns the include element, its namespace and the include depth limit;
//! reading the file is `files`'.

use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;

use super::scope::{Entry, MacroEntry, Macros, MacrosRef, Scope, ScopeRef, namespace_value};
use super::{Expander, OpenError, R};
use crate::packages::normalize;
use crate::xacro::FrameKind;
use crate::xacro::input::{Attribute, Element, Node};
use crate::xacro::output::{OutAttribute, OutNode};

/// The matcher of one file-name pattern as Python's `glob` reads it
/// (`fnmatch`: `*`, `?`, `[seq]`, `[!seq]`; braces are literal), or None
/// when it is no valid pattern.
fn file_name_matcher(pattern: &str) -> Option<globset::GlobMatcher> {
    // fnmatch has no `{a,b}` alternation: a brace is itself.
    let literal_braces = pattern.replace('{', "[{]").replace('}', "[}]");
    globset::GlobBuilder::new(&literal_braces)
        .literal_separator(true)
        .backslash_escape(false)
        .build()
        .ok()
        .map(|g| g.compile_matcher())
}

impl Expander<'_> {
    /// `xacro:include` (`process_include`).
    pub(super) fn include(
        &mut self,
        file: u32,
        e: &Element,
        scope: &ScopeRef,
        macros: &MacrosRef,
        out: &mut Vec<OutNode>,
        parent_attributes: &mut Vec<OutAttribute>,
    ) -> R<()> {
        self.check_attrs(file, e, &["filename", "ns", "optional"]);
        let filename = self.required(file, e, "filename")?;
        let (ns_scope, ns_macros) = self.include_namespace(file, e, scope, macros)?;
        let optional = self.flag(file, e, "optional", false, scope)?;
        let f = self.files[file as usize].clone();
        if e.children
            .iter()
            .any(|&c| matches!(f.nodes[c as usize], Node::Element(_)))
        {
            self.warn(
                file,
                e.name_span.clone(),
                "child elements of a <xacro:include> are ignored",
            );
        }
        let spec = self.eval_attr(file, filename, scope)?.value.to_py_str();
        let path = self.abs_filename(&spec);
        let paths = self.include_paths(file, filename, &spec, path);
        let mut included = Vec::new();
        for path in paths {
            if self.include_depth >= self.limits().max_include_depth {
                return Err(self.err(
                    file,
                    e.name_span.clone(),
                    format!(
                        "includes nested more than {} deep (an include cycle?)",
                        self.limits().max_include_depth
                    ),
                ));
            }
            let id = match self.open(&path) {
                Ok(id) => id,
                Err(OpenError::Io(_)) if optional => continue,
                Err(OpenError::Io(m)) => {
                    let mut err = self.err(
                        file,
                        filename.value_span.clone(),
                        format!("cannot include: {m}"),
                    );
                    // How the path was made, where substitutions made it.
                    if filename.value.contains('$') {
                        let parts = self.substitution_values(&filename.value, scope);
                        let parts = if parts.is_empty() {
                            String::new()
                        } else {
                            format!(" ({})", parts.join(", "))
                        };
                        err.context.push((
                            format!("the filename `{}` is `{spec}`{parts}", filename.value),
                            file,
                            filename.value_span.clone(),
                        ));
                    }
                    return Err(err);
                }
                Err(OpenError::Xml {
                    file: bad,
                    offset,
                    message,
                }) => {
                    let at = offset as u32;
                    let mut err = self.err(bad, at..at, format!("XML: {message}"));
                    err.context.push((
                        "in the file included here".into(),
                        file,
                        e.name_span.clone(),
                    ));
                    return Err(err);
                }
            };
            let declared = self.root_namespaces(id);
            self.import_namespaces(declared, parent_attributes);
            let saved = self.push_frame(FrameKind::Include, file, e.name_span.clone());
            self.file_stack.push(id);
            self.include_depth += 1;
            let r = self.include_root(id, &ns_scope, &ns_macros);
            self.include_depth -= 1;
            self.file_stack.pop();
            self.frame = saved;
            included.extend(r?);
        }
        let barrier = self.remove_previous_comments(out);
        out.extend(included);
        Self::place_barrier(out, barrier);
        Ok(())
    }

    /// `${expr} = 'value'` for each `${...}` of `text` (at most eight), as
    /// `scope` evaluates it: how a computed path came out (an empty value
    /// makes `arms//dof`). One that does not evaluate is left out.
    fn substitution_values(&mut self, text: &str, scope: &ScopeRef) -> Vec<String> {
        let Ok(tokens) = super::lex::lex(text) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for t in tokens.iter().take(64) {
            if let super::lex::Token::Expr(r) = t {
                let inner = &text[r.clone()];
                let head = format!("${{{inner}}} = ");
                if out.iter().any(|o: &String| o.starts_with(&head)) {
                    continue;
                }
                let Ok(parsed) = self.parsed(inner) else {
                    continue;
                };
                let mut env = super::env::ScopeEnv {
                    ex: self,
                    scope: scope.clone(),
                };
                match crate::xacro::eval::Evaluator::new(&mut env).eval(&parsed) {
                    Ok(v) => out.push(format!("{head}{}", v.repr())),
                    Err(_) => self.pending = None,
                }
                if out.len() == 8 {
                    break;
                }
            }
        }
        out
    }

    /// The `xmlns:*` declarations of an included file's root, as
    /// attributes (the default namespace is none; xacro's own declaration
    /// is dropped from every output element).
    fn root_namespaces(&self, id: u32) -> Vec<OutAttribute> {
        let f = &self.files[id as usize];
        let Some(Node::Element(root)) = f.nodes.first() else {
            return Vec::new();
        };
        root.namespaces
            .iter()
            .filter(|(prefix, _)| !prefix.is_empty() && &**prefix != "xacro")
            .map(|(prefix, uri)| OutAttribute {
                name: format!("xmlns:{prefix}"),
                namespace: None,
                value: uri.to_string(),
                file: id,
                span: root.name_span.clone(),
                value_span: root.name_span.clone(),
                frame: self.frame,
                segs: Vec::new(),
            })
            .collect()
    }

    /// `import_xml_namespaces`: `xmlns:*` declarations (of an included
    /// file's root, or lifted from a macro's body) move to the element
    /// holding the include or call (the output's root at top level); a
    /// prefix already declared there with another URI keeps its first one,
    /// with a warning.
    pub(super) fn import_namespaces(
        &mut self,
        declared: Vec<OutAttribute>,
        parent_attributes: &mut Vec<OutAttribute>,
    ) {
        for a in declared
            .into_iter()
            .filter(|a| a.name.starts_with("xmlns:"))
        {
            match parent_attributes.iter().find(|p| p.name == a.name) {
                Some(old) if old.value != a.value => {
                    let file = self.files[a.file as usize].clone();
                    let message = format!(
                        "inconsistent namespace redefinitions for {}: old {}, new {} ({})",
                        a.name,
                        old.value,
                        a.value,
                        crate::source::display_path(file.source.path())
                    );
                    self.warn(a.file, a.span.clone(), message);
                }
                Some(_) => {}
                None => parent_attributes.push(a),
            }
        }
    }

    /// The tables an include writes into: its own namespace (`ns`), made
    /// in the includer's and reachable from it by name, or the includer's.
    fn include_namespace(
        &mut self,
        file: u32,
        e: &Element,
        scope: &ScopeRef,
        macros: &MacrosRef,
    ) -> R<(ScopeRef, MacrosRef)> {
        Ok(match e.attr("ns") {
            Some(ns) => {
                let ns_name = self.eval_attr(file, ns, scope)?.value.to_py_str();
                let ns_macros: MacrosRef = Rc::new(RefCell::new(Macros::default()));
                macros
                    .borrow_mut()
                    .map
                    .insert(ns_name.clone(), MacroEntry::Namespace(ns_macros.clone()));
                let ns_scope: ScopeRef = Rc::new(RefCell::new(Scope {
                    vars: HashMap::new(),
                    parent: Some(scope.clone()),
                    namespace: true,
                }));
                scope
                    .borrow_mut()
                    .vars
                    .insert(ns_name, Entry::Value(namespace_value(&ns_scope), None));
                (ns_scope, ns_macros)
            }
            None => (scope.clone(), macros.clone()),
        })
    }

    /// The files an include's `filename` names: the one path, or those in
    /// its folder that its wildcard matches, sorted.
    fn include_paths(
        &mut self,
        file: u32,
        filename: &Attribute,
        spec: &str,
        path: PathBuf,
    ) -> Vec<PathBuf> {
        if spec.contains(['*', '?', '[']) {
            // A top file named without a folder has "" for its folder.
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            let pattern = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let matcher = file_name_matcher(&pattern);
            // glob's wildcards do not match a leading dot.
            let hidden_ok = pattern.starts_with('.');
            let matches = |name: &std::ffi::OsStr| {
                matcher.as_ref().is_some_and(|m| {
                    (hidden_ok || !name.as_encoded_bytes().starts_with(b".")) && m.is_match(name)
                })
            };
            let mut found: Vec<PathBuf> = match self.snapshot_files_in(dir) {
                Some(files) => files
                    .into_iter()
                    .filter(|p| p.file_name().is_some_and(matches))
                    .collect(),
                None => std::fs::read_dir(dir)
                    .map(|entries| {
                        entries
                            .filter_map(|e| e.ok())
                            .filter(|e| matches(&e.file_name()))
                            .map(|e| normalize(&path.with_file_name(e.file_name())))
                            .collect()
                    })
                    .unwrap_or_default(),
            };
            found.sort();
            if found.is_empty() {
                self.warn(
                    file,
                    filename.value_span.clone(),
                    format!("include tag's filename spec \"{spec}\" matched no files"),
                );
            }
            found
        } else {
            vec![path]
        }
    }

    /// The children of an included file's root, expanded in `scope`.
    fn include_root(&mut self, id: u32, scope: &ScopeRef, macros: &MacrosRef) -> R<Vec<OutNode>> {
        let f = self.files[id as usize].clone();
        let Some(Node::Element(root)) = f.nodes.first() else {
            return Ok(Vec::new());
        };
        // The root's attributes are evaluated (and dropped), as eval_all does.
        for a in &root.attributes {
            if !a.name.starts_with("xacro:") {
                self.eval_attr(id, a, scope)?;
            }
        }
        let mut inner = Vec::new();
        let mut ignored = Vec::new();
        self.children(id, &root.children, scope, macros, &mut inner, &mut ignored)?;
        Ok(inner)
    }
}
