//! The numbers of a report: what `--json` writes and what the PDF prints.
//!
//! Units are in field names (m, rad, s, N·m); positions are in the chain's
//! base frame. Nothing here depends on wall time except
//! [`Report::step_times_ms`], which the PDF prints only when the template
//! asks for it.

use serde::Serialize;

use crate::plan::{Closest, JointMargin, RiskSpan};
use crate::workspace::Checkpoint;
use crate::workspace::dexterity::Stats;

/// Outcome of one criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Not evaluated (its input was not given); never fails the report.
    NotRun,
    Pass,
    Warn,
    Fail,
}

impl Status {
    pub fn label(self) -> &'static str {
        match self {
            Status::NotRun => "NOT RUN",
            Status::Pass => "PASS",
            Status::Warn => "WARN",
            Status::Fail => "FAIL",
        }
    }
}

/// Which way a criterion's thresholds read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Pass at or below `pass`, warn at or below `warn`.
    LowerIsBetter,
    /// Pass at or above `pass`, warn at or above `warn`.
    HigherIsBetter,
}

/// One row of the summary table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Criterion {
    pub name: String,
    /// The measured value (None: not run).
    pub value: Option<f64>,
    pub unit: String,
    pub direction: Direction,
    pub pass: f64,
    pub warn: f64,
    pub status: Status,
    /// What the value is, or why it was not run.
    pub note: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TitleBlock {
    pub title: String,
    pub robot: String,
    /// The URDF path as given.
    pub urdf: String,
    pub urdf_sha256: String,
    pub customer: String,
    pub project: String,
    pub author: String,
    pub organisation: String,
    /// The template's date, else SOURCE_DATE_EPOCH as YYYY-MM-DD (UTC).
    pub date: Option<String>,
    pub base_link: String,
    pub tip_link: String,
    pub joints: Vec<String>,
}

/// One validate finding.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    pub severity: String,
    pub code: String,
    pub rule: String,
    /// `file:line:column`.
    pub location: String,
    pub message: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoundTrip {
    pub base: String,
    pub tip: String,
    pub samples: usize,
    pub passed: usize,
    pub seed: u64,
    pub max_restarts: usize,
    pub position_tolerance_m: f64,
    pub rotation_tolerance_rad: f64,
    pub max_position_error_m: f64,
    pub median_position_error_m: f64,
    pub max_rotation_error_rad: f64,
    pub median_rotation_error_rad: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Audit {
    pub errors: usize,
    pub warnings: usize,
    pub infos: usize,
    /// Errors first, then warnings, then infos; in file order within each.
    pub findings: Vec<Finding>,
    pub round_trip: Option<RoundTrip>,
}

/// Where the near-singular configurations put the tip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SingularRegion {
    pub count: usize,
    pub centroid_m: [f64; 3],
    pub bbox_min_m: [f64; 3],
    pub bbox_max_m: [f64; 3],
    /// Median distance from the base z axis, m.
    pub median_radius_m: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorkspaceNumbers {
    pub samples: u64,
    pub seed: u64,
    pub voxel_edge_m: f64,
    pub hull_dimension: u8,
    pub hull_volume_m3: f64,
    pub hull_area_m2: f64,
    pub hull_vertices: usize,
    pub occupied_voxels: u64,
    pub occupied_volume_m3: f64,
    pub projected_area_xy_m2: f64,
    pub projected_area_xz_m2: f64,
    pub projected_area_yz_m2: f64,
    pub bbox_min_m: [f64; 3],
    pub bbox_max_m: [f64; 3],
    pub max_reach_m: f64,
    pub min_reach_m: f64,
    pub max_reach_from_first_axis_m: f64,
    pub min_reach_from_first_axis_m: f64,
    pub dexterity_samples: u64,
    pub manipulability: Option<Stats>,
    pub inverse_condition: Option<Stats>,
    pub singular_threshold: f64,
    pub singular_fraction: f64,
    pub singular_region: Option<SingularRegion>,
    pub convergence: Vec<Checkpoint>,
}

/// One ISO 9283 pose and how the robot holds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IsoPose {
    /// "P1" .. "P5".
    pub name: String,
    /// Commanded position, base frame, m.
    pub position_m: [f64; 3],
    /// IK solution, rad or m, in `TitleBlock::joints` order.
    pub q: Vec<f64>,
    pub ik_position_error_m: f64,
    pub ik_rotation_error_rad: f64,
    /// Smallest singular value of the 6 x n geometric Jacobian (linear rows
    /// m/rad, angular rows rad/rad).
    pub min_singular_value: f64,
    /// Smallest distance to a joint limit as a fraction of the joint's range
    /// (0 at a limit, 0.5 mid-range), and its joint (None: no bounded joint).
    pub joint_limit_margin: Option<f64>,
    pub joint_limit_joint: Option<String>,
    /// Largest |g(q)| / effort over the model's coordinates with the rated
    /// payload, and its joint (None: no effort limits).
    pub gravity_torque_ratio: Option<f64>,
    pub gravity_torque_joint: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IsoCube {
    /// Tool orientation held over the cube, roll pitch yaw (rad) and as a
    /// unit quaternion (x, y, z, w), base frame.
    pub orientation_rpy_rad: [f64; 3],
    pub orientation_quat_xyzw: [f64; 4],
    pub lattice_step_m: f64,
    /// Lattice points inside the hull that were tested by IK, and how many
    /// were reached at the tool orientation.
    pub lattice_tested: usize,
    pub lattice_reached: usize,
    /// None when no cube of two lattice points per edge was found.
    pub centre_m: Option<[f64; 3]>,
    pub edge_m: Option<f64>,
    pub payload_kg: f64,
    pub payload_com_m: [f64; 3],
    pub poses: Vec<IsoPose>,
}

/// A trajectory's numbers, from the plan summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryNumbers {
    pub source: String,
    pub waypoints: usize,
    pub duration_s: f64,
    pub dt_s: f64,
    pub takt_target_s: Option<f64>,
    pub takt_margin: Option<f64>,
    pub constraint_satisfaction_rate: Option<f64>,
    pub workspace_region: Option<String>,
    pub min_distance: Option<Closest>,
    pub safety_margin_m: f64,
    pub cri_distance_m: f64,
    pub cri_s_per_mm: f64,
    pub high_risk_spans: Vec<RiskSpan>,
    pub joint_margins: Vec<JointMargin>,
    pub violations: usize,
    /// Samples of the drawn trajectory (0: figures not drawn, summary only).
    pub trajectory_samples: usize,
}

/// AP and RP of one ISO pose (ISO 9283:1998, 7.2.1 and 7.2.2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseAccuracy {
    pub pose: String,
    pub cycles: usize,
    pub commanded_m: [f64; 3],
    /// Barycentre of the measured positions, m.
    pub mean_m: [f64; 3],
    /// APx, APy, APz (mean - commanded), m, and AP, m.
    pub ap_xyz_m: [f64; 3],
    pub ap_m: f64,
    /// Mean and sample standard deviation (n - 1) of the distances l_j to
    /// the barycentre, m; RP = l_mean + 3 S_l.
    pub l_mean_m: f64,
    pub s_l_m: f64,
    pub rp_m: f64,
    /// With orientations: mean and 3 S of the rotation error components
    /// about base x, y, z (rad), and the angle of the mean error (rad).
    pub ap_abc_rad: Option<[f64; 3]>,
    pub rp_abc_rad: Option<[f64; 3]>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measured {
    pub source: String,
    pub poses: Vec<PoseAccuracy>,
}

/// A hashed input file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HashedFile {
    pub role: String,
    pub path: String,
    pub sha256: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reproducibility {
    pub tool_version: String,
    /// The tool's git commit at build time ("unknown" outside a checkout).
    pub git_commit: String,
    pub platform: String,
    pub command_line: Vec<String>,
    pub files: Vec<HashedFile>,
    pub workspace_seed: u64,
    pub workspace_samples: u64,
    pub round_trip_seed: u64,
    pub round_trip_samples: usize,
    pub cube_lattice_cells: u32,
    pub ik_max_restarts: usize,
    pub source_date_epoch: Option<i64>,
}

/// Wall time of each step, ms (varies between runs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StepTimes {
    pub validate_ms: f64,
    pub workspace_ms: f64,
    pub iso_cube_ms: f64,
    pub render_ms: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub tool: String,
    pub overall: Status,
    pub title: TitleBlock,
    pub summary: Vec<Criterion>,
    pub audit: Audit,
    pub workspace: WorkspaceNumbers,
    pub iso_cube: Option<IsoCube>,
    pub trajectory: Option<TrajectoryNumbers>,
    pub measured: Option<Measured>,
    pub reproducibility: Reproducibility,
    pub template: crate::report::Template,
    pub step_times_ms: StepTimes,
}
