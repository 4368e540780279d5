//! The manifold next-event estimate at one diffuse or rough shading point, for one chain length:
//! a light point, a seed chain, Newton to a solution, its value (BSDF, specular throughput, emitted
//! light, generalized geometry term, visibility by tracing the chain) times the estimate of the
//! solution's reciprocal probability.
//!
//! Where the Bernoulli trials draw their numbers is the caller's choice ([`Trials`]): from the
//! sampler, after the first solve (the path tracer and BDPT), or from a counter-based stream keyed by
//! one number of the sampler ([`Trials::Keyed`], for an estimate that must be a deterministic
//! function of a fixed number of the sampler's numbers, as a Metropolis chain's target must be).

use super::bernoulli::{distinct, trials_until, KeyedStream};
use super::casters::{differential_error, CasterKind, Casters};
use super::constraint::{unit, ChainVertex, Event, MAX_CHAIN};
use super::seed::Seeder;
use super::solver::{generalized_geometry, is_physical, light_tangents, newton, same_solution, NewtonSettings, Stop};
use super::{ManifoldCounters, ManifoldSettings, Reciprocal};
use crate::color::{is_finite, Rgb};
use crate::geometry::spawn_ray_between;
use crate::integrators::{RayStats, ShadingPoint};
use crate::lights::{Light, LightSample};
use crate::materials::fresnel_dielectric;
use crate::sampling::{Sampler, Stream};
use crate::scene::Scene;
use glam::{DVec3, Vec2, Vec3};

type Chain = ([ChainVertex; MAX_CHAIN], usize);

/// One solve: a fresh seed and Newton's method between fixed endpoints.
struct Solve<'a> {
    scene: &'a Scene,
    sp: &'a ShadingPoint,
    x0: DVec3,
    y: DVec3,
    newton: NewtonSettings,
    seeder: Seeder,
}

impl Solve<'_> {
    fn run(&self, sampler: &mut dyn Sampler, c: &mut ManifoldCounters) -> Option<Chain> {
        let Some((mut chain, len)) = self.seeder.seed(self.scene, &self.sp.hit, self.y.as_vec3(), sampler) else {
            c.no_seed += 1;
            return None;
        };
        c.solves += 1;
        let surfaces = self.scene.casters.surfaces(&self.scene.geometry);
        let out = newton(&surfaces, self.x0, self.y, &mut chain[..len], &self.newton);
        c.newton_iterations += out.iterations as u64;
        if !out.converged {
            c.failed += 1;
            match out.stop {
                Stop::Iterations => c.failed_iterations += 1,
                Stop::Diverged => c.failed_diverged += 1,
                Stop::Step => c.failed_step += 1,
                _ => c.failed_undefined += 1,
            }
            return None;
        }
        if !is_physical(self.x0, &chain[..len], self.y) {
            c.rejected += 1;
            return None;
        }
        Some((chain, len))
    }
}

/// The light point of an estimate and what is needed to evaluate it again from the chain's end.
struct LightPoint<'a> {
    light: &'a Light,
    sample: LightSample,
    uc: f32,
    u: Vec2,
    /// Light choice probability times the density of the point (1 for a point position).
    pdf: f32,
}

/// Where the Bernoulli trials of an estimate draw their numbers (the light point and the first
/// solve always come from the sampler).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Trials {
    /// From the sampler, after the first solve: an estimate reads 4 numbers for its light point,
    /// then 4 + k per solve (k the chain length), as many as the trials take (the path tracer's and
    /// BDPT's estimates; the default).
    #[default]
    Sampler,
    /// From a counter-based stream (SplitMix64) keyed by one number of the sampler, read after the
    /// light point's: the estimate then reads exactly [`keyed_numbers`] numbers of the sampler
    /// whatever happens (padded when it ends early), so it is a deterministic function of those
    /// numbers and the estimates after it read the same coordinates whatever the trials did.
    Keyed,
}

/// Numbers of the sampler an estimate with [`Trials::Keyed`] reads for a chain of `len` vertices:
/// the light point's 4, the key, and the solves': one seed of 4 + `len` for Bernoulli trials, the
/// fixed number of seeds for [`Reciprocal::Fixed`].
pub fn keyed_numbers(settings: &ManifoldSettings, len: usize) -> usize {
    let seeds = match settings.reciprocal {
        Reciprocal::Bernoulli => 1,
        Reciprocal::Fixed => settings.fixed_trials as usize,
    };
    5 + seeds * (4 + len)
}

/// The manifold next-event estimate at `sp` through chains of `len` specular vertices (without the
/// path throughput up to `sp`). Random numbers come from the connection stream; the camera stream is
/// selected again on return. The trials draw from the sampler ([`Trials::Sampler`]).
pub fn next_event(
    scene: &Scene,
    settings: &ManifoldSettings,
    sp: &ShadingPoint,
    len: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Rgb {
    next_event_with(scene, settings, (sp, len, Trials::Sampler), sampler, rays)
}

/// [`next_event`] at `sp` through chains of `len` vertices, with the trials drawing from `trials`.
pub fn next_event_with(
    scene: &Scene,
    settings: &ManifoldSettings,
    (sp, len, trials): (&ShadingPoint, usize, Trials),
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Rgb {
    if scene.casters.is_empty() || !(1..=MAX_CHAIN).contains(&len) {
        return Rgb::ZERO;
    }
    sampler.start_stream(Stream::Connection);
    let v = match trials {
        Trials::Sampler => estimate(scene, settings, (sp, len, trials), sampler, rays),
        Trials::Keyed => {
            let mut counted = Counted { inner: sampler, read: 0 };
            let v = estimate(scene, settings, (sp, len, trials), &mut counted, rays);
            for _ in counted.read..keyed_numbers(settings, len) {
                counted.inner.next_1d();
            }
            v
        }
    };
    sampler.start_stream(Stream::Camera);
    if is_finite(v) {
        v
    } else {
        rays.manifold.nonfinite += 1;
        Rgb::ZERO
    }
}

/// A sampler that counts the numbers read through it.
struct Counted<'a> {
    inner: &'a mut dyn Sampler,
    read: usize,
}

impl Sampler for Counted<'_> {
    fn start_stream(&mut self, stream: Stream) {
        self.inner.start_stream(stream);
    }

    fn next_1d(&mut self) -> f32 {
        self.read += 1;
        self.inner.next_1d()
    }
}

fn estimate(
    scene: &Scene,
    settings: &ManifoldSettings,
    (sp, len, trials): (&ShadingPoint, usize, Trials),
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Rgb {
    rays.manifold.estimates += 1;
    let u_light = sampler.next_1d();
    let uc = sampler.next_1d();
    let u = sampler.next_2d();
    let key = (trials == Trials::Keyed).then(|| sampler.next_1d());
    let Some((li, pmf, _)) = scene.light_distribution.sample(u_light) else { return Rgb::ZERO };
    let light = &scene.lights[li];
    if !settings.covers(scene, li) {
        // A light at infinity, or one Auto leaves to the integrator's own strategies: they render
        // its caustics themselves.
        rays.manifold.other_light += 1;
        return Rgb::ZERO;
    }
    let Some(sample) = light.sample_li(&scene.geometry, sp.hit.p, uc, u) else { return Rgb::ZERO };
    let lp = LightPoint { light, sample, uc, u, pdf: pmf * light.pdf_emission_position().0 };
    let newton = NewtonSettings { max_iterations: settings.max_iterations, tolerance: settings.tolerance };
    let seeder = Seeder::new(scene, &sp.hit, sample.p, len);
    let solve = Solve { scene, sp, x0: sp.hit.p.as_dvec3(), y: sample.p.as_dvec3(), newton, seeder };
    let same = |a: &Chain, b: &Chain| same_solution(solve.x0, &a.0[..a.1], &b.0[..b.1], settings.uniqueness);
    match settings.reciprocal {
        Reciprocal::Bernoulli => {
            let Some(first) = solve.run(sampler, &mut rays.manifold) else { return Rgb::ZERO };
            rays.manifold.solutions += 1;
            let value = contribution(scene, sp, &lp, &first.0[..first.1], rays);
            if value == Rgb::ZERO {
                rays.manifold.blocked += 1;
                return Rgb::ZERO;
            }
            let mut keyed = key.map(KeyedStream::new);
            let numbers: &mut dyn Sampler = match &mut keyed {
                Some(k) => k,
                None => sampler,
            };
            let c = &mut rays.manifold;
            let (n, capped) =
                trials_until(settings.max_trials, || solve.run(numbers, c).is_some_and(|s| same(&first, &s)));
            c.trials += n as u64;
            c.capped += capped as u64;
            value * n as f32
        }
        Reciprocal::Fixed => {
            let c = &mut rays.manifold;
            let found = distinct(settings.fixed_trials, || solve.run(sampler, c), same);
            rays.manifold.solutions += found.len() as u64;
            let mut sum = Rgb::ZERO;
            for s in &found {
                let v = contribution(scene, sp, &lp, &s.0[..s.1], rays);
                rays.manifold.blocked += (v == Rgb::ZERO) as u64;
                sum += v;
            }
            sum
        }
    }
}

/// f · T · L · G / pdf of a solved chain, zero when any segment is blocked.
fn contribution(scene: &Scene, sp: &ShadingPoint, lp: &LightPoint, chain: &[ChainVertex], rays: &mut RayStats) -> Rgb {
    let x0 = sp.hit.p.as_dvec3();
    let y = lp.sample.p.as_dvec3();
    let Some((w1, _)) = unit(chain[0].diff.p - x0) else { return Rgb::ZERO };
    let (f, _) = sp.eval(w1.as_vec3());
    if f == Rgb::ZERO {
        return Rgb::ZERO;
    }
    let t = throughput(scene, x0, chain);
    if t == Rgb::ZERO {
        return Rgb::ZERO;
    }
    let last = chain[chain.len() - 1].diff.p;
    let Some(again) = lp.light.sample_li(&scene.geometry, last.as_vec3(), lp.uc, lp.u) else { return Rgb::ZERO };
    let emitted = if again.delta { again.li * (again.p - last.as_vec3()).length_squared() } else { again.li };
    if emitted == Rgb::ZERO {
        return Rgb::ZERO;
    }
    let normal = (!lp.sample.delta).then(|| lp.sample.n.as_dvec3());
    let Some(ty) = light_tangents(y, normal, last) else { return Rgb::ZERO };
    let Some(g) = generalized_geometry(x0, chain, y, ty) else { return Rgb::ZERO };
    if !visible(scene, sp, lp, chain, rays) {
        return Rgb::ZERO;
    }
    f * t * emitted * ((g / lp.pdf as f64) as f32)
}

/// Product of the specular vertices' weights: a mirror's reflectance; for glass the Fresnel
/// reflectance, or the transmittance with the tint and the radiance scale 1/eta².
fn throughput(scene: &Scene, x0: DVec3, chain: &[ChainVertex]) -> Rgb {
    let casters: &Casters = &scene.casters;
    let mut t = Rgb::ONE;
    for (i, v) in chain.iter().enumerate() {
        let prev = if i == 0 { x0 } else { chain[i - 1].diff.p };
        let Some((wo, _)) = unit(prev - v.diff.p) else { return Rgb::ZERO };
        let shape = scene.geometry.primitives()[v.prim as usize].shape();
        let Some(kind) = casters.kind(shape) else { return Rgb::ZERO };
        let cos_o = wo.dot(v.diff.n) as f32;
        t *= match (kind, v.event) {
            (CasterKind::Mirror { reflectance }, _) => reflectance,
            (CasterKind::Glass { ior, .. }, Event::Reflect) => Rgb::splat(fresnel_dielectric(cos_o, ior)),
            (CasterKind::Glass { ior, tint }, Event::Refract) => {
                let eta = if cos_o > 0.0 { ior } else { 1.0 / ior };
                tint * ((1.0 - fresnel_dielectric(cos_o, ior)) / (eta * eta))
            }
        };
    }
    t
}

/// A segment end for a shadow ray: point, error bound, normal.
type End = (Vec3, Vec3, Vec3);

/// Whether every segment of the chain, from the shading point to the light point, is unblocked.
fn visible(scene: &Scene, sp: &ShadingPoint, lp: &LightPoint, chain: &[ChainVertex], rays: &mut RayStats) -> bool {
    let geometry = &scene.geometry;
    let point = |v: &ChainVertex| -> End { (v.diff.p.as_vec3(), differential_error(geometry, v), v.diff.ng.as_vec3()) };
    let mut ends: [End; MAX_CHAIN + 2] = [(sp.hit.p, sp.hit.p_error, sp.hit.ng); MAX_CHAIN + 2];
    for (e, v) in ends[1..].iter_mut().zip(chain) {
        *e = point(v);
    }
    ends[chain.len() + 1] = (lp.sample.p, lp.sample.p_error, lp.sample.n);
    ends[..chain.len() + 2].windows(2).all(|w| {
        let ((a, ea, na), (b, eb, nb)) = (w[0], w[1]);
        rays.shadow += 1;
        !scene.occluded(&spawn_ray_between(a, ea, na, b, eb, nb))
    })
}
