//! `xacro-not-expanded`: xacro markup left in a URDF.

use super::prelude::*;
use crate::model::document::XACRO_HELP;
use crate::xml::Element;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::XacroNotExpanded,
    summary: "A xacro file cannot be expanded, or a URDF still holds xacro markup (xacro: elements, ${...}/$(...)).",
    explanation: r#"xacro is a macro language that generates URDF. urdf-tool expands xacro files
itself (a `*.xacro` name, or the xacro namespace declared and used on `<robot>`), as Python
xacro 2.1.1 does, and locates every finding in the .xacro sources (docs/xacro.md). This rule
is what remains: an expansion that fails (an undefined property or macro, a missing
argument, a bad expression, a limit reached) is reported here, located in the .xacro file
with the chain of macro calls and includes that led there, and the exit code is 2; and a
file read as plain URDF (no xacro namespace) that still holds `<xacro:...>` elements or
`${expr}`/`$(...)` was never expanded.

A mere `xmlns:xacro` declaration is not a finding: xacro output keeps it. Where an expression
sits in a joint's numeric attribute the file cannot be read and the exit code is 2; in a
link's, urdfdom drops the part it sits in (a `malformed-value` error says which)."#,
    example: r#"<robot name="r">   <!-- robot.urdf: no xacro namespace, so read as URDF -->
  <link name="a"><visual><geometry><box size="0.1 0.1 ${len}"/></geometry></visual></link>
</robot>"#,
    check: Check::Document(check),
    fix: None,
};

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    ctx.doc.root().walk(&mut |e: Element<'_>| {
        let is_xacro = e.name().starts_with("xacro:")
            || e.namespace() == Some("http://www.ros.org/wiki/xacro")
            || e.namespace() == Some("http://ros.org/wiki/xacro");
        if is_xacro {
            out.push(
                Diagnostic::new(
                    Rule::XacroNotExpanded,
                    e.name_range(),
                    format!("<{}> is xacro markup", e.name()),
                )
                .with_help(XACRO_HELP),
            );
            return;
        }
        for a in e.attributes() {
            if a.value.contains("${") || a.value.contains("$(") {
                out.push(
                    Diagnostic::new(
                        Rule::XacroNotExpanded,
                        a.value_range.clone(),
                        format!(
                            "<{} {}> holds the xacro expression `{}`",
                            e.name(),
                            a.name,
                            a.value
                        ),
                    )
                    .with_help(XACRO_HELP),
                );
            }
        }
    });
}
