//! Connecting a light subpath prefix of s vertices with a camera subpath prefix of t vertices.

use super::{mis_weight, Vertex};
use crate::color::Rgb;
use crate::geometry::spawn_ray_between;
use crate::integrators::RayStats;
use crate::materials::TransportMode;
use crate::measure::PdfArea;
use crate::sampling::Sampler;
use crate::scene::Scene;
use glam::Vec2;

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
    let mut sampled: Option<Vertex> = None;
    let mut raster = None;
    let l: Rgb;
    if s == 0 {
        // The camera path found an emitter by itself.
        let pt = &camera[t - 1];
        if t < 2 {
            return None;
        }
        l = pt.beta * pt.le(scene, &camera[t - 2]);
    } else if t == 1 {
        // Light tracing: connect the light vertex to a point on the lens.
        let qs = &light[s - 1];
        if !qs.connectible() || qs.hit().is_none() {
            return None;
        }
        let u = sampler.next_2d();
        let cs = scene.camera.sample_wi(qs.p, u)?;
        let lens = Vertex::camera(cs.p_lens, crate::color::Rgb::splat(cs.we / cs.pdf.0));
        l = qs.beta * qs.f(&lens, TransportMode::Importance) * lens.beta;
        if l == Rgb::ZERO || !visible(scene, qs, &lens, rays) {
            return None;
        }
        raster = Some(cs.raster);
        sampled = Some(lens);
    } else if s == 1 {
        // Next-event estimation: a fresh point on a light.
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
        let ng = if light_ref.is_delta() { glam::Vec3::ZERO } else { ls.n };
        let mut v = Vertex::light(li as u32, ls.p, ls.p_error, ng, ls.li / (pmf * ls.pdf.0), PdfArea(0.0));
        if light_ref.is_infinite() {
            v = v.at_infinity(-ls.wi);
        }
        v.pdf_fwd = v.pdf_light_origin(scene);
        l = pt.beta * pt.f(&v, TransportMode::Radiance) * v.beta;
        if l == Rgb::ZERO || !visible(scene, pt, &v, rays) {
            return None;
        }
        sampled = Some(v);
    } else {
        let (qs, pt) = (&light[s - 1], &camera[t - 1]);
        if !qs.connectible() || !pt.connectible() || qs.hit().is_none() || pt.hit().is_none() {
            return None;
        }
        let dist2 = (qs.p - pt.p).length_squared();
        if !(dist2 > 0.0) {
            return None;
        }
        l = qs.beta * qs.f(pt, TransportMode::Importance) * pt.f(qs, TransportMode::Radiance) * pt.beta / dist2;
        if l == Rgb::ZERO || !visible(scene, qs, pt, rays) {
            return None;
        }
    }
    if l == Rgb::ZERO {
        return None;
    }
    let weight = mis_weight(scene, light, camera, sampled.as_ref(), s, t);
    Some(Connection { l, weight, raster })
}
