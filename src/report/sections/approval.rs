//! The approval block: who prepared, checked and approved the document,
//! and the acceptance decision: accepted, accepted with reservations or
//! rejected, ticked and signed for the customer and the supplier.

use crate::report::model::Report;
use crate::report::pdf::{self, BLACK, Face, GREY, LEFT, Writer};

/// x of the role, name, date and signature columns.
const COLUMNS: [f32; 4] = [LEFT, LEFT + 120.0, LEFT + 280.0, LEFT + 360.0];

/// Names, dates and signature lines of whoever prepared, checked and
/// approved the document, then the decision boxes.
pub(super) fn approval(w: &mut Writer, r: &Report) {
    let a = &r.template.approval;
    // The signatures and the decision on one page.
    w.room(30.0 + 3.0 * 30.0 + decision_height(r));
    w.subheading("Approval");
    signature_rows(
        w,
        &[
            ("Prepared by", a.prepared_by.as_str(), ""),
            ("Checked by", a.checked_by.as_str(), ""),
            ("Approved by", a.approved_by.as_str(), ""),
        ],
    );
    decision(w, r);
}

/// Column titles, then per role (with its organisation below it, when
/// given) a name printed or left blank and lines for the name, date and
/// signature.
fn signature_rows(w: &mut Writer, rows: &[(&str, &str, &str)]) {
    let y = w.y;
    for (k, title) in ["", "Name", "Date", "Signature"].iter().enumerate() {
        w.text_at(COLUMNS[k], y, Face::Bold, 8.5, GREY, title);
    }
    w.y += 8.0;
    // Room for an organisation printed under its role.
    let step = if rows.iter().any(|r| !r.2.is_empty()) {
        28.0
    } else {
        20.0
    };
    for (role, name, organisation) in rows {
        w.y += step;
        let y = w.y;
        w.text_at(COLUMNS[0], y, Face::Bold, 9.5, BLACK, role);
        if !organisation.is_empty() {
            w.text_at(COLUMNS[0], y + 10.0, Face::Regular, 7.5, GREY, organisation);
        }
        w.text_at(COLUMNS[1], y, Face::Regular, 9.5, BLACK, name);
        w.hline(COLUMNS[1], COLUMNS[2] - 12.0, y + 3.0, GREY);
        w.hline(COLUMNS[2], COLUMNS[3] - 12.0, y + 3.0, GREY);
        w.hline(COLUMNS[3], pdf::RIGHT, y + 3.0, GREY);
    }
    w.y += 14.0;
}

/// The height of [`decision`], pt.
fn decision_height(r: &Report) -> f32 {
    206.0 + if r.title.date.is_none() { 14.0 } else { 0.0 }
}

/// The customer's decision: three boxes to tick, lines for reservations,
/// and a signature for each party.
fn decision(w: &mut Writer, r: &Report) {
    let draft = r.title.date.is_none();
    // Boxes, reservations and both signatures on one page.
    w.room(decision_height(r));
    w.subheading("Acceptance decision");
    if draft {
        w.paragraph(
            Face::Bold,
            9.0,
            pdf::FAIL,
            "DRAFT: this report is undated and is not for signature.",
        );
        w.y += 2.0;
    }
    w.y += 4.0;
    let mut x = LEFT;
    for label in [
        "Accepted",
        "Accepted with reservations (listed below)",
        "Rejected",
    ] {
        let y = w.y;
        w.outline(x, y - 9.0, 11.0, 11.0, BLACK);
        w.text_at(x + 17.0, y, Face::Regular, 9.5, BLACK, label);
        x += 17.0 + w.width(Face::Regular, 9.5, label) + 28.0;
    }
    w.y += 22.0;
    let y = w.y;
    w.text_at(LEFT, y, Face::Bold, 8.5, GREY, "Reservations or reasons");
    for k in 1..=2 {
        w.hline(LEFT, pdf::RIGHT, y + 18.0 * k as f32, GREY);
    }
    w.y += 2.0 * 18.0 + 20.0;
    let o = &r.template.organisation;
    signature_rows(
        w,
        &[
            ("For the customer", "", o.customer.as_str()),
            ("For the supplier", "", o.organisation.as_str()),
        ],
    );
}
