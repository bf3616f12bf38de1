//! What a change does to the robot: the tip pose of chosen chains, the
//! joint ranges on them, the workspace (opt-in), the mass and centre of
//! mass of the whole robot and its gravity torques, over the same seeded
//! random configurations in both files.
//!
//! **The same q in both files.** The independent coordinates of the two
//! models are paired through the joint matching (a renamed joint is the
//! same coordinate). A pair is drawn uniformly in the range both files
//! allow (the intersection of the two sampling ranges; the change of range
//! itself is reported apart). A coordinate that exists in one file only (a
//! joint added, removed, made fixed or a mimic follower, or one that
//! changed between angular and linear) is held at its neutral value, 0
//! clamped into its range, so that the displacement measures the shared
//! configuration; such a chain is flagged, since no threshold can bound a
//! change of the robot's coordinates.
//!
//! Sample `i` draws from `Rng::stream(seed, i)` alone and maxima keep the
//! lowest sample index on ties, so every number is the same at any thread
//! count.

use nalgebra::Vector3;
use rayon::prelude::*;

use super::matching::Matching;
use super::side::Side;
use crate::dynamics::{Dynamics, DynamicsData, DynamicsError, DynamicsOptions};
use crate::kinematics::{self, Chain, ChainError, TreeData, default_tip};
use crate::model::{Coordinate, JointType, Model};
use crate::rng::Rng;
use crate::workspace::{self, WorkspaceError};

/// Which chains to measure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Chains {
    /// The default chain (root to the end of the longest chain) of the old
    /// file, found in the new one; else the new file's, found in the old.
    Default,
    /// `--base` and `--tip` (names from either file; the other default).
    Given {
        /// `--base`; None: the default base.
        base: Option<String>,
        /// `--tip`; None: the default tip.
        tip: Option<String>,
    },
    /// Root to every leaf found in both files.
    AllLeaves,
}

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Random configurations compared.
    pub samples: u64,
    /// Seed of the random streams.
    pub seed: u64,
    /// Which chains to measure.
    pub chains: Chains,
    /// Workspace hull and reach of each chain, before and after.
    pub workspace: Option<workspace::Options>,
    /// Gravity in each root link frame, m/s².
    pub gravity: Vector3<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            samples: 10_000,
            seed: 0,
            chains: Chains::Default,
            workspace: None,
            gravity: Vector3::from(crate::dynamics::DEFAULT_GRAVITY),
        }
    }
}

/// Why the impact could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum ImpactError {
    /// `samples` is 0.
    #[error("the sample count must be at least 1")]
    NoSamples,
    /// A `--base`/`--tip` link (named) is in neither file.
    #[error("no link named '{0}' in either file")]
    UnknownLink(String),
    /// A chain end is in one file only.
    #[error(
        "link '{name}' is only in the {which} file: a chain must exist in both (give --base/--tip)"
    )]
    OneSided {
        /// The link's name.
        name: String,
        /// The file that has it: "old" or "new".
        which: &'static str,
    },
    /// A chain cannot be formed in one file.
    #[error("{which} file: {error}")]
    Chain {
        /// The file: "old" or "new".
        which: &'static str,
        /// Why.
        #[source]
        error: ChainError,
    },
    /// Neither file's default chain exists in the other.
    #[error(
        "no chain is in both files: the default tips ({old_tip} in the old file, {new_tip} in the new) are each missing from the other (give --base/--tip)"
    )]
    NoCommonChain {
        /// The old file's default tip link.
        old_tip: String,
        /// The new file's default tip link.
        new_tip: String,
    },
    /// The gravity torques could not be set up.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// A chain's workspace could not be computed.
    #[error("workspace of {chain}: {error}")]
    Workspace {
        /// The chain, `base -> tip`.
        chain: String,
        /// Why.
        #[source]
        error: WorkspaceError,
    },
}

/// How one coordinate is set in the samples.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanCoordinate {
    /// Independent coordinate index in the old and new model.
    pub old: Option<usize>,
    /// Independent coordinate index in the new model (None: not in it).
    pub new: Option<usize>,
    /// The joint's name in the old file (None: not in it).
    pub old_joint: Option<String>,
    /// The joint's name in the new file (None: not in it).
    pub new_joint: Option<String>,
    /// "rad" or "m".
    pub unit: &'static str,
    /// Drawn uniformly in `[lower, upper]`; held at `lower` when `held`.
    pub lower: f64,
    /// Upper end of the drawn range, `unit`.
    pub upper: f64,
    /// Whether the coordinate is held rather than drawn.
    pub held: bool,
}

impl PlanCoordinate {
    /// The name to show: the new joint's, else the old one's.
    pub fn name(&self) -> &str {
        self.new_joint
            .as_deref()
            .or(self.old_joint.as_deref())
            .unwrap_or("")
    }

    /// 0 clamped into the range: the value a held coordinate keeps. An
    /// empty range (lower above upper, a lint finding) holds `lower`.
    pub fn neutral(&self) -> f64 {
        if self.lower <= self.upper {
            0.0f64.clamp(self.lower, self.upper)
        } else {
            self.lower
        }
    }
}

/// The largest value of something over the samples, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Largest {
    /// The value, in the unit of what is measured.
    pub value: f64,
    /// Index of the sample (`Rng::stream(seed, sample)`).
    pub sample: u64,
}

impl Largest {
    const NONE: Largest = Largest {
        value: f64::NEG_INFINITY,
        sample: u64::MAX,
    };

    #[inline]
    fn add(&mut self, value: f64, sample: u64) {
        if value > self.value || (value == self.value && sample < self.sample) {
            *self = Largest { value, sample };
        }
    }

    fn merge(&mut self, o: &Largest) {
        self.add(o.value, o.sample);
    }
}

/// A joint's range as one file has it.
#[derive(Debug, Clone, PartialEq)]
pub struct JointRange {
    /// The joint's name.
    pub joint: String,
    /// The joint's type.
    pub joint_type: JointType,
    /// rad or m (`unit`); continuous joints: [-pi, pi].
    pub lower: f64,
    /// rad or m (`unit`).
    pub upper: f64,
    /// "rad" or "m".
    pub unit: &'static str,
}

/// A moving joint of a chain whose range or type differs (None: not a
/// moving joint of that file's chain).
#[derive(Debug, Clone, PartialEq)]
pub struct RangeChange {
    /// The range in the old file.
    pub old: Option<JointRange>,
    /// The range in the new file.
    pub new: Option<JointRange>,
}

/// Workspace hull and reach of one chain in both files.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceChange {
    /// Configurations sampled per file.
    pub samples: u64,
    /// Convex hull volume of the old chain's tip positions, m³.
    pub old_hull_volume_m3: f64,
    /// Convex hull volume of the new chain's tip positions, m³.
    pub new_hull_volume_m3: f64,
    /// Largest distance of the tip from the base origin, m.
    pub old_max_reach_m: f64,
    /// The same in the new file, m.
    pub new_max_reach_m: f64,
}

/// The impact on one base -> tip chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainImpact {
    /// Base link name in the old file.
    pub old_base: String,
    /// Tip link name in the old file.
    pub old_tip: String,
    /// Base link name in the new file.
    pub new_base: String,
    /// Tip link name in the new file.
    pub new_tip: String,
    /// Plan coordinates (indices into [`Impact::coordinates`]) that move
    /// either chain.
    pub coordinates: Vec<usize>,
    /// Chain coordinates of one file with no partner on the other chain.
    pub only_old: Vec<String>,
    /// The same for the new file.
    pub only_new: Vec<String>,
    /// Largest distance between the old and new tip origins (base frame), m.
    pub displacement: Largest,
    /// Largest angle between the old and new tip frames, rad.
    pub rotation: Largest,
    /// Moving joints of the chain whose range or type differs.
    pub ranges: Vec<RangeChange>,
    /// Workspace before and after; None unless asked for.
    pub workspace: Option<WorkspaceChange>,
}

impl ChainImpact {
    /// Whether the two chains are moved by the same coordinates.
    pub fn same_coordinates(&self) -> bool {
        self.only_old.is_empty() && self.only_new.is_empty()
    }
}

/// Gravity torques of one coordinate in both files.
#[derive(Debug, Clone, PartialEq)]
pub struct GravityChange {
    /// Index into [`Impact::coordinates`].
    pub coordinate: usize,
    /// "N·m" or "N".
    pub unit: &'static str,
    /// Largest |g_new - g_old| (shared coordinates only).
    pub change: Option<Largest>,
    /// Largest |g| in each file (None: not a coordinate of that file).
    pub old_peak: Option<f64>,
    /// Largest |g| in the new file, `unit` (None: not a coordinate of it).
    pub new_peak: Option<f64>,
    /// Effort limits (None: no positive limit).
    pub old_effort: Option<f64>,
    /// The new file's effort limit, `unit` (None: no positive limit).
    pub new_effort: Option<f64>,
}

impl GravityChange {
    /// The largest change as a fraction of the effort limit (the new one,
    /// else the old).
    pub fn change_of_effort(&self) -> Option<f64> {
        let effort = self.new_effort.or(self.old_effort)?;
        Some(self.change?.value / effort)
    }
}

/// Mass, centre of mass and gravity torques of the whole robot.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotImpact {
    /// Total mass of the old robot, kg.
    pub old_mass_kg: f64,
    /// Total mass of the new robot, kg.
    pub new_mass_kg: f64,
    /// Centre of mass at the neutral configuration, in each root link frame, m.
    pub old_com_m: Vector3<f64>,
    /// The same for the new robot, new root link frame, m.
    pub new_com_m: Vector3<f64>,
    /// Whether the old root link is the new root (so the two frames agree).
    pub same_root: bool,
    /// Gravity torques per plan coordinate.
    pub gravity: Vec<GravityChange>,
}

/// Everything [`analyse`] measures.
#[derive(Debug, Clone, PartialEq)]
pub struct Impact {
    /// Random configurations compared.
    pub samples: u64,
    /// Seed of the random streams.
    pub seed: u64,
    /// The coordinates of both files, paired where they match.
    pub coordinates: Vec<PlanCoordinate>,
    /// One entry per measured chain.
    pub chains: Vec<ChainImpact>,
    /// Whole-robot mass and gravity changes.
    pub robot: RobotImpact,
    /// Chains that could not be measured, and why (a gate fails on them).
    pub unmeasured: Vec<String>,
    /// How coordinates were paired or held, leaves not compared.
    pub notes: Vec<String>,
}

impl Impact {
    /// Values of every plan coordinate at `sample` (drawn or held).
    pub fn configuration(&self, sample: u64) -> Vec<f64> {
        let mut rng = Rng::stream(self.seed, sample);
        self.coordinates
            .iter()
            .map(|c| {
                if c.held {
                    c.neutral()
                } else {
                    rng.uniform(c.lower, c.upper)
                }
            })
            .collect()
    }

    /// The configuration of sample `sample` as (joint, value, unit) over the
    /// plan coordinates `which`.
    pub fn named_configuration(
        &self,
        sample: u64,
        which: &[usize],
    ) -> Vec<(String, f64, &'static str)> {
        let q = self.configuration(sample);
        which
            .iter()
            .map(|&k| {
                let c = &self.coordinates[k];
                (c.name().to_string(), q[k], c.unit)
            })
            .collect()
    }

    /// Largest tip displacement over all chains, m.
    pub fn max_displacement_m(&self) -> f64 {
        self.chains
            .iter()
            .map(|c| c.displacement.value)
            .fold(0.0, f64::max)
    }

    /// Largest tip rotation over all chains, rad.
    pub fn max_rotation_rad(&self) -> f64 {
        self.chains
            .iter()
            .map(|c| c.rotation.value)
            .fold(0.0, f64::max)
    }
}

/// Pairs the independent coordinates of both models.
fn plan(
    old: &Model,
    new: &Model,
    matching: &Matching,
    notes: &mut Vec<String>,
) -> Vec<PlanCoordinate> {
    let mut out = Vec::new();
    let mut new_used = vec![false; new.nq()];
    for (ko, &jo) in old.coordinates.iter().enumerate() {
        let a = &old.joints[jo];
        let partner =
            matching.joints.old_to_new[jo].and_then(|jn| match new.joints[jn].coordinate {
                Coordinate::Independent(kn)
                    if new.joints[jn].joint_type.is_angular() == a.joint_type.is_angular() =>
                {
                    Some((kn, jn))
                }
                _ => None,
            });
        let (lo, hi) = a.sampling_range();
        match partner {
            Some((kn, jn)) => {
                new_used[kn] = true;
                let b = &new.joints[jn];
                let (nlo, nhi) = b.sampling_range();
                let (mut lower, mut upper) = (lo.max(nlo), hi.min(nhi));
                if lower > upper {
                    notes.push(format!(
                        "joint '{}': the old range [{lo}, {hi}] and the new [{nlo}, {nhi}] {} do not overlap; sampled in the new range",
                        b.name,
                        b.joint_type.units().position
                    ));
                    (lower, upper) = (nlo, nhi);
                }
                out.push(PlanCoordinate {
                    old: Some(ko),
                    new: Some(kn),
                    old_joint: Some(a.name.clone()),
                    new_joint: Some(b.name.clone()),
                    unit: b.joint_type.units().position,
                    lower,
                    upper,
                    held: false,
                });
            }
            None => out.push(PlanCoordinate {
                old: Some(ko),
                new: None,
                old_joint: Some(a.name.clone()),
                new_joint: None,
                unit: a.joint_type.units().position,
                lower: lo,
                upper: hi,
                held: true,
            }),
        }
    }
    for (kn, &jn) in new.coordinates.iter().enumerate() {
        if new_used[kn] {
            continue;
        }
        let b = &new.joints[jn];
        let (lower, upper) = b.sampling_range();
        out.push(PlanCoordinate {
            old: None,
            new: Some(kn),
            old_joint: None,
            new_joint: Some(b.name.clone()),
            unit: b.joint_type.units().position,
            lower,
            upper,
            held: true,
        });
    }
    for c in out.iter().filter(|c| c.held) {
        let which = if c.old.is_some() { "old" } else { "new" };
        notes.push(format!(
            "joint '{}' is an independent coordinate of the {which} file only: held at {} {} in every sample",
            c.name(),
            c.neutral(),
            c.unit
        ));
    }
    out
}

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
type LinkPair = (usize, usize);

/// The chains to measure as (base, tip) link pairs. Chains that cannot be
/// measured are said in `unmeasured`; only links the user named and that
/// are missing are errors.
fn chain_ends(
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
struct ChainPair {
    old: Chain,
    new: Chain,
}

/// Per-thread buffers.
struct Worker {
    q_old: Vec<f64>,
    q_new: Vec<f64>,
    chain_q: Vec<(Vec<f64>, Vec<f64>)>,
    dyn_old: DynamicsData,
    dyn_new: DynamicsData,
}

/// Maxima over a range of samples.
#[derive(Clone)]
struct Acc {
    displacement: Vec<Largest>,
    rotation: Vec<Largest>,
    gravity: Vec<Largest>,
    old_peak: Vec<f64>,
    new_peak: Vec<f64>,
}

impl Acc {
    fn new(chains: usize, coordinates: usize, nq_old: usize, nq_new: usize) -> Self {
        Self {
            displacement: vec![Largest::NONE; chains],
            rotation: vec![Largest::NONE; chains],
            gravity: vec![Largest::NONE; coordinates],
            old_peak: vec![0.0; nq_old],
            new_peak: vec![0.0; nq_new],
        }
    }

    fn merge(&mut self, o: &Acc) {
        for (a, b) in self.displacement.iter_mut().zip(&o.displacement) {
            a.merge(b);
        }
        for (a, b) in self.rotation.iter_mut().zip(&o.rotation) {
            a.merge(b);
        }
        for (a, b) in self.gravity.iter_mut().zip(&o.gravity) {
            a.merge(b);
        }
        for (a, b) in self.old_peak.iter_mut().zip(&o.old_peak) {
            *a = a.max(*b);
        }
        for (a, b) in self.new_peak.iter_mut().zip(&o.new_peak) {
            *a = a.max(*b);
        }
    }
}

/// Centre of mass of the root's tree in the root frame (after FK), m.
fn centre_of_mass(model: &Model, tree: &TreeData) -> Vector3<f64> {
    let mut mass = 0.0;
    let mut moment = Vector3::zeros();
    for (body, world_from_body) in model.bodies.iter().zip(&tree.world_from_body) {
        mass += body.mass;
        moment += (world_from_body * nalgebra::Point3::from(body.com)).coords * body.mass;
    }
    if mass > 0.0 {
        moment / mass
    } else {
        Vector3::zeros()
    }
}

/// Samples per rayon task.
const CHUNK: u64 = 256;

/// Measures the impact of the change from `old` to `new`.
pub fn analyse(
    old: &Side,
    new: &Side,
    matching: &Matching,
    options: &Options,
) -> Result<Impact, ImpactError> {
    if options.samples == 0 {
        return Err(ImpactError::NoSamples);
    }
    let (om, nm) = (&old.model, &new.model);
    let mut notes = Vec::new();
    let coordinates = plan(om, nm, matching, &mut notes);
    let mut unmeasured = Vec::new();
    let ends = chain_ends(
        om,
        nm,
        matching,
        &options.chains,
        &mut notes,
        &mut unmeasured,
    )?;
    let given = matches!(options.chains, Chains::Given { .. });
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
    let dyn_options = DynamicsOptions {
        gravity: options.gravity,
        payload: None,
    };
    let dyn_old = Dynamics::new(om, &dyn_options)?;
    let dyn_new = Dynamics::new(nm, &dyn_options)?;
    let same_root = matching.links.old_to_new[om.root_link] == Some(nm.root_link);

    let mut q_old_held = vec![0.0; om.nq()];
    let mut q_new_held = vec![0.0; nm.nq()];
    for c in &coordinates {
        let v = c.neutral();
        if let Some(k) = c.old {
            q_old_held[k] = v;
        }
        if let Some(k) = c.new {
            q_new_held[k] = v;
        }
    }
    let drawn: Vec<&PlanCoordinate> = coordinates.iter().filter(|c| !c.held).collect();
    let shared: Vec<(usize, usize, usize)> = coordinates
        .iter()
        .enumerate()
        .filter_map(|(i, c)| Some((i, c.old?, c.new?)))
        .collect();

    let chunks = options.samples.div_ceil(CHUNK);
    let accs: Vec<Acc> = (0..chunks)
        .into_par_iter()
        .map_init(
            || Worker {
                q_old: q_old_held.clone(),
                q_new: q_new_held.clone(),
                chain_q: pairs
                    .iter()
                    .map(|p| (vec![0.0; p.old.dof()], vec![0.0; p.new.dof()]))
                    .collect(),
                dyn_old: DynamicsData::new(&dyn_old),
                dyn_new: DynamicsData::new(&dyn_new),
            },
            |w, chunk| {
                let mut acc = Acc::new(pairs.len(), coordinates.len(), om.nq(), nm.nq());
                let start = chunk * CHUNK;
                for sample in start..(start + CHUNK).min(options.samples) {
                    let mut rng = Rng::stream(options.seed, sample);
                    for c in &drawn {
                        let v = rng.uniform(c.lower, c.upper);
                        if let Some(k) = c.old {
                            w.q_old[k] = v;
                        }
                        if let Some(k) = c.new {
                            w.q_new[k] = v;
                        }
                    }
                    for (i, p) in pairs.iter().enumerate() {
                        let (qo, qn) = &mut w.chain_q[i];
                        for (v, &k) in qo.iter_mut().zip(&p.old.coordinates) {
                            *v = w.q_old[k];
                        }
                        for (v, &k) in qn.iter_mut().zip(&p.new.coordinates) {
                            *v = w.q_new[k];
                        }
                        let a = p.old.forward(qo);
                        let b = p.new.forward(qn);
                        acc.displacement[i]
                            .add((b.translation.vector - a.translation.vector).norm(), sample);
                        acc.rotation[i].add(super::changes::rotation_between(&a, &b), sample);
                    }
                    let g_old = dyn_old.gravity(&mut w.dyn_old, &w.q_old);
                    for (peak, g) in acc.old_peak.iter_mut().zip(g_old) {
                        *peak = peak.max(g.abs());
                    }
                    let g_new = dyn_new.gravity(&mut w.dyn_new, &w.q_new);
                    for (peak, g) in acc.new_peak.iter_mut().zip(g_new) {
                        *peak = peak.max(g.abs());
                    }
                    for &(i, ko, kn) in &shared {
                        let change = (w.dyn_new.tau_reduced[kn] - w.dyn_old.tau_reduced[ko]).abs();
                        acc.gravity[i].add(change, sample);
                    }
                }
                acc
            },
        )
        .collect();
    let mut total = Acc::new(pairs.len(), coordinates.len(), om.nq(), nm.nq());
    for a in &accs {
        total.merge(a);
    }

    // The neutral configuration for the centres of mass.
    let neutral = |held: &[f64], side_old: bool| {
        let mut q = held.to_vec();
        for c in &coordinates {
            let k = if side_old { c.old } else { c.new };
            if let Some(k) = k {
                q[k] = c.neutral();
            }
        }
        q
    };
    let com_at = |model: &Model, q: &[f64]| {
        let mut tree = TreeData::new(model);
        kinematics::forward_kinematics(model, &mut tree, q);
        centre_of_mass(model, &tree)
    };

    let mut chains = Vec::with_capacity(pairs.len());
    for (i, p) in pairs.iter().enumerate() {
        chains.push(chain_impact(
            old,
            new,
            matching,
            &coordinates,
            p,
            &total,
            i,
            options,
        )?);
    }
    let effort = |model: &Model, j: usize| model.joints[j].usable_effort();
    let gravity = coordinates
        .iter()
        .enumerate()
        .map(|(i, c)| GravityChange {
            coordinate: i,
            unit: if c.unit == "m" { "N" } else { "N·m" },
            change: (c.old.is_some() && c.new.is_some()).then_some(total.gravity[i]),
            old_peak: c.old.map(|k| total.old_peak[k]),
            new_peak: c.new.map(|k| total.new_peak[k]),
            old_effort: c.old.and_then(|k| effort(om, om.coordinates[k])),
            new_effort: c.new.and_then(|k| effort(nm, nm.coordinates[k])),
        })
        .collect();
    if !same_root {
        notes.push(format!(
            "the root link differs ('{}' in the old file, '{}' in the new): the centres of mass are in different frames and are not compared",
            om.links[om.root_link].name, nm.links[nm.root_link].name
        ));
    }
    let robot = RobotImpact {
        old_mass_kg: om.total_mass(),
        new_mass_kg: nm.total_mass(),
        old_com_m: com_at(om, &neutral(&q_old_held, true)),
        new_com_m: com_at(nm, &neutral(&q_new_held, false)),
        same_root,
        gravity,
    };
    Ok(Impact {
        samples: options.samples,
        seed: options.seed,
        coordinates,
        chains,
        robot,
        unmeasured,
        notes,
    })
}

#[allow(clippy::too_many_arguments)]
fn chain_impact(
    old: &Side,
    new: &Side,
    matching: &Matching,
    coordinates: &[PlanCoordinate],
    p: &ChainPair,
    total: &Acc,
    i: usize,
    options: &Options,
) -> Result<ChainImpact, ImpactError> {
    let (om, nm) = (&old.model, &new.model);
    // Plan coordinates moving either chain.
    let in_old: Vec<usize> = p.old.coordinates.clone();
    let in_new: Vec<usize> = p.new.coordinates.clone();
    let mut which: Vec<usize> = coordinates
        .iter()
        .enumerate()
        .filter(|(_, c)| {
            c.old.is_some_and(|k| in_old.contains(&k)) || c.new.is_some_and(|k| in_new.contains(&k))
        })
        .map(|(i, _)| i)
        .collect();
    which.sort_unstable();
    let only_old = coordinates
        .iter()
        .filter(|c| {
            c.old.is_some_and(|k| in_old.contains(&k))
                && !c.new.is_some_and(|k| in_new.contains(&k))
        })
        .map(|c| c.old_joint.clone().unwrap_or_default())
        .collect();
    let only_new = coordinates
        .iter()
        .filter(|c| {
            c.new.is_some_and(|k| in_new.contains(&k))
                && !c.old.is_some_and(|k| in_old.contains(&k))
        })
        .map(|c| c.new_joint.clone().unwrap_or_default())
        .collect();

    // Ranges of the moving joints on either path.
    let range = |model: &Model, j: usize| {
        let joint = &model.joints[j];
        let (lower, upper) = joint.range();
        JointRange {
            joint: joint.name.clone(),
            joint_type: joint.joint_type,
            lower,
            upper,
            unit: joint.joint_type.units().position,
        }
    };
    let moving = |model: &Model, chain: &Chain| -> Vec<usize> {
        chain
            .path_joints
            .iter()
            .copied()
            .filter(|&j| model.joints[j].joint_type.is_moving())
            .collect()
    };
    let (old_moving, new_moving) = (moving(om, &p.old), moving(nm, &p.new));
    let mut ranges = Vec::new();
    for &jo in &old_moving {
        let partner = matching.joints.old_to_new[jo].filter(|jn| new_moving.contains(jn));
        let a = range(om, jo);
        let b = partner.map(|jn| range(nm, jn));
        let differs = match &b {
            Some(b) => a.joint_type != b.joint_type || a.lower != b.lower || a.upper != b.upper,
            None => true,
        };
        if differs {
            ranges.push(RangeChange {
                old: Some(a),
                new: b,
            });
        }
    }
    for &jn in &new_moving {
        let partner = matching.joints.new_to_old[jn].filter(|jo| old_moving.contains(jo));
        if partner.is_none() {
            ranges.push(RangeChange {
                old: None,
                new: Some(range(nm, jn)),
            });
        }
    }

    let name = |model: &Model, l: usize| model.links[l].name.clone();
    let workspace = match &options.workspace {
        // A chain without moving joints has a single pose, no workspace.
        Some(_) if p.old.dof() == 0 || p.new.dof() == 0 => None,
        None => None,
        Some(wopts) => {
            let label = format!(
                "{} -> {}",
                name(nm, p.new.base_link),
                name(nm, p.new.tip_link)
            );
            let run = |chain: &Chain| {
                workspace::analyse(chain, wopts, &mut workspace::Silent).map_err(|error| {
                    ImpactError::Workspace {
                        chain: label.clone(),
                        error,
                    }
                })
            };
            let a = run(&p.old)?;
            let b = run(&p.new)?;
            Some(WorkspaceChange {
                samples: wopts.samples,
                old_hull_volume_m3: a.hull.volume_m3,
                new_hull_volume_m3: b.hull.volume_m3,
                old_max_reach_m: a.reach.max_from_base_m,
                new_max_reach_m: b.reach.max_from_base_m,
            })
        }
    };
    Ok(ChainImpact {
        old_base: name(om, p.old.base_link),
        old_tip: name(om, p.old.tip_link),
        new_base: name(nm, p.new.base_link),
        new_tip: name(nm, p.new.tip_link),
        coordinates: which,
        only_old,
        only_new,
        displacement: total.displacement[i],
        rotation: total.rotation[i],
        ranges,
        workspace,
    })
}
