//! The numbers of a report: what `--json` writes and what the PDF prints.
//!
//! Units are in field names (m, rad, s, N·m); positions are in the chain's
//! base frame. Nothing here depends on wall time except
//! [`Report::step_times_ms`], which the PDF prints only when the template
//! asks for it.

use serde::Serialize;

use crate::plan::{Closest, ExcludedPair, JointMargin, RiskSpan, Violation};
use crate::workspace::Checkpoint;
use crate::workspace::dexterity::Stats;

/// Outcome of one criterion, and the overall verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Not evaluated (its input was not given).
    NotRun,
    Pass,
    Warn,
    /// Overall only: no required criterion failed, but one did not run.
    Incomplete,
    Fail,
}

impl Status {
    pub fn label(self) -> &'static str {
        match self {
            Status::NotRun => "NOT RUN",
            Status::Pass => "PASS",
            Status::Warn => "WARN",
            Status::Incomplete => "INCOMPLETE",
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
    /// Its key in the template (`acceptance.criteria`).
    pub key: String,
    pub name: String,
    /// Whether the acceptance covers it (else informative: it does not
    /// enter the overall verdict).
    pub required: bool,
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
    /// SHA-256 of the URDF text the model was built from: for a xacro
    /// input, of its expansion.
    pub urdf_sha256: String,
    /// For a xacro input, how many xacro and YAML files the expansion read
    /// (each hashed in the reproducibility block); 0 for a URDF.
    pub xacro_sources: usize,
    pub customer: String,
    pub project: String,
    pub author: String,
    pub organisation: String,
    /// The template's date, else SOURCE_DATE_EPOCH as YYYY-MM-DD (UTC).
    pub date: Option<String>,
    pub base_link: String,
    pub tip_link: String,
    pub joints: Vec<String>,
    /// Per chain coordinate: prismatic (m) rather than angular (rad).
    pub prismatic: Vec<bool>,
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
    /// Commanded TCP position, base frame, m.
    pub position_m: [f64; 3],
    /// Whether IK reached it on the cube's branch (tolerance 1e-6 m, rad).
    pub reached: bool,
    /// IK solution, rad or m, in `TitleBlock::joints` order.
    pub q: Vec<f64>,
    /// Largest |q - q(P1)| over the joints, rad or m (0 for P1).
    pub joint_change_from_p1: f64,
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
    /// TCP orientation held over the cube, roll pitch yaw (rad) and as a
    /// unit quaternion (x, y, z, w), base frame.
    pub orientation_rpy_rad: [f64; 3],
    pub orientation_quat_xyzw: [f64; 4],
    /// How the cube was placed: from the template's centre and edge, the
    /// largest in the template's search box, or the largest above the
    /// mounting plane.
    pub placement: String,
    /// The fixed workspace sampling the search uses (independent of
    /// `--seed` and `--samples`).
    pub search_samples: u64,
    pub search_seed: u64,
    /// The configuration P1 is solved nearest to, and where it comes from.
    pub reference_q: Vec<f64>,
    pub reference_source: String,
    /// How P2..P5 share P1's IK branch, in words.
    pub branch: String,
    /// Lowest corner of the cube above the mounting plane, m.
    pub mounting_clearance_m: Option<f64>,
    pub lattice_step_m: f64,
    /// Lattice points inside the hull that were tested by IK, and how many
    /// were reached at the tool orientation.
    pub lattice_tested: usize,
    pub lattice_reached: usize,
    /// None when no cube of two lattice points per edge was found.
    pub centre_m: Option<[f64; 3]>,
    pub edge_m: Option<f64>,
    /// The test load on the tool (rated payload times the load percent),
    /// kg, at `payload_com_m` in the tip frame.
    pub payload_kg: f64,
    pub payload_com_m: [f64; 3],
    pub poses: Vec<IsoPose>,
}

/// Test conditions as recorded (template `[conditions]`) with the test
/// load they give and the ISO 9283 test sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TestConditions {
    pub speed_percent: f64,
    pub load_percent: f64,
    pub rated_payload_kg: f64,
    pub test_load_kg: f64,
    pub ambient_temperature_c: Option<f64>,
    pub warm_up: String,
    /// The pose sequence of one cycle (ISO 9283:1998, 7.2.1).
    pub sequence: Vec<String>,
    /// Cycles ISO 9283:1998, 6.9 asks for.
    pub cycles: usize,
}

/// One joint's peak torque over the trajectory against its URDF effort.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointTorque {
    pub joint: String,
    /// N·m or N.
    pub max_abs_torque: f64,
    pub effort: Option<f64>,
    pub ratio: Option<f64>,
}

/// How far a `lin` segment's TCP leaves its straight line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinDeviation {
    /// The waypoint the segment ends at, 1-based.
    pub waypoint: usize,
    pub start_s: f64,
    pub end_s: f64,
    /// Line length, m.
    pub length_m: f64,
    pub max_position_deviation_m: f64,
    pub max_orientation_deviation_rad: f64,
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
    /// Peak |tau| against the URDF effort (what the drives are rated for).
    pub joint_torques: Vec<JointTorque>,
    pub violations: Vec<Violation>,
    pub excluded_pairs: Vec<ExcludedPair>,
    /// Lowest TCP height above the mounting plane over the samples, m, and
    /// how many samples are below it (None: no trajectory samples).
    pub tcp_min_height_m: Option<f64>,
    pub tcp_samples_below_plane: usize,
    pub lin_segments: Vec<LinDeviation>,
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
    /// the barycentre, m; RP = l_mean + 3 S_l (None for one cycle: no
    /// repeatability from one measurement).
    pub l_mean_m: f64,
    pub s_l_m: Option<f64>,
    pub rp_m: Option<f64>,
    /// With orientations: mean and 3 S of the rotation error components
    /// about base x, y, z (rad), and the angle of the mean error (rad).
    pub ap_abc_rad: Option<[f64; 3]>,
    pub rp_abc_rad: Option<[f64; 3]>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measured {
    pub source: String,
    pub poses: Vec<PoseAccuracy>,
    /// ISO 9283:1998, 6.9: fewest cycles of a measured pose, poses never
    /// measured, and cycles whose poses were not measured in the order
    /// P1, P5, P4, P3, P2 (or not all five).
    pub fewest_cycles: usize,
    pub missing_poses: Vec<String>,
    pub cycles_out_of_sequence: usize,
    pub cycles_total: usize,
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
    pub conditions: TestConditions,
    pub reproducibility: Reproducibility,
    pub template: crate::report::Template,
    pub step_times_ms: StepTimes,
}
