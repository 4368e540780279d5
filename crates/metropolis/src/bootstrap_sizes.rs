//! Bootstrap sizes per target decided by an independent pilot.
//!
//! With `bootstrap_pilot` P > 0, a pilot of P uniform primary samples per target, evaluated under
//! its own seed ([`pilot_seed`]: the render seed hashed into a key no bootstrap state uses), decides
//! how many bootstrap samples N_d each target d gets:
//!
//!   N_d = clamp(ceil(f_max,d / (b_pilot x s)), N, cap x N)
//!
//! with f_max,d the pilot's largest sample of target d, b_pilot the pilot's b (the sum of its
//! per-target means), s = `bootstrap_max_share`, N = `bootstrap` and cap = `bootstrap_cap`. A state
//! of value f_max among N_d bootstrap samples carries f_max / N_d of b_d, so f_max / (N_d b) of b:
//! the rule asks that a state as bright as the pilot's brightest carry at most s of b, so that at
//! most about s x chains chains start on it. Targets whose light is spread over many samples keep
//! N; those whose light rests on a few get up to cap x N.
//!
//! Unbiasedness: N_d is a deterministic function of the pilot alone, and the pilot's samples never
//! enter b. The bootstrap of target d then draws N_d samples under the render's own seed, keyed as
//! ever (state i of target d is key i D + d), independent of the pilot. Given the pilot, each b_d
//! is the mean of N_d independent samples of the same integral, so E[b_d | pilot] = I_d for every
//! pilot, hence E[b_d] = I_d. (Pooling the pilot's samples into b_d instead would be biased: a
//! pilot that drew a bright sample also asks for a large N_d, which dilutes that very sample, so
//! the pooled mean would be too dark in expectation; `tests/bootstrap_sizes.rs` shows it.)
//!
//! If the pilot finds no light at all, every target keeps N (the report shows the sizes used).
//! The pilot costs P evaluations per target; its figures and the chosen N_d are reported per depth.

use crate::bootstrap::{Bootstrap, Spread};
use crate::error::MltError;
use crate::settings::MltSettings;
use crate::target::Target;
use pathspace::sampling::{derive_seed, SeedDomain};

/// What the pilot found of one target and the bootstrap size it chose.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SizeChoice {
    /// The pilot's samples of this target: sum, sum of squares and largest.
    pub pilot: Spread,
    /// Bootstrap samples chosen for this target (N_d).
    pub samples: usize,
}

/// The pilot's outcome: per target, its spread and the bootstrap size chosen.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BootstrapSizes {
    /// Pilot samples per target (P).
    pub pilot_samples: usize,
    /// The pilot's b (sum of its per-target means; 0 if it found no light).
    pub pilot_b: f64,
    /// Per target.
    pub targets: Vec<SizeChoice>,
}

/// The seed the pilot's states are keyed under: the render seed hashed with a bootstrap index no
/// bootstrap state takes (states are keyed i D + d < N D), so pilot and bootstrap never share a key.
pub fn pilot_seed(seed: u64) -> u64 {
    derive_seed(seed, SeedDomain::Bootstrap, u64::MAX)
}

impl BootstrapSizes {
    /// Runs the pilot of `settings.bootstrap_pilot` samples per target (which must be positive) and
    /// chooses each target's bootstrap size.
    pub fn choose<T: Target>(targets: &[T], settings: &MltSettings) -> Self {
        let pilot_settings = MltSettings {
            seed: pilot_seed(settings.seed),
            bootstrap: settings.bootstrap_pilot,
            bootstrap_pilot: 0,
            ..*settings
        };
        let p = settings.bootstrap_pilot;
        match Bootstrap::new(targets, &pilot_settings) {
            Ok(pilot) => Self::from_spread(&pilot.spread, p, settings),
            Err(_) => Self::from_spread(&vec![Spread::default(); targets.len()], p, settings),
        }
    }

    /// The sizes the rule of the module documentation chooses from the pilot's per-target `spread`
    /// over `pilot_samples` samples each.
    pub fn from_spread(spread: &[Spread], pilot_samples: usize, settings: &MltSettings) -> Self {
        let p = pilot_samples.max(1) as f64;
        let pilot_b: f64 = spread.iter().map(|s| s.sum / p).sum();
        let n = settings.bootstrap;
        let most = (settings.bootstrap_cap * n as f64).floor().max(n as f64);
        let targets = spread
            .iter()
            .map(|sp| {
                let wanted =
                    if pilot_b > 0.0 { (sp.max / (pilot_b * settings.bootstrap_max_share)).ceil() } else { 0.0 };
                let samples = wanted.clamp(n as f64, most) as usize;
                SizeChoice { pilot: *sp, samples }
            })
            .collect();
        Self { pilot_samples, pilot_b, targets }
    }

    /// The chosen sizes, per target.
    pub fn samples(&self) -> Vec<usize> {
        self.targets.iter().map(|t| t.samples).collect()
    }
}

/// Each target's bootstrap size under `settings`: `settings.bootstrap` for every target without a
/// pilot, the pilot's choice with one.
pub fn bootstrap_sizes<T: Target>(
    targets: &[T],
    settings: &MltSettings,
) -> Result<(Vec<usize>, Option<BootstrapSizes>), MltError> {
    settings.validate()?;
    if settings.bootstrap_pilot == 0 || targets.is_empty() {
        return Ok((vec![settings.bootstrap; targets.len()], None));
    }
    let sizes = BootstrapSizes::choose(targets, settings);
    Ok((sizes.samples(), Some(sizes)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rule_keeps_spread_targets_and_grows_concentrated_ones_up_to_the_cap() {
        let s = MltSettings { bootstrap: 1000, bootstrap_max_share: 0.01, bootstrap_cap: 4.0, ..Default::default() };
        // Pilot of 100 samples: b_pilot = (50 + 50) / 100 = 1.
        let spread = [
            Spread { sum: 50.0, sum_sq: 30.0, max: 1.0 },   // wants 100: keeps 1000
            Spread { sum: 40.0, sum_sq: 300.0, max: 20.0 }, // wants 2000
            Spread { sum: 10.0, sum_sq: 100.0, max: 10.0 }, // wants 1000 exactly
        ];
        let sizes = BootstrapSizes::from_spread(&spread, 100, &s);
        assert_eq!(sizes.samples(), vec![1000, 2000, 1000]);
        let huge = [Spread { sum: 100.0, sum_sq: 1e4, max: 100.0 }];
        assert_eq!(BootstrapSizes::from_spread(&huge, 100, &s).samples(), vec![4000]);
        let dark = [Spread::default(); 2];
        assert_eq!(BootstrapSizes::from_spread(&dark, 100, &s).samples(), vec![1000, 1000]);
        assert_ne!(pilot_seed(3), 3);
    }
}
