//! Text (for a terminal) and markdown (for a pull-request comment) views of
//! a [`Diff`]. Every number carries its unit; every change its place in
//! both files.

use std::fmt::Write as _;

use super::changes::{ElementKind, Status};
use super::impact::{ChainImpact, Impact, JointRange, RangeChange};
use super::side::Side;
use super::threshold::{Exceeded, Thresholds, relative_percent};
use super::{Diff, ElementDiff};
use crate::units::{angle, length, shortest, significant};

/// A diff with what is needed to show it.
pub struct Report<'a> {
    /// The comparison.
    pub diff: &'a Diff,
    /// The old file.
    pub old: &'a Side,
    /// The new file.
    pub new: &'a Side,
    /// `--fail-above` and what exceeded it.
    pub gate: Option<(&'a Thresholds, Vec<Exceeded>)>,
}

impl Report<'_> {
    fn at(&self, side: &Side, span: &Option<std::ops::Range<usize>>) -> Option<String> {
        span.as_ref().map(|s| side.locate(s))
    }

    /// "1 joint changed, 1 link renamed".
    fn counts(&self) -> String {
        let mut parts: Vec<String> = Vec::new();
        for kind in [ElementKind::Robot, ElementKind::Joint, ElementKind::Link] {
            for status in [
                Status::Changed,
                Status::Renamed,
                Status::Added,
                Status::Removed,
            ] {
                let n = self
                    .diff
                    .elements
                    .iter()
                    .filter(|e| e.kind == kind && e.status == status)
                    .count();
                if n == 0 {
                    continue;
                }
                let noun = match (kind, n) {
                    (ElementKind::Robot, _) => "robot".to_string(),
                    (k, 1) => k.as_str().to_string(),
                    (k, _) => format!("{}s", k.as_str()),
                };
                let verb = match status {
                    Status::Changed => "changed",
                    Status::Renamed => "renamed",
                    Status::Added => "added",
                    Status::Removed => "removed",
                };
                parts.push(if kind == ElementKind::Robot {
                    format!("{noun} {verb}")
                } else {
                    format!("{n} {noun} {verb}")
                });
            }
        }
        parts.join(", ")
    }

    fn headline(&self) -> String {
        let n = self.diff.change_count();
        if n == 0 {
            "no semantic change".to_string()
        } else {
            format!(
                "{n} change{}: {}",
                if n == 1 { "" } else { "s" },
                self.counts()
            )
        }
    }
}

fn element_title(e: &ElementDiff) -> String {
    let kind = e.kind.as_str();
    match e.status {
        Status::Renamed => format!(
            "{kind} '{}' renamed to '{}'{}",
            e.old_name.as_deref().unwrap_or(""),
            e.new_name.as_deref().unwrap_or(""),
            if e.changes.is_empty() {
                " (same values)"
            } else {
                ", and changed"
            }
        ),
        Status::Changed => format!("{kind} '{}' changed", e.name()),
        Status::Added => format!("{kind} '{}' added", e.name()),
        Status::Removed => format!("{kind} '{}' removed", e.name()),
    }
}

fn range_text(r: &Option<JointRange>) -> String {
    match r {
        None => "(not a moving joint of this chain)".to_string(),
        Some(r) if r.joint_type == crate::model::JointType::Continuous => {
            format!("{} (continuous)", r.joint)
        }
        Some(r) => format!(
            "{} [{}, {}] {} ({})",
            r.joint,
            shortest(r.lower),
            shortest(r.upper),
            r.unit,
            r.joint_type.as_str()
        ),
    }
}

fn range_change(r: &RangeChange, arrow: &str) -> String {
    format!("{} {arrow} {}", range_text(&r.old), range_text(&r.new))
}

fn configuration(impact: &Impact, chain: &ChainImpact, sample: u64) -> String {
    impact
        .named_configuration(sample, &chain.coordinates)
        .iter()
        .map(|(name, v, unit)| format!("{name}={} {unit}", significant(*v, 6)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn chain_title(c: &ChainImpact) -> String {
    if c.old_base == c.new_base && c.old_tip == c.new_tip {
        format!("{} -> {}", c.new_base, c.new_tip)
    } else {
        format!(
            "{} -> {} (old: {} -> {})",
            c.new_base, c.new_tip, c.old_base, c.old_tip
        )
    }
}

fn vector(v: &nalgebra::Vector3<f64>) -> String {
    format!(
        "({}, {}, {}) m",
        significant(v.x, 6),
        significant(v.y, 6),
        significant(v.z, 6)
    )
}

fn signed_percent(old: f64, new: f64) -> String {
    let p = relative_percent(old, new);
    if p.is_infinite() {
        "new".to_string()
    } else {
        format!(
            "{}{} %",
            if new >= old { "+" } else { "-" },
            significant(p, 3)
        )
    }
}

fn mass_line(impact: &Impact, arrow: &str) -> String {
    let r = &impact.robot;
    if r.old_mass_kg == r.new_mass_kg {
        return format!("{} kg, unchanged", significant(r.old_mass_kg, 6));
    }
    format!(
        "{} kg {arrow} {} kg ({}{} kg, {})",
        significant(r.old_mass_kg, 6),
        significant(r.new_mass_kg, 6),
        if r.new_mass_kg >= r.old_mass_kg {
            "+"
        } else {
            ""
        },
        significant(r.new_mass_kg - r.old_mass_kg, 4),
        signed_percent(r.old_mass_kg, r.new_mass_kg)
    )
}

/// Gravity torque changes this small are the rounding of two computations
/// of the same torque (1e-12 of the largest torque of the robot), shown
/// as 0.
fn negligible(impact: &Impact, value: f64) -> bool {
    let scale = impact
        .robot
        .gravity
        .iter()
        .flat_map(|g| [g.old_peak, g.new_peak])
        .flatten()
        .fold(1.0f64, f64::max);
    value <= 1e-12 * scale
}

/// The human-readable report.
pub fn text(r: &Report<'_>) -> String {
    let mut s = String::new();
    let (old, new) = (r.old, r.new);
    let _ = writeln!(
        s,
        "old: {} (robot '{}')",
        old.label, old.file.doc.robot.name
    );
    let _ = writeln!(
        s,
        "new: {} (robot '{}')",
        new.label, new.file.doc.robot.name
    );
    let _ = writeln!(s, "{}", r.headline());
    for e in &r.diff.elements {
        s.push('\n');
        let places: Vec<String> = [r.at(old, &e.old_span), r.at(new, &e.new_span)]
            .into_iter()
            .flatten()
            .collect();
        let _ = writeln!(s, "{} ({})", element_title(e), places.join(", "));
        for c in &e.changes {
            let _ = write!(s, "  {}: {} -> {}", c.field, c.old, c.new);
            if let Some(d) = &c.detail {
                let _ = write!(s, " ({d})");
            }
            s.push('\n');
            let places: Vec<String> = [r.at(old, &c.old_span), r.at(new, &c.new_span)]
                .into_iter()
                .flatten()
                .collect();
            let _ = writeln!(s, "    at {}", places.join(", "));
        }
    }
    if let Some(impact) = &r.diff.impact {
        s.push('\n');
        let _ = writeln!(
            s,
            "impact over {} configurations (seed {}), the same joint values in both files:",
            impact.samples, impact.seed
        );
        for why in &impact.unmeasured {
            let _ = writeln!(s, "not measured: {why}");
        }
        for c in &impact.chains {
            let _ = writeln!(
                s,
                "chain {} ({} coordinate{})",
                chain_title(c),
                c.coordinates.len(),
                if c.coordinates.len() == 1 { "" } else { "s" }
            );
            if c.coordinates.is_empty() {
                // A fixed chain: the same (changed or not) pose at every sample.
                let _ = writeln!(
                    s,
                    "  tip displacement: {} (no moving joint)",
                    length(c.displacement.value)
                );
            } else {
                let _ = writeln!(
                    s,
                    "  tip displacement: largest {} at sample {}: {}",
                    length(c.displacement.value),
                    c.displacement.sample,
                    configuration(impact, c, c.displacement.sample)
                );
            }
            let _ = writeln!(
                s,
                "  tip rotation:     largest {} at sample {}",
                angle(c.rotation.value),
                c.rotation.sample
            );
            if !c.same_coordinates() {
                if !c.only_old.is_empty() {
                    let _ = writeln!(
                        s,
                        "  coordinates only in the old file: {}",
                        c.only_old.join(", ")
                    );
                }
                if !c.only_new.is_empty() {
                    let _ = writeln!(
                        s,
                        "  coordinates only in the new file: {}",
                        c.only_new.join(", ")
                    );
                }
            }
            if c.ranges.is_empty() {
                s.push_str("  joint ranges: unchanged\n");
            } else {
                s.push_str("  joint ranges:\n");
                for range in &c.ranges {
                    let _ = writeln!(s, "    {}", range_change(range, "->"));
                }
            }
            if let Some(w) = &c.workspace {
                let _ = writeln!(
                    s,
                    "  workspace ({} samples each): hull {} m³ -> {} m³ ({}), largest reach {} -> {}",
                    w.samples,
                    significant(w.old_hull_volume_m3, 5),
                    significant(w.new_hull_volume_m3, 5),
                    signed_percent(w.old_hull_volume_m3, w.new_hull_volume_m3),
                    length(w.old_max_reach_m),
                    length(w.new_max_reach_m)
                );
            }
        }
        let robot = &impact.robot;
        let _ = writeln!(s, "whole robot");
        let _ = writeln!(s, "  total mass: {}", mass_line(impact, "->"));
        let root = &old.model.links[old.model.root_link].name;
        let _ = write!(
            s,
            "  centre of mass at the neutral configuration ({root} frame): {} -> {}",
            vector(&robot.old_com_m),
            vector(&robot.new_com_m)
        );
        if robot.same_root {
            let _ = write!(
                s,
                " (moved {})",
                length((robot.new_com_m - robot.old_com_m).norm())
            );
        }
        s.push('\n');
        let rows: Vec<_> = robot
            .gravity
            .iter()
            .filter(|g| g.change.is_none_or(|c| !negligible(impact, c.value)))
            .collect();
        if rows.is_empty() {
            s.push_str("  gravity torques: unchanged at every sample\n");
        } else {
            s.push_str("  gravity torques, largest change over the samples:\n");
            for g in rows {
                let name = impact.coordinates[g.coordinate].name();
                let peak = |p: Option<f64>| {
                    p.map_or("-".to_string(), |p| {
                        let p = if negligible(impact, p) { 0.0 } else { p };
                        format!("{} {}", significant(p, 4), g.unit)
                    })
                };
                match g.change {
                    Some(change) => {
                        let _ =
                            write!(s, "    {name}: {} {}", significant(change.value, 4), g.unit);
                        match (g.change_of_effort(), g.new_effort.or(g.old_effort)) {
                            (Some(share), Some(effort)) => {
                                let _ = write!(
                                    s,
                                    " ({} % of the {} {} effort limit)",
                                    significant(100.0 * share, 3),
                                    shortest(effort),
                                    g.unit
                                );
                            }
                            _ => s.push_str(" (no effort limit)"),
                        }
                        let _ = writeln!(
                            s,
                            " at sample {}; largest |g| {} -> {}",
                            change.sample,
                            peak(g.old_peak),
                            peak(g.new_peak)
                        );
                    }
                    None => {
                        let _ = writeln!(
                            s,
                            "    {name}: in one file only; largest |g| {} -> {}",
                            peak(g.old_peak),
                            peak(g.new_peak)
                        );
                    }
                }
            }
        }
    }
    let notes: Vec<&String> = r
        .diff
        .notes
        .iter()
        .chain(r.diff.impact.iter().flat_map(|i| &i.notes))
        .collect();
    if !notes.is_empty() {
        s.push_str("\nnotes:\n");
        for n in notes {
            let _ = writeln!(s, "  - {n}");
        }
    }
    if let Some((t, exceeded)) = &r.gate {
        s.push('\n');
        if exceeded.is_empty() {
            let _ = writeln!(
                s,
                "--fail-above {}: every impact is within the limits",
                t.text
            );
        } else {
            let _ = writeln!(s, "--fail-above {}: exceeded", t.text);
            for e in exceeded {
                let _ = writeln!(s, "  - {}", e.0);
            }
        }
    }
    s
}

/// Escapes what would break a markdown table cell or inline code.
fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn code(s: &str) -> String {
    if s.is_empty() {
        String::new()
    } else {
        format!("`{}`", cell(&s.replace('`', "'")))
    }
}

/// `sha256 <64 hex>` cut to its first 12 digits, for a table cell (the JSON
/// and text outputs keep all of it).
fn short_digest(v: &str) -> String {
    match v.strip_prefix("sha256 ") {
        Some(hex) if hex.len() > 12 => format!("sha256 {}…", &hex[..12]),
        _ => v.to_string(),
    }
}

/// The `--fail-above` verdict, when there is a gate.
fn markdown_gate(s: &mut String, r: &Report<'_>) {
    let Some((t, exceeded)) = &r.gate else {
        return;
    };
    if exceeded.is_empty() {
        let _ = writeln!(
            s,
            "\n**Gate** {}: every impact is within the limits.",
            code(&format!("--fail-above {}", t.text))
        );
    } else {
        let _ = writeln!(
            s,
            "\n**Gate** {}: **exceeded**",
            code(&format!("--fail-above {}", t.text))
        );
        for e in exceeded {
            let _ = writeln!(s, "- {}", cell(&e.0));
        }
    }
}

/// The pull-request comment: a summary line, the kinematic impact table,
/// and the details collapsed.
pub fn markdown(r: &Report<'_>) -> String {
    let mut s = String::new();
    let (old, new) = (r.old, r.new);
    let n = r.diff.change_count();
    let _ = writeln!(
        s,
        "### urdf-tool diff: {}\n",
        if n == 0 {
            "no semantic change".to_string()
        } else {
            format!("{n} change{}", if n == 1 { "" } else { "s" })
        }
    );
    let _ = write!(s, "{} → {}: ", code(&old.label), code(&new.label));
    let Some(impact) = &r.diff.impact else {
        s.push_str(
            "no semantic change (formatting, comments, element order and number spelling aside).\n",
        );
        // A gate fails without a change when a file loads with an error.
        if r.gate.as_ref().is_some_and(|(_, e)| !e.is_empty()) {
            markdown_gate(&mut s, r);
        }
        return s;
    };
    let _ = write!(s, "{}.", r.counts());
    match (impact.max_displacement_m(), impact.max_rotation_rad()) {
        (Some(d), Some(a)) => {
            let _ = write!(
                s,
                " Largest tip displacement **{}**, rotation **{}**",
                length(d),
                angle(a)
            );
        }
        _ => s.push_str(" Tip displacement and rotation **not measured**"),
    }
    let robot = &impact.robot;
    if robot.old_mass_kg != robot.new_mass_kg {
        let _ = write!(s, "; total mass {}", mass_line(impact, "→"));
    }
    s.push_str(".\n");

    // No table without a measured chain (the reason follows).
    if !impact.chains.is_empty() {
        s.push_str("\n| chain | tip displacement | tip rotation | joint ranges |");
        let workspace = impact.chains.iter().any(|c| c.workspace.is_some());
        if workspace {
            s.push_str(" workspace hull | largest reach |");
        }
        s.push_str("\n| --- | ---: | ---: | --- |");
        if workspace {
            s.push_str(" ---: | ---: |");
        }
        s.push('\n');
        for c in &impact.chains {
            let mut ranges: Vec<String> = c
                .ranges
                .iter()
                .map(|x| cell(&range_change(x, "→")))
                .collect();
            if ranges.is_empty() {
                ranges.push("unchanged".into());
            }
            let _ = write!(
                s,
                "| {} | {} | {} | {} |",
                code(&chain_title(c)),
                length(c.displacement.value),
                angle(c.rotation.value),
                ranges.join("<br>")
            );
            if let Some(w) = &c.workspace {
                let _ = write!(
                    s,
                    " {} → {} m³ ({}) | {} → {} |",
                    significant(w.old_hull_volume_m3, 4),
                    significant(w.new_hull_volume_m3, 4),
                    signed_percent(w.old_hull_volume_m3, w.new_hull_volume_m3),
                    length(w.old_max_reach_m),
                    length(w.new_max_reach_m)
                );
            } else if workspace {
                s.push_str(" | |");
            }
            s.push('\n');
        }
    }
    let _ = writeln!(
        s,
        "\n{} random configurations (seed {}), the same joint values in both files.",
        impact.samples, impact.seed
    );
    for why in &impact.unmeasured {
        let _ = writeln!(s, "\n**Not measured**: {}.", cell(why));
    }
    for c in impact.chains.iter().filter(|c| !c.same_coordinates()) {
        let _ = write!(s, "\n**{}**: the coordinates differ", code(&chain_title(c)));
        if !c.only_old.is_empty() {
            let _ = write!(s, "; only in the old file: {}", c.only_old.join(", "));
        }
        if !c.only_new.is_empty() {
            let _ = write!(s, "; only in the new file: {}", c.only_new.join(", "));
        }
        s.push_str(" (held at 0 while sampling).\n");
    }
    markdown_gate(&mut s, r);

    let _ = writeln!(s, "\n<details><summary>Changes ({n})</summary>\n");
    s.push_str("| element | change | old | new | old file | new file |\n");
    s.push_str("| --- | --- | --- | --- | --- | --- |\n");
    for e in &r.diff.elements {
        let element = format!("{} {}", e.kind.as_str(), code(e.name()));
        let at = |side: &Side, span: &Option<std::ops::Range<usize>>| {
            r.at(side, span).map(|a| code(&a)).unwrap_or_default()
        };
        match e.status {
            Status::Added | Status::Removed | Status::Renamed => {
                let (o, n) = match e.status {
                    Status::Added => (String::new(), code(e.name())),
                    Status::Removed => (code(e.name()), String::new()),
                    _ => (
                        code(e.old_name.as_deref().unwrap_or("")),
                        code(e.new_name.as_deref().unwrap_or("")),
                    ),
                };
                let what = match e.status {
                    Status::Added => "added",
                    Status::Removed => "removed",
                    _ => "renamed",
                };
                let _ = writeln!(
                    s,
                    "| {element} | {what} | {o} | {n} | {} | {} |",
                    at(old, &e.old_span),
                    at(new, &e.new_span)
                );
            }
            Status::Changed => {}
        }
        for c in &e.changes {
            let mut what = cell(&c.field);
            if let Some(d) = &c.detail {
                let _ = write!(what, " ({})", cell(d));
            }
            let _ = writeln!(
                s,
                "| {element} | {what} | {} | {} | {} | {} |",
                code(&short_digest(&c.old.to_string())),
                code(&short_digest(&c.new.to_string())),
                at(old, &c.old_span),
                at(new, &c.new_span)
            );
        }
    }
    s.push_str("\n</details>\n");

    let _ = writeln!(
        s,
        "\n<details><summary>Mass, centre of mass and gravity torques</summary>\n"
    );
    let _ = writeln!(s, "- total mass: {}", mass_line(impact, "→"));
    let root = &old.model.links[old.model.root_link].name;
    let _ = write!(
        s,
        "- centre of mass at the neutral configuration ({} frame): {} → {}",
        code(root),
        vector(&robot.old_com_m),
        vector(&robot.new_com_m)
    );
    if robot.same_root {
        let _ = write!(
            s,
            " (moved {})",
            length((robot.new_com_m - robot.old_com_m).norm())
        );
    }
    s.push_str("\n\n");
    s.push_str(
        "| joint | largest gravity torque change | of effort limit | largest \\|g\\| old | largest \\|g\\| new | sample |\n",
    );
    s.push_str("| --- | ---: | ---: | ---: | ---: | ---: |\n");
    for g in &robot.gravity {
        let name = impact.coordinates[g.coordinate].name();
        let peak = |p: Option<f64>| {
            p.map_or("-".to_string(), |p| {
                let p = if negligible(impact, p) { 0.0 } else { p };
                format!("{} {}", significant(p, 4), g.unit)
            })
        };
        let (change, share, sample) = match g.change {
            Some(c) if negligible(impact, c.value) => {
                (format!("0 {}", g.unit), "0 %".to_string(), "-".to_string())
            }
            Some(c) => (
                format!("{} {}", significant(c.value, 4), g.unit),
                g.change_of_effort().map_or("-".to_string(), |x| {
                    format!("{} %", significant(100.0 * x, 3))
                }),
                c.sample.to_string(),
            ),
            None => (
                "one file only".to_string(),
                "-".to_string(),
                "-".to_string(),
            ),
        };
        let _ = writeln!(
            s,
            "| {} | {change} | {share} | {} | {} | {sample} |",
            code(name),
            peak(g.old_peak),
            peak(g.new_peak)
        );
    }
    s.push_str("\n</details>\n");
    let notes: Vec<&String> = r.diff.notes.iter().chain(&impact.notes).collect();
    if !notes.is_empty() {
        let _ = writeln!(s, "\n<details><summary>Notes ({})</summary>\n", notes.len());
        for note in notes {
            let _ = writeln!(s, "- {}", cell(note));
        }
        s.push_str("\n</details>\n");
    }
    s
}
