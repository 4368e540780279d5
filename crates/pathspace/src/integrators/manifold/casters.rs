//! The specular shapes of a scene (casters), found from their materials: every shape made of a
//! `Mirror` or a smooth `Glass` that does not itself emit. A scene names nothing new.
//!
//! Seeds are drawn uniformly by area over all casters' primitives. A caster point moves on its
//! primitive while it stays inside it; a step across an edge of a mesh walks onto the neighbouring
//! triangle ([`walk`](super::walk)).

use super::constraint::{ChainVertex, Event};
use super::walk::{walk, Adjacency, Surfaces};
use crate::color::Rgb;
use crate::geometry::{gamma, Geometry, Primitive, SurfaceDiff};
use crate::materials::{fresnel_dielectric, refract, Material};
use crate::sampling::{warp, Distribution1d};
use crate::scene::ShapeInfo;
use glam::{DVec3, Vec2, Vec3};

/// How a caster scatters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CasterKind {
    /// A perfect mirror of this reflectance.
    Mirror {
        /// Reflectance per channel.
        reflectance: Rgb,
    },
    /// A smooth dielectric.
    Glass {
        /// Index of refraction, inside over outside.
        ior: f32,
        /// Factor on transmitted light.
        tint: Rgb,
    },
}

impl CasterKind {
    /// The caster kind of a material, if it is one.
    pub fn of(m: &Material) -> Option<CasterKind> {
        match m {
            Material::Mirror(m) => Some(CasterKind::Mirror { reflectance: m.reflectance }),
            Material::Glass(g) => Some(CasterKind::Glass { ior: g.ior, tint: g.tint }),
            _ => None,
        }
    }

    /// Index of refraction (1 for a mirror).
    pub fn ior(&self) -> f64 {
        match self {
            CasterKind::Mirror { .. } => 1.0,
            CasterKind::Glass { ior, .. } => *ior as f64,
        }
    }
}

/// The casters of a scene.
#[derive(Clone, Debug, Default)]
pub struct Casters {
    /// Per shape, its caster kind.
    kinds: Vec<Option<CasterKind>>,
    /// Caster primitives (indices into the geometry).
    prims: Vec<u32>,
    /// Choice among `prims` in proportion to area.
    dist: Option<Distribution1d>,
    /// Neighbours of the caster triangles, for steps across their edges.
    adjacency: Adjacency,
    /// Per light of the scene, whether [`ManifoldMode::Auto`](super::ManifoldMode::Auto) gives it to
    /// manifold sampling ([`auto`](super::auto)); empty until [`Casters::pick_lights`].
    auto: Vec<bool>,
}

impl Casters {
    /// Finds the casters among the shapes of a scene.
    pub fn new(geometry: &Geometry, materials: &[Material], shapes: &[ShapeInfo]) -> Self {
        let kinds: Vec<Option<CasterKind>> = shapes
            .iter()
            .map(|s| if s.light.is_some() { None } else { CasterKind::of(&materials[s.material as usize]) })
            .collect();
        let (mut prims, mut areas) = (Vec::new(), Vec::new());
        for (i, p) in geometry.primitives().iter().enumerate() {
            if kinds.get(p.shape() as usize).copied().flatten().is_some() && p.area() > 0.0 {
                prims.push(i as u32);
                areas.push(p.area());
            }
        }
        let dist = (!prims.is_empty()).then(|| Distribution1d::new(&areas));
        let adjacency = Adjacency::new(geometry, |shape| kinds.get(shape as usize).copied().flatten().is_some());
        Self { kinds, prims, dist, adjacency, auto: Vec::new() }
    }

    /// Decides, per light of the scene, whether Auto gives it to manifold sampling
    /// ([`auto::auto_lights`](super::auto::auto_lights)).
    pub fn pick_lights(&mut self, lights: &[crate::lights::Light], geometry: &Geometry) {
        self.auto = super::auto::auto_lights(lights, geometry, self);
    }

    /// Whether Auto gives light `light` to manifold sampling (false for an unknown index). Asked
    /// through [`ManifoldSettings::covers`](super::ManifoldSettings::covers).
    #[inline]
    pub fn auto_light(&self, light: usize) -> bool {
        self.auto.get(light).copied().unwrap_or(false)
    }

    /// The caster primitives (indices into the geometry).
    pub fn primitives(&self) -> &[u32] {
        &self.prims
    }

    /// The casters' surfaces in `geometry` (the scene's), for the solver.
    pub fn surfaces<'a>(&'a self, geometry: &'a Geometry) -> Surfaces<'a> {
        Surfaces { geometry, adjacency: &self.adjacency }
    }

    /// True when the scene has no caster.
    pub fn is_empty(&self) -> bool {
        self.prims.is_empty()
    }

    /// The caster kind of a shape, None when it is not a caster.
    #[inline]
    pub fn kind(&self, shape: u32) -> Option<CasterKind> {
        self.kinds.get(shape as usize).copied().flatten()
    }

    /// A point uniformly distributed by area over all casters, from three uniform numbers: its
    /// primitive and position.
    pub fn sample_point(&self, geometry: &Geometry, uc: f32, u: Vec2) -> Option<(u32, Vec3)> {
        let (k, _, _) = self.dist.as_ref()?.sample(uc)?;
        let prim = self.prims[k];
        Some((
            prim,
            match geometry.primitives()[prim as usize] {
                Primitive::Triangle(t) => {
                    let b = warp::sample_uniform_triangle(u);
                    let p = t.positions();
                    (1.0 - b.x - b.y) * p[0] + b.x * p[1] + b.y * p[2]
                }
                Primitive::Sphere(s) => s.center + s.radius * warp::sample_uniform_sphere(u),
            },
        ))
    }
}

/// The differential geometry of primitive `prim` at (the point of it nearest) `p`.
pub fn differential_at(geometry: &Geometry, prim: u32, p: DVec3) -> SurfaceDiff {
    match &geometry.primitives()[prim as usize] {
        Primitive::Triangle(t) => {
            let (b1, b2) = t.barycentrics_of(p);
            t.differential(b1, b2, geometry.normals(t))
        }
        Primitive::Sphere(s) => s.differential(p),
    }
}

/// The vertex `v` moved by the step to `target` (a point of its tangent plane): on a sphere, the
/// sphere point nearest it; on a mesh, where the step ends after walking over the triangles' edges
/// ([`walk`]). None when the step reaches a boundary of the mesh.
pub fn project(s: &Surfaces, v: &ChainVertex, target: DVec3) -> Option<ChainVertex> {
    let moved = |prim: u32, diff: SurfaceDiff| Some(ChainVertex { prim, diff, ..*v });
    match &s.geometry.primitives()[v.prim as usize] {
        Primitive::Sphere(sp) => moved(v.prim, sp.differential(target)),
        Primitive::Triangle(_) => {
            let (prim, b1, b2) = walk(s, v.prim, v.diff.p, target - v.diff.p)?;
            let Primitive::Triangle(t) = &s.geometry.primitives()[prim as usize] else { return None };
            moved(prim, t.differential(b1, b2, s.geometry.normals(t)))
        }
    }
}

/// The event a caster of `kind` takes at a seed vertex reached by a ray whose reversed direction
/// makes cosine `cos_o` with the shading normal, given one uniform number: mirrors reflect; glass
/// reflects with its Fresnel reflectance at that incidence (always under total internal reflection)
/// and refracts otherwise.
pub fn choose_event(kind: CasterKind, cos_o: f32, u: f32) -> Event {
    match kind {
        CasterKind::Mirror { .. } => Event::Reflect,
        CasterKind::Glass { ior, .. } if u < fresnel_dielectric(cos_o, ior) => Event::Reflect,
        CasterKind::Glass { .. } => Event::Refract,
    }
}

/// The event that lets light through a caster along a straight seed: refraction at glass,
/// reflection at a mirror.
pub fn transmitting_event(kind: CasterKind) -> Event {
    match kind {
        CasterKind::Mirror { .. } => Event::Reflect,
        CasterKind::Glass { .. } => Event::Refract,
    }
}

/// The direction leaving a vertex with shading normal `n` after `event`, for light arriving along
/// `wo` (pointing back towards where it came from); None under total internal reflection.
pub fn scatter_f32(event: Event, wo: Vec3, n: Vec3, ior: f32) -> Option<Vec3> {
    match event {
        Event::Reflect => Some(2.0 * wo.dot(n) * n - wo),
        Event::Refract => {
            let (nn, eta) = if wo.dot(n) > 0.0 { (n, ior) } else { (-n, 1.0 / ior) };
            refract(wo, nn, eta)
        }
    }
}

/// A conservative bound on the error of the f32 point of a chain vertex, as the surface records
/// give it: a few ulps of the magnitudes the point is built from.
pub fn differential_error(geometry: &Geometry, v: &ChainVertex) -> Vec3 {
    let p = v.diff.p.as_vec3();
    match &geometry.primitives()[v.prim as usize] {
        Primitive::Triangle(t) => {
            let [a, b, c] = t.positions();
            let m = a.abs().max(b.abs()).max(c.abs());
            gamma(8) * (m + p.abs())
        }
        Primitive::Sphere(s) => gamma(5) * (p - s.center).abs() + gamma(3) * (s.center.abs() + p.abs()),
    }
}
