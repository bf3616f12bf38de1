//! PDF layout primitives on A4 pages: text in the embedded DejaVu fonts
//! (selectable and searchable, subset), wrapped paragraphs that break at
//! spaces and then after `_ / - .` before they break inside a word, tables
//! that continue on the next page, SVG figures as compressed vector
//! XObjects, headers with the document id and footers with page numbers,
//! and deterministic serialisation.
//!
//! printpdf names fonts and XObjects with a process-wide counter and writes
//! a random trailer /ID; here every resource gets a fixed name in order of
//! use and the /ID is derived from a hash of the report's numbers, so the
//! same inputs give the same bytes. What goes on which page is in
//! `sections/`.

use std::collections::BTreeMap;

use printpdf::{
    Color, ExternalXObject, FontId, Line, LinePoint, Mm, Op, PaintMode, ParsedFont, PdfDocument,
    PdfFontHandle, PdfPage, PdfSaveOptions, PdfWarnMsg, Point, Polygon, PolygonRing, Pt, Rgb, Svg,
    TextItem, WindingOrder, XObjectId, XObjectTransform,
};

/// A4 in points.
pub(super) const PAGE_W: f32 = 595.28;
/// A4 page height, pt.
pub(super) const PAGE_H: f32 = 841.89;
/// Left margin (x of the text's left edge), pt.
pub(super) const LEFT: f32 = 45.0;
/// x of the text's right edge, pt.
pub(super) const RIGHT: f32 = PAGE_W - 45.0;
/// Text width, pt.
pub(super) const WIDTH: f32 = RIGHT - LEFT;
const TOP: f32 = 60.0;
/// Font size of [`Writer::pairs`], pt.
const PAIRS_SIZE: f32 = 9.5;
/// Lowest baseline of body text, from the top.
const BOTTOM: f32 = PAGE_H - 56.0;
/// Where a word too long for its line may break: after a path separator,
/// an underscore (identifiers) or a comma.
const BREAK_AFTER: &str = "/\\_,";

/// The three embedded faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Face {
    /// DejaVu Sans.
    Regular,
    /// DejaVu Sans Bold.
    Bold,
    /// DejaVu Sans Mono.
    Mono,
}

/// Why the PDF could not be made: printpdf reported a warning or error, or
/// a figure could not be converted.
#[derive(Debug, Clone, thiserror::Error)]
pub enum PdfError {
    #[error("printpdf: {0}")]
    /// printpdf's warning or error, formatted.
    Printpdf(String),
    #[error("the embedded font could not be parsed")]
    /// An embedded font did not parse.
    Font,
}

/// An sRGB colour, 0-255 per channel.
pub(super) type Rgb8 = (u8, u8, u8);

/// Body text.
pub(super) const BLACK: Rgb8 = (0, 0, 0);
/// Secondary text.
pub(super) const GREY: Rgb8 = (100, 100, 100);
/// PASS.
pub(super) const PASS: Rgb8 = (0, 128, 0);
/// WARN.
pub(super) const WARN: Rgb8 = (200, 120, 0);
/// FAIL.
pub(super) const FAIL: Rgb8 = (200, 0, 0);
/// INCOMPLETE: neither a pass nor a failure.
pub(super) const INCOMPLETE: Rgb8 = (90, 60, 170);

fn colour(c: Rgb8) -> Color {
    Color::Rgb(Rgb::new(
        f32::from(c.0) / 255.0,
        f32::from(c.1) / 255.0,
        f32::from(c.2) / 255.0,
        None,
    ))
}

fn font_bytes(face: Face) -> &'static [u8] {
    match face {
        Face::Regular => dejavu::sans::regular(),
        Face::Bold => dejavu::sans::bold(),
        Face::Mono => dejavu::sans_mono::regular(),
    }
}

/// Horizontal alignment in a table column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Align {
    /// Flush left.
    Left,
    /// Flush right (numbers).
    Right,
}

/// A table column: title, width (pt), alignment.
#[derive(Debug, Clone)]
pub(super) struct Column {
    /// Header text.
    pub title: String,
    /// Width, pt.
    pub width: f32,
    /// Alignment of the cells.
    pub align: Align,
}

/// A column titled `title`, `width` pt wide.
pub(super) fn col(title: &str, width: f32, align: Align) -> Column {
    Column {
        title: title.to_string(),
        width,
        align,
    }
}

/// A table cell.
#[derive(Debug, Clone)]
pub(super) struct Cell {
    /// The text.
    pub text: String,
    /// Its colour.
    pub colour: Rgb8,
    /// Its face.
    pub face: Face,
}

impl From<String> for Cell {
    fn from(text: String) -> Self {
        Cell {
            text,
            colour: BLACK,
            face: Face::Regular,
        }
    }
}

impl From<&str> for Cell {
    fn from(text: &str) -> Self {
        Cell::from(text.to_string())
    }
}

/// A bold cell in `colour` (a verdict).
pub(super) fn coloured(text: &str, colour: Rgb8) -> Cell {
    Cell {
        text: text.to_string(),
        colour,
        face: Face::Bold,
    }
}

/// The document being laid out.
pub(super) struct Writer {
    faces: [ttf_parser::Face<'static>; 3],
    pages: Vec<Vec<Op>>,
    /// Baseline position of the next line, pt from the page top.
    pub y: f32,
    xobjects: Vec<(XObjectId, ExternalXObject)>,
    svg_fonts: BTreeMap<String, Vec<u8>>,
    warnings: Vec<String>,
    bookmarks: Vec<(String, usize)>,
    /// The subheading drawn last, while nothing has been drawn below it.
    heading_mark: Option<HeadingMark>,
}

/// Where the last subheading's drawing operations are, so a table that
/// moves to the next page can take its heading along.
struct HeadingMark {
    page: usize,
    ops_start: usize,
    ops_end: usize,
    text: String,
}

/// The largest share of a page's body a table may take and still be kept
/// on one page (moved to the next when it does not fit where it starts).
pub(super) const KEEP_TOGETHER: f32 = 0.4;

/// Resource names of the three faces while the pages are laid out
/// (renamed to their subset tags when the PDF is written).
const FONT_IDS: [&str; 3] = ["F1", "F2", "F3"];

fn font_id(face: Face) -> FontId {
    FontId(FONT_IDS[face as usize].into())
}

/// Six capital letters from a hash of `seed` and the face: a subset tag
/// (ISO 32000-1, 9.6.4) that is the same for the same document.
fn subset_tag(seed: &str, face: Face) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(format!("{seed}/{face:?}").as_bytes())
        .iter()
        .take(6)
        .map(|b| char::from(b'A' + b % 26))
        .collect()
}

/// A point `x` pt from the left and `y_top` pt from the top of the page.
fn line_point(x: f32, y_top: f32) -> LinePoint {
    LinePoint {
        p: Point {
            x: Pt(x),
            y: Pt(PAGE_H - y_top),
        },
        bezier: false,
    }
}

/// The corners of a `w` x `h` pt box with its top-left corner at `x`,
/// `y_top` pt from the page top, clockwise from there.
fn box_corners(x: f32, y_top: f32, w: f32, h: f32) -> Vec<LinePoint> {
    vec![
        line_point(x, y_top),
        line_point(x + w, y_top),
        line_point(x + w, y_top + h),
        line_point(x, y_top + h),
    ]
}
impl Writer {
    /// An empty document with the three faces parsed.
    pub fn new() -> Result<Self, PdfError> {
        let parse = |f| ttf_parser::Face::parse(font_bytes(f), 0).map_err(|_| PdfError::Font);
        let faces = [
            parse(Face::Regular)?,
            parse(Face::Bold)?,
            parse(Face::Mono)?,
        ];
        let mut svg_fonts = BTreeMap::new();
        svg_fonts.insert("DejaVuSans".into(), dejavu::sans::regular().to_vec());
        Ok(Self {
            faces,
            pages: Vec::new(),
            y: TOP,
            xobjects: Vec::new(),
            svg_fonts,
            warnings: Vec::new(),
            bookmarks: Vec::new(),
            heading_mark: None,
        })
    }

    fn face(&self, f: Face) -> &ttf_parser::Face<'static> {
        &self.faces[f as usize]
    }

    /// Width of `text` in `face` at `size`, pt.
    pub fn width(&self, face: Face, size: f32, text: &str) -> f32 {
        let font = self.face(face);
        let units = f32::from(font.units_per_em());
        text.chars()
            .map(|c| {
                font.glyph_index(c)
                    .and_then(|g| font.glyph_hor_advance(g))
                    .map_or(0.6 * units, f32::from)
            })
            .sum::<f32>()
            * size
            / units
    }

    fn ops(&mut self) -> &mut Vec<Op> {
        if self.pages.is_empty() {
            self.pages.push(Vec::new());
        }
        let last = self.pages.len() - 1;
        &mut self.pages[last]
    }

    /// Pages laid out so far.
    pub fn page_count(&self) -> usize {
        self.pages.len()
    }

    /// Starts a new page.
    pub fn new_page(&mut self) {
        self.pages.push(Vec::new());
        self.y = TOP;
    }

    /// Height left on the current page below the current line, pt.
    pub fn remaining(&self) -> f32 {
        BOTTOM - self.y
    }

    /// Makes room for `height` pt below the current line, starting a new
    /// page when it does not fit.
    pub fn room(&mut self, height: f32) {
        if self.pages.is_empty() || self.y + height > BOTTOM {
            self.new_page();
        }
    }

    /// Text with its baseline at `y` pt from the page top.
    pub fn text_at(&mut self, x: f32, y: f32, face: Face, size: f32, c: Rgb8, text: &str) {
        let ops = self.ops();
        ops.push(Op::SetFillColor { col: colour(c) });
        ops.push(Op::StartTextSection);
        ops.push(Op::SetFont {
            font: PdfFontHandle::External(font_id(face)),
            size: Pt(size),
        });
        ops.push(Op::SetTextCursor {
            pos: Point {
                x: Pt(x),
                y: Pt(PAGE_H - y),
            },
        });
        ops.push(Op::ShowText {
            items: vec![TextItem::Text(text.to_string())],
        });
        ops.push(Op::EndTextSection);
    }

    /// Splits `text` into lines no wider than `width` pt: at spaces, then
    /// inside a word longer than a line after its last path separator
    /// (`/`, `\`), `_` or `,` that fits, and only then (a piece still wider
    /// than the line) between two characters. A `.` or `-` is never a break:
    /// "ur5e.urdf" and "2026-12-31" stay whole. Tables shrink a cell's
    /// text instead ([`Writer::fit_size`]), so only paragraphs can reach
    /// the last resort.
    pub fn wrap(&self, face: Face, size: f32, width: f32, text: &str) -> Vec<String> {
        let mut lines = Vec::new();
        for paragraph in text.split('\n') {
            let mut line = String::new();
            for word in paragraph.split(' ') {
                let candidate = if line.is_empty() {
                    word.to_string()
                } else {
                    format!("{line} {word}")
                };
                if self.width(face, size, &candidate) <= width {
                    line = candidate;
                    continue;
                }
                if !line.is_empty() {
                    lines.push(std::mem::take(&mut line));
                }
                let mut rest = word.to_string();
                while self.width(face, size, &rest) > width {
                    let cut = self.cut(face, size, width, &rest);
                    lines.push(rest[..cut].to_string());
                    rest = rest[cut..].to_string();
                }
                line = rest;
            }
            lines.push(line);
        }
        lines
    }

    /// Where to cut a word wider than `width`: after the last separator
    /// that fits, else after the last character that fits (at least one).
    fn cut(&self, face: Face, size: f32, width: f32, word: &str) -> usize {
        let fits: Vec<usize> = word
            .char_indices()
            .map(|(i, c)| i + c.len_utf8())
            .take_while(|&end| self.width(face, size, &word[..end]) <= width)
            .collect();
        let Some(&last) = fits.last() else {
            return word.chars().next().map_or(word.len(), char::len_utf8);
        };
        fits.iter()
            .rev()
            .find(|&&end| {
                end < word.len()
                    && word[..end]
                        .chars()
                        .next_back()
                        .is_some_and(|c| BREAK_AFTER.contains(c))
            })
            .copied()
            .unwrap_or(last)
    }

    /// The widest piece of `text` that [`Writer::wrap`] keeps on one line
    /// (a word, or a part of one between separators), pt.
    fn widest_piece(&self, face: Face, size: f32, text: &str) -> f32 {
        text.split([' ', '\n'])
            .flat_map(|word| word.split_inclusive(|c| BREAK_AFTER.contains(c)))
            .map(|piece| self.width(face, size, piece))
            .fold(0.0, f32::max)
    }

    /// `size`, or smaller (down to 60 % of it) when a piece of `text` that
    /// cannot be broken is wider than `width`: a table cell shrinks its text
    /// rather than break a word.
    pub fn fit_size(&self, face: Face, size: f32, width: f32, text: &str) -> f32 {
        let widest = self.widest_piece(face, size, text);
        if widest <= width {
            size
        } else {
            (size * width / widest).max(0.6 * size)
        }
    }

    /// A section title (bookmarked), starting a new page when asked.
    pub fn heading(&mut self, text: &str, new_page: bool) {
        if new_page {
            self.new_page();
        } else {
            self.room(60.0);
        }
        self.y += if self.y <= TOP { 8.0 } else { 18.0 };
        let y = self.y;
        self.text_at(LEFT, y, Face::Bold, 15.0, BLACK, text);
        self.bookmarks.push((text.to_string(), self.pages.len()));
        self.y += 20.0;
    }

    /// A bold subheading, never the last line of a page.
    pub fn subheading(&mut self, text: &str) {
        // Never the last line of a page: room for what follows too.
        self.room(70.0);
        let ops_start = self.ops().len();
        self.y += 8.0;
        let y = self.y;
        self.text_at(LEFT, y, Face::Bold, 11.0, BLACK, text);
        self.y += 15.0;
        self.heading_mark = Some(HeadingMark {
            page: self.pages.len() - 1,
            ops_start,
            ops_end: self.ops().len(),
            text: text.to_string(),
        });
    }

    /// A wrapped paragraph.
    pub fn paragraph(&mut self, face: Face, size: f32, c: Rgb8, text: &str) {
        for line in self.wrap(face, size, WIDTH, text) {
            self.room(size * 1.4);
            let y = self.y;
            self.text_at(LEFT, y, face, size, c, &line);
            self.y += size * 1.4;
        }
    }

    /// Label and value pairs in two columns; values wrap. The value column
    /// starts at `label_width` or after the widest label.
    pub fn pairs(&mut self, rows: &[(String, String)], label_width: f32) {
        let size = PAIRS_SIZE;
        let label_width = self.pairs_label_width(rows, label_width);
        for (label, value) in rows {
            let lines = self.wrap(Face::Regular, size, WIDTH - label_width, value);
            self.room(size * 1.45 * lines.len() as f32);
            let y = self.y;
            self.text_at(LEFT, y, Face::Bold, size, BLACK, label);
            for line in lines {
                let y = self.y;
                self.text_at(LEFT + label_width, y, Face::Regular, size, BLACK, &line);
                self.y += size * 1.45;
            }
        }
        self.y += 4.0;
    }

    fn pairs_label_width(&self, rows: &[(String, String)], label_width: f32) -> f32 {
        rows.iter()
            .map(|(l, _)| self.width(Face::Bold, PAIRS_SIZE, l) + 10.0)
            .fold(label_width, f32::max)
    }

    /// The height [`Writer::pairs`] takes for `rows`, pt.
    pub fn pairs_height(&self, rows: &[(String, String)], label_width: f32) -> f32 {
        let label_width = self.pairs_label_width(rows, label_width);
        let lines: usize = rows
            .iter()
            .map(|(_, v)| {
                self.wrap(Face::Regular, PAIRS_SIZE, WIDTH - label_width, v)
                    .len()
            })
            .sum();
        PAIRS_SIZE * 1.45 * lines as f32 + 4.0
    }

    fn rect(&mut self, x: f32, y_top: f32, w: f32, h: f32, c: Rgb8) {
        let ops = self.ops();
        ops.push(Op::SetFillColor { col: colour(c) });
        ops.push(Op::DrawPolygon {
            polygon: Polygon {
                rings: vec![PolygonRing {
                    points: box_corners(x, y_top, w, h),
                }],
                mode: PaintMode::Fill,
                winding_order: WindingOrder::NonZero,
            },
        });
    }

    /// The outline of a `w` x `h` pt box with its top-left corner at `x`,
    /// `y_top` pt from the page top (a box to tick).
    pub fn outline(&mut self, x: f32, y_top: f32, w: f32, h: f32, c: Rgb8) {
        let ops = self.ops();
        ops.push(Op::SetOutlineColor { col: colour(c) });
        ops.push(Op::SetOutlineThickness { pt: Pt(0.8) });
        ops.push(Op::DrawLine {
            line: Line {
                points: box_corners(x, y_top, w, h),
                is_closed: true,
            },
        });
    }

    /// A horizontal rule at `y` pt from the page top.
    pub fn rule(&mut self, y: f32, c: Rgb8) {
        self.hline(LEFT, RIGHT, y, c);
    }

    /// A horizontal line from `x0` to `x1` at `y` pt from the page top.
    pub fn hline(&mut self, x0: f32, x1: f32, y: f32, c: Rgb8) {
        let ops = self.ops();
        ops.push(Op::SetOutlineColor { col: colour(c) });
        ops.push(Op::SetOutlineThickness { pt: Pt(0.5) });
        ops.push(Op::DrawLine {
            line: Line {
                points: vec![line_point(x0, y), line_point(x1, y)],
                is_closed: false,
            },
        });
    }

    /// A table; cells wrap inside their column (a word too wide for its
    /// column shrinks its cell's text rather than break), rows that do not
    /// fit go to the next page under a repeated header. A table of at most
    /// [`KEEP_TOGETHER`] of a page that does not fit starts on the next page
    /// whole, with the subheading just above it; a longer one breaks so that
    /// no page holds a single row of it.
    pub fn table(&mut self, columns: &[Column], rows: &[Vec<Cell>], size: f32) {
        let pad = 3.0;
        let line_h = size * 1.3;
        // Each cell's lines and text size.
        let layout = |w: &Writer, face: Face, width: f32, text: &str| {
            let s = w.fit_size(face, size, width - 2.0 * pad, text);
            (w.wrap(face, s, width - 2.0 * pad, text), s)
        };
        let header: Vec<(Vec<String>, f32)> = columns
            .iter()
            .map(|c| layout(self, Face::Bold, c.width, &c.title))
            .collect();
        let header_n = header.iter().map(|l| l.0.len()).max().unwrap_or(1) as f32;
        let header_h = header_n * line_h + 2.0 * pad;
        let cells: Vec<Vec<(Vec<String>, f32)>> = rows
            .iter()
            .map(|row| {
                columns
                    .iter()
                    .zip(row)
                    .map(|(c, cell)| layout(self, cell.face, c.width, &cell.text))
                    .collect()
            })
            .collect();
        let heights: Vec<f32> = cells
            .iter()
            .map(|row| {
                let n = row.iter().map(|l| l.0.len()).max().unwrap_or(1) as f32;
                n * line_h + 2.0 * pad - (line_h - size)
            })
            .collect();
        // Room for rows below the header on a page whose table starts at y.
        let room_below = |y: f32| BOTTOM + size - y - header_h;
        let rows_fitting = |from: usize, room: f32| {
            let mut used = 0.0;
            heights[from..]
                .iter()
                .take_while(|&&h| {
                    used += h;
                    used <= room
                })
                .count()
        };
        let all: f32 = heights.iter().sum();
        let fresh = room_below(TOP);
        let here = rows_fitting(0, room_below(self.y));
        let small = header_h + all <= KEEP_TOGETHER * (BOTTOM - TOP);
        let starts_fresh = self.pages.is_empty()
            || (here < rows.len()
                && rows_fitting(0, fresh) > here
                && ((small && all <= fresh) || here < rows.len().min(2)));
        if starts_fresh {
            self.new_page_keeping_heading();
        }
        // Page breaks: before these rows.
        let mut breaks = Vec::new();
        let mut from = 0;
        let mut room = room_below(self.y);
        while from < rows.len() {
            let n = rows_fitting(from, room).max(1);
            let mut next = from + n;
            // One row left for the next page: take one more with it.
            if next + 1 == rows.len() && n >= 3 {
                next -= 1;
            }
            if next < rows.len() {
                breaks.push(next);
            }
            from = next;
            room = fresh;
        }
        let draw_header = |w: &mut Writer| {
            let top = w.y - size;
            w.rect(
                LEFT,
                top,
                columns.iter().map(|c| c.width).sum(),
                header_h,
                (225, 230, 236),
            );
            let mut x = LEFT;
            for (c, (ls, s)) in columns.iter().zip(&header) {
                for (k, l) in ls.iter().enumerate() {
                    let tx = match c.align {
                        Align::Left => x + pad,
                        Align::Right => x + c.width - pad - w.width(Face::Bold, *s, l),
                    };
                    let ty = top + pad + size + k as f32 * line_h;
                    w.text_at(tx, ty, Face::Bold, *s, BLACK, l);
                }
                x += c.width;
            }
            w.y += header_h;
        };
        draw_header(self);
        for (r, row) in rows.iter().enumerate() {
            if breaks.contains(&r) {
                self.new_page();
                draw_header(self);
            }
            let h = heights[r];
            let top = self.y - size;
            if r % 2 == 1 {
                self.rect(
                    LEFT,
                    top,
                    columns.iter().map(|c| c.width).sum(),
                    h,
                    (245, 247, 250),
                );
            }
            let mut x = LEFT;
            for ((c, cell), (ls, s)) in columns.iter().zip(row).zip(&cells[r]) {
                for (k, l) in ls.iter().enumerate() {
                    let tx = match c.align {
                        Align::Left => x + pad,
                        Align::Right => x + c.width - pad - self.width(cell.face, *s, l),
                    };
                    let ty = top + pad + size + k as f32 * line_h - 1.0;
                    self.text_at(tx, ty, cell.face, *s, cell.colour, l);
                }
                x += c.width;
            }
            self.y += h;
        }
        self.y += 8.0;
        self.heading_mark = None;
    }

    /// A new page; a subheading drawn last (nothing below it yet) moves
    /// with it, so a heading never ends a page apart from what it heads.
    fn new_page_keeping_heading(&mut self) {
        let page = self.pages.len().saturating_sub(1);
        let moved = self.heading_mark.take().filter(|m| {
            m.page == page
                && self
                    .pages
                    .get(page)
                    .is_some_and(|ops| ops.len() == m.ops_end)
        });
        match moved {
            Some(m) => {
                self.pages[page].truncate(m.ops_start);
                self.new_page();
                self.subheading(&m.text);
            }
            None => self.new_page(),
        }
    }

    /// Places an SVG figure of `svg_w` x `svg_h` px with its top-left corner
    /// at (`x`, current line), scaled to `width` pt. Does not move the line.
    pub fn figure(&mut self, svg: &str, x: f32, svg_w: f32, width: f32) -> Result<(), PdfError> {
        let mut warnings: Vec<PdfWarnMsg> = Vec::new();
        let parsed = Svg::parse_with_fonts(svg, &self.svg_fonts, &mut warnings)
            .map_err(PdfError::Printpdf)?;
        self.warnings
            .extend(warnings.into_iter().map(|w| format!("svg: {}", w.msg)));
        // printpdf leaves the converted figure uncompressed; Flate takes a
        // plot's path text (glyph outlines, polylines) to a fifth or less.
        let mut parsed = parsed;
        parsed.stream.compress = true;
        let svg_h = parsed.height.map_or(svg_w, |h| h.0 as f32);
        let scale = width / svg_w;
        let id = XObjectId(format!("X{}", self.xobjects.len() + 1));
        self.xobjects.push((id.clone(), parsed));
        let y = self.y;
        self.ops().push(Op::UseXobject {
            id,
            transform: XObjectTransform {
                translate_x: Some(Pt(x)),
                translate_y: Some(Pt(PAGE_H - y - svg_h * scale)),
                scale_x: Some(scale),
                scale_y: Some(scale),
                dpi: Some(72.0),
                ..XObjectTransform::default()
            },
        });
        Ok(())
    }

    /// Headers and footers on every page, then the PDF bytes. `id_seed`
    /// (e.g. a hash of the report's numbers) becomes the trailer /ID.
    pub fn finish(
        mut self,
        header: &Header,
        footer: &str,
        info: DocumentInfo,
        id_seed: &str,
    ) -> Result<Vec<u8>, PdfError> {
        let total = self.pages.len();
        for i in 0..total {
            // Drawn on a scratch page, then moved to page i.
            self.pages.push(Vec::new());
            let y = 30.0;
            self.text_at(LEFT, y, Face::Bold, 8.0, GREY, &header.left);
            let w = self.width(Face::Regular, 8.0, &header.right);
            self.text_at(RIGHT - w, y, Face::Regular, 8.0, GREY, &header.right);
            if header.draft {
                let w = self.width(Face::Bold, 10.0, DRAFT);
                self.text_at(0.5 * (PAGE_W - w), y + 1.0, Face::Bold, 10.0, FAIL, DRAFT);
            }
            self.rule(y + 6.0, (180, 180, 180));
            let y = PAGE_H - 30.0;
            self.rule(y - 11.0, (180, 180, 180));
            self.text_at(LEFT, y, Face::Regular, 8.0, GREY, footer);
            let label = format!("page {} of {total}", i + 1);
            let w = self.width(Face::Regular, 8.0, &label);
            self.text_at(RIGHT - w, y, Face::Regular, 8.0, GREY, &label);
            let footer_ops = self.pages.pop().unwrap_or_default();
            self.pages[i].extend(footer_ops);
        }
        let mut doc = PdfDocument::new(&info.title);
        // printpdf subsets each font and takes the first six characters of
        // its resource name as the subset tag (`ABCDEF+DejaVuSans`): the
        // names become six capital letters from the document's hash, so
        // the tag is valid, differs between documents and stays the same
        // for the same inputs.
        let tags: Vec<FontId> = [Face::Regular, Face::Bold, Face::Mono]
            .iter()
            .map(|&face| FontId(subset_tag(id_seed, face)))
            .collect();
        for page in &mut self.pages {
            for op in page.iter_mut() {
                if let Op::SetFont {
                    font: PdfFontHandle::External(id),
                    ..
                } = op
                    && let Some(k) = FONT_IDS.iter().position(|f| *f == id.0)
                {
                    *id = tags[k].clone();
                }
            }
        }
        let mut parse_warnings = Vec::new();
        for (face, tag) in [Face::Regular, Face::Bold, Face::Mono]
            .into_iter()
            .zip(tags)
        {
            let font = ParsedFont::from_bytes(font_bytes(face), 0, &mut parse_warnings)
                .ok_or(PdfError::Font)?;
            doc.resources
                .fonts
                .map
                .insert(tag, printpdf::PdfFont::new(font));
        }
        for (id, x) in std::mem::take(&mut self.xobjects) {
            doc.resources
                .xobjects
                .map
                .insert(id, printpdf::XObject::External(x));
        }
        for (k, (name, page)) in self.bookmarks.iter().enumerate() {
            doc.bookmarks.map.insert(
                printpdf::PageAnnotId(format!("B{:03}", k + 1)),
                printpdf::PageAnnotation {
                    name: name.clone(),
                    page: *page,
                },
            );
        }
        doc.pages = self
            .pages
            .into_iter()
            .map(|ops| PdfPage::new(Mm(210.0), Mm(297.0), ops))
            .collect();
        let mut warnings: Vec<PdfWarnMsg> = Vec::new();
        let mut lo = doc.to_lopdf_document(&PdfSaveOptions::default(), &mut warnings);
        self.warnings.extend(warnings.into_iter().map(|w| w.msg));
        if !self.warnings.is_empty() {
            return Err(PdfError::Printpdf(self.warnings.join("; ")));
        }
        info_dictionary(&mut lo, &info)?;
        let id = crate::located::sha256_hex(id_seed.as_bytes());
        let id = lopdf::Object::String(id.as_bytes()[..32].to_vec(), lopdf::StringFormat::Literal);
        lo.trailer
            .set("ID", lopdf::Object::Array(vec![id.clone(), id]));
        lo.compress();
        let mut bytes = Vec::new();
        lo.save_to(&mut bytes)
            .map_err(|e| PdfError::Printpdf(format!("writing the PDF: {e}")))?;
        Ok(bytes)
    }
}

/// Replaces printpdf's document information dictionary with one that says
/// only what is known: printpdf writes an empty `GTS_PDFXVersion` (which
/// makes readers report a PDF/X file), `Trapped`, empty `Identifier` and
/// `Keywords`, and dates at the Unix epoch when none is given. Here the
/// dates are the report's date, or absent when it is undated.
fn info_dictionary(lo: &mut lopdf::Document, info: &DocumentInfo) -> Result<(), PdfError> {
    let text = |s: &str| {
        // A PDF text string: PDFDocEncoding for ASCII, else UTF-16BE with
        // its byte order mark (ISO 32000-1, 7.9.2.2).
        let bytes = if s.is_ascii() {
            s.as_bytes().to_vec()
        } else {
            let mut b = vec![0xFE, 0xFF];
            b.extend(s.encode_utf16().flat_map(u16::to_be_bytes));
            b
        };
        lopdf::Object::String(bytes, lopdf::StringFormat::Literal)
    };
    let mut dict = lopdf::Dictionary::new();
    for (key, value) in [
        ("Title", &info.title),
        ("Author", &info.author),
        ("Subject", &info.subject),
        ("Creator", &info.creator),
        ("Producer", &info.creator),
    ] {
        if !value.is_empty() {
            dict.set(key, text(value));
        }
    }
    if let Some(t) = info.date_epoch_s {
        let date = pdf_date(t);
        dict.set("CreationDate", text(&date));
        dict.set("ModDate", text(&date));
    }
    let id = lo
        .trailer
        .get(b"Info")
        .and_then(lopdf::Object::as_reference)
        .map_err(|e| PdfError::Printpdf(format!("no document information dictionary: {e}")))?;
    lo.objects.insert(id, lopdf::Object::Dictionary(dict));
    Ok(())
}

/// A Unix time as a PDF date (ISO 32000-1, 7.9.4), UTC.
fn pdf_date(epoch_s: i64) -> String {
    let day = super::civil_date(epoch_s).replace('-', "");
    let s = epoch_s.rem_euclid(86_400);
    format!("D:{day}{:02}{:02}{:02}Z", s / 3600, s % 3600 / 60, s % 60)
}

/// What the header of every page says.
#[derive(Debug, Clone)]
pub(super) struct Header {
    /// Left: the document id and revision.
    pub left: String,
    /// Right: the robot, its serial number and the date.
    pub right: String,
    /// An undated report: "DRAFT" in the middle, in red.
    pub draft: bool,
}

/// The word an undated report carries in its header and title block.
pub(super) const DRAFT: &str = "DRAFT";

/// The document information dictionary.
#[derive(Debug, Clone)]
pub(super) struct DocumentInfo {
    /// Title.
    pub title: String,
    /// Author.
    pub author: String,
    /// Subject.
    pub subject: String,
    /// Creating application.
    pub creator: String,
    /// The report's date, s since 1970 UTC; None: undated, the PDF has no
    /// dates.
    pub date_epoch_s: Option<i64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The text shown on each page, one string per text operation.
    fn page_texts(w: &Writer) -> Vec<Vec<String>> {
        w.pages
            .iter()
            .map(|ops| {
                ops.iter()
                    .filter_map(|op| match op {
                        Op::ShowText { items } => Some(
                            items
                                .iter()
                                .map(|i| match i {
                                    TextItem::Text(t) => t.clone(),
                                    _ => String::new(),
                                })
                                .collect(),
                        ),
                        _ => None,
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn words_break_at_spaces_and_path_separators_never_inside() {
        let w = Writer::new().unwrap();
        let text = "the measurements of ../shared/robots/ur5e/ur5e.urdf on 2026-12-31";
        for width in [70.0, 90.0, 140.0] {
            let lines = w.wrap(Face::Regular, 9.0, width, text);
            assert!(lines.len() > 1, "{width} pt: {lines:?}");
            // Each break is a space of the text or follows a '/'.
            let mut at = 0;
            for (k, l) in lines.iter().enumerate() {
                assert_eq!(&text[at..at + l.len()], l, "{width} pt: {lines:?}");
                at += l.len();
                if k + 1 < lines.len() {
                    if text[at..].starts_with(' ') {
                        at += 1;
                    } else {
                        assert!(l.ends_with('/'), "{width} pt: a word broken: {lines:?}");
                    }
                }
            }
            assert_eq!(at, text.len());
        }
        // A cell shrinks a word that does not fit its column.
        let size = w.fit_size(Face::Regular, 8.0, 40.0, "measurements");
        assert!(size < 8.0 && w.width(Face::Regular, size, "measurements") <= 40.0 + 1e-3);
        assert_eq!(w.fit_size(Face::Regular, 8.0, 200.0, "measurements"), 8.0);
    }

    fn rows(n: usize) -> Vec<Vec<Cell>> {
        (0..n)
            .map(|k| vec![Cell::from(format!("row {k}"))])
            .collect()
    }

    #[test]
    fn no_table_leaves_a_single_row_on_a_page() {
        let columns = [col("Row", 100.0, Align::Left)];
        // A long table that would break with one row left over.
        for n in 60..90 {
            let mut w = Writer::new().unwrap();
            w.new_page();
            w.table(&columns, &rows(n), 8.0);
            for (p, texts) in page_texts(&w).iter().enumerate() {
                let on_page = texts.iter().filter(|t| t.starts_with("row ")).count();
                assert!(on_page != 1, "{n} rows: one on page {}", p + 1);
            }
        }
    }

    #[test]
    fn a_small_table_moves_whole_with_its_subheading() {
        let columns = [col("Row", 100.0, Align::Left)];
        let mut w = Writer::new().unwrap();
        w.new_page();
        w.y = BOTTOM - 90.0;
        w.subheading("Small table");
        w.table(&columns, &rows(8), 8.0);
        let pages = page_texts(&w);
        assert_eq!(pages.len(), 2);
        assert!(pages[0].is_empty(), "{:?}", pages[0]);
        assert_eq!(pages[1][0], "Small table");
        assert_eq!(pages[1].iter().filter(|t| t.starts_with("row ")).count(), 8);
    }

    #[test]
    fn pdf_dates_are_utc() {
        assert_eq!(pdf_date(1_798_675_200), "D:20261231000000Z");
        assert_eq!(pdf_date(1_798_675_200 + 3_723), "D:20261231010203Z");
    }
}
