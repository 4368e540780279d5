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
//! For the bidirectional targets (multiplexed and full BDPT) the pass also renders the *specular
//! hits* ([`PathClass::SpecularHits`]): the s = 0 strategies that reach an emitter straight from a
//! specular vertex on paths without a specular prefix, MIS-weighted as BDPT weighs them, by a
//! camera subpath per sample ([`SpecularHits`]); the chains' targets leave them out
//! ([`CHAIN_PATHS`]). They are the light seen through glass or in a mirror from a diffuse
//! surface, and dim caustics reached from the camera side: the chains' worst states. On the peer
//! Cornell box (256x256, 32 mutations per pixel, one thread, seeds 0-2) the chains without them had
//! relative MSE 0.016/0.015/0.015 against 0.170/0.088/0.030 with them, where 82-89% of the error sat
//! in ten pixels under chains started on one such state; on cornell-caustics (128 wide, 100
//! mutations per pixel, seeds 2 and 1) 0.0073/0.0090 against 0.108/0.071. They carry about 2% of
//! those images. The path tracer's target keeps them (its weights are not BDPT's): with it the pass
//! renders the specular-prefix paths alone.
//!
//! The pass runs in steps interleaved with the chains' rounds. After `m` mutations over a
//! `pixels`-pixel image it has [`direct_spp_for`]`(ratio, m, pixels)` samples per pixel. Sample k of
//! pixel p always uses the seed (seed, p, k), and the samples are summed exactly in the chains'
//! fixed point ([`SplatSums`]), so the image depends on the final sample count alone: not on the
//! thread count, nor on how the samples were grouped into steps (rounds of a `--time` render, of a
//! mutation count, or of a resumed render).
//!
//! With manifold sampling on and `manifold_pass: Direct` ([`DirectPass::with_manifold`]), each
//! sample also renders the paths specular manifold sampling covers, which the chains then leave out
//! ([`render::manifold`](crate::render::manifold)): after the path tracer's numbers, the same sample
//! stream drives a camera subpath with the manifold estimate at its non-specular vertices, and the
//! sample is the sum of both.

use crate::profile::{RegionLog, Work};
use crate::splat_sums::SplatSums;
use glam::Vec2;
use pathspace::color::Rgb;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings, Cut};
use pathspace::integrators::manifold::{ManifoldCounters, ManifoldSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{run_bands, PathClass, PixelEstimator, Progress, RayStats, SampleOutput};
use pathspace::sampling::{pixel_seed, IndependentSampler, SeedDomain};
use pathspace::scene::Scene;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Shortest path, in scattering events, that the chains carry: every shorter path has a specular
/// prefix and is the direct pass's.
pub const CHAIN_MIN_DEPTH: u32 = 2;

/// The paths the direct pass renders: those with a specular prefix.
pub const DIRECT_PATHS: PathClass = PathClass::SpecularPrefix;

/// The strategies the direct pass renders with bidirectional weights for the bidirectional targets.
pub const DIRECT_HITS: PathClass = PathClass::SpecularHits;

/// The paths the chains of the bidirectional targets (multiplexed, full BDPT) render: all others.
pub const CHAIN_PATHS: PathClass = PathClass::RemainderLessSpecularHits;

/// The paths the chains of the path tracer's target render: all but the specular-prefix ones.
pub const PT_CHAIN_PATHS: PathClass = PathClass::Remainder;

/// The per-pixel estimator of the specular hits ([`DIRECT_HITS`]) of paths of up to `max_depth`
/// scattering events: one camera subpath per sample, its s = 0 strategies that reach an emitter
/// straight from a specular vertex, BDPT's MIS weights. Paths of the manifold class of `manifold`
/// are left out (another pass renders them).
#[derive(Clone, Copy, Debug)]
pub struct SpecularHits {
    /// Longest path, in scattering events.
    pub max_depth: u32,
    /// The manifold class left out (off: none).
    pub manifold: ManifoldSettings,
}

impl PixelEstimator for SpecularHits {
    fn estimate(&self, scene: &Scene, x: u32, y: u32, sampler: &mut dyn pathspace::sampling::Sampler, out: &mut SampleOutput) {
        let keep = |v: pathspace::integrators::bdpt::StrategyValue| v.value;
        let cut = Cut { min_depth: 0, paths: DIRECT_HITS, manifold: self.manifold, keep: &keep };
        Bdpt { settings: BdptSettings { max_depth: self.max_depth } }.estimate_cut(scene, (x, y), sampler, out, cut);
    }
}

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

/// Squares of the direct pass's samples are summed times this factor (2^-32), so that they keep the
/// range of the values' own sums while holding 40 fractional bits, plenty for an error estimate.
const SQUARE_SCALE: f32 = 1.0 / 4_294_967_296.0;

/// The direct pass's exact sums, the exact sums of its samples' squares (for its standard error),
/// the samples per pixel they hold and what manifold sampling did in them.
#[derive(Clone, Debug)]
pub struct DirectPass {
    sums: SplatSums,
    squares: SplatSums,
    spp: u32,
    counters: ManifoldCounters,
    seed: u64,
    max_depth: u32,
    /// Manifold sampling: its class is rendered here too when on.
    manifold: ManifoldSettings,
    /// The specular hits, rendered here for the bidirectional targets: the manifold class they
    /// leave out, or None when the pass does not render them.
    hits: Option<ManifoldSettings>,
}

impl DirectPass {
    /// An empty pass over `scene`'s image for a render with `seed` and `max_depth`.
    pub fn new(scene: &Scene, seed: u64, max_depth: u32) -> Self {
        let (w, h) = (scene.camera.width, scene.camera.height);
        let (sums, squares, manifold) = (SplatSums::new(w, h), SplatSums::new(w, h), ManifoldSettings::off());
        let counters = ManifoldCounters::default();
        Self { sums, squares, spp: 0, counters, seed, max_depth, manifold, hits: None }
    }

    /// This pass also rendering the class of paths manifold sampling covers under `manifold` (when
    /// on), which the chains' targets then leave out.
    pub fn with_manifold(self, manifold: ManifoldSettings) -> Self {
        Self { manifold, ..self }
    }

    /// This pass also rendering the specular hits ([`SpecularHits`]) outside the manifold class of
    /// `exclude` when `hits` is Some(exclude): what the bidirectional targets leave out.
    pub fn with_specular_hits(self, hits: Option<ManifoldSettings>) -> Self {
        Self { hits, ..self }
    }

    /// Whether the pass renders the specular hits, and outside which manifold class.
    pub fn specular_hits(&self) -> Option<ManifoldSettings> {
        self.hits
    }

    /// A pass restored from its state (a checkpoint).
    pub fn from_state(state: DirectState, seed: u64, max_depth: u32) -> Self {
        let DirectState { spp, sums, squares, manifold: counters } = state;
        Self { sums, squares, spp, counters, seed, max_depth, manifold: ManifoldSettings::off(), hits: None }
    }

    /// The pass's resumable state.
    pub fn state(&self) -> DirectState {
        let (sums, squares) = (self.sums.clone(), self.squares.clone());
        DirectState { spp: self.spp, sums, squares, manifold: self.counters }
    }

    /// What manifold sampling did in the samples so far (those before a resume included).
    pub fn manifold_counters(&self) -> ManifoldCounters {
        self.counters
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
        let class = crate::render::manifold::class_estimator(scene, self.max_depth, &self.manifold);
        let (w, h) = (self.sums.width(), self.sums.height());
        let step = Samples { scene, seed: self.seed, width: w, samples: self.spp..target, hits: self.hits() };
        let (sums, squares) = (SplatSums::new(w, h), SplatSums::new(w, h));
        let rays = run_bands(w, h, target - self.spp, progress, |y0, y1| {
            step.rows(&est, class.as_ref(), y0..y1, [&sums, &squares])
        })?;
        self.sums.merge(&sums);
        self.squares.merge(&squares);
        Some(self.finish(target, rays))
    }

    /// [`advance_to`](Self::advance_to) without cancelling, each row a task of `log`, the samples
    /// added straight into the pass's exact sums (so no step buffers to make and merge). Meant to
    /// run beside other parallel work: the rows are tasks of the current rayon pool.
    pub fn advance_logged(&mut self, scene: &Scene, target: u32, log: &RegionLog) -> RayStats {
        if target <= self.spp {
            return RayStats::default();
        }
        let est = direct_estimator(self.max_depth);
        let class = crate::render::manifold::class_estimator(scene, self.max_depth, &self.manifold);
        let (w, h) = (self.sums.width(), self.sums.height());
        let step = Samples { scene, seed: self.seed, width: w, samples: self.spp..target, hits: self.hits() };
        let sums = [&self.sums, &self.squares];
        let rays = (0..h)
            .into_par_iter()
            .with_max_len(1)
            .map(|y| log.task(Work::Direct, || step.rows(&est, class.as_ref(), y..y + 1, sums)))
            .collect();
        self.finish(target, rays)
    }

    /// The specular hits' estimator, when the pass renders them.
    fn hits(&self) -> Option<SpecularHits> {
        self.hits.map(|manifold| SpecularHits { max_depth: self.max_depth, manifold })
    }

    /// Ends a step to `target` samples per pixel whose rows traced `rays`.
    fn finish(&mut self, target: u32, rays: Vec<RayStats>) -> RayStats {
        self.spp = target;
        let rays = rays.into_iter().fold(RayStats::default(), |mut a, b| {
            a += b;
            a
        });
        self.counters += rays.manifold;
        rays
    }

    /// The calibrated image (black before the first sample).
    pub fn image(&self) -> Vec<Rgb> {
        self.sums.image(if self.spp > 0 { 1.0 / self.spp as f64 } else { 0.0 })
    }

    /// Per-pixel standard error of [`image`](Self::image), from the spread of each pixel's samples
    /// (infinite below two samples, where it cannot be estimated).
    pub fn std_error(&self) -> Vec<Rgb> {
        if self.spp < 2 {
            return vec![Rgb::splat(f32::INFINITY); self.sums.sums().len()];
        }
        let n = self.spp as f64;
        let squares = self.squares.sums();
        self.sums
            .sums()
            .iter()
            .zip(&squares)
            .map(|(s, q)| {
                let mean = *s / n;
                let mean_square = *q / (SQUARE_SCALE as f64 * n);
                let var = (mean_square - mean * mean).max(glam::DVec3::ZERO) / (n - 1.0);
                Rgb::new(var.x.sqrt() as f32, var.y.sqrt() as f32, var.z.sqrt() as f32)
            })
            .collect()
    }

    /// Non-finite samples dropped so far.
    pub fn dropped(&self) -> u64 {
        self.sums.dropped()
    }
}

/// One step of the direct pass: samples `samples` of every pixel of a `width`-pixel-wide image.
struct Samples<'a> {
    scene: &'a Scene,
    seed: u64,
    width: u32,
    samples: std::ops::Range<u32>,
    /// The specular hits' estimator, when the pass renders them.
    hits: Option<SpecularHits>,
}

impl Samples<'_> {
    /// The step's samples of rows `rows`, added to `[sums, squares]` (the squares times
    /// [`SQUARE_SCALE`]); the rays traced.
    fn rows(
        &self,
        est: &PathTracer,
        class: Option<&impl PixelEstimator>,
        rows: std::ops::Range<u32>,
        [sums, squares]: [&SplatSums; 2],
    ) -> RayStats {
        let (scene, w) = (self.scene, self.width);
        let mut rays = RayStats::default();
        let mut out = SampleOutput::default();
        for y in rows {
            for x in 0..w {
                let pixel = y as u64 * w as u64 + x as u64;
                let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                for k in self.samples.clone() {
                    let mut sampler = IndependentSampler::new(pixel_seed(self.seed, SeedDomain::DirectPass, pixel, k));
                    out.value = Rgb::ZERO;
                    out.rays = RayStats::default();
                    out.splats.clear();
                    est.estimate(scene, x, y, &mut sampler, &mut out);
                    if let Some(class) = class {
                        let direct = out.value;
                        class.estimate(scene, x, y, &mut sampler, &mut out);
                        out.value += direct;
                    }
                    if let Some(hits) = &self.hits {
                        let direct = out.value;
                        hits.estimate(scene, x, y, &mut sampler, &mut out);
                        out.value += direct;
                    }
                    rays += out.rays;
                    sums.add(centre, out.value);
                    squares.add(centre, out.value * out.value * SQUARE_SCALE);
                }
            }
        }
        rays
    }
}

/// What a checkpoint keeps of the direct pass: its samples per pixel, the exact sums of its
/// samples and of their squares, and its manifold counters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DirectState {
    /// Samples per pixel.
    pub spp: u32,
    /// Exact sums of the samples.
    pub sums: SplatSums,
    /// Exact sums of the samples' squares, times 2^-32.
    pub squares: SplatSums,
    /// What manifold sampling did in those samples.
    pub manifold: ManifoldCounters,
}

/// The direct image of `scene` at `spp` samples per pixel, in one pass: the specular-prefix paths
/// alone, without the specular hits ([`DirectPass::with_specular_hits`]), as a session's direct pass
/// renders them for the path tracer's target or in a scene without specular materials.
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
    fn the_standard_error_matches_the_spread_between_seeds() {
        let scene = pathspace::scene::load_scene_str(BOX, std::path::Path::new("."), "test").unwrap();
        let (runs, spp) = (40, 16);
        let passes: Vec<DirectPass> = (0..runs)
            .map(|seed| {
                let mut p = DirectPass::new(&scene, seed, 4);
                p.advance_to(&scene, spp, &Progress::default()).unwrap();
                p
            })
            .collect();
        let images: Vec<Vec<Rgb>> = passes.iter().map(|p| p.image()).collect();
        let (mut spread, mut estimated) = (0.0, 0.0);
        for i in 0..images[0].len() {
            let v: Vec<f64> = images.iter().map(|im| im[i].y as f64).collect();
            let mean = v.iter().sum::<f64>() / runs as f64;
            spread += v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (runs - 1) as f64;
            estimated += passes.iter().map(|p| (p.std_error()[i].y as f64).powi(2)).sum::<f64>() / runs as f64;
        }
        // The seeds' sample variance of each pixel is off its expectation by a relative
        // sqrt(2 / (runs - 1)) (normal samples); summed over the pixels, by that over sqrt(pixels) at most
        // as independent pixels, and by no more than that when they are correlated. z = 4.
        let pixels = images[0].len() as f64;
        let tolerance = 4.0 * (2.0 / (runs - 1) as f64).sqrt() / pixels.sqrt().min(4.0);
        let ratio = spread / estimated;
        assert!((ratio - 1.0).abs() < tolerance, "spread / estimate = {ratio}, tolerance {tolerance}");
        assert!(passes[0].std_error().iter().all(|e| e.y.is_finite()));
        let mut one = DirectPass::new(&scene, 1, 4);
        one.advance_to(&scene, 1, &Progress::default()).unwrap();
        assert!(one.std_error().iter().all(|e| e.y == f32::INFINITY), "one sample gives no error estimate");
    }

    const BOX: &str = r#"Scene(
            camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), resolution: (8, 6)),
            materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)) },
            shapes: [
                Rect(transform: [RotateX(-90)], material: "white"),
                Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 1.9, 0))], material: "white",
                     emission: (10, 10, 10)),
            ],
        )"#;

    #[test]
    fn the_image_depends_on_the_sample_count_alone() {
        let scene = pathspace::scene::load_scene_str(BOX, std::path::Path::new("."), "test").unwrap();
        let mut one = DirectPass::new(&scene, 5, 4);
        one.advance_to(&scene, 12, &Progress::default()).unwrap();
        let mut steps = DirectPass::new(&scene, 5, 4);
        for t in [1, 2, 7, 12] {
            steps.advance_to(&scene, t, &Progress::default()).unwrap();
        }
        assert_eq!(one.sums(), steps.sums());
        assert_eq!(one.image(), steps.image());
        let mut logged = DirectPass::new(&scene, 5, 4);
        let log = RegionLog::new();
        for t in [3, 12] {
            logged.advance_logged(&scene, t, &log);
        }
        assert_eq!((logged.sums(), logged.spp()), (one.sums(), 12));
        assert_eq!(logged.std_error(), one.std_error());
        assert!(one.image().iter().any(|p| *p != Rgb::ZERO));
    }
}
