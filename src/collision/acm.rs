//! The disabled-pair matrix (MoveIt's "allowed collision matrix"): link
//! pairs never checked for self-collision, each with its reason.
//!
//! Computed once per robot as the MoveIt setup assistant does: adjacent
//! links (connected by one moving joint, also through chains of fixed
//! joints, and past links without geometry), then pairs that collide in
//! every one of N random configurations ("always") or in none ("never").
//! Sampling is deterministic (`Rng::stream(seed, i)` per sample) and
//! parallel. Saved and loaded as JSON; an SRDF's `<disable_collisions>`
//! elements are read too. File errors are located (`file:line:column`).

use std::path::Path;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::{CollisionData, CollisionModel};
use crate::diagnostic::{LocatedError, Location};
use crate::located;
use crate::model::Model;
use crate::rng::Rng;
use crate::source::Source;

/// Why a pair is not checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Reason {
    /// Connected by one moving joint (through fixed joints and links
    /// without geometry): touching by design.
    Adjacent,
    /// In collision in every sample.
    Always,
    /// In collision in no sample.
    Never,
    /// In collision in the SRDF's default pose (MoveIt's "Default").
    Default,
    /// Disabled by hand (an SRDF reason we do not know, or "User").
    User,
}

/// One link pair left out of self-collision checks.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisabledPair {
    /// The first link's name.
    pub link1: String,
    /// The second link's name.
    pub link2: String,
    /// Why the pair is disabled.
    pub reason: Reason,
}

/// The disabled pairs of one robot.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Acm {
    /// The robot's name (`<robot name>`).
    pub robot: String,
    /// Number of random configurations sampled (0 when not sampled).
    pub samples: usize,
    /// The seed the samples were drawn with.
    pub seed: u64,
    /// The disabled pairs.
    pub disabled: Vec<DisabledPair>,
}

/// Adjacent link pairs of the links with geometry: a child body's first
/// ancestor body that has geometry is adjacent to it, and links of one
/// body are adjacent to each other.
pub fn adjacent_pairs(model: &Model, cm: &CollisionModel) -> Vec<(usize, usize)> {
    let body_of = |l: usize| model.link_in_body[l].map(|(b, _)| b);
    let has_geometry: Vec<bool> = (0..model.bodies.len())
        .map(|b| {
            cm.links_with_geometry
                .iter()
                .any(|&l| body_of(l) == Some(b))
        })
        .collect();
    // The nearest ancestor body with geometry (itself excluded).
    let geometric_parent = |mut b: usize| {
        while let Some(p) = model.bodies[b].parent {
            if has_geometry[p] {
                return Some(p);
            }
            b = p;
        }
        None
    };
    cm.link_pairs()
        .into_iter()
        .filter(|&(a, b)| match (body_of(a), body_of(b)) {
            (Some(x), Some(y)) => {
                x == y || geometric_parent(x) == Some(y) || geometric_parent(y) == Some(x)
            }
            _ => false,
        })
        .collect()
}

/// Random configuration `i` of the stream `seed`: each coordinate uniform in
/// its sampling range, the same at any thread count.
fn sample_configuration(model: &Model, seed: u64, i: usize, q: &mut [f64]) {
    let mut rng = Rng::stream(seed, i as u64);
    for (k, &j) in model.coordinates.iter().enumerate() {
        let (lo, hi) = model.joints[j].sampling_range();
        q[k] = rng.uniform(lo, hi);
    }
}

/// Samples `samples` random configurations (uniform in each coordinate's
/// sampling range) and disables adjacent pairs, then pairs in collision in
/// all samples or in none. With `samples == 0` only adjacent pairs.
pub fn compute(model: &Model, cm: &CollisionModel, samples: usize, seed: u64) -> Acm {
    let pairs = cm.link_pairs();
    let adjacent = adjacent_pairs(model, cm);
    let counts: Vec<usize> = (0..samples)
        .into_par_iter()
        .fold(
            || {
                (
                    CollisionData::new(model, cm),
                    vec![false; pairs.len()],
                    vec![0usize; pairs.len()],
                    vec![0.0; model.nq()],
                )
            },
            |(mut data, mut hit, mut counts, mut q), i| {
                sample_configuration(model, seed, i, &mut q);
                cm.update(model, &mut data, &q);
                cm.colliding_link_pairs(&data, &mut hit);
                for (c, h) in counts.iter_mut().zip(&hit) {
                    *c += usize::from(*h);
                }
                (data, hit, counts, q)
            },
        )
        .map(|(_, _, counts, _)| counts)
        .reduce(
            || vec![0usize; pairs.len()],
            |mut a, b| {
                for (x, y) in a.iter_mut().zip(b) {
                    *x += y;
                }
                a
            },
        );
    let name = |l: usize| model.links[l].name.clone();
    let disabled = pairs
        .iter()
        .zip(&counts)
        .filter_map(|(&(a, b), &n)| {
            let reason = if adjacent.contains(&(a, b)) {
                Reason::Adjacent
            } else if samples > 0 && n == samples {
                Reason::Always
            } else if samples > 0 && n == 0 {
                Reason::Never
            } else {
                return None;
            };
            Some(DisabledPair {
                link1: name(a),
                link2: name(b),
                reason,
            })
        })
        .collect();
    Acm {
        robot: model.name.clone(),
        samples,
        seed,
        disabled,
    }
}

/// Each wanted link pair's structural gap (in [`CollisionModel::link_pairs`]
/// order; None where not `wanted`): the largest of its signed distances over
/// `samples` random configurations drawn as [`compute`] draws them, m. Two
/// links can never be farther apart than this: a pair whose closest approach
/// in a motion is its structural gap is that close by construction (a
/// shoulder's housing beside the base it turns on), not brought close by the
/// motion.
pub fn structural_gaps(
    model: &Model,
    cm: &CollisionModel,
    wanted: &[bool],
    samples: usize,
    seed: u64,
) -> Vec<Option<f64>> {
    let pairs = wanted.len();
    let widen = |gaps: &mut [f64], here: &[f64]| {
        for (g, h) in gaps.iter_mut().zip(here) {
            *g = g.max(*h);
        }
    };
    let gaps = (0..samples)
        .into_par_iter()
        .fold(
            || {
                (
                    CollisionData::new(model, cm),
                    vec![f64::INFINITY; pairs],
                    vec![f64::NEG_INFINITY; pairs],
                    vec![0.0; model.nq()],
                )
            },
            |(mut data, mut here, mut gaps, mut q), i| {
                sample_configuration(model, seed, i, &mut q);
                cm.update(model, &mut data, &q);
                here.fill(f64::INFINITY);
                cm.lower_link_pair_distances(&data, wanted, &mut here);
                widen(&mut gaps, &here);
                (data, here, gaps, q)
            },
        )
        .map(|(_, _, gaps, _)| gaps)
        .reduce(
            || vec![f64::NEG_INFINITY; pairs],
            |mut a, b| {
                widen(&mut a, &b);
                a
            },
        );
    gaps.into_iter()
        .zip(wanted)
        .map(|(g, &w)| (w && g.is_finite()).then_some(g))
        .collect()
}

impl Acm {
    /// The disabled pairs as link indices (names were checked on load).
    pub fn link_pairs(&self, model: &Model) -> Vec<(usize, usize)> {
        self.disabled
            .iter()
            .filter_map(|p| Some((model.link_index(&p.link1)?, model.link_index(&p.link2)?)))
            .collect()
    }

    /// The matrix as pretty-printed JSON (what [`Acm::load`] reads back).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Reads a JSON matrix (as [`Acm::to_json`] writes) or an SRDF file
    /// (by extension `.srdf`, or content starting with `<`), checking that
    /// every link exists in `model`.
    pub fn load(path: &Path, model: &Model) -> Result<Acm, LocatedError> {
        let source = located::read(path)?;
        let is_xml = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("srdf") || e.eq_ignore_ascii_case("xml"))
            || source.text().trim_start().starts_with('<');
        if is_xml {
            read_srdf(&source, model)
        } else {
            read_json(&source, model)
        }
    }
}

fn read_json(source: &Source, model: &Model) -> Result<Acm, LocatedError> {
    let acm: Acm = located::parse_as(source, located::Format::Json)?;
    for (i, p) in acm.disabled.iter().enumerate() {
        for name in [&p.link1, &p.link2] {
            if model.link_index(name).is_none() {
                let quoted = format!("\"{name}\"");
                let offset = nth_entry_offset(source.text(), i, &quoted);
                return Err(LocatedError::new(
                    Location::offset(source, offset),
                    format!("link '{name}' is not a link of robot '{}'", model.name),
                ));
            }
        }
    }
    Ok(acm)
}

/// Byte offset of `needle` at or after the start of the `entry`-th
/// `"link1"` key (the entry's first field), else its first occurrence.
fn nth_entry_offset(text: &str, entry: usize, needle: &str) -> usize {
    let start = text
        .match_indices("\"link1\"")
        .nth(entry)
        .map_or(0, |(i, _)| i);
    text[start..]
        .find(needle)
        .map(|i| start + i)
        .or_else(|| text.find(needle))
        .unwrap_or(0)
}

fn read_srdf(source: &Source, model: &Model) -> Result<Acm, LocatedError> {
    let doc = roxmltree::Document::parse(source.text()).map_err(|e| {
        let p = e.pos();
        LocatedError::at_line(
            source,
            p.row as usize,
            p.col as usize,
            format!("not valid XML: {e}"),
        )
    })?;
    let mut disabled = Vec::new();
    for node in doc
        .descendants()
        .filter(|n| n.has_tag_name("disable_collisions"))
    {
        let mut links = [String::new(), String::new()];
        for (slot, attr) in links.iter_mut().zip(["link1", "link2"]) {
            let Some(a) = node.attribute_node(attr) else {
                return Err(LocatedError::new(
                    Location::offset(source, node.range().start),
                    format!("<disable_collisions> has no {attr} attribute"),
                ));
            };
            if model.link_index(a.value()).is_none() {
                return Err(LocatedError::new(
                    Location::offset(source, a.range_value().start),
                    format!(
                        "link '{}' is not a link of robot '{}'",
                        a.value(),
                        model.name
                    ),
                ));
            }
            *slot = a.value().to_string();
        }
        let reason = match node.attribute("reason").map(str::to_ascii_lowercase) {
            Some(r) if r == "adjacent" => Reason::Adjacent,
            Some(r) if r == "always" => Reason::Always,
            Some(r) if r == "never" => Reason::Never,
            Some(r) if r == "default" => Reason::Default,
            _ => Reason::User,
        };
        let [link1, link2] = links;
        disabled.push(DisabledPair {
            link1,
            link2,
            reason,
        });
    }
    Ok(Acm {
        robot: doc
            .root_element()
            .attribute("name")
            .unwrap_or(&model.name)
            .to_string(),
        samples: 0,
        seed: 0,
        disabled,
    })
}
