//! The rendering targets: pathspace's path evaluators seen as functions of the primary sample.
//!
//! - [`MltTarget::Multiplexed`] (default): one target per path depth d; each state picks one
//!   bidirectional strategy of that depth from its numbers and contributes it MIS-weighted, times the
//!   number of strategies (Hachisuka et al. 2014; pbrt-v4's MLT).
//! - [`MltTarget::Bdpt`]: one target whose state is a full bidirectional sample, all strategies.
//! - [`MltTarget::Pt`]: one target whose state is a path-traced sample (Kelemen et al. 2002).
//!
//! In every case f is the luminance of the sum of the state's splats, and the splats cover the whole
//! image (the raster position is part of the state).
//!
//! The targets carry paths of depth 1 and more. Depth 0, the emitters the camera sees directly, is
//! left to an ordinary per-pixel estimator ([`direct_estimator`]): it costs one ray per sample, and
//! estimating it through the bootstrap instead makes b (and so the image's brightness) noisy, since
//! only the few states that land on a light carry it.
//!
//! Settings come from the command line (`--mlt-target multiplexed|bdpt|pt`, `--max-depth`); a scene
//! needs nothing extra.

use crate::target::{Evaluation, Target};
use pathspace::integrators::bdpt::{evaluate_full_from, evaluate_strategy, BdptSettings, PathContribution};
use pathspace::integrators::pt::{self, PtSettings};
use pathspace::sampling::Sampler;
use pathspace::scene::Scene;
use std::sync::atomic::{AtomicU64, Ordering};

/// Which evaluator the chains explore.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum MltTarget {
    /// One depth per chain, one strategy per state (the default).
    Multiplexed,
    /// Full bidirectional samples.
    Bdpt,
    /// Unidirectional path tracing.
    Pt,
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Strategy(u32),
    Full(BdptSettings),
    Unidirectional(PtSettings),
}

/// One rendering target; counts the rays its evaluations trace.
#[derive(Debug)]
pub struct RenderTarget<'a> {
    scene: &'a Scene,
    kind: Kind,
    rays: AtomicU64,
}

impl<'a> RenderTarget<'a> {
    /// Rays traced by this target's evaluations so far.
    pub fn rays(&self) -> u64 {
        self.rays.load(Ordering::Relaxed)
    }

    /// The path depth of a multiplexed target.
    pub fn depth(&self) -> Option<u32> {
        match self.kind {
            Kind::Strategy(d) => Some(d),
            _ => None,
        }
    }
}

/// The targets of `kind` for `scene` with paths of 1 to `max_depth` scattering events: one per depth
/// for the multiplexed target, else one. Empty when `max_depth` is 0.
pub fn render_targets(scene: &Scene, kind: MltTarget, max_depth: u32) -> Vec<RenderTarget<'_>> {
    let make = |kind| RenderTarget { scene, kind, rays: AtomicU64::new(0) };
    if max_depth == 0 {
        return Vec::new();
    }
    match kind {
        MltTarget::Multiplexed => (1..=max_depth).map(|d| make(Kind::Strategy(d))).collect(),
        MltTarget::Bdpt => vec![make(Kind::Full(BdptSettings { max_depth }))],
        MltTarget::Pt => {
            vec![make(Kind::Unidirectional(PtSettings { max_depth, min_depth: 1, ..PtSettings::default() }))]
        }
    }
}

/// The per-pixel estimator of depth 0 (emitters seen directly) that completes the chains' image.
pub fn direct_estimator() -> pathspace::integrators::pt::PathTracer {
    pathspace::integrators::pt::PathTracer { settings: PtSettings { max_depth: 0, ..PtSettings::default() } }
}

impl Target for RenderTarget<'_> {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        let c: PathContribution = match self.kind {
            Kind::Strategy(depth) => evaluate_strategy(self.scene, depth, None, sampler),
            Kind::Full(settings) => evaluate_full_from(self.scene, &settings, 1, sampler),
            Kind::Unidirectional(settings) => pt::evaluate(self.scene, &settings, sampler),
        };
        self.rays.fetch_add(c.rays.extension + c.rays.shadow, Ordering::Relaxed);
        Evaluation { f: c.contribution, splats: c.splats }
    }
}

/// Samples per pixel of the depth-0 pass (one ray per sample): at least 64, and at least 2^22
/// samples over the image, so small images get a precise depth 0 too (a second or so of rays).
pub fn direct_spp(pixels: u64) -> u32 {
    (1u64 << 22).div_ceil(pixels.max(1)).clamp(64, 1 << 16) as u32
}

/// The depth-0 image, emitters seen directly, from [`direct_estimator`] with seeds of its own; it
/// completes the chains' image of depths 1 and more.
pub fn direct_image(scene: &Scene, seed: u64) -> Vec<pathspace::color::Rgb> {
    let mut film = pathspace::film::Film::new(scene.camera.width, scene.camera.height);
    let progress = pathspace::integrators::Progress::default();
    let spp = direct_spp(scene.camera.width as u64 * scene.camera.height as u64);
    let _ = pathspace::integrators::render_pass(
        scene,
        &direct_estimator(),
        seed ^ 0xd1ec_7000,
        0,
        spp,
        &mut film,
        &progress,
    );
    let s = 1.0 / spp as f64;
    film.image(s, s)
}
