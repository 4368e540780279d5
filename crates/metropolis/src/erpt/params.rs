//! The parameters of an energy-redistribution render: the deposit quantum e, the chain length L,
//! the cap on chains per seed, and how many seeds a mutation budget buys.

use crate::settings::MltSettings;
use serde::{Deserialize, Serialize};

/// What every seed's chains need to know, fixed for a render.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ErptParams {
    /// Global seed.
    pub seed: u64,
    /// Number of targets D (seed j of target d has index j · D + d).
    pub targets: usize,
    /// Deposit quantum e: seed j expects c_j / e chains.
    pub quantum: f64,
    /// Small steps per chain (L).
    pub chain_length: u32,
    /// Most chains per seed.
    pub max_chains: u32,
    /// Standard deviation of a small step.
    pub sigma: f64,
}

impl ErptParams {
    /// The parameters for `targets` targets whose bootstrap normalisation (summed over targets) is
    /// `b`: e = b / (D · `erpt_chains_per_seed`), so a seed of average brightness starts that many
    /// chains on average (a pilot independent of the seeds: any positive e keeps the image
    /// unbiased).
    pub fn new(settings: &MltSettings, targets: usize, b: f64) -> Self {
        let d = targets.max(1) as f64;
        Self {
            seed: settings.seed,
            targets,
            quantum: b / (d * settings.erpt_chains_per_seed),
            chain_length: settings.erpt_chain_length,
            max_chains: settings.erpt_max_chains,
            sigma: settings.sigma as f64,
        }
    }

    /// Nominal chain steps per seed index j (over every target): D · chains per seed · L, at least
    /// 1. A mutation budget buys total / this seed indices; the direct pass is paced by it.
    pub fn steps_per_seed(settings: &MltSettings, targets: usize) -> u64 {
        let s = targets as f64 * settings.erpt_chains_per_seed * settings.erpt_chain_length as f64;
        (s.round() as u64).max(1)
    }

    /// Seed indices a budget of `mutations` chain steps buys (at least 1).
    pub fn seeds_for(settings: &MltSettings, targets: usize, mutations: u64) -> u64 {
        mutations.div_ceil(Self::steps_per_seed(settings, targets)).max(1)
    }
}
