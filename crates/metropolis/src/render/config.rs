//! What a Metropolis render session is built from: the settings, the target, the longest path and
//! the shard (the range of chains this process runs), with the chain groups and the memory estimate
//! they imply.

use super::targets::MltTarget;
use crate::settings::MltSettings;
use pathspace::integrators::manifold::ManifoldSettings;
use std::ops::Range;

/// Independent groups of chains of a render (or of a shard), for R-hat and the error image.
pub const GROUPS: usize = 8;

/// Per-pixel bytes of a render besides its chains' splat-sum layers: the group images, the error and
/// direct-pass images and the image's f64 accumulation (upper bound).
pub const MLT_BYTES_PER_PIXEL: u64 = 384;

/// Per-pixel bytes of one layer of fixed-point splat sums (three 128-bit channels).
pub const LAYER_BYTES_PER_PIXEL: u64 = 48;

/// Upper bound of a render's per-pixel bytes with `targets` targets. The chains' sums are kept per
/// target ([`crate::TargetSums`]) and a group holds only the targets its chains run on; chains take
/// their starts target by target, so the groups hold at most [`GROUPS`] + targets - 1 layers, their
/// merge at most `targets`, and one group's round at most `targets` more: [`LAYER_BYTES_PER_PIXEL`]
/// times [`GROUPS`] + 3 targets, plus [`MLT_BYTES_PER_PIXEL`]. Kelemen's weights (`kelemen`) give
/// every layer a second set of sums, for the large steps.
pub fn bytes_per_pixel(targets: u64, kelemen: bool) -> u64 {
    let layers = (GROUPS as u64).saturating_add(targets.saturating_mul(3));
    let layer = LAYER_BYTES_PER_PIXEL * if kelemen { 2 } else { 1 };
    layer.saturating_mul(layers) + MLT_BYTES_PER_PIXEL
}

/// Shard `index` of `count`: the chains split into `count` contiguous ranges.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which range, from 0.
    pub index: usize,
    /// How many ranges.
    pub count: usize,
}

impl Shard {
    /// The chains of this shard out of `chains`.
    pub fn chains(&self, chains: usize) -> Range<usize> {
        (self.index * chains / self.count)..((self.index + 1) * chains / self.count)
    }
}

/// What a session is built from (besides the scene).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SessionConfig {
    /// Metropolis settings, the seed included.
    pub settings: MltSettings,
    /// What the chains explore.
    pub target: MltTarget,
    /// Longest path, in scattering events.
    pub max_depth: u32,
    /// The chains this process runs (None: all).
    pub shard: Option<Shard>,
    /// Whether the render has a direct pass (true for every image; false renders the chains'
    /// paths alone, e.g. to test them).
    pub direct_pass: bool,
    /// Specular manifold sampling (default off): when on, its class of paths leaves the path
    /// targets and the direct pass or chains of its own render it (the settings' `manifold_pass`,
    /// [`super::manifold`]).
    pub manifold: ManifoldSettings,
}

/// The bytes a render needs, by buffer (upper bounds).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// Per-pixel buffers ([`bytes_per_pixel`] per pixel).
    pub image: u64,
    /// Bytes per pixel counted in `image`.
    pub bytes_per_pixel: u64,
    /// Every chain's state.
    pub chains: u64,
    /// The bootstrap's values (8 bytes per sample and target) and the targets.
    pub bootstrap: u64,
    /// Number of targets counted.
    pub targets: u64,
}

impl MemoryEstimate {
    /// All of it.
    pub fn total(&self) -> u64 {
        self.image.saturating_add(self.chains).saturating_add(self.bootstrap)
    }
}

/// Upper bound of one Markov chain's state (primary sample coordinates and their backup) at
/// `max_depth` bounces; depths past 64 are as rare as Russian roulette makes them and grow on demand.
pub fn chain_bytes(max_depth: u32) -> u64 {
    512 + 2 * 32 * 16 * (max_depth.min(64) as u64 + 2)
}

impl SessionConfig {
    /// A render of `settings` on the default target, to depth `max_depth`, unsharded.
    pub fn new(settings: MltSettings, max_depth: u32) -> Self {
        Self {
            settings,
            target: MltTarget::default(),
            max_depth,
            shard: None,
            direct_pass: true,
            manifold: ManifoldSettings::off(),
        }
    }

    /// The chains this process runs.
    pub fn chain_range(&self) -> Range<usize> {
        self.shard.map_or(0..self.settings.chains, |s| s.chains(self.settings.chains))
    }

    /// Whether this process runs the direct pass: it belongs to the render once, to shard 0 (or to
    /// an unsharded render).
    pub fn runs_direct(&self) -> bool {
        self.direct_pass && self.shard.is_none_or(|s| s.index == 0)
    }

    /// The chain groups: up to [`GROUPS`] contiguous, non-empty ranges of [`chain_range`](Self::chain_range).
    pub fn group_ranges(&self) -> Vec<Range<usize>> {
        let range = self.chain_range();
        let n = range.len();
        let k = GROUPS.min(n.max(1));
        (0..k).map(|g| (range.start + g * n / k)..(range.start + (g + 1) * n / k)).filter(|r| !r.is_empty()).collect()
    }

    /// The memory a render of a `pixels`-pixel image needs.
    pub fn memory(&self, pixels: u64) -> MemoryEstimate {
        let s = &self.settings;
        let class = super::manifold::in_chains(self) as u64;
        let targets = self.target.target_count(self.max_depth) + class;
        let mut per_pixel = bytes_per_pixel(targets, s.kelemen_weights);
        if s.estimator == crate::Estimator::Selective {
            // The base pass's sums, the pilot's five images and the thresholds.
            per_pixel += LAYER_BYTES_PER_PIXEL * (1 + super::selective::PILOT_GROUPS as u64) + 4;
        }
        MemoryEstimate {
            image: pixels.saturating_mul(per_pixel),
            bytes_per_pixel: per_pixel,
            chains: (s.chains as u64).saturating_mul(chain_bytes(self.max_depth)),
            bootstrap: bootstrap_samples(s, pixels, targets)
                .saturating_mul(targets)
                .saturating_mul(8)
                .saturating_add(targets.saturating_mul(64)),
            targets,
        }
    }
}

/// Bootstrap samples per target: the settings' own, at most the pilot's cap, or a selective render's base pass (its
/// bootstrap, [`super::selective`]).
fn bootstrap_samples(s: &MltSettings, pixels: u64, targets: u64) -> u64 {
    if s.estimator == crate::Estimator::Selective {
        let base = super::selective::BasePass::samples_for(s, s.total_mutations(pixels), targets as usize);
        base.max(s.bootstrap as u64)
    } else if s.bootstrap_pilot > 0 {
        // The largest sizes the pilot may choose, or the pilot itself.
        ((s.bootstrap as f64 * s.bootstrap_cap) as u64).max(s.bootstrap_pilot as u64)
    } else {
        s.bootstrap as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_and_groups_cover_the_chains_and_chain_state_is_bounded() {
        let mut c = SessionConfig::new(MltSettings { chains: 10, ..MltSettings::default() }, 5);
        assert_eq!(c.group_ranges().iter().map(|r| r.len()).sum::<usize>(), 10);
        assert_eq!(c.group_ranges().len(), GROUPS);
        c.shard = Some(Shard { index: 2, count: 3 });
        assert_eq!(c.chain_range(), 6..10);
        assert!(!c.runs_direct());
        assert_eq!(chain_bytes(u32::MAX), chain_bytes(64));
        assert!(chain_bytes(1) < chain_bytes(16));
        // Depth 5: five chain targets (depths 1 to 5), 8 + 15 layers of 48 bytes and the rest.
        let m = SessionConfig::new(MltSettings::default(), 5).memory(10);
        assert_eq!((m.targets, m.bytes_per_pixel, m.image), (5, 23 * 48 + 384, 10 * (23 * 48 + 384)));
        let k = SessionConfig::new(MltSettings { kelemen_weights: true, ..MltSettings::default() }, 5).memory(1);
        assert_eq!(k.bytes_per_pixel, 23 * 96 + 384);
    }
}
