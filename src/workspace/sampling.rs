//! One chunk of Monte Carlo samples, as one rayon task computes it.
//!
//! Sample `i` draws its joint values from `Rng::stream(seed, i)` alone, so a
//! chunk's output depends on its index range and on the (read-only) filter
//! and never on the thread that ran it. Each thread owns a [`Worker`] of
//! scratch buffers (rayon `map_init`); the hot loop allocates nothing but
//! the chunk's output vectors.

use std::ops::Range;
use std::time::Instant;

use nalgebra::{Matrix6xX, Vector3};

use super::dexterity;
use super::hull::{Filter, Point};
use super::voxels::VoxelGrid;
use crate::kinematics::{Chain, ChainData};
use crate::rng::Rng;

/// Samples per rayon task: large enough to amortise the task, small enough
/// that a chunk's positions stay in cache between its phases.
pub const CHUNK: usize = 1024;

/// Per-thread scratch buffers.
pub struct Worker {
    q: Vec<f64>,
    positions: Vec<Point>,
    data: ChainData,
    jacobian: Matrix6xX<f64>,
}

impl Worker {
    /// Buffers sized for `chain`.
    pub fn new(chain: &Chain) -> Self {
        Self {
            q: vec![0.0; chain.dof()],
            positions: Vec::with_capacity(CHUNK),
            data: ChainData::new(chain),
            jacobian: Matrix6xX::zeros(chain.dof()),
        }
    }
}

/// Running extremes of the tip positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// Axis-aligned bounding box in the base frame, m.
    pub bbox_min_m: Point,
    /// Highest corner of the bounding box, base frame, m.
    pub bbox_max_m: Point,
    /// Distance from the base frame origin, m.
    pub min_from_base_m: f64,
    /// Largest distance from the base frame origin, m.
    pub max_from_base_m: f64,
    /// Distance from the first joint's axis (a line fixed in the base
    /// frame), m.
    pub min_from_first_axis_m: f64,
    /// Largest distance from the first joint's axis, m.
    pub max_from_first_axis_m: f64,
}

impl Reach {
    /// Extremes of no position (infinite minima), for [`Reach::merge`].
    pub fn empty() -> Self {
        Self {
            bbox_min_m: Point::repeat(f64::INFINITY),
            bbox_max_m: Point::repeat(f64::NEG_INFINITY),
            min_from_base_m: f64::INFINITY,
            max_from_base_m: 0.0,
            min_from_first_axis_m: f64::INFINITY,
            max_from_first_axis_m: 0.0,
        }
    }

    #[inline]
    fn add(&mut self, p: &Point, axis: &(Point, Vector3<f64>)) {
        self.bbox_min_m = self.bbox_min_m.inf(p);
        self.bbox_max_m = self.bbox_max_m.sup(p);
        let r = p.norm();
        self.min_from_base_m = self.min_from_base_m.min(r);
        self.max_from_base_m = self.max_from_base_m.max(r);
        let d = p - axis.0;
        let radial = (d - axis.1 * d.dot(&axis.1)).norm();
        self.min_from_first_axis_m = self.min_from_first_axis_m.min(radial);
        self.max_from_first_axis_m = self.max_from_first_axis_m.max(radial);
    }

    /// Widens these extremes to include `o`'s.
    pub fn merge(&mut self, o: &Reach) {
        self.bbox_min_m = self.bbox_min_m.inf(&o.bbox_min_m);
        self.bbox_max_m = self.bbox_max_m.sup(&o.bbox_max_m);
        self.min_from_base_m = self.min_from_base_m.min(o.min_from_base_m);
        self.max_from_base_m = self.max_from_base_m.max(o.max_from_base_m);
        self.min_from_first_axis_m = self.min_from_first_axis_m.min(o.min_from_first_axis_m);
        self.max_from_first_axis_m = self.max_from_first_axis_m.max(o.max_from_first_axis_m);
    }
}

/// Dexterity of one sample of the subsample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DexteritySample {
    /// The sample's index (its random stream).
    pub index: u64,
    /// Yoshikawa manipulability of the tip Jacobian (m and rad rows mixed).
    pub manipulability: f64,
    /// Inverse condition number of the tip Jacobian (0 singular, 1 isotropic).
    pub inverse_condition: f64,
    /// Tip position, base frame, m.
    pub position: Point,
}

/// Thread-seconds spent in each phase.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseSeconds {
    /// Drawing configurations and their tip positions, s.
    pub sampling: f64,
    /// Jacobians and dexterity measures of the subsample, s.
    pub dexterity: f64,
    /// Voxel grid insertion, s.
    pub voxels: f64,
    /// Filtering positions against the current hull, s.
    pub hull_filter: f64,
}

impl std::ops::AddAssign for PhaseSeconds {
    fn add_assign(&mut self, o: Self) {
        self.sampling += o.sampling;
        self.dexterity += o.dexterity;
        self.voxels += o.voxels;
        self.hull_filter += o.hull_filter;
    }
}

/// What one chunk hands back, merged in index order by the caller.
pub struct ChunkOut {
    /// Positions the filter could not rule out, in index order.
    pub candidates: Vec<Point>,
    /// Every position, in index order, when asked for.
    pub points: Vec<Point>,
    /// Extremes of the chunk's positions.
    pub reach: Reach,
    /// The chunk's samples of the dexterity subsample, in index order.
    pub dexterity: Vec<DexteritySample>,
    /// Time spent in each phase on this chunk, s.
    pub seconds: PhaseSeconds,
}

/// The read-only state every task shares.
pub struct Sampler<'a> {
    /// The chain sampled.
    pub chain: &'a Chain,
    /// Seed of the random streams (stream `index` per sample).
    pub seed: u64,
    /// Dexterity is computed for the samples whose index is a multiple.
    pub dexterity_stride: u64,
    /// Whether [`ChunkOut::points`] is filled.
    pub keep_points: bool,
    /// The first moving joint's axis: a point on it (m) and its unit
    /// direction, base frame.
    pub first_axis: (Point, Vector3<f64>),
    /// The shared voxel grid every position is inserted into.
    pub grid: &'a VoxelGrid,
}

impl Sampler<'_> {
    #[inline]
    fn draw(&self, index: u64, q: &mut [f64]) {
        let mut rng = Rng::stream(self.seed, index);
        for (k, v) in q.iter_mut().enumerate() {
            let (lo, hi) = self.chain.sampling_range(k);
            *v = rng.uniform(lo, hi);
        }
    }

    /// Samples indices `range` with `w`'s buffers: positions, reach,
    /// dexterity subsample, voxels, and the positions `filter` keeps.
    pub fn run(&self, w: &mut Worker, range: Range<u64>, filter: &Filter) -> ChunkOut {
        let t0 = Instant::now();
        let mut reach = Reach::empty();
        w.positions.clear();
        for i in range.clone() {
            self.draw(i, &mut w.q);
            let p = self.chain.tip_position(&w.q);
            reach.add(&p, &self.first_axis);
            w.positions.push(p);
        }
        let points = if self.keep_points {
            w.positions.clone()
        } else {
            Vec::new()
        };
        let t1 = Instant::now();

        let stride = self.dexterity_stride;
        let mut dexterity = Vec::new();
        let mut i = range.start.div_ceil(stride) * stride;
        while i < range.end {
            self.draw(i, &mut w.q);
            self.chain.jacobian(&mut w.data, &w.q, &mut w.jacobian);
            let (manipulability, inverse_condition) = dexterity::measures(&w.jacobian);
            dexterity.push(DexteritySample {
                index: i,
                manipulability,
                inverse_condition,
                position: w.positions[(i - range.start) as usize],
            });
            i += stride;
        }
        let t2 = Instant::now();

        for p in &w.positions {
            self.grid.insert(p);
        }
        let t3 = Instant::now();

        let candidates: Vec<Point> = w
            .positions
            .iter()
            .filter(|p| filter.keep(p))
            .copied()
            .collect();
        let t4 = Instant::now();

        ChunkOut {
            candidates,
            points,
            reach,
            dexterity,
            seconds: PhaseSeconds {
                sampling: (t1 - t0).as_secs_f64(),
                dexterity: (t2 - t1).as_secs_f64(),
                voxels: (t3 - t2).as_secs_f64(),
                hull_filter: (t4 - t3).as_secs_f64(),
            },
        }
    }
}
