//! Tables of named numbers: the configurations, states and targets that
//! `fk`, `ik`, `dynamics` and `collide` read.
//!
//! Three shapes, so that what one command writes another reads:
//! - CSV with a header row naming the columns (`plan`'s trajectory, the CSV
//!   output of `fk`, `ik`, ...);
//! - JSON lines, one object per line;
//! - a JSON document holding an array of records under `results`, `poses`,
//!   `samples`, `states`, `configurations` or `targets` (what `fk`, `ik`
//!   and `plan --trajectory-json` write), with the joint names of its array
//!   values in a top-level `joints` array.
//!
//! Nested objects and joint arrays become prefixed names: `{"q": {"j1": 1}}`
//! and `"q": [1]` with `"joints": ["j1"]` are both `q:j1`; other arrays are
//! indexed, `xyz[0]`. Values that are not numbers (a `label` column,
//! `converged`) are kept as text and are an error only when a reader asks
//! for them as a number, so extra columns never get in the way.

use std::collections::HashMap;

use serde_json::Value;

use crate::diagnostic::{LocatedError, Location};
use crate::source::Source;

/// The keys under which a JSON document keeps its records.
const RECORD_ARRAYS: &[&str] = &[
    "results",
    "poses",
    "samples",
    "states",
    "configurations",
    "targets",
];

/// Array values named per joint (with the document's `joints`).
const JOINT_ARRAYS: &[&str] = &["q", "qd", "qdd", "qddd", "tau", "seed", "margin"];

#[derive(Debug, Clone, PartialEq)]
enum Cell {
    Number(f64),
    Text(String),
}

/// One record: named values and where it is in its file.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// `file:line` of the record.
    pub at: Location,
    cells: HashMap<String, (Cell, Location)>,
}

impl Record {
    /// The number named `name`, None when there is no such value, an error
    /// (at the cell) when it is there but not a number.
    pub fn number(&self, name: &str) -> Result<Option<f64>, LocatedError> {
        match self.cells.get(name) {
            None => Ok(None),
            Some((Cell::Number(v), _)) => Ok(Some(*v)),
            Some((Cell::Text(t), at)) => Err(LocatedError::new(
                at.clone(),
                format!("`{t}` in `{name}` is not a number"),
            )),
        }
    }

    /// The first of `names` that the record has, as a number.
    pub fn first_number(&self, names: &[&str]) -> Result<Option<f64>, LocatedError> {
        for n in names {
            if let Some(v) = self.number(n)? {
                return Ok(Some(v));
            }
        }
        Ok(None)
    }

    /// Every name in the record, in no particular order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.cells.keys().map(String::as_str)
    }

    /// Where the value `name` is (`file:line:column` for CSV cells).
    pub fn location(&self, name: &str) -> &Location {
        self.cells.get(name).map_or(&self.at, |(_, at)| at)
    }
}

/// Reads every record of `source`: CSV, JSON lines or a JSON document.
pub fn read_records(source: &Source) -> Result<Vec<Record>, LocatedError> {
    let text = source.text();
    let json = source
        .path()
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| matches!(e, "json" | "jsonl" | "ndjson"))
        || text.trim_start().starts_with(['{', '[']);
    if !json {
        return read_csv(source);
    }
    // A document (one value over several lines) or JSON lines.
    if let Ok(doc) = serde_json::from_str::<Value>(text)
        && let Some(records) = document_records(source, &doc)
    {
        return Ok(records);
    }
    let mut out = Vec::new();
    let mut offset = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let start = offset;
        offset += line.len();
        if line.trim().is_empty() {
            continue;
        }
        let value: Value = serde_json::from_str(line).map_err(|e| {
            LocatedError::at_line(
                source,
                i + 1,
                e.column().max(1),
                format!("not valid JSON: {e}"),
            )
        })?;
        if !value.is_object() {
            return Err(LocatedError::at(
                source,
                start,
                "expected an object of named values on each line",
            ));
        }
        let at = Location::offset(source, start);
        let mut cells = HashMap::new();
        flatten("", &value, None, &at, &mut cells);
        out.push(Record {
            at: at.whole_line(),
            cells,
        });
    }
    Ok(out)
}

/// The records of a JSON document our commands write, or None when the
/// value is not one (it is then read as JSON lines).
fn document_records(source: &Source, doc: &Value) -> Option<Vec<Record>> {
    let obj = doc.as_object()?;
    let (key, items) = RECORD_ARRAYS
        .iter()
        .find_map(|k| obj.get(*k).and_then(Value::as_array).map(|a| (*k, a)))?;
    let joints: Option<Vec<String>> = obj.get("joints").and_then(Value::as_array).map(|a| {
        a.iter()
            .map(|j| j.as_str().unwrap_or_default().to_string())
            .collect()
    });
    Some(
        items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let here = Location::key(source.path(), format!("{key}[{i}]"));
                let mut cells = HashMap::new();
                flatten("", item, joints.as_deref(), &here, &mut cells);
                Record { at: here, cells }
            })
            .collect(),
    )
}

fn flatten(
    prefix: &str,
    v: &Value,
    joints: Option<&[String]>,
    at: &Location,
    out: &mut HashMap<String, (Cell, Location)>,
) {
    let named = |k: &str| {
        if prefix.is_empty() {
            k.to_string()
        } else {
            format!("{prefix}:{k}")
        }
    };
    match v {
        Value::Number(n) => {
            if let Some(x) = n.as_f64() {
                out.insert(prefix.to_string(), (Cell::Number(x), at.clone()));
            }
        }
        Value::Object(map) => {
            for (k, v) in map {
                flatten(&named(k), v, joints, at, out);
            }
        }
        Value::Array(items) => {
            let per_joint = joints
                .filter(|j| j.len() == items.len() && JOINT_ARRAYS.contains(&prefix))
                .filter(|_| items.iter().all(Value::is_number));
            match per_joint {
                Some(names) => {
                    for (name, item) in names.iter().zip(items) {
                        flatten(&format!("{prefix}:{name}"), item, None, at, out);
                    }
                }
                None => {
                    for (i, item) in items.iter().enumerate() {
                        flatten(&format!("{prefix}[{i}]"), item, None, at, out);
                    }
                }
            }
        }
        Value::Bool(b) => {
            out.insert(prefix.to_string(), (Cell::Text(b.to_string()), at.clone()));
        }
        Value::String(s) => {
            out.insert(prefix.to_string(), (Cell::Text(s.clone()), at.clone()));
        }
        Value::Null => {}
    }
}

fn read_csv(source: &Source) -> Result<Vec<Record>, LocatedError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .flexible(true)
        .comment(Some(b'#'))
        .from_reader(source.text().as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| LocatedError::file(source.path(), format!("not valid CSV: {e}")))?
        .clone();
    if headers.is_empty() || headers.iter().all(str::is_empty) {
        return Err(LocatedError::file(
            source.path(),
            "the file is empty (expected a header row naming the columns)",
        ));
    }
    let mut out = Vec::new();
    for row in reader.records() {
        let row = row.map_err(|e| {
            let line = e.position().map_or(1, |p| p.line() as usize);
            LocatedError::at_line(source, line, 1, format!("not valid CSV: {e}"))
        })?;
        let Some(pos) = row.position() else { continue };
        let line_start = pos.byte() as usize;
        let line = pos.line() as usize;
        if row.len() != headers.len() {
            return Err(LocatedError::at(
                source,
                line_start,
                format!(
                    "{} values, but the header names {} columns",
                    row.len(),
                    headers.len()
                ),
            ));
        }
        let line_text = &source.text()[line_start..];
        let mut cells = HashMap::with_capacity(row.len());
        for (i, (name, cell)) in headers.iter().zip(row.iter()).enumerate() {
            // The cell's column: after the i-th comma of the line (exact
            // for unquoted CSV, which is what our commands write).
            let column = match i {
                0 => 0,
                _ => line_text
                    .match_indices(',')
                    .nth(i - 1)
                    .map_or(0, |(c, _)| c + 1),
            };
            if cell.is_empty() {
                // No value (plan's min_distance_m without geometry).
                continue;
            }
            let at = Location::offset(source, line_start + column);
            let value = match cell.parse::<f64>() {
                Ok(v) => Cell::Number(v),
                Err(_) => Cell::Text(cell.to_string()),
            };
            cells.insert(name.to_string(), (value, at));
        }
        out.push(Record {
            at: Location::line(source, line),
            cells,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn read(name: &str, text: &str) -> Result<Vec<Record>, LocatedError> {
        read_records(&Source::new(Path::new(name), text.to_string()))
    }

    #[test]
    fn csv_columns_that_are_not_numbers_only_matter_when_asked_for() {
        let r = read(
            "ik.csv",
            "converged,label,j1,j2\ntrue,start,0.1,-0.2\nfalse,end,0.3,0.4\n",
        )
        .unwrap();
        assert_eq!(r.len(), 2);
        assert_eq!(r[0].at.to_string(), "ik.csv:2");
        assert_eq!(r[1].number("j2").unwrap(), Some(0.4));
        assert_eq!(r[0].number("nope").unwrap(), None);
        let blank = read("p.csv", "t,d\n0,\n").unwrap();
        assert_eq!(blank[0].number("d").unwrap(), None);
        let e = r[1].number("label").unwrap_err();
        assert_eq!(e.place(), "ik.csv:3:7");
        assert!(
            e.message.contains("`end` in `label` is not a number"),
            "{e}"
        );
        let e = read("bad.csv", "a,b\n1\n").unwrap_err();
        assert_eq!(e.place(), "bad.csv:2:1");
        assert!(read("empty.csv", "").is_err());
    }

    #[test]
    fn json_lines_and_documents_name_values_alike() {
        let lines = read(
            "s.json",
            "{\"q\": {\"j1\": 1.5}, \"label\": \"a\"}\n\n{\"q\": {\"j1\": 2}}\n",
        )
        .unwrap();
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].number("q:j1").unwrap(), Some(1.5));
        assert_eq!(lines[1].at.to_string(), "s.json:3");
        // ik's document: joint arrays named by the top-level joints.
        let ik = read(
            "ik.json",
            "{\n \"joints\": [\"j1\", \"j2\"],\n \"results\": [{\"q\": [0.1, 0.2], \"converged\": true}]\n}",
        )
        .unwrap();
        assert_eq!(ik.len(), 1);
        assert_eq!(ik[0].number("q:j2").unwrap(), Some(0.2));
        assert_eq!(ik[0].at.to_string(), "ik.json: results[0]");
        // fk's poses: arrays indexed.
        let fk = read("fk.json", "{\"poses\": [{\"translation\": [1, 2, 3]}]}").unwrap();
        assert_eq!(fk[0].number("translation[2]").unwrap(), Some(3.0));
        let e = read("x.json", "{\"q\": 1}\n[1]\n").unwrap_err();
        assert_eq!(e.place(), "x.json:2:1");
    }
}
