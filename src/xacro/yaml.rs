//! `xacro.load_yaml`: a YAML document (serde_norway) as Python values, with
//! dicts that answer dotted access, and xacro's unit tags (`!degrees 90`,
//! `!millimeters 5`, ...) converted to radians and metres.
//!
//! Owns the conversion only; finding and reading the file is the
//! expander's job.

use std::ops::Range;
use std::rc::Rc;

use super::value::{Dict, Value, YamlOrigin};

/// xacro's unit tags and the factor to the SI unit.
const UNITS: &[(&str, f64)] = &[
    ("radians", 1.0),
    ("degrees", std::f64::consts::PI / 180.0),
    ("meters", 1.0),
    ("millimeters", 0.001),
    ("foot", 0.3048),
    ("inches", 0.0254),
];

/// Why a YAML text could not be read; `offset` is a byte offset when known.
#[derive(Debug)]
pub struct YamlError {
    pub message: String,
    pub offset: Option<usize>,
}

/// A YAML node as PyYAML's `safe_load` builds it: a later duplicate key
/// replaces an earlier one (serde_norway's own `Value` refuses them, and
/// real parameter files have them: Franka's `inertials.yaml`).
enum Node {
    Null,
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    Seq(Vec<Node>),
    Map(Vec<(Node, Node)>),
    Tagged(String, Box<Node>),
}

struct NodeVisitor;

impl<'de> serde::de::Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("any YAML value")
    }

    fn visit_unit<E>(self) -> Result<Node, E> {
        Ok(Node::Null)
    }

    fn visit_none<E>(self) -> Result<Node, E> {
        Ok(Node::Null)
    }

    fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> Result<Node, D::Error> {
        d.deserialize_any(NodeVisitor)
    }

    fn visit_bool<E>(self, v: bool) -> Result<Node, E> {
        Ok(Node::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Node, E> {
        Ok(Node::Int(v))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Node, E> {
        Ok(i64::try_from(v).map_or(Node::Float(v as f64), Node::Int))
    }

    fn visit_f64<E>(self, v: f64) -> Result<Node, E> {
        Ok(Node::Float(v))
    }

    fn visit_str<E>(self, v: &str) -> Result<Node, E> {
        Ok(Node::Str(v.to_string()))
    }

    fn visit_string<E>(self, v: String) -> Result<Node, E> {
        Ok(Node::Str(v))
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element::<Node>()? {
            items.push(item);
        }
        Ok(Node::Seq(items))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        let mut items = Vec::new();
        while let Some((k, v)) = map.next_entry::<Node, Node>()? {
            items.push((k, v));
        }
        Ok(Node::Map(items))
    }

    fn visit_enum<A: serde::de::EnumAccess<'de>>(self, data: A) -> Result<Node, A::Error> {
        use serde::de::VariantAccess;
        let (tag, variant): (String, _) = data.variant()?;
        let value = variant.newtype_variant::<Node>()?;
        Ok(Node::Tagged(tag, Box::new(value)))
    }
}

impl<'de> serde::Deserialize<'de> for Node {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Node, D::Error> {
        d.deserialize_any(NodeVisitor)
    }
}

/// Parses `text`; `eval(expr)` evaluates the expression of a unit tag
/// (xacro allows `!degrees pi/4`) to a number. Each mapping's dict carries
/// where its scalar values are written in `text` (`file` is the
/// expansion's id of it), so a value used in the URDF is located in the
/// YAML file.
pub fn parse(
    text: &str,
    file: u32,
    lists: &mut ListOrigins,
    eval: &mut dyn FnMut(&str) -> Result<f64, String>,
) -> Result<Value, YamlError> {
    let doc: Node = serde_norway::from_str(text).map_err(|e| YamlError {
        message: e.to_string(),
        offset: e.location().map(|l| l.index()),
    })?;
    let spans = locate(text);
    let place = spans.as_ref().map(|s| (file, s));
    convert(doc, place, lists, eval).map_err(|message| YamlError {
        message,
        offset: None,
    })
}

/// Where a YAML node is written: a scalar's bytes (and whether it has a
/// tag), the keys and nodes of a mapping, the nodes of a sequence. Aliases
/// are not located.
enum Spans {
    Scalar(Range<u32>, bool),
    Map(Vec<(String, Spans)>),
    Seq(Vec<Spans>),
    Other,
}

/// Where the scalar items of the YAML sequences of one document are
/// written: each list (by the address of its items, which the loaded
/// document keeps alive for the whole expansion) with, per index, the
/// item's byte range and whether a unit tag converted it.
pub type ListOrigins = Vec<(usize, Vec<Option<(Range<u32>, bool)>>)>;

/// The spans of the first document of `text`, from saphyr's marked events
/// (serde_norway keeps no positions); None when the two parsers disagree
/// on its shape or it cannot be read.
fn locate(text: &str) -> Option<Spans> {
    // Char indices to byte offsets.
    let offsets: Vec<usize> = text
        .char_indices()
        .map(|(b, _)| b)
        .chain(std::iter::once(text.len()))
        .collect();
    let byte = |m: saphyr_parser::Marker| offsets.get(m.index()).map(|&b| b as u32);
    let mut events = saphyr_parser::Parser::new_from_str(text);
    loop {
        let (ev, span) = events.next()?.ok()?;
        if !matches!(
            ev,
            saphyr_parser::Event::StreamStart | saphyr_parser::Event::DocumentStart(_)
        ) {
            return node(ev, span, &mut events, &byte, text);
        }
    }
}

fn node<'a>(
    ev: saphyr_parser::Event<'a>,
    span: saphyr_parser::Span,
    events: &mut saphyr_parser::Parser<'a, saphyr_parser::StrInput<'a>>,
    byte: &dyn Fn(saphyr_parser::Marker) -> Option<u32>,
    text: &str,
) -> Option<Spans> {
    use saphyr_parser::Event;
    Some(match ev {
        Event::Scalar(value, _, _, tag) => {
            let (start, end) = (byte(span.start)?, byte(span.end)?);
            // Sanity: a plain scalar's bytes are its value.
            let written = text.get(start as usize..end as usize)?;
            if tag.is_none() && !written.contains(&*value) && !value.is_empty() {
                return None;
            }
            Spans::Scalar(start..end, tag.is_some())
        }
        Event::MappingStart(..) => {
            let mut entries = Vec::new();
            loop {
                let (k, kspan) = events.next()?.ok()?;
                let key = match k {
                    Event::MappingEnd => break,
                    Event::Scalar(key, ..) => key.into_owned(),
                    other => {
                        // A complex key: skip it and its value.
                        node(other, kspan, events, byte, text)?;
                        let (v, vspan) = events.next()?.ok()?;
                        node(v, vspan, events, byte, text)?;
                        continue;
                    }
                };
                let (v, vspan) = events.next()?.ok()?;
                entries.push((key, node(v, vspan, events, byte, text)?));
            }
            Spans::Map(entries)
        }
        Event::SequenceStart(..) => {
            let mut items = Vec::new();
            loop {
                let (e, espan) = events.next()?.ok()?;
                if matches!(e, Event::SequenceEnd) {
                    break;
                }
                items.push(node(e, espan, events, byte, text)?);
            }
            Spans::Seq(items)
        }
        _ => Spans::Other,
    })
}

fn scalar_text(v: &Node) -> Option<String> {
    match v {
        Node::Int(i) => Some(i.to_string()),
        Node::Float(f) => Some(super::value::float_repr(*f)),
        Node::Str(s) => Some(s.clone()),
        _ => None,
    }
}

fn convert(
    v: Node,
    place: Option<(u32, &Spans)>,
    lists: &mut ListOrigins,
    eval: &mut dyn FnMut(&str) -> Result<f64, String>,
) -> Result<Value, String> {
    Ok(match v {
        Node::Null => Value::None,
        Node::Bool(b) => Value::Bool(b),
        Node::Int(i) => Value::Int(i),
        Node::Float(f) => Value::Float(f),
        Node::Str(s) => Value::str(&s),
        Node::Seq(items) => {
            let spans = match place {
                Some((_, Spans::Seq(spans))) if spans.len() == items.len() => Some(spans),
                _ => None,
            };
            let file = place.map_or(0, |p| p.0);
            let mut values = Vec::with_capacity(items.len());
            for (k, item) in items.into_iter().enumerate() {
                let at = spans.map(|s| (file, &s[k]));
                values.push(convert(item, at, lists, eval)?);
            }
            let v = Value::list(values);
            if let (Some(spans), Value::List(items)) = (spans, &v) {
                let located = spans
                    .iter()
                    .map(|s| match s {
                        Spans::Scalar(span, tagged) => Some((span.clone(), *tagged)),
                        _ => None,
                    })
                    .collect();
                lists.push((Rc::as_ptr(items) as usize, located));
            }
            v
        }
        Node::Map(m) => {
            let entries = match place {
                Some((_, Spans::Map(entries))) => Some(entries),
                _ => None,
            };
            // The last entry of a key, as the later duplicate wins.
            let spans_of = |key: &Value| {
                let Value::Str(key) = key else {
                    return None;
                };
                entries?
                    .iter()
                    .rev()
                    .find(|(k, _)| k == &**key)
                    .map(|(_, s)| s)
            };
            let mut origin = YamlOrigin::default();
            let mut d = Dict {
                items: Vec::with_capacity(m.len()),
                dotted: true,
                origin: None,
            };
            for (k, v) in m {
                let k = convert(k, None, lists, eval)?;
                let spans = spans_of(&k);
                if let (Some(Spans::Scalar(span, tagged)), Value::Str(key)) = (spans, &k) {
                    origin.values.push((key.to_string(), span.clone(), *tagged));
                }
                let at = place.and(spans).map(|s| (place.map_or(0, |p| p.0), s));
                let v = convert(v, at, lists, eval)?;
                d.insert(k, v);
            }
            if let Some((file, _)) = place {
                origin.file = file;
                d.origin = Some(Rc::new(origin));
            }
            Value::Dict(Rc::new(d))
        }
        Node::Tagged(tag, value) => {
            let name = tag.trim_start_matches('!');
            match UNITS.iter().find(|(u, _)| *u == name) {
                Some((_, factor)) => {
                    let text = scalar_text(&value)
                        .ok_or_else(|| format!("!{name} needs a number or an expression"))?;
                    Value::Float(eval(&text)? * factor)
                }
                None => {
                    return Err(format!(
                        "could not determine a constructor for the tag '!{name}'"
                    ));
                }
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn documents_become_dotted_dicts_with_units() {
        let text = "a:\n  b: 1\n  c: [1.5, x]\nd: !degrees 90\ne: !millimeters 5\nf: null\n";
        let v = parse(text, 0, &mut Vec::new(), &mut |s| {
            s.parse::<f64>().map_err(|e| e.to_string())
        })
        .unwrap();
        let Value::Dict(d) = v else { panic!() };
        assert!(d.dotted);
        assert_eq!(
            d.get_str("a").unwrap().to_py_str(),
            "{'b': 1, 'c': [1.5, 'x']}"
        );
        assert_eq!(d.get_str("d").unwrap().to_py_str(), "1.5707963267948966");
        assert_eq!(d.get_str("e").unwrap().to_py_str(), "0.005");
        assert_eq!(d.get_str("f").unwrap().to_py_str(), "None");
        let dup = parse("a: 1\nb: 2\na: 3\n", 0, &mut Vec::new(), &mut |_| Ok(0.0)).unwrap();
        assert_eq!(dup.to_py_str(), "{'a': 3, 'b': 2}");
        let err = parse("a: [1,", 0, &mut Vec::new(), &mut |_| Ok(0.0)).unwrap_err();
        assert!(err.offset.is_some(), "{}", err.message);
    }
}
