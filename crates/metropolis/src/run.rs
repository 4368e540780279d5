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
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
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
        crate::render::calibrate::chains_image(&self.sums, b, total_mutations)
    }
}

/// The chains of one index range, persistent between rounds.
#[derive(Clone, Debug)]
pub struct ChainSet {
    range: Range<usize>,
    chains: Vec<Chain>,
    weights: Vec<f32>,
}

/// Splat weight of the chains of each target: (b_d / b) / (n_d / n), where n_d of the n chains of
/// the whole render (every shard) run on target d.
///
/// Chains take their start, and so their target, by systematic resampling of the bootstrap in
/// proportion to f, so the share of chains on a target differs from its share of b by less than one
/// chain (far more, relatively, for rare depths). Scaling each target's splats by this
/// weight calibrates every target by its own b_d and mutation count, which removes that noise from
/// the image; the image formula b · pixels / mutations · splat sum is unchanged. That holds for a
/// target owed at least one chain (n b_d / b >= 1, which systematic resampling always gives one). A
/// target owed less gets one chain with probability n b_d / b and then weight 1, which keeps its
/// light in expectation over renders; in a render where it drew none, its share of b
/// ([`lost_share`]) is absent from that image, and the report says so.
pub fn target_weights(bootstrap: &Bootstrap, settings: &MltSettings) -> Vec<f32> {
    let counts = chains_per_target(bootstrap, settings);
    let n = settings.chains as f64;
    bootstrap
        .per_target
        .iter()
        .zip(&counts)
        .map(|(e, &c)| {
            let share = if bootstrap.b.mean > 0.0 { e.mean / bootstrap.b.mean } else { 0.0 };
            if c > 0 && share * n >= 1.0 {
                (share / (c as f64 / n)) as f32
            } else if c > 0 {
                // Under one chain's share: the resampling gives it a chain with probability
                // n x share, so weight 1 keeps its light in expectation over the offset; the
                // calibrated weight would count it only when it drew a chain.
                1.0
            } else {
                0.0
            }
        })
        .collect()
}

/// How many of the render's chains start on each target.
pub fn chains_per_target(bootstrap: &Bootstrap, settings: &MltSettings) -> Vec<usize> {
    let mut counts = vec![0usize; bootstrap.targets];
    for i in 0..settings.chains {
        counts[Chain::start_target(bootstrap, settings, i)] += 1;
    }
    counts
}

/// How the render's chains (every shard) share their start states.
pub fn start_sharing(bootstrap: &Bootstrap, settings: &MltSettings) -> crate::starts::StartSharing {
    let starts = (0..settings.chains).map(|i| Chain::start_of(bootstrap, settings, i));
    crate::starts::StartSharing::of(starts, bootstrap.targets)
}

/// Share of b carried by targets that no chain runs on (and that is therefore missing).
pub fn lost_share(bootstrap: &Bootstrap, settings: &MltSettings) -> f64 {
    let counts = chains_per_target(bootstrap, settings);
    let lost: f64 = bootstrap.per_target.iter().zip(&counts).filter(|(_, &c)| c == 0).map(|(e, _)| e.mean).sum();
    if bootstrap.b.mean > 0.0 {
        lost / bootstrap.b.mean
    } else {
        0.0
    }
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
        Ok(Self { range, chains, weights: target_weights(bootstrap, settings) })
    }

    /// Chains `range` restored from their states (e.g. from a checkpoint), which must be those
    /// chains in index order, each on a target of the bootstrap.
    pub fn from_chains(
        bootstrap: &Bootstrap,
        settings: &MltSettings,
        range: Range<usize>,
        chains: Vec<Chain>,
    ) -> Result<Self, MltError> {
        settings.validate()?;
        let in_order = chains.len() == range.len() && chains.iter().zip(range.clone()).all(|(c, i)| c.index() == i);
        if range.end > settings.chains || !in_order || chains.iter().any(|c| c.target() >= bootstrap.targets) {
            return Err(MltError::ChainRange { start: range.start, end: range.end, chains: settings.chains });
        }
        Ok(Self { range, chains, weights: target_weights(bootstrap, settings) })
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
        self.run_counts(targets, settings, |i| mutations_for_chain(round_total, settings.chains, i), width, height)
    }

    /// One round in which chain i runs `mutations(i)` mutations (e.g. what it lacks of a schedule
    /// after a resumed render); otherwise as [`run`](Self::run).
    pub fn run_counts<T: Target>(
        &mut self,
        targets: &[T],
        settings: &MltSettings,
        mutations: impl Fn(usize) -> u64 + Sync,
        width: u32,
        height: u32,
    ) -> ChainsResult {
        let sums = SplatSums::new(width, height);
        let stats = self
            .chains
            .par_iter_mut()
            .with_max_len(1)
            .map(|chain| {
                let n = mutations(chain.index());
                let before = chain.stats;
                let target = &targets[chain.target()];
                let w = self.weights[chain.target()];
                for _ in 0..n {
                    chain.step(target, settings, &mut |p, v| sums.add(p, v * w));
                }
                (chain.index(), chain.stats.since(&before), n)
            })
            .collect::<Vec<_>>();
        let mutations = stats.iter().map(|s| s.2).sum();
        ChainsResult { sums, stats: stats.into_iter().map(|(i, s, _)| (i, s)).collect(), mutations }
    }
}

/// Starts chains `range` and runs one round of `total_mutations` (the whole render's total, split
/// over `settings.chains` chains) on an image of `(width, height)` pixels.
pub fn run_chains<T: Target>(
    targets: &[T],
    bootstrap: &Bootstrap,
    settings: &MltSettings,
    range: Range<usize>,
    total_mutations: u64,
    (width, height): (u32, u32),
) -> Result<ChainsResult, MltError> {
    let mut set = ChainSet::start(targets, bootstrap, settings, range)?;
    Ok(set.run(targets, settings, total_mutations, width, height))
}
