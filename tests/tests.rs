//! The one integration-test binary (one link step on a 2-core machine).

mod cli;
mod common;
mod kinematics_oracle;
mod kinematics_synthetic;
mod lint;
mod workspace;
