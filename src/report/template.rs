//! The report template: the document's identity and approval block, the
//! robot, test conditions, measuring instrument and tool, the mounting
//! plane and an optional work region, which sections appear, the ISO cube's
//! placement and reference configuration, which criteria the acceptance
//! covers, and their thresholds. `templates/report.toml` is the default and
//! is compiled in; a user template overrides the keys it sets.

use serde::{Deserialize, Serialize};

use crate::diagnostic::LocatedError;
use crate::located::{self, Format};
use crate::source::Source;

/// The default template's text (`templates/report.toml`).
pub const DEFAULT: &str = include_str!("../../templates/report.toml");

/// Every criterion of the summary: its key (in `acceptance.criteria`) and
/// its name, in the summary's order.
pub const CRITERIA: [(&str, &str); 15] = [
    ("audit_errors", "Model audit errors"),
    ("round_trip", "FK/IK round trip"),
    ("pose_accuracy", "Pose accuracy AP"),
    ("pose_accuracy_orientation", "Pose accuracy AP, orientation"),
    ("pose_repeatability", "Pose repeatability RP"),
    (
        "pose_repeatability_orientation",
        "Pose repeatability RP, orientation",
    ),
    ("gravity_torque", "Gravity torque at P1..P5"),
    ("torque", "Torque utilisation"),
    ("velocity", "Velocity utilisation"),
    ("constraint_satisfaction", "Constraint satisfaction"),
    ("mounting_plane", "TCP above the mounting plane"),
    ("min_distance", "Obstacle clearance"),
    ("self_clearance", "Self-clearance"),
    ("cri", "Collision risk index"),
    ("takt", "Takt margin"),
];

/// The criteria that judge the robot's description (the URDF) rather than
/// the robot: the summary shows them apart; they count toward the verdict
/// as the others do.
pub const MODEL_CHECKS: [&str; 2] = ["audit_errors", "round_trip"];

/// A report template: every table of the TOML file (each key optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Template {
    /// The report's title.
    pub title: String,
    /// The report's date, YYYY-MM-DD; empty: the day of SOURCE_DATE_EPOCH
    /// when that is set, else the report is undated (a draft).
    pub date: String,
    /// When and where the tests were run.
    pub test: Test,
    /// Document id and revision.
    pub document: Document,
    /// Customer, project, author, organisation.
    pub organisation: Organisation,
    /// The physical robot under test.
    pub robot: Robot,
    /// Names on the approval block.
    pub approval: Approval,
    /// Test conditions.
    pub conditions: Conditions,
    /// The measuring instrument.
    pub instrument: Instrument,
    /// The tool and its TCP.
    pub tool: Tool,
    /// The mounting plane.
    pub mounting: Mounting,
    /// The work region the TCP must stay in (constraint satisfaction);
    /// None: only a scene's `cell` gives one.
    pub region: Option<Region>,
    /// Which sections appear.
    pub sections: Sections,
    /// The ISO cube's placement, payload and reference configuration.
    pub cube: Cube,
    /// Which criteria the acceptance covers.
    pub acceptance: Acceptance,
    /// The criteria's pass and warn limits.
    pub thresholds: Thresholds,
}

/// The document's identity, printed in every page header.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Document {
    /// Document id (may be empty).
    pub id: String,
    /// Document revision (may be empty).
    pub revision: String,
}

/// When and where the tests were run (each may be empty).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Test {
    /// The day the tests were run, YYYY-MM-DD.
    pub date: String,
    /// Where: the site, the cell.
    pub place: String,
}

/// Who the report is for and by (each may be empty).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Organisation {
    /// Customer.
    pub customer: String,
    /// Project.
    pub project: String,
    /// Author.
    pub author: String,
    /// The author's organisation.
    pub organisation: String,
}

/// The physical robot under test (the URDF describes its type).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Robot {
    /// Manufacturer.
    pub manufacturer: String,
    /// Model designation.
    pub model: String,
    /// Serial number.
    pub serial_number: String,
    /// Controller.
    pub controller: String,
    /// Controller software version.
    pub controller_version: String,
    /// The robot's rated payload, kg (0: not given): the test load is
    /// `conditions.load_percent` of it, the tool included (ISO 9283:1998, 6.2).
    pub rated_payload_kg: f64,
    /// The rated payload's centre of mass in the tip link frame, m.
    pub rated_payload_com_m: [f64; 3],
}

/// Names on the approval block; signatures and dates are left blank for ink.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Approval {
    /// Prepared by.
    pub prepared_by: String,
    /// Checked by.
    pub checked_by: String,
    /// Approved by.
    pub approved_by: String,
}

/// Test conditions (ISO 9283:1998, 6.4 to 6.6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Conditions {
    /// Speed of the pose tests, % of the rated speed (None: not recorded;
    /// an in-process plan's speed is its velocity scale).
    pub speed_percent: Option<f64>,
    /// Load of the tests, % of the rated payload (`robot.rated_payload_kg`).
    pub load_percent: f64,
    /// Ambient temperature during the tests, °C (None: not recorded).
    pub ambient_temperature_c: Option<f64>,
    /// The warm-up before the tests, in words.
    pub warm_up: String,
}

impl Default for Conditions {
    fn default() -> Self {
        Self {
            speed_percent: None,
            load_percent: 100.0,
            ambient_temperature_c: None,
            warm_up: String::new(),
        }
    }
}

/// The measuring instrument of the pose measurements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Instrument {
    /// The instrument's name.
    pub name: String,
    /// Its serial number.
    pub serial_number: String,
    /// Measurement uncertainty of positions, mm (None: not stated).
    pub uncertainty_mm: Option<f64>,
    /// Measurement uncertainty of orientations, mrad (None: not stated).
    pub uncertainty_mrad: Option<f64>,
    /// The largest uncertainty / limit a measured criterion is judged
    /// with: above it a PASS is a WARN (the instrument cannot tell a pass
    /// from a fail near the limit); above 1 the criterion does not run.
    pub max_uncertainty_ratio: f64,
    /// Its calibration, in words (e.g. certificate and date).
    pub calibration: String,
    /// How the instrument's frame was registered to the robot's base frame.
    pub registration: String,
}

impl Default for Instrument {
    fn default() -> Self {
        Self {
            name: String::new(),
            serial_number: String::new(),
            uncertainty_mm: None,
            uncertainty_mrad: None,
            max_uncertainty_ratio: 0.25,
            calibration: String::new(),
            registration: String::new(),
        }
    }
}

/// The tool: its TCP in the tip link frame. With an offset, every ISO
/// pose, figure and AP/RP is of the TCP.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Tool {
    /// The tool's name.
    pub name: String,
    /// TCP position in the tip link frame, m.
    pub tcp_xyz_m: [f64; 3],
    /// TCP orientation in the tip link frame, roll pitch yaw (fixed axes), rad.
    pub tcp_rpy_rad: [f64; 3],
    /// The tool's mass, kg (part of the test load).
    pub mass_kg: f64,
    /// The tool's centre of mass in the tip link frame, m.
    pub com_m: [f64; 3],
}

impl Tool {
    /// `tip_from_tcp`.
    pub fn tip_from_tcp(&self) -> crate::model::Transform {
        let [x, y, z] = self.tcp_xyz_m;
        let [r, p, w] = self.tcp_rpy_rad;
        crate::model::Transform::from_parts(
            nalgebra::Translation3::new(x, y, z),
            nalgebra::Rotation3::from_euler_angles(r, p, w),
        )
    }

    /// Whether a TCP offset is given.
    pub fn has_offset(&self) -> bool {
        self.tcp_xyz_m != [0.0; 3] || self.tcp_rpy_rad != [0.0; 3]
    }
}

/// The mounting plane in the base frame: the robot works on the side its
/// normal points to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Mounting {
    /// A point on the plane, base frame, m.
    pub point_m: [f64; 3],
    /// The plane's normal, towards the working side (normalised on use).
    pub normal: [f64; 3],
}

impl Default for Mounting {
    fn default() -> Self {
        Self {
            point_m: [0.0; 3],
            normal: [0.0, 0.0, 1.0],
        }
    }
}

impl Mounting {
    /// Signed height of `p` (base frame, m) above the plane, m.
    pub fn height(&self, p: &nalgebra::Vector3<f64>) -> f64 {
        let n = nalgebra::Vector3::from(self.normal).normalize();
        n.dot(&(p - nalgebra::Vector3::from(self.point_m)))
    }
}

/// An axis-aligned box in the base frame, m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Lowest corner, base frame, m.
    pub min_m: [f64; 3],
    /// Highest corner, base frame, m.
    pub max_m: [f64; 3],
}

impl Region {
    /// Whether `p` (base frame, m) is inside the box (its faces included).
    pub fn contains(&self, p: &nalgebra::Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min_m[i] && p[i] <= self.max_m[i])
    }
}

/// Which sections the PDF has (all but step times by default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sections {
    /// Model audit (static checks, round trip).
    pub audit: bool,
    /// Workspace.
    pub workspace: bool,
    /// ISO 9283 cube and poses.
    pub iso_cube: bool,
    /// Trajectory (with a plan).
    pub trajectory: bool,
    /// Measured accuracy (with measurements).
    pub measured: bool,
    /// Reproducibility block.
    pub reproducibility: bool,
    /// Step wall times in the PDF (makes the bytes differ between runs).
    pub step_times: bool,
}

impl Default for Sections {
    fn default() -> Self {
        Self {
            audit: true,
            workspace: true,
            iso_cube: true,
            trajectory: true,
            measured: true,
            reproducibility: true,
            step_times: false,
        }
    }
}

/// The ISO cube: tool orientation, search, payload, reference configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Cube {
    /// Roll, pitch, yaw of the TCP in the base frame, rad (fixed axes x, y, z).
    pub orientation_rpy_rad: [f64; 3],
    /// Lattice cells along the longest side of the search box.
    pub lattice_cells: u32,
    /// Replaced by `robot.rated_payload_kg` and `tool.mass_kg`: read only
    /// to say so.
    #[serde(skip_serializing)]
    pub payload_kg: Option<f64>,
    /// Replaced by `robot.rated_payload_com_m` and `tool.com_m`.
    #[serde(skip_serializing)]
    pub payload_com_m: Option<[f64; 3]>,
    /// The cube's centre and edge, base frame, m (both or neither): the
    /// part of the workspace with the greatest anticipated use.
    pub centre_m: Option<[f64; 3]>,
    /// The cube's edge, m (with `centre_m`).
    pub edge_m: Option<f64>,
    /// A box to search the largest cube in, base frame, m (both or neither).
    pub search_min_m: Option<[f64; 3]>,
    /// Highest corner of that box, base frame, m (with `search_min_m`).
    pub search_max_m: Option<[f64; 3]>,
    /// The configuration P1's IK solution should be nearest to, by joint
    /// name, rad or m (joints left out: the middle of their range).
    pub reference_q: std::collections::BTreeMap<String, f64>,
}

impl Default for Cube {
    fn default() -> Self {
        Self {
            orientation_rpy_rad: [std::f64::consts::PI, 0.0, 0.0],
            lattice_cells: 14,
            payload_kg: None,
            payload_com_m: None,
            centre_m: None,
            edge_m: None,
            search_min_m: None,
            search_max_m: None,
            reference_q: Default::default(),
        }
    }
}

/// Which criteria this acceptance covers: those listed are required (they
/// must run and pass for an overall PASS); the others are informative.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Acceptance {
    /// The contract or specification the criteria and thresholds come
    /// from (e.g. an order and the clause of its technical specification).
    pub contract: String,
    /// Keys of the required criteria (see [`CRITERIA`]).
    pub criteria: Vec<String>,
}

impl Default for Acceptance {
    fn default() -> Self {
        Self {
            contract: String::new(),
            criteria: CRITERIA.iter().map(|(k, _)| k.to_string()).collect(),
        }
    }
}

/// A criterion's limits: see [`crate::report::model::Direction`] for which way they
/// read.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limit {
    /// Pass threshold, in the criterion's unit.
    pub pass: f64,
    /// Warn threshold, in the criterion's unit.
    pub warn: f64,
}

/// Pass and warn limits of each criterion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Thresholds {
    /// Model audit errors (count).
    pub audit_errors: Limit,
    /// Fraction of round-trip samples solved.
    pub round_trip_success: Limit,
    /// Pose accuracy AP, mm.
    pub ap_mm: Limit,
    /// Pose repeatability RP, mm.
    pub rp_mm: Limit,
    /// Orientation accuracy AP, mrad.
    pub ap_mrad: Limit,
    /// Orientation repeatability RP, mrad.
    pub rp_mrad: Limit,
    /// Largest gravity torque / effort at P1..P5.
    pub gravity_torque_ratio: Limit,
    /// Largest trajectory torque / effort.
    pub torque_ratio: Limit,
    /// Largest trajectory velocity / limit.
    pub velocity_ratio: Limit,
    /// Fraction of trajectory samples inside the work region.
    pub constraint_satisfaction: Limit,
    /// Lowest TCP height above the mounting plane, m.
    pub mounting_clearance_m: Limit,
    /// Smallest distance to a scene obstacle over the trajectory, m.
    pub min_distance_m: Limit,
    /// Smallest distance between two of the robot's own links that the
    /// motion brings closer than they are built, m.
    pub self_clearance_m: Limit,
    /// Collision risk index, s/mm.
    pub cri_s_per_mm: Limit,
    /// (target - duration) / target.
    pub takt_margin: Limit,
}

impl Default for Thresholds {
    fn default() -> Self {
        let l = |pass, warn| Limit { pass, warn };
        Self {
            audit_errors: l(0.0, 0.0),
            round_trip_success: l(1.0, 0.95),
            ap_mm: l(1.0, 2.0),
            rp_mm: l(0.1, 0.2),
            ap_mrad: l(2.0, 5.0),
            rp_mrad: l(0.5, 1.0),
            gravity_torque_ratio: l(0.8, 1.0),
            torque_ratio: l(0.8, 1.0),
            velocity_ratio: l(1.0, 1.0),
            constraint_satisfaction: l(1.0, 0.99),
            mounting_clearance_m: l(0.0, 0.0),
            min_distance_m: l(0.02, 0.005),
            self_clearance_m: l(0.01, 0.005),
            cri_s_per_mm: l(0.01, 0.1),
            takt_margin: l(0.1, 0.0),
        }
    }
}

impl Thresholds {
    /// Every threshold with its key.
    fn all(&self) -> [(&'static str, Limit); 15] {
        [
            ("audit_errors", self.audit_errors),
            ("round_trip_success", self.round_trip_success),
            ("ap_mm", self.ap_mm),
            ("rp_mm", self.rp_mm),
            ("ap_mrad", self.ap_mrad),
            ("rp_mrad", self.rp_mrad),
            ("gravity_torque_ratio", self.gravity_torque_ratio),
            ("torque_ratio", self.torque_ratio),
            ("velocity_ratio", self.velocity_ratio),
            ("constraint_satisfaction", self.constraint_satisfaction),
            ("mounting_clearance_m", self.mounting_clearance_m),
            ("min_distance_m", self.min_distance_m),
            ("self_clearance_m", self.self_clearance_m),
            ("cri_s_per_mm", self.cri_s_per_mm),
            ("takt_margin", self.takt_margin),
        ]
    }
}

impl Default for Template {
    fn default() -> Self {
        Self {
            title: "Robot acceptance report".into(),
            date: String::new(),
            test: Test::default(),
            document: Document::default(),
            organisation: Organisation::default(),
            robot: Robot::default(),
            approval: Approval::default(),
            conditions: Conditions::default(),
            instrument: Instrument::default(),
            tool: Tool::default(),
            mounting: Mounting::default(),
            region: None,
            sections: Sections::default(),
            cube: Cube::default(),
            acceptance: Acceptance::default(),
            thresholds: Thresholds::default(),
        }
    }
}

impl Template {
    /// Parses a template (TOML); errors are located in `source`.
    pub fn parse(source: &Source) -> Result<Self, LocatedError> {
        let template: Template = located::parse_as(source, Format::Toml)?;
        template.check().map_err(|(key, message)| {
            // The key the message is about, where it is written.
            let text = source.text();
            // `table.key`: the key below the `[table]` header.
            let at = key.and_then(|k| {
                let (mut table, k) = match k.split_once('.') {
                    Some((t, k)) => (Some(format!("[{t}]")), k),
                    None => (None, k),
                };
                let mut offset = 0;
                text.split_inclusive('\n').find_map(|l| {
                    let indent = l.len() - l.trim_start().len();
                    let line = l.trim();
                    let found = match &table {
                        Some(header) => {
                            if line == header {
                                table = None;
                            }
                            None
                        }
                        None => line.starts_with(k).then_some(offset + indent),
                    };
                    offset += l.len();
                    found
                })
            });
            match at {
                Some(offset) => LocatedError::at(source, offset, message),
                None => LocatedError::file(source.path(), message),
            }
        })?;
        Ok(template)
    }

    /// The load of the tests, kg, with its centre of mass in the tip frame:
    /// `load_percent` of the rated payload at the rated centre of mass (the
    /// tool is part of it); without a rated payload the tool alone; None:
    /// tested unloaded.
    pub fn test_load(&self) -> Option<(f64, [f64; 3])> {
        let r = &self.robot;
        let rated = r.rated_payload_kg * self.conditions.load_percent / 100.0;
        if r.rated_payload_kg > 0.0 {
            (rated > 0.0).then_some((rated, r.rated_payload_com_m))
        } else {
            (self.tool.mass_kg > 0.0).then_some((self.tool.mass_kg, self.tool.com_m))
        }
    }

    /// Whether criterion `key` is one this acceptance covers.
    pub fn required(&self, key: &str) -> bool {
        self.acceptance.criteria.iter().any(|c| c == key)
    }

    /// The first problem, with the key it is about (to locate it).
    fn check(&self) -> Result<(), (Option<&'static str>, String)> {
        let finite = |v: &[f64]| v.iter().all(|a| a.is_finite());
        for (key, date) in [("date", &self.date), ("test.date", &self.test.date)] {
            if !date.is_empty() && super::epoch_of_date(date).is_none() {
                return Err((
                    Some(key),
                    format!("{key} must be a date written YYYY-MM-DD, got '{date}'"),
                ));
            }
        }
        let c = &self.cube;
        if !finite(&c.orientation_rpy_rad) {
            return Err((
                Some("orientation_rpy_rad"),
                "cube.orientation_rpy_rad must be three finite angles in rad".into(),
            ));
        }
        if !(2..=64).contains(&c.lattice_cells) {
            return Err((
                Some("lattice_cells"),
                format!(
                    "cube.lattice_cells must be between 2 and 64, got {}",
                    c.lattice_cells
                ),
            ));
        }
        if c.payload_kg.is_some() || c.payload_com_m.is_some() {
            return Err((
                Some(if c.payload_kg.is_some() {
                    "payload_kg"
                } else {
                    "payload_com_m"
                }),
                "cube.payload_kg and cube.payload_com_m are replaced: the robot's rating is \
                 robot.rated_payload_kg (at robot.rated_payload_com_m), the mounted tool is \
                 tool.mass_kg (at tool.com_m)"
                    .into(),
            ));
        }
        let r = &self.robot;
        for (key, kg, com) in [
            (
                "rated_payload_kg",
                r.rated_payload_kg,
                r.rated_payload_com_m,
            ),
            ("mass_kg", self.tool.mass_kg, self.tool.com_m),
        ] {
            if !(kg.is_finite() && kg >= 0.0 && finite(&com)) {
                return Err((
                    Some(key),
                    format!(
                        "{key} must be a mass >= 0 kg (got {kg}) and its centre of mass three finite lengths in m"
                    ),
                ));
            }
        }
        let i = &self.instrument;
        for (key, u) in [
            ("uncertainty_mm", i.uncertainty_mm),
            ("uncertainty_mrad", i.uncertainty_mrad),
        ] {
            if u.is_some_and(|u| !(u.is_finite() && u >= 0.0)) {
                return Err((
                    Some(key),
                    format!(
                        "instrument.{key} must be a finite number >= 0, got {}",
                        u.unwrap_or_default()
                    ),
                ));
            }
        }
        if !(i.max_uncertainty_ratio.is_finite() && i.max_uncertainty_ratio > 0.0) {
            return Err((
                Some("max_uncertainty_ratio"),
                format!(
                    "instrument.max_uncertainty_ratio must be > 0, got {}",
                    i.max_uncertainty_ratio
                ),
            ));
        }
        match (c.centre_m, c.edge_m) {
            (Some(centre), Some(edge)) => {
                if !(finite(&centre) && edge.is_finite() && edge > 0.0) {
                    return Err((
                        Some("edge_m"),
                        "cube.centre_m must be finite and cube.edge_m a length > 0 m".into(),
                    ));
                }
            }
            (None, None) => {}
            _ => {
                return Err((
                    Some(if c.centre_m.is_some() {
                        "centre_m"
                    } else {
                        "edge_m"
                    }),
                    "cube.centre_m and cube.edge_m go together: give both or neither".into(),
                ));
            }
        }
        match (c.search_min_m, c.search_max_m) {
            (Some(lo), Some(hi)) => {
                if !(finite(&lo) && finite(&hi) && (0..3).all(|i| lo[i] < hi[i])) {
                    return Err((
                        Some("search_min_m"),
                        "cube.search_min_m must be below cube.search_max_m on every axis".into(),
                    ));
                }
            }
            (None, None) => {}
            _ => {
                return Err((
                    Some("search_"),
                    "cube.search_min_m and cube.search_max_m go together: give both or neither"
                        .into(),
                ));
            }
        }
        if let Some((name, v)) = c.reference_q.iter().find(|(_, v)| !v.is_finite()) {
            return Err((
                Some("reference_q"),
                format!("cube.reference_q.{name} = {v} is not a finite joint value"),
            ));
        }
        let t = &self.tool;
        if !finite(&t.tcp_xyz_m) || !finite(&t.tcp_rpy_rad) {
            return Err((
                Some("tcp_"),
                "tool.tcp_xyz_m and tool.tcp_rpy_rad must be finite (m, rad)".into(),
            ));
        }
        let m = &self.mounting;
        let n = nalgebra::Vector3::from(m.normal);
        if !finite(&m.point_m) || !finite(&m.normal) || n.norm() < 1e-9 {
            return Err((
                Some("normal"),
                "mounting.normal must be a finite non-zero vector and mounting.point_m finite"
                    .into(),
            ));
        }
        if let Some(r) = &self.region
            && !(finite(&r.min_m) && finite(&r.max_m) && (0..3).all(|i| r.min_m[i] < r.max_m[i]))
        {
            return Err((
                Some("min_m"),
                "region.min_m must be below region.max_m on every axis (m)".into(),
            ));
        }
        let k = &self.conditions;
        for (key, v) in [
            ("speed_percent", k.speed_percent),
            ("load_percent", Some(k.load_percent)),
            ("ambient_temperature_c", k.ambient_temperature_c),
            ("uncertainty_mm", self.instrument.uncertainty_mm),
            ("uncertainty_mrad", self.instrument.uncertainty_mrad),
        ] {
            if let Some(v) = v
                && !v.is_finite()
            {
                return Err((Some(key), format!("{key} must be a finite number, got {v}")));
            }
        }
        if !(k.speed_percent.is_none_or(|s| s > 0.0) && k.load_percent >= 0.0) {
            return Err((
                Some("speed_percent"),
                "conditions.speed_percent must be > 0 and conditions.load_percent >= 0 (%)".into(),
            ));
        }
        for key in &self.acceptance.criteria {
            if !CRITERIA.iter().any(|(k, _)| k == key) {
                return Err((
                    Some("criteria"),
                    format!(
                        "acceptance.criteria: unknown criterion '{key}' (known: {})",
                        CRITERIA
                            .iter()
                            .map(|(k, _)| *k)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }
        for (name, l) in self.thresholds.all() {
            if !(l.pass.is_finite() && l.warn.is_finite()) {
                return Err((
                    Some(name),
                    format!("thresholds.{name}: pass and warn must be finite"),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn source(name: &str, text: &str) -> Source {
        Source::new(Path::new(name), text.to_string())
    }

    #[test]
    fn the_shipped_template_is_the_default() {
        let parsed = Template::parse(&source("templates/report.toml", DEFAULT)).unwrap();
        assert_eq!(parsed, Template::default());
    }

    #[test]
    fn unknown_keys_are_located() {
        let e =
            Template::parse(&source("t.toml", "title = \"x\"\n[cube]\nedge = 3\n")).unwrap_err();
        assert_eq!(e.place(), "t.toml:3:1", "{e}");
        assert!(e.message.contains("edge"), "{e}");
    }

    #[test]
    fn unknown_criteria_and_half_given_cubes_are_located() {
        let e = Template::parse(&source(
            "t.toml",
            "[acceptance]\ncriteria = [\"takt\", \"speed\"]\n",
        ))
        .unwrap_err();
        assert_eq!(e.place(), "t.toml:2:1", "{e}");
        assert!(e.message.contains("'speed'"), "{e}");
        let e = Template::parse(&source("t.toml", "[cube]\n  edge_m = 0.3\n")).unwrap_err();
        assert_eq!(e.place(), "t.toml:2:3", "{e}");
        assert!(e.message.contains("give both"), "{e}");
    }

    #[test]
    fn dates_that_are_not_dates_are_located() {
        let e = Template::parse(&source("t.toml", "title = \"x\"\ndate = \"31.12.2026\"\n"))
            .unwrap_err();
        assert_eq!(e.place(), "t.toml:2:1", "{e}");
        assert!(e.message.contains("YYYY-MM-DD"), "{e}");
        // The test's date, below its table, not the report's above it.
        let e = Template::parse(&source(
            "t.toml",
            "date = \"2026-12-31\"\n[test]\nplace = \"Leeds\"\n  date = \"2026-02-30\"\n",
        ))
        .unwrap_err();
        assert_eq!(e.place(), "t.toml:4:3", "{e}");
        assert!(e.message.contains("test.date"), "{e}");
        let t = Template::parse(&source(
            "t.toml",
            "date = \"2026-12-31\"\n[test]\ndate = \"2026-12-10\"\nplace = \"Leeds\"\n\
             [acceptance]\ncontract = \"PO 4711, TS-3 section 5\"\n",
        ))
        .unwrap();
        assert_eq!(t.test.place, "Leeds");
        assert_eq!(t.acceptance.contract, "PO 4711, TS-3 section 5");
    }
}
