//! Numbers and units as the tool prints them: the one place that decides how
//! many digits a value gets and which unit a joint's quantities carry.
//!
//! Owns formatting only; it knows no model type. A joint's units are chosen
//! by whether it is linear (prismatic) or angular (revolute, continuous).

/// `v` with `decimals` decimals; a value that rounds to zero prints without
/// a minus sign (report tables).
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// Significant digits a computed number written into a file keeps.
const WRITTEN_DIGITS: usize = 12;

/// A computed number as fixes write it into a URDF: rounded to 12 significant
/// digits, then the shortest text that parses back to that value (Rust's
/// shortest round-trip digits), plain for ordinary magnitudes and with an
/// exponent for very small or large ones.
pub fn written(v: f64) -> String {
    let rounded: f64 = format!("{v:.prec$e}", prec = WRITTEN_DIGITS - 1)
        .parse()
        .unwrap_or(v);
    let v = if rounded == 0.0 { 0.0 } else { rounded }; // no "-0"
    if v == 0.0 || (1e-4..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Three numbers as [`written`] writes them, separated by spaces (an `xyz`).
pub fn written_xyz(v: [f64; 3]) -> String {
    v.map(written).join(" ")
}

/// `1.5e-3` style numbers for finding messages: short and exact enough.
pub fn brief(v: f64) -> String {
    if v == 0.0 || (1e-3..1e4).contains(&v.abs()) {
        let s = format!("{v:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.3e}")
    }
}

/// A number as the URDF would hold it: Rust's shortest round-trip digits,
/// with an exponent outside 1e-4..1e15.
pub fn shortest(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".to_string()
    } else if (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `x` with `digits` significant digits, no exponent for ordinary sizes.
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-5..15).contains(&magnitude) {
        return format!("{x:.prec$e}", prec = digits.saturating_sub(1));
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{x:.decimals$}")
}

/// A length in m for people: m, mm or µm with four significant digits.
pub fn length(m: f64) -> String {
    let a = m.abs();
    if a == 0.0 {
        "0 m".into()
    } else if a >= 1.0 {
        format!("{} m", significant(m, 4))
    } else if a >= 1e-3 {
        format!("{} mm", significant(m * 1e3, 4))
    } else if a >= 1e-6 {
        format!("{} µm", significant(m * 1e6, 4))
    } else {
        format!("{m:.3e} m")
    }
}

/// An angle in rad for people: degrees, with rad in parentheses.
pub fn angle(rad: f64) -> String {
    let deg = rad.to_degrees();
    if rad == 0.0 {
        "0°".into()
    } else if deg.abs() >= 1e-4 {
        format!("{deg:.4}° ({} rad)", significant(rad, 4))
    } else {
        format!("{deg:.3e}° ({rad:.3e} rad)")
    }
}

/// The units of a joint's position, its rates, its effort and its gains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct JointUnits {
    /// Position: rad or m.
    pub position: &'static str,
    /// Velocity: rad/s or m/s.
    pub velocity: &'static str,
    /// Acceleration: rad/s² or m/s².
    pub acceleration: &'static str,
    /// Jerk: rad/s³ or m/s³.
    pub jerk: &'static str,
    /// Effort: N·m or N.
    pub effort: &'static str,
    /// Viscous damping: N·m·s/rad or N·s/m.
    pub damping: &'static str,
    /// The safety controller's k_position: 1/s either way.
    pub k_position: &'static str,
}

impl JointUnits {
    /// A revolute or continuous joint's units.
    pub const ANGULAR: JointUnits = JointUnits {
        position: "rad",
        velocity: "rad/s",
        acceleration: "rad/s²",
        jerk: "rad/s³",
        effort: "N·m",
        damping: "N·m·s/rad",
        k_position: "1/s",
    };

    /// A prismatic joint's units.
    pub const LINEAR: JointUnits = JointUnits {
        position: "m",
        velocity: "m/s",
        acceleration: "m/s²",
        jerk: "m/s³",
        effort: "N",
        damping: "N·s/m",
        k_position: "1/s",
    };

    /// [`JointUnits::LINEAR`] when `linear`, else [`JointUnits::ANGULAR`].
    pub fn of(linear: bool) -> &'static JointUnits {
        if linear {
            &Self::LINEAR
        } else {
            &Self::ANGULAR
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_prints_no_negative_zero() {
        assert_eq!(fixed(-0.0001, 3), "0.000");
        assert_eq!(fixed(-0.25, 1), "-0.2");
    }

    #[test]
    fn written_rounds_to_twelve_digits_and_round_trips() {
        assert_eq!(written(0.1 + 0.2), "0.3");
        assert_eq!(written(-1e-20), "-1e-20");
        assert_eq!(written(-0.0), "0");
        assert_eq!(written(12345678.0), "1.2345678e7");
    }

    #[test]
    fn significant_and_lengths() {
        assert_eq!(significant(0.0123456, 3), "0.0123");
        assert_eq!(length(0.0042), "4.200 mm");
        assert_eq!(length(2e-7), "2.000e-7 m");
        assert_eq!(angle(0.0), "0°");
    }
}
