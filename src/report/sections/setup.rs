//! The test setup and conditions: tool, mounting plane, work region, test
//! load, speed, environment, test sequence and the measuring instrument.

use super::text::{or_unrecorded, tcp_text, xyz, xyz_mm};
use crate::collision::scene::Scene as Obstacles;
use crate::report::model::Report;
use crate::report::pdf::Writer;
use crate::units::fixed;

/// The robot, tool, mounting, test conditions and the instrument.
pub(super) fn setup(w: &mut Writer, r: &Report, scene: Option<&Obstacles>) {
    let tm = &r.template;
    let c = &r.conditions;
    w.heading("Test setup and conditions", true);
    let region = match (&tm.region, scene.and_then(|s| s.cell)) {
        (Some(g), _) => format!(
            "the template's box x {}..{}, y {}..{}, z {}..{} m (base frame)",
            g.min_m[0], g.max_m[0], g.min_m[1], g.max_m[1], g.min_m[2], g.max_m[2]
        ),
        (None, Some(cell)) => format!(
            "the scene's cell {} .. {} m (root frame)",
            xyz(&[cell.min.x, cell.min.y, cell.min.z], 3),
            xyz(&[cell.max.x, cell.max.y, cell.max.z], 3)
        ),
        (None, None) => "none given: constraint satisfaction is not judged".into(),
    };
    let com = || {
        format!(
            "centre of mass at {} mm in the {} frame",
            xyz_mm(&c.test_load_com_m),
            r.title.tip_link
        )
    };
    let load = if c.rated_payload_kg > 0.0 && c.test_load_kg > 0.0 {
        let tool = if c.tool_mass_kg > c.test_load_kg {
            format!(
                "; the tool alone ({} kg) is heavier than this load",
                fixed(c.tool_mass_kg, 3)
            )
        } else if c.tool_mass_kg > 0.0 {
            format!(", the {} kg tool included", fixed(c.tool_mass_kg, 3))
        } else {
            String::new()
        };
        format!(
            "{} kg = {} % of the rated payload of {} kg{tool}, {}",
            fixed(c.test_load_kg, 3),
            fixed(c.load_percent, 1),
            fixed(c.rated_payload_kg, 3),
            com()
        )
    } else if c.test_load_kg > 0.0 {
        format!(
            "{} kg: the tool alone (no rated payload given, robot.rated_payload_kg), {}",
            fixed(c.test_load_kg, 3),
            com()
        )
    } else {
        "tested unloaded (no rated payload or tool mass given)".into()
    };
    let plan_speed = r.trajectory.as_ref().map(|t| {
        format!(
            "the plan ran at {} % of the URDF velocity limits (its velocity_scale {})",
            fixed(100.0 * t.velocity_scale, 1),
            t.velocity_scale
        )
    });
    let speed = match (c.speed_percent, plan_speed) {
        (Some(s), Some(p)) => format!(
            "pose tests at {} % of the rated speed (recorded); {p}",
            fixed(s, 1)
        ),
        (Some(s), None) => format!("pose tests at {} % of the rated speed", fixed(s, 1)),
        (None, Some(p)) => format!("pose test speed not recorded; {p}"),
        (None, None) => "not recorded".into(),
    };
    let m = &tm.mounting;
    w.pairs(
        &[
            ("Tool".into(), tcp_text(r)),
            (
                "Mounting plane".into(),
                format!(
                    "through {} m with normal {} (base frame); the robot works on the normal's side",
                    xyz(&m.point_m, 3),
                    xyz(&m.normal, 3)
                ),
            ),
            ("Work region".into(), region),
            ("Test load".into(), load),
            ("Speed".into(), speed),
            (
                "Ambient temperature".into(),
                c.ambient_temperature_c
                    .map_or("not recorded".into(), |t| format!("{} °C", fixed(t, 1))),
            ),
            ("Warm-up".into(), or_unrecorded(&c.warm_up)),
            (
                "Test sequence".into(),
                match c.measured_cycles {
                    Some(n) => format!(
                        "{} per cycle, {n} cycles measured (ISO 9283:1998, 6.9 asks for {}; \
                         7.2.1)",
                        c.sequence.join(", "),
                        c.cycles
                    ),
                    None => format!(
                        "{} per cycle, {} cycles as ISO 9283:1998, 6.9 asks (not measured here)",
                        c.sequence.join(", "),
                        c.cycles
                    ),
                },
            ),
        ],
        110.0,
    );
    let i = &tm.instrument;
    w.subheading("Measuring instrument");
    w.pairs(
        &[
            (
                "Instrument".into(),
                format!(
                    "{}{}",
                    or_unrecorded(&i.name),
                    if i.serial_number.is_empty() {
                        String::new()
                    } else {
                        format!(", serial number {}", i.serial_number)
                    }
                ),
            ),
            (
                "Uncertainty".into(),
                format!(
                    "position {}, orientation {}; a measured criterion needs at most {} of \
                     its pass limit (else WARN; above 1 it does not run)",
                    i.uncertainty_mm
                        .map_or("not stated".into(), |u| format!("{} mm", fixed(u, 3))),
                    i.uncertainty_mrad
                        .map_or("not stated".into(), |u| format!("{} mrad", fixed(u, 3))),
                    i.max_uncertainty_ratio
                ),
            ),
            ("Calibration".into(), or_unrecorded(&i.calibration)),
            ("Registration".into(), or_unrecorded(&i.registration)),
        ],
        110.0,
    );
}
