//! `unused-suppression`: an inline suppression that silences nothing.

use super::prelude::*;
use crate::diagnostic::Safety;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::UnusedSuppression,
    summary: "An inline suppression comment silences nothing: no finding of the rules it names, a name that is no rule, or no element after it.",
    explanation: r#"`<!-- urdf-tool: ignore CODES -->` silences the rules it names on the element
that follows it and everything inside; `<!-- urdf-tool: ignore-file CODES -->` in the whole
file (docs/config.md). Once the defect is repaired the comment stays behind and would hide the
same defect if it came back; a misspelt code or a comment with no element after it never
silenced anything. Like ruff's unused-noqa, each such suppression is reported, at the rule
name that is not needed. Rules that did not run (turned off, or the round trip skipped) are
not judged (`fix` does not run the round trip, so it never judges suppressions of U501). The
safe fix deletes the names that silence nothing, or the whole comment when no name is left."#,
    example: r#"<!-- urdf-tool: ignore U207 -->
<joint name="elbow" type="revolute">   <!-- 0 is inside the limits: nothing to silence -->
  <limit lower="-1" upper="1" effort="10" velocity="1"/>
  ...
</joint>"#,
    check: Check::Suppressions,
    fix: Some((
        Safety::Safe,
        "deletes the rule names that silence nothing, or the whole comment",
    )),
};
