//! Each target's normalisation b_d refined by the chains' large steps, and the per-target
//! calibration of the image.
//!
//! The bootstrap draws N_B independent uniform primary samples of each target; every large step of
//! a chain on that target draws one more ([`LargeSteps`]). Both are samples of the same
//! distribution (f of a uniform primary sample, an invalid state counted as 0), so the
//! inverse-variance combination of their two means, with the common variance they share, is the
//! pooled mean
//!
//!   b_d = (sum_B + sum_L) / (N_B + N_L),
//!
//! which is what [`Normalisation::new`] uses. Weighting the two means by their own sample variances
//! instead would be biased on the heavy-tailed targets this is for: a mean that happens to hold a
//! bright outlier also has the larger sample variance and would be down-weighted, so the combination
//! would be too dark in expectation. The pooled standard error is sqrt(s^2 / (N_B + N_L)) with s^2
//! the pooled sample variance; the effective sample size (sum f)^2 / sum f^2 and the largest
//! sample's share of the sum are over the pooled samples.
//!
//! The image of target d is pixels · b_d · S_d / (M_d · q_d), with S_d its chains' splat sums (each
//! step splats a luminance of exactly 1), M_d their mutations, and q_d the probability that the
//! target has chains at all: 1 for a target owed at least one chain (n b_d / b >= 1 under the
//! bootstrap's b, which systematic resampling then always gives), n b_d / b for a rarer one (it gets
//! one chain with that probability; [`Prior::of`]). Dividing by q_d keeps such a target's light in
//! expectation over renders.
//!
//! Ratio-estimator effect: b_d and S_d come from the same chains (a large step is both a sample of
//! b_d and a proposal that splats), so E[b_d S_d] differs from b_d E[S_d] by their covariance, a
//! relative error of order 1 / N_L that vanishes as the render grows; the bootstrap's own b had the
//! same order-1/N_B effect through the chains' starts. The tests on the analytic targets
//! (`tests/normalisation.rs`) measure the image's mean against the analytic integral over many
//! renders and find no bias at their power.

use crate::bootstrap::{Bootstrap, Estimate};
use crate::run::chains_per_target;
use crate::settings::MltSettings;
use crate::target_sums::{LargeSteps, TargetSums};
use pathspace::color::Rgb;
use serde::{Deserialize, Serialize};

/// What the bootstrap says of one target, and the probability that the target has chains.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TargetPrior {
    /// Bootstrap samples of this target (N_B).
    pub samples: u64,
    /// Their sum of f.
    pub sum: f64,
    /// Their sum of f^2.
    pub sum_sq: f64,
    /// Their largest f.
    pub max: f64,
    /// Probability q_d that the target has chains (see the module documentation).
    pub selection: f64,
}

/// The bootstrap's part of every target's normalisation: a function of the scene and the settings
/// alone, so every shard holds the same one.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Prior {
    /// Per target.
    pub targets: Vec<TargetPrior>,
}

impl Prior {
    /// The prior of `bootstrap` for the chains of `settings`.
    pub fn of(bootstrap: &Bootstrap, settings: &MltSettings) -> Self {
        let counts = chains_per_target(bootstrap, settings);
        let n = settings.chains as f64;
        let targets = bootstrap
            .spread
            .iter()
            .zip(&bootstrap.per_target)
            .zip(&counts)
            .zip(&bootstrap.counts)
            .map(|(((sp, e), &c), &samples)| {
                let owed = if bootstrap.b.mean > 0.0 { n * e.mean / bootstrap.b.mean } else { 0.0 };
                TargetPrior {
                    samples: samples as u64,
                    sum: sp.sum,
                    sum_sq: sp.sum_sq,
                    max: sp.max,
                    selection: if c > 0 && owed < 1.0 { owed } else { 1.0 },
                }
            })
            .collect();
        Self { targets }
    }
}

/// One target's normalisation: the bootstrap's, the large steps', and their pooled combination.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TargetNormalisation {
    /// From the bootstrap alone.
    pub bootstrap: Estimate,
    /// From the large steps alone (zero without any).
    pub large: Estimate,
    /// Large-step samples.
    pub large_samples: u64,
    /// The pooled estimate the image uses.
    pub combined: Estimate,
    /// Effective sample size (sum f)^2 / sum f^2 of the pooled samples.
    pub effective_samples: f64,
    /// The largest pooled sample's share of their sum.
    pub largest_share: f64,
    /// Probability q_d that the target has chains.
    pub selection: f64,
    /// False when the large steps fell out of the fixed-point range and only the bootstrap is used.
    pub refined: bool,
}

/// Every target's normalisation; see the module documentation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Normalisation {
    /// Per target.
    pub targets: Vec<TargetNormalisation>,
}

/// Mean and standard error of `n` samples of sum `s` and sum of squares `q`.
fn estimate(n: f64, s: f64, q: f64) -> Estimate {
    if n <= 0.0 {
        return Estimate::default();
    }
    let mean = s / n;
    let var = if n > 1.0 { ((q - n * mean * mean) / (n - 1.0)).max(0.0) } else { 0.0 };
    Estimate { mean, std_error: (var / n).sqrt() }
}

impl Normalisation {
    /// The normalisation of `prior` refined by the large steps recorded in `sums`.
    pub fn new(prior: &Prior, sums: &TargetSums) -> Self {
        let targets = prior
            .targets
            .iter()
            .enumerate()
            .map(|(t, p)| {
                let large = sums.layer(t).map_or(LargeSteps::default(), |l| l.large);
                Self::target(p, &large)
            })
            .collect();
        Self { targets }
    }

    /// The bootstrap's normalisation alone.
    pub fn bootstrap_only(prior: &Prior) -> Self {
        Self { targets: prior.targets.iter().map(|p| Self::target(p, &LargeSteps::default())).collect() }
    }

    fn target(p: &TargetPrior, large: &LargeSteps) -> TargetNormalisation {
        let bootstrap = estimate(p.samples as f64, p.sum, p.sum_sq);
        let refined = large.out_of_range == 0;
        let (nl, sl, ql) =
            if refined { (large.count as f64, large.sum_f64(), large.sum_sq_f64()) } else { (0.0, 0.0, 0.0) };
        let (n, s, q) = (p.samples as f64 + nl, p.sum + sl, p.sum_sq + ql);
        let max = if refined { p.max.max(large.max()) } else { p.max };
        TargetNormalisation {
            bootstrap,
            large: estimate(nl, sl, ql),
            large_samples: nl as u64,
            combined: estimate(n, s, q),
            effective_samples: if q > 0.0 { s * s / q } else { 0.0 },
            largest_share: if s > 0.0 { max / s } else { 0.0 },
            selection: p.selection,
            refined,
        }
    }

    /// b: the sum of the targets' combined estimates (their errors added in quadrature: the
    /// targets' samples are independent).
    pub fn b(&self) -> Estimate {
        let mean = self.targets.iter().map(|t| t.combined.mean).sum();
        let var: f64 = self.targets.iter().map(|t| t.combined.std_error.powi(2)).sum();
        Estimate { mean, std_error: var.sqrt() }
    }

    /// The factor from target `t`'s splat sums to pixels: pixels · b_t / (`mutations` · q_t), 0
    /// without mutations or light.
    pub fn scale(&self, t: usize, pixels: u64, mutations: u64) -> f64 {
        match self.targets.get(t) {
            Some(n) if mutations > 0 && n.selection > 0.0 => {
                pixels as f64 * n.combined.mean / (mutations as f64 * n.selection)
            }
            _ => 0.0,
        }
    }

    /// The factor from target `t`'s large-step sums (Kelemen's weights) to pixels:
    /// pixels · b'_t / (`mutations` · q_t), with b'_t the bootstrap's b_t the weights were formed
    /// with (a large step's part is an independent-sample estimate and carries no b of its own).
    pub fn large_scale(&self, t: usize, pixels: u64, mutations: u64) -> f64 {
        match self.targets.get(t) {
            Some(n) if mutations > 0 && n.selection > 0.0 => {
                pixels as f64 * n.bootstrap.mean / (mutations as f64 * n.selection)
            }
            _ => 0.0,
        }
    }

    /// The factors of target `t`'s chain and large-step sums.
    fn scales(&self, t: usize, pixels: u64, mutations: u64) -> (f64, f64) {
        (self.scale(t, pixels, mutations), self.large_scale(t, pixels, mutations))
    }

    /// The chains' image of `sums`, each target calibrated by its own mutations.
    pub fn image(&self, sums: &TargetSums) -> Vec<Rgb> {
        let pixels = sums.width() as u64 * sums.height() as u64;
        sums.image(|t| self.scales(t, pixels, sums.layer(t).map_or(0, |l| l.mutations)))
    }

    /// The image of `part` (some of the chains of a whole render or process) as an estimate of the
    /// whole's image on its own: target t calibrated by the whole's mutations on it,
    /// `whole_mutations(t)`, times the whole's mutations `whole_total` over the part's (how the chain
    /// groups' images are compared).
    pub fn part_image(&self, part: &TargetSums, whole_mutations: impl Fn(usize) -> u64, whole_total: u64) -> Vec<Rgb> {
        part.image(self.part_scales(part, whole_mutations, whole_total))
    }

    /// The factors of each target's chain and large-step sums in [`part_image`](Self::part_image),
    /// for [`TargetSums::image`] or [`TargetSums::for_each_pixel`].
    pub fn part_scales<'s>(
        &'s self,
        part: &TargetSums,
        whole_mutations: impl Fn(usize) -> u64 + 's,
        whole_total: u64,
    ) -> impl Fn(usize) -> (f64, f64) + 's {
        let pixels = part.width() as u64 * part.height() as u64;
        let mp = part.mutations();
        let extra = if mp > 0 { whole_total as f64 / mp as f64 } else { 0.0 };
        move |t| {
            let (k, kl) = self.scales(t, pixels, whole_mutations(t));
            (extra * k, extra * kl)
        }
    }
}
