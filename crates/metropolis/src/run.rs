//! Running many chains in parallel, in rounds, with results independent of threads and shards.
//!
//! A [`ChainSet`] holds the chains of an index range (a shard) and persists between rounds. Each
//! round runs chain i for [`mutations_for_chain`]`(round_total, chains, i)` mutations: a function of
//! the round's total, the number of chains and the index only, so a shard runs exactly the
//! mutations that chain range would run in an unsharded render. Chains run in parallel with rayon
//! and splat into shared per-target [`TargetSums`] (one exact [`SplatSums`](crate::SplatSums) layer
//! per target, with its mutations and large-step tally), whose exact integer sums make the result
//! bit-identical at any thread count; [`ChainsResult::merge`] combines shards or rounds exactly as
//! well.
//!
//! Calibration (box filter, integral 1): target d's pixels are pixels * b_d / (M_d q_d) times its
//! splat sums, with b_d refined by the large steps ([`crate::normalisation`]).

use crate::bootstrap::Bootstrap;
use crate::chain::{Chain, ChainStats};
use crate::error::MltError;
use crate::normalisation::{Normalisation, Prior};
use crate::profile::{RegionLog, Work};
use crate::settings::MltSettings;
use crate::target::Target;
use crate::target_sums::{LargeSteps, TargetSums};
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
    /// Exact splat sums, mutations and large steps per target.
    pub sums: TargetSums,
    /// (chain index, counts), in chain order within a call; merged results append.
    pub stats: Vec<(usize, ChainStats)>,
    /// Mutations run.
    pub mutations: u64,
}

impl ChainsResult {
    /// An empty result over a `width` x `height` image.
    pub fn new(width: u32, height: u32) -> Self {
        Self { sums: TargetSums::new(width, height), stats: Vec::new(), mutations: 0 }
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

    /// The unweighted splat sums of every target as a pathspace film.
    pub fn film(&self) -> Film {
        self.sums.total().to_film()
    }

    /// The calibrated image under `prior` (the bootstrap's part of the normalisation), refined by
    /// these chains' large steps, each target calibrated by its own mutations.
    pub fn image(&self, prior: &Prior) -> Vec<Rgb> {
        Normalisation::new(prior, &self.sums).image(&self.sums)
    }
}

/// The chains of one index range, persistent between rounds.
#[derive(Clone, Debug)]
pub struct ChainSet {
    range: Range<usize>,
    chains: Vec<Chain>,
    /// Each target's bootstrap b_d: the fixed normalisation of Kelemen's weights.
    normalisers: Vec<f64>,
    /// The splat sums of the last [`run_round`](ChainSet::run_round), kept for the next round once
    /// drained.
    round: Option<TargetSums>,
}

/// What one [`ChainSet::run_round`] did besides its splat sums: each chain's counts (in chain
/// order) and the mutations run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RoundCounts {
    /// (chain index, counts of this round).
    pub stats: Vec<(usize, ChainStats)>,
    /// Mutations run.
    pub mutations: u64,
}

/// Each target's bootstrap b_d as the normalisation computes it (sum over samples), for Kelemen's
/// weights.
fn normalisers(bootstrap: &Bootstrap) -> Vec<f64> {
    bootstrap.spread.iter().zip(&bootstrap.counts).map(|(sp, &n)| sp.sum / n as f64).collect()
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
        Self::start_logged(targets, bootstrap, settings, range, &RegionLog::new())
    }

    /// [`start`](Self::start), each chain's start a task of `log`.
    pub fn start_logged<T: Target>(
        targets: &[T],
        bootstrap: &Bootstrap,
        settings: &MltSettings,
        range: Range<usize>,
        log: &RegionLog,
    ) -> Result<Self, MltError> {
        settings.validate()?;
        if range.start > range.end || range.end > settings.chains {
            return Err(MltError::ChainRange { start: range.start, end: range.end, chains: settings.chains });
        }
        let chains = range
            .clone()
            .into_par_iter()
            .map(|i| log.task(Work::Start, || Chain::start(targets, bootstrap, settings, i)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { range, chains, normalisers: normalisers(bootstrap), round: None })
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
        Ok(Self { range, chains, normalisers: normalisers(bootstrap), round: None })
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
        let counts = self.run_round(targets, settings, mutations, (width, height), &RegionLog::new());
        let sums = self.round.take().expect("a round ran");
        ChainsResult { sums, stats: counts.stats, mutations: counts.mutations }
    }

    /// One round as [`run_counts`](Self::run_counts), each chain's part a task of `log`, with its
    /// splat sums added to those the set holds ([`round_sums`](Self::round_sums)) until
    /// [`drain_round`](Self::drain_round) moves them elsewhere: the buffers are kept from round to
    /// round rather than made anew.
    pub fn run_round<T: Target>(
        &mut self,
        targets: &[T],
        settings: &MltSettings,
        mutations: impl Fn(usize) -> u64 + Sync,
        (width, height): (u32, u32),
        log: &RegionLog,
    ) -> RoundCounts {
        let kelemen = settings.kelemen_weights;
        let fits = |s: &TargetSums| (s.width(), s.height()) == (width, height);
        let sums = match self.round.take().filter(fits) {
            Some(s) => s,
            None => TargetSums::with_targets(width, height, self.chains.iter().map(|c| c.target()), kelemen),
        };
        let normalisers = &self.normalisers;
        let per_chain = self
            .chains
            .par_iter_mut()
            .with_max_len(1)
            .map(|chain| {
                log.task(Work::Chains, || {
                    run_chain(chain, targets, settings, &sums, mutations(chain.index()), normalisers)
                })
            })
            .collect::<Vec<_>>();
        let mut sums = sums;
        for (_, _, n, (t, large)) in &per_chain {
            let layer = sums.layer_mut(*t);
            layer.mutations += n;
            layer.large.merge(large);
        }
        self.round = Some(sums);
        let mutations = per_chain.iter().map(|s| s.2).sum();
        RoundCounts { stats: per_chain.into_iter().map(|(i, s, _, _)| (i, s)).collect(), mutations }
    }

    /// The splat sums of the [`run_round`](Self::run_round)s since the last drain.
    pub fn round_sums(&self) -> Option<&TargetSums> {
        self.round.as_ref()
    }

    /// Adds the held splat sums into `total` and zeroes them for the next round.
    pub fn drain_round(&mut self, total: &mut TargetSums) {
        if let Some(r) = &mut self.round {
            r.drain_into(total);
        }
    }

    /// The first part of [`drain_round`](Self::drain_round) ([`TargetSums::drain_counts_into`]):
    /// the pixels are then moved by [`TargetSums::drain_pixels_into`] on
    /// [`round_sums`](Self::round_sums), in parallel over disjoint ranges.
    pub fn drain_round_counts(&mut self, total: &mut TargetSums) {
        if let Some(r) = &mut self.round {
            r.drain_counts_into(total);
        }
    }
}

/// Chain `chain`'s `n` mutations of a round, splatting into `sums`: its index, counts of the
/// round, mutations, and its target with the round's large steps.
fn run_chain<T: Target>(
    chain: &mut Chain,
    targets: &[T],
    settings: &MltSettings,
    sums: &TargetSums,
    n: u64,
    normalisers: &[f64],
) -> (usize, ChainStats, u64, (usize, LargeSteps)) {
    let before = chain.stats;
    let (t, mut large) = (chain.target(), LargeSteps::default());
    let b = settings.kelemen_weights.then(|| normalisers[t]);
    let mut splat = |p, v, is_large: bool| {
        if is_large {
            sums.add_large(t, p, v)
        } else {
            sums.add(t, p, v)
        }
    };
    for _ in 0..n {
        if let Some(f) = chain.step_weighted(&targets[t], settings, b, &mut splat) {
            large.push(f);
        }
    }
    (chain.index(), chain.stats.since(&before), n, (t, large))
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
