//! `plan`: time-optimal trajectories along a geometric path under joint
//! velocity, acceleration and torque limits (TOPP-RA), checked against the
//! scene and the workspace.

pub mod output;

pub use output::{
    Binding, Closest, JointMargin, RiskSpan, Sample, StepTimes, Summary, Trajectory, Violation,
};
