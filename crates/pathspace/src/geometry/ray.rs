//! A ray with a parametric extent.

use glam::Vec3;

/// A ray `origin + t * dir` for t in (0, t_max). `dir` need not be unit length: shadow rays between
/// two points use the unnormalised difference and t_max just under one.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    /// Origin (already offset off the surface it leaves).
    pub origin: Vec3,
    /// Direction.
    pub dir: Vec3,
    /// Largest parameter considered.
    pub t_max: f32,
}

impl Ray {
    /// A ray without an upper bound.
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self { origin, dir, t_max: f32::INFINITY }
    }

    /// The point at parameter t.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.dir
    }
}
