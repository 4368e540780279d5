//! Triangles: the compact primitive record (positions, shape, and indices of the optional per-vertex
//! shading normals and texture coordinates, which live out of line in [`VertexAttributes`] so that
//! meshes without them pay nothing for them), intersection, surface records with error bounds, area.

use super::leaf::LeafTriangle;
use super::{gamma, Bounds, Ray, SurfaceHit};
use glam::{Vec2, Vec3};

/// Marks a triangle without an entry in one of the [`VertexAttributes`] tables.
const NONE: u32 = u32::MAX;

/// A triangle: three positions, its shape, and where its optional shading data is stored (48 bytes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// Vertex positions, counter-clockwise seen from the front side.
    p: [Vec3; 3],
    /// Index of the shape this triangle belongs to.
    shape: u32,
    /// Entry of [`VertexAttributes`]'s normals, or [`NONE`].
    normals: u32,
    /// Entry of [`VertexAttributes`]'s texture coordinates, or [`NONE`].
    uvs: u32,
}

/// The per-vertex shading normals and texture coordinates of the triangles that have them, each
/// stored once and indexed from the [`Triangle`] record.
#[derive(Clone, Debug, Default)]
pub struct VertexAttributes {
    normals: Vec<[Vec3; 3]>,
    uvs: Vec<[Vec2; 3]>,
}

impl VertexAttributes {
    /// The triangle with positions `p` of `shape`, whose per-vertex unit shading normals `n` and
    /// texture coordinates `uv`, when given, are stored here.
    pub fn triangle(&mut self, p: [Vec3; 3], shape: u32, n: Option<[Vec3; 3]>, uv: Option<[Vec2; 3]>) -> Triangle {
        let index = |len: usize| u32::try_from(len).ok().filter(|&i| i != NONE).expect("too many shading records");
        let normals = n.map_or(NONE, |n| {
            let i = index(self.normals.len());
            self.normals.push(n);
            i
        });
        let uvs = uv.map_or(NONE, |uv| {
            let i = index(self.uvs.len());
            self.uvs.push(uv);
            i
        });
        Triangle { p, shape, normals, uvs }
    }

    /// The per-vertex shading normals of `t`, when it has them.
    #[inline]
    pub fn normals(&self, t: &Triangle) -> Option<&[Vec3; 3]> {
        self.normals.get(t.normals as usize)
    }

    /// The per-vertex texture coordinates of `t`, when it has them.
    #[inline]
    pub fn uvs(&self, t: &Triangle) -> Option<&[Vec2; 3]> {
        self.uvs.get(t.uvs as usize)
    }

    /// Bytes of the stored records.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.normals.as_slice()) + std::mem::size_of_val(self.uvs.as_slice())
    }
}

impl Triangle {
    /// A triangle of `shape` with positions `p` and no shading normals or texture coordinates.
    pub fn new(p: [Vec3; 3], shape: u32) -> Self {
        Self { p, shape, normals: NONE, uvs: NONE }
    }

    /// Vertex positions, counter-clockwise seen from the front side.
    #[inline]
    pub fn positions(&self) -> &[Vec3; 3] {
        &self.p
    }

    /// Index of the shape this triangle belongs to.
    #[inline]
    pub fn shape(&self) -> u32 {
        self.shape
    }

    /// Bounds of the three vertices.
    pub fn bounds(&self) -> Bounds {
        Bounds::EMPTY.include(self.p[0]).include(self.p[1]).include(self.p[2])
    }

    /// Area.
    pub fn area(&self) -> f32 {
        0.5 * (self.p[1] - self.p[0]).cross(self.p[2] - self.p[0]).length()
    }

    /// Unit normal of the front side; zero for a degenerate triangle.
    pub fn geometric_normal(&self) -> Vec3 {
        (self.p[1] - self.p[0]).cross(self.p[2] - self.p[0]).normalize_or_zero()
    }

    /// True when the triangle has no area or non-finite vertices, and must not be rendered.
    pub fn is_degenerate(&self) -> bool {
        let c = (self.p[1] - self.p[0]).cross(self.p[2] - self.p[0]);
        !(self.p.iter().all(|v| v.is_finite()) && c.is_finite() && c.length_squared() > 0.0)
    }

    /// Barycentric coordinates (b1, b2) of vertices 1 and 2 and parameter t of the hit in (0, t_max), or
    /// None (Möller–Trumbore in f32; a zero determinant is a miss). The BVH runs the very same test on
    /// its leaf copy of the triangle, so this always agrees with what the traversal found.
    #[inline]
    pub fn intersect_bary(&self, ray: &Ray) -> Option<(f32, f32, f32)> {
        LeafTriangle::new(&self.p).intersect(ray.origin.into(), ray.dir.into(), ray.t_max)
    }

    /// Ray parameter of the hit in (0, t_max), or infinity.
    #[inline]
    pub fn intersect_t(&self, ray: &Ray) -> f32 {
        self.intersect_bary(ray).map_or(f32::INFINITY, |(_, _, t)| t)
    }

    /// Surface record of the hit at parameter `t`. The point is rebuilt from barycentrics, whose error
    /// bound scales with the vertex magnitudes.
    pub fn surface_hit(&self, ray: &Ray, t: f32, prim: u32, attrs: &VertexAttributes) -> SurfaceHit {
        let (b1, b2) = match self.intersect_bary(&Ray { t_max: f32::INFINITY, ..*ray }) {
            Some((b1, b2, _)) => (b1, b2),
            None => (1.0 / 3.0, 1.0 / 3.0),
        };
        self.surface_hit_at(t, b1, b2, prim, attrs)
    }

    /// Surface record at barycentrics (b1, b2) found by [`Triangle::intersect_bary`] (or the BVH's
    /// identical leaf test) at parameter `t`.
    #[inline]
    pub(crate) fn surface_hit_at(&self, t: f32, b1: f32, b2: f32, prim: u32, attrs: &VertexAttributes) -> SurfaceHit {
        let b0 = (1.0 - b1 - b2).max(0.0);
        let p = b0 * self.p[0] + b1 * self.p[1] + b2 * self.p[2];
        let p_error = gamma(7) * ((b0 * self.p[0]).abs() + (b1 * self.p[1]).abs() + (b2 * self.p[2]).abs());
        let ng = self.geometric_normal();
        let ns = match attrs.normals(self) {
            Some(n) => {
                let s = (b0 * n[0] + b1 * n[1] + b2 * n[2]).normalize_or_zero();
                if s == Vec3::ZERO || !s.is_finite() {
                    ng
                } else if s.dot(ng) < 0.0 {
                    -s
                } else {
                    s
                }
            }
            None => ng,
        };
        let uv = match attrs.uvs(self) {
            Some(uv) => b0 * uv[0] + b1 * uv[1] + b2 * uv[2],
            None => Vec2::new(b1, b2),
        };
        SurfaceHit { p, p_error, t, ng, ns, prim, shape: self.shape, uv }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shading_data_lives_out_of_line_and_only_for_triangles_that_have_it() {
        // The record is positions and three indices, whatever the mesh carries.
        assert_eq!(std::mem::size_of::<Triangle>(), 48);
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let n = [Vec3::Z, Vec3::new(0.0, 0.6, 0.8), Vec3::new(0.6, 0.0, 0.8)];
        let uv = [Vec2::ZERO, Vec2::X, Vec2::Y];
        let mut attrs = VertexAttributes::default();
        let plain = attrs.triangle(p, 0, None, None);
        assert_eq!(attrs.bytes(), 0, "a triangle without shading data stores none");
        let textured = attrs.triangle(p, 1, None, Some(uv));
        let smooth = attrs.triangle(p, 2, Some(n), None);
        let both = attrs.triangle(p, 3, Some(n.map(|v| -v)), Some(uv.map(|v| 2.0 * v)));
        assert_eq!(attrs.bytes(), 2 * 36 + 2 * 24);
        assert_eq!((attrs.normals(&plain), attrs.uvs(&plain)), (None, None));
        assert_eq!((attrs.normals(&textured), attrs.uvs(&textured)), (None, Some(&uv)));
        assert_eq!((attrs.normals(&smooth), attrs.uvs(&smooth)), (Some(&n), None));
        assert_eq!(attrs.normals(&both), Some(&n.map(|v| -v)));
        assert_eq!(attrs.uvs(&both), Some(&uv.map(|v| 2.0 * v)));
        assert_eq!([plain.shape(), textured.shape(), smooth.shape(), both.shape()], [0, 1, 2, 3]);
        assert_eq!(Triangle::new(p, 0), plain);
        // The surface record interpolates the looked-up data (and the flat defaults without it).
        let (b1, b2) = (0.25, 0.5);
        let hit = both.surface_hit_at(1.0, b1, b2, 3, &attrs);
        assert!((hit.uv - Vec2::new(0.5, 1.0)).length() < 1e-6, "{:?}", hit.uv);
        assert!(hit.ns.dot(Vec3::Z) > 0.0, "the shading normal is flipped into ng's hemisphere");
        let flat = plain.surface_hit_at(1.0, b1, b2, 0, &attrs);
        assert_eq!((flat.ns, flat.uv), (Vec3::Z, Vec2::new(b1, b2)));
    }
}
