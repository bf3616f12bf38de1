//! The JSON view of a [`Diff`] (documented in `docs/json.md`). Numbers are
//! SI; a field's unit is in its name (`_m`, `_rad`, `_kg`) or, where it
//! depends on the joint (rad or m, N·m or N), in a `unit` field beside it.

use serde::Serialize;

use super::Diff;
use super::changes::Value;
use super::impact::{Impact, JointRange, Largest};
use super::render::Report;
use super::side::Side;

#[derive(Serialize)]
struct File {
    file: String,
    robot: String,
    sha256: String,
}

fn file(side: &Side) -> File {
    File {
        file: side.label.clone(),
        robot: side.file.doc.robot.name.clone(),
        sha256: side.sha256(),
    }
}

#[derive(Serialize)]
#[serde(untagged)]
enum JsonValue {
    Text(String),
    Number(f64),
    Numbers(Vec<f64>),
}

fn value(v: &Value) -> (Option<JsonValue>, Option<&'static str>) {
    match v {
        Value::Absent => (None, None),
        Value::Text(s) => (Some(JsonValue::Text(s.clone())), None),
        Value::Numbers(n, unit) => (
            Some(if n.len() == 1 {
                JsonValue::Number(n[0])
            } else {
                JsonValue::Numbers(n.clone())
            }),
            (!unit.is_empty()).then_some(*unit),
        ),
    }
}

#[derive(Serialize)]
struct ChangeJson<'a> {
    field: &'a str,
    old: Option<JsonValue>,
    new: Option<JsonValue>,
    unit: Option<&'static str>,
    detail: Option<&'a str>,
    old_at: Option<String>,
    new_at: Option<String>,
}

#[derive(Serialize)]
struct ElementJson<'a> {
    kind: super::ElementKind,
    status: super::Status,
    old_name: Option<&'a str>,
    new_name: Option<&'a str>,
    old_at: Option<String>,
    new_at: Option<String>,
    changes: Vec<ChangeJson<'a>>,
}

#[derive(Serialize)]
struct CoordinateJson<'a> {
    old_joint: Option<&'a str>,
    new_joint: Option<&'a str>,
    unit: &'static str,
    lower: f64,
    upper: f64,
    held: bool,
}

#[derive(Serialize)]
struct JointValue {
    joint: String,
    value: f64,
    unit: &'static str,
}

#[derive(Serialize)]
struct RangeJson<'a> {
    joint: &'a str,
    #[serde(rename = "type")]
    joint_type: &'static str,
    lower: f64,
    upper: f64,
    unit: &'static str,
}

fn range(r: &Option<JointRange>) -> Option<RangeJson<'_>> {
    r.as_ref().map(|r| RangeJson {
        joint: &r.joint,
        joint_type: r.joint_type.as_str(),
        lower: r.lower,
        upper: r.upper,
        unit: r.unit,
    })
}

#[derive(Serialize)]
struct RangeChangeJson<'a> {
    old: Option<RangeJson<'a>>,
    new: Option<RangeJson<'a>>,
}

#[derive(Serialize)]
struct WorkspaceJson {
    samples: u64,
    old_hull_volume_m3: f64,
    new_hull_volume_m3: f64,
    old_max_reach_m: f64,
    new_max_reach_m: f64,
}

#[derive(Serialize)]
struct ChainJson<'a> {
    old_base: &'a str,
    old_tip: &'a str,
    new_base: &'a str,
    new_tip: &'a str,
    coordinates: Vec<&'a str>,
    only_old: &'a [String],
    only_new: &'a [String],
    max_tip_displacement_m: f64,
    max_tip_displacement_sample: u64,
    max_tip_displacement_configuration: Vec<JointValue>,
    max_tip_rotation_rad: f64,
    max_tip_rotation_deg: f64,
    max_tip_rotation_sample: u64,
    max_tip_rotation_configuration: Vec<JointValue>,
    ranges: Vec<RangeChangeJson<'a>>,
    workspace: Option<WorkspaceJson>,
}

#[derive(Serialize)]
struct GravityJson<'a> {
    old_joint: Option<&'a str>,
    new_joint: Option<&'a str>,
    unit: &'static str,
    max_change: Option<f64>,
    max_change_sample: Option<u64>,
    max_change_configuration: Option<Vec<JointValue>>,
    max_change_of_effort: Option<f64>,
    old_max_abs: Option<f64>,
    new_max_abs: Option<f64>,
    old_effort: Option<f64>,
    new_effort: Option<f64>,
}

#[derive(Serialize)]
struct RobotJson<'a> {
    old_total_mass_kg: f64,
    new_total_mass_kg: f64,
    old_com_m: [f64; 3],
    new_com_m: [f64; 3],
    same_root: bool,
    gravity: Vec<GravityJson<'a>>,
}

#[derive(Serialize)]
struct ImpactJson<'a> {
    samples: u64,
    seed: u64,
    coordinates: Vec<CoordinateJson<'a>>,
    chains: Vec<ChainJson<'a>>,
    unmeasured: &'a [String],
    robot: RobotJson<'a>,
    notes: &'a [String],
}

#[derive(Serialize)]
struct GateJson<'a> {
    fail_above: &'a str,
    exceeded: Vec<&'a str>,
}

#[derive(Serialize)]
struct DiffJson<'a> {
    old: File,
    new: File,
    changed: bool,
    change_count: usize,
    elements: Vec<ElementJson<'a>>,
    notes: &'a [String],
    impact: Option<ImpactJson<'a>>,
    gate: Option<GateJson<'a>>,
}

fn configuration(impact: &Impact, sample: u64, which: &[usize]) -> Vec<JointValue> {
    impact
        .named_configuration(sample, which)
        .into_iter()
        .map(|(joint, value, unit)| JointValue { joint, value, unit })
        .collect()
}

fn impact_json(impact: &Impact) -> ImpactJson<'_> {
    let all: Vec<usize> = (0..impact.coordinates.len()).collect();
    let chains = impact
        .chains
        .iter()
        .map(|c| ChainJson {
            old_base: &c.old_base,
            old_tip: &c.old_tip,
            new_base: &c.new_base,
            new_tip: &c.new_tip,
            coordinates: c
                .coordinates
                .iter()
                .map(|&k| impact.coordinates[k].name())
                .collect(),
            only_old: &c.only_old,
            only_new: &c.only_new,
            max_tip_displacement_m: c.displacement.value,
            max_tip_displacement_sample: c.displacement.sample,
            max_tip_displacement_configuration: configuration(
                impact,
                c.displacement.sample,
                &c.coordinates,
            ),
            max_tip_rotation_rad: c.rotation.value,
            max_tip_rotation_deg: c.rotation.value.to_degrees(),
            max_tip_rotation_sample: c.rotation.sample,
            max_tip_rotation_configuration: configuration(
                impact,
                c.rotation.sample,
                &c.coordinates,
            ),
            ranges: c
                .ranges
                .iter()
                .map(|r| RangeChangeJson {
                    old: range(&r.old),
                    new: range(&r.new),
                })
                .collect(),
            workspace: c.workspace.as_ref().map(|w| WorkspaceJson {
                samples: w.samples,
                old_hull_volume_m3: w.old_hull_volume_m3,
                new_hull_volume_m3: w.new_hull_volume_m3,
                old_max_reach_m: w.old_max_reach_m,
                new_max_reach_m: w.new_max_reach_m,
            }),
        })
        .collect();
    let r = &impact.robot;
    let gravity = r
        .gravity
        .iter()
        .map(|g| {
            let c = &impact.coordinates[g.coordinate];
            GravityJson {
                old_joint: c.old_joint.as_deref(),
                new_joint: c.new_joint.as_deref(),
                unit: g.unit,
                max_change: g.change.map(|x| x.value),
                max_change_sample: g.change.map(|x| x.sample),
                max_change_configuration: g
                    .change
                    .map(|x: Largest| configuration(impact, x.sample, &all)),
                max_change_of_effort: g.change_of_effort(),
                old_max_abs: g.old_peak,
                new_max_abs: g.new_peak,
                old_effort: g.old_effort,
                new_effort: g.new_effort,
            }
        })
        .collect();
    ImpactJson {
        samples: impact.samples,
        seed: impact.seed,
        coordinates: impact
            .coordinates
            .iter()
            .map(|c| CoordinateJson {
                old_joint: c.old_joint.as_deref(),
                new_joint: c.new_joint.as_deref(),
                unit: c.unit,
                lower: c.lower,
                upper: c.upper,
                held: c.held,
            })
            .collect(),
        chains,
        unmeasured: &impact.unmeasured,
        robot: RobotJson {
            old_total_mass_kg: r.old_mass_kg,
            new_total_mass_kg: r.new_mass_kg,
            old_com_m: r.old_com_m.into(),
            new_com_m: r.new_com_m.into(),
            same_root: r.same_root,
            gravity,
        },
        notes: &impact.notes,
    }
}

/// The report as pretty-printed JSON.
pub fn to_json(r: &Report<'_>) -> Result<String, serde_json::Error> {
    let diff: &Diff = r.diff;
    let at =
        |side: &Side, span: &Option<std::ops::Range<usize>>| span.as_ref().map(|s| side.locate(s));
    let elements = diff
        .elements
        .iter()
        .map(|e| ElementJson {
            kind: e.kind,
            status: e.status,
            old_name: e.old_name.as_deref(),
            new_name: e.new_name.as_deref(),
            old_at: at(r.old, &e.old_span),
            new_at: at(r.new, &e.new_span),
            changes: e
                .changes
                .iter()
                .map(|c| {
                    let (old, unit_old) = value(&c.old);
                    let (new, unit_new) = value(&c.new);
                    ChangeJson {
                        field: &c.field,
                        old,
                        new,
                        unit: unit_new.or(unit_old),
                        detail: c.detail.as_deref(),
                        old_at: at(r.old, &c.old_span),
                        new_at: at(r.new, &c.new_span),
                    }
                })
                .collect(),
        })
        .collect();
    let out = DiffJson {
        old: file(r.old),
        new: file(r.new),
        changed: diff.changed(),
        change_count: diff.change_count(),
        elements,
        notes: &diff.notes,
        impact: diff.impact.as_ref().map(impact_json),
        gate: r.gate.as_ref().map(|(t, exceeded)| GateJson {
            fail_above: &t.text,
            exceeded: exceeded.iter().map(|e| e.0.as_str()).collect(),
        }),
    };
    serde_json::to_string_pretty(&out)
}
