//! urdf-tool: audits robot descriptions (URDF).
//!
//! The library holds everything; the binary (`main.rs` and its `cli`
//! module: clap arguments turned into library calls and rendered) only
//! parses flags, calls in, and maps errors to exit codes (0 clean, 1
//! findings, 2 could not run). No clap type is part of the library.

#![warn(missing_docs)]

pub mod atomic;
pub mod collision;
pub mod config;
pub mod diagnostic;
pub mod diff;
pub mod dynamics;
pub mod fix;
pub mod inertia;
pub mod kinematics;
pub mod lint;
pub mod located;
pub mod mesh;
pub mod model;
pub mod names;
pub mod plan;
pub mod render;
pub mod report;
pub mod rng;
pub mod source;
pub mod validate;
pub mod workspace;
pub mod xacro;
pub mod xml;
