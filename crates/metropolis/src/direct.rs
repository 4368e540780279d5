//! The direct pass: the light of paths with at most one scattering event, estimated per pixel.
//!
//! Emitters seen directly (depth 0) and direct lighting (depth 1: camera, one surface, light) are
//! what an ordinary per-pixel estimator does best: next-event estimation with multiple importance
//! sampling needs a shadow ray per sample, with no Markov chain correlation and no share of the
//! bootstrap's b. Veach's thesis (section 11.4) computes them apart from the chains for the same
//! reason. The chains ([`render_targets`](crate::render_targets)) start at depth
//! [`CHAIN_MIN_DEPTH`]; the image is the chains' image plus this pass's.
//!
//! The pass runs in steps interleaved with the chains' rounds. After `m` mutations over a
//! `pixels`-pixel image it has [`direct_spp_for`]`(ratio, m, pixels)` samples per pixel: a function
//! of the mutation count alone, so the pass boundaries (and so every bit of the f64 film) are the
//! same at any thread count, under shards, and after a resume. Sample k of pixel p always uses the
//! seed (seed, p, k), so the image does not depend on how the samples were grouped into passes
//! beyond the order of the f64 additions.

use pathspace::color::Rgb;
use pathspace::film::Film;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, Progress, RayStats};
use pathspace::scene::Scene;

/// Shortest path, in scattering events, that the chains carry; shorter ones are the direct pass's.
pub const CHAIN_MIN_DEPTH: u32 = 2;

/// Seed of the direct pass, derived from the render's seed.
fn direct_seed(seed: u64) -> u64 {
    seed ^ 0xd1ec_7000
}

/// The per-pixel estimator of the direct pass: a path tracer of paths up to
/// `min(max_depth, CHAIN_MIN_DEPTH - 1)` scattering events.
pub fn direct_estimator(max_depth: u32) -> PathTracer {
    PathTracer { settings: PtSettings { max_depth: max_depth.min(CHAIN_MIN_DEPTH - 1), ..PtSettings::default() } }
}

/// Samples per pixel the direct pass holds after `mutations` mutations on a `pixels`-pixel image:
/// ceil(ratio x mutations / pixels), at least 1 once any mutation has run.
pub fn direct_spp_for(ratio: f64, mutations: u64, pixels: u64) -> u32 {
    if mutations == 0 || pixels == 0 {
        return 0;
    }
    let spp = (ratio * mutations as f64 / pixels as f64).ceil();
    if spp.is_finite() {
        spp.clamp(1.0, u32::MAX as f64) as u32
    } else {
        1
    }
}

/// The direct pass's film and the samples per pixel it holds.
#[derive(Clone, Debug)]
pub struct DirectPass {
    film: Film,
    spp: u32,
    seed: u64,
    max_depth: u32,
}

impl DirectPass {
    /// An empty pass over `scene`'s image for a render with `seed` and `max_depth`.
    pub fn new(scene: &Scene, seed: u64, max_depth: u32) -> Self {
        Self { film: Film::new(scene.camera.width, scene.camera.height), spp: 0, seed, max_depth }
    }

    /// A pass restored from its film and sample count (a checkpoint).
    pub fn from_parts(film: Film, spp: u32, seed: u64, max_depth: u32) -> Self {
        Self { film, spp, seed, max_depth }
    }

    /// Samples per pixel so far.
    pub fn spp(&self) -> u32 {
        self.spp
    }

    /// The film (sums of the samples so far).
    pub fn film(&self) -> &Film {
        &self.film
    }

    /// Renders samples `spp()..target` of every pixel as one pass (nothing if already there).
    /// Returns the rays traced, or None if `progress` was cancelled (the pass is then discarded).
    pub fn advance_to(&mut self, scene: &Scene, target: u32, progress: &Progress) -> Option<RayStats> {
        if target <= self.spp {
            return Some(RayStats::default());
        }
        let est = direct_estimator(self.max_depth);
        let count = target - self.spp;
        let rays = render_pass(scene, &est, direct_seed(self.seed), self.spp, count, &mut self.film, progress)?;
        self.spp = target;
        Some(rays)
    }

    /// The calibrated image (black before the first sample).
    pub fn image(&self) -> Vec<Rgb> {
        let s = if self.spp > 0 { 1.0 / self.spp as f64 } else { 0.0 };
        self.film.image(s, s)
    }

    /// Non-finite samples dropped so far.
    pub fn dropped(&self) -> u64 {
        self.film.dropped()
    }
}

/// The direct image of `scene` at `spp` samples per pixel, in one pass.
pub fn direct_image(scene: &Scene, seed: u64, max_depth: u32, spp: u32) -> Vec<Rgb> {
    let mut pass = DirectPass::new(scene, seed, max_depth);
    let _ = pass.advance_to(scene, spp, &Progress::default());
    pass.image()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_follow_the_mutation_count() {
        assert_eq!(direct_spp_for(2.0, 0, 100), 0);
        assert_eq!(direct_spp_for(2.0, 1, 100), 1);
        assert_eq!(direct_spp_for(2.0, 100, 100), 2);
        assert_eq!(direct_spp_for(2.0, 150, 100), 3);
        assert_eq!(direct_spp_for(0.5, 1000, 100), 5);
        assert_eq!(direct_spp_for(f64::INFINITY, 10, 10), 1);
        assert_eq!(direct_estimator(0).settings.max_depth, 0);
        assert_eq!(direct_estimator(16).settings.max_depth, 1);
    }
}
