//! What a plan produces: the resampled trajectory and its summary (the
//! `--json` file, read back by `report --plan-json`).
//!
//! Units are in the field names; angles in rad, lengths in m, times in s,
//! torques in N·m (N for prismatic joints). Positions and orientations are
//! in the chain's base frame.

use serde::{Deserialize, Serialize};

/// One resampled instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub t_s: f64,
    /// Chain coordinates, rad or m, in `Trajectory::joints` order.
    pub q: Vec<f64>,
    /// rad/s or m/s.
    pub qd: Vec<f64>,
    /// rad/s² or m/s².
    pub qdd: Vec<f64>,
    /// Jerk, rad/s³ or m/s³: only in jerk-limited plans (empty, and not
    /// written, otherwise: a second-order plan's acceleration jumps).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub qddd: Vec<f64>,
    /// Generalized forces of the chain coordinates, N·m or N (gravity,
    /// payload and motion included).
    pub tau: Vec<f64>,
    /// Tip position in the base frame, m.
    pub tip_xyz_m: [f64; 3],
    /// Tip orientation in the base frame, unit quaternion (x, y, z, w).
    pub tip_quat_xyzw: [f64; 4],
    /// Smallest signed distance over the checked pairs, m (None without
    /// collision geometry).
    pub min_distance_m: Option<f64>,
}

/// The resampled trajectory at a fixed time step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Names of the chain coordinates (joint names), in `q` order.
    pub joints: Vec<String>,
    pub dt_s: f64,
    pub samples: Vec<Sample>,
}

/// Which limit decides a joint's speed most of the time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Binding {
    Velocity,
    Acceleration,
    Torque,
    Jerk,
    None,
}

/// Limits and peaks of one chain coordinate over the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointMargin {
    pub joint: String,
    /// rad/s or m/s.
    pub velocity_limit: f64,
    /// rad/s² or m/s².
    pub acceleration_limit: f64,
    /// N·m or N, URDF effort times `effort_scale`; None without torque limits.
    pub effort_limit: Option<f64>,
    pub max_abs_velocity: f64,
    pub max_abs_acceleration: f64,
    pub max_abs_torque: f64,
    /// max |qd| / limit, max |qdd| / limit, max |tau| / effort (1 = at the limit).
    pub velocity_ratio: f64,
    pub acceleration_ratio: f64,
    pub torque_ratio: Option<f64>,
    /// The ratio closest to 1.
    pub binding: Binding,
    /// rad/s³ or m/s³, jerk-limited plans only (absent for a joint without
    /// a jerk limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk_limit: Option<f64>,
    /// Peak |qddd|, jerk-limited plans only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_abs_jerk: Option<f64>,
    /// max |qddd| / jerk limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk_ratio: Option<f64>,
}

/// The closest approach between two objects during the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Closest {
    pub distance_m: f64,
    pub t_s: f64,
    /// Link or obstacle names.
    pub a: String,
    pub b: String,
    /// Witness points on `a` and `b` at that instant, base frame, m (the
    /// deepest points when overlapping; absent in older summaries).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_a_m: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_b_m: Option<[f64; 3]>,
}

/// A pair the clearance check leaves out, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExcludedPair {
    /// Link or obstacle names.
    pub a: String,
    pub b: String,
    pub reason: String,
}

/// A `lin` segment of the plan: the tip moves on a straight line (and its
/// orientation by slerp) between these times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinSegment {
    /// The waypoint the segment ends at, 1-based.
    pub waypoint: usize,
    pub start_s: f64,
    pub end_s: f64,
}

/// A span where the distance stays below the high-risk threshold (5 mm)
/// for longer than 0.1 s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RiskSpan {
    pub start_s: f64,
    pub end_s: f64,
    pub min_distance_m: f64,
    pub a: String,
    pub b: String,
    /// Chain coordinates at the closest instant of the span.
    pub q: Vec<f64>,
}

/// A constraint the final trajectory does not meet.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    /// "velocity", "acceleration", "jerk", "torque", "position",
    /// "clearance", "workspace", "takt".
    pub kind: String,
    pub t_s: f64,
    pub what: String,
}

/// Wall time of each step, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StepTimes {
    pub path_ms: f64,
    pub parameterisation_ms: f64,
    pub resample_ms: f64,
    pub collision_ms: f64,
    pub workspace_ms: f64,
}

/// The `--json` summary of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub tool_version: String,
    pub robot: String,
    pub urdf_sha256: String,
    pub waypoints_sha256: String,
    pub scene_sha256: Option<String>,
    pub limits_sha256: Option<String>,
    pub base_link: String,
    pub tip_link: String,
    pub joints: Vec<String>,
    pub waypoints: usize,
    pub duration_s: f64,
    /// Path + parameterisation + resampling (not collision or workspace
    /// checks, which are in `step_times`).
    pub compute_time_ms: f64,
    pub step_times: StepTimes,
    pub dt_s: f64,
    pub grid_points: usize,
    /// How exact feasibility between grid points was reached.
    pub feasibility: String,
    pub velocity_scale: f64,
    pub effort_scale: Option<f64>,
    /// Fraction of the jerk limits used (jerk-limited plans only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk_scale: Option<f64>,
    pub joint_margins: Vec<JointMargin>,
    /// Fraction of samples whose tip is inside the workspace region, and
    /// which region ("hull of N samples, seed S", "scene cell", "STL file").
    pub constraint_satisfaction_rate: Option<f64>,
    pub workspace_region: Option<String>,
    pub safety_margin_m: f64,
    pub min_distance: Option<Closest>,
    /// Pairs the clearance check leaves out (adjacent links, pairs always
    /// or never in contact over the sampled configurations, pairs touching
    /// at the first waypoint, links a scene obstacle ignores).
    #[serde(default)]
    pub excluded_pairs: Vec<ExcludedPair>,
    /// The `lin` segments and when the trajectory runs them.
    #[serde(default)]
    pub lin_segments: Vec<LinSegment>,
    /// Whether the path was moved in the null space to keep the margin.
    pub repaired: bool,
    pub cri_distance_m: f64,
    /// Collision risk index, s/mm: sum of dt / d_mm over samples with d
    /// below `cri_distance_m`.
    pub cri_s_per_mm: f64,
    pub high_risk_spans: Vec<RiskSpan>,
    pub takt_target_s: Option<f64>,
    /// (target - duration) / target.
    pub takt_margin: Option<f64>,
    pub violations: Vec<Violation>,
}
