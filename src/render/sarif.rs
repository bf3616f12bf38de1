//! `--format sarif`: SARIF 2.1.0, which GitHub code scanning shows inline.

use serde_json::{Value, json};

use crate::diagnostic::Severity;
use crate::lint::REGISTRY;
use crate::render::{display_path, span_positions};
use crate::validate::FileReport;

fn level(s: Severity) -> &'static str {
    match s {
        Severity::Error => "error",
        Severity::Warning => "warning",
        Severity::Info => "note",
    }
}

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
        let Some(source) = &r.source else { continue };
        for d in &r.diagnostics {
            let (start, end) = span_positions(d, source);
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
