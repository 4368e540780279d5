//! Specular manifold sampling in bidirectional path tracing: the exact partition of path space
//! between BDPT's strategies and the manifold next-event estimate
//! ([`manifold`](crate::integrators::manifold)).
//!
//! The manifold class is a property of a whole path: read from its light end, the light vertex,
//! then k = 1 ..= `max_chain` caster vertices (mirrors, smooth glass), then a surface vertex whose
//! material is not a Dirac delta. Every strategy (s, t) that forms such a path, whatever it
//! samples (the camera subpath hitting the light through the casters, next-event estimation, light
//! tracing, a connection after a light subpath that crossed the casters), contributes nothing for
//! it; the manifold estimate at each non-delta vertex of the camera subpath renders the class
//! instead, weighted by the camera subpath's throughput there. Paths outside the class keep all
//! their strategies, so their MIS weights still sum to one, and each class path is counted once.
//!
//! The pixel estimator is [`ManifoldBdpt`]; with manifold sampling off, or in a scene without
//! casters, it is [`Bdpt`] itself (the same numbers, the same image). Which lights' paths form the
//! class is [`ManifoldSettings::covers`] (under the default Auto: point and spot lights and small
//! area lights). [`ManifoldClass`] renders the class alone (a camera subpath and the manifold
//! estimate at its non-delta vertices), for a render whose other estimators leave the class out
//! with [`evaluate_strategy_outside`](super::evaluate_strategy_outside) or
//! [`evaluate_full_outside`](super::evaluate_full_outside), as the Metropolis chains do. The scene
//! switch is the `render:` block's `manifold` (the command line's `--manifold` and `--no-manifold`
//! override it):
//!
//! ```ron render
//! (max_depth: 8, manifold: Auto)
//! ```

use super::worker::sample_raster;
use super::{camera_subpath, Bdpt, PathContribution, Vertex, VertexKind};
use crate::color::{luminance, Rgb};
use crate::integrators::manifold::{self, ManifoldSettings, Trials};
use crate::integrators::{PixelEstimator, RayStats, SampleOutput, ShadingPoint};
use crate::materials::{Material, TransportMode};
use crate::sampling::{Sampler, Stream};
use crate::scene::Scene;
use glam::Vec2;

/// BDPT with the manifold class rendered by specular manifold sampling.
#[derive(Clone, Copy, Debug)]
pub struct ManifoldBdpt {
    /// The bidirectional path tracer.
    pub bdpt: Bdpt,
    /// Manifold sampling settings (off: plain BDPT).
    pub manifold: ManifoldSettings,
}

impl PixelEstimator for ManifoldBdpt {
    fn estimate(&self, scene: &Scene, x: u32, y: u32, sampler: &mut dyn Sampler, out: &mut SampleOutput) {
        self.bdpt.estimate_partitioned(scene, (x, y), sampler, out, self.manifold);
    }
}

/// The manifold class alone: a camera subpath of up to `max_depth` vertices (the same walk as
/// BDPT's) and the manifold estimate at each of its non-delta surface vertices, for every chain
/// length that keeps the path within `max_depth` scattering events, with Russian roulette on the
/// estimates past the [`ROULETTE_AFTER`]-th vertex (they are most of the cost: measured on
/// `cornell-caustics`, depth 16, the pass without roulette cost more than the whole path tracer
/// with manifold sampling at the same sample count). Its mean is the light of exactly the paths
/// [`in_class`] assigns to manifold sampling, so added to an estimator that leaves them out it
/// gives the whole image. Zero when manifold sampling is off or the scene has no casters (it then
/// draws no numbers).
///
/// One estimate, [`ManifoldClass::radiance`], serves both ways of rendering it: per pixel (the
/// [`PixelEstimator`], from the pixel's filtered raster position) and as a Metropolis target
/// ([`ManifoldClass::evaluate`], from a raster position over the camera's window, splatted there).
/// Its Bernoulli trials draw from streams keyed by one number of the sampler each
/// ([`Trials::Keyed`]), so an estimate reads a fixed count of the sampler's numbers per vertex and
/// chain length: the value is a deterministic function of the numbers read, as a chain's target
/// must be, and the numbers behind one vertex's estimate do not move when another's trials change.
#[derive(Clone, Copy, Debug)]
pub struct ManifoldClass {
    /// Longest path, in scattering events.
    pub max_depth: u32,
    /// Manifold sampling settings.
    pub manifold: ManifoldSettings,
}

/// Camera vertices whose manifold estimates [`ManifoldClass`] always runs (the path tracer's
/// roulette depth, 3, plus the lens vertex).
pub const ROULETTE_AFTER: usize = 4;

impl ManifoldClass {
    /// The class's light arriving at raster position `raster` (not weighted by any filter): the
    /// camera subpath from the camera stream, the estimates from the connection stream and the
    /// roulette's decisions from the camera stream after the subpath. NaN (dropped and counted
    /// by the film) when a material gave a non-finite throughput.
    pub fn radiance(&self, scene: &Scene, raster: Vec2, sampler: &mut dyn Sampler, rays: &mut RayStats) -> Rgb {
        if longest_chain(scene, &self.manifold) == 0 {
            return Rgb::ZERO;
        }
        let max_depth = self.max_depth as usize;
        let mut camera = Vec::with_capacity(max_depth);
        if !camera_subpath(scene, raster, sampler, max_depth, &mut camera, rays) {
            return Rgb::splat(f32::NAN);
        }
        let walk = Walk { camera: &camera, max_depth, roulette: Some(ROULETTE_AFTER), trials: Trials::Keyed };
        camera_estimates_rouletted(scene, &self.manifold, walk, sampler, rays)
    }

    /// One Metropolis state of the class: a raster position uniform over the camera's window (the
    /// first two numbers of the camera stream), then [`radiance`](Self::radiance) there, splatted at
    /// that position with the window's weight; f is the splat's luminance. A state outside the class
    /// (or the class empty) carries nothing.
    pub fn evaluate(&self, scene: &Scene, sampler: &mut dyn Sampler) -> PathContribution {
        let mut out = PathContribution::default();
        if longest_chain(scene, &self.manifold) == 0 {
            return out;
        }
        let (raster, window) = sample_raster(scene, sampler);
        let l = self.radiance(scene, raster, sampler, &mut out.rays);
        if l != Rgb::ZERO {
            out.splats.push((raster, l * window));
        }
        out.contribution = luminance(l * window);
        out
    }
}

impl PixelEstimator for ManifoldClass {
    fn estimate(&self, scene: &Scene, x: u32, y: u32, sampler: &mut dyn Sampler, out: &mut SampleOutput) {
        out.value = Rgb::ZERO;
        if longest_chain(scene, &self.manifold) == 0 {
            return;
        }
        sampler.start_stream(Stream::Camera);
        let (raster, weight) = scene.camera.filter.sample_raster(x, y, sampler.next_2d());
        out.value = self.radiance(scene, raster, sampler, &mut out.rays) * weight;
    }
}

impl From<&Bdpt> for ManifoldBdpt {
    /// Plain BDPT (manifold sampling off).
    fn from(bdpt: &Bdpt) -> Self {
        ManifoldBdpt { bdpt: *bdpt, manifold: ManifoldSettings::off() }
    }
}

impl From<&ManifoldBdpt> for ManifoldBdpt {
    fn from(m: &ManifoldBdpt) -> Self {
        *m
    }
}

/// Longest chain the manifold estimate renders in `scene` (0 when off or without casters).
pub(super) fn longest_chain(scene: &Scene, settings: &ManifoldSettings) -> usize {
    if scene.casters.is_empty() {
        0
    } else {
        settings.longest_chain() as usize
    }
}

/// The partition BDPT's strategies keep with the manifold estimate: its settings and the longest
/// chain it solves in the scene.
#[derive(Clone, Copy, Debug)]
pub(super) struct Class<'a> {
    pub settings: &'a ManifoldSettings,
    pub max_chain: usize,
}

/// True when the path of strategy (s, t) is in the manifold class: chains of up to
/// `class.max_chain` casters to a light the settings cover ([`ManifoldSettings::covers`]). Its
/// vertices from the light end are the light subpath's s vertices, then the camera subpath's t in
/// reverse (for s = 0 the camera subpath's last vertex is the emitter). For s = 1 the connection
/// samples a light point of its own, but the vertex joined to it is not a delta, so such a path is
/// never in the class whichever light it ends on.
pub(super) fn in_class(
    scene: &Scene,
    light: &[Vertex],
    camera: &[Vertex],
    (s, t): (usize, usize),
    class: Class,
) -> bool {
    let max_chain = class.max_chain;
    let mut from_light = light[..s].iter().chain(camera[..t].iter().rev());
    // Only paths ending on a light the settings cover: paths from a light at infinity (an escaped
    // camera vertex, or a light subpath started at infinity) or from a light Auto leaves out stay
    // with the strategies that sample them.
    let Some(end) = from_light.next() else { return false };
    let li = match end.kind {
        VertexKind::Light { light } => Some(light as usize),
        VertexKind::Surface(h) => scene.area_light(&h).map(|(i, _)| i as usize),
        VertexKind::Camera | VertexKind::Escaped => None,
    };
    if end.infinite || !li.is_some_and(|i| class.settings.covers(scene, i)) {
        return false;
    }
    let mut k = 0;
    for v in from_light.by_ref() {
        match v.hit() {
            Some(h) if scene.casters.kind(h.shape).is_some() => k += 1,
            Some(h) => return (1..=max_chain).contains(&k) && !scene.with_material(h, Material::is_delta),
            None => return false,
        }
    }
    false
}

/// The manifold estimates at the camera subpath's non-delta surface vertices, for every chain
/// length that keeps the path within `max_depth` scattering events (trials from the sampler).
pub(super) fn camera_estimates(
    scene: &Scene,
    settings: &ManifoldSettings,
    camera: &[Vertex],
    max_depth: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Rgb {
    let walk = Walk { camera, max_depth, roulette: None, trials: Trials::Sampler };
    camera_estimates_rouletted(scene, settings, walk, sampler, rays)
}

/// The camera subpath whose estimates [`camera_estimates_rouletted`] sums, and how.
struct Walk<'a> {
    camera: &'a [Vertex],
    max_depth: usize,
    /// Russian roulette past this vertex (None: every estimate runs).
    roulette: Option<usize>,
    /// Where the Bernoulli trials draw their numbers.
    trials: Trials,
}

/// [`camera_estimates`], with Russian roulette past vertex `walk.roulette` when given: before the
/// estimates at a later vertex, the rest of the path's estimates survive with probability
/// q = min(1, the largest channel of the throughput so far divided by the survival probabilities
/// so far) and are divided by q when they do (one number from the sampler per decision), so the
/// sum keeps its mean while the solves at deep, dim vertices are mostly skipped.
fn camera_estimates_rouletted(
    scene: &Scene,
    settings: &ManifoldSettings,
    walk: Walk,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Rgb {
    let Walk { camera, max_depth, roulette, trials } = walk;
    let max_chain = longest_chain(scene, settings);
    let mut l = Rgb::ZERO;
    let mut survival = 1.0f32;
    for (i, v) in camera.iter().enumerate().skip(1) {
        let Some(hit) = v.hit() else { continue };
        let material = scene.material(hit);
        if material.is_delta() || v.beta == Rgb::ZERO || i >= max_depth {
            continue;
        }
        if roulette.is_some_and(|after| i > after) {
            let q = (v.beta.max_element() / survival).min(1.0);
            if !(q > 0.0) || sampler.next_1d() >= q {
                break;
            }
            survival *= q;
        }
        let sp = ShadingPoint::new(*hit, v.wo, material, TransportMode::Radiance);
        for k in (1..=max_chain).filter(|k| i + k <= max_depth) {
            l += v.beta * manifold::next_event_with(scene, settings, (&sp, k, trials), sampler, rays) / survival;
        }
    }
    l
}
