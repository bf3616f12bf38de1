//! The title block on the first page: the document (DRAFT when undated),
//! the robot, the URDF and its hash, the chain, the tool, when and where
//! it was tested, the contract the thresholds come from and the customer.
//! The summary that follows it is `summary.rs`.

use super::text::{dash, or_unrecorded, tcp_text};
use crate::report::model::Report;
use crate::report::pdf::{self, BLACK, Face, GREY, LEFT, Writer};

/// Opens the first page with the report's identity.
pub(super) fn title(w: &mut Writer, r: &Report) {
    let t = &r.title;
    let tm = &r.template;
    w.new_page();
    w.y += 6.0;
    let y = w.y;
    w.text_at(LEFT, y, Face::Bold, 20.0, BLACK, &t.title);
    if t.date.is_none() {
        let x = pdf::RIGHT - w.width(Face::Bold, 20.0, pdf::DRAFT);
        w.text_at(x, y, Face::Bold, 20.0, pdf::FAIL, pdf::DRAFT);
    }
    w.y += 18.0;
    let y = w.y;
    w.text_at(
        LEFT,
        y,
        Face::Regular,
        10.5,
        GREY,
        "ISO 9283 style acceptance report of a robot and its description (URDF)",
    );
    w.y += 20.0;
    let d = &tm.document;
    let robot = &tm.robot;
    let make = [robot.manufacturer.as_str(), robot.model.as_str()]
        .iter()
        .filter(|s| !s.is_empty())
        .copied()
        .collect::<Vec<_>>()
        .join(" ");
    let controller = [robot.controller.as_str(), robot.controller_version.as_str()]
        .iter()
        .filter(|s| !s.is_empty())
        .copied()
        .collect::<Vec<_>>()
        .join(", version ");
    let date = t
        .date
        .clone()
        .unwrap_or_else(|| "undated: a DRAFT, not for signature (a dated report is signed)".into());
    let test = &tm.test;
    let tested = match (test.date.is_empty(), test.place.is_empty()) {
        (false, false) => format!("{} at {}", test.date, test.place),
        (false, true) => format!("{}, place not recorded", test.date),
        (true, false) => format!("at {}, date not recorded", test.place),
        (true, true) => "date and place not recorded".into(),
    };
    let contract = &tm.acceptance.contract;
    w.pairs(
        &[
            (
                "Document".into(),
                format!(
                    "{}, revision {}, {date}",
                    if d.id.is_empty() { "no id" } else { &d.id },
                    if d.revision.is_empty() {
                        "-"
                    } else {
                        &d.revision
                    }
                ),
            ),
            (
                "Robot".into(),
                format!(
                    "{}{}; controller {}",
                    if make.is_empty() { "-" } else { &make },
                    if robot.serial_number.is_empty() {
                        ", serial number not recorded".to_string()
                    } else {
                        format!(", serial number {}", robot.serial_number)
                    },
                    or_unrecorded(&controller)
                ),
            ),
            (
                "URDF".into(),
                if t.xacro_sources == 0 {
                    format!(
                        "{} (robot '{}'), SHA-256 {}",
                        t.urdf, t.robot, t.urdf_sha256
                    )
                } else {
                    format!(
                        "{} (robot '{}'), expanded from xacro: SHA-256 of the expansion {}; {} under Reproducibility",
                        t.urdf,
                        t.robot,
                        t.urdf_sha256,
                        match t.xacro_sources {
                            1 => "its one source file is hashed".to_string(),
                            n => format!("its {n} source files are hashed"),
                        }
                    )
                },
            ),
            (
                "Chain".into(),
                format!(
                    "{} -> {}, {} coordinates: {}",
                    t.base_link,
                    t.tip_link,
                    t.joints.len(),
                    t.joints.join(", ")
                ),
            ),
            ("Tool".into(), tcp_text(r)),
            ("Tested".into(), tested),
            (
                "Contract".into(),
                if contract.is_empty() {
                    "not stated: the thresholds below are not tied to a contract or specification"
                        .into()
                } else {
                    format!("{contract} (the criteria and thresholds below)")
                },
            ),
            (
                "Customer".into(),
                format!(
                    "{}, project {}; by {}, {}",
                    dash(&t.customer),
                    dash(&t.project),
                    dash(&t.author),
                    dash(&t.organisation)
                ),
            ),
        ],
        80.0,
    );
}
