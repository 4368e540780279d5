//! Probability densities tagged with the measure they are expressed in.
//!
//! A density per unit solid angle and a density per unit area are different types, and the only way to
//! turn one into the other is through the geometry term ([`PdfSolidAngle::to_area`]), so a missing cosine
//! or distance squared is a type error rather than a wrong image.

/// A density with respect to solid angle (sr⁻¹).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default)]
pub struct PdfSolidAngle(pub f32);

/// A density with respect to surface area (m⁻²).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default)]
pub struct PdfArea(pub f32);

impl PdfSolidAngle {
    /// Converts to a density per unit area at a point `dist2` (squared distance) away whose surface
    /// normal makes cosine `cos_target` with the connecting direction. Zero distance yields zero density
    /// (never infinity): the caller treats such a pair of points as not connectable.
    #[inline]
    pub fn to_area(self, dist2: f32, cos_target: f32) -> PdfArea {
        if dist2 > 0.0 {
            PdfArea(self.0 * cos_target.abs() / dist2)
        } else {
            PdfArea(0.0)
        }
    }
}

impl PdfArea {
    /// Converts to a density per unit solid angle seen from a point `dist2` away, where the sampled
    /// surface has cosine `cos_target` with the connecting direction. A surface seen edge-on (cosine
    /// zero) has no solid-angle density: zero is returned and the sample must be discarded.
    #[inline]
    pub fn to_solid_angle(self, dist2: f32, cos_target: f32) -> PdfSolidAngle {
        let c = cos_target.abs();
        if c > 0.0 {
            PdfSolidAngle(self.0 * dist2 / c)
        } else {
            PdfSolidAngle(0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn area_and_solid_angle_round_trip() {
        let p = PdfSolidAngle(0.7);
        let a = p.to_area(4.0, 0.5);
        assert!((a.0 - 0.7 * 0.5 / 4.0).abs() < 1e-7);
        let back = a.to_solid_angle(4.0, 0.5);
        assert!((back.0 - 0.7).abs() < 1e-6);
        assert_eq!(PdfArea(1.0).to_solid_angle(1.0, 0.0).0, 0.0);
        assert_eq!(PdfSolidAngle(1.0).to_area(0.0, 1.0).0, 0.0);
    }
}
