//! The numbers of a report: what `--json` writes and what the PDF prints.
//!
//! Units are in field names (m, rad, s, N·m); positions are in the chain's
//! base frame. Nothing here depends on wall time except
//! [`Report::step_times_ms`], which the PDF prints only when the template
//! asks for it.

use serde::Serialize;

use crate::plan::{Closest, ExcludedPair, JointMargin, PairClearance, RiskSpan, Violation};
use crate::workspace::Checkpoint;
use crate::workspace::dexterity::Stats;

/// Outcome of one criterion, and the overall verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Not evaluated (its input was not given).
    NotRun,
    /// Within the pass threshold.
    Pass,
    /// Past the pass threshold, within the warn one.
    Warn,
    /// Overall only: no required criterion failed, but one did not run.
    Incomplete,
    /// Past the warn threshold (overall: a required criterion failed).
    Fail,
}

impl Status {
    /// The label the PDF prints (`"PASS"`, `"NOT RUN"`, ...).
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
    /// Its name as the report prints it.
    pub name: String,
    /// Whether the acceptance covers it (else informative: it does not
    /// enter the overall verdict).
    pub required: bool,
    /// The measured value (None: not run).
    pub value: Option<f64>,
    /// The value's unit as printed (e.g. `m`, `%`).
    pub unit: String,
    /// Which way the thresholds read.
    pub direction: Direction,
    /// The pass threshold, in `unit`.
    pub pass: f64,
    /// The warn threshold, in `unit`.
    pub warn: f64,
    /// The outcome.
    pub status: Status,
    /// What the value is, or why it was not run.
    pub note: String,
}

/// What the title page says: the document, the robot, the chain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TitleBlock {
    /// The report's title (template).
    pub title: String,
    /// The robot's name.
    pub robot: String,
    /// The URDF path as given.
    pub urdf: String,
    /// SHA-256 of the URDF text the model was built from: for a xacro
    /// input, of its expansion.
    pub urdf_sha256: String,
    /// For a xacro input, how many xacro and YAML files the expansion read
    /// (each hashed in the reproducibility block); 0 for a URDF.
    pub xacro_sources: usize,
    /// Customer (template; may be empty).
    pub customer: String,
    /// Project (template; may be empty).
    pub project: String,
    /// Author (template; may be empty).
    pub author: String,
    /// Organisation (template; may be empty).
    pub organisation: String,
    /// The report's date, YYYY-MM-DD: the template's `date`, else the
    /// day of SOURCE_DATE_EPOCH (UTC); None: undated, a draft.
    pub date: Option<String>,
    /// That date as a Unix time, s (the PDF's creation date).
    pub date_epoch_s: Option<i64>,
    /// The chain's base link (its frame is the base frame).
    pub base_link: String,
    /// The chain's tip link.
    pub tip_link: String,
    /// Names of the chain coordinates, in `q` order.
    pub joints: Vec<String>,
    /// Per chain coordinate: prismatic (m) rather than angular (rad).
    pub prismatic: Vec<bool>,
}

/// One validate finding.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    /// "error", "warning" or "info".
    pub severity: String,
    /// The rule code (e.g. `U207`).
    pub code: String,
    /// The rule name.
    pub rule: String,
    /// `file:line:column`.
    pub location: String,
    /// What the rule found.
    pub message: String,
}

/// The FK/IK round trip of `validate`, as run for the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RoundTrip {
    /// The chain's base link.
    pub base: String,
    /// The chain's tip link.
    pub tip: String,
    /// Random configurations tried.
    pub samples: usize,
    /// Samples IK solved within both tolerances and the joint limits.
    pub passed: usize,
    /// Seed of the random streams.
    pub seed: u64,
    /// IK restarts allowed per target.
    pub max_restarts: usize,
    /// IK position tolerance, m.
    pub position_tolerance_m: f64,
    /// IK rotation tolerance, rad.
    pub rotation_tolerance_rad: f64,
    /// Largest position error over the samples, m.
    pub max_position_error_m: f64,
    /// Median position error over the samples, m.
    pub median_position_error_m: f64,
    /// Largest rotation error over the samples, rad.
    pub max_rotation_error_rad: f64,
    /// Median rotation error over the samples, rad.
    pub median_rotation_error_rad: f64,
}

/// The static checks and the round trip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Audit {
    /// Findings of severity error.
    pub errors: usize,
    /// Findings of severity warning.
    pub warnings: usize,
    /// Findings of severity info.
    pub infos: usize,
    /// Errors first, then warnings, then infos; in file order within each.
    pub findings: Vec<Finding>,
    /// The round trip; None when it was not run.
    pub round_trip: Option<RoundTrip>,
}

/// Where the near-singular configurations put the tip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SingularRegion {
    /// Near-singular configurations in the dexterity subsample.
    pub count: usize,
    /// Mean of their tip positions, base frame, m.
    pub centroid_m: [f64; 3],
    /// Lowest corner of their bounding box, base frame, m.
    pub bbox_min_m: [f64; 3],
    /// Highest corner of their bounding box, base frame, m.
    pub bbox_max_m: [f64; 3],
    /// Median distance from the base z axis, m.
    pub median_radius_m: f64,
}

/// The workspace of the chain (`urdf-tool workspace` numbers).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorkspaceNumbers {
    /// Configurations sampled.
    pub samples: u64,
    /// Seed of the random streams.
    pub seed: u64,
    /// Voxel edge, m.
    pub voxel_edge_m: f64,
    /// Dimension of the convex hull (3 for a solid).
    pub hull_dimension: u8,
    /// Convex hull volume, m³.
    pub hull_volume_m3: f64,
    /// Convex hull surface area, m².
    pub hull_area_m2: f64,
    /// Vertices of the convex hull.
    pub hull_vertices: usize,
    /// Voxels reached by at least one sample.
    pub occupied_voxels: u64,
    /// Occupied voxels times the voxel volume, m³.
    pub occupied_volume_m3: f64,
    /// Occupied area seen along z, m².
    pub projected_area_xy_m2: f64,
    /// Occupied area seen along y, m².
    pub projected_area_xz_m2: f64,
    /// Occupied area seen along x, m².
    pub projected_area_yz_m2: f64,
    /// Lowest corner of the tip positions' bounding box, base frame, m.
    pub bbox_min_m: [f64; 3],
    /// Highest corner of that bounding box, base frame, m.
    pub bbox_max_m: [f64; 3],
    /// Largest tip distance from the base frame origin, m.
    pub max_reach_m: f64,
    /// Smallest tip distance from the base frame origin, m.
    pub min_reach_m: f64,
    /// Largest tip distance from the first joint's axis, m.
    pub max_reach_from_first_axis_m: f64,
    /// Smallest tip distance from the first joint's axis, m.
    pub min_reach_from_first_axis_m: f64,
    /// Configurations in the dexterity subsample.
    pub dexterity_samples: u64,
    /// Yoshikawa manipulability over the subsample; None when it is empty.
    pub manipulability: Option<Stats>,
    /// Inverse condition number over the subsample; None when it is empty.
    pub inverse_condition: Option<Stats>,
    /// Inverse condition number below which a sample is near-singular.
    pub singular_threshold: f64,
    /// Fraction of the subsample that is near-singular.
    pub singular_fraction: f64,
    /// Where the near-singular samples put the tip; None when there are none.
    pub singular_region: Option<SingularRegion>,
    /// Hull and occupied volumes at 10, 25, 50 and 100 % of the samples.
    pub convergence: Vec<Checkpoint>,
}

/// One ISO 9283 pose and how the robot holds it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IsoPose {
    /// "P1" .. "P5".
    pub name: String,
    /// Commanded TCP position, base frame, m.
    pub position_m: [f64; 3],
    /// Whether IK reached it on the cube's branch (tolerance 1e-6 m, rad)
    /// clear of collisions. The numbers below are None where it is not.
    pub reached: bool,
    /// Why an IK solution on the branch does not count: the pairs it
    /// collides in (self or scene), as "a - b overlap 8.7 mm".
    pub collision: Option<String>,
    /// IK solution, rad or m, in `TitleBlock::joints` order.
    pub q: Option<Vec<f64>>,
    /// Largest |q - q(P1)| over the joints, rad or m (0 for P1).
    pub joint_change_from_p1: Option<f64>,
    /// IK position error at the pose, m.
    pub ik_position_error_m: Option<f64>,
    /// IK rotation error at the pose, rad.
    pub ik_rotation_error_rad: Option<f64>,
    /// Smallest singular value of the 6 x n geometric Jacobian (linear rows
    /// m/rad, angular rows rad/rad).
    pub min_singular_value: Option<f64>,
    /// Smallest distance to a joint limit as a fraction of the joint's range
    /// (0 at a limit, 0.5 mid-range), and its joint (None: no bounded joint).
    pub joint_limit_margin: Option<f64>,
    /// The joint of `joint_limit_margin`.
    pub joint_limit_joint: Option<String>,
    /// Largest |g(q)| / effort over the model's coordinates with the rated
    /// payload, and its joint (None: no effort limits).
    pub gravity_torque_ratio: Option<f64>,
    /// The joint of `gravity_torque_ratio`.
    pub gravity_torque_joint: Option<String>,
}

/// The ISO 9283 test cube and its five poses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IsoCube {
    /// TCP orientation held over the cube, roll pitch yaw (rad) and as a
    /// unit quaternion (x, y, z, w), base frame.
    pub orientation_rpy_rad: [f64; 3],
    /// The same orientation as a unit quaternion (x, y, z, w), base frame.
    pub orientation_quat_xyzw: [f64; 4],
    /// How the cube was placed: from the template's centre and edge, the
    /// largest in the template's search box, or the largest above the
    /// mounting plane.
    pub placement: String,
    /// The fixed workspace sampling the search uses (independent of
    /// `--seed` and `--samples`).
    pub search_samples: u64,
    /// Seed of that fixed sampling.
    pub search_seed: u64,
    /// The configuration P1 is solved nearest to, and where it comes from.
    pub reference_q: Vec<f64>,
    /// Where `reference_q` comes from, in words.
    pub reference_source: String,
    /// How P2..P5 share P1's IK branch, in words.
    pub branch: String,
    /// Lowest corner of the cube above the mounting plane, m.
    pub mounting_clearance_m: Option<f64>,
    /// Spacing of the lattice the cube is searched on, m.
    pub lattice_step_m: f64,
    /// Lattice points inside the hull that were tested by IK, and how many
    /// were reached at the tool orientation.
    pub lattice_tested: usize,
    /// Lattice points IK reached at the tool orientation.
    pub lattice_reached: usize,
    /// None when no cube of two lattice points per edge was found.
    pub centre_m: Option<[f64; 3]>,
    /// Cube edge, m; None when no cube was found.
    pub edge_m: Option<f64>,
    /// The test load on the tool (rated payload times the load percent),
    /// kg, at `payload_com_m` in the tip frame.
    pub payload_kg: f64,
    /// Centre of mass of the test load in the tip frame, m.
    pub payload_com_m: [f64; 3],
    /// P1 to P5 (empty when no cube was found).
    pub poses: Vec<IsoPose>,
}

/// Test conditions as recorded (template `[conditions]`) with the test
/// load they give and the ISO 9283 test sequence.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TestConditions {
    /// Speed of the pose tests as recorded, % of rated (None: not recorded).
    pub speed_percent: Option<f64>,
    /// Load as recorded, % of the rated payload.
    pub load_percent: f64,
    /// Rated payload, kg (0: not given).
    pub rated_payload_kg: f64,
    /// The tool's mass, kg (0: not given).
    pub tool_mass_kg: f64,
    /// The test load, kg (0: tested unloaded): `load_percent` of the rated
    /// payload, or the tool without one.
    pub test_load_kg: f64,
    /// The test load's centre of mass in the tip link frame, m.
    pub test_load_com_m: [f64; 3],
    /// Ambient temperature, °C; None when not recorded.
    pub ambient_temperature_c: Option<f64>,
    /// The warm-up as recorded, in words (may be empty).
    pub warm_up: String,
    /// The pose sequence of one cycle (ISO 9283:1998, 7.2.1).
    pub sequence: Vec<String>,
    /// Cycles ISO 9283:1998, 6.9 asks for.
    pub cycles: usize,
    /// Fewest cycles measured of a pose (None: no measurements).
    pub measured_cycles: Option<usize>,
}

/// One joint's peak torque over the trajectory against its URDF effort.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointTorque {
    /// The joint's name.
    pub joint: String,
    /// N·m or N.
    pub max_abs_torque: f64,
    /// URDF effort limit, N·m or N; None when not positive.
    pub effort: Option<f64>,
    /// `max_abs_torque / effort`; None without an effort limit.
    pub ratio: Option<f64>,
}

/// How far a `lin` segment's TCP leaves its straight line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinDeviation {
    /// The waypoint the segment ends at, 1-based.
    pub waypoint: usize,
    /// When the segment starts, s.
    pub start_s: f64,
    /// When the segment ends, s.
    pub end_s: f64,
    /// Line length, m.
    pub length_m: f64,
    /// Largest TCP distance from the straight line, m.
    pub max_position_deviation_m: f64,
    /// Largest TCP angle from the slerped orientation, rad.
    pub max_orientation_deviation_rad: f64,
}

/// A trajectory's numbers, from the plan summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryNumbers {
    /// Where the trajectory came from, as printed.
    pub source: String,
    /// Number of waypoints.
    pub waypoints: usize,
    /// The plan's velocity scale: the fraction of the URDF velocity limits
    /// it was made under.
    pub velocity_scale: f64,
    /// Trajectory duration, s.
    pub duration_s: f64,
    /// Resampling time step, s.
    pub dt_s: f64,
    /// Target cycle time, s; None without one.
    pub takt_target_s: Option<f64>,
    /// (target - duration) / target; None without a target.
    pub takt_margin: Option<f64>,
    /// Fraction of samples with the tip inside the workspace region; None without one.
    pub constraint_satisfaction_rate: Option<f64>,
    /// The workspace region's name; None without one.
    pub workspace_region: Option<String>,
    /// The closest approach of any checked pair (links and obstacles);
    /// None without pairs to check.
    pub min_distance: Option<Closest>,
    /// The closest approach to a scene obstacle; None without obstacles.
    pub obstacle_clearance: Option<Closest>,
    /// Each checked pair of the robot's own links with its structural gap,
    /// closest first.
    pub self_clearance: Vec<PairClearance>,
    /// Smallest allowed distance to obstacles and between links, m.
    pub safety_margin_m: f64,
    /// Distance to an obstacle below which samples count towards the
    /// collision risk index, m.
    pub cri_distance_m: f64,
    /// Collision risk index, s/mm.
    pub cri_s_per_mm: f64,
    /// Spans closer than 5 mm to an obstacle for longer than 0.1 s.
    pub high_risk_spans: Vec<RiskSpan>,
    /// Limits and peaks of each chain coordinate.
    pub joint_margins: Vec<JointMargin>,
    /// Peak |tau| against the URDF effort (what the drives are rated for).
    pub joint_torques: Vec<JointTorque>,
    /// Constraints the trajectory does not meet, in time order.
    pub violations: Vec<Violation>,
    /// Pairs the clearance check leaves out, and why.
    pub excluded_pairs: Vec<ExcludedPair>,
    /// Lowest TCP height above the mounting plane over the samples, m, and
    /// how many samples are below it (None: no trajectory samples).
    pub tcp_min_height_m: Option<f64>,
    /// Trajectory samples with the TCP below the mounting plane.
    pub tcp_samples_below_plane: usize,
    /// How far each `lin` segment leaves its straight line.
    pub lin_segments: Vec<LinDeviation>,
    /// Samples of the drawn trajectory (0: figures not drawn, summary only).
    pub trajectory_samples: usize,
}

/// AP and RP of one ISO pose (ISO 9283:1998, 7.2.1 and 7.2.2).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseAccuracy {
    /// "P1" .. "P5".
    pub pose: String,
    /// Measurements of the pose.
    pub cycles: usize,
    /// Commanded position, base frame, m.
    pub commanded_m: [f64; 3],
    /// Barycentre of the measured positions, m.
    pub mean_m: [f64; 3],
    /// APx, APy, APz (mean - commanded), m, and AP, m.
    pub ap_xyz_m: [f64; 3],
    /// Positioning accuracy AP, m.
    pub ap_m: f64,
    /// Mean and sample standard deviation (n - 1) of the distances l_j to
    /// the barycentre, m; RP = l_mean + 3 S_l (None for one cycle: no
    /// repeatability from one measurement).
    pub l_mean_m: f64,
    /// Sample standard deviation S_l of the distances, m; None for one cycle.
    pub s_l_m: Option<f64>,
    /// Positioning repeatability RP = l_mean + 3 S_l, m; None for one cycle.
    pub rp_m: Option<f64>,
    /// With orientations: mean and 3 S of the rotation error components
    /// about base x, y, z (rad), and the angle of the mean error (rad).
    pub ap_abc_rad: Option<[f64; 3]>,
    /// Orientation repeatability about base x, y, z (3 S), rad; None without orientations.
    pub rp_abc_rad: Option<[f64; 3]>,
}

/// ISO 9283 accuracy and repeatability from measured poses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measured {
    /// The measurement file, as given.
    pub source: String,
    /// AP and RP of each measured pose.
    pub poses: Vec<PoseAccuracy>,
    /// ISO 9283:1998, 6.9: fewest cycles of a measured pose, poses never
    /// measured, and cycles whose poses were not measured in the order
    /// P1, P5, P4, P3, P2 (or not all five).
    pub fewest_cycles: usize,
    /// Poses never measured ("P1" .. "P5").
    pub missing_poses: Vec<String>,
    /// Cycles not measured in the order P1, P5, P4, P3, P2 (or not all five).
    pub cycles_out_of_sequence: usize,
    /// Cycles in the file.
    pub cycles_total: usize,
    /// What the file says of its origin (its leading `#` lines).
    pub provenance: Vec<String>,
    /// Whether it calls itself synthetic or simulated.
    pub synthetic: bool,
}

/// A hashed input file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HashedFile {
    /// What the file is: "urdf", "xacro", "xacro include", "xacro yaml", "mesh".
    pub role: String,
    /// Its path as printed.
    pub path: String,
    /// SHA-256 of its bytes, lowercase hex ("unreadable" for a mesh that could not be read).
    pub sha256: String,
}

/// What it takes to reproduce the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reproducibility {
    /// urdf-tool's version (Cargo package version).
    pub tool_version: String,
    /// The tool's git commit at build time ("unknown" outside a checkout).
    pub git_commit: String,
    /// `ARCH-OS` of the machine (e.g. `x86_64-linux`).
    pub platform: String,
    /// The command line as given.
    pub command_line: Vec<String>,
    /// The directory it was run in (its relative paths start there).
    pub working_directory: String,
    /// Every input file, hashed.
    pub files: Vec<HashedFile>,
    /// Seed of the workspace sampling.
    pub workspace_seed: u64,
    /// Workspace configurations sampled.
    pub workspace_samples: u64,
    /// Seed of the round trip.
    pub round_trip_seed: u64,
    /// Round-trip configurations.
    pub round_trip_samples: usize,
    /// Lattice cells along the longest side of the cube search box.
    pub cube_lattice_cells: u32,
    /// IK restarts allowed per target.
    pub ik_max_restarts: usize,
    /// SOURCE_DATE_EPOCH, s since 1970 UTC; None when unset.
    pub source_date_epoch: Option<i64>,
}

/// Wall time of each step, ms (varies between runs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StepTimes {
    /// Static checks and round trip, ms.
    pub validate_ms: f64,
    /// Workspace sampling, ms.
    pub workspace_ms: f64,
    /// ISO cube search and poses, ms.
    pub iso_cube_ms: f64,
    /// PDF rendering, ms.
    pub render_ms: f64,
}

/// Everything a report says: the `--json` file, and what the PDF prints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// `urdf-tool VERSION`.
    pub tool: String,
    /// The overall verdict.
    pub overall: Status,
    /// The title block.
    pub title: TitleBlock,
    /// The acceptance criteria, in the summary table's order.
    pub summary: Vec<Criterion>,
    /// Static checks and round trip.
    pub audit: Audit,
    /// Workspace numbers.
    pub workspace: WorkspaceNumbers,
    /// The ISO 9283 cube; None when not computed.
    pub iso_cube: Option<IsoCube>,
    /// The trajectory (`--plan-json` or `--waypoints`); None without one.
    pub trajectory: Option<TrajectoryNumbers>,
    /// Accuracy from `--measurements`; None without them.
    pub measured: Option<Measured>,
    /// Test conditions.
    pub conditions: TestConditions,
    /// What it takes to reproduce the report.
    pub reproducibility: Reproducibility,
    /// The template the report was made with.
    pub template: crate::report::Template,
    /// Wall time of each step, ms (varies between runs).
    pub step_times_ms: StepTimes,
}
