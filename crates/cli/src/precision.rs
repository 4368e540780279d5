//! A warning, before rendering, for a scene that lies far from the origin compared with its size.
//!
//! Positions are single precision: at distance r from the origin they are r x 2^-23 apart. Hit points
//! near an edge then round onto the neighbouring surface, and rays start on the wrong side of it:
//! unit-sized geometry moved 1e5 from the origin (positions 1/128 apart) renders its box edges 5-13%
//! dark and lets light through them. The renderer cannot repair that; it says so, with the figures.

use pathspace::geometry::Bounds;

/// Distance from the origin, in units of the scene's size, beyond which a render is warned about.
pub const FAR: f32 = 1e4;

/// The warning for a scene with `bounds`, or None when it is near enough to the origin (or empty).
pub fn far_from_origin(bounds: &Bounds) -> Option<String> {
    let (lo, hi) = (bounds.min, bounds.max);
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let size = (hi - lo).length();
    let reach = lo.abs().max(hi.abs()).max_element();
    if !(size > 0.0) || reach <= FAR * size {
        return None;
    }
    let spacing = reach * f32::EPSILON;
    Some(format!(
        "warning: the scene lies {:.1e} times its size ({size:.3e}) from the origin, where single-precision positions are {spacing:.2e} apart ({:.1e} of the scene): expect light leaking at edges and darkened corners; move the scene near the origin",
        reach / size,
        spacing / size
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn warns_only_far_from_the_origin() {
        let unit = Bounds { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        assert_eq!(far_from_origin(&unit), None);
        let shift = Vec3::new(1e5, 0.0, 0.0);
        let moved = Bounds { min: unit.min + shift, max: unit.max + shift };
        let w = far_from_origin(&moved).expect("1e5 away must warn");
        assert!(w.contains("2.9e4 times its size") && w.contains("light leaking"), "{w}");
        // Big but centred, or tiny and centred: no warning.
        assert_eq!(far_from_origin(&Bounds { min: Vec3::splat(-1e6), max: Vec3::splat(1e6) }), None);
        assert_eq!(far_from_origin(&Bounds { min: Vec3::splat(-1e-4), max: Vec3::splat(1e-4) }), None);
        assert_eq!(far_from_origin(&Bounds { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY }), None);
    }
}
