//! Joint values given by name (a CSV column, a JSON key, `--joint NAME=VALUE`,
//! a waypoint) turned into coordinates, and the checks such values get:
//! mimic joints agree with their leaders, values inside the limits (with a
//! guess at the unit when they are far outside).
//!
//! Owns the mapping from names to the independent coordinates of the model
//! or of a chain; every command that takes joint values by name uses it.

use super::{Coordinate, JointType, Model};

/// Why named values do not give a configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValuesError {
    #[error(
        "mimic joint '{joint}' is {given} but its leader '{leader}' gives {expected} ({multiplier} * {leader} + {offset})"
    )]
    /// A mimic joint was given a value its leader does not give.
    Mimic {
        /// The mimic (follower) joint's name.
        joint: String,
        /// The independent leader joint's name.
        leader: String,
        /// The value given for the mimic joint (rad or m, or its rate).
        given: f64,
        /// `multiplier * leader + offset` (rad or m, or its rate).
        expected: f64,
        /// The `<mimic>` multiplier.
        multiplier: f64,
        /// The `<mimic>` offset (rad or m; 0 for rates).
        offset: f64,
    },
}

/// The value an independent coordinate is held at when none is given: 0
/// brought inside the joint's range (a panda's fingers, a torso joint off
/// the chain); `plan` holds the coordinates outside its chain there too. A
/// range written upside down (a lint finding) is read as its two ends.
pub fn neutral(model: &Model, coordinate: usize) -> f64 {
    let joint = &model.joints[model.coordinates[coordinate]];
    if !joint.is_bounded() {
        return 0.0;
    }
    let (lo, hi) = joint.range();
    if lo.is_nan() || hi.is_nan() {
        return 0.0;
    }
    0.0f64.clamp(lo.min(hi), hi.max(lo))
}

impl Model {
    /// The model's coordinates (length `nq`) from values by joint name
    /// (`value(name)`, rad or m). Independent joints without a value are
    /// held at [`neutral`] and listed in the second result; mimic joints
    /// given a value must agree with their leader within 1e-9.
    pub fn q_from_names(
        &self,
        value: impl Fn(&str) -> Option<f64>,
    ) -> Result<(Vec<f64>, Vec<usize>), ValuesError> {
        let mut held = Vec::new();
        let q: Vec<f64> = (0..self.nq())
            .map(|k| {
                value(&self.joints[self.coordinates[k]].name).unwrap_or_else(|| {
                    held.push(k);
                    neutral(self, k)
                })
            })
            .collect();
        self.check_mimics(&q, (0..self.joints.len()).collect(), &value, |k| k, true)?;
        Ok((q, held))
    }

    /// Rates of the model's coordinates (velocities or accelerations, rad/s
    /// or m/s and their derivatives) from values by joint name; coordinates
    /// without a value are zero. A mimic joint given a rate must move as
    /// its leader says: `multiplier` times the leader's rate.
    pub fn rates_from_names(
        &self,
        value: impl Fn(&str) -> Option<f64>,
    ) -> Result<Vec<f64>, ValuesError> {
        let rates: Vec<f64> = (0..self.nq())
            .map(|k| value(&self.joints[self.coordinates[k]].name).unwrap_or(0.0))
            .collect();
        self.check_mimics(
            &rates,
            (0..self.joints.len()).collect(),
            &value,
            |k| k,
            false,
        )?;
        Ok(rates)
    }

    /// Mimic joints among `joints` that have a value must agree with their
    /// leader; `local(k)` maps a model coordinate to an index of `q`. Rates
    /// (`positions` false) follow the leader without the offset.
    pub(crate) fn check_mimics(
        &self,
        q: &[f64],
        joints: Vec<usize>,
        value: &impl Fn(&str) -> Option<f64>,
        local: impl Fn(usize) -> usize,
        positions: bool,
    ) -> Result<(), ValuesError> {
        for j in joints {
            let joint = &self.joints[j];
            let Coordinate::Mimic {
                leader,
                multiplier,
                offset,
            } = joint.coordinate
            else {
                continue;
            };
            let Some(given) = value(&joint.name) else {
                continue;
            };
            let offset = if positions { offset } else { 0.0 };
            let expected = multiplier * q[local(leader)] + offset;
            if (given - expected).abs() > 1e-9 {
                return Err(ValuesError::Mimic {
                    joint: joint.name.clone(),
                    leader: self.joints[self.coordinates[leader]].name.clone(),
                    given,
                    expected,
                    multiplier,
                    offset,
                });
            }
        }
        Ok(())
    }
}

/// A value outside a joint's limits, with a guess at the unit that was
/// meant when it is far outside: one line for a warning.
pub fn limit_warning(model: &Model, joint: usize, value: f64) -> Option<String> {
    let j = &model.joints[joint];
    if !j.is_bounded() {
        return None;
    }
    let (lo, hi) = j.range();
    let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
    if value >= lo - slack && value <= hi + slack {
        return None;
    }
    let (unit, guess) = match j.joint_type {
        JointType::Prismatic => {
            let mm = value / 1000.0;
            (
                "m",
                (lo..=hi)
                    .contains(&mm)
                    .then(|| format!("{value} mm = {mm} m")),
            )
        }
        _ => {
            let rad = value.to_radians();
            (
                "rad",
                (value.abs() > std::f64::consts::TAU && (lo..=hi).contains(&rad))
                    .then(|| format!("{value}° = {rad:.6} rad")),
            )
        }
    };
    let mut w = format!(
        "joint '{}' = {value} is outside its limits [{lo}, {hi}] {unit}",
        j.name
    );
    match guess {
        Some(g) => w.push_str(&format!("; values are in {unit}: did you mean {g}?")),
        None => w.push_str(&format!(" (values are in {unit})")),
    }
    Some(w)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::{BuildOptions, Document};
    use crate::source::Source;
    use std::path::Path;

    pub(crate) fn model(text: &str) -> Model {
        let doc = Document::parse(Source::new(Path::new("t.urdf"), text.to_string())).unwrap();
        Model::build(&doc, &BuildOptions::default()).unwrap()
    }

    pub(crate) const ARM: &str = r#"<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="2" offset="0.1"/></joint>
  <joint name="slide" type="prismatic"><parent link="a"/><child link="d"/><axis xyz="1 0 0"/><limit lower="0.2" upper="0.5" effort="1" velocity="1"/></joint>
</robot>"#;

    #[test]
    fn named_values_give_the_model_coordinates() {
        let m = model(ARM);
        let get = |pairs: &'static [(&'static str, f64)]| {
            move |n: &str| pairs.iter().find(|(k, _)| *k == n).map(|(_, v)| *v)
        };
        // The slide is not given: held at 0 brought into [0.2, 0.5].
        let (q, held) = m.q_from_names(get(&[("j1", 0.3)])).unwrap();
        assert_eq!(m.coordinate_names(), ["j1", "slide"]);
        assert_eq!(q, [0.3, 0.2]);
        assert_eq!(held, [1]);
        // A mimic value that agrees passes; one that does not is named.
        assert!(m.q_from_names(get(&[("j1", 0.3), ("j2", 0.7)])).is_ok());
        let e = m
            .q_from_names(get(&[("j1", 0.3), ("j2", 0.5)]))
            .unwrap_err();
        assert!(
            matches!(&e, ValuesError::Mimic { joint, .. } if joint == "j2"),
            "{e}"
        );
        // Rates: zero when not given; a mimic rate follows without the offset.
        assert_eq!(
            m.rates_from_names(get(&[("j1", 0.5), ("j2", 1.0)]))
                .unwrap(),
            [0.5, 0.0]
        );
        assert!(
            m.rates_from_names(get(&[("j1", 0.5), ("j2", 1.1)]))
                .is_err()
        );
    }

    #[test]
    fn values_far_outside_the_limits_get_a_unit_guess() {
        let m = model(ARM);
        let j1 = m.joint_index("j1").unwrap();
        let slide = m.joint_index("slide").unwrap();
        assert_eq!(limit_warning(&m, j1, 0.5), None);
        let w = limit_warning(&m, j1, -30.0).unwrap();
        assert!(w.contains("did you mean -30° = -0.523599 rad?"), "{w}");
        let w = limit_warning(&m, j1, 1.5).unwrap();
        assert_eq!(
            w,
            "joint 'j1' = 1.5 is outside its limits [-1, 1] rad (values are in rad)"
        );
        let w = limit_warning(&m, slide, 300.0).unwrap();
        assert!(w.contains("did you mean 300 mm = 0.3 m?"), "{w}");
    }
}
