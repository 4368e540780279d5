//! Connecting a light subpath prefix of s vertices with a camera subpath prefix of t vertices.

use super::mis::{weight_with, EndpointDensities, Strategy};
use super::{mis_weight, Vertex};
use crate::color::Rgb;
use crate::geometry::spawn_ray_between;
use crate::integrators::RayStats;
use crate::materials::TransportMode;
use crate::measure::{PdfArea, PdfSolidAngle};
use crate::sampling::Sampler;
use crate::scene::Scene;
use glam::{Vec2, Vec3};

/// The result of one strategy.
#[derive(Clone, Copy, Debug)]
pub struct Connection {
    /// Unweighted contribution of the path (its throughput over its density).
    pub l: Rgb,
    /// MIS weight of the strategy for this path.
    pub weight: f32,
    /// Raster position for t = 1 (light tracing); other strategies land on the camera path's pixel.
    pub raster: Option<Vec2>,
}

fn visible(scene: &Scene, a: &Vertex, b: &Vertex, rays: &mut RayStats) -> bool {
    rays.shadow += 1;
    let ray = spawn_ray_between(a.p, a.p_error, a.ng, b.p, b.p_error, b.ng);
    !scene.occluded(&ray)
}

/// Evaluates strategy (s, t). Random numbers (the light point for s = 1, the lens point for t = 1)
/// come from the sampler's current stream. None when the strategy cannot carry light for these
/// subpaths.
pub fn connect(
    scene: &Scene,
    light: &[Vertex],
    camera: &[Vertex],
    s: usize,
    t: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Option<Connection> {
    debug_assert!(t >= 1 && s <= light.len() && t <= camera.len());
    if s == 0 {
        // The camera path found an emitter by itself.
        let pt = &camera[t - 1];
        if t < 2 {
            return None;
        }
        let l = pt.beta * pt.le(scene, &camera[t - 2]);
        if l == Rgb::ZERO {
            return None;
        }
        let weight = mis_weight(scene, light, camera, None, s, t);
        return Some(Connection { l, weight, raster: None });
    }
    if t == 1 {
        return light_tracing(scene, light, camera, s, sampler, rays);
    }
    if s == 1 {
        return next_event(scene, light, camera, t, sampler, rays);
    }
    let (qs, pt) = (&light[s - 1], &camera[t - 1]);
    if !qs.connectible() || !pt.connectible() || qs.hit().is_none() || pt.hit().is_none() {
        return None;
    }
    let dist2 = (qs.p - pt.p).length_squared();
    if !(dist2 > 0.0) {
        return None;
    }
    let (qm, pm) = (&light[s - 2], &camera[t - 2]);
    if let Some(pair) = Pair::new(qs, qm, pt, pm) {
        return pair.connect(scene, Strategy { light, camera, sampled: None, s, t }, dist2, rays);
    }
    let l = qs.beta * qs.f(pt, TransportMode::Importance) * pt.f(qs, TransportMode::Radiance) * pt.beta / dist2;
    if l == Rgb::ZERO || !visible(scene, qs, pt, rays) {
        return None;
    }
    let weight = mis_weight(scene, light, camera, None, s, t);
    Some(Connection { l, weight, raster: None })
}

/// Strategy (s, 1): light vertex s - 1 connected to a point sampled on the lens.
fn light_tracing(
    scene: &Scene,
    light: &[Vertex],
    camera: &[Vertex],
    s: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Option<Connection> {
    let qs = &light[s - 1];
    if !qs.connectible() || qs.hit().is_none() {
        return None;
    }
    let u = sampler.next_2d();
    let cs = scene.camera.sample_wi(qs.p, u)?;
    let lens = Vertex::camera(cs.p_lens, crate::color::Rgb::splat(cs.we / cs.pdf.0));
    // A surface vertex after another one: its directions are shared by the value and the weight.
    let end = if s >= 2 { unit(lens.p - qs.p).and_then(|u| End::new(qs, &light[s - 2], u)) } else { None };
    let f = match &end {
        Some(e) => e.f(TransportMode::Importance),
        None => qs.f(&lens, TransportMode::Importance),
    };
    let l = qs.beta * f * lens.beta;
    if l == Rgb::ZERO || !visible(scene, qs, &lens, rays) {
        return None;
    }
    let st = Strategy { light, camera, sampled: Some(&lens), s, t: 1 };
    let weight = match &end {
        Some(e) => {
            let (pt_rev, qs_minus_rev) = e.reverse(&lens);
            let qs_rev = lens.pdf(scene, None, qs).0;
            let rev =
                EndpointDensities { pt: Some(pt_rev), pt_minus: None, qs: Some(qs_rev), qs_minus: Some(qs_minus_rev) };
            weight_with(scene, &st, rev)
        }
        None => mis_weight(scene, light, camera, Some(&lens), s, 1),
    };
    Some(Connection { l, weight, raster: Some(cs.raster) })
}

/// Strategy (1, t): camera vertex t - 1 connected to a point sampled on a light.
fn next_event(
    scene: &Scene,
    light: &[Vertex],
    camera: &[Vertex],
    t: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Option<Connection> {
    let pt = &camera[t - 1];
    if !pt.connectible() {
        return None;
    }
    let u_light = sampler.next_1d();
    let u_prim = sampler.next_1d();
    let u = sampler.next_2d();
    let (li, pmf, _) = scene.light_distribution.sample(u_light)?;
    let light_ref = &scene.lights[li];
    let ls = light_ref.sample_li(&scene.geometry, pt.p, u_prim, u)?;
    if ls.li == Rgb::ZERO || !(ls.pdf.0 > 0.0) {
        return None;
    }
    let ng = if light_ref.is_delta() { Vec3::ZERO } else { ls.n };
    let mut v = Vertex::light(li as u32, ls.p, ls.p_error, ng, ls.li / (pmf * ls.pdf.0), PdfArea(0.0));
    if light_ref.is_infinite() {
        v = v.at_infinity(-ls.wi);
    }
    v.pdf_fwd = v.pdf_light_origin(scene);
    let end = unit(v.p - pt.p).and_then(|u| End::new(pt, &camera[t - 2], u));
    let f = match &end {
        Some(e) => e.f(TransportMode::Radiance),
        None => pt.f(&v, TransportMode::Radiance),
    };
    let l = pt.beta * f * v.beta;
    if l == Rgb::ZERO || !visible(scene, pt, &v, rays) {
        return None;
    }
    let weight = match &end {
        Some(e) => {
            let (qs_rev, pt_minus_rev) = e.reverse(&v);
            let pt_rev = v.pdf(scene, None, pt).0;
            let rev =
                EndpointDensities { pt: Some(pt_rev), pt_minus: Some(pt_minus_rev), qs: Some(qs_rev), qs_minus: None };
            weight_with(scene, &Strategy { light, camera, sampled: Some(&v), s: 1, t }, rev)
        }
        None => mis_weight(scene, light, camera, Some(&v), 1, t),
    };
    Some(Connection { l, weight, raster: None })
}

/// A surface end of a connection, after a vertex of its own subpath: the directions its value and
/// its MIS densities read, each normalised and taken into the shading frame once (the per-vertex
/// evaluations would repeat them: the same arithmetic, so the same bits).
struct End<'a> {
    v: &'a Vertex,
    prev: &'a Vertex,
    frame: &'a crate::geometry::Frame,
    material: &'a crate::materials::Material,
    /// Unit direction towards the other end, world and shading frame.
    other: (Vec3, Vec3),
    /// Unit direction towards the previous vertex of this end's subpath, world and shading frame.
    back: (Vec3, Vec3),
}

/// `w` normalised, when its length has a finite positive reciprocal (then `normalize` and
/// `normalize_or_zero` agree on it).
#[inline]
fn unit(w: Vec3) -> Option<Vec3> {
    let rcp = w.length_recip();
    (rcp.is_finite() && rcp > 0.0).then(|| w * rcp)
}

impl<'a> End<'a> {
    fn new(v: &'a Vertex, prev: &'a Vertex, other: Vec3) -> Option<Self> {
        let sh = v.shading.as_ref()?;
        let back = unit(prev.p - v.p)?;
        let frame = &sh.frame;
        Some(Self {
            v,
            prev,
            frame,
            material: &sh.material,
            other: (other, frame.to_local(other)),
            back: (back, frame.to_local(back)),
        })
    }

    /// f |cos| towards the other end, with the subpath's own outgoing direction ([`Vertex::f`]).
    fn f(&self, mode: TransportMode) -> Rgb {
        let scatter = crate::integrators::Scatter::new(self.v.ng, self.frame, self.material, self.v.wo, mode);
        scatter.f_local(self.other.0, self.other.1)
    }

    /// Solid-angle density of scattering from direction `from` into `to` (radiance mode), zero when
    /// either lies on an inconsistent side ([`crate::integrators::Scatter::pdf`]).
    fn pdf(&self, from: (Vec3, Vec3), to: (Vec3, Vec3)) -> PdfSolidAngle {
        let agree = |(w, l): (Vec3, Vec3)| w.dot(self.v.ng) * l.z > 0.0;
        if !agree(from) || !agree(to) {
            return PdfSolidAngle(0.0);
        }
        self.material.pdf(from.1, to.1, TransportMode::Radiance)
    }

    /// Densities, in area measure, of this end sampling the other one having come from its
    /// predecessor, and of sampling its predecessor having come from the other end ([`Vertex::pdf`]).
    fn reverse(&self, other: &Vertex) -> (f32, f32) {
        let to_other = self.v.convert_density(self.pdf(self.back, self.other), other).0;
        let to_prev = self.v.convert_density(self.pdf(self.other, self.back), self.prev).0;
        (to_other, to_prev)
    }
}

/// A connection between light vertex qs (after qm) and camera vertex pt (after pm), both on
/// surfaces.
struct Pair<'a> {
    qs: End<'a>,
    pt: End<'a>,
}

impl<'a> Pair<'a> {
    /// None when a direction between the vertices cannot be normalised (the general evaluation
    /// then handles the degenerate case).
    fn new(qs: &'a Vertex, qm: &'a Vertex, pt: &'a Vertex, pm: &'a Vertex) -> Option<Self> {
        let u = unit(qs.p - pt.p)?;
        // pt.p - qs.p is exactly -(qs.p - pt.p), so its normalisation is exactly -u.
        Some(Self { qs: End::new(qs, qm, -u)?, pt: End::new(pt, pm, u)? })
    }

    fn connect(&self, scene: &Scene, st: Strategy, dist2: f32, rays: &mut RayStats) -> Option<Connection> {
        let (qs, pt) = (self.qs.v, self.pt.v);
        let l = qs.beta * self.qs.f(TransportMode::Importance) * self.pt.f(TransportMode::Radiance) * pt.beta / dist2;
        if l == Rgb::ZERO || !visible(scene, qs, pt, rays) {
            return None;
        }
        let (pt_rev, qs_minus_rev) = self.qs.reverse(pt);
        let (qs_rev, pt_minus_rev) = self.pt.reverse(qs);
        let rev = EndpointDensities {
            pt: Some(pt_rev),
            pt_minus: Some(pt_minus_rev),
            qs: Some(qs_rev),
            qs_minus: Some(qs_minus_rev),
        };
        Some(Connection { l, weight: weight_with(scene, &st, rev), raster: None })
    }
}
