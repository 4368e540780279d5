//! Rays, local frames, primitives (triangles and analytic spheres), robust ray spawning and the
//! acceleration structure that finds the closest hit among all primitives of a scene.

mod bvh;
#[cfg(test)]
mod bvh_tests;
mod differential;
mod frame;
mod hit;
mod leaf;
mod offset;
mod ray;
#[cfg(test)]
mod spawn_tests;
mod sphere;
#[cfg(test)]
mod test_scenes;
mod traversal;
mod triangle;
mod wide;
#[cfg(test)]
mod wide_tests;

pub use bvh::{Bvh, BvhStats, MemoryUse};
pub use differential::{tangent_frame, SurfaceDiff};
pub use frame::Frame;
pub use hit::{spawn_ray_between, SurfaceHit, SHADOW_EPSILON};
pub use offset::{gamma, next_float_down, next_float_up, offset_ray_origin};
pub use ray::Ray;
pub use sphere::Sphere;
pub use triangle::{Triangle, VertexAttributes};

use glam::Vec3;

/// Axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Bounds {
    /// The empty box (union identity).
    pub const EMPTY: Bounds = Bounds { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    /// Smallest box holding both.
    pub fn union(self, o: Bounds) -> Bounds {
        Bounds { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// Smallest box holding the box and the point.
    pub fn include(self, p: Vec3) -> Bounds {
        Bounds { min: self.min.min(p), max: self.max.max(p) }
    }

    /// Length of the diagonal (zero for a point, NaN-free for the empty box).
    pub fn diagonal(self) -> f32 {
        if self.min.x > self.max.x {
            0.0
        } else {
            (self.max - self.min).length()
        }
    }

    /// Centre of the box.
    pub fn center(self) -> Vec3 {
        0.5 * (self.min + self.max)
    }
}

/// One primitive of the scene: a triangle or an analytic sphere, with the shape it belongs to.
#[derive(Clone, Copy, Debug)]
pub enum Primitive {
    /// A triangle.
    Triangle(Triangle),
    /// An analytic sphere.
    Sphere(Sphere),
}

impl Primitive {
    /// Bounds of the primitive.
    pub fn bounds(&self) -> Bounds {
        match self {
            Primitive::Triangle(t) => t.bounds(),
            Primitive::Sphere(s) => s.bounds(),
        }
    }

    /// Ray parameter of the nearest intersection in (0, ray.t_max), or infinity.
    #[inline]
    pub fn intersect_t(&self, ray: &Ray) -> f32 {
        match self {
            Primitive::Triangle(t) => t.intersect_t(ray),
            Primitive::Sphere(s) => s.intersect_t(ray),
        }
    }

    /// The full surface record of a hit at ray parameter `t` (found by [`Primitive::intersect_t`]);
    /// a triangle's shading data comes from `attrs`.
    pub fn surface_hit(&self, ray: &Ray, t: f32, prim: u32, attrs: &VertexAttributes) -> SurfaceHit {
        match self {
            Primitive::Triangle(tri) => tri.surface_hit(ray, t, prim, attrs),
            Primitive::Sphere(s) => s.surface_hit(ray, t, prim),
        }
    }

    /// Surface area.
    pub fn area(&self) -> f32 {
        match self {
            Primitive::Triangle(t) => t.area(),
            Primitive::Sphere(s) => s.area(),
        }
    }

    /// Index of the scene shape this primitive belongs to.
    pub fn shape(&self) -> u32 {
        match self {
            Primitive::Triangle(t) => t.shape(),
            Primitive::Sphere(s) => s.shape,
        }
    }
}

/// All primitives of a scene with their acceleration structure.
#[derive(Debug)]
pub struct Geometry {
    prims: Vec<Primitive>,
    attrs: VertexAttributes,
    bvh: Bvh,
    bounds: Bounds,
}

impl Geometry {
    /// Builds the BVH over `prims`, none of whose triangles has shading normals or texture
    /// coordinates.
    pub fn new(prims: Vec<Primitive>) -> Self {
        Self::with_attributes(prims, VertexAttributes::default())
    }

    /// Builds the BVH over `prims`, whose triangles' shading data is stored in `attrs`.
    pub fn with_attributes(prims: Vec<Primitive>, attrs: VertexAttributes) -> Self {
        let bounds = prims.iter().fold(Bounds::EMPTY, |b, p| b.union(p.bounds()));
        let bvh = Bvh::build(&prims);
        Self { prims, attrs, bvh, bounds }
    }

    /// The primitives, indexed by the `prim` field of a [`SurfaceHit`].
    pub fn primitives(&self) -> &[Primitive] {
        &self.prims
    }

    /// The triangles' per-vertex shading normals and texture coordinates.
    pub fn attributes(&self) -> &VertexAttributes {
        &self.attrs
    }

    /// The per-vertex shading normals of `t` (a triangle of this geometry), when it has them.
    #[inline]
    pub fn normals(&self, t: &Triangle) -> Option<&[Vec3; 3]> {
        self.attrs.normals(t)
    }

    /// Bounds of the whole scene.
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// Statistics of the acceleration structure (build time, node count).
    pub fn bvh_stats(&self) -> BvhStats {
        self.bvh.stats()
    }

    /// Hash of the acceleration structure's nodes and leaf order (equal trees, equal hashes).
    pub fn bvh_fingerprint(&self) -> u64 {
        self.bvh.fingerprint()
    }

    /// Bytes held by the primitive records and the BVH, by part.
    pub fn memory(&self) -> MemoryUse {
        MemoryUse {
            primitives: std::mem::size_of_val(self.prims.as_slice()),
            attributes: self.attrs.bytes(),
            ..self.bvh.memory()
        }
    }

    /// Closest intersection along the ray within (0, t_max).
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceHit> {
        let (prim, t, bary) = self.bvh.closest_with_barycentrics(ray, &self.prims)?;
        Some(match (&self.prims[prim as usize], bary) {
            (Primitive::Triangle(tri), Some((b1, b2))) => tri.surface_hit_at(t, b1, b2, prim, &self.attrs),
            (p, _) => p.surface_hit(ray, t, prim, &self.attrs),
        })
    }

    /// True when anything blocks the ray within (0, t_max).
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.bvh.any(ray, &self.prims)
    }
}
