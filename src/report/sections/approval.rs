//! The approval block: who prepared, checked and approved the document,
//! with lines to sign on.

use crate::report::model::Report;
use crate::report::pdf::{self, BLACK, Face, GREY, LEFT, Writer};

/// Names, dates and signature lines of whoever prepared, checked and
/// approved the document.
pub(super) fn approval(w: &mut Writer, r: &Report) {
    let a = &r.template.approval;
    w.room(30.0 + 3.0 * 30.0);
    w.subheading("Approval");
    let x = [LEFT, LEFT + 95.0, LEFT + 270.0, LEFT + 360.0];
    let y = w.y;
    for (k, title) in ["", "Name", "Date", "Signature"].iter().enumerate() {
        w.text_at(x[k], y, Face::Bold, 8.5, GREY, title);
    }
    w.y += 8.0;
    for (role, name) in [
        ("Prepared by", &a.prepared_by),
        ("Checked by", &a.checked_by),
        ("Approved by", &a.approved_by),
    ] {
        w.y += 20.0;
        let y = w.y;
        w.text_at(x[0], y, Face::Bold, 9.5, BLACK, role);
        w.text_at(x[1], y, Face::Regular, 9.5, BLACK, name);
        w.hline(x[1], x[2] - 12.0, y + 3.0, GREY);
        w.hline(x[2], x[3] - 12.0, y + 3.0, GREY);
        w.hline(x[3], pdf::RIGHT, y + 3.0, GREY);
    }
    w.y += 14.0;
}
