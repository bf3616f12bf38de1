//! Rule selectors: how a user names rules in `--select`, `--ignore`,
//! `--extend-select` and `urdf-tool.toml`'s lint lists (`ALL`, a code, a
//! name, or a code prefix such as `U1`), and the "did you mean" for a
//! mistyped one.
//!
//! Owns only the naming; which selection wins (flags over the file over
//! defaults) is `config`'s, and inline suppressions, which take codes and
//! names but no prefix, are `suppress`'s.

use crate::diagnostic::Rule;

/// The rules a selector names: `ALL`, a code (`U101`), a name
/// (`missing-inertial`) or a code prefix (`U1`, `U20`); None when it names
/// none.
pub(crate) fn rules_named(selector: &str) -> Option<Vec<Rule>> {
    let s = selector.trim();
    if s.eq_ignore_ascii_case("all") {
        return Some(Rule::ALL.to_vec());
    }
    if let Some(r) = Rule::from_code_or_name(s) {
        return Some(vec![r]);
    }
    let is_prefix = s.len() >= 2
        && s.len() < 4
        && s.as_bytes()[0].eq_ignore_ascii_case(&b'u')
        && s[1..].bytes().all(|b| b.is_ascii_digit());
    if !is_prefix {
        return None;
    }
    let rules: Vec<Rule> = Rule::ALL
        .iter()
        .copied()
        .filter(|r| r.code()[1..].starts_with(&s[1..]))
        .collect();
    (!rules.is_empty()).then_some(rules)
}

/// The message for a selector in a configuration file that names no rule,
/// with a "did you mean" when one is close.
pub(crate) fn no_rule(s: &str) -> String {
    format!(
        "no rule `{s}`{} (`urdf-tool rules` lists them; a code prefix such as U1, or ALL, selects several)",
        rule_hint(s)
    )
}

/// `"; did you mean 'missing-inertial'?"` for a mistyped rule name or
/// code, or nothing.
pub(crate) fn rule_hint(typed: &str) -> String {
    let typed = typed.trim();
    let names = Rule::ALL.iter().map(|r| r.name());
    let codes = Rule::ALL.iter().map(|r| r.code());
    if typed.starts_with(['U', 'u']) && typed[1..].bytes().all(|b| b.is_ascii_digit()) {
        crate::names::hint(&typed.to_ascii_uppercase(), "rules", codes)
    } else {
        crate::names::hint(typed, "rules", names)
    }
}

/// A flag that names no rule.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{flag} {value}: no such rule{hint} (see `urdf-tool rules`)")]
pub struct FlagError {
    /// The flag, e.g. `--select`.
    pub flag: &'static str,
    /// The value that names no rule.
    pub value: String,
    /// A "did you mean", or empty.
    pub hint: String,
}

/// The rules a `--select`/`--ignore`-style flag names (codes, names,
/// prefixes such as `U2`, or `ALL`), or the first value that names none.
pub fn flag_rules(list: &[String], flag: &'static str) -> Result<Vec<Rule>, FlagError> {
    let mut out = Vec::new();
    for s in list {
        out.extend(rules_named(s).ok_or_else(|| FlagError {
            flag,
            value: s.clone(),
            hint: rule_hint(s),
        })?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selectors_name_codes_names_prefixes_and_all() {
        assert_eq!(rules_named("U101"), Some(vec![Rule::MissingInertial]));
        assert_eq!(rules_named("u101"), Some(vec![Rule::MissingInertial]));
        assert_eq!(
            rules_named("missing-inertial"),
            Some(vec![Rule::MissingInertial])
        );
        let inertia = rules_named("U1").unwrap();
        assert!(inertia.iter().all(|r| r.code().starts_with("U1")));
        assert_eq!(inertia.len(), 6);
        assert_eq!(rules_named("ALL").unwrap().len(), Rule::ALL.len());
        assert_eq!(rules_named("U9999"), None);
        assert_eq!(rules_named("U8"), None);
        assert_eq!(rules_named("missing"), None);
    }
}
