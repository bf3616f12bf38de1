//! `--fail-above 1mm,0.1deg,5%`: impact limits for a CI gate.
//!
//! Each limit is a number and a unit, and the unit says what it bounds:
//! - a length (`m`, `cm`, `mm`, `um`/`µm`): the tip displacement of every
//!   measured chain;
//! - an angle (`rad`, `mrad`, `deg`/`°`): the tip rotation;
//! - a percentage (`%`): the relative change of the total mass, of each
//!   chain's workspace hull volume (with `--workspace`), and each joint's
//!   gravity torque change as a share of its effort limit;
//! - a torque (`Nm`, `N·m`): the gravity torque change of a revolute or
//!   continuous joint; a force (`N`) that of a prismatic joint;
//! - a mass (`kg`, `g`): the change of the total mass.
//!
//! A chain whose coordinates differ between the files (a joint added,
//! removed or made fixed on it), a chain that could not be measured, and
//! a file that loads with an error (two root links), exceed every limit:
//! no number bounds them.

use std::fmt::Write as _;

use super::Diff;
use crate::units::{angle, length, significant};

/// The limits given; None where no limit of that kind was given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Thresholds {
    /// Largest tip displacement of a chain, m.
    pub length_m: Option<f64>,
    /// Largest tip rotation of a chain, rad.
    pub angle_rad: Option<f64>,
    /// Largest relative change (hull volume, total mass, share of effort), %.
    pub percent: Option<f64>,
    /// Largest change of a rotating joint's gravity torque, N·m.
    pub torque_nm: Option<f64>,
    /// Largest change of a prismatic joint's gravity force, N.
    pub force_n: Option<f64>,
    /// Largest change of the total mass, kg.
    pub mass_kg: Option<f64>,
    /// As written on the command line.
    pub text: String,
}

impl std::str::FromStr for Thresholds {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let mut t = Thresholds {
            text: s.to_string(),
            ..Thresholds::default()
        };
        for part in s.split(',').map(str::trim) {
            if part.is_empty() {
                return Err(format!("`{s}`: an empty limit (write e.g. 1mm,0.1deg,5%)"));
            }
            let split = part
                .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')))
                .unwrap_or(part.len());
            // `1e-3m`: an `e` belongs to the number only when a digit follows.
            let (number, unit) = part.split_at(split);
            let value: f64 = number
                .parse()
                .map_err(|_| format!("`{part}`: `{number}` is not a number"))?;
            if !(value.is_finite() && value >= 0.0) {
                return Err(format!("`{part}`: a limit must be a finite number >= 0"));
            }
            let (slot, scale) = match unit.trim() {
                "m" => (&mut t.length_m, 1.0),
                "cm" => (&mut t.length_m, 1e-2),
                "mm" => (&mut t.length_m, 1e-3),
                "um" | "µm" => (&mut t.length_m, 1e-6),
                "rad" => (&mut t.angle_rad, 1.0),
                "mrad" => (&mut t.angle_rad, 1e-3),
                "deg" | "°" => (&mut t.angle_rad, std::f64::consts::PI / 180.0),
                "%" => (&mut t.percent, 1.0),
                "Nm" | "N·m" | "N.m" => (&mut t.torque_nm, 1.0),
                "N" => (&mut t.force_n, 1.0),
                "kg" => (&mut t.mass_kg, 1.0),
                "g" => (&mut t.mass_kg, 1e-3),
                "" => {
                    return Err(format!(
                        "`{part}` has no unit: use m, cm, mm, um, rad, mrad, deg, %, Nm, N, kg or g"
                    ));
                }
                other => {
                    return Err(format!(
                        "`{part}`: unknown unit `{other}` (m, cm, mm, um, rad, mrad, deg, %, Nm, N, kg, g)"
                    ));
                }
            };
            if slot.is_some() {
                return Err(format!("`{s}`: two limits of the same kind"));
            }
            *slot = Some(value * scale);
        }
        Ok(t)
    }
}

impl Thresholds {
    /// Whether no limit was given.
    pub fn is_empty(&self) -> bool {
        [
            self.length_m,
            self.angle_rad,
            self.percent,
            self.torque_nm,
            self.force_n,
            self.mass_kg,
        ]
        .iter()
        .all(Option::is_none)
    }
}

/// One impact above its limit, as a sentence.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Exceeded(pub String);

/// The impacts of `diff` above the limits `t`.
pub fn exceeded(diff: &Diff, t: &Thresholds) -> Vec<Exceeded> {
    let mut out = Vec::new();
    if t.is_empty() {
        return out;
    }
    let mut say = |s: String| out.push(Exceeded(s));
    // No number bounds what a model built despite an error does.
    for e in &diff.load_errors {
        say(e.clone());
    }
    let Some(impact) = &diff.impact else {
        return out;
    };
    for why in &impact.unmeasured {
        say(format!("not measured: {why}"));
    }
    for c in &impact.chains {
        let chain = format!("{} -> {}", c.new_base, c.new_tip);
        if !c.same_coordinates() {
            let mut s = format!("{chain}: its coordinates differ");
            if !c.only_old.is_empty() {
                let _ = write!(s, " (only in the old file: {})", c.only_old.join(", "));
            }
            if !c.only_new.is_empty() {
                let _ = write!(s, " (only in the new file: {})", c.only_new.join(", "));
            }
            say(s);
        }
        if let Some(limit) = t.length_m
            && c.displacement.value > limit
        {
            say(format!(
                "{chain}: tip displacement {} > {}",
                length(c.displacement.value),
                length(limit)
            ));
        }
        if let Some(limit) = t.angle_rad
            && c.rotation.value > limit
        {
            say(format!(
                "{chain}: tip rotation {} > {}",
                angle(c.rotation.value),
                angle(limit)
            ));
        }
        if let (Some(limit), Some(w)) = (t.percent, &c.workspace) {
            let change = relative_percent(w.old_hull_volume_m3, w.new_hull_volume_m3);
            if change > limit {
                say(format!(
                    "{chain}: workspace hull volume changed {} % > {} %",
                    significant(change, 3),
                    significant(limit, 3)
                ));
            }
        }
    }
    let r = &impact.robot;
    if let Some(limit) = t.percent {
        let change = relative_percent(r.old_mass_kg, r.new_mass_kg);
        if change > limit {
            say(format!(
                "total mass changed {} % > {} %",
                significant(change, 3),
                significant(limit, 3)
            ));
        }
    }
    if let Some(limit) = t.mass_kg {
        let change = (r.new_mass_kg - r.old_mass_kg).abs();
        if change > limit {
            say(format!(
                "total mass changed {} kg > {} kg",
                significant(change, 4),
                significant(limit, 4)
            ));
        }
    }
    for g in &r.gravity {
        let Some(change) = g.change else { continue };
        let name = impact.coordinates[g.coordinate].name();
        let limit = if g.unit == "N" {
            t.force_n
        } else {
            t.torque_nm
        };
        if let Some(limit) = limit
            && change.value > limit
        {
            say(format!(
                "joint '{name}': gravity {} changed {} {} > {} {}",
                if g.unit == "N" { "force" } else { "torque" },
                significant(change.value, 4),
                g.unit,
                significant(limit, 4),
                g.unit
            ));
        }
        if let (Some(limit), Some(share)) = (t.percent, g.change_of_effort())
            && 100.0 * share > limit
        {
            say(format!(
                "joint '{name}': gravity {} changed by {} % of its effort limit > {} %",
                if g.unit == "N" { "force" } else { "torque" },
                significant(100.0 * share, 3),
                significant(limit, 3)
            ));
        }
    }
    out
}

/// |new - old| / |old| in percent (infinite when old is 0 and new is not).
pub fn relative_percent(old: f64, new: f64) -> f64 {
    if old == new {
        0.0
    } else if old == 0.0 {
        f64::INFINITY
    } else {
        100.0 * (new - old).abs() / old.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_parse_with_their_units() {
        let t: Thresholds = "1mm,0.1deg,5%".parse().unwrap();
        assert_eq!(t.length_m, Some(1e-3));
        assert!((t.angle_rad.unwrap() - 0.1f64.to_radians()).abs() < 1e-18);
        assert_eq!(t.percent, Some(5.0));
        let t: Thresholds = " 2 Nm , 10N, 0.5kg, 1e-3m ".parse().unwrap();
        assert_eq!(
            (t.torque_nm, t.force_n, t.mass_kg, t.length_m),
            (Some(2.0), Some(10.0), Some(0.5), Some(1e-3))
        );
        for bad in ["", "1", "1mm,2mm", "-1mm", "1 furlong", "x%", "1mm,,2deg"] {
            assert!(bad.parse::<Thresholds>().is_err(), "{bad}");
        }
        assert_eq!(relative_percent(2.0, 2.1).round(), 5.0);
        assert_eq!(relative_percent(0.0, 0.0), 0.0);
        assert!(relative_percent(0.0, 1.0).is_infinite());
    }
}
