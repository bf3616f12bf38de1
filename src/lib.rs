//! urdf-tool: audits robot descriptions (URDF).
//!
//! The library holds everything; the binary (`main.rs` and its `cli`
//! module: clap arguments turned into library calls and rendered) only
//! parses flags, calls in, and maps errors to exit codes (0 clean, 1
//! findings, 2 could not run). No clap type is part of the library.
//!
//! # Layers
//!
//! Every module uses only modules below it (`python3 ../shared/tools/modgraph.py
//! src --modules` prints any cycle), lowest first:
//!
//! | layer | modules |
//! |---|---|
//! | text, numbers | [`source`], [`xml`], [`units`], [`names`], [`rng`], [`atomic`] |
//! | located errors, edits | [`diagnostic`], [`located`] |
//! | package resolution | [`packages`] |
//! | xacro expansion | [`xacro`] (knows packages, not the model) |
//! | the model | [`model`]: one URDF text to an immutable [`model::Model`] (knows no xacro) |
//! | robot files | [`robot_file`]: opens a .urdf or a .xacro file, the one place that knows both |
//! | algorithms | [`kinematics`], [`dynamics`], [`inertia`], [`mesh`], [`collision`] |
//! | checks and studies | [`lint`], [`workspace`], [`plan`], [`diff`] |
//! | commands | [`config`], [`validate`], [`fix`], [`render`], `report` |
//!
//! Algorithms read `fn(&Model, &mut Data, ...)`: the model is built once and
//! never changed, scratch buffers (`Data`) belong to the caller, so rayon
//! workers each hold their own.
//!
//! # Example
//!
//! Load a robot, select a chain and compute the tip pose in the base frame:
//!
//! ```
//! use std::path::Path;
//! use urdf_tool::kinematics::Chain;
//! use urdf_tool::model::{BuildOptions, Document, Model};
//! use urdf_tool::source::Source;
//!
//! let urdf = r#"<robot name="two_link">
//!   <link name="base"/><link name="upper"/><link name="tool"/>
//!   <joint name="shoulder" type="revolute">
//!     <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
//!     <limit lower="-3" upper="3" effort="10" velocity="1"/>
//!   </joint>
//!   <joint name="wrist" type="fixed">
//!     <parent link="upper"/><child link="tool"/><origin xyz="0.5 0 0"/>
//!   </joint>
//! </robot>"#;
//! let doc = Document::parse(Source::new(Path::new("two_link.urdf"), urdf.to_string()))
//!     .expect("a readable URDF");
//! let model = Model::build(&doc, &BuildOptions::default()).expect("a tree");
//! // Default chain: the root link to the tool frame (here, the end of the
//! // longest chain: no link is named like a tool frame).
//! let chain = Chain::select(&model, None, None).expect("a chain");
//! assert_eq!(chain.coordinate_names(&model), ["shoulder"]);
//! // q in rad; the pose of `tool` in the `base` frame, translation in m.
//! let base_from_tool = chain.forward(&[std::f64::consts::FRAC_PI_2]);
//! let p = base_from_tool.translation.vector;
//! assert!((p.x - 0.0).abs() < 1e-15 && (p.y - 0.5).abs() < 1e-15);
//! ```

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
pub mod packages;
pub mod plan;
pub mod render;
#[cfg(feature = "report")]
pub mod report;
pub mod rng;
pub mod robot_file;
pub mod source;
pub mod units;
pub mod validate;
pub mod workspace;
pub mod xacro;
pub mod xml;
