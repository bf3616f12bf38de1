//! The report template: title and organisation fields, which sections
//! appear, the ISO cube's tool orientation and lattice, the rated payload,
//! and the summary's thresholds. `templates/report.toml` is the default and
//! is compiled in; a user template overrides the keys it sets.

use std::path::Path;

use serde::{Deserialize, Serialize};

/// The default template's text (`templates/report.toml`).
pub const DEFAULT: &str = include_str!("../../templates/report.toml");

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Template {
    pub title: String,
    /// Fixed date text; empty: from SOURCE_DATE_EPOCH.
    pub date: String,
    pub organisation: Organisation,
    pub sections: Sections,
    pub cube: Cube,
    pub thresholds: Thresholds,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Organisation {
    pub customer: String,
    pub project: String,
    pub author: String,
    pub organisation: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sections {
    pub audit: bool,
    pub workspace: bool,
    pub iso_cube: bool,
    pub trajectory: bool,
    pub measured: bool,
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

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Cube {
    /// Roll, pitch, yaw of the tool in the base frame, rad (fixed axes x, y, z).
    pub orientation_rpy_rad: [f64; 3],
    /// Lattice cells along the longest side of the workspace bounding box.
    pub lattice_cells: u32,
    /// Rated payload, kg.
    pub payload_kg: f64,
    /// Its centre of mass in the tip link frame, m.
    pub payload_com_m: [f64; 3],
}

impl Default for Cube {
    fn default() -> Self {
        Self {
            orientation_rpy_rad: [std::f64::consts::PI, 0.0, 0.0],
            lattice_cells: 14,
            payload_kg: 0.0,
            payload_com_m: [0.0; 3],
        }
    }
}

/// A criterion's limits: see [`crate::report::Direction`] for which way they
/// read.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limit {
    pub pass: f64,
    pub warn: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Thresholds {
    pub audit_errors: Limit,
    pub round_trip_success: Limit,
    pub constraint_satisfaction: Limit,
    pub torque_ratio: Limit,
    pub velocity_ratio: Limit,
    pub min_distance_m: Limit,
    pub cri_s_per_mm: Limit,
    pub takt_margin: Limit,
}

impl Default for Thresholds {
    fn default() -> Self {
        let l = |pass, warn| Limit { pass, warn };
        Self {
            audit_errors: l(0.0, 0.0),
            round_trip_success: l(1.0, 0.95),
            constraint_satisfaction: l(1.0, 0.99),
            torque_ratio: l(0.8, 1.0),
            velocity_ratio: l(0.9, 1.0),
            min_distance_m: l(0.02, 0.005),
            cri_s_per_mm: l(0.01, 0.1),
            takt_margin: l(0.1, 0.0),
        }
    }
}

impl Default for Template {
    fn default() -> Self {
        Self {
            title: "Robot acceptance report".into(),
            date: String::new(),
            organisation: Organisation::default(),
            sections: Sections::default(),
            cube: Cube::default(),
            thresholds: Thresholds::default(),
        }
    }
}

/// A template that cannot be used, with its `file:line:column`.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{location}: {message}")]
pub struct TemplateError {
    pub location: String,
    pub message: String,
}

impl Template {
    /// Parses template text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, TemplateError> {
        let template: Template = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map_or((1, 1), |s| line_column(text, s.start));
            TemplateError {
                location: format!("{}:{line}:{column}", path.display()),
                message: e.message().trim_end().to_string(),
            }
        })?;
        template.check().map_err(|message| TemplateError {
            location: path.display().to_string(),
            message,
        })?;
        Ok(template)
    }

    fn check(&self) -> Result<(), String> {
        let c = &self.cube;
        if !c.orientation_rpy_rad.iter().all(|a| a.is_finite()) {
            return Err("cube.orientation_rpy_rad must be three finite angles in rad".into());
        }
        if !(2..=64).contains(&c.lattice_cells) {
            return Err(format!(
                "cube.lattice_cells must be between 2 and 64, got {}",
                c.lattice_cells
            ));
        }
        if !(c.payload_kg.is_finite() && c.payload_kg >= 0.0) {
            return Err(format!(
                "cube.payload_kg must be a mass >= 0 kg, got {}",
                c.payload_kg
            ));
        }
        if !c.payload_com_m.iter().all(|a| a.is_finite()) {
            return Err("cube.payload_com_m must be three finite lengths in m".into());
        }
        let t = &self.thresholds;
        for (name, l) in [
            ("audit_errors", t.audit_errors),
            ("round_trip_success", t.round_trip_success),
            ("constraint_satisfaction", t.constraint_satisfaction),
            ("torque_ratio", t.torque_ratio),
            ("velocity_ratio", t.velocity_ratio),
            ("min_distance_m", t.min_distance_m),
            ("cri_s_per_mm", t.cri_s_per_mm),
            ("takt_margin", t.takt_margin),
        ] {
            if !(l.pass.is_finite() && l.warn.is_finite()) {
                return Err(format!("thresholds.{name}: pass and warn must be finite"));
            }
        }
        Ok(())
    }
}

/// 1-based line and column (in characters) of byte `offset`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_template_is_the_default() {
        let parsed = Template::parse(DEFAULT, Path::new("templates/report.toml")).unwrap();
        assert_eq!(parsed, Template::default());
    }

    #[test]
    fn unknown_keys_are_located() {
        let e =
            Template::parse("title = \"x\"\n[cube]\nedge = 3\n", Path::new("t.toml")).unwrap_err();
        assert_eq!(e.location, "t.toml:3:1", "{e}");
        assert!(e.message.contains("edge"), "{e}");
    }
}
