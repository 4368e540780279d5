//! The direct pass: the light of the paths that have a specular prefix, estimated per pixel.
//!
//! A path has a specular prefix ([`PathClass`]) when every scattering vertex but the last lies on
//! a specular (Dirac-delta) surface: emitters seen directly (depth 0), direct lighting (depth 1), and
//! both seen in mirrors or through glass. A per-pixel path tracer finds each of them by following
//! the camera ray through the specular chain and sampling the light at its end with next-event
//! estimation and multiple importance sampling, with no Markov chain correlation and no share of the
//! bootstrap's b. Chains are poor at them: such a path's contribution is large on a tiny region of
//! primary sample space (the light's image in a curved mirror), so a chain that enters it stays for
//! thousands of steps, and a bootstrap sample that finds it holds a large part of its depth's b.
//! Veach's thesis (section 11.4) renders direct lighting apart from the chains for the same
//! reasons. The chains ([`render_targets`](crate::render_targets)) carry every other path
//! ([`CHAIN_PATHS`]), from depth [`CHAIN_MIN_DEPTH`] on; the two classes are disjoint and hold every
//! path, and the image is the chains' image plus this pass's.
//!
//! Polished but not perfectly smooth surfaces do not count as specular. Counting microfacet
//! surfaces up to roughness 0.1 too was measured and dropped: it gave the direct pass the walks
//! between the walls of `scenes/ring.ron`'s gold ring (0.05) and through the rough glass of
//! `scenes/glossy-caustics.ron` (0.08), which cost those scenes 13% and 6% of their mutations in
//! 32 s on one core, with errors within the seeds' spread of those without (relative MSE by seed:
//! ring 0.086/0.011/0.075 against 0.065/0.015/0.054, glossy-caustics 1.4e-3/1.5e-3/1.4e-3 against
//! 1.2e-3/1.7e-3/1.4e-3).
//!
//! The pass runs in steps interleaved with the chains' rounds. After `m` mutations over a
//! `pixels`-pixel image it has [`direct_spp_for`]`(ratio, m, pixels)` samples per pixel. Sample k of
//! pixel p always uses the seed (seed, p, k), and the samples are summed exactly in the chains'
//! fixed point ([`SplatSums`]), so the image depends on the final sample count alone: not on the
//! thread count, nor on how the samples were grouped into steps (rounds of a `--time` render, of a
//! mutation count, or of a resumed render).

use crate::splat_sums::SplatSums;
use glam::Vec2;
use pathspace::color::Rgb;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{run_bands, PathClass, PixelEstimator, Progress, RayStats, SampleOutput};
use pathspace::sampling::{pixel_seed, IndependentSampler};
use pathspace::scene::Scene;

/// Shortest path, in scattering events, that the chains carry: every shorter path has a specular
/// prefix and is the direct pass's.
pub const CHAIN_MIN_DEPTH: u32 = 2;

/// Seed of the direct pass, derived from the render's seed.
fn direct_seed(seed: u64) -> u64 {
    seed ^ 0xd1ec_7000
}

/// The paths the direct pass renders: those with a specular prefix.
pub const DIRECT_PATHS: PathClass = PathClass::SpecularPrefix;

/// The paths the chains render: all others.
pub const CHAIN_PATHS: PathClass = PathClass::Remainder;

/// The per-pixel estimator of the direct pass: a path tracer of the specular-prefix paths of up to
/// `max_depth` scattering events.
pub fn direct_estimator(max_depth: u32) -> PathTracer {
    PathTracer { settings: PtSettings { max_depth, paths: DIRECT_PATHS, ..PtSettings::default() } }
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

/// The direct pass's exact sums and the samples per pixel they hold.
#[derive(Clone, Debug)]
pub struct DirectPass {
    sums: SplatSums,
    spp: u32,
    seed: u64,
    max_depth: u32,
}

impl DirectPass {
    /// An empty pass over `scene`'s image for a render with `seed` and `max_depth`.
    pub fn new(scene: &Scene, seed: u64, max_depth: u32) -> Self {
        Self { sums: SplatSums::new(scene.camera.width, scene.camera.height), spp: 0, seed, max_depth }
    }

    /// A pass restored from its sums and sample count (a checkpoint).
    pub fn from_parts(sums: SplatSums, spp: u32, seed: u64, max_depth: u32) -> Self {
        Self { sums, spp, seed, max_depth }
    }

    /// Samples per pixel so far.
    pub fn spp(&self) -> u32 {
        self.spp
    }

    /// The exact sums of the samples so far.
    pub fn sums(&self) -> &SplatSums {
        &self.sums
    }

    /// Renders samples `spp()..target` of every pixel (nothing if already there), in parallel over
    /// bands of rows. Returns the rays traced, or None if `progress` was cancelled (the samples of
    /// the step are then discarded).
    pub fn advance_to(&mut self, scene: &Scene, target: u32, progress: &Progress) -> Option<RayStats> {
        if target <= self.spp {
            return Some(RayStats::default());
        }
        let est = direct_estimator(self.max_depth);
        let (first, count) = (self.spp, target - self.spp);
        let (w, h, seed) = (self.sums.width(), self.sums.height(), direct_seed(self.seed));
        let step = SplatSums::new(w, h);
        let rays = run_bands(w, h, count, progress, |y0, y1| {
            let mut rays = RayStats::default();
            let mut out = SampleOutput::default();
            for y in y0..y1 {
                for x in 0..w {
                    let pixel = y as u64 * w as u64 + x as u64;
                    let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    for k in first..target {
                        let mut sampler = IndependentSampler::new(pixel_seed(seed, pixel, k as u64));
                        out.value = Rgb::ZERO;
                        out.rays = RayStats::default();
                        out.splats.clear();
                        est.estimate(scene, x, y, &mut sampler, &mut out);
                        rays += out.rays;
                        step.add(centre, out.value);
                    }
                }
            }
            rays
        })?;
        self.sums.merge(&step);
        self.spp = target;
        Some(rays.into_iter().fold(RayStats::default(), |mut a, b| {
            a += b;
            a
        }))
    }

    /// The calibrated image (black before the first sample).
    pub fn image(&self) -> Vec<Rgb> {
        self.sums.image(if self.spp > 0 { 1.0 / self.spp as f64 } else { 0.0 })
    }

    /// Non-finite samples dropped so far.
    pub fn dropped(&self) -> u64 {
        self.sums.dropped()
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
        assert_eq!(direct_estimator(16).settings.max_depth, 16);
        assert_eq!(direct_estimator(16).settings.paths, DIRECT_PATHS);
    }

    #[test]
    fn the_image_depends_on_the_sample_count_alone() {
        let text = r#"Scene(
            camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), resolution: (8, 6)),
            materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)) },
            shapes: [
                Rect(transform: [RotateX(-90)], material: "white"),
                Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 1.9, 0))], material: "white",
                     emission: (10, 10, 10)),
            ],
        )"#;
        let scene = pathspace::scene::load_scene_str(text, std::path::Path::new("."), "test").unwrap();
        let mut one = DirectPass::new(&scene, 5, 4);
        one.advance_to(&scene, 12, &Progress::default()).unwrap();
        let mut steps = DirectPass::new(&scene, 5, 4);
        for t in [1, 2, 7, 12] {
            steps.advance_to(&scene, t, &Progress::default()).unwrap();
        }
        assert_eq!(one.sums(), steps.sums());
        assert_eq!(one.image(), steps.image());
        assert!(one.image().iter().any(|p| *p != Rgb::ZERO));
    }
}
