//! One bidirectional sample: the pixel estimator, and the path evaluations that Metropolis chains run
//! on.

use super::connect::{backs, connect_in, Back, Subpaths};
use super::manifold::{camera_estimates, in_class, longest_chain, Class};
use super::{camera_subpath, connect, light_subpath, BdptSettings, Cut, StrategyValue, Vertex};
use super::{strategy_count, PathContribution, StrategyRecord};
use crate::color::Rgb;
use crate::integrators::manifold::ManifoldSettings;
use crate::integrators::{has_specular_prefix, is_specular, PathClass, PixelEstimator, RayStats, SampleOutput};
use crate::sampling::{Sampler, Stream};
use crate::scene::Scene;
use glam::Vec2;

/// Bidirectional path tracer.
#[derive(Clone, Copy, Debug)]
pub struct Bdpt {
    /// Settings.
    pub settings: BdptSettings,
}

/// Scratch space of one sample.
#[derive(Default)]
struct Paths {
    camera: Vec<Vertex>,
    light: Vec<Vertex>,
    /// What the connections at each vertex share about its predecessor (see [`super::connect`]).
    camera_back: Vec<Option<Back>>,
    light_back: Vec<Option<Back>>,
}

/// Manifold sampling off.
const OFF: ManifoldSettings = ManifoldSettings::off();

/// What a pixel sample does besides BDPT's strategies.
struct Extras<'a> {
    /// Sees every strategy, for the debug images.
    record: Option<&'a mut dyn FnMut(StrategyRecord)>,
    /// Manifold sampling and its partition.
    manifold: ManifoldSettings,
    /// A restricted and cut sample instead of the whole one ([`Bdpt::estimate_cut`]).
    cut: Option<Cut<'a>>,
}

thread_local! {
    /// The subpaths' storage, kept between the samples a thread renders so that a sample allocates
    /// nothing (a sample takes it and puts it back; a nested one would start from empty storage).
    static SCRATCH: std::cell::Cell<Paths> = std::cell::Cell::new(Paths::default());
}

/// Where one sample's camera subpath starts and which of its paths it counts: those of at least
/// `min_depth` scattering events and of class `paths`.
#[derive(Clone, Copy)]
struct SampleAt<'a> {
    raster: Vec2,
    min_depth: u32,
    paths: PathClass,
    /// Manifold sampling (off: every strategy counts every path).
    manifold: ManifoldSettings,
    /// Whether the manifold estimate renders the manifold class here (true for the pixel estimator);
    /// false leaves the class out altogether (the chains' targets, whose class another pass renders).
    estimates: bool,
    /// What each strategy keeps of its value (None: all of it).
    keep: Option<&'a (dyn Fn(StrategyValue) -> Rgb + Sync)>,
}

impl Bdpt {
    /// All strategies of one camera subpath through `at.raster` and one light subpath. `emit`
    /// receives each weighted contribution with its raster position when it is light tracing (t = 1),
    /// or None when it belongs to the sample's raster position. `record` sees each strategy when given.
    fn sample(
        &self,
        scene: &Scene,
        at: SampleAt,
        sampler: &mut dyn Sampler,
        rays: &mut RayStats,
        mut emit: impl FnMut(Option<Vec2>, Rgb),
        mut record: Option<&mut dyn FnMut(StrategyRecord)>,
    ) {
        let SampleAt { raster, min_depth, paths, manifold, estimates, keep } = at;
        let chain = longest_chain(scene, &manifold);
        let max_depth = self.settings.max_depth as usize;
        let mut p = SCRATCH.take();
        let camera_ok = camera_subpath(scene, raster, sampler, max_depth.saturating_add(2), &mut p.camera, rays);
        // Specular hits are s = 0 strategies: they need no light subpath.
        let light_vertices = if paths.camera_only() { 0 } else { max_depth.saturating_add(1) };
        let light_ok = light_subpath(scene, sampler, light_vertices, &mut p.light, rays);
        if !(camera_ok && light_ok) {
            // A material gave a non-finite throughput: the sample is dropped, and counted, as NaN.
            emit(None, Rgb::splat(f32::NAN));
            SCRATCH.set(p);
            return;
        }
        sampler.start_stream(Stream::Connection);
        backs(&p.camera, &mut p.camera_back);
        backs(&p.light, &mut p.light_back);
        let sub =
            Subpaths { light: &p.light, camera: &p.camera, light_back: &p.light_back, camera_back: &p.camera_back };
        for t in 1..=p.camera.len() {
            for s in 0..=p.light.len() {
                let depth = (s + t) as i64 - 2;
                if (s == 1 && t == 1) || depth < min_depth as i64 || depth > max_depth as i64 {
                    continue;
                }
                if paths != PathClass::All
                    && !paths.counts_strategy(specular_prefix(&p.light, &p.camera, s, t), specular_hit(&p.camera, s, t))
                {
                    continue;
                }
                if chain > 0
                    && in_class(scene, &p.light, &p.camera, (s, t), Class { settings: &manifold, max_chain: chain })
                {
                    continue;
                }
                let Some(c) = connect_in(scene, &sub, (s, t), sampler, rays) else {
                    continue;
                };
                if let Some(rec) = record.as_deref_mut() {
                    rec(StrategyRecord { s, t, raster: c.raster.unwrap_or(raster), l: c.l, weight: c.weight });
                }
                let v = c.l * c.weight;
                let v = match keep {
                    None => v,
                    Some(keep) => keep(StrategyValue { s, t, raster: c.raster.unwrap_or(raster), value: v }),
                };
                emit(c.raster, v);
            }
        }
        if chain > 0 && estimates {
            let l = camera_estimates(scene, &manifold, &p.camera, max_depth, sampler, rays);
            if let Some(rec) = record {
                rec(StrategyRecord { s: 0, t: 0, raster, l, weight: 1.0 });
            }
            emit(None, l);
        }
        SCRATCH.set(p);
    }

    /// One sample of pixel (x, y), also reporting every strategy to `record`.
    pub fn estimate_recorded(
        &self,
        scene: &Scene,
        x: u32,
        y: u32,
        sampler: &mut dyn Sampler,
        out: &mut SampleOutput,
        record: &mut dyn FnMut(StrategyRecord),
    ) {
        self.estimate_inner(scene, (x, y), sampler, out, Extras { record: Some(record), manifold: OFF, cut: None });
    }

    /// [`Bdpt::estimate_recorded`] with the manifold class rendered by specular manifold sampling as
    /// `manifold` says, its estimate reported as s = t = 0.
    pub fn estimate_recorded_partitioned(
        &self,
        scene: &Scene,
        (x, y): (u32, u32),
        sampler: &mut dyn Sampler,
        out: &mut SampleOutput,
        (manifold, record): (ManifoldSettings, &mut dyn FnMut(StrategyRecord)),
    ) {
        self.estimate_inner(scene, (x, y), sampler, out, Extras { record: Some(record), manifold, cut: None });
    }

    /// One sample of pixel `(x, y)` with the manifold class rendered by specular manifold sampling
    /// ([`ManifoldBdpt`](super::ManifoldBdpt)).
    pub fn estimate_partitioned(
        &self,
        scene: &Scene,
        (x, y): (u32, u32),
        sampler: &mut dyn Sampler,
        out: &mut SampleOutput,
        manifold: ManifoldSettings,
    ) {
        self.estimate_inner(scene, (x, y), sampler, out, Extras { record: None, manifold, cut: None });
    }

    /// One sample of pixel `(x, y)` restricted and cut as `cut` says: the strategies it counts add
    /// what `cut.keep` returns for their value (t = 1 as a splat at its raster position, the others
    /// to the pixel with the filter's weight, as [`PixelEstimator::estimate`] adds whole values).
    /// The sample's subpaths and strategies are those of the whole sample, number for number.
    pub fn estimate_cut(
        &self,
        scene: &Scene,
        (x, y): (u32, u32),
        sampler: &mut dyn Sampler,
        out: &mut SampleOutput,
        cut: Cut,
    ) {
        let manifold = cut.manifold;
        self.estimate_inner(scene, (x, y), sampler, out, Extras { record: None, manifold, cut: Some(cut) });
    }

    fn estimate_inner(
        &self,
        scene: &Scene,
        (x, y): (u32, u32),
        sampler: &mut dyn Sampler,
        out: &mut SampleOutput,
        extras: Extras,
    ) {
        sampler.start_stream(Stream::Camera);
        let (raster, weight) = scene.camera.filter.sample_raster(x, y, sampler.next_2d());
        let mut value = Rgb::ZERO;
        let mut splats = std::mem::take(&mut out.splats);
        let mut rays = RayStats::default();
        // The strategies that belong to the pixel carry the filter's weight in the records too.
        let Extras { mut record, manifold, cut } = extras;
        let recording = record.is_some();
        let mut weighted = |r: StrategyRecord| {
            let l = if r.t == 1 { r.l } else { r.l * weight };
            if let Some(rec) = record.as_deref_mut() {
                rec(StrategyRecord { l, ..r });
            }
        };
        let record: Option<&mut dyn FnMut(StrategyRecord)> = if recording { Some(&mut weighted) } else { None };
        let at = match cut {
            None => SampleAt { raster, min_depth: 0, paths: PathClass::All, manifold, estimates: true, keep: None },
            Some(c) => SampleAt {
                raster,
                min_depth: c.min_depth,
                paths: c.paths,
                manifold,
                estimates: false,
                keep: Some(c.keep),
            },
        };
        self.sample(
            scene,
            at,
            sampler,
            &mut rays,
            |at, v| match at {
                None => value += v * weight,
                Some(p) => splats.push((p, v)),
            },
            record,
        );
        out.value = value;
        out.splats = splats;
        out.rays += rays;
    }
}

impl PixelEstimator for Bdpt {
    fn estimate(&self, scene: &Scene, x: u32, y: u32, sampler: &mut dyn Sampler, out: &mut SampleOutput) {
        self.estimate_inner(scene, (x, y), sampler, out, Extras { record: None, manifold: OFF, cut: None });
    }
}

/// Uniform raster position over the camera's window (the image and the filter's margin) from the
/// camera stream, with the weight of the camera paths started there ([`crate::camera::Camera::sample_window`]).
pub(super) fn sample_raster(scene: &Scene, sampler: &mut dyn Sampler) -> (Vec2, f32) {
    sampler.start_stream(Stream::Camera);
    scene.camera.sample_window(sampler.next_2d())
}

/// Full bidirectional evaluation of one state: the raster position, both subpaths and every
/// strategy, MIS-weighted. The image estimate of a pixel is (pixel count) x the mean of the splats
/// reaching it through the camera's filter.
pub fn evaluate_full(scene: &Scene, settings: &BdptSettings, sampler: &mut dyn Sampler) -> PathContribution {
    evaluate_full_from(scene, settings, 0, PathClass::All, sampler)
}

/// [`evaluate_full`] restricted to paths of at least `min_depth` scattering events and of class
/// `paths` (Metropolis renders the short and the specular-prefix paths in its direct pass).
pub fn evaluate_full_from(
    scene: &Scene,
    settings: &BdptSettings,
    min_depth: u32,
    paths: PathClass,
    sampler: &mut dyn Sampler,
) -> PathContribution {
    evaluate_full_outside(scene, settings, (min_depth, paths), &OFF, sampler)
}

/// [`evaluate_full_from`] (paths of at least `min_depth` scattering events and of class `paths`)
/// without the manifold class of `manifold` ([`ManifoldBdpt`](super::ManifoldBdpt)): every strategy
/// forming a class path skips it and nothing renders the class here, so a Metropolis render adds it
/// by a pass of its own. With manifold sampling off, or without casters, this is
/// [`evaluate_full_from`].
pub fn evaluate_full_outside(
    scene: &Scene,
    settings: &BdptSettings,
    (min_depth, paths): (u32, PathClass),
    manifold: &ManifoldSettings,
    sampler: &mut dyn Sampler,
) -> PathContribution {
    let (raster, window) = sample_raster(scene, sampler);
    let mut out = PathContribution::default();
    let bdpt = Bdpt { settings: *settings };
    let mut splats = Vec::new();
    bdpt.sample(
        scene,
        SampleAt { raster, min_depth, paths, manifold: *manifold, estimates: false, keep: None },
        sampler,
        &mut out.rays,
        |at, v| splats.push(at.map_or((raster, v * window), |p| (p, v))),
        None,
    );
    out.splats = splats;
    out.finish()
}

/// One strategy of one depth (multiplexed): the strategy is `strategy` or, when None, chosen by the
/// first number of the connection stream among the [`strategy_count`] strategies of `depth`. The
/// contribution is the MIS-weighted connection times the number of strategies, so its mean over the
/// strategy choice is the full bidirectional estimate of that depth. Only paths of class `paths`
/// contribute.
pub fn evaluate_strategy(
    scene: &Scene,
    depth: u32,
    strategy: Option<(usize, usize)>,
    paths: PathClass,
    sampler: &mut dyn Sampler,
) -> PathContribution {
    evaluate_strategy_outside(scene, (depth, strategy), paths, &OFF, sampler)
}

/// [`evaluate_strategy`] without the manifold class of `manifold`
/// ([`ManifoldBdpt`](super::ManifoldBdpt)): a state whose path is in the class contributes nothing,
/// and nothing here renders the class (a Metropolis render adds it by a pass of its own). With
/// manifold sampling off, or without casters, this is [`evaluate_strategy`].
pub fn evaluate_strategy_outside(
    scene: &Scene,
    (depth, strategy): (u32, Option<(usize, usize)>),
    paths: PathClass,
    manifold: &ManifoldSettings,
    sampler: &mut dyn Sampler,
) -> PathContribution {
    let mut p = SCRATCH.take();
    let chain = longest_chain(scene, manifold);
    let class = Class { settings: manifold, max_chain: chain };
    let out = evaluate_strategy_in(scene, StrategyQuery { depth, strategy, paths, class }, sampler, &mut p);
    SCRATCH.set(p);
    out
}

/// What [`evaluate_strategy_in`] evaluates: the depth, the strategy (None: chosen by the state),
/// the class of paths counted, and the manifold class left out (longest chain 0: none).
#[derive(Clone, Copy)]
struct StrategyQuery<'a> {
    depth: u32,
    strategy: Option<(usize, usize)>,
    paths: PathClass,
    class: Class<'a>,
}

/// [`evaluate_strategy`] with the subpaths stored in `p`.
fn evaluate_strategy_in(scene: &Scene, q: StrategyQuery, sampler: &mut dyn Sampler, p: &mut Paths) -> PathContribution {
    let StrategyQuery { depth, strategy, paths, class } = q;
    let mut out = PathContribution::default();
    let n = strategy_count(depth);
    let (s, t) = match strategy {
        Some(st) => st,
        None => {
            sampler.start_stream(Stream::Connection);
            let u = sampler.next_1d();
            if depth == 0 {
                (0, 2)
            } else {
                let s = ((u * n as f32) as u32).min(depth + 1) as usize;
                (s, depth as usize + 2 - s)
            }
        }
    };
    if s + t != depth as usize + 2 || t == 0 || (s == 1 && t == 1) {
        return out;
    }
    let (raster, window) = sample_raster(scene, sampler);
    let Paths { camera, light, .. } = p;
    // A non-finite throughput makes the state's contribution NaN: invalid, counted, never splatted.
    if !camera_subpath(scene, raster, sampler, t, camera, &mut out.rays) {
        out.splats.push((raster, Rgb::splat(f32::NAN)));
        return out.finish();
    }
    if camera.len() != t {
        return out;
    }
    if !light_subpath(scene, sampler, s, light, &mut out.rays) {
        out.splats.push((raster, Rgb::splat(f32::NAN)));
        return out.finish();
    }
    if light.len() != s {
        return out;
    }
    if paths != PathClass::All && !paths.counts_strategy(specular_prefix(light, camera, s, t), specular_hit(camera, s, t)) {
        return out;
    }
    if class.max_chain > 0 && in_class(scene, light, camera, (s, t), class) {
        return out;
    }
    sampler.start_stream(Stream::Connection);
    if let Some(c) = connect(scene, light, camera, s, t, sampler, &mut out.rays) {
        let scale = if strategy.is_some() { 1.0 } else { n as f32 };
        let v = c.l * (c.weight * scale);
        out.splats.push(c.raster.map_or((raster, v * window), |p| (p, v)));
    }
    out.finish()
}

/// Whether the path of strategy (s, t) has a specular prefix ([`PathClass`]). Its scattering
/// vertices, from the camera, are the camera subpath's surface vertices (all t - 1 of them, or t - 2
/// for s = 0, whose last camera vertex is the emitter) and then the light subpath's vertices after
/// its first, in reverse.
/// Whether strategy (s, t) is a specular hit ([`PathClass::SpecularHits`]): s = 0, reaching the
/// emitter (`camera[t - 1]`) straight from a specular vertex (`camera[t - 2]`).
fn specular_hit(camera: &[Vertex], s: usize, t: usize) -> bool {
    s == 0 && t >= 3 && camera.get(t - 2).and_then(Vertex::material).is_some_and(is_specular)
}

fn specular_prefix(light: &[Vertex], camera: &[Vertex], s: usize, t: usize) -> bool {
    let camera_end = if s == 0 { t.saturating_sub(1) } else { t };
    let camera_side = camera.get(1..camera_end).unwrap_or(&[]);
    let light_side = light.get(1..s).unwrap_or(&[]);
    let specular = |v: &Vertex| v.material().is_some_and(is_specular);
    has_specular_prefix(
        camera_side.len() + light_side.len(),
        camera_side.iter().chain(light_side.iter().rev()).map(specular),
    )
}
