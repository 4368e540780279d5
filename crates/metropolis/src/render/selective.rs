//! Selective Metropolisation (`--mlt-estimator selective`; after Bitterli and Jarosz 2019,
//! "Selectively Metropolised Monte Carlo light transport simulation"): independent samples render
//! the light they sample well, Markov chains render only what they sample badly, the outliers.
//!
//! # The three passes
//!
//! 1. **Pilot.** [`Pilot::run`] draws `selective_pilot_share` (default 5%) of pixels x
//!    `mutations_per_pixel` uniform primary samples, split evenly over the depth targets, each
//!    evaluated once as a large step would be (the chains' strategies), under keys of its own
//!    ([`pilot_seed`]). Its splats go to [`PILOT_GROUPS`] independent images (sample j to group
//!    j mod 5). The image is cut into square tiles of side s, the smallest power of two giving every
//!    tile of every group at least [`PILOT_SAMPLES_PER_TILE`] samples of each depth on average; a
//!    tile's statistic is the **median over the five groups** of its mean pixel luminance, so one
//!    bright outlier in one group moves nothing. The threshold of pixel p is tau_p =
//!    `selective_threshold` (default 8) x the statistic of p's tile ([`Thresholds`]). A camera-side
//!    splat landing in p has the depth's image value at p as its mean, so tau_p reads "eight times
//!    what this region looks like". Nothing the pilot drew enters the image: for the passes below
//!    tau is a fixed function of the pixel, chosen independently of them.
//! 2. **Base pass.** [`BasePass::run`] draws `selective_base_share` (default 50%) of the budget in
//!    further uniform samples, again split evenly over the depths. Each splat (p, v) is cut by
//!    [`split`] at the threshold of the pixel it lands on: with l = luminance(v), the excess is
//!    e = v max(0, 1 - tau_p / l) and the base keeps v - e, i.e. min(l, tau_p) of its luminance
//!    (both parts keep the chroma of v). The base parts go to exact sums, and the base's image is
//!    pixels / N x those sums (N samples per depth). Sample (i, d) is keyed as bootstrap state
//!    i D + d, and its excess f* is that state's bootstrap value: the base pass **is** the chains'
//!    bootstrap ([`Bootstrap::from_values`](crate::Bootstrap::from_values)), so the chains start on
//!    the base pass's own outliers (the paper's fireflies as seeds), drawn in proportion to f* by
//!    the systematic resampling of the multiplexed chains.
//! 3. **Chains** on the excess. Each depth's target becomes f*(x) = luminance of the sum of x's
//!    excess splats ([`RenderTarget::with_threshold`]), zero wherever no splat passes its
//!    threshold. Chains, expected-value splats and the per-depth calibration are the multiplexed
//!    chains', on f*, for the mutations left of the budget after the pilot and the base pass.
//!
//! # Why the image is unbiased and calibrated to the path tracer
//!
//! For depth d let I_d = pixels x E_u[x's splats, per pixel] over uniform primary samples u: the
//! image the multiplexed chains estimate and the tests compare with the path tracer. With tau
//! fixed every splat is exactly v = (v - e) + e, so I_d = B_d + E_d, B_d = pixels x E_u[base
//! parts], E_d = pixels x E_u[excess parts]: nothing is counted twice or lost (up to one f32
//! subtraction's rounding per splat).
//!
//! - B_d: the base pass is a plain average of independent uniform samples: unbiased for B_d.
//! - E_d: a chain on f* visits x in proportion to f*(x) / b*_d, b*_d = E_u[f*], and splats e / f*
//!   per step (luminance 1 per step), so pixels x b*_d x (its splat sums) / M_d converges to E_d as
//!   the plain chains' image does. b*_d comes from the base pass (every base sample's f* is an
//!   unbiased sample of it: N of them, typically millions, where the plain chains' bootstrap has
//!   100,000) pooled with the chains' own large steps by their counts ([`crate::normalisation`]).
//!   Its expectation is b*_d; the covariance of b*_d with the splat sums (through the starts and the
//!   large steps) is the O(1/N) ratio effect the plain chains have with their bootstrap, here with
//!   a far larger N. A depth whose base samples have no excess at all has no chains and b*_d = 0:
//!   its excess is then estimated as 0, which is the pooled mean of its samples; the chance q_d
//!   that a rare depth draws a chain is divided out as for the plain chains.
//! - The direct pass (specular prefixes, direct light) is the chains estimator's, paced by the
//!   whole budget: at equal mutations per pixel both estimators have the same direct pass.
//!
//! So image = base + chains on the excess + direct pass has the expectation of the chains
//! estimator's image, which the suite checks against the path tracer; and a planted bright path is
//! at most tau_p in the base and, above it, a chain target whose normalisation rests on N samples
//! (the tests in `tests/selective.rs` of this crate and `tests/suite/selective.rs`).
//!
//! With `selective_base: Bdpt` the base pass is per-pixel BDPT instead, every strategy cut at its
//! landing pixel's threshold, and the chains take their own bootstrap of the excess
//! ([`super::selective_bdpt`]); what follows describes the default base.
//!
//! Budget (equal work with the other estimators): pilot + base pass + chain mutations =
//! pixels x `mutations_per_pixel` evaluations; `bootstrap` is unused (the base pass is the
//! bootstrap). Resume, shards and time budgets are refused before rendering: the session state
//! holds no base pass, and the passes split a mutation budget.

pub use super::selective_bdpt::SelectiveBase;
use super::targets::RenderTarget;
use crate::primary_sample::PrimarySample;
use crate::settings::MltSettings;
use crate::splat_sums::SplatSums;
use crate::target::{Evaluation, Target};
use glam::Vec2;
use pathspace::color::{luminance, Rgb};
use pathspace::integrators::manifold::ManifoldCounters;
use pathspace::sampling::{derive_seed, mix64, Sampler, SeedDomain};
use rayon::prelude::*;

/// Independent pilot images whose median makes the threshold statistic.
pub const PILOT_GROUPS: usize = 5;
/// Samples a pilot tile should receive per group, on average (sets the tile size).
pub const PILOT_SAMPLES_PER_TILE: f64 = 64.0;
/// Samples evaluated per parallel task of the pilot and the base pass.
const CHUNK: u64 = 256;

/// What the render seed is mixed with for the pilot's keys.
const PILOT_TAG: u64 = 0x5e1e_c71e_0b11_0700;

/// The key of pilot sample `index` (= j x D + d) under the render seed `seed`: the bootstrap domain
/// under a seed of its own, apart from the bootstrap's and the base pass's keys.
pub fn pilot_seed(seed: u64, index: u64) -> u64 {
    derive_seed(mix64(seed ^ PILOT_TAG), SeedDomain::Bootstrap, index)
}

/// Per-pixel thresholds tau_p (luminance of one splat).
#[derive(Clone, Debug, PartialEq)]
pub struct Thresholds {
    width: u32,
    height: u32,
    tau: Vec<f32>,
    /// Side of the pilot's tiles in pixels.
    pub tile: u32,
}

impl Thresholds {
    /// The same threshold `tau` everywhere (tests).
    pub fn uniform(width: u32, height: u32, tau: f32) -> Self {
        Self { width, height, tau: vec![tau; width as usize * height as usize], tile: 1 }
    }

    /// The threshold of the pixel holding raster position `p` (infinite off the image: such
    /// splats are dropped by the sums anyway and stay in the base).
    pub fn at(&self, p: Vec2) -> f32 {
        pathspace::film::pixel_index(p, self.width, self.height).map_or(f32::INFINITY, |i| self.tau[i])
    }

    /// Every pixel's threshold, row-major.
    pub fn values(&self) -> &[f32] {
        &self.tau
    }

    /// Every threshold times `k`.
    pub fn scaled(&self, k: f32) -> Self {
        Self { tau: self.tau.iter().map(|t| t * k).collect(), ..self.clone() }
    }
}

/// The excess of splat `v` over threshold `tau`: v max(0, 1 - tau / luminance(v)); the base keeps
/// v minus it.
#[inline]
pub fn excess(v: Rgb, tau: f32) -> Rgb {
    let l = luminance(v);
    if l > tau && l > 0.0 && l.is_finite() {
        v * (1.0 - tau / l)
    } else {
        Rgb::ZERO
    }
}

/// `e` cut at `thresholds`: (the base parts of every splat, the evaluation of the excess with f* the
/// luminance of its sum). An invalid `e` stays invalid in the excess and keeps nothing in the base.
pub fn split(e: Evaluation, thresholds: &Thresholds) -> (Vec<(Vec2, Rgb)>, Evaluation) {
    if !e.is_valid() {
        return (Vec::new(), Evaluation { f: e.f, splats: Vec::new(), manifold: e.manifold });
    }
    let mut base = Vec::with_capacity(e.splats.len());
    let mut over = Vec::new();
    let mut total = Rgb::ZERO;
    for (p, v) in e.splats {
        let x = excess(v, thresholds.at(p));
        if x == Rgb::ZERO {
            base.push((p, v));
        } else {
            base.push((p, v - x));
            over.push((p, x));
            total += x;
        }
    }
    let f = if over.is_empty() { 0.0 } else { luminance(total).max(0.0) };
    (base, Evaluation { f, splats: over, manifold: e.manifold })
}

/// A target seen whole, before any threshold: what the pilot and the base pass evaluate.
pub trait WholeTarget: Sync {
    /// The whole evaluation of the primary sample read through `sampler`.
    fn evaluate_whole(&self, sampler: &mut dyn Sampler) -> Evaluation;

    /// The film's splats for the (unfiltered) splats of an evaluation: through the camera's pixel
    /// filter for a scene, as they are for a target without one. The partition is cut on the
    /// unfiltered splats and each part filtered after, which keeps it exact (filtering is linear).
    fn film_splats(&self, splats: Vec<(Vec2, Rgb)>) -> Vec<(Vec2, Rgb)> {
        splats
    }
}

impl WholeTarget for RenderTarget<'_> {
    fn evaluate_whole(&self, sampler: &mut dyn Sampler) -> Evaluation {
        RenderTarget::evaluate_whole(self, sampler)
    }

    fn film_splats(&self, splats: Vec<(Vec2, Rgb)>) -> Vec<(Vec2, Rgb)> {
        RenderTarget::film_splats(self, splats)
    }
}

impl WholeTarget for crate::analytic::Analytic {
    fn evaluate_whole(&self, sampler: &mut dyn Sampler) -> Evaluation {
        self.evaluate(sampler)
    }
}

impl<T: WholeTarget> WholeTarget for &T {
    fn evaluate_whole(&self, sampler: &mut dyn Sampler) -> Evaluation {
        (**self).evaluate_whole(sampler)
    }

    fn film_splats(&self, splats: Vec<(Vec2, Rgb)>) -> Vec<(Vec2, Rgb)> {
        (**self).film_splats(splats)
    }
}

/// A target's excess over `thresholds` as a target of its own (what the chains explore; the render
/// session's targets do this themselves through [`RenderTarget::with_threshold`]).
#[derive(Clone, Copy, Debug)]
pub struct Excess<'t, T> {
    /// The whole target.
    pub target: &'t T,
    /// The thresholds.
    pub thresholds: &'t Thresholds,
}

impl<T: WholeTarget> Target for Excess<'_, T> {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        let over = split(self.target.evaluate_whole(sampler), self.thresholds).1;
        Evaluation { f: over.f, splats: self.target.film_splats(over.splats), manifold: over.manifold }
    }
}

/// The whole evaluation of pilot sample `index` (= j x D + d).
fn evaluate<T: WholeTarget>(targets: &[T], seed: u64, index: u64) -> Evaluation {
    let mut ps = PrimarySample::new(pilot_seed(seed, index), 0.0);
    ps.start_iteration(true);
    targets[index as usize % targets.len()].evaluate_whole(&mut ps)
}

/// What the pilot measured.
#[derive(Clone, Debug)]
pub struct Pilot {
    /// Samples per depth.
    pub samples: u64,
    /// The thresholds it fixed.
    pub thresholds: Thresholds,
    /// Invalid samples (dropped).
    pub invalid: u64,
    /// What specular manifold sampling did in its samples.
    pub manifold: ManifoldCounters,
}

impl Pilot {
    /// Pilot samples per depth for a budget of `total` mutations over `depths` targets.
    pub fn samples_for(settings: &MltSettings, total: u64, depths: usize) -> u64 {
        ((settings.selective_pilot_share * total as f64) / depths.max(1) as f64).floor() as u64
    }

    /// Runs the pilot of `samples` per depth on `targets` over a `w` x `h` image; see the module
    /// documentation.
    pub fn run<T: WholeTarget>(targets: &[T], settings: &MltSettings, samples: u64, (w, h): (u32, u32)) -> Self {
        let d = targets.len() as u64;
        let groups: Vec<SplatSums> = (0..PILOT_GROUPS).map(|_| SplatSums::new(w, h)).collect();
        let n = samples * d;
        let (invalid, manifold) = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let (mut bad, mut m) = (0u64, ManifoldCounters::default());
                for index in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let mut e = evaluate(targets, settings.seed, index);
                    m += e.take_manifold();
                    if !e.is_valid() {
                        bad += 1;
                        continue;
                    }
                    let g = &groups[((index / d) % PILOT_GROUPS as u64) as usize];
                    for (p, v) in e.splats {
                        g.add(p, v);
                    }
                }
                (bad, m)
            })
            .reduce(Default::default, |(a, mut m), (b, n)| {
                m += n;
                (a + b, m)
            });
        let thresholds = thresholds(&groups, samples, settings.selective_threshold);
        Self { samples, thresholds, invalid, manifold }
    }
}

/// The thresholds from the pilot's group sums (`samples` per depth over all groups).
fn thresholds(groups: &[SplatSums], samples: u64, multiple: f64) -> Thresholds {
    let (w, h) = (groups[0].width(), groups[0].height());
    let pixels = w as u64 * h as u64;
    let per_group = samples as f64 / PILOT_GROUPS as f64;
    // Samples of every depth land in some pixel: a tile of s^2 pixels gets s^2 / pixels of them.
    let mut tile = 1u32;
    while (tile as f64).powi(2) * per_group / (pixels as f64) < PILOT_SAMPLES_PER_TILE && tile < w.max(h) {
        tile *= 2;
    }
    let (tw, th) = (w.div_ceil(tile), h.div_ceil(tile));
    // Each group's image is pixels / per_group x its sums (per depth); summed over a tile.
    let scale = if per_group > 0.0 { pixels as f64 / per_group } else { 0.0 };
    let mut tiles = vec![[0f64; PILOT_GROUPS]; (tw * th) as usize];
    let mut counts = vec![0u32; (tw * th) as usize];
    for (k, g) in groups.iter().enumerate() {
        for (i, s) in g.sums().iter().enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let t = ((y / tile) * tw + x / tile) as usize;
            tiles[t][k] += pathspace::color::luminance_f64(*s) * scale;
            if k == 0 {
                counts[t] += 1;
            }
        }
    }
    let stat: Vec<f64> = tiles
        .iter()
        .zip(&counts)
        .map(|(t, &c)| {
            let mut v = *t;
            v.sort_by(f64::total_cmp);
            v[PILOT_GROUPS / 2].max(0.0) / c.max(1) as f64
        })
        .collect();
    let tau = (0..pixels as usize)
        .map(|i| {
            let (x, y) = (i as u32 % w, i as u32 / w);
            (multiple * stat[((y / tile) * tw + x / tile) as usize]) as f32
        })
        .collect();
    Thresholds { width: w, height: h, tau, tile }
}

/// The base pass: independent samples keeping each splat up to its pixel's threshold. Sample
/// (i, d) is keyed as bootstrap state i x D + d ([`Bootstrap`](crate::Bootstrap)), so its excess f*
/// is the selective chains' bootstrap value of that state and [`Bootstrap::rebuild`](crate::Bootstrap::rebuild)
/// rebuilds it exactly.
#[derive(Clone, Debug)]
pub struct BasePass {
    /// Exact sums of the base parts.
    pub sums: SplatSums,
    /// Samples per depth.
    pub samples: u64,
    /// Invalid samples (dropped from the base, f* = NaN in the values, as the bootstrap counts them).
    pub invalid: u64,
    /// Which base: `samples` per depth ([`SelectiveBase::Chains`]) or per pixel
    /// ([`SelectiveBase::Bdpt`], whose invalid count is of dropped values and splats).
    pub kind: SelectiveBase,
    /// Rays the pass traced (counted by the BDPT base; 0 for the chains').
    pub rays: u64,
    /// What specular manifold sampling did in its samples.
    pub manifold: ManifoldCounters,
}

impl BasePass {
    /// Base samples per depth for a budget of `total` mutations over `depths` targets (at least 1).
    pub fn samples_for(settings: &MltSettings, total: u64, depths: usize) -> u64 {
        (((settings.selective_base_share * total as f64) / depths.max(1) as f64).floor() as u64).max(1)
    }

    /// Runs `n` samples of every target of `targets` cut at `thresholds` over a `w` x `h` image:
    /// the base pass and every sample's f* (state i x D + d at i x D + d), exact whatever the
    /// threads.
    pub fn run<T: WholeTarget>(
        targets: &[T],
        thresholds: &Thresholds,
        seed: u64,
        n: u64,
        (w, h): (u32, u32),
    ) -> (Self, Vec<f32>) {
        let d = targets.len() as u64;
        let sums = SplatSums::new(w, h);
        let chunks: Vec<(Vec<f32>, ManifoldCounters)> = (0..(n * d).div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut m = ManifoldCounters::default();
                let values = (c * CHUNK..((c + 1) * CHUNK).min(n * d))
                    .map(|index| {
                        let mut ps = PrimarySample::new(derive_seed(seed, SeedDomain::Bootstrap, index), 0.0);
                        ps.start_iteration(true);
                        let target = &targets[(index % d) as usize];
                        let mut e = target.evaluate_whole(&mut ps);
                        m += e.take_manifold();
                        let (base, over) = split(e, thresholds);
                        for (p, v) in target.film_splats(base) {
                            sums.add(p, v);
                        }
                        over.f
                    })
                    .collect();
                (values, m)
            })
            .collect();
        let (mut values, mut manifold) = (Vec::with_capacity((n * d) as usize), ManifoldCounters::default());
        for (v, m) in chunks {
            values.extend(v);
            manifold += m;
        }
        let invalid = values.iter().filter(|f| !(f.is_finite() && **f >= 0.0)).count() as u64;
        (Self { sums, samples: n, invalid, kind: SelectiveBase::Chains, rays: 0, manifold }, values)
    }

    /// A per-pixel base pass of `spp` samples per pixel summed in `sums` ([`SelectiveBase::Bdpt`]),
    /// which traced `rays` rays and whose manifold sampling did `manifold`.
    pub fn per_pixel(sums: SplatSums, spp: u32, rays: u64, manifold: ManifoldCounters) -> Self {
        let invalid = sums.dropped();
        Self { sums, samples: spp as u64, invalid, kind: SelectiveBase::Bdpt, rays, manifold }
    }

    /// The base's image: pixels / samples per depth x its sums, or its sums / samples per pixel
    /// (black without samples).
    pub fn image(&self) -> Vec<Rgb> {
        let per = match self.kind {
            SelectiveBase::Chains => self.sums.width() as f64 * self.sums.height() as f64,
            SelectiveBase::Bdpt => 1.0,
        };
        self.sums.image(if self.samples > 0 { per / self.samples as f64 } else { 0.0 })
    }
}
