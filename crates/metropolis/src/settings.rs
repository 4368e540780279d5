//! Settings of the Metropolis stage.
//!
//! | field | meaning | default |
//! |---|---|---|
//! | `mutations_per_pixel` | total mutations = pixels x this | 100 |
//! | `chains` | independent Markov chains | 1000 |
//! | `bootstrap` | bootstrap samples per target, for b and the start states | 100000 |
//! | `large_step_prob` | probability that a proposal redraws every coordinate | 0.3 |
//! | `sigma` | standard deviation of a small step in primary sample space | 0.01 |
//! | `seed` | global seed of every generator | 0 |
//! | `direct_ratio` | samples per pixel of the [direct pass](crate::direct) per mutation per pixel | 1 |
//!
//! In RON (every field optional, unknown fields rejected):
//!
//! ```ron
//! (
//!     mutations_per_pixel: 100,
//!     chains: 1000,
//!     bootstrap: 100000,
//!     large_step_prob: 0.3,
//!     sigma: 0.01,
//!     seed: 0,
//!     direct_ratio: 1.0,
//! )
//! ```

use crate::error::MltError;
use serde::{Deserialize, Serialize};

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
}

impl Default for MltSettings {
    fn default() -> Self {
        Self {
            mutations_per_pixel: 100,
            chains: 1000,
            bootstrap: 100_000,
            large_step_prob: 0.3,
            sigma: 0.01,
            seed: 0,
            direct_ratio: 1.0,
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
        if !(0.0..=1.0).contains(&self.large_step_prob) {
            return bad("large_step_prob must lie in [0, 1]");
        }
        if !(self.sigma > 0.0 && self.sigma.is_finite()) {
            return bad("sigma must be positive and finite");
        }
        if !(self.direct_ratio > 0.0 && self.direct_ratio.is_finite()) {
            return bad("direct_ratio must be positive and finite");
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
        assert!(MltSettings::default().validate().is_ok());
    }
}
