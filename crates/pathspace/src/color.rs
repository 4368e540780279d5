//! RGB radiometric quantities. Caustic renders in linear sRGB primaries; `Vec3` holds one RGB triple.

use glam::{DVec3, Vec3};

/// Linear RGB triple (radiance, throughput, albedo...).
pub type Rgb = Vec3;

/// Luminance of a linear sRGB triple (Rec. 709 weights).
#[inline]
pub fn luminance(c: Rgb) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// The Rec. 709 weights of [`luminance`] in f64, for sums and statistics kept in f64.
pub const LUMINANCE_WEIGHTS: DVec3 = DVec3::new(0.2126, 0.7152, 0.0722);

/// Luminance of an f64 linear sRGB triple (weights [`LUMINANCE_WEIGHTS`]).
#[inline]
pub fn luminance_f64(c: DVec3) -> f64 {
    c.dot(LUMINANCE_WEIGHTS)
}

/// True when every component is finite.
#[inline]
pub fn is_finite(c: Rgb) -> bool {
    c.x.is_finite() && c.y.is_finite() && c.z.is_finite()
}

/// True when every component is exactly zero.
#[inline]
pub fn is_black(c: Rgb) -> bool {
    c.x == 0.0 && c.y == 0.0 && c.z == 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_f32_and_f64_luminance_weights_agree() {
        for (axis, w) in Vec3::AXES.into_iter().zip(LUMINANCE_WEIGHTS.to_array()) {
            assert_eq!(luminance(axis), w as f32);
        }
        assert_eq!(luminance_f64(DVec3::ONE), 1.0);
    }
}
