//! Camera and light subpaths by random walk.

use super::Vertex;
use crate::color::{is_finite, Rgb};
use crate::geometry::Ray;
use crate::integrators::RayStats;
use crate::materials::TransportMode;
use crate::measure::{PdfArea, PdfSolidAngle};
use crate::sampling::{Sampler, Stream};
use crate::scene::Scene;
use glam::Vec2;

/// How a walk leaves its first vertex: the ray, the throughput it carries, the solid-angle density
/// the ray's direction was sampled with, and what the walk transports.
#[derive(Clone, Copy, Debug)]
pub struct WalkStart {
    /// The first ray.
    pub ray: Ray,
    /// Throughput at the first vertex.
    pub beta: Rgb,
    /// Density of the first ray's direction.
    pub pdf_dir: PdfSolidAngle,
    /// Radiance (camera subpaths) or importance (light subpaths).
    pub mode: TransportMode,
}

/// Extends `path` (which holds its first vertex) by tracing the start's ray and sampling BSDFs until
/// it holds `max_vertices` vertices, the path leaves the scene, or it is absorbed. Each bounce reads
/// three numbers from the sampler's current stream. Returns false when the walk ended on a non-finite
/// throughput (a material returned NaN or infinity): the caller drops the sample and counts it.
pub fn random_walk(
    scene: &Scene,
    start: WalkStart,
    sampler: &mut dyn Sampler,
    max_vertices: usize,
    path: &mut Vec<Vertex>,
    rays: &mut RayStats,
) -> bool {
    let WalkStart { mut ray, mut beta, pdf_dir, mode } = start;
    let mut pdf_fwd = pdf_dir;
    while path.len() < max_vertices {
        rays.extension += 1;
        let prev = path.last().expect("a walk starts from a vertex");
        let Some(hit) = scene.intersect(&ray) else {
            if mode == TransportMode::Radiance && !scene.environment.is_empty() {
                path.push(Vertex::escaped(prev.p, ray.dir.normalize(), beta, pdf_fwd));
            }
            break;
        };
        let wo = (-ray.dir).normalize();
        // The material is looked up here once: every strategy later reads it from the vertex.
        let mut v = Vertex::surface(hit, wo, beta, scene.material(&hit));
        v.pdf_fwd = prev.convert_density(pdf_fwd, &v);
        path.push(v);
        let n = path.len();
        if n >= max_vertices {
            break;
        }
        let uc = sampler.next_1d();
        let u = sampler.next_2d();
        let sp = path[n - 1].scatter(wo, mode).expect("a surface vertex has a material");
        let Some((wi, bs)) = sp.sample(uc, u) else {
            break;
        };
        beta *= bs.f * (bs.wi.z.abs() / bs.pdf.0);
        if !is_finite(beta) {
            return false;
        }
        if beta == Rgb::ZERO {
            break;
        }
        let (fwd, rev) = if bs.delta { (PdfSolidAngle(0.0), PdfSolidAngle(0.0)) } else { (bs.pdf, sp.pdf_reverse(wi)) };
        path[n - 1].delta |= bs.delta;
        pdf_fwd = fwd;
        let rev_area = path[n - 1].convert_density(rev, &path[n - 2]);
        path[n - 2].pdf_rev = rev_area;
        ray = hit.spawn_ray(wi);
    }
    true
}

/// The camera subpath through raster position `raster` (the first vertex is on the lens). Reads the lens
/// sample and then each bounce from the camera stream. False when a throughput became non-finite.
pub fn camera_subpath(
    scene: &Scene,
    raster: Vec2,
    sampler: &mut dyn Sampler,
    max_vertices: usize,
    path: &mut Vec<Vertex>,
    rays: &mut RayStats,
) -> bool {
    path.clear();
    if max_vertices == 0 {
        return true;
    }
    sampler.start_stream(Stream::Camera);
    let lens = sampler.next_2d();
    let ray = scene.camera.generate_ray(raster, lens);
    // Camera rays are generated with density We, so the lens vertex starts with unit throughput.
    path.push(Vertex::camera(ray.origin, Rgb::ONE));
    let (_, pdf_dir) = scene.camera.pdf_we(ray.dir);
    let start = WalkStart { ray, beta: Rgb::ONE, pdf_dir, mode: TransportMode::Radiance };
    random_walk(scene, start, sampler, max_vertices, path, rays)
}

/// The light subpath: a light chosen in proportion to power, a point and direction on it, then each
/// bounce, all from the light stream. False when a throughput became non-finite.
pub fn light_subpath(
    scene: &Scene,
    sampler: &mut dyn Sampler,
    max_vertices: usize,
    path: &mut Vec<Vertex>,
    rays: &mut RayStats,
) -> bool {
    path.clear();
    if max_vertices == 0 {
        return true;
    }
    sampler.start_stream(Stream::Light);
    let u_light = sampler.next_1d();
    let u_prim = sampler.next_1d();
    let u_pos = sampler.next_2d();
    let u_dir = sampler.next_2d();
    let Some((li, pmf, _)) = scene.light_distribution.sample(u_light) else {
        return true;
    };
    let light = &scene.lights[li];
    let Some(e) = light.sample_le(&scene.geometry, u_prim, u_pos, u_dir) else {
        return true;
    };
    if e.le == Rgb::ZERO || !(e.pdf_pos.0 > 0.0) || !(e.pdf_dir.0 > 0.0) {
        return true;
    }
    let delta = light.is_delta();
    let ng = if delta { glam::Vec3::ZERO } else { e.n };
    let pdf_origin = PdfArea(pmf * e.pdf_pos.0);
    let v = Vertex::light(li as u32, e.p, e.p_error, ng, e.le, pdf_origin);
    path.push(if light.is_infinite() { v.at_infinity(e.dir) } else { v });
    let cos = if delta { 1.0 } else { e.n.dot(e.dir).abs() };
    let beta = e.le * (cos / (pdf_origin.0 * e.pdf_dir.0));
    let origin = crate::geometry::offset_ray_origin(e.p, e.p_error, e.n, e.dir);
    let start = WalkStart { ray: Ray::new(origin, e.dir), beta, pdf_dir: e.pdf_dir, mode: TransportMode::Importance };
    let ok = random_walk(scene, start, sampler, max_vertices, path, rays);
    if light.is_infinite() {
        start_at_infinity(scene, path);
    }
    ok
}

/// The densities of a light subpath that starts at infinity: its first vertex's per solid angle
/// (the direction), the next one's the disk's projected onto it (see [`Vertex`]).
fn start_at_infinity(scene: &Scene, path: &mut [Vertex]) {
    path[0].pdf_fwd = path[0].pdf_light_origin(scene);
    if path.len() > 1 {
        path[1].pdf_fwd = path[0].pdf_light(scene, &path[1]);
    }
}
