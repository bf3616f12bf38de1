//! Inputs of `plan`: the waypoint file (JSON or YAML, `docs/plan.md`) and
//! MoveIt's `joint_limits.yaml`. Every error names `file:line:column`.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::diagnostic::{LocatedError, Location};
use crate::located;
use crate::source::Source;

/// How the segment ending at a waypoint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Motion {
    /// Joint space: the spline through joint values.
    #[default]
    Ptp,
    /// A straight tip line with orientation slerp.
    Lin,
}

/// A waypoint's tip pose as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseIn {
    /// Tip position in the base frame, m.
    pub xyz: [f64; 3],
    /// Tip orientation in the base frame (x, y, z, w); normalised on read.
    #[serde(default = "identity_quat")]
    pub quat_xyzw: [f64; 4],
}

fn identity_quat() -> [f64; 4] {
    [0.0, 0.0, 0.0, 1.0]
}

/// One waypoint as written: joint values or a tip pose.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointIn {
    /// Joint values by name (rad or m). Joints left out keep the previous
    /// waypoint's value.
    pub joints: Option<BTreeMap<String, f64>>,
    /// The tip pose to reach (solved by IK); None: joint values only.
    pub pose: Option<PoseIn>,
    /// How the segment that ends at this waypoint moves.
    #[serde(default)]
    pub motion: Motion,
    /// Come to rest here (a stop); otherwise the path blends through.
    #[serde(default)]
    pub stop: bool,
}

/// A payload at the tip as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadIn {
    /// kg
    pub mass_kg: f64,
    /// Centre of mass in the tip link frame, m.
    #[serde(default)]
    pub com_m: [f64; 3],
}

fn one() -> f64 {
    1.0
}

fn default_margin() -> f64 {
    0.02
}

/// The waypoint file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointFile {
    /// The waypoints, in order.
    pub waypoints: Vec<WaypointIn>,
    /// rad/s² or m/s² by joint name.
    #[serde(default)]
    pub acceleration_limits: BTreeMap<String, f64>,
    /// Overrides of the URDF velocity limits by joint name, rad/s or m/s.
    #[serde(default)]
    pub velocity_limits: BTreeMap<String, f64>,
    /// rad/s³ or m/s³ by joint name: the plan is jerk-limited when any
    /// chain joint has one (here or in `--limits`).
    #[serde(default)]
    pub jerk_limits: BTreeMap<String, f64>,
    /// Fraction of the velocity limits used, in (0, 1].
    #[serde(default = "one")]
    pub velocity_scale: f64,
    /// Fraction of the acceleration limits used, in (0, 1].
    #[serde(default = "one")]
    pub acceleration_scale: f64,
    /// Fraction of the jerk limits used, in (0, 1]; absent: 1.
    pub jerk_scale: Option<f64>,
    /// Torque limits = URDF effort times this; absent: no torque limits.
    pub effort_scale: Option<f64>,
    /// Smallest allowed distance to obstacles and between links, m.
    #[serde(default = "default_margin")]
    pub safety_margin_m: f64,
    /// Target cycle time, s.
    pub takt_s: Option<f64>,
    /// A load carried at the tip; None: no payload.
    pub payload: Option<PayloadIn>,
}

/// A parsed waypoint file with the text positions of its waypoints.
#[derive(Debug, Clone)]
pub struct Waypoints {
    /// What the file says.
    pub file: WaypointFile,
    /// Its text.
    pub source: Source,
    /// Byte offset of each waypoint's first key (`joints` or `pose`).
    offsets: Vec<usize>,
}

/// Offsets of the keys `joints` and `pose` in the text (JSON `"joints"` or
/// YAML `joints:`), in order: one per waypoint.
fn key_offsets(text: &str) -> Vec<usize> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    for key in ["joints", "pose"] {
        for (i, _) in text.match_indices(key) {
            let before = i.checked_sub(1).map(|j| bytes[j]);
            let after = bytes.get(i + key.len()).copied();
            let quoted = before == Some(b'"') && after == Some(b'"');
            let yaml_key = after == Some(b':')
                && before
                    .is_none_or(|b| b == b' ' || b == b'\n' || b == b'{' || b == b'-' || b == b',');
            if quoted || yaml_key {
                out.push(i.saturating_sub(usize::from(quoted)));
            }
        }
    }
    out.sort_unstable();
    out
}

impl Waypoints {
    /// Reads and checks the waypoint file at `path` (`-`: standard input).
    pub fn load(path: &Path) -> Result<Self, LocatedError> {
        Self::parse(located::read(path)?)
    }

    /// Parses (JSON, YAML or TOML) and checks a waypoint file's text.
    pub fn parse(source: Source) -> Result<Self, LocatedError> {
        let file: WaypointFile = located::parse(&source)?;
        let offsets = key_offsets(source.text());
        let w = Self {
            file,
            source,
            offsets,
        };
        w.check()?;
        Ok(w)
    }

    /// `file:line:column` of waypoint `k` (0-based), or of the file's start.
    pub fn at(&self, k: usize) -> Location {
        Location::offset(&self.source, self.offsets.get(k).copied().unwrap_or(0))
    }

    /// `file:line:column` of `needle` after waypoint `k`'s start (the whole
    /// file when k is None).
    pub fn at_text(&self, k: Option<usize>, needle: &str) -> Location {
        let from = k.and_then(|k| self.offsets.get(k).copied()).unwrap_or(0);
        let offset = self.source.text()[from..]
            .find(needle)
            .map_or(from, |i| from + i);
        Location::offset(&self.source, offset)
    }

    /// An error about waypoint `k` (0-based), located at it and numbered
    /// 1-based in the message.
    pub fn error(&self, k: usize, message: String) -> LocatedError {
        LocatedError::new(self.at(k), format!("waypoint {}: {message}", k + 1))
    }

    fn check(&self) -> Result<(), LocatedError> {
        let f = &self.file;
        let whole =
            |needle: &str, message: String| LocatedError::new(self.at_text(None, needle), message);
        if f.waypoints.len() < 2 {
            return Err(whole(
                "waypoints",
                format!(
                    "a plan needs at least 2 waypoints, this file has {}",
                    f.waypoints.len()
                ),
            ));
        }
        for (key, v) in [
            ("velocity_scale", f.velocity_scale),
            ("acceleration_scale", f.acceleration_scale),
        ] {
            if !(v > 0.0 && v <= 1.0) {
                return Err(whole(key, format!("{key} must be in (0, 1], not {v}")));
            }
        }
        if let Some(v) = f.jerk_scale
            && !(v > 0.0 && v <= 1.0)
        {
            return Err(whole(
                "jerk_scale",
                format!("jerk_scale must be in (0, 1], not {v}"),
            ));
        }
        if let Some(e) = f.effort_scale
            && !(e > 0.0 && e.is_finite())
        {
            return Err(whole(
                "effort_scale",
                format!("effort_scale must be positive, not {e}"),
            ));
        }
        if !(f.safety_margin_m >= 0.0 && f.safety_margin_m.is_finite()) {
            return Err(whole(
                "safety_margin_m",
                format!(
                    "safety_margin_m must be a distance >= 0 m, not {}",
                    f.safety_margin_m
                ),
            ));
        }
        if let Some(t) = f.takt_s
            && !(t > 0.0 && t.is_finite())
        {
            return Err(whole(
                "takt_s",
                format!("takt_s must be a positive time in s, not {t}"),
            ));
        }
        for (map, what) in [
            (&f.acceleration_limits, "acceleration limit"),
            (&f.velocity_limits, "velocity limit"),
            (&f.jerk_limits, "jerk limit"),
        ] {
            for (name, &v) in map {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(whole(
                        name,
                        format!("{what} of '{name}' must be positive, not {v}"),
                    ));
                }
            }
        }
        if let Some(p) = &f.payload
            && !(p.mass_kg >= 0.0 && p.mass_kg.is_finite() && p.com_m.iter().all(|c| c.is_finite()))
        {
            return Err(whole(
                "mass_kg",
                "payload mass must be >= 0 kg and its centre finite".into(),
            ));
        }
        for (k, w) in f.waypoints.iter().enumerate() {
            match (&w.joints, &w.pose) {
                (Some(_), Some(_)) => {
                    return Err(self.error(k, "give either joints or pose, not both".into()));
                }
                (None, None) => {
                    return Err(self.error(k, "give joints or pose".into()));
                }
                (Some(j), None) => {
                    if let Some((name, v)) = j.iter().find(|(_, v)| !v.is_finite()) {
                        return Err(self.error(k, format!("joint '{name}' has value {v}")));
                    }
                }
                (None, Some(p)) => {
                    let n: f64 = p.quat_xyzw.iter().map(|c| c * c).sum::<f64>().sqrt();
                    if !(p.xyz.iter().all(|c| c.is_finite()) && n.is_finite() && n > 1e-9) {
                        return Err(self.error(
                            k,
                            "the pose needs a finite xyz and a nonzero quaternion".into(),
                        ));
                    }
                }
            }
            if k == 0 && w.motion == Motion::Lin {
                return Err(self.error(
                    0,
                    "the first waypoint starts the path; it cannot be a lin segment".into(),
                ));
            }
        }
        Ok(())
    }
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct MoveitJoint {
    #[serde(default)]
    has_velocity_limits: bool,
    max_velocity: Option<f64>,
    #[serde(default)]
    has_acceleration_limits: bool,
    max_acceleration: Option<f64>,
    #[serde(default)]
    has_jerk_limits: bool,
    max_jerk: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
struct MoveitFile {
    joint_limits: BTreeMap<String, MoveitJoint>,
}

/// Limits from a MoveIt `joint_limits.yaml`.
#[derive(Debug, Clone, Default)]
pub struct MoveitLimits {
    /// Velocity limits by joint name, rad/s or m/s.
    pub velocity: BTreeMap<String, f64>,
    /// Acceleration limits by joint name, rad/s² or m/s².
    pub acceleration: BTreeMap<String, f64>,
    /// Jerk limits by joint name, rad/s³ or m/s³.
    pub jerk: BTreeMap<String, f64>,
    /// The file's text; None for the default (no file).
    pub source: Option<Source>,
}

impl MoveitLimits {
    /// Reads a `joint_limits.yaml` (`-`: standard input).
    pub fn load(path: &Path) -> Result<Self, LocatedError> {
        let source = located::read(path)?;
        let raw: MoveitFile = located::parse(&source)?;
        let mut out = MoveitLimits::default();
        for (name, j) in raw.joint_limits {
            let at = || Location::offset(&source, source.text().find(name.as_str()).unwrap_or(0));
            for (has, value, map, what) in [
                (
                    j.has_velocity_limits,
                    j.max_velocity,
                    &mut out.velocity,
                    "max_velocity",
                ),
                (
                    j.has_acceleration_limits,
                    j.max_acceleration,
                    &mut out.acceleration,
                    "max_acceleration",
                ),
                (j.has_jerk_limits, j.max_jerk, &mut out.jerk, "max_jerk"),
            ] {
                if !has {
                    continue;
                }
                match value {
                    Some(v) if v > 0.0 && v.is_finite() => {
                        map.insert(name.clone(), v);
                    }
                    other => {
                        return Err(LocatedError::new(
                            at(),
                            format!(
                                "joint '{name}': {what} must be a positive number when its has_ flag is true, not {}",
                                other.map_or("missing".to_string(), |v| v.to_string())
                            ),
                        ));
                    }
                }
            }
        }
        out.source = Some(source);
        Ok(out)
    }
}
