//! Settings of the Metropolis stage.
//!
//! | field | meaning | default |
//! |---|---|---|
//! | `mutations_per_pixel` | total mutations = pixels x this | 100 |
//! | `chains` | independent Markov chains | 1000 |
//! | `bootstrap` | bootstrap samples per target, for b and the start states | 100000 |
//! | `bootstrap_pilot` | samples per target of the pilot that sizes each target's bootstrap ([`crate::bootstrap_sizes`]); 0: no pilot, every target takes `bootstrap` | 0 |
//! | `bootstrap_max_share` | with a pilot: the share of b a state as bright as the pilot's brightest may carry | 0.005 |
//! | `bootstrap_cap` | with a pilot: most bootstrap samples of one target, as a multiple of `bootstrap` | 8 |
//! | `large_step_prob` | probability that a proposal redraws every coordinate | 0.3 |
//! | `sigma` | standard deviation of a small step in primary sample space | 0.01 |
//! | `seed` | global seed of every generator | 0 |
//! | `direct_ratio` | samples per pixel of the [direct pass](crate::direct) per mutation per pixel | 1 |
//! | `estimator` | `Chains` (multiplexed chains normalised by b) or `Erpt` ([energy redistribution](crate::erpt)) | `Chains` |
//! | `erpt_chain_length` | small steps of each energy-redistribution chain | 30 |
//! | `erpt_max_chains` | most chains one energy-redistribution seed starts | 16 |
//! | `erpt_chains_per_seed` | chains per seed on average (sets the deposit quantum) | 0.1 |
//! | `kelemen_weights` | large steps also count as independent samples under Kelemen's MIS weights | false |
//! | `selective_threshold` | [selective](crate::render::selective) threshold: tau = this x the pilot's robust tile luminance | 8 |
//! | `selective_base_share` | share of the mutation budget the selective base pass spends | 0.5 |
//! | `selective_pilot_share` | share of the mutation budget the selective pilot spends | 0.05 |
//! | `selective_base` | the selective base pass: `Chains` (the chains' one-strategy samples) or `Bdpt` ([per-pixel BDPT](crate::render::selective_bdpt)) | `Chains` |
//! | `selective_bdpt_ratio` | samples per pixel of the `Bdpt` base pass per mutation per pixel | 0.1 |
//! | `manifold_pass` | with manifold sampling on, where its class is rendered: `Direct` (per pixel) or `Chains` (chains of its own) | `Direct` |
//!
//! In RON (every field optional, unknown fields rejected):
//!
//! ```ron
//! (
//!     mutations_per_pixel: 100,
//!     chains: 1000,
//!     bootstrap: 100000,
//!     bootstrap_pilot: 0,
//!     bootstrap_max_share: 0.005,
//!     bootstrap_cap: 8.0,
//!     large_step_prob: 0.3,
//!     sigma: 0.01,
//!     seed: 0,
//!     direct_ratio: 1.0,
//!     estimator: Chains,
//!     erpt_chain_length: 30,
//!     erpt_max_chains: 16,
//!     erpt_chains_per_seed: 0.1,
//!     kelemen_weights: false,
//!     selective_threshold: 8.0,
//!     selective_base_share: 0.5,
//!     selective_pilot_share: 0.05,
//!     selective_base: Chains,
//!     selective_bdpt_ratio: 0.1,
//!     manifold_pass: Direct,
//! )
//! ```

use crate::error::MltError;
pub use crate::render::selective_bdpt::SelectiveBase;
use serde::{Deserialize, Serialize};

/// How the Metropolis stage estimates the image.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
pub enum Estimator {
    /// Multiplexed chains started from the bootstrap and normalised by its b.
    #[default]
    Chains,
    /// Energy redistribution (Cline, Talbot and Egbert 2005): independent seeds, each spawning short
    /// chains that carry its own energy; see [`crate::erpt`].
    Erpt,
    /// Selective Metropolisation (Bitterli and Jarosz 2019): independent samples keep each splat up
    /// to a per-pixel threshold, chains take the excess; see [`crate::render::selective`].
    Selective,
}

impl Estimator {
    /// Every estimator.
    pub const ALL: [Estimator; 3] = [Estimator::Chains, Estimator::Erpt, Estimator::Selective];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Estimator::Chains => "chains",
            Estimator::Erpt => "erpt",
            Estimator::Selective => "selective",
        }
    }
}

impl std::fmt::Display for Estimator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Estimator {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL.into_iter().find(|e| e.name() == s).ok_or_else(|| format!("unknown estimator {s:?}"))
    }
}

/// Where a render with specular manifold sampling on renders the manifold class (the paths the
/// manifold estimate covers, which every other chain target leaves out): see
/// [`render::manifold`](crate::render::manifold).
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
pub enum ManifoldPass {
    /// Per pixel, in the direct pass, beside the specular-prefix paths (the default).
    #[default]
    Direct,
    /// By chains of their own over the estimate's primary samples: one more target, with its own b
    /// and its share of the chains in proportion to it.
    Chains,
}

impl ManifoldPass {
    /// Both passes.
    pub const ALL: [ManifoldPass; 2] = [ManifoldPass::Direct, ManifoldPass::Chains];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            ManifoldPass::Direct => "direct",
            ManifoldPass::Chains => "chains",
        }
    }
}

impl std::fmt::Display for ManifoldPass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ManifoldPass {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL.into_iter().find(|e| e.name() == s).ok_or_else(|| format!("unknown manifold pass {s:?}"))
    }
}

/// Metropolis settings; see the module documentation for the defaults.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct MltSettings {
    /// Mutations per pixel; the total is pixels times this. Default 100.
    pub mutations_per_pixel: u64,
    /// Number of chains. Default 1000.
    pub chains: usize,
    /// Bootstrap samples per target. Default 100,000.
    pub bootstrap: usize,
    /// Samples per target of an independent pilot that chooses each target's bootstrap size N_d
    /// ([`crate::bootstrap_sizes`]); 0 runs no pilot and every target takes `bootstrap`. Default 0.
    pub bootstrap_pilot: usize,
    /// With a pilot: N_d is chosen so that a state as bright as the pilot's brightest of target d
    /// carries at most this share of b (about this times `chains` chains start on it). Default 0.005.
    pub bootstrap_max_share: f64,
    /// With a pilot: the most samples N_d one target may take, as a multiple of `bootstrap` (at
    /// least 1). Default 8.
    pub bootstrap_cap: f64,
    /// Probability of a large step. Default 0.3.
    pub large_step_prob: f32,
    /// Standard deviation of a small step. Default 0.01.
    pub sigma: f32,
    /// Global seed. Default 0.
    pub seed: u64,
    /// Samples per pixel of the direct pass (the paths with a specular prefix) per mutation per pixel.
    /// Default 1: a direct sample costs a fraction of a mutation (on `ring`, 0.5, 2 and 8 gave
    /// relative errors 0.049, 0.053 and 0.088 after 8 s: the chains' error dominates).
    pub direct_ratio: f64,
    /// The estimator. Default [`Estimator::Chains`].
    pub estimator: Estimator,
    /// Small steps of each energy-redistribution chain. Default 30 (on `door` at 16 s, relative
    /// MSE 0.0092/0.0079 over two seeds against 0.012/0.010 at 100; at one chain per seed, 20, 100
    /// and 500 gave 0.021/0.043, 0.035/0.14 and 0.047/0.062).
    pub erpt_chain_length: u32,
    /// Most chains one energy-redistribution seed starts (a brighter seed's chains deposit more
    /// each). Default 16 (on `door`, 4 and 64 gave 0.047 and 0.077/0.12 against 0.035/0.14).
    pub erpt_max_chains: u32,
    /// Chains an energy-redistribution seed starts on average, before the cap: the deposit quantum
    /// is b / (targets x this). Default 0.1: most seeds start none, so a budget buys ten times the
    /// seeds of one chain per seed (on `door` at length 100, 0.02, 0.1 and 1 gave 0.016, 0.011 and
    /// 0.035/0.14).
    pub erpt_chains_per_seed: f64,
    /// Kelemen's multiple-importance weights for large steps (Kelemen et al. 2002): a large step's
    /// proposal counts both as a Metropolis proposal and as an independent sample of its depth,
    /// each weighted so the two add up to one per path ([`Chain::step_weighted`](crate::Chain::step_weighted)).
    /// Default false (see the README's measurement).
    pub kelemen_weights: bool,
    /// Selective Metropolisation's threshold multiple: a splat landing in pixel p keeps in the base
    /// pass what is at or below tau_p = this x the pilot's robust luminance around p; the chains
    /// take the rest. Default 8 (see the README's measurement).
    pub selective_threshold: f64,
    /// Share of the mutation budget (pixels x `mutations_per_pixel` evaluations) the selective base
    /// pass spends on independent samples; the chains run the rest after the pilot. Default 0.5.
    pub selective_base_share: f64,
    /// Share of the mutation budget the selective pilot spends (it fixes the thresholds). Default 0.05.
    pub selective_pilot_share: f64,
    /// Selective Metropolisation's base pass. Default [`SelectiveBase::Chains`].
    pub selective_base: SelectiveBase,
    /// Samples per pixel of the [`SelectiveBase::Bdpt`] base pass per mutation per pixel (the chains
    /// then run the whole budget after the pilot). Default 0.1.
    pub selective_bdpt_ratio: f64,
    /// With manifold sampling on, where its class is rendered. Default [`ManifoldPass::Direct`].
    pub manifold_pass: ManifoldPass,
}

impl Default for MltSettings {
    fn default() -> Self {
        Self {
            mutations_per_pixel: 100,
            chains: 1000,
            bootstrap: 100_000,
            bootstrap_pilot: 0,
            bootstrap_max_share: 0.005,
            bootstrap_cap: 8.0,
            large_step_prob: 0.3,
            sigma: 0.01,
            seed: 0,
            direct_ratio: 1.0,
            estimator: Estimator::Chains,
            erpt_chain_length: 30,
            erpt_max_chains: 16,
            erpt_chains_per_seed: 0.1,
            kelemen_weights: false,
            selective_threshold: 8.0,
            selective_base_share: 0.5,
            selective_pilot_share: 0.05,
            selective_base: SelectiveBase::Chains,
            selective_bdpt_ratio: 0.1,
            manifold_pass: ManifoldPass::Direct,
        }
    }
}

impl MltSettings {
    /// Checks that every field is in range.
    pub fn validate(&self) -> Result<(), MltError> {
        let bad = |m: &str| Err(MltError::InvalidSettings(m.to_string()));
        if self.chains == 0 {
            return bad("chains must be at least 1");
        }
        if self.bootstrap == 0 {
            return bad("bootstrap must be at least 1");
        }
        if !(self.bootstrap_max_share > 0.0 && self.bootstrap_max_share <= 1.0) {
            return bad("bootstrap_max_share must lie in (0, 1]");
        }
        if !(self.bootstrap_cap >= 1.0 && self.bootstrap_cap.is_finite()) {
            return bad("bootstrap_cap must be finite and at least 1");
        }
        if !(0.0..=1.0).contains(&self.large_step_prob) {
            return bad("large_step_prob must lie in [0, 1]");
        }
        if !(self.sigma > 0.0 && self.sigma.is_finite()) {
            return bad("sigma must be positive and finite");
        }
        if !(self.direct_ratio > 0.0 && self.direct_ratio.is_finite()) {
            return bad("direct_ratio must be positive and finite");
        }
        if self.erpt_chain_length == 0 || self.erpt_max_chains == 0 {
            return bad("erpt_chain_length and erpt_max_chains must be at least 1");
        }
        if !(self.erpt_chains_per_seed > 0.0 && self.erpt_chains_per_seed.is_finite()) {
            return bad("erpt_chains_per_seed must be positive and finite");
        }
        if !(self.selective_threshold > 0.0 && self.selective_threshold.is_finite()) {
            return bad("selective_threshold must be positive and finite");
        }
        let (base, pilot) = (self.selective_base_share, self.selective_pilot_share);
        if !(base > 0.0 && pilot > 0.0 && base + pilot < 1.0) {
            return bad("selective_base_share and selective_pilot_share must be positive and add up to less than 1");
        }
        if !(self.selective_bdpt_ratio > 0.0 && self.selective_bdpt_ratio.is_finite()) {
            return bad("selective_bdpt_ratio must be positive and finite");
        }
        Ok(())
    }

    /// Total mutations for an image of `pixels` pixels.
    pub fn total_mutations(&self, pixels: u64) -> u64 {
        pixels.saturating_mul(self.mutations_per_pixel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn documented_ron_example_parses_to_the_defaults() {
        let doc = include_str!("settings.rs");
        let start = doc.find("```ron\n").unwrap() + 7;
        let end = start + doc[start..].find("//! ```").unwrap();
        let ron_text: String = doc[start..end].lines().map(|l| l.trim_start_matches("//!")).collect();
        let s: MltSettings = ron::from_str(&ron_text).unwrap();
        assert_eq!(s, MltSettings::default());
        assert_eq!(ron::from_str::<MltSettings>("()").unwrap(), MltSettings::default());
        assert!(ron::from_str::<MltSettings>("(sigmaa: 0.1)").is_err());
        assert!(MltSettings { sigma: 0.0, ..Default::default() }.validate().is_err());
        assert!(MltSettings { large_step_prob: 1.5, ..Default::default() }.validate().is_err());
        assert!(MltSettings { chains: 0, ..Default::default() }.validate().is_err());
        assert!(MltSettings { direct_ratio: 0.0, ..Default::default() }.validate().is_err());
        assert!(MltSettings { direct_ratio: f64::NAN, ..Default::default() }.validate().is_err());
        assert!(MltSettings { erpt_chain_length: 0, ..Default::default() }.validate().is_err());
        assert!(MltSettings { erpt_chains_per_seed: 0.0, ..Default::default() }.validate().is_err());
        assert_eq!("erpt".parse::<Estimator>(), Ok(Estimator::Erpt));
        assert_eq!("selective".parse::<Estimator>(), Ok(Estimator::Selective));
        assert_eq!("chains".parse::<ManifoldPass>(), Ok(ManifoldPass::Chains));
        assert_eq!(
            ron::from_str::<MltSettings>("(manifold_pass: Chains)").unwrap().manifold_pass,
            ManifoldPass::Chains
        );
        assert!(ron::from_str::<MltSettings>("(manifold_pass: Both)").is_err());
        assert!(MltSettings { selective_base_share: 0.96, ..Default::default() }.validate().is_err());
        assert!(MltSettings { selective_bdpt_ratio: 0.0, ..Default::default() }.validate().is_err());
        assert_eq!("bdpt".parse::<SelectiveBase>(), Ok(SelectiveBase::Bdpt));
        assert!(MltSettings { selective_threshold: 0.0, ..Default::default() }.validate().is_err());
        assert!(MltSettings { bootstrap_max_share: 0.0, ..Default::default() }.validate().is_err());
        assert!(MltSettings { bootstrap_cap: 0.5, ..Default::default() }.validate().is_err());
        assert!(MltSettings::default().validate().is_ok());
    }
}
