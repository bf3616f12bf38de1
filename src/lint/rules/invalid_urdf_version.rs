//! `invalid-urdf-version`: a `<robot version>` urdfdom refuses.

use super::prelude::*;

pub(crate) const SPEC: RuleSpec = RuleSpec {
    rule: Rule::InvalidUrdfVersion,
    summary: "The <robot version> attribute is not a URDF version urdfdom reads (1.0, 1.1 or 1.2, written x.y).",
    explanation: r#"`<robot version="...">` says which URDF the file is written in. urdfdom 6.0 (ROS 2
Jazzy and later, Pinocchio 3 and later) reads versions 1.0 to 1.2, written `major.minor` in
decimal, and refuses the whole file otherwise: `1` or `1.0.0` ("should be in the form
'x.y'"), `.0` or `1.` (a blank field), `one.zero` or `1.0a` (not an integer), `-1.0`, and any
version but 1.0, 1.1 and 1.2 (`0.9`, `1.3`, `2.0`). Without the attribute the file is 1.0.
urdfdom 4.x (ROS 2 Humble) reads only 1.0 and refuses even `1.1`.

urdf-tool reads such a file as urdf-rs does (`major.minor` where both parse, else 1.0)
and reports it here, since robot_state_publisher, MoveIt and everything else built on
urdfdom will not load it. Write the version the file uses (`1.0` unless it needs
`quat_xyzw` (1.1) or unbounded limits (1.2)), or leave the attribute out.

A `quat_xyzw` orientation in a 1.0 file is a warning: urdfdom ignores it (with a warning of
its own) and reads the `rpy`, and so does urdf-tool, so the frame is not the one the
quaternion says."#,
    example: r#"<robot name="r" version="1">   <!-- write 1.0 -->"#,
    check: Check::Document(check),
    fix: None,
};

/// Why urdfdom 6.0 refuses `version`, in its words; None when it reads it.
pub(crate) fn refusal(version: &str) -> Option<&'static str> {
    let fields: Vec<&str> = version.split('.').collect();
    let [major, minor] = fields[..] else {
        return Some("the version attribute should be in the form 'x.y'");
    };
    let mut numbers = [0_i64; 2];
    for (n, field) in numbers.iter_mut().zip([major, minor]) {
        match integer(field) {
            Ok(value) => *n = value,
            Err(why) => return Some(why),
        }
    }
    match numbers {
        [1, 0..=2] => None,
        _ => Some("versions from 1.0 up to 1.2 are supported"),
    }
}

/// A version field as C's `strtol` reads it for urdfdom: leading
/// whitespace and a sign, then decimal digits to the end. Err: why not.
fn integer(field: &str) -> Result<i64, &'static str> {
    if field.is_empty() {
        return Err("one of the fields of the version attribute is blank");
    }
    let body = field.trim_start_matches([' ', '\t', '\n', '\r', '\x0b', '\x0c']);
    let digits = body.strip_prefix(['+', '-']).unwrap_or(body);
    let end = digits
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(digits.len());
    if end == 0 {
        return Err("version attribute is not an integer");
    }
    if end < digits.len() {
        return Err("extra characters after the version number");
    }
    // Digits only: a value too large for i64 is as unsupported as 2.
    let value = digits.parse::<i64>().unwrap_or(i64::MAX);
    if body.starts_with('-') && value != 0 {
        return Err("version number must be positive");
    }
    Ok(value)
}

/// Whether urdfdom reads the file as URDF 1.0: no `version`, or one it
/// accepts with minor version 0.
fn reads_as_1_0(version: Option<&str>) -> bool {
    version.is_none_or(|v| refusal(v).is_none() && v.split('.').nth(1).map(integer) == Some(Ok(0)))
}

fn check(ctx: &Context<'_>, out: &mut Vec<Diagnostic>) {
    let root = ctx.doc.root();
    if reads_as_1_0(root.attr_value("version")) {
        quat_in_1_0(root, out);
    }
    let Some(a) = root.attr("version") else {
        return;
    };
    let Some(why) = refusal(a.value) else {
        return;
    };
    out.push(
        Diagnostic::new(
            Rule::InvalidUrdfVersion,
            a.value_range.clone(),
            format!(
                "version=\"{}\": urdfdom refuses the file ({why})",
                a.value
            ),
        )
        .with_help("write version=\"1.0\" (or 1.1, 1.2 where the file needs them), or leave the attribute out"),
    );
}

/// A warning at each `quat_xyzw` of a link's or joint's `<origin>`, which a
/// 1.0 file ignores.
fn quat_in_1_0(root: crate::xml::Element<'_>, out: &mut Vec<Diagnostic>) {
    for top in root
        .children()
        .filter(|e| matches!(e.name(), "link" | "joint"))
    {
        top.walk(&mut |e| {
            let Some(q) = e.attr("quat_xyzw").filter(|_| e.name() == "origin") else {
                return;
            };
            let mut d = Diagnostic::new(
                Rule::InvalidUrdfVersion,
                q.range.clone(),
                "`quat_xyzw` is URDF 1.1 and this file is 1.0: urdfdom ignores it and reads `rpy`, and so does urdf-tool",
            )
            .with_help("declare <robot version=\"1.1\"> to use the quaternion, or write the orientation as rpy");
            d.severity = crate::diagnostic::Severity::Warning;
            out.push(d);
        });
    }
}

#[cfg(test)]
mod tests {
    use super::{reads_as_1_0, refusal};

    #[test]
    fn a_file_is_1_0_without_a_version_or_with_an_accepted_minor_0() {
        for v in [None, Some("1.0"), Some("01.00"), Some(" 1.0")] {
            assert!(reads_as_1_0(v), "{v:?}");
        }
        for v in [Some("1.1"), Some("1.2"), Some("1"), Some("2.0")] {
            assert!(!reads_as_1_0(v), "{v:?}");
        }
    }

    #[test]
    fn urdfdom_reads_only_1_0_to_1_2_written_x_y() {
        for ok in ["1.0", "1.1", "1.2", "01.2", "1.02", " 1.0", "+1.1", "1.-0"] {
            assert_eq!(refusal(ok), None, "{ok}");
        }
        for (bad, why) in [
            ("1", "form"),
            ("", "form"),
            ("1.0.0", "form"),
            (".0", "blank"),
            ("1.", "blank"),
            ("one.zero", "not an integer"),
            ("1.0a", "extra"),
            ("-1.0", "positive"),
            ("0.9", "up to 1.2"),
            ("1.3", "up to 1.2"),
            ("1.10", "up to 1.2"),
            ("2.0", "up to 1.2"),
        ] {
            let got = refusal(bad).unwrap_or_else(|| panic!("{bad:?} is refused"));
            assert!(got.contains(why), "{bad:?}: {got}");
        }
    }
}
