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
    let load = if c.rated_payload_kg > 0.0 {
        format!(
            "{} kg = {} % of the rated payload of {} kg, centre of mass at {} mm in the {} frame",
            fixed(c.test_load_kg, 3),
            fixed(c.load_percent, 1),
            fixed(c.rated_payload_kg, 3),
            xyz_mm(&tm.cube.payload_com_m),
            r.title.tip_link
        )
    } else {
        format!(
            "no rated payload given (cube.payload_kg = 0): tested unloaded ({} % of nothing)",
            fixed(c.load_percent, 1)
        )
    };
    let speed = match &r.trajectory {
        Some(_) => format!(
            "{} % of the rated speed (recorded; the plan's own scale is in its waypoint file)",
            fixed(c.speed_percent, 1)
        ),
        None => format!("{} % of the rated speed", fixed(c.speed_percent, 1)),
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
                format!(
                    "{} per cycle, {} cycles (ISO 9283:1998, 6.9 and 7.2.1)",
                    c.sequence.join(", "),
                    c.cycles
                ),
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
                i.uncertainty_mm
                    .map_or("not stated".into(), |u| format!("{} mm", fixed(u, 3))),
            ),
            ("Calibration".into(), or_unrecorded(&i.calibration)),
            ("Registration".into(), or_unrecorded(&i.registration)),
        ],
        110.0,
    );
}
