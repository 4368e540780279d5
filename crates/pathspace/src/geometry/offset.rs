//! Floating-point error bounds and the robust offset of spawned ray origins.
//!
//! A computed hit point lies within a small box of the true surface whose size grows with the
//! magnitude of the point's coordinates (not with any fixed scene unit). Spawned rays start outside that
//! box, on the side they travel to, and the offset point is rounded away from the surface, so a ray
//! never re-hits the surface it leaves and never starts behind a thin wall, at any scale.

use glam::Vec3;

/// Bound on the relative error of n chained floating-point operations: n u / (1 - n u).
#[inline]
pub fn gamma(n: i32) -> f32 {
    let u = f32::EPSILON * 0.5;
    let nu = n as f32 * u;
    nu / (1.0 - nu)
}

/// The next representable f32 above `v` (infinity stays put).
#[inline]
pub fn next_float_up(v: f32) -> f32 {
    if v.is_infinite() && v > 0.0 {
        return v;
    }
    let v = if v == -0.0 { 0.0 } else { v };
    let bits = v.to_bits();
    let bits = if v >= 0.0 { bits + 1 } else { bits - 1 };
    f32::from_bits(bits)
}

/// The next representable f32 below `v`.
#[inline]
pub fn next_float_down(v: f32) -> f32 {
    if v.is_infinite() && v < 0.0 {
        return v;
    }
    let v = if v == 0.0 { -0.0 } else { v };
    let bits = v.to_bits();
    let bits = if v > 0.0 { bits - 1 } else { bits + 1 };
    f32::from_bits(bits)
}

/// Origin for a ray leaving point `p` (error bound `p_error`, geometric normal `n`) in direction `w`:
/// `p` moved along ±n just past its error box, then rounded away from the surface.
#[inline]
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let d = n.abs().dot(p_error);
    let mut offset = d * n;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let mut po = p + offset;
    for i in 0..3 {
        if offset[i] > 0.0 {
            po[i] = next_float_up(po[i]);
        } else if offset[i] < 0.0 {
            po[i] = next_float_down(po[i]);
        }
    }
    po
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_float_steps_one_ulp() {
        assert!(next_float_up(1.0) > 1.0 && next_float_up(1.0) - 1.0 <= f32::EPSILON);
        assert!(next_float_down(1.0) < 1.0);
        assert!(next_float_up(0.0) > 0.0);
        assert!(next_float_down(0.0) < 0.0);
        assert!(next_float_up(-1.0) > -1.0);
    }

    #[test]
    fn offset_moves_to_the_side_of_travel() {
        let p = Vec3::new(1e5, 2.0, -3e-4);
        let err = Vec3::splat(gamma(7)) * p.abs();
        let n = Vec3::Z;
        let up = offset_ray_origin(p, err, n, Vec3::new(0.1, 0.0, 1.0));
        let down = offset_ray_origin(p, err, n, Vec3::new(0.1, 0.0, -1.0));
        assert!(up.z > p.z + err.z * 0.99);
        assert!(down.z < p.z - err.z * 0.99);
        assert_eq!(up.x, p.x);
    }
}
