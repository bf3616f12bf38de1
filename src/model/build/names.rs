//! The name index of the links or of the joints: the first definition of a
//! name wins and every later one is a `duplicate-name` error. Owns nothing
//! else about links or joints; links and joints are separate namespaces, so
//! each list has its own index.

use std::collections::HashMap;

use super::attr_span;
use crate::diagnostic::{Diagnostic, Rule};
use crate::model::Document;
use crate::xml::Element;

/// Which list a name belongs to.
#[derive(Debug, Clone, Copy)]
pub(super) enum Kind {
    /// `<link>` elements, indexed as in `doc.robot.links`.
    Link,
    /// `<joint>` elements, indexed as in `doc.robot.joints`.
    Joint,
}

impl Kind {
    fn word(self) -> &'static str {
        match self {
            Kind::Link => "link",
            Kind::Joint => "joint",
        }
    }

    fn element(self, doc: &Document, i: usize) -> Element<'_> {
        match self {
            Kind::Link => doc.link(i),
            Kind::Joint => doc.joint(i),
        }
    }
}

/// Records `name` as item `i` of its kind unless an earlier item took it;
/// then reports U006 `duplicate-name` at this item's `name`, with the help
/// pointing at the first definition.
pub(super) fn register<'d>(
    doc: &Document,
    kind: Kind,
    by_name: &mut HashMap<&'d str, usize>,
    name: &'d str,
    i: usize,
    errors: &mut Vec<Diagnostic>,
) {
    let Some(&first) = by_name.get(name) else {
        by_name.insert(name, i);
        return;
    };
    let e = kind.element(doc, i);
    errors.push(
        Diagnostic::new(
            Rule::DuplicateName,
            attr_span(Some(e), "name", e.name_range()),
            format!("{} '{name}' is defined twice", kind.word()),
        )
        .with_help(format!(
            "the first definition is at {}",
            doc.source.locate(kind.element(doc, first).range().start)
        )),
    );
}
