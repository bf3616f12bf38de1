//! Which old link or joint is which new one: by name, then renames.
//!
//! A rename is found in two ways, repeated until nothing more is found:
//! - by place: a joint whose child link is matched is that link's parent
//!   joint in the other file (a link has one parent joint), and a link is
//!   matched when its parent joint (or all its child joints) are. Such a
//!   pair is the same element under another name even if values changed
//!   too; those changes are listed with the rename.
//! - by content: an unmatched link or joint whose values are all the same
//!   as exactly one unmatched element of the other file, with compatible
//!   neighbours (the same parent and child links through the matching, or
//!   ones that are themselves unmatched).
//!
//! Ambiguous candidates are left unmatched: they show as removed and added.
//!
//! Whether two elements' values are all the same is not decided here: the
//! caller passes that comparison in (`build`'s `same_content`), so this
//! module knows nothing of how values are compared.

use std::collections::HashMap;

use super::side::Side;

/// A one-to-one map between old and new indices.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Map {
    /// For each old index, its new index; None: removed.
    pub old_to_new: Vec<Option<usize>>,
    /// For each new index, its old index; None: added.
    pub new_to_old: Vec<Option<usize>>,
}

impl Map {
    fn by_name<'a>(
        old: impl Iterator<Item = &'a str>,
        new: impl Iterator<Item = &'a str> + Clone,
    ) -> Self {
        let new_index: HashMap<&str, usize> =
            new.clone().enumerate().map(|(i, n)| (n, i)).collect();
        let mut map = Self {
            old_to_new: Vec::new(),
            new_to_old: vec![None; new.count()],
        };
        for (i, name) in old.enumerate() {
            let n = new_index.get(name).copied();
            map.old_to_new.push(n);
            if let Some(n) = n {
                map.new_to_old[n] = Some(i);
            }
        }
        map
    }

    fn pair(&mut self, o: usize, n: usize) {
        self.old_to_new[o] = Some(n);
        self.new_to_old[n] = Some(o);
    }

    /// Whether old `o` and new `n` are the same element; `tentative` also
    /// accepts two elements that are both still unmatched.
    pub fn same(&self, o: usize, n: usize, tentative: bool) -> bool {
        self.old_to_new[o] == Some(n)
            || (tentative && self.old_to_new[o].is_none() && self.new_to_old[n].is_none())
    }
}

/// The link and joint correspondence of two files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Matching {
    /// Links, by index into [`crate::model::Model::links`].
    pub links: Map,
    /// Joints, by index into [`crate::model::Model::joints`].
    pub joints: Map,
}

/// Which element a content comparison is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Element {
    /// A `<link>`, by index into [`crate::model::Model::links`].
    Link,
    /// A `<joint>`, by index into [`crate::model::Model::joints`].
    Joint,
}

/// (old, new) index pairs.
type Pairs = Vec<(usize, usize)>;

/// Keeps the pairs whose old and new sides each appear once.
fn unique(pairs: Pairs) -> Pairs {
    let mut count_old: HashMap<usize, usize> = HashMap::new();
    let mut count_new: HashMap<usize, usize> = HashMap::new();
    for &(o, n) in &pairs {
        *count_old.entry(o).or_default() += 1;
        *count_new.entry(n).or_default() += 1;
    }
    pairs
        .into_iter()
        .filter(|(o, n)| count_old[o] == 1 && count_new[n] == 1)
        .collect()
}

/// Pairs found by place (see the module docs).
fn by_place(old: &Side, new: &Side, m: &Matching) -> (Pairs, Pairs) {
    let (om, nm) = (&old.model, &new.model);
    let mut joints = Vec::new();
    for (a, joint) in om.joints.iter().enumerate() {
        if m.joints.old_to_new[a].is_some() {
            continue;
        }
        if let Some(child) = m.links.old_to_new[joint.child_link]
            && let Some(b) = nm.parent_joint[child]
            && m.joints.new_to_old[b].is_none()
        {
            joints.push((a, b));
        }
    }
    let mut links = Vec::new();
    for x in 0..om.links.len() {
        if m.links.old_to_new[x].is_some() {
            continue;
        }
        let via_parent = om.parent_joint[x]
            .and_then(|ja| m.joints.old_to_new[ja])
            .map(|jb| nm.joints[jb].child_link);
        let mut via_children: Vec<usize> = om.child_joints[x]
            .iter()
            .filter_map(|&ja| m.joints.old_to_new[ja])
            .map(|jb| nm.joints[jb].parent_link)
            .collect();
        via_children.sort_unstable();
        via_children.dedup();
        let candidate = match (via_parent, via_children.as_slice()) {
            (Some(y), []) => Some(y),
            (Some(y), [z]) if *z == y => Some(y),
            (None, [z]) => Some(*z),
            _ => None,
        };
        if let Some(y) = candidate
            && m.links.new_to_old[y].is_none()
        {
            links.push((x, y));
        }
    }
    (unique(links), unique(joints))
}

/// Pairs found by content (see the module docs).
fn by_content(
    old: &Side,
    new: &Side,
    m: &Matching,
    same_content: &impl Fn(&Matching, Element, usize, usize) -> bool,
) -> (Pairs, Pairs) {
    let (om, nm) = (&old.model, &new.model);
    // Cheap keys first, so only plausible pairs are compared field by field.
    let link_key = |side: &Side, l: usize| {
        let link = &side.model.links[l];
        (
            link.inertial.map(|i| i.mass.to_bits()),
            link.visuals.len(),
            link.collisions.len(),
        )
    };
    let joint_key = |side: &Side, j: usize| {
        let joint = &side.model.joints[j];
        (
            joint.joint_type.as_str(),
            joint.parent_from_joint.translation.vector.map(f64::to_bits),
        )
    };
    let mut links = Vec::new();
    let new_links: Vec<usize> = (0..nm.links.len())
        .filter(|&y| m.links.new_to_old[y].is_none())
        .collect();
    for x in (0..om.links.len()).filter(|&x| m.links.old_to_new[x].is_none()) {
        let key = link_key(old, x);
        for &y in &new_links {
            let parents_fit = match (om.parent_joint[x], nm.parent_joint[y]) {
                (None, None) => true,
                (Some(a), Some(b)) => m.joints.same(a, b, true),
                _ => false,
            };
            if parents_fit && link_key(new, y) == key && same_content(m, Element::Link, x, y) {
                links.push((x, y));
            }
        }
    }
    let mut joints = Vec::new();
    let new_joints: Vec<usize> = (0..nm.joints.len())
        .filter(|&b| m.joints.new_to_old[b].is_none())
        .collect();
    for a in (0..om.joints.len()).filter(|&a| m.joints.old_to_new[a].is_none()) {
        let key = joint_key(old, a);
        for &b in &new_joints {
            if joint_key(new, b) == key && same_content(m, Element::Joint, a, b) {
                joints.push((a, b));
            }
        }
    }
    (unique(links), unique(joints))
}

/// Matches links and joints by name, then finds renames.
///
/// `same_content(m, element, o, n)`: whether old element `o` and new
/// element `n` have all the same values, their neighbours compared through
/// `m` (the matching so far, where two elements both still unmatched may be
/// the same one: [`Map::same`] with `tentative`).
pub(super) fn build(
    old: &Side,
    new: &Side,
    same_content: impl Fn(&Matching, Element, usize, usize) -> bool,
) -> Matching {
    let names = |side: &Side, links: bool| -> Vec<String> {
        if links {
            side.model.links.iter().map(|l| l.name.clone()).collect()
        } else {
            side.model.joints.iter().map(|j| j.name.clone()).collect()
        }
    };
    let (ol, nl, oj, nj) = (
        names(old, true),
        names(new, true),
        names(old, false),
        names(new, false),
    );
    let mut m = Matching {
        links: Map::by_name(ol.iter().map(String::as_str), nl.iter().map(String::as_str)),
        joints: Map::by_name(oj.iter().map(String::as_str), nj.iter().map(String::as_str)),
    };
    loop {
        let (mut links, mut joints) = by_place(old, new, &m);
        if links.is_empty() && joints.is_empty() {
            (links, joints) = by_content(old, new, &m, &same_content);
        }
        if links.is_empty() && joints.is_empty() {
            return m;
        }
        for (o, n) in links {
            m.links.pair(o, n);
        }
        for (o, n) in joints {
            m.joints.pair(o, n);
        }
    }
}
