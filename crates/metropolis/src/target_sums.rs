//! The chains' splat sums kept per target (path depth), with each target's mutation count and the
//! tally of its large steps, so the image can be calibrated by a normalisation refined while the
//! chains run ([`crate::normalisation`]) rather than the bootstrap's alone.
//!
//! Every large step a chain proposes redraws every coordinate uniformly: its f is an independent
//! sample of the same integral b_d as the bootstrap's samples of that target. [`LargeSteps`] counts
//! them and sums f and f^2 as exact fixed-point integers (f with [`SUM_FRAC_BITS`] fractional bits,
//! f^2 with [`SQUARE_FRAC_BITS`]), so any split of the chains into threads, rounds or shards gives
//! the same tally bit for bit, like [`SplatSums`]. An invalid proposal counts as a sample of f = 0,
//! as it does in the bootstrap. A sample of f >= 2^[`MAX_F_BITS`] (far beyond any scene's) or a sum
//! that would overflow is counted in `out_of_range`, and the refinement of that target is then not
//! used (the report says so).
//!
//! [`TargetSums`] holds only the targets whose chains a result covers: chains take their starts
//! target by target ([`crate::starts`]), so a contiguous range of chains (a group or a shard) spans a
//! contiguous run of targets and the layers of all groups together number at most groups + targets.

use crate::splat_sums::SplatSums;
use glam::{DVec3, Vec2};
use pathspace::color::Rgb;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;

/// Fractional bits of the fixed-point sum of f.
pub const SUM_FRAC_BITS: i32 = 64;
/// Fractional bits of the fixed-point sum of f^2.
pub const SQUARE_FRAC_BITS: i32 = 40;
/// A large-step sample of f at or above 2^this is out of range.
pub const MAX_F_BITS: i32 = 40;

/// Count and exact sums of one target's large-step samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct LargeSteps {
    /// Samples (large-step proposals, invalid ones included as f = 0).
    pub count: u64,
    /// Sum of f in units of 2^-[`SUM_FRAC_BITS`].
    pub sum: i128,
    /// Sum of f^2 in units of 2^-[`SQUARE_FRAC_BITS`].
    pub sum_sq: i128,
    /// Bits of the largest f (an f32; non-negative floats order as their bits).
    pub max_bits: u32,
    /// Samples or sums beyond the fixed-point range (the refinement is then not used).
    pub out_of_range: u64,
}

impl LargeSteps {
    /// Adds one sample (NaN, infinite, negative or negative-zero f counts as +0).
    pub fn push(&mut self, f: f32) {
        let f = if f.is_finite() && f > 0.0 { f } else { 0.0 }; // -0.0 too: its bits would top the maximum
        self.count += 1;
        let v = f as f64;
        if v >= 2f64.powi(MAX_F_BITS) {
            self.out_of_range += 1;
            return;
        }
        let s = (v * 2f64.powi(SUM_FRAC_BITS)).round() as i128;
        let q = (v * v * 2f64.powi(SQUARE_FRAC_BITS)).round() as i128;
        self.add_sums(s, q);
        self.max_bits = self.max_bits.max(f.to_bits());
    }

    fn add_sums(&mut self, s: i128, q: i128) {
        match (self.sum.checked_add(s), self.sum_sq.checked_add(q)) {
            (Some(s), Some(q)) => (self.sum, self.sum_sq) = (s, q),
            _ => self.out_of_range += 1,
        }
    }

    /// Adds another tally (exact: every part is a non-negative integer sum).
    pub fn merge(&mut self, o: &LargeSteps) {
        self.count += o.count;
        self.out_of_range += o.out_of_range;
        self.add_sums(o.sum, o.sum_sq);
        self.max_bits = self.max_bits.max(o.max_bits);
    }

    /// Sum of f in f64.
    pub fn sum_f64(&self) -> f64 {
        self.sum as f64 * 2f64.powi(-SUM_FRAC_BITS)
    }

    /// Sum of f^2 in f64.
    pub fn sum_sq_f64(&self) -> f64 {
        self.sum_sq as f64 * 2f64.powi(-SQUARE_FRAC_BITS)
    }

    /// The largest f.
    pub fn max(&self) -> f64 {
        f32::from_bits(self.max_bits) as f64
    }
}

/// One target's part of a result: its splat sums (unweighted), mutations and large steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetLayer {
    /// Exact splat sums of the chains on this target.
    pub sums: SplatSums,
    /// Mutations those chains ran.
    pub mutations: u64,
    /// Their large-step samples.
    pub large: LargeSteps,
    /// With Kelemen's weights ([`MltSettings::kelemen_weights`](crate::MltSettings)): the exact sums
    /// of the large steps' splats as independent samples, calibrated apart from the chain's.
    pub large_sums: Option<SplatSums>,
}

/// Per-target layers of splat sums over one image; see the module documentation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TargetSums {
    width: u32,
    height: u32,
    layers: BTreeMap<usize, TargetLayer>,
}

impl TargetSums {
    /// No layers over a `width` x `height` image.
    pub fn new(width: u32, height: u32) -> Self {
        Self { width, height, layers: BTreeMap::new() }
    }

    /// Zero layers for each of `targets` (for a round of chains on them), with large-step sums when
    /// `large_sums` (Kelemen's weights).
    pub fn with_targets(width: u32, height: u32, targets: impl IntoIterator<Item = usize>, large_sums: bool) -> Self {
        let mut s = Self::new(width, height);
        for t in targets {
            let l = s.layer_mut(t);
            if large_sums && l.large_sums.is_none() {
                l.large_sums = Some(SplatSums::new(width, height));
            }
        }
        s
    }

    /// Fails unless every layer's sums cover this image (a file read from outside holds what it
    /// holds: [`TargetSums::merge`] and [`TargetSums::image`] need layers of one size).
    pub fn check(&self) -> Result<(), String> {
        for (t, l) in &self.layers {
            let sizes = std::iter::once(&l.sums).chain(l.large_sums.as_ref());
            for s in sizes {
                if (s.width(), s.height()) != (self.width, self.height) {
                    return Err(format!(
                        "target {t} holds sums of a {}x{} image in sums of a {}x{} image",
                        s.width(),
                        s.height(),
                        self.width,
                        self.height
                    ));
                }
            }
        }
        Ok(())
    }

    /// One layer holding `sums` as target 0 (an estimator without targets, e.g. energy
    /// redistribution's deposits).
    pub fn single(sums: SplatSums) -> Self {
        let (width, height) = (sums.width(), sums.height());
        let layer = TargetLayer { sums, mutations: 0, large: LargeSteps::default(), large_sums: None };
        Self { width, height, layers: BTreeMap::from([(0, layer)]) }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The layers, by target.
    pub fn layers(&self) -> &BTreeMap<usize, TargetLayer> {
        &self.layers
    }

    /// Target `t`'s layer, if any chain on it splatted here.
    pub fn layer(&self, t: usize) -> Option<&TargetLayer> {
        self.layers.get(&t)
    }

    /// Target `t`'s layer, created empty if absent.
    pub fn layer_mut(&mut self, t: usize) -> &mut TargetLayer {
        let (w, h) = (self.width, self.height);
        self.layers.entry(t).or_insert_with(|| TargetLayer {
            sums: SplatSums::new(w, h),
            mutations: 0,
            large: LargeSteps::default(),
            large_sums: None,
        })
    }

    /// Adds `value` to target `t`'s layer at raster position `p` (safe from many threads; the layer
    /// must exist, see [`with_targets`](Self::with_targets)).
    pub fn add(&self, t: usize, p: Vec2, value: Rgb) {
        if let Some(l) = self.layers.get(&t) {
            l.sums.add(p, value);
        }
    }

    /// Adds `value` to target `t`'s large-step sums at `p` (ignored without them).
    pub fn add_large(&self, t: usize, p: Vec2, value: Rgb) {
        if let Some(s) = self.layers.get(&t).and_then(|l| l.large_sums.as_ref()) {
            s.add(p, value);
        }
    }

    /// Adds other layers of the same size into these (exact).
    pub fn merge(&mut self, other: &TargetSums) {
        assert_eq!((self.width, self.height), (other.width, other.height), "sums of different sizes");
        for (&t, o) in &other.layers {
            let l = self.layer_mut(t);
            l.sums.merge(&o.sums);
            l.mutations += o.mutations;
            l.large.merge(&o.large);
            if let Some(os) = &o.large_sums {
                l.large_sums.get_or_insert_with(|| SplatSums::new(os.width(), os.height())).merge(os);
            }
        }
    }

    /// Splats dropped (non-finite or out of range) over every layer.
    pub fn dropped(&self) -> u64 {
        self.layers.values().map(|l| l.sums.dropped() + l.large_sums.as_ref().map_or(0, |s| s.dropped())).sum()
    }

    /// Mutations over every layer.
    pub fn mutations(&self) -> u64 {
        self.layers.values().map(|l| l.mutations).sum()
    }

    /// The layers' chain sums added into one (exact), unweighted (large-step sums left out).
    pub fn total(&self) -> SplatSums {
        let mut s = SplatSums::new(self.width, self.height);
        for l in self.layers.values() {
            s.merge(&l.sums);
        }
        s
    }

    /// Per-pixel unweighted sums over every layer, in f64.
    pub fn sums(&self) -> Vec<DVec3> {
        self.total().sums()
    }

    /// The image sum over targets t of `scale(t).0` times target t's chain sums and `scale(t).1`
    /// times its large-step sums (row-major), formed in f64 target by target in index order, so
    /// equal layers give equal images bit for bit.
    pub fn image(&self, scale: impl Fn(usize) -> (f64, f64)) -> Vec<Rgb> {
        let mut image = Vec::with_capacity(self.width as usize * self.height as usize);
        self.for_each_pixel(scale, |p| image.push(p));
        image
    }

    /// Calls `f` with each pixel of [`image`](Self::image)`(scale)` in row-major order, bit for bit
    /// the same values, without forming the image or per-layer buffers.
    pub fn for_each_pixel(&self, scale: impl Fn(usize) -> (f64, f64), f: impl FnMut(Rgb)) {
        self.for_each_pixel_of(scale, 0..self.width as usize * self.height as usize, f)
    }

    /// [`for_each_pixel`](Self::for_each_pixel) over pixels `pixels` (row-major indices) alone.
    pub fn for_each_pixel_of(&self, scale: impl Fn(usize) -> (f64, f64), pixels: Range<usize>, mut f: impl FnMut(Rgb)) {
        let mut parts: Vec<(&SplatSums, f64)> = Vec::new();
        for (&t, l) in &self.layers {
            let (k, kl) = scale(t);
            for (sums, k) in [(Some(&l.sums), k), (l.large_sums.as_ref(), kl)] {
                if let (Some(sums), true) = (sums, k != 0.0) {
                    parts.push((sums, k));
                }
            }
        }
        for p in pixels {
            let mut a = DVec3::ZERO;
            for (sums, k) in &parts {
                a += sums.pixel_sum(p) * *k;
            }
            f(a.as_vec3());
        }
    }

    /// [`drain_pixels_into`](Self::drain_pixels_into) and
    /// [`for_each_pixel_of`](Self::for_each_pixel_of) in one pass over the sums: `f` gets each
    /// pixel of the image of these sums under `scale` (the values they held, bit for bit as
    /// [`image`](Self::image) gives them) while they move into `total`.
    pub fn drain_pixels_with_image(
        &self,
        total: &TargetSums,
        scale: impl Fn(usize) -> (f64, f64),
        pixels: Range<usize>,
        mut f: impl FnMut(Rgb),
    ) {
        let mut parts: Vec<(&SplatSums, &SplatSums, f64)> = Vec::new();
        for (t, l) in &self.layers {
            let (k, kl) = scale(*t);
            let into = total.layers.get(t).expect("drain_counts_into gave every layer");
            parts.push((&l.sums, &into.sums, k));
            if let (Some(ls), Some(to)) = (&l.large_sums, &into.large_sums) {
                parts.push((ls, to, kl));
            }
        }
        for p in pixels {
            let mut a = DVec3::ZERO;
            for &(sums, into, k) in &parts {
                let s = sums.move_pixel(p, into);
                if k != 0.0 {
                    a += s * k;
                }
            }
            f(a.as_vec3());
        }
    }

    /// Adds these layers into `total` (as [`merge`](Self::merge) would) and leaves them zero, with
    /// no mutations and no large steps, ready for the next round of the same chains.
    pub fn drain_into(&mut self, total: &mut TargetSums) {
        self.drain_counts_into(total);
        self.drain_pixels_into(total, 0..self.width as usize * self.height as usize);
    }

    /// The first part of [`drain_into`](Self::drain_into): gives `total` every layer of these,
    /// and moves the mutations, large steps and dropped counts; the sums stay to be moved by
    /// [`drain_pixels_into`](Self::drain_pixels_into).
    pub fn drain_counts_into(&mut self, total: &mut TargetSums) {
        assert_eq!((self.width, self.height), (total.width, total.height), "sums of different sizes");
        for (&t, l) in &mut self.layers {
            let into = total.layer_mut(t);
            into.sums.absorb_dropped(&mut l.sums);
            into.mutations += std::mem::take(&mut l.mutations);
            into.large.merge(&std::mem::take(&mut l.large));
            if let Some(ls) = &mut l.large_sums {
                into.large_sums.get_or_insert_with(|| SplatSums::new(ls.width(), ls.height())).absorb_dropped(ls);
            }
        }
    }

    /// The second part of [`drain_into`](Self::drain_into), after
    /// [`drain_counts_into`](Self::drain_counts_into): moves the sums of pixels `pixels` into
    /// `total`. Disjoint ranges can be moved at once from many threads.
    pub fn drain_pixels_into(&self, total: &TargetSums, pixels: Range<usize>) {
        for (t, l) in &self.layers {
            let into = total.layers.get(t).expect("drain_counts_into gave every layer");
            into.sums.absorb_pixels(&l.sums, pixels.clone());
            if let (Some(ls), Some(to)) = (&l.large_sums, &into.large_sums) {
                to.absorb_pixels(ls, pixels.clone());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_step_tallies_merge_exactly_in_any_grouping() {
        let values: Vec<f32> =
            (0..200u32).map(|i| ((i * 7919) % 1000) as f32 * 1.37e-3 + (i % 3) as f32 * 1e4).collect();
        let mut whole = LargeSteps::default();
        values.iter().for_each(|&f| whole.push(f));
        let (mut a, mut b) = (LargeSteps::default(), LargeSteps::default());
        values[..77].iter().for_each(|&f| a.push(f));
        values[77..].iter().rev().for_each(|&f| b.push(f));
        b.merge(&a);
        assert_eq!(b, whole);
        let sum: f64 = values.iter().map(|&f| f as f64).sum();
        let sq: f64 = values.iter().map(|&f| (f as f64).powi(2)).sum();
        assert!((whole.sum_f64() - sum).abs() < 1e-9 * sum);
        assert!((whole.sum_sq_f64() - sq).abs() < 1e-9 * sq);
        assert_eq!(whole.max(), values.iter().fold(0f32, |m, &f| m.max(f)) as f64);
        let mut odd = LargeSteps::default();
        odd.push(f32::NAN);
        odd.push(-1.0);
        odd.push(1e13);
        assert_eq!((odd.count, odd.sum, odd.out_of_range), (3, 0, 1));
    }

    #[test]
    fn layers_merge_and_scale_per_target() {
        let mut a = TargetSums::with_targets(2, 1, [1, 3], false);
        a.add(1, Vec2::new(0.5, 0.5), Rgb::ONE);
        a.add(3, Vec2::new(1.5, 0.5), Rgb::splat(2.0));
        // Without large-step sums, a large-step splat is ignored.
        a.add_large(3, Vec2::new(0.5, 0.5), Rgb::splat(100.0));
        a.layer_mut(1).mutations = 5;
        let mut b = TargetSums::with_targets(2, 1, [3], true);
        b.add(3, Vec2::new(1.5, 0.5), Rgb::splat(1.0));
        b.add_large(3, Vec2::new(0.5, 0.5), Rgb::splat(4.0));
        b.layer_mut(3).mutations = 2;
        a.merge(&b);
        a.merge(&TargetSums::new(2, 1));
        assert_eq!(a.mutations(), 7);
        let img = a.image(|t| if t == 1 { (10.0, 7.0) } else { (0.5, 0.25) });
        assert_eq!(img, vec![Rgb::splat(11.0), Rgb::splat(1.5)]);
        assert_eq!(a.sums()[1], DVec3::splat(3.0));
        // Draining adds as merging does and leaves zero layers of the same targets.
        let (mut merged, mut drained, mut round) = (a.clone(), a.clone(), b.clone());
        merged.merge(&b);
        let image = round.image(|t| (t as f64, 0.5));
        round.drain_into(&mut drained);
        assert_eq!(drained, merged);
        assert_eq!(round, TargetSums::with_targets(2, 1, [3], true));
        // In one pass with the image, the same.
        let (mut fused, mut round) = (a.clone(), b.clone());
        round.drain_counts_into(&mut fused);
        let mut pixels = Vec::new();
        round.drain_pixels_with_image(&fused, |t| (t as f64, 0.5), 0..2, |p| pixels.push(p));
        assert_eq!((fused, pixels), (merged, image));
        assert_eq!(round, TargetSums::with_targets(2, 1, [3], true));
    }
}
