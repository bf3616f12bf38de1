//! The JSON summary of a workspace run (documented in `docs/workspace.md`).
//!
//! Every number carries its unit in its field name. Nothing here depends on
//! timing or thread count, so the same inputs give the same bytes.

use serde::Serialize;

use super::dexterity::Stats;
use super::{Checkpoint, Workspace};
use crate::kinematics::Chain;
use crate::model::Model;

/// The run's inputs that are not in [`Workspace`].
#[derive(Debug, Clone)]
pub struct Inputs<'a> {
    /// The URDF path as given.
    pub urdf: String,
    /// Lowercase hexadecimal SHA-256 of the URDF text the model was built from.
    pub urdf_sha256: String,
    /// The robot.
    pub model: &'a Model,
    /// The sampled base->tip chain.
    pub chain: &'a Chain,
}

#[derive(Serialize)]
struct ChainJoint<'a> {
    joint: &'a str,
    #[serde(rename = "type")]
    joint_type: &'static str,
    /// Sampling range, rad or m (`unit`).
    lower: f64,
    upper: f64,
    unit: &'static str,
}

#[derive(Serialize)]
struct HullJson {
    dimension: u8,
    volume_m3: f64,
    area_m2: f64,
    vertices: usize,
    triangles: usize,
    plane_normal: Option<[f64; 3]>,
}

#[derive(Serialize)]
struct ReachJson {
    bbox_min_m: [f64; 3],
    bbox_max_m: [f64; 3],
    max_reach_m: f64,
    min_reach_m: f64,
    max_reach_from_first_axis_m: f64,
    min_reach_from_first_axis_m: f64,
    first_axis_point_m: [f64; 3],
    first_axis_direction: [f64; 3],
}

#[derive(Serialize)]
struct VoxelsJson {
    edge_m: f64,
    occupied: u64,
    occupied_volume_m3: f64,
    occupied_fraction_of_hull: Option<f64>,
    projected_area_xy_m2: f64,
    projected_area_xz_m2: f64,
    projected_area_yz_m2: f64,
}

#[derive(Serialize)]
struct DexterityJson {
    samples: u64,
    stride: u64,
    manipulability: Option<Stats>,
    inverse_condition: Option<Stats>,
    singular_threshold: f64,
    singular_fraction: f64,
    singular_samples: usize,
}

#[derive(Serialize)]
struct SummaryJson<'a> {
    tool: &'static str,
    tool_version: &'static str,
    urdf: &'a str,
    urdf_sha256: &'a str,
    robot: &'a str,
    base: &'a str,
    tip: &'a str,
    chain: Vec<ChainJoint<'a>>,
    samples: u64,
    seed: u64,
    hull: HullJson,
    reach: ReachJson,
    voxels: VoxelsJson,
    dexterity: DexterityJson,
    convergence: &'a [Checkpoint],
}

/// The summary as pretty-printed JSON, ending with a newline.
pub fn to_json(ws: &Workspace, inputs: &Inputs<'_>) -> Result<String, serde_json::Error> {
    let (model, chain) = (inputs.model, inputs.chain);
    let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
    let chain_joints = chain
        .coordinate_joints
        .iter()
        .zip(chain.lower.iter().zip(&chain.upper))
        .map(|(&j, (&lower, &upper))| {
            let joint = &model.joints[j];
            ChainJoint {
                joint: &joint.name,
                joint_type: joint.joint_type.as_str(),
                lower,
                upper,
                unit: if joint.joint_type.is_angular() {
                    "rad"
                } else {
                    "m"
                },
            }
        })
        .collect();
    let [xy, xz, yz] = &ws.voxels.projections;
    let summary = SummaryJson {
        tool: env!("CARGO_PKG_NAME"),
        tool_version: env!("CARGO_PKG_VERSION"),
        urdf: &inputs.urdf,
        urdf_sha256: &inputs.urdf_sha256,
        robot: &model.name,
        base: &model.links[chain.base_link].name,
        tip: &model.links[chain.tip_link].name,
        chain: chain_joints,
        samples: ws.samples,
        seed: ws.seed,
        hull: HullJson {
            dimension: ws.hull.dimension,
            volume_m3: ws.hull.volume_m3,
            area_m2: ws.hull.area_m2,
            vertices: ws.hull.vertices.len(),
            triangles: ws.hull.triangles.len(),
            plane_normal: ws.hull.plane_normal.as_ref().map(v3),
        },
        reach: ReachJson {
            bbox_min_m: v3(&ws.reach.bbox_min_m),
            bbox_max_m: v3(&ws.reach.bbox_max_m),
            max_reach_m: ws.reach.max_from_base_m,
            min_reach_m: ws.reach.min_from_base_m,
            max_reach_from_first_axis_m: ws.reach.max_from_first_axis_m,
            min_reach_from_first_axis_m: ws.reach.min_from_first_axis_m,
            first_axis_point_m: v3(&ws.first_axis.0),
            first_axis_direction: v3(&ws.first_axis.1),
        },
        voxels: VoxelsJson {
            edge_m: ws.voxels.edge_m,
            occupied: ws.voxels.occupied,
            occupied_volume_m3: ws.voxels.occupied_volume_m3,
            occupied_fraction_of_hull: (ws.hull.volume_m3 > 0.0)
                .then(|| ws.voxels.occupied_volume_m3 / ws.hull.volume_m3),
            projected_area_xy_m2: xy.area_m2(),
            projected_area_xz_m2: xz.area_m2(),
            projected_area_yz_m2: yz.area_m2(),
        },
        dexterity: DexterityJson {
            samples: ws.dexterity.samples,
            stride: ws.dexterity.stride,
            manipulability: ws.dexterity.manipulability,
            inverse_condition: ws.dexterity.inverse_condition,
            singular_threshold: ws.dexterity.singular_threshold,
            singular_fraction: ws.dexterity.singular_fraction,
            singular_samples: ws.dexterity.singular_positions.len(),
        },
        convergence: &ws.convergence,
    };
    let mut s = serde_json::to_string_pretty(&summary)?;
    s.push('\n');
    Ok(s)
}
