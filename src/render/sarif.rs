//! `--format sarif`: SARIF 2.1.0, which GitHub code scanning shows inline.

use serde_json::{Value, json};

use crate::diagnostic::Severity;
use crate::lint::REGISTRY;
use crate::render::{display_path, placed, span_positions};
use crate::validate::FileReport;

fn level(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
        Severity::Info => "note",
    }
}

/// The reports as one SARIF 2.1.0 log, with every rule of the registry as a
/// rule of the tool.
pub fn render(reports: &[FileReport]) -> String {
    let rules: Vec<Value> = REGISTRY
        .iter()
        .map(|s| {
            json!({
                "id": s.rule.code(),
                "name": s.rule.name(),
                "shortDescription": {"text": s.summary},
                "fullDescription": {"text": s.explanation},
                "help": {"text": format!("{}\n\nExample:\n{}", s.explanation, s.example)},
                "defaultConfiguration": {"level": level(s.rule.default_severity())},
            })
        })
        .collect();
    let mut results = Vec::new();
    let mut notifications = Vec::new();
    for r in reports {
        let uri = display_path(&r.path);
        if let Some(e) = &r.error {
            notifications.push(json!({
                "level": "error",
                "message": {"text": format!("{uri}: {e}")},
            }));
        }
        for (source, d) in placed(r) {
            let (start, end) = span_positions(d, source);
            let uri = display_path(source.path());
            let related: Vec<Value> = d
                .notes
                .iter()
                .enumerate()
                .map(|(i, n)| {
                    let mut loc = json!({"id": i, "message": {"text": n.message}});
                    if let Some(at) = &n.at {
                        loc["physicalLocation"] = json!({
                            "artifactLocation": {"uri": at.path},
                            "region": {
                                "startLine": at.line,
                                "startColumn": at.column,
                                "endLine": at.end_line,
                                "endColumn": at.end_column.max(at.column + usize::from(at.end_line == at.line)),
                            }
                        });
                    }
                    loc
                })
                .collect();
            let rule_index = REGISTRY.iter().position(|s| s.rule == d.rule).unwrap_or(0);
            let mut text = d.message.clone();
            if let Some(help) = &d.help {
                text.push_str("\nhelp: ");
                text.push_str(help);
            }
            results.push(json!({
                "ruleId": d.rule.code(),
                "ruleIndex": rule_index,
                "level": level(d.severity),
                "message": {"text": text},
                "locations": [{
                    "physicalLocation": {
                        "artifactLocation": {"uri": uri},
                        "region": {
                            "startLine": start.line,
                            "startColumn": start.column,
                            "endLine": end.line,
                            "endColumn": end.column.max(start.column + usize::from(end.line == start.line)),
                        }
                    }
                }],
                "relatedLocations": related,
            }));
        }
    }
    let doc = json!({
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {
                "name": "urdf-tool",
                "version": env!("CARGO_PKG_VERSION"),
                "rules": rules,
            }},
            "invocations": [{
                "executionSuccessful": reports.iter().all(|r| !r.fatal),
                "toolExecutionNotifications": notifications,
            }],
            "results": results,
        }],
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}
