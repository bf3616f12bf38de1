//! What goes on each page, one file per section, in page order: the title
//! block, summary and approval block, the test setup, the model audit, the
//! workspace, the ISO cube, the trajectory (with the cell view and the lin
//! segments), measured performance and the reproducibility block. Lengths
//! that accuracy is judged by (ISO poses, AP, RP) are in mm with three
//! decimals (1 µm) everywhere (`text.rs`); workspace extents in m.
//!
//! Not here: the layout primitives and the PDF's bytes (`report/pdf.rs`),
//! the figures (`report/figures.rs`), the numbers (`report/model.rs`).

mod approval;
mod audit;
mod cell_view;
mod iso_cube;
mod lin;
mod measured;
mod reproducibility;
mod setup;
mod summary;
mod text;
mod title;
mod trajectory;
mod workspace;

use super::model::Report;
use super::pdf::{self, PdfError, Writer};
use super::{PlanInput, ReportError};
use crate::collision::scene::Scene as Obstacles;
use crate::kinematics::Chain;
use crate::model::Model;
use crate::workspace::Workspace;

/// Everything the pages are drawn from.
pub(super) struct Scene<'a> {
    pub report: &'a Report,
    pub ws: &'a Workspace,
    pub model: &'a Model,
    pub chain: &'a Chain,
    /// The chain ending at the TCP.
    pub tool: &'a Chain,
    pub plan: &'a PlanInput,
    pub scene: Option<&'a Obstacles>,
}

/// Lays out every section the template asks for and returns the PDF and
/// its page count.
pub(super) fn render(s: &Scene<'_>) -> Result<(Vec<u8>, usize), ReportError> {
    let r = s.report;
    let mut w = Writer::new()?;
    let sections = &r.template.sections;
    title::title(&mut w, r);
    summary::summary(&mut w, r);
    approval::approval(&mut w, r);
    setup::setup(&mut w, r, s.scene);
    if sections.audit {
        audit::audit(&mut w, r);
    }
    if sections.workspace {
        workspace::workspace(&mut w, r, s.ws)?;
    }
    if sections.iso_cube {
        iso_cube::iso_cube(&mut w, r);
    }
    if sections.trajectory {
        trajectory::trajectory(&mut w, s)?;
    }
    if sections.measured {
        measured::measured(&mut w, r);
    }
    if sections.reproducibility {
        reproducibility::reproducibility(&mut w, r);
    }
    let json = serde_json::to_string(&(&r.title, &r.summary, &r.workspace, &r.iso_cube))
        .map_err(|e| PdfError::Printpdf(e.to_string()))?;
    let info = pdf::DocumentInfo {
        title: format!("{}: {}", r.title.title, r.title.robot),
        author: r.title.author.clone(),
        subject: format!("ISO 9283 style acceptance report of {}", r.title.urdf),
        creator: r.tool.clone(),
        date_epoch_s: r.title.date_epoch_s,
    };
    let d = &r.template.document;
    let header_left = match (d.id.is_empty(), d.revision.is_empty()) {
        (false, false) => format!("{} rev. {}", d.id, d.revision),
        (false, true) => d.id.clone(),
        _ => format!("{} (no document id)", r.title.title),
    };
    let serial = &r.template.robot.serial_number;
    let header_right = format!(
        "{}{} · {}",
        r.title.robot,
        if serial.is_empty() {
            String::new()
        } else {
            format!(" s/n {serial}")
        },
        r.title.date.as_deref().unwrap_or("undated")
    );
    let header = pdf::Header {
        left: header_left,
        right: header_right,
        draft: r.title.date.is_none(),
    };
    let footer = format!("{} · {} · {}", r.title.title, r.title.robot, r.tool);
    let pages = w.page_count();
    Ok((w.finish(&header, &footer, info, &json)?, pages))
}
