//! Joint values and pose targets from the command line (`--q`, `--q-all`,
//! `--joint NAME=VALUE`, `--target`) and from files (CSV, JSON lines, and
//! the JSON documents our commands write; `-` is standard input), turned
//! into coordinates by the model's rules (`Model::q_from_names`,
//! `Chain::q_from_names`). Every error names its place.
//!
//! `--joint` is declared here once (`JointValueArgs`) and flattened into fk,
//! ik, dynamics and collide. The list flags and `--input` stay declared in
//! each command: what they hold and what they conflict with differ.
//!
//! One rule everywhere: a joint given no value is held at its neutral value
//! (0 brought into its range) and stderr says which; a value far outside a
//! joint's limits gets a warning naming the unit that was expected.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use anyhow::{anyhow, bail};
use clap::Args;

use super::common::Failure;
use urdf_tool::diagnostic::{LocatedError, Location};
use urdf_tool::kinematics::Chain;
use urdf_tool::located::{self, Record};
use urdf_tool::model::{Coordinate, Model, values};
use urdf_tool::names;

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

/// `NAME=VALUE` of `--joint` and `--lock` (clap's value parser).
pub fn parse_joint_value(s: &str) -> Result<(String, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("`{s}` is not NAME=VALUE"))?;
    let v = value
        .trim()
        .parse::<f64>()
        .map_err(|_| format!("`{}` is not a number", value.trim()))?;
    if !v.is_finite() {
        return Err(format!("`{}` is not a finite number", value.trim()));
    }
    Ok((name.trim().to_string(), v))
}

/// The records of `path` (`-`: standard input).
pub fn read_records(path: &Path) -> Result<Vec<Record>, Failure> {
    let source = located::read(path)?;
    Ok(located::read_records(&source)?)
}

/// The joint values of every record of `path` (`-`: standard input).
fn read_named(model: &Model, path: &Path) -> Result<Vec<Named>, Failure> {
    read_records(path)?
        .iter()
        .map(|r| Named::from_record(model, r))
        .collect()
}

/// Joint values by name for one configuration or state, and where they
/// came from (for messages).
#[derive(Debug, Clone, Default)]
pub struct Named {
    /// `file:line` of a record, or the flag the values came from.
    pub at: String,
    /// The record's place in its file, when the values came from one
    /// (errors then print as `file:line: error: ...`, like every located
    /// error).
    pub location: Option<Location>,
    pub q: HashMap<String, f64>,
    pub qd: HashMap<String, f64>,
    pub qdd: HashMap<String, f64>,
}

/// `'name' is not a joint` with the closest names.
fn no_joint(model: &Model, name: &str) -> String {
    let movable = model
        .joints
        .iter()
        .filter(|j| !matches!(j.coordinate, Coordinate::None))
        .map(|j| j.name.as_str());
    format!(
        "the robot has no moving joint named '{name}'{}",
        names::hint(name, "moving joints", movable)
    )
}

/// Checks that `name` is a joint of the model with a coordinate.
fn moving_joint(model: &Model, name: &str) -> Result<(), String> {
    match model.joint_index(name) {
        None => Err(no_joint(model, name)),
        Some(j) if matches!(model.joints[j].coordinate, Coordinate::None) => Err(format!(
            "joint '{name}' is {} and has no value",
            model.joints[j].joint_type.as_str()
        )),
        Some(_) => Ok(()),
    }
}

impl Named {
    /// No values yet, from the command line (`at` names the flag).
    pub fn flags(at: &str) -> Self {
        Named {
            at: at.to_string(),
            ..Named::default()
        }
    }

    /// An error about these values, placed where they came from.
    fn error(&self, message: impl std::fmt::Display) -> Failure {
        if let Some(location) = &self.location {
            LocatedError::new(location.clone(), message.to_string()).into()
        } else {
            anyhow!("{}: {message}", self.at)
        }
    }

    /// The values of a record: `q:NAME` (or a plain `NAME`) positions,
    /// `qd:NAME` and `qdd:NAME` rates, for the model's moving joints. Other
    /// names (`t`, `tau:NAME`, `label`, a pose) are left alone; a `q:`,
    /// `qd:` or `qdd:` name that is not a moving joint is an error, so a
    /// typo in a header is not silently a held joint.
    pub fn from_record(model: &Model, record: &Record) -> Result<Self, Failure> {
        let mut named = Named {
            at: record.at.to_string(),
            location: Some(record.at.clone()),
            ..Named::default()
        };
        let mut keys: Vec<&str> = record.names().collect();
        keys.sort_unstable();
        for key in keys {
            let (kind, joint) = match key.split_once(':') {
                Some((k @ ("q" | "qd" | "qdd"), j)) => (k, j),
                Some(_) => continue,
                None => match model.joint_index(key) {
                    Some(j) if !matches!(model.joints[j].coordinate, Coordinate::None) => {
                        ("q", key)
                    }
                    _ => continue,
                },
            };
            if let Err(why) = moving_joint(model, joint) {
                return Err(LocatedError::new(
                    record.location(key).clone(),
                    format!("column `{key}`: {why}"),
                )
                .into());
            }
            let Some(v) = record.number(key)? else {
                continue;
            };
            let slot = match kind {
                "q" => &mut named.q,
                "qd" => &mut named.qd,
                _ => &mut named.qdd,
            };
            // `q:NAME` wins over a plain `NAME` column.
            if kind != "q" || key.contains(':') || !slot.contains_key(joint) {
                slot.insert(joint.to_string(), v);
            }
        }
        Ok(named)
    }
}

/// `--joint NAME=VALUE`, the one flag by which fk, ik, dynamics and collide
/// take a joint's value by name. Each command keeps its own list flag
/// (`--q`, `--q-all`, `--seed-q`) and its own `--input`: what those hold
/// (chain coordinates, every joint, states, targets) and what they
/// conflict with differ from command to command.
#[derive(Debug, Args)]
pub(super) struct JointValueArgs {
    /// One joint's value, rad or m, as NAME=VALUE (repeatable): on top of
    /// --q, --q-all or every --input record (ik: a starting value, on top
    /// of --seed-q; a record's seed columns win).
    #[arg(
        long = "joint",
        value_name = "NAME=VALUE",
        allow_hyphen_values = true,
        value_parser = parse_joint_value
    )]
    joints: Vec<(String, f64)>,
}

impl JointValueArgs {
    /// The values a command was given, one per configuration or state: its
    /// list flag's (`listed`), else every record of its `--input` file,
    /// else `--joint`'s alone; `None` when it was given none of these.
    /// `--joint` is not applied yet (`on_top` does, per record).
    pub(super) fn given(
        &self,
        model: &Model,
        listed: Option<Named>,
        input: Option<&Path>,
    ) -> Result<Option<Vec<Named>>, Failure> {
        Ok(match (listed, input) {
            (Some(named), _) => Some(vec![named]),
            (None, Some(path)) => Some(read_named(model, path)?),
            (None, None) if !self.joints.is_empty() => Some(vec![Named::flags("--joint")]),
            (None, None) => None,
        })
    }

    /// `named` with the `--joint` positions on top.
    pub(super) fn on_top(&self, model: &Model, mut named: Named) -> Result<Named, Failure> {
        for (name, v) in &self.joints {
            moving_joint(model, name).map_err(|why| anyhow!("--joint {name}={v}: {why}"))?;
            named.q.insert(name.clone(), *v);
        }
        Ok(named)
    }
}

/// A list of values in chain order (`--q`, `--seed-q`) as named values.
pub fn chain_list(model: &Model, chain: &Chain, s: &str, what: &str) -> Result<Named, Failure> {
    let values = parse_list(s, what)?;
    let names = chain.coordinate_names(model);
    if values.len() != names.len() {
        bail!(
            "{what} has {} values, the chain has {} coordinates: {}",
            values.len(),
            names.len(),
            names.join(", ")
        );
    }
    Ok(Named {
        at: what.to_string(),
        q: names.iter().map(|n| n.to_string()).zip(values).collect(),
        ..Named::default()
    })
}

/// A list over the model's independent coordinates (`--q-all`, ...).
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

/// `--q-all`-style lists as named values (for `--joint` to override).
pub fn model_named(model: &Model, q: &[f64], what: &str) -> Named {
    let names = model.coordinate_names();
    Named {
        at: what.to_string(),
        q: names
            .iter()
            .map(|n| n.to_string())
            .zip(q.iter().copied())
            .collect(),
        ..Named::default()
    }
}

/// What the values of several configurations held and where they left the
/// limits, said once on stderr after they are all read.
#[derive(Debug, Default)]
pub struct Notes {
    /// Held joint -> its neutral value and how many records held it.
    held: BTreeMap<String, (f64, usize)>,
    /// Joint -> the first warning and how many values left the limits.
    outside: BTreeMap<String, (String, usize)>,
    records: usize,
}

impl Notes {
    fn record(&mut self, model: &Model, at: &str, q: &[(usize, f64)], held: &[usize]) {
        self.records += 1;
        for &i in held {
            let (joint, value) = q[i];
            let e = self
                .held
                .entry(model.joints[joint].name.clone())
                .or_insert((value, 0));
            e.1 += 1;
        }
        for (i, &(joint, value)) in q.iter().enumerate() {
            if held.contains(&i) {
                continue;
            }
            if let Some(w) = values::limit_warning(model, joint, value) {
                let e = self
                    .outside
                    .entry(model.joints[joint].name.clone())
                    .or_insert((format!("{at}: {w}"), 0));
                e.1 += 1;
            }
        }
    }

    /// Prints the notes (nothing with `quiet`).
    pub fn print(&self, quiet: bool) {
        if quiet {
            return;
        }
        if !self.held.is_empty() {
            let list: Vec<String> = self
                .held
                .iter()
                .map(|(name, (v, n))| {
                    if *n == self.records {
                        format!("{name} = {v}")
                    } else {
                        format!("{name} = {v} (in {n} of {})", self.records)
                    }
                })
                .collect();
            eprintln!(
                "note: not given, held at the neutral value (0 brought into the joint's range): {}",
                list.join(", ")
            );
        }
        for (w, n) in self.outside.values() {
            if *n > 1 {
                eprintln!("warning: {w} (and {} more values)", n - 1);
            } else {
                eprintln!("warning: {w}");
            }
        }
    }
}

/// The chain's `q` from named values (missing coordinates held, noted).
pub fn chain_q(
    model: &Model,
    chain: &Chain,
    named: &Named,
    notes: &mut Notes,
) -> Result<Vec<f64>, Failure> {
    let (q, held) = chain
        .q_from_names(model, |n| named.q.get(n).copied())
        .map_err(|e| named.error(e))?;
    let joints: Vec<(usize, f64)> = chain
        .coordinates
        .iter()
        .map(|&k| model.coordinates[k])
        .zip(q.iter().copied())
        .collect();
    notes.record(model, &named.at, &joints, &held);
    Ok(q)
}

/// Positions, velocities and accelerations over the model's independent
/// coordinates (rad or m, and their rates).
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

/// The model's state from named values: missing positions held (noted),
/// missing rates zero; mimic joints given a value must agree with their
/// leader.
pub fn model_state(model: &Model, named: &Named, notes: &mut Notes) -> Result<State, Failure> {
    let located = |e: values::ValuesError| named.error(e);
    let (q, held) = model
        .q_from_names(|n| named.q.get(n).copied())
        .map_err(located)?;
    let qd = model
        .rates_from_names(|n| named.qd.get(n).copied())
        .map_err(located)?;
    let qdd = model
        .rates_from_names(|n| named.qdd.get(n).copied())
        .map_err(located)?;
    let joints: Vec<(usize, f64)> = model
        .coordinates
        .iter()
        .copied()
        .zip(q.iter().copied())
        .collect();
    notes.record(model, &named.at, &joints, &held);
    Ok(State { q, qd, qdd })
}
