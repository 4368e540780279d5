//! The compact triangle layout stored in BVH leaf order, and the one ray–triangle test that both the
//! traversal and [`super::Triangle`] use, so the hit found during traversal and the barycentrics of
//! the surface record come from the very same floating-point operations.

use glam::{Vec3, Vec3A};

/// A triangle prepared for intersection: a vertex, two edges and their (unnormalised) cross product,
/// 64 bytes on a cache line of its own.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
pub(crate) struct LeafTriangle {
    v0: Vec3A,
    /// `v0 - v1`.
    e1: Vec3A,
    /// `v2 - v0`.
    e2: Vec3A,
    /// `e1 × e2`.
    ng: Vec3A,
}

impl LeafTriangle {
    /// Prepares the triangle with vertices `p`.
    #[inline]
    pub(crate) fn new(p: &[Vec3; 3]) -> Self {
        let v0 = Vec3A::from(p[0]);
        let e1 = v0 - Vec3A::from(p[1]);
        let e2 = Vec3A::from(p[2]) - v0;
        Self { v0, e1, e2, ng: e1.cross(e2) }
    }

    /// Möller–Trumbore in the layout of Áfra's / madmann91's variant (one cross product per test):
    /// barycentrics (b1, b2) of vertices 1 and 2 and the parameter t in (0, t_max), or None. A zero or
    /// non-finite determinant gives infinities or NaNs that fail the comparisons, so degenerate
    /// triangles and rays in the triangle's plane are never hit.
    #[inline(always)]
    pub(crate) fn intersect(&self, origin: Vec3A, dir: Vec3A, t_max: f32) -> Option<(f32, f32, f32)> {
        let c = self.v0 - origin;
        let r = dir.cross(c);
        let inv_det = 1.0 / self.ng.dot(dir);
        let b1 = r.dot(self.e2) * inv_det;
        let b2 = r.dot(self.e1) * inv_det;
        let t = self.ng.dot(c) * inv_det;
        if b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 && t > 0.0 && t < t_max {
            Some((b1, b2, t))
        } else {
            None
        }
    }
}
