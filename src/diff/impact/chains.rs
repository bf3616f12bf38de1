//! Which base -> tip chains are measured: their ends as links of both files
//! (from `Chains`), then the kinematic chain of each in both models.

use super::{Chains, ImpactError};
use crate::diff::matching::Matching;
use crate::kinematics::{Chain, default_tip};
use crate::model::Model;

/// A link named in either file, as (old index, new index).
fn find_link(
    old: &Model,
    new: &Model,
    m: &Matching,
    name: &str,
) -> Result<(usize, usize), ImpactError> {
    if let Some(o) = old.link_index(name) {
        return m.links.old_to_new[o]
            .map(|n| (o, n))
            .ok_or(ImpactError::OneSided {
                name: name.to_string(),
                which: "old",
            });
    }
    if let Some(n) = new.link_index(name) {
        return m.links.new_to_old[n]
            .map(|o| (o, n))
            .ok_or(ImpactError::OneSided {
                name: name.to_string(),
                which: "new",
            });
    }
    Err(ImpactError::UnknownLink(name.to_string()))
}

/// A link as (old index, new index).
pub(super) type LinkPair = (usize, usize);

/// The chains to measure as (base, tip) link pairs. Chains that cannot be
/// measured are said in `unmeasured`; only links the user named and that
/// are missing are errors.
pub(super) fn ends(
    old: &Model,
    new: &Model,
    m: &Matching,
    chains: &Chains,
    notes: &mut Vec<String>,
    unmeasured: &mut Vec<String>,
) -> Result<Vec<(LinkPair, LinkPair)>, ImpactError> {
    let root = match m.links.old_to_new[old.root_link] {
        Some(n) => Some((old.root_link, n)),
        None => m.links.new_to_old[new.root_link].map(|o| (o, new.root_link)),
    };
    let no_root = || {
        format!(
            "no chain: the root link ('{}' in the old file, '{}' in the new) is in one file only (give --base)",
            old.links[old.root_link].name, new.links[new.root_link].name
        )
    };
    // The old file's default tip, else the new file's, else the end of the
    // longest chain (most moving joints, then most joints, then name) of
    // links both files have.
    let mut tip_below = |base: LinkPair| -> Option<LinkPair> {
        let old_tip = default_tip(old, base.0);
        if let Some(n) = m.links.old_to_new[old_tip] {
            return Some((old_tip, n));
        }
        let new_tip = default_tip(new, base.1);
        if let Some(o) = m.links.new_to_old[new_tip] {
            return Some((o, new_tip));
        }
        let mut best: Option<(usize, usize, usize)> = None;
        let mut stack = vec![(base.0, 0usize, 0usize)];
        while let Some((link, moving, depth)) = stack.pop() {
            if link != base.0 && m.links.old_to_new[link].is_some() {
                let better = best.is_none_or(|(bm, bd, bl)| {
                    (moving, depth) > (bm, bd)
                        || ((moving, depth) == (bm, bd)
                            && old.links[link].name < old.links[bl].name)
                });
                if better {
                    best = Some((moving, depth, link));
                }
            }
            for &j in &old.child_joints[link] {
                let step = usize::from(old.joints[j].joint_type.is_moving());
                stack.push((old.joints[j].child_link, moving + step, depth + 1));
            }
        }
        let (_, _, link) = best?;
        notes.push(format!(
            "the default tips ('{}' in the old file, '{}' in the new) are each in one file only: measuring the chain to '{}', the end of the longest chain in both",
            old.links[old_tip].name, new.links[new_tip].name, old.links[link].name
        ));
        m.links.old_to_new[link].map(|n| (link, n))
    };
    match chains {
        Chains::Default => {
            let Some(base) = root else {
                unmeasured.push(no_root());
                return Ok(Vec::new());
            };
            match tip_below(base) {
                Some(tip) => Ok(vec![(base, tip)]),
                None => {
                    unmeasured.push(format!(
                        "no chain: no link below '{}' is in both files",
                        old.links[base.0].name
                    ));
                    Ok(Vec::new())
                }
            }
        }
        Chains::Given { base, tip } => {
            let base = match base {
                Some(name) => find_link(old, new, m, name)?,
                None => root.ok_or_else(|| ImpactError::OneSided {
                    name: old.links[old.root_link].name.clone(),
                    which: "old",
                })?,
            };
            let tip = match tip {
                Some(name) => find_link(old, new, m, name)?,
                None => tip_below(base).ok_or_else(|| ImpactError::NoCommonChain {
                    old_tip: old.links[default_tip(old, base.0)].name.clone(),
                    new_tip: new.links[default_tip(new, base.1)].name.clone(),
                })?,
            };
            Ok(vec![(base, tip)])
        }
        Chains::AllLeaves => {
            let Some(base) = root else {
                unmeasured.push(no_root());
                return Ok(Vec::new());
            };
            let mut tips: Vec<LinkPair> = Vec::new();
            for leaf in old.leaves() {
                match m.links.old_to_new[leaf] {
                    Some(n) => tips.push((leaf, n)),
                    None => notes.push(format!(
                        "leaf '{}' is only in the old file: its chain is not compared",
                        old.links[leaf].name
                    )),
                }
            }
            for leaf in new.leaves() {
                match m.links.new_to_old[leaf] {
                    Some(o) if !tips.contains(&(o, leaf)) => tips.push((o, leaf)),
                    Some(_) => {}
                    None => notes.push(format!(
                        "leaf '{}' is only in the new file: its chain is not compared",
                        new.links[leaf].name
                    )),
                }
            }
            Ok(tips.into_iter().map(|t| (base, t)).collect())
        }
    }
}

/// One measured chain pair.
pub(super) struct ChainPair {
    /// The chain in the old model.
    pub(super) old: Chain,
    /// The same chain in the new model.
    pub(super) new: Chain,
}

/// The kinematic chains of `ends` in both models. A chain that cannot be
/// formed is an error when the user gave its ends (`Chains::Given`), else
/// said in `unmeasured` and skipped.
pub(super) fn pairs(
    om: &Model,
    nm: &Model,
    ends: Vec<(LinkPair, LinkPair)>,
    chains: &Chains,
    unmeasured: &mut Vec<String>,
) -> Result<Vec<ChainPair>, ImpactError> {
    let given = matches!(chains, Chains::Given { .. });
    let mut pairs = Vec::with_capacity(ends.len());
    for ((ob, nb), (ot, nt)) in ends {
        match (Chain::new(om, ob, ot), Chain::new(nm, nb, nt)) {
            (Ok(old), Ok(new)) => pairs.push(ChainPair { old, new }),
            (Err(error), _) if given => {
                return Err(ImpactError::Chain {
                    which: "old",
                    error,
                });
            }
            (_, Err(error)) if given => {
                return Err(ImpactError::Chain {
                    which: "new",
                    error,
                });
            }
            (Err(error), _) => unmeasured.push(format!(
                "chain {} -> {} of the old file: {error}",
                om.links[ob].name, om.links[ot].name
            )),
            (_, Err(error)) => unmeasured.push(format!(
                "chain {} -> {} of the new file: {error}",
                nm.links[nb].name, nm.links[nt].name
            )),
        }
    }
    Ok(pairs)
}
