//! The kinematic tree over link indices: which joint is each link's parent
//! and which joints hang from it, the choice of root, and the checks that
//! only the whole tree can make (a second parent, no root, several roots,
//! closed loops). Owns the tree's shape; not the bodies walked along it
//! ([`super::bodies`]).

use super::attr_span;
use crate::diagnostic::{Diagnostic, Rule};
use crate::model::{Document, Joint, Link};

/// Parent and child joints of each link, indexed by link.
pub(super) struct Tree {
    /// The joint whose child each link is; None for a root.
    pub(super) parent_joint: Vec<Option<usize>>,
    /// The joints whose parent each link is, in file order.
    pub(super) child_joints: Vec<Vec<usize>>,
}

impl Tree {
    /// A tree of `link_count` unconnected links.
    pub(super) fn new(link_count: usize) -> Self {
        Tree {
            parent_joint: vec![None; link_count],
            child_joints: vec![Vec::new(); link_count],
        }
    }

    /// Attaches joint `j` from link `parent` to link `child`, unless `child`
    /// already has a parent joint: then U008 `multiple-parents` at `j`'s
    /// `<child link>`, and `j` stays out of the tree.
    pub(super) fn attach(
        &mut self,
        doc: &Document,
        j: usize,
        parent: usize,
        child: usize,
        errors: &mut Vec<Diagnostic>,
    ) {
        let Some(previous) = self.parent_joint[child] else {
            self.parent_joint[child] = Some(j);
            self.child_joints[parent].push(j);
            return;
        };
        let e = doc.joint(j);
        let joints = &doc.robot.joints;
        errors.push(
            Diagnostic::new(
                Rule::MultipleParents,
                attr_span(e.child("child"), "link", e.name_range()),
                format!(
                    "link '{}' is the child of joint '{}' and of joint '{}'",
                    joints[j].child.link, joints[previous].name, joints[j].name
                ),
            )
            .with_help("a URDF is a tree: every link has at most one parent joint (closed loops cannot be expressed)"),
        );
    }

    /// The links below link `l`'s child joints.
    fn child_links<'a>(
        &'a self,
        joints: &'a [Joint],
        l: usize,
    ) -> impl Iterator<Item = usize> + 'a {
        self.child_joints[l].iter().map(|&j| joints[j].child_link)
    }

    /// The number of links in the subtree at `root`, `root` included.
    fn subtree_size(&self, joints: &[Joint], root: usize) -> usize {
        let mut n = 0;
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            n += 1;
            stack.extend(self.child_links(joints, l));
        }
        n
    }
}

/// What [`choose_root`] found.
pub(super) struct Rooted {
    /// The root of the model: the largest tree's.
    pub(super) root_link: usize,
    /// Every link without a parent joint, ascending.
    pub(super) roots: Vec<usize>,
}

/// The root link: the largest tree wins, ties to the earlier declaration.
/// None, with U008 `multiple-parents` at the first joint, when every link
/// has a parent (a closed loop); otherwise a note U007 `multiple-roots` for
/// each other root, in link order.
pub(super) fn choose_root(
    doc: &Document,
    links: &[Link],
    joints: &[Joint],
    tree: &Tree,
    errors: &mut Vec<Diagnostic>,
    notes: &mut Vec<Diagnostic>,
) -> Option<Rooted> {
    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| tree.parent_joint[l].is_none())
        .collect();
    let Some(&root_link) = roots
        .iter()
        .max_by_key(|&&r| (tree.subtree_size(joints, r), std::cmp::Reverse(r)))
    else {
        errors.push(
            Diagnostic::new(
                Rule::MultipleParents,
                joints.first().map_or(doc.root().name_range(), |j| j.span.clone()),
                "every link has a parent joint: the joints form a closed loop and there is no root link",
            )
            .with_help("a URDF is a tree; remove the joint that closes the loop"),
        );
        return None;
    };
    report_other_roots(doc, links, &roots, root_link, notes);
    Some(Rooted { root_link, roots })
}

/// The note U007 `multiple-roots` at each root but `root_link`.
fn report_other_roots(
    doc: &Document,
    links: &[Link],
    roots: &[usize],
    root_link: usize,
    notes: &mut Vec<Diagnostic>,
) {
    if roots.len() <= 1 {
        return;
    }
    let others: Vec<&str> = roots
        .iter()
        .filter(|&&r| r != root_link)
        .map(|&r| links[r].name.as_str())
        .collect();
    for &r in roots.iter().filter(|&&r| r != root_link) {
        notes.push(
            Diagnostic::new(
                Rule::MultipleRoots,
                attr_span(Some(doc.link(r)), "name", links[r].span.clone()),
                format!(
                    "link '{}' is not connected to the tree rooted at '{}'",
                    links[r].name, links[root_link].name
                ),
            )
            .with_help(format!(
                "connect it with a joint; the model uses root '{}' and ignores {}",
                links[root_link].name,
                others.join(", ")
            )),
        );
    }
}

/// U008 `multiple-parents` once per closed loop of joints connected to no
/// root, with the links hanging from it (links below another root are the
/// multiple-roots note's), at the parent joint of its first link in link
/// order.
pub(super) fn report_closed_loops(
    joints: &[Joint],
    tree: &Tree,
    roots: &[usize],
    errors: &mut Vec<Diagnostic>,
) {
    let link_count = tree.parent_joint.len();
    let mut below_a_root = vec![false; link_count];
    let mut stack = roots.to_vec();
    while let Some(l) = stack.pop() {
        below_a_root[l] = true;
        stack.extend(tree.child_links(joints, l));
    }
    let mut reported = vec![false; link_count];
    for l in 0..link_count {
        if below_a_root[l] || reported[l] {
            continue;
        }
        let Some(j) = tree.parent_joint[l] else {
            continue;
        };
        // Mark the whole loop, so it is reported once.
        let mut k = l;
        while !reported[k] {
            reported[k] = true;
            match tree.parent_joint[k] {
                Some(pj) => k = joints[pj].parent_link,
                None => break,
            }
        }
        errors.push(
            Diagnostic::new(
                Rule::MultipleParents,
                joints[j].span.clone(),
                format!(
                    "joint '{}' is part of a closed loop of joints connected to no root link",
                    joints[j].name
                ),
            )
            .with_help("a URDF is a tree; remove the joint that closes the loop"),
        );
    }
}
