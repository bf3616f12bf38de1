//! `malformed-package-uri`: `package:///NAME/...`, with an empty package name.

use super::prelude::*;
use crate::diagnostic::{Edit, Safety};

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::MalformedPackageUri,
    summary: "A package:// URI has three slashes (package:///NAME/...): its package name is empty.",
    explanation: r#"In `package://NAME/path` the package name sits where a URL's host does.
`package:///NAME/path` has an empty name: ROS's resource_retriever and RViz fail to load
the mesh, while Pinocchio (which joins the rest to each package folder) and urdf-tool find
it as `package://NAME/path`. Write two slashes."#,
    example: r#"<mesh filename="package:///talos_data/meshes/v2/torso.STL"/>"#,
    check: Check::Document(check),
    fix: Some((Safety::Safe, "writes package://NAME/... with two slashes")),
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    ctx.doc.root().walk(&mut |e| {
        if e.name() != "mesh" {
            return;
        }
        let Some(attr) = e.attr("filename") else {
            return;
        };
        let Some(rest) = attr.value.strip_prefix("package://") else {
            return;
        };
        let slashes = rest.len() - rest.trim_start_matches('/').len();
        if slashes == 0 {
            return;
        }
        let fixed = format!("package://{}", &rest[slashes..]);
        let start = attr.value_range.start;
        // The raw text of the value may hold entities; edit only when it
        // is the decoded value itself.
        let raw = &ctx.doc.source.text()[attr.value_range.clone()];
        let mut d = Diagnostic::new(
            Rule::MalformedPackageUri,
            attr.value_range.clone(),
            format!(
                "`{}` has an empty package name (three slashes); ROS's resource retriever cannot load it",
                attr.value
            ),
        )
        .with_help(format!("write `{fixed}`"));
        if raw == attr.value {
            d = d.with_fix(
                Safety::Safe,
                "write the URI with two slashes",
                vec![Edit::delete(start + 10..start + 10 + slashes)],
            );
        }
        out.push(d);
    });
}
