//! Energy-redistribution seeds over rayon, the state a render keeps between rounds, and its
//! calibration: the one place this estimator runs in parallel.

use super::params::ErptParams;
use super::worker::{run_seed, ErptStats};
use super::SplatSums;
use crate::target::Target;
use pathspace::color::Rgb;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// Independent groups of seeds, for the error image.
pub const GROUPS: usize = 8;

/// An energy-redistribution render (or shard) between rounds: the seed indices done
/// (start..start + seeds, every target each), the exact sums of their deposits in [`GROUPS`] independent groups (seed j in group
/// j mod GROUPS, for the error image) and their counts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErptState {
    /// The parameters the seeds ran with.
    pub params: ErptParams,
    /// First seed index (0 unless a shard).
    pub start: u64,
    /// Seed indices processed: j in start..start + seeds, for every target.
    pub seeds: u64,
    /// Exact sums of the deposits (without the estimator's 1 / N), by group.
    pub groups: Vec<SplatSums>,
    /// Counts.
    pub stats: ErptStats,
}

impl ErptState {
    /// No seed processed yet, starting at seed index `start`, over a `width` x `height` image.
    pub fn new(params: ErptParams, start: u64, (width, height): (u32, u32)) -> Self {
        let groups = (0..GROUPS).map(|_| SplatSums::new(width, height)).collect();
        Self { params, start, seeds: 0, groups, stats: ErptStats::default() }
    }

    /// Runs seed indices up to `start + count` on `targets` (in the current rayon pool).
    pub fn advance_to<T: Target>(&mut self, targets: &[T], count: u64) {
        if count > self.seeds {
            let range = self.start + self.seeds..self.start + count;
            let stats = run_seeds(targets, &self.params, range, &self.groups);
            self.stats.merge(&stats);
            self.seeds = count;
        }
    }

    /// All groups' sums added (exact).
    pub fn sums(&self) -> SplatSums {
        let mut total = self.groups[0].clone();
        for g in &self.groups[1..] {
            total.merge(g);
        }
        total
    }

    /// The calibrated image of the seeds done: pixels / N times the sums (box pixel filter).
    pub fn image(&self) -> Vec<Rgb> {
        erpt_image(&self.sums(), self.seeds)
    }

    /// Each group's own calibrated image (group g holds the seeds j = g mod [`GROUPS`]).
    pub fn group_images(&self) -> Vec<Vec<Rgb>> {
        let n = GROUPS as u64;
        let below = |x: u64, g: u64| x / n + u64::from(g < x % n);
        let seeds = |g: u64| below(self.start + self.seeds, g) - below(self.start, g);
        self.groups.iter().enumerate().map(|(g, s)| erpt_image(s, seeds(g as u64))).collect()
    }
}

/// Seed indices `seeds` of every target (`targets.len()` = `params.targets`) and their chains, in
/// parallel, seed j deposited into `groups[j % groups.len()]`; exact, so the sums do not depend on
/// the thread count.
pub fn run_seeds<T: Target>(targets: &[T], params: &ErptParams, seeds: Range<u64>, groups: &[SplatSums]) -> ErptStats {
    let d = targets.len();
    (seeds.start as usize * d..seeds.end as usize * d)
        .into_par_iter()
        .with_max_len(1)
        .map(|k| {
            let (j, t) = ((k / d) as u64, k % d);
            let sums = &groups[(j % groups.len() as u64) as usize];
            run_seed(&targets[t], params, (j, t), &mut |p, v| sums.add(p, v))
        })
        .reduce(ErptStats::default, |mut a, b| {
            a.merge(&b);
            a
        })
}

/// The image of exact deposit sums `sums` after `seeds` seed indices: pixels / N times the sums.
pub fn erpt_image(sums: &SplatSums, seeds: u64) -> Vec<Rgb> {
    let pixels = sums.width() as f64 * sums.height() as f64;
    let scale = if seeds == 0 { 0.0 } else { pixels / seeds as f64 };
    sums.image(scale)
}
