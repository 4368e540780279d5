//! One energy-redistribution seed and its chains, on the calling thread.
//!
//! Seed (j, d) evaluates a fresh primary sample once (c = f, invalid taken as 0 and counted). Its
//! own generator ([`SeedDomain::ErptChain`], same index) draws ξ for m = floor(c / e + ξ), capped,
//! then a key per chain: the chain's mutations and acceptances draw from generators keyed by it, so
//! two chains of one seed share only their start. Each chain takes L small steps; every step
//! deposits a total weight w = c / (L · E[m]) (E[m] = c / e uncapped, the cap when capped) split
//! between the proposal (a / c*) and the current state ((1 - a) / c), times their splats. The 1 / N of
//! the estimator is applied at calibration, so the sums do not depend on how many seeds follow.

use super::params::ErptParams;
use crate::mutation::uniform_f64;
use crate::primary_sample::PrimarySample;
use crate::seeds::pcg;
use crate::target::{Evaluation, Target};
use glam::Vec2;
use pathspace::color::Rgb;
use pathspace::integrators::manifold::ManifoldCounters;
use pathspace::sampling::{derive_seed, mix64, SeedDomain};
use rand::RngCore;
use serde::{Deserialize, Serialize};

/// Counts of some seeds and their chains; sums and maxima, so any grouping gives the same totals.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ErptStats {
    /// Seeds evaluated (pairs (j, d)).
    pub seeds: u64,
    /// Seeds with c > 0.
    pub lit: u64,
    /// Seeds whose expected chain count exceeded the cap.
    pub capped: u64,
    /// Chains run.
    pub chains: u64,
    /// Small steps proposed.
    pub steps: u64,
    /// Small steps accepted.
    pub accepted: u64,
    /// Invalid seeds and proposals (f NaN, infinite or negative).
    pub invalid: u64,
    /// Largest c / e of a seed (its expected chains before the cap).
    pub max_lambda: f64,
    /// What specular manifold sampling did in the seeds' and the proposals' evaluations.
    pub manifold: ManifoldCounters,
}

impl ErptStats {
    /// Adds other counts into these.
    pub fn merge(&mut self, o: &ErptStats) {
        self.seeds += o.seeds;
        self.lit += o.lit;
        self.capped += o.capped;
        self.chains += o.chains;
        self.steps += o.steps;
        self.accepted += o.accepted;
        self.invalid += o.invalid;
        self.max_lambda = self.max_lambda.max(o.max_lambda);
        self.manifold += o.manifold;
    }
}

/// Runs seed `j` of target `d` (index j · D + d) and its chains on `target`, splatting deposits
/// (without the estimator's 1 / N) through `splat`.
pub fn run_seed<T: Target + ?Sized>(
    target: &T,
    params: &ErptParams,
    (j, d): (u64, usize),
    splat: &mut impl FnMut(Vec2, Rgb),
) -> ErptStats {
    let index = j * params.targets as u64 + d as u64;
    let mut stats = ErptStats { seeds: 1, ..ErptStats::default() };
    let mut sample = PrimarySample::new(derive_seed(params.seed, SeedDomain::ErptSeed, index), params.sigma);
    sample.start_iteration(true);
    let mut seed = target.evaluate(&mut sample);
    stats.manifold += seed.take_manifold();
    sample.accept();
    if !seed.is_valid() {
        stats.invalid += 1;
        return stats;
    }
    let c = seed.f as f64;
    if c <= 0.0 || !(params.quantum > 0.0) {
        return stats;
    }
    stats.lit = 1;
    let mut rng = pcg(derive_seed(params.seed, SeedDomain::ErptChain, index));
    let lambda = c / params.quantum;
    stats.max_lambda = lambda;
    let cap = params.max_chains as f64;
    let (m, expected) = if lambda >= cap {
        stats.capped = 1;
        (params.max_chains, cap)
    } else {
        ((lambda + uniform_f64(&mut rng)).floor() as u32, lambda)
    };
    let w = c / (params.chain_length as f64 * expected);
    for _ in 0..m {
        let key = rng.next_u64();
        let mut chain = Walk { sample: sample.clone(), current: seed.clone(), rng: pcg(mix64(key)), w };
        chain.sample.reseed(key);
        for _ in 0..params.chain_length {
            chain.step(target, &mut stats, splat);
        }
        stats.chains += 1;
    }
    stats
}

/// One chain of a seed: its sample, current state, acceptance generator and deposit per step.
struct Walk {
    sample: PrimarySample,
    current: Evaluation,
    rng: rand_pcg::Pcg32,
    w: f64,
}

impl Walk {
    /// One small step with its expected-value deposit of total weight `w`.
    fn step<T: Target + ?Sized>(&mut self, target: &T, stats: &mut ErptStats, splat: &mut impl FnMut(Vec2, Rgb)) {
        stats.steps += 1;
        self.sample.start_iteration(false);
        let mut proposal = target.evaluate(&mut self.sample);
        stats.manifold += proposal.take_manifold();
        let f = self.current.f as f64;
        if !proposal.is_valid() {
            stats.invalid += 1;
            self.sample.reject();
            deposit(&self.current, self.w / f, splat);
            return;
        }
        let fp = proposal.f as f64;
        let a = (fp / f).min(1.0);
        if a > 0.0 {
            deposit(&proposal, self.w * a / fp, splat);
        }
        if a < 1.0 {
            deposit(&self.current, self.w * (1.0 - a) / f, splat);
        }
        if a >= 1.0 || uniform_f64(&mut self.rng) < a {
            self.sample.accept();
            self.current = proposal;
            stats.accepted += 1;
        } else {
            self.sample.reject();
        }
    }
}

fn deposit(e: &Evaluation, w: f64, splat: &mut impl FnMut(Vec2, Rgb)) {
    let w = w as f32;
    if w > 0.0 && w.is_finite() {
        for &(p, v) in &e.splats {
            splat(p, v * w);
        }
    }
}
