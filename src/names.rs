//! "Did you mean": the closest names to one the user typed (a link, a
//! joint, a rule), by Jaro-Winkler similarity as clap suggests flags.

/// Names among `candidates` close to `typed`, best first (at most three).
pub fn closest<'a>(typed: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let mut scored: Vec<(f64, &str)> = candidates
        .into_iter()
        .map(|c| (strsim::jaro_winkler(typed, c), c))
        .filter(|(s, _)| *s > 0.8)
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(b.1)));
    scored.dedup_by(|a, b| a.1 == b.1);
    // Only names about as close as the best: one typo, not a family.
    let best = scored.first().map_or(0.0, |s| s.0);
    scored
        .into_iter()
        .take_while(|(s, _)| *s >= best - 0.02)
        .take(3)
        .map(|(_, c)| c)
        .collect()
}

/// Lists at most this many candidates in a message.
const LISTED: usize = 12;

/// `"; did you mean 'x'?"` and, when there are few, `" (the links: a, b,
/// c)"`: what to append to "no link named 'y'".
pub fn hint<'a>(
    typed: &str,
    kind: &str,
    candidates: impl IntoIterator<Item = &'a str> + Clone,
) -> String {
    let close = closest(typed, candidates.clone());
    let mut out = String::new();
    match close.as_slice() {
        [] => {}
        [one] => out.push_str(&format!("; did you mean '{one}'?")),
        many => out.push_str(&format!(
            "; did you mean {}?",
            many.iter()
                .map(|c| format!("'{c}'"))
                .collect::<Vec<_>>()
                .join(" or ")
        )),
    }
    let all: Vec<&str> = candidates.into_iter().collect();
    if !all.is_empty() && all.len() <= LISTED {
        out.push_str(&format!(" (the {kind}: {})", all.join(", ")));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_names_are_suggested_and_few_candidates_listed() {
        let links = ["panda_link0", "panda_link7", "panda_link8", "panda_hand"];
        assert_eq!(closest("panda_link_8", links)[0], "panda_link8");
        assert_eq!(
            hint("panda_link_8", "links", links),
            "; did you mean 'panda_link8'? (the links: panda_link0, panda_link7, panda_link8, panda_hand)"
        );
        assert_eq!(
            closest("missing-inertia", ["missing-inertial", "tiny-inertia"]),
            ["missing-inertial"]
        );
        // Two names one typo away are both offered.
        assert_eq!(
            closest("joint", ["joint1", "joint2", "elbow"]),
            ["joint1", "joint2"]
        );
        assert!(closest("zzz", links).is_empty());
        let many: Vec<String> = (0..20).map(|i| format!("j{i}")).collect();
        let h = hint("q", "joints", many.iter().map(String::as_str));
        assert!(!h.contains("the joints"), "{h}");
    }
}
