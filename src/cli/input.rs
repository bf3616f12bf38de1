//! Reading configurations and targets from the command line, CSV files and
//! JSON-lines files, with `file:line:column` in every error.

use std::collections::HashMap;
use std::path::Path;

use anyhow::{anyhow, bail};

use super::common::Failure;
use urdf_tool::kinematics::Chain;
use urdf_tool::model::{Coordinate, Model};

/// One input record: named numbers, and where it came from.
#[derive(Debug, Clone)]
pub struct Record {
    /// `file:line` of the record, for messages.
    pub at: String,
    pub values: HashMap<String, f64>,
}

/// Parses `"v1,v2,..."` (commas and/or spaces).
pub fn parse_list(s: &str, what: &str) -> Result<Vec<f64>, Failure> {
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|p| !p.is_empty())
        .map(|p| {
            p.parse::<f64>()
                .map_err(|_| anyhow!("{what}: `{p}` is not a number"))
        })
        .collect()
}

fn is_json_lines(path: &Path, text: &str) -> bool {
    matches!(
        path.extension().and_then(|e| e.to_str()),
        Some("json" | "jsonl" | "ndjson")
    ) || text.trim_start().starts_with('{')
}

/// Turns one JSON-lines object into named numbers, or says why not.
pub type Flatten = dyn Fn(&serde_json::Value) -> Result<HashMap<String, f64>, String>;

/// Reads a CSV file whose header names the columns, or a JSON-lines file
/// whose objects map names to numbers. `flatten` turns one JSON object into
/// named numbers (the subcommand decides the object's shape).
pub fn read_records(path: &Path, flatten: &Flatten) -> Result<Vec<Record>, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow!("{}: cannot read: {e}", path.display()))?;
    let display = path.display();
    let mut records = Vec::new();
    if is_json_lines(path, &text) {
        for (i, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let value: serde_json::Value = serde_json::from_str(line)
                .map_err(|e| anyhow!("{display}:{}:{}: not valid JSON: {e}", i + 1, e.column()))?;
            let values = flatten(&value).map_err(|why| anyhow!("{display}:{}:1: {why}", i + 1))?;
            records.push(Record {
                at: format!("{display}:{}", i + 1),
                values,
            });
        }
        return Ok(records);
    }
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else {
        bail!("{display}: the file is empty (expected a header row naming the columns)");
    };
    let names: Vec<String> = header.split(',').map(|h| h.trim().to_string()).collect();
    for (i, line) in lines {
        let mut values = HashMap::new();
        let mut column = 1;
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != names.len() {
            bail!(
                "{display}:{}:1: {} values, but the header names {} columns",
                i + 1,
                cells.len(),
                names.len()
            );
        }
        for (cell, name) in cells.iter().zip(&names) {
            let v = cell.trim().parse::<f64>().map_err(|_| {
                anyhow!(
                    "{display}:{}:{column}: `{}` in column `{name}` is not a number",
                    i + 1,
                    cell.trim()
                )
            })?;
            values.insert(name.clone(), v);
            column += cell.chars().count() + 1;
        }
        records.push(Record {
            at: format!("{display}:{}", i + 1),
            values,
        });
    }
    Ok(records)
}

/// The chain `q` from named joint values: every chain coordinate must be
/// present; mimic joints of the chain, when present, must agree with their
/// leader (within 1e-9).
pub fn chain_q(model: &Model, chain: &Chain, record: &Record) -> Result<Vec<f64>, Failure> {
    let names = chain.coordinate_names(model);
    let missing: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| !record.values.contains_key(*n))
        .collect();
    if !missing.is_empty() {
        bail!(
            "{}: missing value{} for {} (every coordinate of the chain is required: {})",
            record.at,
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            names.join(", ")
        );
    }
    let q: Vec<f64> = names.iter().map(|n| record.values[*n]).collect();
    for &j in &chain.path_joints {
        let joint = &model.joints[j];
        if let (
            Coordinate::Mimic {
                leader,
                multiplier,
                offset,
            },
            Some(&given),
        ) = (joint.coordinate, record.values.get(&joint.name))
        {
            let i = chain.coordinates.binary_search(&leader).unwrap_or(0);
            let expected = multiplier * q[i] + offset;
            if (given - expected).abs() > 1e-9 {
                bail!(
                    "{}: mimic joint '{}' is {given} but its leader gives {expected} ({multiplier} * {} + {offset})",
                    record.at,
                    joint.name,
                    names[i]
                );
            }
        }
    }
    Ok(q)
}

/// `--q` values in chain order.
pub fn q_from_list(chain: &Chain, model: &Model, s: &str) -> Result<Vec<f64>, Failure> {
    let q = parse_list(s, "--q")?;
    if q.len() != chain.dof() {
        bail!(
            "--q has {} values, the chain has {} coordinates: {}",
            q.len(),
            chain.dof(),
            chain.coordinate_names(model).join(", ")
        );
    }
    Ok(q)
}

/// Flattens `{"q": {"joint": value, ...}}` or a flat `{"joint": value}`.
pub fn flatten_q(v: &serde_json::Value) -> Result<HashMap<String, f64>, String> {
    let obj = v.get("q").unwrap_or(v);
    let map = obj
        .as_object()
        .ok_or("expected an object {\"q\": {\"joint\": value, ...}}")?;
    map.iter()
        .map(|(k, v)| {
            v.as_f64()
                .map(|x| (k.clone(), x))
                .ok_or_else(|| format!("value of `{k}` is not a number"))
        })
        .collect()
}

/// Flattens `{"q": {..}, "qd": {..}, "qdd": {..}}` into `q:joint`,
/// `qd:joint`, `qdd:joint` names, or takes a flat `{"name": value}` object.
pub fn flatten_state(v: &serde_json::Value) -> Result<HashMap<String, f64>, String> {
    let obj = v
        .as_object()
        .ok_or("expected an object {\"q\": {\"joint\": value}, \"qd\": {..}, \"qdd\": {..}}")?;
    let mut out = HashMap::new();
    for (key, value) in obj {
        match (key.as_str(), value) {
            ("q" | "qd" | "qdd", serde_json::Value::Object(map)) => {
                for (joint, x) in map {
                    let x = x
                        .as_f64()
                        .ok_or_else(|| format!("value of `{key}.{joint}` is not a number"))?;
                    out.insert(format!("{key}:{joint}"), x);
                }
            }
            (_, x) => {
                let x = x
                    .as_f64()
                    .ok_or_else(|| format!("value of `{key}` is not a number"))?;
                out.insert(key.clone(), x);
            }
        }
    }
    Ok(out)
}

/// Positions, velocities and accelerations over the model's independent
/// coordinates (rad or m, and their rates).
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

/// The state of one record whose names are `q:<joint>`, `qd:<joint>`,
/// `qdd:<joint>` or a plain `<joint>` (a position). Every independent
/// joint's position is required; missing rates are zero. Values given for
/// mimic joints must agree with their leader (within 1e-9); prefixed names
/// must be joints of the model; other plain columns are ignored.
pub fn model_state(model: &Model, record: &Record) -> Result<State, Failure> {
    let nq = model.nq();
    let mut state = State {
        q: vec![f64::NAN; nq],
        qd: vec![0.0; nq],
        qdd: vec![0.0; nq],
    };
    let mut mimic_values = Vec::new();
    let mut names: Vec<&String> = record.values.keys().collect();
    names.sort();
    for name in names {
        let value = record.values[name];
        let (kind, joint) = match name.split_once(':') {
            Some((k @ ("q" | "qd" | "qdd"), j)) => (k, j),
            Some((k, _)) => bail!(
                "{}: column `{name}`: `{k}:` is not one of q:, qd:, qdd:",
                record.at
            ),
            None => ("q", name.as_str()),
        };
        let Some(j) = model.joint_index(joint) else {
            if name.contains(':') {
                bail!(
                    "{}: column `{name}` names joint '{joint}', which the robot does not have",
                    record.at
                );
            }
            continue;
        };
        let slot = match kind {
            "q" => &mut state.q,
            "qd" => &mut state.qd,
            _ => &mut state.qdd,
        };
        match model.joints[j].coordinate {
            Coordinate::Independent(k) => slot[k] = value,
            Coordinate::Mimic { .. } => mimic_values.push((kind, j, value)),
            Coordinate::None => bail!(
                "{}: column `{name}`: joint '{joint}' is {} and has no coordinate",
                record.at,
                model.joints[j].joint_type.as_str()
            ),
        }
    }
    let missing: Vec<&str> = model
        .coordinates
        .iter()
        .zip(&state.q)
        .filter(|(_, q)| q.is_nan())
        .map(|(&j, _)| model.joints[j].name.as_str())
        .collect();
    if !missing.is_empty() {
        bail!(
            "{}: missing position{} for {} (every independent joint is required: {})",
            record.at,
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            model.coordinate_names().join(", ")
        );
    }
    for (kind, j, given) in mimic_values {
        let joint = &model.joints[j];
        let Coordinate::Mimic {
            leader,
            multiplier,
            offset,
        } = joint.coordinate
        else {
            continue;
        };
        let (leader_value, offset) = match kind {
            "q" => (state.q[leader], offset),
            "qd" => (state.qd[leader], 0.0),
            _ => (state.qdd[leader], 0.0),
        };
        let expected = multiplier * leader_value + offset;
        if (given - expected).abs() > 1e-9 {
            bail!(
                "{}: {kind} of mimic joint '{}' is {given} but its leader '{}' gives {expected}",
                record.at,
                joint.name,
                model.joints[model.coordinates[leader]].name
            );
        }
    }
    Ok(state)
}

/// A list option over the model's independent coordinates (`--q`, ...).
pub fn model_list(model: &Model, s: &str, what: &str) -> Result<Vec<f64>, Failure> {
    let v = parse_list(s, what)?;
    if v.len() != model.nq() {
        bail!(
            "{what} has {} values, the robot has {} independent joints: {}",
            v.len(),
            model.nq(),
            model.coordinate_names().join(", ")
        );
    }
    Ok(v)
}
