//! The voxel occupancy grid of sampled tip positions and its projections.
//!
//! A dense bit grid over a cube that the chain provably cannot leave
//! (`Chain::reach_bound`), aligned to multiples of the edge in the base
//! frame. Threads set bits with atomic OR, which commutes, so the grid does
//! not depend on how samples were split. It owns occupancy only; what the
//! numbers mean is said in `super`.

use std::sync::atomic::{AtomicU64, Ordering};

use super::hull::Point;

/// The most cells a grid may have (2^30 bits, 128 MiB).
pub const MAX_CELLS: u64 = 1 << 30;

/// A grid edge too small for the chain's reach.
#[derive(Debug, Clone, thiserror::Error)]
#[error(
    "a voxel edge of {edge_m} m needs {cells} cells for a reach of up to {reach_m:.3} m, above the limit of {MAX_CELLS}; use --voxel {min_edge_m:.4} or more"
)]
pub struct GridTooLarge {
    /// The voxel edge asked for, m.
    pub edge_m: f64,
    /// The chain's reach bound the grid must cover, m.
    pub reach_m: f64,
    /// Cells the grid would need.
    pub cells: f64,
    /// The smallest edge that fits in [`MAX_CELLS`], m.
    pub min_edge_m: f64,
}

/// A cubic occupancy grid around the base frame origin, one bit per
/// voxel, filled concurrently.
#[derive(Debug)]
pub struct VoxelGrid {
    edge: f64,
    inverse_edge: f64,
    /// Integer coordinate (x / edge, rounded down) of cell 0 along each axis.
    first: [i64; 3],
    dims: [usize; 3],
    bits: Vec<AtomicU64>,
}

/// The occupied cells seen along one axis: a cell of the plane is occupied
/// when any voxel in its column is.
#[derive(Debug, Clone, PartialEq)]
pub struct Projection {
    /// "xy", "xz" or "yz": the plane's two axes, in this order.
    pub plane: &'static str,
    /// Lower corner of cell (0, 0) in the plane's axes, m.
    pub origin_m: [f64; 2],
    /// Cell edge, m.
    pub edge_m: f64,
    /// Cells along the plane's first and second axis.
    pub size: [usize; 2],
    /// Row-major by the first axis: cell (i, j) is `occupied[i * size[1] + j]`.
    pub occupied: Vec<bool>,
}

impl Projection {
    /// Number of occupied cells.
    pub fn occupied_cells(&self) -> usize {
        self.occupied.iter().filter(|&&o| o).count()
    }

    /// Occupied area, m².
    pub fn area_m2(&self) -> f64 {
        self.occupied_cells() as f64 * self.edge_m * self.edge_m
    }
}

impl VoxelGrid {
    /// A grid of cubes of `edge` m covering the ball of radius `reach` m
    /// around the base origin.
    pub fn new(reach: f64, edge: f64) -> Result<Self, GridTooLarge> {
        let reach = reach * (1.0 + 1e-9) + 1e-9;
        let cells_per_axis = (2.0 * reach / edge).ceil() + 3.0;
        let cells = cells_per_axis.powi(3);
        if cells.is_nan() || cells > MAX_CELLS as f64 {
            return Err(GridTooLarge {
                edge_m: edge,
                reach_m: reach,
                cells,
                min_edge_m: 2.0 * reach / ((MAX_CELLS as f64).cbrt() - 3.0),
            });
        }
        let lo = (-reach / edge).floor() as i64 - 1;
        let hi = (reach / edge).floor() as i64 + 1;
        let n = (hi - lo + 1) as usize;
        let dims = [n; 3];
        let words = (n * n * n).div_ceil(64);
        Ok(Self {
            edge,
            inverse_edge: 1.0 / edge,
            first: [lo; 3],
            dims,
            bits: (0..words).map(|_| AtomicU64::new(0)).collect(),
        })
    }

    /// Voxel edge, m.
    pub fn edge_m(&self) -> f64 {
        self.edge
    }

    #[inline]
    fn index(&self, p: &Point) -> usize {
        let mut at = [0usize; 3];
        for k in 0..3 {
            // Shifted to be non-negative, so truncation is floor (a libm
            // call less per axis). Positions cannot leave the grid (the
            // reach bound is rigorous); the clamp only absorbs rounding.
            let cell = p[k] * self.inverse_edge - self.first[k] as f64;
            at[k] = (cell.max(0.0) as usize).min(self.dims[k] - 1);
        }
        (at[0] * self.dims[1] + at[1]) * self.dims[2] + at[2]
    }

    /// Marks the voxel holding `p` occupied.
    #[inline]
    pub fn insert(&self, p: &Point) {
        let i = self.index(p);
        let (word, bit) = (&self.bits[i / 64], 1u64 << (i % 64));
        // Most samples land in a voxel already marked: a plain load avoids
        // bouncing the cache line between cores.
        if word.load(Ordering::Relaxed) & bit == 0 {
            word.fetch_or(bit, Ordering::Relaxed);
        }
    }

    /// Number of occupied voxels.
    pub fn occupied(&self) -> u64 {
        self.bits
            .iter()
            .map(|w| u64::from(w.load(Ordering::Relaxed).count_ones()))
            .sum()
    }

    /// Occupied volume, m³.
    pub fn occupied_volume_m3(&self) -> f64 {
        self.occupied() as f64 * self.edge.powi(3)
    }

    /// The XY, XZ and YZ projections, each cropped to its occupied cells.
    pub fn projections(&self) -> [Projection; 3] {
        let [nx, ny, nz] = self.dims;
        let mut planes = [
            vec![false; nx * ny],
            vec![false; nx * nz],
            vec![false; ny * nz],
        ];
        for (w, word) in self.bits.iter().enumerate() {
            let mut bits = word.load(Ordering::Relaxed);
            while bits != 0 {
                let i = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let (x, y, z) = (i / (ny * nz), (i / nz) % ny, i % nz);
                planes[0][x * ny + y] = true;
                planes[1][x * nz + z] = true;
                planes[2][y * nz + z] = true;
            }
        }
        let [xy, xz, yz] = planes;
        [
            self.crop("xy", [0, 1], [nx, ny], xy),
            self.crop("xz", [0, 2], [nx, nz], xz),
            self.crop("yz", [1, 2], [ny, nz], yz),
        ]
    }

    fn crop(
        &self,
        plane: &'static str,
        axes: [usize; 2],
        size: [usize; 2],
        cells: Vec<bool>,
    ) -> Projection {
        let mut lo = size;
        let mut hi = [0usize; 2];
        for i in 0..size[0] {
            for j in 0..size[1] {
                if cells[i * size[1] + j] {
                    lo = [lo[0].min(i), lo[1].min(j)];
                    hi = [hi[0].max(i + 1), hi[1].max(j + 1)];
                }
            }
        }
        let cropped = [hi[0].saturating_sub(lo[0]), hi[1].saturating_sub(lo[1])];
        let lo = [lo[0].min(hi[0]), lo[1].min(hi[1])];
        let mut occupied = Vec::with_capacity(cropped[0] * cropped[1]);
        for i in lo[0]..lo[0] + cropped[0] {
            occupied
                .extend_from_slice(&cells[i * size[1] + lo[1]..i * size[1] + lo[1] + cropped[1]]);
        }
        Projection {
            plane,
            origin_m: [0, 1].map(|k| (self.first[axes[k]] + lo[k] as i64) as f64 * self.edge),
            edge_m: self.edge,
            size: cropped,
            occupied,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn voxels_count_distinct_cells_and_project() {
        let grid = VoxelGrid::new(1.0, 0.1).unwrap();
        for p in [
            Point::new(0.05, 0.05, 0.05),
            Point::new(0.01, 0.09, 0.02),
            Point::new(-0.05, 0.05, 0.05),
            Point::new(-0.05, 0.05, 0.95),
        ] {
            grid.insert(&p);
        }
        assert_eq!(grid.occupied(), 3);
        let [xy, xz, yz] = grid.projections();
        assert_eq!(xy.occupied_cells(), 2);
        assert_eq!(xy.size, [2, 1]);
        assert!((xy.origin_m[0] + 0.1).abs() < 1e-12 && xy.origin_m[1].abs() < 1e-12);
        assert_eq!(xz.occupied_cells(), 3);
        assert_eq!(yz.occupied_cells(), 2);
        assert!(VoxelGrid::new(10.0, 1e-4).is_err());
    }
}
