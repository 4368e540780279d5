//! Seed chains: the first vertex is where the ray from the shading point towards a point drawn
//! uniformly by area on the casters first meets a caster, the rest follow by tracing on from it: each
//! vertex takes a random event
//! (mirrors reflect; glass reflects or refracts with probability one half) and the ray continues in
//! the direction that event gives the ray arriving from the previous point, until the chain has the
//! length asked for. A trace that meets a surface that is not a caster, meets nothing, or is totally
//! reflected where it should refract gives no chain.
//!
//! Every seed draws 3 + k numbers from the sampler whatever happens, so trials stay aligned.

use super::casters::{choose_event, differential_at, Casters};
use super::constraint::{ChainVertex, Event, MAX_CHAIN};
use crate::geometry::SurfaceHit;
use crate::materials::refract;
use crate::sampling::Sampler;
use crate::scene::Scene;
use glam::Vec3;

/// The direction leaving a vertex with shading normal `n` after `event`, for light arriving along
/// `wo` (pointing back towards where it came from); None under total internal reflection.
fn scatter(event: Event, wo: Vec3, n: Vec3, ior: f32) -> Option<Vec3> {
    match event {
        Event::Reflect => Some(2.0 * wo.dot(n) * n - wo),
        Event::Refract => {
            let (nn, eta) = if wo.dot(n) > 0.0 { (n, ior) } else { (-n, 1.0 / ior) };
            refract(wo, nn, eta)
        }
    }
}

/// A seed chain of `len` vertices from the shading point `x` (None when the trace leaves the casters).
pub fn seed_chain(
    scene: &Scene,
    casters: &Casters,
    x: &SurfaceHit,
    len: usize,
    sampler: &mut dyn Sampler,
) -> Option<([ChainVertex; MAX_CHAIN], usize)> {
    let uc = sampler.next_1d();
    let u = sampler.next_2d();
    let mut events = [0.0f32; MAX_CHAIN];
    for e in events.iter_mut().take(len) {
        *e = sampler.next_1d();
    }
    let geometry = &scene.geometry;
    let (_, target) = casters.sample_point(geometry, uc, u)?;
    let mut hit = scene.intersect(&x.spawn_ray(target - x.p))?;
    let mut kind = casters.kind(hit.shape)?;
    let diff = differential_at(geometry, hit.prim, hit.p.as_dvec3());
    let first = ChainVertex { prim: hit.prim, event: choose_event(kind, events[0]), ior: kind.ior(), diff };
    let mut out = [first; MAX_CHAIN];
    let p = hit.p;
    let mut wo = (x.p - p).normalize();
    for i in 1..len {
        let wi = scatter(out[i - 1].event, wo, hit.ns, kind.ior() as f32)?;
        let ray = hit.spawn_ray(wi);
        hit = scene.intersect(&ray)?;
        kind = casters.kind(hit.shape)?;
        let diff = differential_at(geometry, hit.prim, hit.p.as_dvec3());
        out[i] = ChainVertex { prim: hit.prim, event: choose_event(kind, events[i]), ior: kind.ior(), diff };
        wo = -wi;
    }
    wo.is_finite().then_some((out, len))
}
