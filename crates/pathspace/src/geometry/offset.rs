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
    let po = p + offset;
    Vec3::new(round_away(po.x, offset.x), round_away(po.y, offset.y), round_away(po.z, offset.z))
}

/// `v` moved one ulp in the direction of `offset`'s sign (unchanged for a zero offset): the same
/// value as [`next_float_up`] / [`next_float_down`], computed on the bits without branches, because the
/// offset's sign is a coin flip on curved surfaces and a mispredicted branch cost more than this whole
/// function.
#[inline(always)]
fn round_away(v: f32, offset: f32) -> f32 {
    let bits = v.to_bits();
    // Both zeros step to the smallest subnormal of the offset's sign.
    let zero = v == 0.0;
    let up = if zero { 1 } else if v >= 0.0 { bits.wrapping_add(1) } else { bits.wrapping_sub(1) };
    let up = if v == f32::INFINITY { bits } else { up };
    let down = if zero { 0x8000_0001 } else if v > 0.0 { bits.wrapping_sub(1) } else { bits.wrapping_add(1) };
    let down = if v == f32::NEG_INFINITY { bits } else { down };
    let stepped = if offset > 0.0 { up } else if offset < 0.0 { down } else { bits };
    f32::from_bits(stepped)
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

    #[test]
    fn rounding_away_matches_next_float() {
        let specials = [0.0, -0.0, 1.0, -1.0, 1e-45, -1e-45, f32::MAX, -f32::MAX, f32::INFINITY, f32::NEG_INFINITY];
        let mut values: Vec<f32> = specials.to_vec();
        let mut x = 0x1234_5678u32;
        for _ in 0..10_000 {
            x = x.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let v = f32::from_bits(x);
            if !v.is_nan() {
                values.push(v);
            }
        }
        for v in values {
            assert_eq!(round_away(v, 1.0).to_bits(), next_float_up(v).to_bits(), "{v:e}");
            assert_eq!(round_away(v, -2.0).to_bits(), next_float_down(v).to_bits(), "{v:e}");
            assert_eq!(round_away(v, 0.0).to_bits(), v.to_bits(), "{v:e}");
            assert_eq!(round_away(v, -0.0).to_bits(), v.to_bits(), "{v:e}");
        }
    }
}
