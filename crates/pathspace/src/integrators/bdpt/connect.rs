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
    let paths = Subpaths { light, camera, light_back: &[], camera_back: &[] };
    connect_in(scene, &paths, (s, t), sampler, rays)
}

/// Both subpaths of a sample, with what each connectible surface vertex's connections share about
/// its predecessor ([`Back`], index for index; empty slices: computed per connection).
pub(super) struct Subpaths<'a> {
    pub light: &'a [Vertex],
    pub camera: &'a [Vertex],
    pub light_back: &'a [Option<Back>],
    pub camera_back: &'a [Option<Back>],
}

/// The [`Back`] of vertex `i` of `path`, from `cache` when it holds one per vertex.
#[inline]
fn back_of(path: &[Vertex], cache: &[Option<Back>], i: usize) -> Option<Back> {
    if cache.len() == path.len() {
        cache[i]
    } else {
        Back::of(&path[i], &path[i - 1])
    }
}

/// Fills `out` with the [`Back`] of every vertex of `path` (None for the first and for vertices
/// no connection ends at).
pub(super) fn backs(path: &[Vertex], out: &mut Vec<Option<Back>>) {
    out.clear();
    out.extend(
        path.iter().enumerate().map(|(i, v)| if i > 0 && v.connectible() { Back::of(v, &path[i - 1]) } else { None }),
    );
}

/// [`connect`] over `paths`.
pub(super) fn connect_in(
    scene: &Scene,
    paths: &Subpaths,
    (s, t): (usize, usize),
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Option<Connection> {
    let (light, camera) = (paths.light, paths.camera);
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
        return light_tracing(scene, paths, s, sampler, rays);
    }
    if s == 1 {
        return next_event(scene, paths, t, sampler, rays);
    }
    let (qs, pt) = (&light[s - 1], &camera[t - 1]);
    if !qs.connectible() || !pt.connectible() || qs.hit().is_none() || pt.hit().is_none() {
        return None;
    }
    let dist2 = (qs.p - pt.p).length_squared();
    if !(dist2 > 0.0) {
        return None;
    }
    let ends = back_of(light, paths.light_back, s - 1).zip(back_of(camera, paths.camera_back, t - 1));
    if let Some(pair) = ends.and_then(|(qb, pb)| Pair::new(qs, qb, pt, pb)) {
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
    paths: &Subpaths,
    s: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Option<Connection> {
    let (light, camera) = (paths.light, paths.camera);
    let qs = &light[s - 1];
    if !qs.connectible() || qs.hit().is_none() {
        return None;
    }
    let u = sampler.next_2d();
    let cs = scene.camera.sample_wi(qs.p, u)?;
    let lens = Vertex::camera(cs.p_lens, crate::color::Rgb::splat(cs.we / cs.pdf.0));
    // A surface vertex after another one: its directions are shared by the value and the weight.
    let back = if s >= 2 { back_of(light, paths.light_back, s - 1) } else { None };
    let end = back.zip(unit(lens.p - qs.p)).and_then(|(b, u)| End::new(qs, b, u));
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
    paths: &Subpaths,
    t: usize,
    sampler: &mut dyn Sampler,
    rays: &mut RayStats,
) -> Option<Connection> {
    let (light, camera) = (paths.light, paths.camera);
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
    let end = back_of(camera, paths.camera_back, t - 1).zip(unit(v.p - pt.p)).and_then(|(b, u)| End::new(pt, b, u));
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

/// What every connection ending at a surface vertex reads about the vertex before it on its own
/// subpath: the unit direction towards it (world and shading frame) and how a solid-angle density
/// at the vertex becomes an area density there ([`Vertex::convert_density`], the same arithmetic).
#[derive(Clone, Copy, Debug)]
pub(super) struct Back {
    dir: Vec3,
    local: Vec3,
    to_area: ToArea,
}

/// [`Vertex::convert_density`] towards one fixed vertex, the distance and cosine taken once.
#[derive(Clone, Copy, Debug)]
enum ToArea {
    /// A vertex at infinity: densities stay per solid angle.
    Infinite,
    /// A point without a surface: 1 / dist².
    Point { dist2: f32 },
    /// A surface point: |cos| / dist².
    Surface { cos: f32, dist2: f32 },
}

impl ToArea {
    #[inline]
    fn apply(self, pdf: PdfSolidAngle) -> f32 {
        match self {
            ToArea::Infinite => pdf.0,
            ToArea::Point { dist2 } => pdf.0 / dist2,
            ToArea::Surface { cos, dist2 } => pdf.to_area(dist2, cos).0,
        }
    }
}

impl Back {
    /// The back of surface vertex `v` reached from `prev`; None when `v` has no shading or the
    /// direction cannot be normalised (the general evaluation then handles it).
    pub(super) fn of(v: &Vertex, prev: &Vertex) -> Option<Self> {
        let sh = v.shading.as_ref()?;
        let d = prev.p - v.p;
        let dir = unit(d)?;
        // unit() succeeded, so dist2 > 0: convert_density's first test passes.
        let dist2 = d.length_squared();
        let to_area = if prev.infinite {
            ToArea::Infinite
        } else if prev.on_surface() {
            ToArea::Surface { cos: prev.ng.dot(d / dist2.sqrt()), dist2 }
        } else {
            ToArea::Point { dist2 }
        };
        Some(Self { dir, local: sh.frame.to_local(dir), to_area })
    }
}

/// A surface end of a connection, after a vertex of its own subpath: the directions its value and
/// its MIS densities read, each normalised and taken into the shading frame once (the per-vertex
/// evaluations would repeat them: the same arithmetic, so the same bits).
struct End<'a> {
    v: &'a Vertex,
    frame: &'a crate::geometry::Frame,
    material: &'a crate::materials::Material,
    /// Unit direction towards the other end, world and shading frame.
    other: (Vec3, Vec3),
    /// Towards the previous vertex of this end's subpath.
    back: Back,
}

/// `w` normalised, when its length has a finite positive reciprocal (then `normalize` and
/// `normalize_or_zero` agree on it).
#[inline]
fn unit(w: Vec3) -> Option<Vec3> {
    let rcp = w.length_recip();
    (rcp.is_finite() && rcp > 0.0).then(|| w * rcp)
}

impl<'a> End<'a> {
    fn new(v: &'a Vertex, back: Back, other: Vec3) -> Option<Self> {
        let sh = v.shading.as_ref()?;
        let frame = &sh.frame;
        Some(Self { v, frame, material: &sh.material, other: (other, frame.to_local(other)), back })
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
        let back = (self.back.dir, self.back.local);
        let to_other = self.v.convert_density(self.pdf(back, self.other), other).0;
        let to_prev = self.back.to_area.apply(self.pdf(self.other, back));
        (to_other, to_prev)
    }
}

/// A connection between light vertex qs and camera vertex pt, both on surfaces after a vertex of
/// their own subpaths.
struct Pair<'a> {
    qs: End<'a>,
    pt: End<'a>,
}

impl<'a> Pair<'a> {
    /// None when a direction between the vertices cannot be normalised (the general evaluation
    /// then handles the degenerate case).
    fn new(qs: &'a Vertex, qs_back: Back, pt: &'a Vertex, pt_back: Back) -> Option<Self> {
        let u = unit(qs.p - pt.p)?;
        // pt.p - qs.p is exactly -(qs.p - pt.p), so its normalisation is exactly -u.
        Some(Self { qs: End::new(qs, qs_back, -u)?, pt: End::new(pt, pt_back, u)? })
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
