//! The manifold next-event estimate at one diffuse or rough shading point, for one chain length:
//! a light point, a seed chain, Newton to a solution, its value (BSDF, specular throughput, emitted
//! light, generalized geometry term, visibility by tracing the chain) times the estimate of the
//! solution's reciprocal probability.

use super::bernoulli::{distinct, trials_until};
use super::casters::{differential_error, CasterKind, Casters};
use super::constraint::{unit, ChainVertex, Event, MAX_CHAIN};
use super::seed::seed_chain;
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
    len: usize,
    newton: NewtonSettings,
}

impl Solve<'_> {
    fn run(&self, sampler: &mut dyn Sampler, c: &mut ManifoldCounters) -> Option<Chain> {
        let Some((mut chain, len)) =
            seed_chain(self.scene, &self.scene.casters, &self.sp.hit, self.y.as_vec3(), self.len, sampler)
        else {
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

/// The manifold next-event estimate at `sp` through chains of `len` specular vertices (without the
/// path throughput up to `sp`). Random numbers come from the connection stream; the camera stream is
/// selected again on return.
pub fn next_event(
    scene: &Scene,
    settings: &ManifoldSettings,
    sp: &ShadingPoint,
    len: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Rgb {
    if scene.casters.is_empty() || !(1..=MAX_CHAIN).contains(&len) {
        return Rgb::ZERO;
    }
    sampler.start_stream(Stream::Connection);
    let v = estimate(scene, settings, sp, len, sampler, rays);
    sampler.start_stream(Stream::Camera);
    if is_finite(v) {
        v
    } else {
        rays.manifold.nonfinite += 1;
        Rgb::ZERO
    }
}

fn estimate(
    scene: &Scene,
    settings: &ManifoldSettings,
    sp: &ShadingPoint,
    len: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Rgb {
    rays.manifold.estimates += 1;
    let u_light = sampler.next_1d();
    let uc = sampler.next_1d();
    let u = sampler.next_2d();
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
    let solve = Solve { scene, sp, x0: sp.hit.p.as_dvec3(), y: sample.p.as_dvec3(), len, newton };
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
            let c = &mut rays.manifold;
            let (n, capped) =
                trials_until(settings.max_trials, || solve.run(sampler, c).is_some_and(|s| same(&first, &s)));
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
