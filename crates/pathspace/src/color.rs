//! RGB radiometric quantities. Caustic renders in linear sRGB primaries; `Vec3` holds one RGB triple.

use glam::Vec3;

/// Linear RGB triple (radiance, throughput, albedo...).
pub type Rgb = Vec3;

/// Luminance of a linear sRGB triple (Rec. 709 weights).
#[inline]
pub fn luminance(c: Rgb) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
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
