//! Seed chains, from a mixture of up to three strategies chosen by one uniform number:
//!
//! - **straight**: the points where the segment from the shading point to the light point crosses
//!   the casters, each taking its transmitting event (refraction at glass, reflection at a mirror),
//!   as manifold next-event estimation seeds (Hanika et al. 2015). It is deterministic given the
//!   endpoints, so it is found once per estimate ([`Seeder::new`]); a segment that crosses the
//!   casters a different number of times than the chain's length, or meets another surface, gives
//!   no chain, and for chains of two vertices the strategy then takes no share of the seeds.
//! - **aimed** (chains of two or more vertices): the first vertex where the ray from the shading
//!   point towards a point drawn uniformly by area on the casters first meets a caster, the others
//!   the caster crossings of the segment from it to the light point, with their transmitting
//!   events; the first vertex reflects when the shading point and the light point lie on one side
//!   of it, and refracts otherwise. Its tail already points at the light, so only the first vertex
//!   is off: on `water-tank` it finds the chains that reflect off a side wall (total internal
//!   reflection) and leave through the wavy surface 3-11 times as often per seed as the traced
//!   strategy ([`STRAIGHT_SHARE`]).
//! - **traced**: the first vertex as for the aimed seed; the rest follow by tracing on from it. At
//!   glass each vertex reflects with the Fresnel reflectance of the traced ray's incidence and
//!   refracts otherwise (so under total internal reflection it always reflects); mirrors reflect.
//!   Every chain of the right shape whose Newton basin has positive area on the casters can be
//!   reached, so no solution has probability zero: this strategy always keeps a share.
//!
//! The Bernoulli estimate of a solution's reciprocal probability holds for any seed distribution,
//! as long as every trial draws from the same one, which is the case here: the shares depend on the
//! shading point, the light point and the chain length only (through whether the straight chain
//! exists), and each strategy on those and the seed's own numbers.
//!
//! Every seed draws 4 + k numbers from the sampler whatever happens, so trials stay aligned.

use super::casters::{choose_event, differential_at, scatter_f32 as scatter, transmitting_event, CasterKind};
use super::constraint::{ChainVertex, Event, MAX_CHAIN};
use crate::geometry::{Ray, SurfaceHit};
use crate::sampling::Sampler;
use crate::scene::Scene;
use glam::Vec3;

/// A seed chain: its vertices (the first `len` are set) and its length.
pub type SeedChain = ([ChainVertex; MAX_CHAIN], usize);

/// Share of the straight seed: one half for single vertices (kept even when the straight chain does
/// not exist), one third for longer chains when it exists and none otherwise (the rest split
/// evenly between the aimed and the traced seeds).
/// Measured on `water-tank` at three floor points by its side walls, chains of two vertices
/// (200,000 seeds each, probability of the chain that reflects off the wall and refracts through
/// the surface): traced alone as before (half the seeds straight, which never give those chains)
/// 1.9e-3, 2.3e-3, 3.6e-3; all seeds aimed 6.1e-3, 2.5e-2, 2.7e-2; but the aimed seed cannot reach a
/// chain that reflects twice (1.1e-3 traced at the first point), hence the mixture.
pub const STRAIGHT_SHARE: [f32; MAX_CHAIN] = [0.5, 1.0 / 3.0];

/// The seeds of one estimate: the endpoints, the chain length, and the straight chain if the
/// segment between the endpoints gives one of that length.
pub struct Seeder {
    straight: Option<SeedChain>,
    len: usize,
}

impl Seeder {
    /// The seeds of chains of `len` vertices from the shading point `x` to the light point `y`.
    pub fn new(scene: &Scene, x: &SurfaceHit, y: Vec3, len: usize) -> Self {
        Self { straight: straight_chain(scene, x, y, len), len }
    }

    /// Shares of the straight and the aimed seeds (the traced seed takes the rest).
    fn shares(&self) -> (f32, f32) {
        // A single vertex keeps its straight share even when the straight chain does not exist: given
        // to the traced seed, it cost twice the Newton steps per estimate on `water-tank` for no
        // measured gain.
        let straight = if self.straight.is_some() || self.len == 1 { STRAIGHT_SHARE[self.len - 1] } else { 0.0 };
        let aimed = if self.len >= 2 { 0.5 * (1.0 - straight) } else { 0.0 };
        (straight, aimed)
    }

    /// A seed chain from `x` towards `y` (those given to [`Seeder::new`]); None when the seed does
    /// not give a chain of the length.
    pub fn seed(&self, scene: &Scene, x: &SurfaceHit, y: Vec3, sampler: &mut dyn Sampler) -> Option<SeedChain> {
        let len = self.len;
        let u_strategy = sampler.next_1d();
        let uc = sampler.next_1d();
        let u = sampler.next_2d();
        let mut events = [0.0f32; MAX_CHAIN];
        for e in events.iter_mut().take(len) {
            *e = sampler.next_1d();
        }
        let (straight, aimed) = self.shares();
        if u_strategy < straight {
            return self.straight;
        }
        let casters = &scene.casters;
        let geometry = &scene.geometry;
        let (_, target) = casters.sample_point(geometry, uc, u)?;
        let mut ray = x.spawn_ray(target - x.p);
        if u_strategy < straight + aimed {
            return aimed_chain(scene, x, y, len, &scene.intersect(&ray)?);
        }
        let mut out = [None; MAX_CHAIN];
        for (i, slot) in out.iter_mut().enumerate().take(len) {
            let hit = scene.intersect(&ray)?;
            let kind = casters.kind(hit.shape)?;
            let wo = -ray.dir.normalize();
            let event = choose_event(kind, wo.dot(hit.ns), events[i]);
            let diff = differential_at(geometry, hit.prim, hit.p.as_dvec3());
            *slot = Some(ChainVertex { prim: hit.prim, event, ior: kind.ior(), diff });
            if i + 1 < len {
                ray = hit.spawn_ray(scatter(event, wo, hit.ns, kind.ior() as f32)?);
            }
        }
        collect(out, len)
    }
}

/// The aimed seed from its first vertex `first` (where the ray from `x` met the casters): the rest
/// are the caster crossings of the segment from it to `y`.
fn aimed_chain(scene: &Scene, x: &SurfaceHit, y: Vec3, len: usize, first: &SurfaceHit) -> Option<SeedChain> {
    let kind = scene.casters.kind(first.shape)?;
    let same_side = (x.p - first.p).dot(first.ng) * (y - first.p).dot(first.ng) > 0.0;
    let event = match (kind, same_side) {
        (_, true) => Event::Reflect,
        (CasterKind::Glass { .. }, false) => Event::Refract,
        (CasterKind::Mirror { .. }, false) => return None,
    };
    let diff = differential_at(&scene.geometry, first.prim, first.p.as_dvec3());
    let mut out = [None; MAX_CHAIN];
    out[0] = Some(ChainVertex { prim: first.prim, event, ior: kind.ior(), diff });
    crossings(scene, first, y, len, out, 1)
}

/// The straight seed: the caster crossings of the segment from `x` to `y`.
fn straight_chain(scene: &Scene, x: &SurfaceHit, y: Vec3, len: usize) -> Option<SeedChain> {
    crossings(scene, x, y, len, [None; MAX_CHAIN], 0)
}

/// `out` with its vertices from index `n` on set to the caster crossings of the segment from `from`
/// to `y`, each with its transmitting event; None unless they make exactly `len` vertices in all
/// and nothing else lies on the segment.
fn crossings(
    scene: &Scene,
    from: &SurfaceHit,
    y: Vec3,
    len: usize,
    mut out: [Option<ChainVertex>; MAX_CHAIN],
    mut n: usize,
) -> Option<SeedChain> {
    let mut ray = from.spawn_ray(y - from.p);
    while let Some(hit) = scene.intersect(&Ray { t_max: 1.0 - 1e-4, ..ray }) {
        let kind: CasterKind = scene.casters.kind(hit.shape)?;
        if n == len {
            return None;
        }
        let diff = differential_at(&scene.geometry, hit.prim, hit.p.as_dvec3());
        out[n] = Some(ChainVertex { prim: hit.prim, event: transmitting_event(kind), ior: kind.ior(), diff });
        n += 1;
        ray = hit.spawn_ray(y - hit.p);
    }
    if n == len {
        collect(out, len)
    } else {
        None
    }
}

fn collect(v: [Option<ChainVertex>; MAX_CHAIN], len: usize) -> Option<SeedChain> {
    let first = v[0]?;
    let mut out = [first; MAX_CHAIN];
    for (o, v) in out.iter_mut().zip(v).take(len) {
        *o = v?;
    }
    Some((out, len))
}
