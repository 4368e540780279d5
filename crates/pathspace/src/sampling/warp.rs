//! Warps from the unit square to points and directions. Each warp comes as `sample_*`, `pdf_*` and
//! `invert_*`; the inverse maps a sample back to the uniform numbers that produced it, which the tests
//! use to check that the three agree, and which later lets a Metropolis chain start from a given path.
//!
//! Directions are in a local frame whose z axis is the surface normal.

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, FRAC_PI_2, FRAC_PI_4, PI};

/// Shirley–Chiu concentric map from the square to the unit disk (area preserving up to a constant).
pub fn sample_concentric_disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) =
        if o.x.abs() > o.y.abs() { (o.x, FRAC_PI_4 * (o.y / o.x)) } else { (o.y, FRAC_PI_2 - FRAC_PI_4 * (o.x / o.y)) };
    r * Vec2::new(theta.cos(), theta.sin())
}

/// Density of [`sample_concentric_disk`] per unit area of the disk.
pub fn pdf_concentric_disk(p: Vec2) -> f32 {
    if p.length_squared() <= 1.0 {
        FRAC_1_PI
    } else {
        0.0
    }
}

/// Inverse of [`sample_concentric_disk`].
pub fn invert_concentric_disk(p: Vec2) -> Vec2 {
    let r = p.length();
    if r == 0.0 {
        return Vec2::splat(0.5);
    }
    let mut phi = p.y.atan2(p.x);
    if phi < -FRAC_PI_4 {
        phi += 2.0 * PI;
    }
    let (a, b);
    if phi < FRAC_PI_4 {
        a = r;
        b = phi * a / FRAC_PI_4;
    } else if phi < 3.0 * FRAC_PI_4 {
        b = r;
        a = -(phi - FRAC_PI_2) * b / FRAC_PI_4;
    } else if phi < 5.0 * FRAC_PI_4 {
        a = -r;
        b = (phi - PI) * a / FRAC_PI_4;
    } else {
        b = -r;
        a = -(phi - 3.0 * FRAC_PI_2) * b / FRAC_PI_4;
    }
    Vec2::new((a + 1.0) * 0.5, (b + 1.0) * 0.5).clamp(Vec2::ZERO, Vec2::ONE)
}

/// Cosine-weighted direction on the hemisphere around +z (Malley's method).
pub fn sample_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = sample_concentric_disk(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// Density of [`sample_cosine_hemisphere`] per unit solid angle: cos(theta) / pi above the horizon.
pub fn pdf_cosine_hemisphere(w: Vec3) -> f32 {
    if w.z > 0.0 {
        w.z * FRAC_1_PI
    } else {
        0.0
    }
}

/// Inverse of [`sample_cosine_hemisphere`].
pub fn invert_cosine_hemisphere(w: Vec3) -> Vec2 {
    invert_concentric_disk(Vec2::new(w.x, w.y))
}

/// Uniform direction on the unit sphere.
pub fn sample_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`sample_uniform_sphere`]: 1 / (4 pi).
pub fn pdf_uniform_sphere() -> f32 {
    0.25 * FRAC_1_PI
}

/// Inverse of [`sample_uniform_sphere`].
pub fn invert_uniform_sphere(w: Vec3) -> Vec2 {
    let mut phi = w.y.atan2(w.x);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    Vec2::new((1.0 - w.z) * 0.5, phi / (2.0 * PI)).clamp(Vec2::ZERO, Vec2::ONE)
}

/// Uniform direction inside the cone of half-angle acos(`cos_max`) around +z.
pub fn sample_uniform_cone(u: Vec2, cos_max: f32) -> Vec3 {
    let z = 1.0 - u.x * (1.0 - cos_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Density of [`sample_uniform_cone`]: 1 / (2 pi (1 - cos_max)) inside the cone.
pub fn pdf_uniform_cone(w: Vec3, cos_max: f32) -> f32 {
    if w.z >= cos_max && cos_max < 1.0 {
        1.0 / (2.0 * PI * (1.0 - cos_max))
    } else {
        0.0
    }
}

/// Inverse of [`sample_uniform_cone`].
pub fn invert_uniform_cone(w: Vec3, cos_max: f32) -> Vec2 {
    let mut phi = w.y.atan2(w.x);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    Vec2::new((1.0 - w.z) / (1.0 - cos_max), phi / (2.0 * PI)).clamp(Vec2::ZERO, Vec2::ONE)
}

/// Uniform barycentric coordinates (b0, b1) on a triangle; b2 = 1 - b0 - b1. Uses the low-distortion
/// map of Heitz (2019) so that the inverse is simple.
pub fn sample_uniform_triangle(u: Vec2) -> Vec2 {
    let (b0, b1);
    if u.x < u.y {
        b0 = u.x / 2.0;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2.0;
        b0 = u.x - b1;
    }
    Vec2::new(b0, b1)
}

/// Density of [`sample_uniform_triangle`] per unit area of a triangle of area `area`.
pub fn pdf_uniform_triangle(area: f32) -> f32 {
    if area > 0.0 {
        1.0 / area
    } else {
        0.0
    }
}

/// Inverse of [`sample_uniform_triangle`].
pub fn invert_uniform_triangle(b: Vec2) -> Vec2 {
    let (b0, b1) = (b.x, b.y);
    if b0 > b1 {
        // Branch u.x >= u.y: b1 = u.y / 2, b0 = u.x - b1.
        Vec2::new(b0 + b1, 2.0 * b1)
    } else {
        Vec2::new(2.0 * b0, b1 + b0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::{IndependentSampler, Sampler};

    fn close2(a: Vec2, b: Vec2) -> bool {
        (a - b).abs().max_element() < 2e-4
    }

    #[test]
    fn round_trips() {
        let mut s = IndependentSampler::new(3);
        for _ in 0..20_000 {
            let u = s.next_2d();
            assert!(close2(invert_concentric_disk(sample_concentric_disk(u)), u));
            assert!(close2(invert_cosine_hemisphere(sample_cosine_hemisphere(u)), u));
            assert!(close2(invert_uniform_sphere(sample_uniform_sphere(u)), u));
            assert!(close2(invert_uniform_cone(sample_uniform_cone(u, 0.3), 0.3), u));
            assert!(close2(invert_uniform_triangle(sample_uniform_triangle(u)), u));
        }
    }

    /// Monte Carlo integral of each pdf over its domain must be 1 (estimated by uniform sphere
    /// sampling, with a 5-sigma tolerance from the estimator's own variance).
    #[test]
    fn pdfs_integrate_to_one() {
        let mut s = IndependentSampler::new(11);
        let n = 400_000;
        let pdfs: [&dyn Fn(Vec3) -> f32; 2] = [&pdf_cosine_hemisphere, &|w| pdf_uniform_cone(w, 0.6)];
        for pdf in pdfs {
            let (mut sum, mut sum2) = (0.0f64, 0.0f64);
            for _ in 0..n {
                let w = sample_uniform_sphere(s.next_2d());
                let v = (pdf(w) / pdf_uniform_sphere()) as f64;
                sum += v;
                sum2 += v * v;
            }
            let mean = sum / n as f64;
            let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
            assert!((mean - 1.0).abs() < 5.0 * se, "mean {mean} se {se}");
        }
    }

    #[test]
    fn samples_lie_in_their_domain() {
        let mut s = IndependentSampler::new(5);
        for _ in 0..10_000 {
            let u = s.next_2d();
            let w = sample_cosine_hemisphere(u);
            assert!(w.z >= 0.0 && (w.length() - 1.0).abs() < 1e-5);
            let c = sample_uniform_cone(u, 0.8);
            assert!(c.z >= 0.8 - 1e-6);
            let b = sample_uniform_triangle(u);
            assert!(b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 1e-6);
        }
    }
}
