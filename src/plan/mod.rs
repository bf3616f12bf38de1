//! `plan`: time-optimal trajectories along a geometric path under joint
//! velocity, acceleration and torque limits (TOPP-RA), checked against the
//! scene and the workspace.
//!
//! Steps: waypoints -> joint configurations (IK for poses, dense IK for
//! `lin` segments) -> rest-to-rest spline pieces ([`path`]) -> TOPP-RA per
//! piece (`topp`), or with jerk limits its third-order refinement
//! (`jerk`) -> resampling at `dt` with an exact check of every
//! limit at every sample, refining the grid (then tightening it locally)
//! where a sample between grid points overshoots -> collision, workspace,
//! collision risk index and takt ([`check`]).

pub mod check;
mod feasibility;
mod input;
mod ipm;
mod jerk;
mod limits;
mod lp2;
mod nodes;
mod output;
pub mod path;
mod pipeline;
mod repair;
mod topp;

use crate::diagnostic::LocatedError;
use crate::dynamics::{DynamicsError, Payload};
pub use input::{Motion, MoveitLimits, Waypoints};
pub use output::{
    Binding, Closest, ExcludedPair, JointMargin, LinSegment, PairClearance, RiskSpan, Sample,
    StepTimes, Summary, Trajectory, Violation,
};
pub use pipeline::{Checks, Outcome, PairSpec, Plan, RegionSpec, plan, rest_configuration, run};

/// A sample may exceed its limit by this fraction at most (rounding).
pub const FEASIBILITY_TOLERANCE: f64 = 1e-9;

/// The LPs use the limits times (1 - this), so that what the trajectory
/// does between grid points (a relative overshoot of order Δ², below 1e-4
/// on the grids chosen here) stays within the limits themselves without
/// refining the grid.
pub const LP_MARGIN: f64 = 1e-4;

/// Why a plan could not be made (exit 2), or could not be made feasible
/// (exit 1, [`PlanError::Infeasible`]).
#[derive(Debug, thiserror::Error)]
pub enum PlanError {
    /// An input file (waypoints, limits, scene) is wrong, located.
    #[error(transparent)]
    Input(#[from] LocatedError),
    /// The limits or options do not allow a plan (a joint without a positive
    /// velocity limit, no acceleration limit, a bad `--dt`, ...).
    #[error("{0}")]
    Limits(String),
    /// The dynamics (payload, gravity) could not be set up.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// No trajectory meets the constraints (exit 1).
    #[error("{0}")]
    Infeasible(String),
}

/// What shapes the time parameterisation besides the waypoint file.
#[derive(Debug, Clone)]
pub struct Options {
    /// Resampling step, s.
    pub dt: f64,
    /// Grid: intervals at most this long (path parameter units) ...
    pub max_step: f64,
    /// ... and with a chord error |q''| Δ²/8 at most this (rad or m).
    pub chord_error: f64,
    /// Overrides the waypoint file's payload.
    pub payload: Option<Payload>,
    /// Seed of the IK restarts.
    pub seed: u64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            dt: 0.004,
            max_step: 0.05,
            chord_error: 1e-4,
            payload: None,
            seed: 0,
        }
    }
}
