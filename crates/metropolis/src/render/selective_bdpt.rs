//! Selective Metropolisation with a per-pixel BDPT base (`--selective-base bdpt`, settings
//! `selective_base: Bdpt`): the base estimator is bidirectional path tracing, as in Bitterli and
//! Jarosz 2019, instead of the chains' own one-strategy samples ([`super::selective`]).
//!
//! # The passes
//!
//! 1. **Pilot**, as for the chains' base ([`Pilot::run`](super::selective::Pilot::run)): it fixes
//!    tau_p from samples under keys of their own, none of which enters the image.
//! 2. **Base pass** ([`run_base`]): `ceil(selective_bdpt_ratio x mutations_per_pixel)` BDPT samples
//!    per pixel, each one camera subpath through the pixel and one light subpath, every strategy
//!    (s, t) of their prefixes (no Russian roulette), as pathspace's [`Bdpt`] renders them. Through
//!    BDPT's cut hook ([`Bdpt::estimate_cut`]) each strategy's MIS-weighted contribution c, landing
//!    at raster point r (the light-tracing point for t = 1, the camera sample's point otherwise), is
//!    cut at tau(t, r) = tau_{pixel of r} (t >= 2) or w tau_{pixel of r} (t = 1), w the camera
//!    window's weight ([`Camera::sample_window`](pathspace::camera::Camera::sample_window); 1 for
//!    the pixel box): the base keeps c - e(c), e(c) = c max(0, 1 - tau / luminance(c)), and adds it
//!    as BDPT adds c (t >= 2 to the pixel with the filter's weight, t = 1 through the filter at r).
//!    Only the chains' paths count here: [`CHAIN_MIN_DEPTH`] scattering events and more, of class
//!    [`CHAIN_PATHS`], outside the manifold class when manifold sampling is on; the shorter and
//!    specular-prefix paths (and the class) are the direct pass's, exactly as for the chains.
//! 3. **Chains on the excess**: the multiplexed target of depth d (n_d = d + 2 strategies) cut at
//!    T_d(p) = n_d w tau_p ([`chain_thresholds`]). A state of strategy (s, t) splats v = n_d c at r
//!    for t = 1 and n_d w c at r for t >= 2, so its excess over T_d is n_d e(c) resp. n_d w e(c) with
//!    e cut at the same tau(t, r) as the base pass: the excess of the very same per-strategy value,
//!    times what the chains' target already multiplies it by, and f is its luminance. The full
//!    bidirectional target (`--mlt-target bdpt`) is the same with n = 1 and every strategy at once.
//!    Bootstrap, starts, large steps and calibration are the plain chains', on that target, for the
//!    mutation budget left after the pilot.
//!
//! # Why base + chains is unbiased
//!
//! Per strategy (s, t) of depth d >= 2, let c(X) be BDPT's value and r(X) its landing point for the
//! state X = (camera subpath prefix of t vertices through raster point r_c, light subpath prefix of
//! s vertices, the numbers the connection reads). The image's share of (s, t) at pixel p is the
//! filtered integral over r of E[c | r], and c = (c - e(c)) + e(c) with e a fixed function of
//! (c, t, r) (tau is fixed before either pass draws a sample). The base averages c - e(c) over
//! independent BDPT samples; the chains estimate the integral of e(c) over the multiplexed
//! primary-sample space. Both are estimates of the same per-strategy value's parts if, given r_c,
//! X has the same distribution in both, and it has:
//!
//! - **Subpaths**: both call [`camera_subpath`](pathspace::integrators::bdpt::camera_subpath) from
//!   r_c and [`light_subpath`](pathspace::integrators::bdpt::light_subpath) (light chosen by power,
//!   then position and direction) on fresh uniform numbers; with no roulette a walk's first k
//!   vertices do not depend on how many it is allowed, so BDPT's prefixes of its
//!   `max_depth + 2`- and `max_depth + 1`-vertex walks have the distribution of the chains' walks of
//!   exactly t and s vertices (each vertex is drawn from the numbers of its own bounce).
//! - **MIS weights and contribution**: both evaluate [`connect`](pathspace::integrators::bdpt::connect)
//!   on the prefixes. What it reads beyond a prefix's stored forward densities, throughputs and delta
//!   flags (identical in both walks) is the endpoints' and their neighbours' reverse densities and
//!   the endpoints' delta flags, which [`mis_weight`](pathspace::integrators::bdpt::mis_weight)
//!   recomputes from the connection (the last vertex's flag and the last two reverse densities are
//!   the ones a longer walk would have set differently). The numbers of the connection (s = 1's
//!   light sample, t = 1's lens point) are fresh uniforms in both: BDPT reads them one strategy after
//!   another from one stream, at an index fixed by the numbers before, so each strategy still reads
//!   independent uniforms.
//! - **Landing point and scale**: BDPT draws r_c in pixel p's filter footprint and weights by the
//!   filter; the chains draw r_c uniformly over the window (the image widened by the filter's margin)
//!   with weight w and splat through the same filter, so both estimate the same filtered integral of
//!   E[c | r] and of its parts. The chains' multiplexing picks (s, t) with probability 1 / n_d and
//!   multiplies by n_d. Class tests (specular prefix, manifold class, depth) are the same predicates
//!   on the same prefixes.
//!
//! So the expectation of the base plus that of the chains is the chains' paths' image, and the
//! direct pass adds the rest as it does for every estimator. Two caveats, both measure-zero in exact
//! arithmetic: the chains evaluate n_d c
//! (and w n_d c) in f32 and cut it at T_d, which differs from n_d e(c) by f32 rounding (a relative
//! 1e-7); and a sample whose throughput turns non-finite is dropped whole by BDPT (a walk past the
//! prefix included) and by the chains only within the prefix: both drop and count such samples,
//! which a finite scene never makes. A depth whose bootstrap finds no excess at all gets no chains
//! (its excess estimated as 0), as for the plain chains' b = 0.
//!
//! The base pass is keyed (seed, pixel, sample) apart from the pilot, the bootstrap, the chains and
//! the direct pass, and summed in exact fixed point, so the image does not depend on the threads.
//!
//! # Measured (not the default)
//!
//! At about equal CPU time with the default chains (`caustic render S --integrator mlt
//! --mutations-per-pixel 100 --threads 1`: door 11 s, ring 5 s, pool 10 s, cornell-caustics at 128
//! wide 8 s), seeds 0 and 1, `caustic compare` against `scenes/refs`, relative MSE:
//!
//! | scene | chains | threshold 1, ratio 0.1 | threshold 64, ratio 0.3 | bdpt |
//! |---|---|---|---|---|
//! | pool | 0.133, 0.210 | 0.237, 0.189 | 0.523, 0.203 | 0.038, 0.038 |
//! | door | 0.0120, 0.0118 | 0.052, 0.055 | 0.049, 0.051 | 0.027, 0.027 |
//! | ring | 0.065, 0.321 | 0.071, 0.337 | 0.057, 0.311 | 0.027, 0.021 |
//! | cornell-caustics | 0.0150, 0.0706 | 0.0106, 0.0546 | 0.0088, 0.0557 | 0.0098, 0.0121 |
//!
//! (mutations per pixel 50/75/75/63 and 30/60/50/40 for door/ring/pool/cornell-caustics; bdpt at
//! 17/150/10/44 samples per pixel, pool's with manifold sampling, which `render.manifold: Auto`
//! then turned on for pt and bdpt but not yet for mlt.) It beats the chains on cornell-caustics
//! only. On ring and cornell-caustics at seed 1 the chains' image and the first column's are 0.021
//! and 0.016 apart (relative MSE of one against the other) while each is 0.32 and 0.055 to 0.07
//! from the reference: the two renders share their bootstrap's primary samples (the same seed,
//! domain and index), so both find and clone the same bright state. The direct pass is not the
//! cause: chains of one seed with the direct pass of another (seeds 0-3) change the error by at
//! most 1.5%, and each tail is one to three pixels holding one bootstrap state's light (27-93% of
//! its depth's b). No choice of base moves that tail. On door what BDPT samples poorly
//! is everywhere, not in outliers: a lower threshold moves the estimate towards the plain chains
//! (0.025 at threshold 0.25, seed 0).

use super::config::SessionConfig;
use super::selective::{excess, BasePass, Thresholds};
use super::targets::{MltTarget, RenderTarget};
use crate::direct::{direct_spp_for, CHAIN_MIN_DEPTH, CHAIN_PATHS};
use crate::error::MltError;
use crate::splat_sums::SplatSums;
use glam::Vec2;
use pathspace::color::Rgb;
use pathspace::integrators::bdpt::{strategy_count, Bdpt, BdptSettings, Cut, StrategyValue};
use pathspace::integrators::{run_bands, Progress, RayStats, SampleOutput};
use pathspace::sampling::{mix64, pixel_seed, IndependentSampler, SeedDomain};
use pathspace::scene::Scene;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Selective Metropolisation's base pass.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
pub enum SelectiveBase {
    /// Independent samples of the chains' own targets, which are also their bootstrap (the default).
    #[default]
    Chains,
    /// Per-pixel bidirectional path tracing, all strategies of one camera and one light subpath.
    Bdpt,
}

impl SelectiveBase {
    /// Every base.
    pub const ALL: [SelectiveBase; 2] = [SelectiveBase::Chains, SelectiveBase::Bdpt];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SelectiveBase::Chains => "chains",
            SelectiveBase::Bdpt => "bdpt",
        }
    }
}

impl std::fmt::Display for SelectiveBase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for SelectiveBase {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| format!("unknown selective base {s:?} (expected chains or bdpt)"))
    }
}

/// What the render seed is mixed with for the base pass's keys.
const BASE_TAG: u64 = 0xb0d9_7ba5_e000_0001;

/// The camera window's weight w: what a chain's camera-side splat carries (1 for the pixel box).
pub fn window_weight(scene: &Scene) -> f32 {
    scene.camera.sample_window(Vec2::ZERO).1
}

/// The threshold the base pass cuts strategy `(t, r)` at: tau_r for t >= 2, w tau_r for t = 1.
fn tau(thresholds: &Thresholds, w: f32, v: &StrategyValue) -> f32 {
    let tau = thresholds.at(v.raster);
    if v.t == 1 {
        tau * w
    } else {
        tau
    }
}

/// What the base keeps of strategy value `v`: c - e(c), cut at tau (t >= 2) or w tau (t = 1).
pub fn base_part(thresholds: &Thresholds, w: f32, v: &StrategyValue) -> Rgb {
    let x = excess(v.value, tau(thresholds, w, v));
    if x == Rgb::ZERO {
        v.value
    } else {
        v.value - x
    }
}

/// The thresholds of the chains' target `target`: n_d w tau for a multiplexed depth d, w tau for
/// the full bidirectional target (see the module documentation).
pub fn chain_thresholds(thresholds: &Thresholds, target: &RenderTarget, w: f32) -> Thresholds {
    let n = target.depth().map_or(1, strategy_count) as f32;
    thresholds.scaled(n * w)
}

/// The cut base pass over `scene` for a session of `config`: see the module documentation.
pub fn run_base(scene: &Scene, config: &SessionConfig, thresholds: &Thresholds) -> BasePass {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let pixels = w as u64 * h as u64;
    let settings = &config.settings;
    let spp = direct_spp_for(settings.selective_bdpt_ratio, settings.total_mutations(pixels), pixels);
    let sums = SplatSums::new(w, h);
    let bdpt = Bdpt { settings: BdptSettings { max_depth: config.max_depth } };
    let window = window_weight(scene);
    let keep = |v: StrategyValue| base_part(thresholds, window, &v);
    let cut = Cut { min_depth: CHAIN_MIN_DEPTH, paths: CHAIN_PATHS, manifold: config.manifold, keep: &keep };
    let key = mix64(settings.seed ^ BASE_TAG);
    let filter = &scene.camera.filter;
    let centre = |i: usize| Vec2::new((i % w as usize) as f32 + 0.5, (i / w as usize) as f32 + 0.5);
    let rays = run_bands(w, h, spp, &Progress::default(), |y0, y1| {
        let (mut rays, mut out) = (RayStats::default(), SampleOutput::default());
        for y in y0..y1 {
            for x in 0..w {
                let pixel = y as u64 * w as u64 + x as u64;
                for k in 0..spp {
                    let mut sampler = IndependentSampler::new(pixel_seed(key, SeedDomain::PixelSample, pixel, k));
                    out.value = Rgb::ZERO;
                    out.rays = RayStats::default();
                    out.splats.clear();
                    bdpt.estimate_cut(scene, (x, y), &mut sampler, &mut out, cut);
                    rays += out.rays;
                    sums.add(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), out.value);
                    for (p, v) in out.splats.drain(..) {
                        if filter.is_pixel_box() || !pathspace::color::is_finite(v) {
                            sums.add(p, v);
                        } else {
                            filter.footprint(p, w, h, |i, f| sums.add(centre(i), v * f));
                        }
                    }
                }
            }
        }
        rays
    })
    .expect("the base pass is never cancelled");
    let rays = rays.into_iter().fold(RayStats::default(), |mut a, b| {
        a += b;
        a
    });
    BasePass::per_pixel(sums, spp, rays.extension + rays.shadow, rays.manifold)
}

/// Refuses what the BDPT base cannot do: the unidirectional target, whose states are no BDPT
/// strategies.
pub fn check(config: &SessionConfig) -> Result<(), MltError> {
    if config.target == MltTarget::Pt {
        return Err(MltError::InvalidSettings(
            "--selective-base bdpt cuts BDPT's strategies, which --mlt-target pt does not evaluate: use multiplexed or bdpt"
                .into(),
        ));
    }
    if super::manifold::in_chains(config) {
        return Err(MltError::InvalidSettings(
            "--selective-base bdpt leaves the manifold class out of its base pass, so it cannot cut that class's chains (--manifold-pass chains): use --manifold-pass direct"
                .into(),
        ));
    }
    Ok(())
}

/// The chains' targets cut at their thresholds ([`chain_thresholds`]).
pub fn cut_targets<'a>(
    targets: Vec<RenderTarget<'a>>,
    scene: &Scene,
    thresholds: &Thresholds,
) -> Vec<RenderTarget<'a>> {
    let w = window_weight(scene);
    targets
        .into_iter()
        .map(|t| {
            let th = Arc::new(chain_thresholds(thresholds, &t, w));
            t.with_threshold(th)
        })
        .collect()
}
