//! Seed chains: a point drawn uniformly by area on the casters, the ray from the shading point
//! towards it, and the specular chain that ray starts: each caster it meets takes a random event
//! (mirrors reflect; glass reflects or refracts with probability one half) until the chain has the
//! length asked for. A seed that meets a surface that is not a caster, meets nothing, or is totally
//! reflected where it should refract gives no chain.
//!
//! Every seed draws 3 + k numbers from the sampler whatever happens, so trials stay aligned.

use super::casters::{choose_event, differential_at, Casters};
use super::constraint::{ChainVertex, Event, MAX_CHAIN};
use crate::geometry::SurfaceHit;
use crate::materials::refract;
use crate::sampling::Sampler;
use crate::scene::Scene;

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
    let target = casters.sample_point(&scene.geometry, uc, u)?;
    let mut ray = x.spawn_ray(target - x.p);
    let mut chain = [None; MAX_CHAIN];
    for (i, slot) in chain.iter_mut().enumerate().take(len) {
        let hit = scene.intersect(&ray)?;
        let kind = casters.kind(hit.shape)?;
        let event = choose_event(kind, events[i]);
        let diff = differential_at(&scene.geometry, hit.prim, hit.p.as_dvec3());
        *slot = Some(ChainVertex { prim: hit.prim, event, ior: kind.ior(), diff });
        if i + 1 == len {
            break;
        }
        let wo = -ray.dir.normalize();
        let n = hit.ns;
        let wi = match event {
            Event::Reflect => 2.0 * wo.dot(n) * n - wo,
            Event::Refract => {
                let ior = kind.ior() as f32;
                let (nn, eta) = if wo.dot(n) > 0.0 { (n, ior) } else { (-n, 1.0 / ior) };
                refract(wo, nn, eta)?
            }
        };
        ray = hit.spawn_ray(wi);
    }
    let first = chain[0]?;
    let mut out = [first; MAX_CHAIN];
    for (o, c) in out.iter_mut().zip(chain).take(len) {
        *o = c?;
    }
    Some((out, len))
}
