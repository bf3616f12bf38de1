//! From the expanded URDF back to the xacro sources: where a finding's
//! span came from (with notes naming the macro calls and includes), which
//! source bytes an edit of the expanded text must change, and the source
//! map as JSON for other tools.
//!
//! Owns the policy of what a position means: a value that came from a
//! macro parameter or a property points at the literal that was passed or
//! defined (with a note at the `${...}` that used it); a computed value
//! points at its expression; an element at its tag in the macro body.

use std::ops::Range;

use serde::Serialize;

use super::output::{Layout, MapAttribute, MapElement, Seg, SegKind};
use super::{Expansion, FrameKind, frame_notes, input, note_location};
use crate::diagnostic::{Edit, Note};

/// A span of the expanded text, found in a source file.
#[derive(Debug, Clone)]
pub struct Mapped {
    /// Index in [`Expansion::files`] of the source file.
    pub file: u32,
    /// Byte span in that file.
    pub span: Range<usize>,
    /// The chain of macro calls and includes that produced it, innermost first.
    pub notes: Vec<Note>,
}

/// An edit of one source file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourceEdit {
    /// Index in [`Expansion::files`] of the file to edit.
    pub file: u32,
    /// The byte-range edit in that file.
    pub edit: Edit,
}

fn r(range: &Range<u32>) -> Range<usize> {
    range.start as usize..range.end as usize
}

/// The segment holding `rel` (a range relative to the value), with its
/// start offset in the value, when one segment holds it all.
fn seg_at<'a>(segs: &'a [Seg], rel: &Range<usize>) -> Option<(usize, &'a Seg)> {
    let mut start = 0usize;
    for s in segs {
        let end = start + s.len as usize;
        let inside = rel.start >= start
            && rel.end <= end
            && (rel.start < end || s.len == 0 || rel.start == rel.end);
        if inside {
            return Some((start, s));
        }
        start = end;
    }
    None
}

impl Expansion {
    fn source_element(&self, file: u32, node: u32) -> Option<&input::Element> {
        match self.files.get(file as usize)?.nodes.get(node as usize)? {
            input::Node::Element(e) => Some(e),
            _ => None,
        }
    }

    fn frames_of(&self, frame: u32) -> Vec<Note> {
        frame_notes(&self.files, &self.frames, frame)
    }

    fn expression_text(&self, file: u32, span: &Range<u32>) -> String {
        self.files
            .get(file as usize)
            .map(|f| f.source.slice(r(span)).to_string())
            .unwrap_or_default()
    }

    /// Where the value piece `seg` of a value or text points, and its notes.
    fn map_seg(
        &self,
        seg: &Seg,
        offset_in_seg: Range<usize>,
        frame: u32,
        whole: (u32, Range<u32>),
    ) -> Mapped {
        match &seg.kind {
            SegKind::Literal { file, start, exact } => {
                let span = if *exact {
                    *start as usize + offset_in_seg.start..*start as usize + offset_in_seg.end
                } else {
                    r(&whole.1)
                };
                Mapped {
                    file: if *exact { *file } else { whole.0 },
                    span,
                    notes: self.frames_of(frame),
                }
            }
            SegKind::Expr {
                file,
                span,
                literal,
            } => {
                let expression = self.expression_text(*file, span);
                match literal {
                    Some(l) => {
                        let how = if l.computed {
                            "computed here"
                        } else {
                            "written here"
                        };
                        let message = if l.name.is_empty() {
                            format!("the value {how}, used by `{expression}`")
                        } else {
                            format!("the value of {} ({how}), used by `{expression}`", l.name)
                        };
                        let mut notes = vec![Note {
                            message,
                            at: note_location(&self.files, *file, span),
                        }];
                        notes.extend(self.frames_of(frame));
                        Mapped {
                            file: l.file,
                            span: r(&l.span),
                            notes,
                        }
                    }
                    None => Mapped {
                        file: *file,
                        span: r(span),
                        notes: self.frames_of(frame),
                    },
                }
            }
        }
    }

    fn map_value(
        &self,
        segs: &[Seg],
        raw: bool,
        value_start: usize,
        span: &Range<usize>,
        frame: u32,
        whole: (u32, Range<u32>),
    ) -> Mapped {
        let rel = span.start.saturating_sub(value_start)..span.end.saturating_sub(value_start);
        if raw && let Some((seg_start, seg)) = seg_at(segs, &rel) {
            return self.map_seg(
                seg,
                rel.start - seg_start..rel.end - seg_start,
                frame,
                whole,
            );
        }
        let mut notes = self.frames_of(frame);
        let expressions: Vec<String> = segs
            .iter()
            .filter_map(|s| match &s.kind {
                SegKind::Expr { file, span, .. } => Some(self.expression_text(*file, span)),
                _ => None,
            })
            .collect();
        if !expressions.is_empty() {
            notes.insert(
                0,
                Note {
                    message: format!("the value is computed from {}", expressions.join(", ")),
                    at: None,
                },
            );
        }
        Mapped {
            file: whole.0,
            span: r(&whole.1),
            notes,
        }
    }

    fn attribute_at(&self, e: &MapElement, span: &Range<usize>) -> Option<&MapAttribute> {
        self.layout.attributes[e.attributes.start as usize..e.attributes.end as usize]
            .iter()
            .find(|a| a.range.start as usize <= span.start && span.end <= a.range.end as usize)
    }

    /// Where `span` of the expanded text came from. None outside the
    /// document element (the banner).
    pub fn locate(&self, span: &Range<usize>) -> Option<Mapped> {
        let layout: &Layout = &self.layout;
        let id = layout.element_at(span)?;
        let e = &layout.elements[id as usize];
        if let Some(a) = self.attribute_at(e, span) {
            let within_value = a.value_range.start as usize <= span.start
                && span.end <= a.value_range.end as usize;
            if within_value && !a.segs.is_empty() {
                return Some(self.map_value(
                    &a.segs,
                    a.raw,
                    a.value_range.start as usize,
                    span,
                    a.frame,
                    (a.file, a.value_span.clone()),
                ));
            }
            return Some(Mapped {
                file: a.file,
                span: r(&a.span),
                notes: self.frames_of(a.frame),
            });
        }
        let t = layout
            .texts
            .partition_point(|t| t.range.start as usize <= span.start);
        if let Some(text) = t.checked_sub(1).map(|i| &layout.texts[i])
            && span.end <= text.range.end as usize
            && (e.range.start..e.range.end).contains(&text.range.start)
        {
            let whole = match text.segs.first().map(|s| &s.kind) {
                Some(SegKind::Literal { file, start, .. }) => (*file, *start..*start),
                Some(SegKind::Expr { file, span, .. }) => (*file, span.clone()),
                None => (e.file, 0..0),
            };
            return Some(self.map_value(
                &text.segs,
                text.raw,
                text.range.start as usize,
                span,
                text.frame,
                whole,
            ));
        }
        let source = self.source_element(e.file, e.node)?;
        Some(Mapped {
            file: e.file,
            span: r(&source.name_span),
            notes: self.frames_of(e.frame),
        })
    }

    /// The source edit that makes `edit` (an edit of the expanded `text`),
    /// or why there is none.
    pub fn map_edit(&self, text: &str, edit: &Edit) -> Result<SourceEdit, String> {
        let range = &edit.range;
        let layout = &self.layout;
        let probe = if range.is_empty() {
            range.start.saturating_sub(1)..range.start
        } else {
            range.clone()
        };
        let id = layout
            .element_at(&probe)
            .or_else(|| layout.element_at(&(range.start..range.start)))
            .ok_or("the edit lies outside the robot element")?;
        let e = &layout.elements[id as usize];
        let source = self
            .source_element(e.file, e.node)
            .ok_or("no source element")?;
        let edit_in = |file: u32, range: Range<usize>| SourceEdit {
            file,
            edit: Edit::replace(range, edit.content.clone()),
        };
        // Inside one attribute value.
        let value_attr = self.layout.attributes
            [e.attributes.start as usize..e.attributes.end as usize]
            .iter()
            .find(|a| {
                a.value_range.start as usize <= range.start
                    && range.end <= a.value_range.end as usize
            });
        if let Some(a) = value_attr {
            return self.map_value_edit(a, edit);
        }
        // A removal of a whole element (with the white space of its lines).
        for c in &layout.elements[e.children.start as usize..e.children.end as usize] {
            let (cs, ce) = (c.range.start as usize, c.range.end as usize);
            let outside_blank = range.start <= cs
                && ce <= range.end
                && text[range.start..cs].trim().is_empty()
                && text[ce..range.end].trim().is_empty();
            if edit.content.is_empty() && outside_blank {
                return self.map_removal(c);
            }
        }
        if edit.content.is_empty()
            && range.start <= e.range.start as usize
            && e.range.end as usize <= range.end
        {
            return self.map_removal(e);
        }
        if !e.literal_tag {
            return Err(format!(
                "the element <{}> is made by <xacro:element>; edit its source by hand",
                self.files[e.file as usize]
                    .source
                    .slice(r(&source.name_span))
            ));
        }
        let st = e.start_tag_end as usize;
        // `/>` of a self-closing element replaced.
        if *range == (st - 2..st) && e.end_tag.is_none() {
            if source.self_closing {
                let s = source.start_tag_end as usize;
                return Ok(edit_in(e.file, s - 2..s));
            }
            // In the source it has children that expanded to nothing.
            let content = edit.content.strip_prefix('>').and_then(|c| {
                let close = format!(
                    "</{}>",
                    self.files[e.file as usize]
                        .source
                        .slice(r(&source.name_span))
                );
                c.strip_suffix(close.as_str())
            });
            return match content {
                Some(inner) => {
                    let s = source.start_tag_end as usize;
                    Ok(SourceEdit {
                        file: e.file,
                        edit: Edit::insert(s, inner),
                    })
                }
                None => Err("the element is written differently in the source".into()),
            };
        }
        if range.is_empty() {
            let p = range.start;
            if p == st {
                if source.self_closing {
                    return Err("the element has no content in the source to insert into".into());
                }
                return Ok(edit_in(
                    e.file,
                    source.start_tag_end as usize..source.start_tag_end as usize,
                ));
            }
            if let (Some(end), Some(src_end)) = (&e.end_tag, &source.end_tag)
                && p == end.start as usize
            {
                return Ok(edit_in(
                    e.file,
                    src_end.start as usize..src_end.start as usize,
                ));
            }
            if p == e.name_range.end as usize {
                let at = source.name_span.end as usize;
                return Ok(edit_in(e.file, at..at));
            }
            // After an attribute that came from this element's tag.
            for a in &self.layout.attributes[e.attributes.start as usize..e.attributes.end as usize]
            {
                if p == a.range.end as usize
                    && a.file == e.file
                    && source.span.start <= a.span.start
                    && a.span.end <= source.start_tag_end
                {
                    return Ok(edit_in(a.file, a.span.end as usize..a.span.end as usize));
                }
            }
            // Next to a child element.
            for c in &layout.elements[e.children.start as usize..e.children.end as usize] {
                if let Some(cs) = self.source_element(c.file, c.node)
                    && c.file == e.file
                    && source.span.start <= cs.span.start
                    && cs.span.end <= source.span.end
                {
                    if p == c.range.end as usize {
                        return Ok(edit_in(c.file, cs.span.end as usize..cs.span.end as usize));
                    }
                    if p == c.range.start as usize {
                        return Ok(edit_in(
                            c.file,
                            cs.span.start as usize..cs.span.start as usize,
                        ));
                    }
                }
            }
        }
        Err("the edited text does not come from one place in the xacro source".into())
    }

    fn map_removal(&self, e: &MapElement) -> Result<SourceEdit, String> {
        if !e.literal_tag {
            return Err("the element is made by <xacro:element>; remove it by hand".into());
        }
        let source = self
            .source_element(e.file, e.node)
            .ok_or("no source element")?;
        let text = self.files[e.file as usize].source.text();
        let range = crate::diagnostic::edit::removal_range(text, r(&source.span));
        Ok(SourceEdit {
            file: e.file,
            edit: Edit::delete(range),
        })
    }

    fn map_value_edit(&self, a: &MapAttribute, edit: &Edit) -> Result<SourceEdit, String> {
        let start = a.value_range.start as usize;
        let rel = edit.range.start - start..edit.range.end - start;
        let whole = rel.start == 0 && rel.end == (a.value_range.end - a.value_range.start) as usize;
        let describe = |file: u32, span: &Range<u32>| {
            note_location(&self.files, file, span)
                .map(|l| format!("{}:{}:{}", l.path, l.line, l.column))
                .unwrap_or_default()
        };
        if !a.raw {
            return Err("the value holds escaped characters; edit it by hand".into());
        }
        if let Some((seg_start, seg)) = seg_at(&a.segs, &rel) {
            let in_seg = rel.start - seg_start..rel.end - seg_start;
            let seg_whole = in_seg.start == 0 && in_seg.end == seg.len as usize;
            return match &seg.kind {
                SegKind::Literal {
                    file,
                    start,
                    exact: true,
                } => Ok(SourceEdit {
                    file: *file,
                    edit: Edit::replace(
                        *start as usize + in_seg.start..*start as usize + in_seg.end,
                        edit.content.clone(),
                    ),
                }),
                SegKind::Literal { .. } => Err(
                    "the value is written with entities or `$$` escapes; edit it by hand".into(),
                ),
                SegKind::Expr {
                    file,
                    span,
                    literal,
                } => {
                    let expression = self.expression_text(*file, span);
                    match literal {
                        Some(l) if l.computed => Err(format!(
                            "the value{} is computed by `{}` at {}; change the expression or its inputs",
                            if l.name.is_empty() {
                                String::new()
                            } else {
                                format!(" of {}", l.name)
                            },
                            self.expression_text(l.file, &l.span),
                            describe(l.file, &l.span)
                        )),
                        Some(l) => {
                            let src = self.files[l.file as usize].source.slice(r(&l.span));
                            if seg_whole {
                                Ok(SourceEdit {
                                    file: l.file,
                                    edit: Edit::replace(r(&l.span), edit.content.clone()),
                                })
                            } else if src.len() == seg.len as usize {
                                let s = l.span.start as usize;
                                Ok(SourceEdit {
                                    file: l.file,
                                    edit: Edit::replace(
                                        s + in_seg.start..s + in_seg.end,
                                        edit.content.clone(),
                                    ),
                                })
                            } else {
                                Err(format!(
                                    "the value comes from {} at {} through `{expression}`, written differently there; edit it by hand",
                                    l.name,
                                    describe(l.file, &l.span)
                                ))
                            }
                        }
                        None => Err(format!(
                            "the value is computed by `{expression}` at {}; change the expression or its inputs",
                            describe(*file, span)
                        )),
                    }
                }
            };
        }
        // Several pieces: only exact literals written side by side.
        let mut pos = 0usize;
        let mut first: Option<(u32, usize)> = None;
        let mut last_end = 0usize;
        let mut expressions = Vec::new();
        for s in &a.segs {
            let end = pos + s.len as usize;
            if end > rel.start && pos < rel.end.max(rel.start + 1) {
                match &s.kind {
                    SegKind::Literal {
                        file,
                        start,
                        exact: true,
                    } => {
                        let src_start = *start as usize + rel.start.max(pos) - pos;
                        match first {
                            None => first = Some((*file, src_start)),
                            Some((f, _)) if f != *file || src_start != last_end => {
                                return Err(
                                    "the value is pieced together in the source; edit it by hand"
                                        .into(),
                                );
                            }
                            _ => {}
                        }
                        last_end = *start as usize + rel.end.min(end) - pos;
                    }
                    SegKind::Literal { .. } => {
                        return Err(
                            "the value is written with entities or `$$` escapes; edit it by hand"
                                .into(),
                        );
                    }
                    SegKind::Expr { file, span, .. } => expressions.push(format!(
                        "`{}` at {}",
                        self.expression_text(*file, span),
                        describe(*file, span)
                    )),
                }
            }
            pos = end;
        }
        if !expressions.is_empty() {
            return Err(format!(
                "the value {}is computed by {}; change the expression or its inputs",
                if whole { "" } else { "part " },
                expressions.join(", ")
            ));
        }
        match first {
            Some((file, s)) => Ok(SourceEdit {
                file,
                edit: Edit::replace(s..last_end, edit.content.clone()),
            }),
            None => Err("the edit does not map to the source".into()),
        }
    }

    /// The source map as JSON: every element and attribute of the output
    /// with the file, line and column it came from and its frames.
    pub fn to_json(&self, output: &crate::source::Source) -> serde_json::Value {
        #[derive(Serialize)]
        struct Place {
            file: usize,
            line: usize,
            column: usize,
            end_line: usize,
            end_column: usize,
        }
        #[derive(Serialize)]
        struct Entry {
            kind: &'static str,
            output: Place,
            source: Place,
            frame: Option<u32>,
        }
        #[derive(Serialize)]
        struct JsonFrame {
            kind: &'static str,
            name: Option<String>,
            at: Place,
            parent: Option<u32>,
        }
        let place_out = |range: &Range<u32>| {
            let s = output.line_column(range.start as usize);
            let e = output.line_column(range.end as usize);
            Place {
                file: usize::MAX,
                line: s.line,
                column: s.column,
                end_line: e.line,
                end_column: e.column,
            }
        };
        let place_src = |file: u32, range: &Range<u32>| {
            let src = &self.files[file as usize].source;
            let s = src.line_column(range.start as usize);
            let e = src.line_column(range.end as usize);
            Place {
                file: file as usize,
                line: s.line,
                column: s.column,
                end_line: e.line,
                end_column: e.column,
            }
        };
        let frame_id = |f: u32| (f != super::NO_FRAME).then_some(f);
        let mut entries = Vec::new();
        for e in &self.layout.elements {
            if let Some(src) = self.source_element(e.file, e.node) {
                entries.push(Entry {
                    kind: "element",
                    output: place_out(&e.name_range),
                    source: place_src(e.file, &src.name_span),
                    frame: frame_id(e.frame),
                });
            }
        }
        for a in &self.layout.attributes {
            entries.push(Entry {
                kind: "attribute",
                output: place_out(&a.range),
                source: place_src(a.file, &a.span),
                frame: frame_id(a.frame),
            });
        }
        entries.sort_by_key(|e| (e.output.line, e.output.column));
        let frames: Vec<JsonFrame> = self
            .frames
            .iter()
            .map(|f| JsonFrame {
                kind: match f.kind {
                    FrameKind::Macro(_) => "macro",
                    FrameKind::Include => "include",
                    FrameKind::Block(_) => "block",
                },
                name: match &f.kind {
                    FrameKind::Macro(n) | FrameKind::Block(n) => Some(n.clone()),
                    FrameKind::Include => None,
                },
                at: place_src(f.file, &f.span),
                parent: frame_id(f.parent),
            })
            .collect();
        let mut entries_json = serde_json::to_value(&entries).unwrap_or_default();
        // The output's own file index reads as null.
        if let Some(list) = entries_json.as_array_mut() {
            for e in list {
                if let Some(o) = e.get_mut("output").and_then(|o| o.as_object_mut()) {
                    o.remove("file");
                }
            }
        }
        serde_json::json!({
            "version": 1,
            "output": crate::source::display_path(output.path()),
            "files": self.files.iter().map(|f| crate::source::display_path(f.source.path())).collect::<Vec<_>>(),
            "frames": frames,
            "entries": entries_json,
        })
    }
}
