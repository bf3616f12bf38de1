//! The sampling loop: the same seeded configurations in both files, tip
//! poses of every chain pair and gravity torques, reduced to maxima that do
//! not depend on the thread count.

use rayon::prelude::*;

use super::Options;
use super::chains::ChainPair;
use super::coordinates::PlanCoordinate;
use crate::diff::changes::rotation_between;
use crate::dynamics::{Dynamics, DynamicsData};
use crate::rng::Rng;

/// The largest value of something over the samples, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Largest {
    /// The value, in the unit of what is measured.
    pub value: f64,
    /// Index of the sample (`Rng::stream(seed, sample)`).
    pub sample: u64,
}

impl Largest {
    /// Below every value: the maximum of no samples.
    const NONE: Largest = Largest {
        value: f64::NEG_INFINITY,
        sample: u64::MAX,
    };

    #[inline]
    fn add(&mut self, value: f64, sample: u64) {
        if value > self.value || (value == self.value && sample < self.sample) {
            *self = Largest { value, sample };
        }
    }

    fn merge(&mut self, o: &Largest) {
        self.add(o.value, o.sample);
    }
}

/// Per-thread buffers.
struct Worker {
    q_old: Vec<f64>,
    q_new: Vec<f64>,
    chain_q: Vec<(Vec<f64>, Vec<f64>)>,
    dyn_old: DynamicsData,
    dyn_new: DynamicsData,
}

/// Maxima over a range of samples.
#[derive(Clone)]
pub(super) struct Acc {
    /// Per chain pair: the largest distance between the tip origins, m.
    pub(super) displacement: Vec<Largest>,
    /// Per chain pair: the largest angle between the tip frames, rad.
    pub(super) rotation: Vec<Largest>,
    /// Per plan coordinate: the largest |g_new - g_old| (shared ones only).
    pub(super) gravity: Vec<Largest>,
    /// Per old coordinate: the largest |g|.
    pub(super) old_peak: Vec<f64>,
    /// Per new coordinate: the largest |g|.
    pub(super) new_peak: Vec<f64>,
}

impl Acc {
    fn new(chains: usize, coordinates: usize, nq_old: usize, nq_new: usize) -> Self {
        Self {
            displacement: vec![Largest::NONE; chains],
            rotation: vec![Largest::NONE; chains],
            gravity: vec![Largest::NONE; coordinates],
            old_peak: vec![0.0; nq_old],
            new_peak: vec![0.0; nq_new],
        }
    }

    fn merge(&mut self, o: &Acc) {
        for (a, b) in self.displacement.iter_mut().zip(&o.displacement) {
            a.merge(b);
        }
        for (a, b) in self.rotation.iter_mut().zip(&o.rotation) {
            a.merge(b);
        }
        for (a, b) in self.gravity.iter_mut().zip(&o.gravity) {
            a.merge(b);
        }
        for (a, b) in self.old_peak.iter_mut().zip(&o.old_peak) {
            *a = a.max(*b);
        }
        for (a, b) in self.new_peak.iter_mut().zip(&o.new_peak) {
            *a = a.max(*b);
        }
    }
}

/// Samples per rayon task.
const CHUNK: u64 = 256;

/// Draws `options.samples` configurations from `options.seed` and returns
/// the maxima over all of them. `q_old_held`/`q_new_held` (from
/// `coordinates::held`) give the held coordinates' values.
pub(super) fn run(
    pairs: &[ChainPair],
    coordinates: &[PlanCoordinate],
    dyn_old: &Dynamics,
    dyn_new: &Dynamics,
    q_old_held: &[f64],
    q_new_held: &[f64],
    options: &Options,
) -> Acc {
    let (nq_old, nq_new) = (q_old_held.len(), q_new_held.len());
    let drawn: Vec<&PlanCoordinate> = coordinates.iter().filter(|c| !c.held).collect();
    let shared: Vec<(usize, usize, usize)> = coordinates
        .iter()
        .enumerate()
        .filter_map(|(i, c)| Some((i, c.old?, c.new?)))
        .collect();

    let chunks = options.samples.div_ceil(CHUNK);
    let accs: Vec<Acc> = (0..chunks)
        .into_par_iter()
        .map_init(
            || Worker {
                q_old: q_old_held.to_vec(),
                q_new: q_new_held.to_vec(),
                chain_q: pairs
                    .iter()
                    .map(|p| (vec![0.0; p.old.dof()], vec![0.0; p.new.dof()]))
                    .collect(),
                dyn_old: DynamicsData::new(dyn_old),
                dyn_new: DynamicsData::new(dyn_new),
            },
            |w, chunk| {
                let mut acc = Acc::new(pairs.len(), coordinates.len(), nq_old, nq_new);
                let start = chunk * CHUNK;
                for sample in start..(start + CHUNK).min(options.samples) {
                    let mut rng = Rng::stream(options.seed, sample);
                    for c in &drawn {
                        let v = rng.uniform(c.lower, c.upper);
                        if let Some(k) = c.old {
                            w.q_old[k] = v;
                        }
                        if let Some(k) = c.new {
                            w.q_new[k] = v;
                        }
                    }
                    for (i, p) in pairs.iter().enumerate() {
                        let (qo, qn) = &mut w.chain_q[i];
                        for (v, &k) in qo.iter_mut().zip(&p.old.coordinates) {
                            *v = w.q_old[k];
                        }
                        for (v, &k) in qn.iter_mut().zip(&p.new.coordinates) {
                            *v = w.q_new[k];
                        }
                        let a = p.old.forward(qo);
                        let b = p.new.forward(qn);
                        acc.displacement[i]
                            .add((b.translation.vector - a.translation.vector).norm(), sample);
                        acc.rotation[i].add(rotation_between(&a, &b), sample);
                    }
                    let g_old = dyn_old.gravity(&mut w.dyn_old, &w.q_old);
                    for (peak, g) in acc.old_peak.iter_mut().zip(g_old) {
                        *peak = peak.max(g.abs());
                    }
                    let g_new = dyn_new.gravity(&mut w.dyn_new, &w.q_new);
                    for (peak, g) in acc.new_peak.iter_mut().zip(g_new) {
                        *peak = peak.max(g.abs());
                    }
                    for &(i, ko, kn) in &shared {
                        let change = (w.dyn_new.tau_reduced[kn] - w.dyn_old.tau_reduced[ko]).abs();
                        acc.gravity[i].add(change, sample);
                    }
                }
                acc
            },
        )
        .collect();
    let mut total = Acc::new(pairs.len(), coordinates.len(), nq_old, nq_new);
    for a in &accs {
        total.merge(a);
    }
    total
}
