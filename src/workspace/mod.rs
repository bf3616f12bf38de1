//! Monte Carlo workspace of a base->tip chain: where the tip can be, how
//! well the sample count covers it, and how dexterous the arm is there.
//!
//! Owns sampling (rayon, one deterministic random stream per sample index,
//! so results are identical at any thread count), the convex hull (exact:
//! the hull of all samples, computed from candidates only), the voxel
//! occupancy grid and its projections, reach, dexterity and convergence,
//! plus the STL, CSV and JSON outputs. It does not know about the command
//! line: `cli/workspace.rs` turns flags into [`Options`], draws the
//! progress bar through [`Observer`] and writes the files.
//!
//! Memory stays bounded as the sample count grows: samples are processed in
//! blocks; a block's positions are reduced to hull candidates, voxel bits,
//! extremes and (for the dexterity subsample) a few numbers, then dropped.
//! Every position is handed to the observer when it asks (`--points`).

pub mod dexterity;
pub mod export;
pub mod hull;
pub mod sampling;
pub mod summary;
pub mod voxels;

use std::time::Instant;

use nalgebra::Vector3;
use rayon::prelude::*;

use crate::kinematics::Chain;
use dexterity::Stats;
pub use hull::{Hull, HullError, Point};
pub use sampling::Reach;
use sampling::{CHUNK, ChunkOut, DexteritySample, PhaseSeconds, Sampler, Worker};
pub use voxels::{GridTooLarge, Projection, VoxelGrid};

/// Percentages of the samples after which the hull and occupied volumes are
/// recorded.
pub const CONVERGENCE_PERCENTS: [u8; 4] = [10, 25, 50, 100];

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Number of configurations sampled.
    pub samples: u64,
    /// Seed of the random streams.
    pub seed: u64,
    /// Voxel edge, m.
    pub voxel_edge_m: f64,
    /// Configurations whose inverse condition number is below this are
    /// counted as near-singular.
    pub singular_threshold: f64,
    /// Most configurations the dexterity numbers use: every k-th sample by
    /// index, k = ceil(samples / dexterity_samples).
    pub dexterity_samples: u64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            samples: 1_000_000,
            seed: 0,
            voxel_edge_m: 0.02,
            singular_threshold: 0.01,
            dexterity_samples: 16_384,
        }
    }
}

/// Why a workspace could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum WorkspaceError {
    /// The chain has no coordinate to sample.
    #[error("the chain has no moving joint: its workspace is a single pose")]
    NoMovingJoints,
    /// An option out of its range (the message says which).
    #[error("{0}")]
    InvalidOption(String),
    /// The voxel grid would need too many cells for the voxel edge.
    #[error(transparent)]
    GridTooLarge(#[from] GridTooLarge),
    /// The convex hull could not be built.
    #[error(transparent)]
    Hull(#[from] HullError),
    /// The observer failed to take the sampled points.
    #[error("writing the sampled points: {0}")]
    Points(#[source] std::io::Error),
}

/// Hooks into a run: progress and, when wanted, every sampled position.
pub trait Observer {
    /// `done` of `total` samples are processed.
    fn progress(&mut self, _done: u64, _total: u64) {}

    /// Whether [`Observer::points`] should be called.
    fn wants_points(&self) -> bool {
        false
    }

    /// The positions of samples `first`, `first + 1`, ..., in index order.
    fn points(&mut self, _first: u64, _points: &[Point]) -> std::io::Result<()> {
        Ok(())
    }
}

/// An observer that does nothing.
pub struct Silent;

impl Observer for Silent {}

/// The voxel occupancy of all samples.
#[derive(Debug, Clone)]
pub struct Voxels {
    /// Voxel edge, m.
    pub edge_m: f64,
    /// Number of voxels reached by at least one sample.
    pub occupied: u64,
    /// Occupied voxels times the voxel volume, m³: covers every reached
    /// voxel (so it overestimates along the boundary) and shows the voids
    /// that the convex hull fills.
    pub occupied_volume_m3: f64,
    /// Seen along z (XY), y (XZ) and x (YZ).
    pub projections: [Projection; 3],
}

/// The dexterity numbers over the subsample.
#[derive(Debug, Clone)]
pub struct Dexterity {
    /// Every `stride`-th sample by index (0, stride, 2 stride, ...).
    pub stride: u64,
    /// Number of configurations in the subsample.
    pub samples: u64,
    /// None when the subsample is empty (never for `samples >= 1`).
    pub manipulability: Option<Stats>,
    /// Inverse condition number of the tip Jacobian (0 singular, 1
    /// isotropic); None when the subsample is empty.
    pub inverse_condition: Option<Stats>,
    /// The inverse condition number below which a sample is near-singular.
    pub singular_threshold: f64,
    /// Fraction of the subsample with inverse condition number below
    /// `singular_threshold`.
    pub singular_fraction: f64,
    /// Their tip positions, m, in index order.
    pub singular_positions: Vec<Point>,
}

/// Hull and occupied volumes after the first `samples` samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Checkpoint {
    /// Share of all samples, % (one of [`CONVERGENCE_PERCENTS`]).
    pub percent: u8,
    /// Samples taken so far.
    pub samples: u64,
    /// Convex hull volume, m³.
    pub hull_volume_m3: f64,
    /// Convex hull surface area, m².
    pub hull_area_m2: f64,
    /// Occupied voxels times the voxel volume, m³.
    pub occupied_volume_m3: f64,
}

/// Where the time went. Phases inside the parallel sampling pass are summed
/// over threads (thread-seconds); the rest is wall time.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Threads the parallel passes ran on.
    pub threads: usize,
    /// Thread-seconds of each phase of the sampling pass, s.
    pub phases: PhaseSeconds,
    /// Wall time of the parallel passes.
    pub parallel_wall_s: f64,
    /// Wall time of the hull rebuilds (parry and the filter).
    pub hull_build_s: f64,
    /// Wall time of the final reductions (projections, dexterity stats).
    pub finish_s: f64,
}

/// The result of [`analyse`].
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Configurations sampled.
    pub samples: u64,
    /// Seed of the random streams.
    pub seed: u64,
    /// Convex hull of the tip positions, base frame.
    pub hull: Hull,
    /// Extremes of the tip positions, base frame.
    pub reach: Reach,
    /// The first moving joint's axis in the base frame: a point on it (m)
    /// and its unit direction.
    pub first_axis: (Point, Vector3<f64>),
    /// Voxel occupancy of the tip positions.
    pub voxels: Voxels,
    /// Dexterity over the subsample.
    pub dexterity: Dexterity,
    /// Volumes at each of [`CONVERGENCE_PERCENTS`] of the samples.
    pub convergence: Vec<Checkpoint>,
    /// Where the time went (measured, never judged).
    pub timings: Timings,
}

/// Samples in a block: small at first, so the first hull (and with it the
/// filter) exists early, then up to 64 Ki so the parallel pass has work.
fn block_len(start: u64) -> u64 {
    start.clamp(4096, 65_536)
}

/// The hull is rebuilt (inside a block series) when this many candidates
/// are waiting: the filter tightens, parry's cost stays small.
fn rebuild_threshold(hull: Option<&Hull>) -> usize {
    hull.map_or(0, |h| 2 * h.vertices.len()).max(4096)
}

fn check(options: &Options) -> Result<(), WorkspaceError> {
    let bad = |m: String| Err(WorkspaceError::InvalidOption(m));
    if options.samples == 0 {
        return bad("the sample count must be at least 1".into());
    }
    if !(options.voxel_edge_m.is_finite() && options.voxel_edge_m > 0.0) {
        return bad(format!(
            "the voxel edge must be a positive length in m, got {}",
            options.voxel_edge_m
        ));
    }
    if !(0.0..=1.0).contains(&options.singular_threshold) {
        return bad(format!(
            "the singular threshold is an inverse condition number in [0, 1], got {}",
            options.singular_threshold
        ));
    }
    if options.dexterity_samples == 0 {
        return bad("the dexterity subsample needs at least 1 sample".into());
    }
    Ok(())
}

/// Samples the chain's configurations uniformly in their ranges (rayon, on
/// the current thread pool) and measures the tip's workspace.
pub fn analyse(
    chain: &Chain,
    options: &Options,
    observer: &mut dyn Observer,
) -> Result<Workspace, WorkspaceError> {
    check(options)?;
    let first_axis = chain.first_axis().ok_or(WorkspaceError::NoMovingJoints)?;
    let total = options.samples;
    let grid = VoxelGrid::new(chain.reach_bound(), options.voxel_edge_m)?;
    let dexterity_stride = total.div_ceil(options.dexterity_samples).max(1);
    let sampler = Sampler {
        chain,
        seed: options.seed,
        dexterity_stride,
        keep_points: observer.wants_points(),
        first_axis,
        grid: &grid,
    };
    let checkpoints: Vec<(u8, u64)> = CONVERGENCE_PERCENTS
        .iter()
        .map(|&p| (p, ((total as u128 * p as u128 + 50) / 100).max(1) as u64))
        .collect();

    let mut timings = Timings {
        threads: rayon::current_num_threads(),
        ..Timings::default()
    };
    let mut hull: Option<Hull> = None;
    let mut filter = hull::Filter::KeepAll;
    let mut pending: Vec<Point> = Vec::new();
    let mut reach = Reach::empty();
    let mut dexterity: Vec<DexteritySample> = Vec::new();
    let mut convergence = Vec::new();
    let mut start = 0u64;
    while start < total {
        let next_checkpoint = checkpoints
            .iter()
            .map(|c| c.1)
            .find(|&c| c > start)
            .unwrap_or(total);
        let end = (start + block_len(start)).min(next_checkpoint);
        let wall = Instant::now();
        let chunks = ((end - start) as usize).div_ceil(CHUNK);
        let outs: Vec<ChunkOut> = (0..chunks)
            .into_par_iter()
            .map_init(
                || Worker::new(chain),
                |worker, c| {
                    let from = start + (c * CHUNK) as u64;
                    let to = (from + CHUNK as u64).min(end);
                    sampler.run(worker, from..to, &filter)
                },
            )
            .collect();
        timings.parallel_wall_s += wall.elapsed().as_secs_f64();
        for (c, out) in outs.into_iter().enumerate() {
            pending.extend_from_slice(&out.candidates);
            reach.merge(&out.reach);
            dexterity.extend_from_slice(&out.dexterity);
            timings.phases += out.seconds;
            if sampler.keep_points {
                observer
                    .points(start + (c * CHUNK) as u64, &out.points)
                    .map_err(WorkspaceError::Points)?;
            }
        }
        start = end;
        observer.progress(start, total);

        let at_checkpoint = end == next_checkpoint;
        if at_checkpoint || pending.len() >= rebuild_threshold(hull.as_ref()) {
            let wall = Instant::now();
            let mut points = hull.take().map(|h| h.vertices).unwrap_or_default();
            points.append(&mut pending);
            let rebuilt = Hull::of(&points)?;
            filter = hull::Filter::new(&rebuilt);
            hull = Some(rebuilt);
            timings.hull_build_s += wall.elapsed().as_secs_f64();
        }
        if let Some(h) = hull.as_ref().filter(|_| at_checkpoint) {
            let occupied_volume_m3 = grid.occupied_volume_m3();
            for &(percent, samples) in checkpoints.iter().filter(|c| c.1 == end) {
                convergence.push(Checkpoint {
                    percent,
                    samples,
                    hull_volume_m3: h.volume_m3,
                    hull_area_m2: h.area_m2,
                    occupied_volume_m3,
                });
            }
        }
    }

    let wall = Instant::now();
    // The last block ends at the last checkpoint, which rebuilt the hull.
    let hull = hull.ok_or(HullError::Empty)?;
    let mut manipulability: Vec<f64> = dexterity.iter().map(|d| d.manipulability).collect();
    let mut inverse_condition: Vec<f64> = dexterity.iter().map(|d| d.inverse_condition).collect();
    let singular_positions: Vec<Point> = dexterity
        .iter()
        .filter(|d| d.inverse_condition < options.singular_threshold)
        .map(|d| d.position)
        .collect();
    let dexterity = Dexterity {
        stride: dexterity_stride,
        samples: dexterity.len() as u64,
        manipulability: Stats::of(&mut manipulability),
        inverse_condition: Stats::of(&mut inverse_condition),
        singular_threshold: options.singular_threshold,
        singular_fraction: singular_positions.len() as f64 / dexterity.len().max(1) as f64,
        singular_positions,
    };
    let voxels = Voxels {
        edge_m: grid.edge_m(),
        occupied: grid.occupied(),
        occupied_volume_m3: grid.occupied_volume_m3(),
        projections: grid.projections(),
    };
    timings.finish_s = wall.elapsed().as_secs_f64();
    Ok(Workspace {
        samples: total,
        seed: options.seed,
        hull,
        reach,
        first_axis,
        voxels,
        dexterity,
        convergence,
        timings,
    })
}
