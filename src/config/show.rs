//! What `urdf-tool config PATH` prints: every resolved setting as one
//! `key = value  # origin` line, or as JSON.
//!
//! Owns the keys, their order and both formats; the values are
//! `resolve`'s.

use serde::Serialize;

use super::resolve::{Origin, Settings};

impl Settings {
    /// Every setting as `(key, value, origin)`, in a fixed order, for
    /// `urdf-tool config`. Lists give one entry per item; rules one entry
    /// each that is off or not at its default severity, after the count of
    /// rules on.
    fn entries(&self) -> Vec<Entry> {
        use serde_json::json;
        let mut out = Vec::new();
        let mut push = |key: String, value: serde_json::Value, origin: &Origin| {
            out.push(Entry {
                key,
                value,
                origin: origin.clone(),
            });
        };
        let on = self.rules.iter().filter(|r| r.enabled.value).count();
        push(
            "lint.rules-enabled".into(),
            json!(on),
            &if self
                .rules
                .iter()
                .all(|r| r.enabled.origin == Origin::Default)
            {
                Origin::Default
            } else {
                self.rules
                    .iter()
                    .find(|r| r.enabled.origin != Origin::Default)
                    .map_or(Origin::Default, |r| r.enabled.origin.clone())
            },
        );
        // The rules that are off, each with what turned it off.
        for r in &self.rules {
            if !r.enabled.value {
                push(
                    format!("lint.rule.{}", r.rule.code()),
                    json!("off"),
                    &r.enabled.origin,
                );
            }
        }
        for r in &self.rules {
            if r.severity.origin != Origin::Default {
                push(
                    format!("lint.severity.{}", r.rule.code()),
                    json!(r.severity.value.as_str()),
                    &r.severity.origin,
                );
            }
        }
        push(
            "lint.fail-on".into(),
            json!(self.fail_on.value.as_str()),
            &self.fail_on.origin,
        );
        for p in &self.package_paths {
            push(
                "packages.paths".into(),
                json!(p.value.display().to_string()),
                &p.origin,
            );
        }
        for g in &self.exclude {
            push("exclude".into(), json!(g.value), &g.origin);
        }
        let rt = &self.round_trip;
        push(
            "round-trip.enabled".into(),
            json!(rt.enabled.value),
            &rt.enabled.origin,
        );
        push(
            "round-trip.samples".into(),
            json!(rt.samples.value),
            &rt.samples.origin,
        );
        push(
            "round-trip.seed".into(),
            json!(rt.seed.value),
            &rt.seed.origin,
        );
        push(
            "round-trip.pos-tol".into(),
            json!(rt.pos_tol.value),
            &rt.pos_tol.origin,
        );
        push(
            "round-trip.rot-tol".into(),
            json!(rt.rot_tol.value),
            &rt.rot_tol.origin,
        );
        push(
            "round-trip.max-restarts".into(),
            json!(rt.max_restarts.value),
            &rt.max_restarts.origin,
        );
        push(
            "round-trip.min-success".into(),
            json!(rt.min_success.value),
            &rt.min_success.origin,
        );
        for a in &self.xacro_args {
            push(
                format!("xacro.args.{}", a.value.0),
                json!(a.value.1),
                &a.origin,
            );
        }
        out
    }

    /// `urdf-tool config` as text: the file used, then one `key = value`
    /// line per setting with where it came from.
    pub fn render_text(&self) -> String {
        let entries = self.entries();
        let lines: Vec<(String, String)> = entries
            .iter()
            .map(|e| (format!("{} = {}", e.key, e.value), e.origin.to_string()))
            .collect();
        let width = lines
            .iter()
            .map(|(l, _)| l.chars().count())
            .max()
            .unwrap_or(0);
        let mut out = match &self.config {
            Some(p) => format!("config: {}\n", p.display()),
            None => "config: none (defaults and flags only)\n".to_string(),
        };
        for (line, origin) in lines {
            let pad = width - line.chars().count();
            out.push_str(&format!("{line}{:pad$}  # {origin}\n", ""));
        }
        out
    }

    /// `urdf-tool config --format json`: `{"config": PATH or null,
    /// "settings": [{"key", "value", "origin": {"kind", ...}}]}`.
    pub fn render_json(&self) -> String {
        let json = serde_json::json!({
            "config": self.config.as_ref().map(|p| p.display().to_string()),
            "settings": self.entries(),
        });
        serde_json::to_string_pretty(&json).unwrap_or_default()
    }
}

/// One line of `urdf-tool config`.
#[derive(Debug, Clone, Serialize)]
struct Entry {
    /// The key, e.g. `lint.fail-on` or `round-trip.samples`.
    key: String,
    /// The value, as JSON.
    value: serde_json::Value,
    /// Where it came from.
    origin: Origin,
}
