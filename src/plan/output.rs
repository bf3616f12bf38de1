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
    /// Time from the start, s.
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
    /// Time step between samples, s.
    pub dt_s: f64,
    /// The samples, in time order.
    pub samples: Vec<Sample>,
}

/// Which limit decides a joint's speed most of the time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Binding {
    /// The velocity limit.
    Velocity,
    /// The acceleration limit.
    Acceleration,
    /// The torque (effort) limit.
    Torque,
    /// The jerk limit.
    Jerk,
    /// No limit (the joint does not move).
    None,
}

/// Limits and peaks of one chain coordinate over the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointMargin {
    /// The joint's name.
    pub joint: String,
    /// rad/s or m/s.
    pub velocity_limit: f64,
    /// rad/s² or m/s².
    pub acceleration_limit: f64,
    /// N·m or N, URDF effort times `effort_scale`; None without torque limits.
    pub effort_limit: Option<f64>,
    /// Peak |qd|, rad/s or m/s.
    pub max_abs_velocity: f64,
    /// Peak |qdd|, rad/s² or m/s².
    pub max_abs_acceleration: f64,
    /// Peak |tau|, N·m or N.
    pub max_abs_torque: f64,
    /// max |qd| / limit, max |qdd| / limit, max |tau| / effort (1 = at the limit).
    pub velocity_ratio: f64,
    /// max |qdd| / acceleration limit.
    pub acceleration_ratio: f64,
    /// max |tau| / effort limit; None without torque limits.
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
    /// Signed distance, m (negative: penetration depth).
    pub distance_m: f64,
    /// When, s.
    pub t_s: f64,
    /// Link or obstacle names.
    pub a: String,
    /// The other object's link or obstacle name.
    pub b: String,
    /// Witness points on `a` and `b` at that instant, base frame, m (the
    /// deepest points when overlapping; absent in older summaries).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_a_m: Option<[f64; 3]>,
    /// Witness point on `b`, base frame, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_b_m: Option<[f64; 3]>,
}

/// How close two of the robot's own links come during the trajectory, and
/// how close they can come at all.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairClearance {
    /// The first link's name.
    pub a: String,
    /// The second link's name.
    pub b: String,
    /// Smallest signed distance over the trajectory, m.
    pub min_distance_m: f64,
    /// The pair's structural gap: the largest of its signed distances over
    /// random configurations in the joint ranges, m (they are never farther
    /// apart); None where not sampled.
    pub structural_gap_m: Option<f64>,
    /// Whether the closest approach is within 0.5 mm of the structural gap:
    /// the pair is that close by construction, not by the motion.
    pub by_construction: bool,
}

/// A pair the clearance check leaves out, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExcludedPair {
    /// Link or obstacle names.
    pub a: String,
    /// The other link or obstacle name.
    pub b: String,
    /// Why the pair is left out, in words.
    pub reason: String,
}

/// A `lin` segment of the plan: the tip moves on a straight line (and its
/// orientation by slerp) between these times.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinSegment {
    /// The waypoint the segment ends at, 1-based.
    pub waypoint: usize,
    /// When the segment starts, s.
    pub start_s: f64,
    /// When the segment ends, s.
    pub end_s: f64,
}

/// A span where the distance stays below the high-risk threshold (5 mm)
/// for longer than 0.1 s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RiskSpan {
    /// When the span starts, s.
    pub start_s: f64,
    /// When the span ends, s.
    pub end_s: f64,
    /// Smallest distance in the span, m.
    pub min_distance_m: f64,
    /// The closest pair's first link or obstacle name.
    pub a: String,
    /// The closest pair's second link or obstacle name.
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
    /// When it first happens, s.
    pub t_s: f64,
    /// What is exceeded, in words.
    pub what: String,
}

/// Wall time of each step, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StepTimes {
    /// Path through the waypoints, ms.
    pub path_ms: f64,
    /// Time parameterisation, ms.
    pub parameterisation_ms: f64,
    /// Resampling at the fixed time step, ms.
    pub resample_ms: f64,
    /// Clearance checks, ms.
    pub collision_ms: f64,
    /// Workspace region checks, ms.
    pub workspace_ms: f64,
}

/// The `--json` summary of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// urdf-tool's version (Cargo package version).
    pub tool_version: String,
    /// The robot's name.
    pub robot: String,
    /// SHA-256 of the robot description, lowercase hex.
    pub urdf_sha256: String,
    /// SHA-256 of the waypoint file, lowercase hex.
    pub waypoints_sha256: String,
    /// SHA-256 of the scene file; None without a scene.
    pub scene_sha256: Option<String>,
    /// SHA-256 of the `--limits` file; None without one.
    pub limits_sha256: Option<String>,
    /// The chain's base link (its frame is the base frame).
    pub base_link: String,
    /// The chain's tip link.
    pub tip_link: String,
    /// Names of the chain coordinates, in `q` order.
    pub joints: Vec<String>,
    /// Number of waypoints.
    pub waypoints: usize,
    /// Trajectory duration, s.
    pub duration_s: f64,
    /// Path + parameterisation + resampling (not collision or workspace
    /// checks, which are in `step_times`).
    pub compute_time_ms: f64,
    /// Wall time of each step, ms.
    pub step_times: StepTimes,
    /// Resampling time step, s.
    pub dt_s: f64,
    /// Points of the path grid the parameterisation solved on.
    pub grid_points: usize,
    /// How exact feasibility between grid points was reached.
    pub feasibility: String,
    /// Fraction of the velocity limits used.
    pub velocity_scale: f64,
    /// Torque limits = URDF effort times this; None: no torque limits.
    pub effort_scale: Option<f64>,
    /// Fraction of the jerk limits used (jerk-limited plans only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk_scale: Option<f64>,
    /// Limits and peaks of each chain coordinate.
    pub joint_margins: Vec<JointMargin>,
    /// Fraction of samples whose tip is inside the workspace region, and
    /// which region ("hull of N samples, seed S", "scene cell", "STL file").
    pub constraint_satisfaction_rate: Option<f64>,
    /// The workspace region's name; None without a region.
    pub workspace_region: Option<String>,
    /// Smallest allowed distance to obstacles and between links, m.
    pub safety_margin_m: f64,
    /// The closest approach of any checked pair (links and obstacles: the
    /// safety margin's check); None without pairs to check.
    pub min_distance: Option<Closest>,
    /// The closest approach between the robot and a scene obstacle (what the
    /// collision risk index is made of); None without obstacles.
    #[serde(default)]
    pub obstacle_clearance: Option<Closest>,
    /// Each checked pair of the robot's own links, closest over the
    /// trajectory first, with the pair's structural gap.
    #[serde(default)]
    pub self_clearance: Vec<PairClearance>,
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
    /// Distance to an obstacle below which samples count towards the
    /// collision risk index, m.
    pub cri_distance_m: f64,
    /// Collision risk index, s/mm: sum of dt / d_mm over samples whose
    /// distance d to the closest obstacle is below `cri_distance_m`.
    pub cri_s_per_mm: f64,
    /// Spans closer than 5 mm to an obstacle for longer than 0.1 s.
    pub high_risk_spans: Vec<RiskSpan>,
    /// Target cycle time, s; None without one.
    pub takt_target_s: Option<f64>,
    /// (target - duration) / target.
    pub takt_margin: Option<f64>,
    /// Constraints the final trajectory does not meet, in time order.
    pub violations: Vec<Violation>,
}
