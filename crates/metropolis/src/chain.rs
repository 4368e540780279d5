//! One Markov chain over primary sample space, with expected-value splatting.
//!
//! A chain holds a [`PrimarySample`], the [`Evaluation`] of its current state, the index of the
//! target it runs on (fixed for its life: multiplexing over path depths) and its own PCG32 for its
//! decisions (large or small step, accept or not), keyed by (seed, chain index) and separate from
//! the bootstrap's and from its sample's mutation generator. Its start state comes from the
//! systematic resampling of the bootstrap ([`crate::starts`]).
//!
//! A step proposes a large step with probability `large_step_prob`, else a small one, and evaluates
//! it. Invalid proposals (f NaN, infinite or negative) are counted and rejected, never splatted.
//! Otherwise the acceptance is a = min(1, f*/f) (1 when f = 0), the proposal's splats are added with
//! weight a / f* and the current state's with weight (1 - a) / f, and the proposal is accepted with
//! probability a. Each step therefore adds splats whose luminance totals exactly 1 when f is the
//! luminance of the sum of the splats; see [`calibration_scale`](crate::calibration_scale).
//!
//! A chain's state after n steps depends only on (settings, bootstrap, chain index, n): [`replay`]
//! re-runs it for debugging.

use crate::bootstrap::Bootstrap;
use crate::error::MltError;
use crate::mutation::uniform_f64;
use crate::primary_sample::{PrimarySample, SampleSnapshot};
use crate::seeds::pcg;
use crate::settings::MltSettings;
use crate::target::{Evaluation, Target};
use glam::Vec2;
use pathspace::color::Rgb;
use pathspace::integrators::manifold::ManifoldCounters;
use pathspace::sampling::{derive_seed, SeedDomain};
use rand_pcg::Pcg32;
use serde::{Deserialize, Serialize};

/// Counts of one chain (or, merged, of many).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChainStats {
    /// Small-step proposals.
    pub small_proposed: u64,
    /// Small-step proposals accepted.
    pub small_accepted: u64,
    /// Large-step proposals.
    pub large_proposed: u64,
    /// Large-step proposals accepted.
    pub large_accepted: u64,
    /// Proposals rejected because their f was NaN, infinite or negative (included in the
    /// proposal counts).
    pub invalid: u64,
    /// What specular manifold sampling did in the proposals' evaluations (the chain's start,
    /// rebuilt from the bootstrap, is the bootstrap's).
    pub manifold: ManifoldCounters,
}

impl ChainStats {
    /// Adds other counts into these.
    pub fn merge(&mut self, o: &ChainStats) {
        self.small_proposed += o.small_proposed;
        self.small_accepted += o.small_accepted;
        self.large_proposed += o.large_proposed;
        self.large_accepted += o.large_accepted;
        self.invalid += o.invalid;
        self.manifold += o.manifold;
    }

    /// The counts added since `before` (an earlier copy of these counts).
    pub fn since(&self, before: &ChainStats) -> ChainStats {
        ChainStats {
            small_proposed: self.small_proposed - before.small_proposed,
            small_accepted: self.small_accepted - before.small_accepted,
            large_proposed: self.large_proposed - before.large_proposed,
            large_accepted: self.large_accepted - before.large_accepted,
            invalid: self.invalid - before.invalid,
            manifold: self.manifold.since(&before.manifold),
        }
    }

    /// All proposals.
    pub fn proposed(&self) -> u64 {
        self.small_proposed + self.large_proposed
    }

    /// All accepted proposals.
    pub fn accepted(&self) -> u64 {
        self.small_accepted + self.large_accepted
    }
}

/// A chain between steps, as plain data (for checkpoints): [`Chain::state`] and
/// [`Chain::from_state`] round-trip it exactly, so a restored chain continues bit for bit as the
/// original would have.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChainState {
    /// Chain index.
    pub index: usize,
    /// Target (path depth) it runs on.
    pub target: usize,
    /// Bootstrap state (i, d) it started from.
    pub start: (usize, usize),
    /// Its primary sample.
    pub sample: SampleSnapshot,
    /// Evaluation of the current state.
    pub current: Evaluation,
    /// Its decision generator.
    pub rng: Pcg32,
    /// Steps taken.
    pub steps: u64,
    /// Counts so far.
    pub stats: ChainStats,
}

/// One chain.
#[derive(Clone, Debug)]
pub struct Chain {
    index: usize,
    target: usize,
    start: (usize, usize),
    sample: PrimarySample,
    current: Evaluation,
    rng: Pcg32,
    steps: u64,
    /// Counts so far.
    pub stats: ChainStats,
}

impl Chain {
    /// The bootstrap state (i, d) chain `index` starts from (cheap: nothing is evaluated).
    pub fn start_of(bootstrap: &Bootstrap, settings: &MltSettings, index: usize) -> (usize, usize) {
        bootstrap.start(settings.chains, index)
    }

    /// The target (path depth) chain `index` will run on, without starting it.
    pub fn start_target(bootstrap: &Bootstrap, settings: &MltSettings, index: usize) -> usize {
        Self::start_of(bootstrap, settings, index).1
    }

    /// Chain `index`: takes its bootstrap start state (systematic resampling in proportion to f) and
    /// rebuilds it; its decision and mutation streams are its own, keyed by its index, so chains on
    /// the same start diverge from their first step.
    pub fn start<T: Target>(
        targets: &[T],
        bootstrap: &Bootstrap,
        settings: &MltSettings,
        index: usize,
    ) -> Result<Self, MltError> {
        let rng = pcg(derive_seed(settings.seed, SeedDomain::ChainDecisions, index as u64));
        let (i, d) = Self::start_of(bootstrap, settings, index);
        let (mut sample, mut current) = bootstrap.rebuild(targets, settings, i, d)?;
        // The rebuilt state's estimates were the bootstrap's and counted there.
        let _ = current.take_manifold();
        sample.reseed(derive_seed(settings.seed, SeedDomain::ChainMutations, index as u64));
        Ok(Self { index, target: d, start: (i, d), sample, current, rng, steps: 0, stats: ChainStats::default() })
    }

    /// The chain as plain data.
    pub fn state(&self) -> ChainState {
        ChainState {
            index: self.index,
            target: self.target,
            start: self.start,
            sample: self.sample.snapshot(),
            current: self.current.clone(),
            rng: self.rng.clone(),
            steps: self.steps,
            stats: self.stats,
        }
    }

    /// The chain whose [`state`](Self::state) `s` is; None when its sample's stream is out of range.
    pub fn from_state(s: ChainState) -> Option<Self> {
        Some(Self {
            index: s.index,
            target: s.target,
            start: s.start,
            sample: PrimarySample::from_snapshot(s.sample)?,
            current: s.current,
            rng: s.rng,
            steps: s.steps,
            stats: s.stats,
        })
    }

    /// The chain's index.
    pub fn index(&self) -> usize {
        self.index
    }

    /// The target (path depth) it runs on.
    pub fn target(&self) -> usize {
        self.target
    }

    /// The bootstrap state (i, d) it started from.
    pub fn start_state(&self) -> (usize, usize) {
        self.start
    }

    /// The current primary sample.
    pub fn sample(&self) -> &PrimarySample {
        &self.sample
    }

    /// The evaluation of the current state.
    pub fn current(&self) -> &Evaluation {
        &self.current
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// One mutation on `target` (the chain's own, `targets[self.target()]`); splats go to `splat`.
    /// A large step returns its proposal's f (0 when invalid): an independent uniform sample of the
    /// target's integral b_d ([`crate::normalisation`]).
    pub fn step<T: Target + ?Sized>(
        &mut self,
        target: &T,
        settings: &MltSettings,
        splat: &mut impl FnMut(Vec2, Rgb),
    ) -> Option<f32> {
        self.step_weighted(target, settings, None, &mut |p, v, _| splat(p, v))
    }

    /// One mutation as [`step`](Self::step), with Kelemen's weights for large steps under the
    /// target's normalisation `b` when given ([`MltSettings::kelemen_weights`]): the chain's splats
    /// weigh a / (f* + p b) (proposal) and (1 - a) / (f + p b) (current), and a large step's
    /// proposal also splats 1 / (f* + p b) as an independent sample, told apart by the third
    /// argument of `splat` (true), p being the large-step probability. The chain's splats are
    /// calibrated by the refined b_d, the large steps' by this `b`
    /// ([`Normalisation`](crate::Normalisation)); their weights sum to one for every path, so the
    /// image is unbiased for any fixed `b`.
    pub fn step_weighted<T: Target + ?Sized>(
        &mut self,
        target: &T,
        settings: &MltSettings,
        kelemen: Option<f64>,
        splat: &mut impl FnMut(Vec2, Rgb, bool),
    ) -> Option<f32> {
        self.steps += 1;
        let large = uniform_f64(&mut self.rng) < settings.large_step_prob as f64;
        if large {
            self.stats.large_proposed += 1;
        } else {
            self.stats.small_proposed += 1;
        }
        self.sample.start_iteration(large);
        let mut proposal = target.evaluate(&mut self.sample);
        self.stats.manifold += proposal.take_manifold();
        let f = self.current.f;
        // The denominators' offset p b (0 without Kelemen's weights).
        let offset = kelemen.map_or(0.0, |b| settings.large_step_prob as f64 * b);
        let mut chain = |p: Vec2, v: Rgb| splat(p, v, false);
        if !proposal.is_valid() {
            self.stats.invalid += 1;
            self.sample.reject();
            splat_all(&self.current, weight(1.0, f, offset), &mut chain);
            return large.then_some(0.0);
        }
        let fp = proposal.f;
        let a = if f > 0.0 { (fp as f64 / f as f64).min(1.0) } else { 1.0 };
        if a > 0.0 {
            splat_all(&proposal, weight(a, fp, offset), &mut chain);
        }
        if a < 1.0 {
            splat_all(&self.current, weight(1.0 - a, f, offset), &mut chain);
        }
        if large && kelemen.is_some() {
            splat_all(&proposal, weight(1.0, fp, offset), &mut |p, v| splat(p, v, true));
        }
        if a >= 1.0 || uniform_f64(&mut self.rng) < a {
            self.sample.accept();
            self.current = proposal;
            if large {
                self.stats.large_accepted += 1;
            } else {
                self.stats.small_accepted += 1;
            }
        } else {
            self.sample.reject();
        }
        large.then_some(fp)
    }
}

/// `share / (f + offset)`, or 0 when f is not positive (a state without light splats nothing).
#[inline]
fn weight(share: f64, f: f32, offset: f64) -> f32 {
    if f > 0.0 {
        (share / (f as f64 + offset)) as f32
    } else {
        0.0
    }
}

fn splat_all(e: &Evaluation, w: f32, splat: &mut impl FnMut(Vec2, Rgb)) {
    if w > 0.0 {
        for &(p, v) in &e.splats {
            splat(p, v * w);
        }
    }
}

/// Chain `index` re-run from its start for `steps` mutations (splats discarded): the same state as
/// the chain reached in a render after that many steps.
pub fn replay<T: Target>(
    targets: &[T],
    bootstrap: &Bootstrap,
    settings: &MltSettings,
    index: usize,
    steps: u64,
) -> Result<Chain, MltError> {
    let mut chain = Chain::start(targets, bootstrap, settings, index)?;
    for _ in 0..steps {
        let _ = chain.step(&targets[chain.target], settings, &mut |_, _| {});
    }
    Ok(chain)
}
