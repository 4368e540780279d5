//! Analytic spheres: exact intersection with a refined root, error bounds, area.

use super::{gamma, Bounds, Ray, SurfaceHit};
use glam::Vec3;
use std::f32::consts::PI;

/// A sphere; its front side faces outwards.
#[derive(Clone, Copy, Debug)]
pub struct Sphere {
    /// Centre.
    pub center: Vec3,
    /// Radius (positive).
    pub radius: f32,
    /// Index of the shape this sphere belongs to.
    pub shape: u32,
}

impl Sphere {
    /// Bounds.
    pub fn bounds(&self) -> Bounds {
        Bounds { min: self.center - Vec3::splat(self.radius), max: self.center + Vec3::splat(self.radius) }
    }

    /// Area.
    pub fn area(&self) -> f32 {
        4.0 * PI * self.radius * self.radius
    }

    /// Nearest root of |o + t d - c|² = r² in (0, t_max), or infinity. The quadratic is solved in f64
    /// in the numerically stable form, so grazing rays and spheres far from the origin stay exact.
    #[inline]
    pub fn intersect_t(&self, ray: &Ray) -> f32 {
        let o = (ray.origin - self.center).as_dvec3();
        let d = ray.dir.as_dvec3();
        let r = self.radius as f64;
        let a = d.length_squared();
        let b = 2.0 * o.dot(d);
        // c = |o|² - r², written as a product so it does not cancel for points near the surface.
        let ol = o.length();
        let c = (ol - r) * (ol + r);
        // Discriminant via the perpendicular distance of the centre from the line (Hearn & Baker).
        let v = o - (b / (2.0 * a)) * d;
        let len = v.length();
        let disc = 4.0 * a * (r + len) * (r - len);
        if disc < 0.0 || a == 0.0 {
            return f32::INFINITY;
        }
        let root = disc.sqrt();
        let q = if b < 0.0 { -0.5 * (b - root) } else { -0.5 * (b + root) };
        let (mut t0, mut t1) = (q / a, c / q);
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        let t_max = ray.t_max as f64;
        for t in [t0, t1] {
            if t > 0.0 && t < t_max {
                let tf = t as f32;
                if tf > 0.0 && tf < ray.t_max {
                    return tf;
                }
            }
        }
        f32::INFINITY
    }

    /// Surface record: the point is projected back onto the sphere, which bounds its error by a few
    /// ulps of its distance from the centre plus the rounding of the centre itself.
    pub fn surface_hit(&self, ray: &Ray, t: f32, prim: u32) -> SurfaceHit {
        let local = (ray.at(t) - self.center).as_dvec3();
        let len = local.length();
        let local =
            if len > 0.0 { local * (self.radius as f64 / len) } else { glam::DVec3::new(0.0, 0.0, self.radius as f64) };
        let p = (self.center.as_dvec3() + local).as_vec3();
        let p_error = gamma(5) * local.as_vec3().abs() + gamma(2) * (self.center.abs() + p.abs());
        let n = local.normalize().as_vec3();
        SurfaceHit { p, p_error, t, ng: n, ns: n, prim, shape: self.shape }
    }
}
