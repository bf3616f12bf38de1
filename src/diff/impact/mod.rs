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
//!
//! This file owns the options, the error and the result ([`Impact`]), and
//! runs the steps in order: `coordinates` (what is drawn or held), `chains`
//! (which chains are measured), `sampling` (the seeded loop and its maxima),
//! then `chain_impact` and `robot` (the results per chain and for the whole
//! robot). It does not pair elements (that is [`super::matching`]'s) or
//! list changed fields (that is [`super::changes`]').

mod chain_impact;
mod chains;
mod coordinates;
mod robot;
mod sampling;

use nalgebra::Vector3;

pub use chain_impact::{ChainImpact, JointRange, RangeChange, WorkspaceChange};
pub use coordinates::PlanCoordinate;
pub use robot::{GravityChange, RobotImpact};
pub use sampling::Largest;

use super::matching::Matching;
use super::side::Side;
use crate::dynamics::{Dynamics, DynamicsError, DynamicsOptions};
use crate::kinematics::ChainError;
use crate::rng::Rng;
use crate::workspace::{self, WorkspaceError};

/// Which chains to measure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Chains {
    /// The default chain (root to the tool frame, `default_tip`) of the old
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

    /// Largest tip displacement over the measured chains, m; None when no
    /// chain was measured.
    pub fn max_displacement_m(&self) -> Option<f64> {
        self.chains
            .iter()
            .map(|c| c.displacement.value)
            .reduce(f64::max)
    }

    /// Largest tip rotation over the measured chains, rad; None when no
    /// chain was measured.
    pub fn max_rotation_rad(&self) -> Option<f64> {
        self.chains
            .iter()
            .map(|c| c.rotation.value)
            .reduce(f64::max)
    }
}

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
    let coordinates = coordinates::plan(om, nm, matching, &mut notes);
    let mut unmeasured = Vec::new();
    let ends = chains::ends(
        om,
        nm,
        matching,
        &options.chains,
        &mut notes,
        &mut unmeasured,
    )?;
    let pairs = chains::pairs(om, nm, ends, &options.chains, &mut unmeasured)?;
    let dyn_options = DynamicsOptions {
        gravity: options.gravity,
        payload: None,
    };
    let dyn_old = Dynamics::new(om, &dyn_options)?;
    let dyn_new = Dynamics::new(nm, &dyn_options)?;
    let same_root = matching.links.old_to_new[om.root_link] == Some(nm.root_link);

    let (q_old_held, q_new_held) = coordinates::held(&coordinates, om.nq(), nm.nq());
    let total = sampling::run(
        &pairs,
        &coordinates,
        &dyn_old,
        &dyn_new,
        &q_old_held,
        &q_new_held,
        options,
    );

    let mut chains = Vec::with_capacity(pairs.len());
    for (i, p) in pairs.iter().enumerate() {
        chains.push(chain_impact::measure(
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
    let gravity = robot::gravity(om, nm, &coordinates, &total);
    if !same_root {
        notes.push(format!(
            "the root link differs ('{}' in the old file, '{}' in the new): the centres of mass are in different frames and are not compared",
            om.links[om.root_link].name, nm.links[nm.root_link].name
        ));
    }
    let robot = RobotImpact {
        old_mass_kg: om.total_mass(),
        new_mass_kg: nm.total_mass(),
        // Every coordinate's held value is its neutral one.
        old_com_m: robot::centre_of_mass_at(om, &q_old_held),
        new_com_m: robot::centre_of_mass_at(nm, &q_new_held),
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
