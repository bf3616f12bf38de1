//! `xacro-not-expanded`: xacro markup left in a URDF.

use super::prelude::*;
use crate::model::document::XACRO_HELP;
use crate::xml::Element;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::XacroNotExpanded,
    summary: "The file still holds xacro markup: xacro: elements or ${...}/$(...) expressions.",
    explanation: r#"xacro is a macro language that generates URDF; its output, not its source, is
what ROS, Pinocchio and simulators read. `<xacro:macro>`, `<xacro:property>`, `${expr}` and
`$(find pkg)` left in a file mean it was never expanded (or was expanded incompletely).
Expand it with `xacro robot.urdf.xacro > robot.urdf` (ROS 1: `rosrun xacro xacro`, ROS 2:
`ros2 run xacro xacro`; the `xacro` PyPI package works without ROS).

A mere `xmlns:xacro` declaration is not a finding: xacro output keeps it. Where an expression
sits in a numeric attribute the file cannot be read and the exit code is 2."#,
    example: r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="len" value="0.3"/>
  <origin xyz="0 0 ${len}"/>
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
