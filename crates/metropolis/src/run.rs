//! Running many chains in parallel, in rounds, with results independent of threads and shards.
//!
//! A [`ChainSet`] holds the chains of an index range (a shard) and persists between rounds. Each
//! round runs chain i for [`mutations_for_chain`]`(round_total, chains, i)` mutations: a function of
//! the round's total, the number of chains and the index only, so a shard runs exactly the
//! mutations that chain range would run in an unsharded render. Chains run in parallel with rayon
//! and splat into one shared [`SplatSums`], whose exact integer sums make the result bit-identical
//! at any thread count; [`ChainsResult::merge`] combines shards or rounds exactly as well.
//!
//! Calibration (box filter, integral 1): pixel = b * pixels / total_mutations * splat sum, see
//! [`calibration_scale`].

use crate::bootstrap::Bootstrap;
use crate::chain::{Chain, ChainStats};
use crate::error::MltError;
use crate::settings::MltSettings;
use crate::splat_sums::SplatSums;
use crate::target::Target;
use pathspace::color::Rgb;
use pathspace::film::Film;
use rayon::prelude::*;
use std::ops::Range;

/// Mutations chain `index` runs out of `total` split over `chains` chains: the quotient, plus one
/// for the first `total % chains` chains.
pub fn mutations_for_chain(total: u64, chains: usize, index: usize) -> u64 {
    let chains = chains.max(1) as u64;
    total / chains + u64::from((index as u64) < total % chains)
}

/// The factor from splat sums to pixel values: b * pixels / total mutations (box pixel filter).
pub fn calibration_scale(b: f64, pixels: u64, total_mutations: u64) -> f64 {
    if total_mutations == 0 {
        0.0
    } else {
        b * pixels as f64 / total_mutations as f64
    }
}

/// Splat sums and statistics of some chains over some rounds.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainsResult {
    /// Exact splat sums.
    pub sums: SplatSums,
    /// (chain index, counts), in chain order within a call; merged results append.
    pub stats: Vec<(usize, ChainStats)>,
    /// Mutations run.
    pub mutations: u64,
}

impl ChainsResult {
    /// An empty result over a `width` x `height` image.
    pub fn new(width: u32, height: u32) -> Self {
        Self { sums: SplatSums::new(width, height), stats: Vec::new(), mutations: 0 }
    }

    /// Adds another result (another shard or round) into this one; exact, so any grouping of the
    /// same calls gives the same sums.
    pub fn merge(&mut self, other: &ChainsResult) {
        self.sums.merge(&other.sums);
        self.stats.extend_from_slice(&other.stats);
        self.mutations += other.mutations;
    }

    /// The counts of all chains together.
    pub fn total_stats(&self) -> ChainStats {
        let mut t = ChainStats::default();
        for (_, s) in &self.stats {
            t.merge(s);
        }
        t
    }

    /// The splat sums as a pathspace film.
    pub fn film(&self) -> Film {
        self.sums.to_film()
    }

    /// The calibrated image for normalisation `b` and `total_mutations` over the whole render.
    pub fn image(&self, b: f64, total_mutations: u64) -> Vec<Rgb> {
        let pixels = self.sums.width() as u64 * self.sums.height() as u64;
        self.sums.image(calibration_scale(b, pixels, total_mutations))
    }
}

/// The chains of one index range, persistent between rounds.
#[derive(Clone, Debug)]
pub struct ChainSet {
    range: Range<usize>,
    chains: Vec<Chain>,
}

impl ChainSet {
    /// Starts chains `range` (of `settings.chains`) from the bootstrap, in parallel.
    pub fn start<T: Target>(
        targets: &[T],
        bootstrap: &Bootstrap,
        settings: &MltSettings,
        range: Range<usize>,
    ) -> Result<Self, MltError> {
        settings.validate()?;
        if range.start > range.end || range.end > settings.chains {
            return Err(MltError::ChainRange { start: range.start, end: range.end, chains: settings.chains });
        }
        let chains = range
            .clone()
            .into_par_iter()
            .map(|i| Chain::start(targets, bootstrap, settings, i))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { range, chains })
    }

    /// The chain indices held.
    pub fn range(&self) -> Range<usize> {
        self.range.clone()
    }

    /// The chains, in index order.
    pub fn chains(&self) -> &[Chain] {
        &self.chains
    }

    /// One round: chain i runs [`mutations_for_chain`]`(round_total, settings.chains, i)` mutations
    /// on `targets[chain.target()]`, splatting onto a `width` x `height` image.
    pub fn run<T: Target>(
        &mut self,
        targets: &[T],
        settings: &MltSettings,
        round_total: u64,
        width: u32,
        height: u32,
    ) -> ChainsResult {
        let sums = SplatSums::new(width, height);
        let stats = self
            .chains
            .par_iter_mut()
            .with_max_len(1)
            .map(|chain| {
                let n = mutations_for_chain(round_total, settings.chains, chain.index());
                let before = chain.stats;
                let target = &targets[chain.target()];
                for _ in 0..n {
                    chain.step(target, settings, &mut |p, v| sums.add(p, v));
                }
                (chain.index(), chain.stats.since(&before), n)
            })
            .collect::<Vec<_>>();
        let mutations = stats.iter().map(|s| s.2).sum();
        ChainsResult { sums, stats: stats.into_iter().map(|(i, s, _)| (i, s)).collect(), mutations }
    }
}

/// Starts chains `range` and runs one round of `total_mutations` (the whole render's total, split
/// over `settings.chains` chains) on a `width` x `height` image.
pub fn run_chains<T: Target>(
    targets: &[T],
    bootstrap: &Bootstrap,
    settings: &MltSettings,
    range: Range<usize>,
    total_mutations: u64,
    width: u32,
    height: u32,
) -> Result<ChainsResult, MltError> {
    let mut set = ChainSet::start(targets, bootstrap, settings, range)?;
    Ok(set.run(targets, settings, total_mutations, width, height))
}
