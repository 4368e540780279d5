//! The specular shapes of a scene (casters), found from their materials: every shape made of a
//! `Mirror` or a smooth `Glass` that does not itself emit. A scene names nothing new.
//!
//! Seeds are drawn uniformly by area over all casters' primitives. A caster point moves on its
//! primitive while it stays inside it; a step across an edge of a mesh is followed by casting a ray to
//! the neighbouring triangle of the same shape.

use super::constraint::{ChainVertex, Event};
use crate::color::Rgb;
use crate::geometry::{gamma, Geometry, Primitive, Ray, SurfaceDiff};
use crate::materials::Material;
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
        Self { kinds, prims, dist }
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
                    (1.0 - b.x - b.y) * t.p[0] + b.x * t.p[1] + b.y * t.p[2]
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
            t.differential(b1, b2)
        }
        Primitive::Sphere(s) => s.differential(p),
    }
}

/// The vertex `v` moved to the surface point nearest `target`, reached from `from` (the vertex
/// before it in the chain). None when the point leaves the caster's shape.
pub fn project(geometry: &Geometry, from: DVec3, v: &ChainVertex, target: DVec3) -> Option<ChainVertex> {
    let prims = geometry.primitives();
    let moved = |prim: u32, diff: SurfaceDiff| Some(ChainVertex { prim, diff, ..*v });
    match &prims[v.prim as usize] {
        Primitive::Sphere(s) => moved(v.prim, s.differential(target)),
        Primitive::Triangle(t) => {
            let (b1, b2) = t.barycentrics_of(target);
            if b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 {
                return moved(v.prim, t.differential(b1, b2));
            }
            // Across an edge: the triangle of the same shape the ray from `from` meets.
            let d = target - from;
            let len = d.length();
            if !(len > 0.0) {
                return None;
            }
            let dir = (d / len).as_vec3();
            let origin = (from + d * 1e-4).as_vec3();
            let ray = Ray { origin, dir, t_max: (2.0 * len) as f32 };
            let hit = geometry.intersect(&ray)?;
            if hit.shape != t.shape {
                return None;
            }
            let Primitive::Triangle(nt) = &prims[hit.prim as usize] else { return None };
            let (_, b1, b2) = nt.plane_crossing(from, d)?;
            let (b1, b2) = (b1.clamp(0.0, 1.0), b2.clamp(0.0, 1.0));
            let s = b1 + b2;
            let (b1, b2) = if s > 1.0 { (b1 / s, b2 / s) } else { (b1, b2) };
            moved(hit.prim, nt.differential(b1, b2))
        }
    }
}

/// The event a caster of `kind` takes at a seed vertex, given one uniform number: mirrors reflect;
/// glass reflects or refracts with probability one half each.
pub fn choose_event(kind: CasterKind, u: f32) -> Event {
    match kind {
        CasterKind::Mirror { .. } => Event::Reflect,
        CasterKind::Glass { .. } if u < 0.5 => Event::Reflect,
        CasterKind::Glass { .. } => Event::Refract,
    }
}

/// A conservative bound on the error of the f32 point of a chain vertex, as the surface records
/// give it: a few ulps of the magnitudes the point is built from.
pub fn differential_error(geometry: &Geometry, v: &ChainVertex) -> Vec3 {
    let p = v.diff.p.as_vec3();
    match &geometry.primitives()[v.prim as usize] {
        Primitive::Triangle(t) => {
            let m = t.p[0].abs().max(t.p[1].abs()).max(t.p[2].abs());
            gamma(8) * (m + p.abs())
        }
        Primitive::Sphere(s) => gamma(5) * (p - s.center).abs() + gamma(3) * (s.center.abs() + p.abs()),
    }
}
