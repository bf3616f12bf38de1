//! The one integration-test binary (one link step on a 2-core machine).

mod cli;
mod collision;
mod common;
mod config;
mod corpus;
mod diff;
mod dynamics_oracle;
mod files;
mod fix;
mod kinematics_oracle;
mod kinematics_synthetic;
mod lint;
mod peer_cases;
mod pipelines;
mod plan;
#[cfg(feature = "report")]
mod report;
mod repositories;
mod robustness;
mod typed;
mod workspace;
mod xacro;
