//! Isotropic point light.
//!
//! Parameters: `position`, `intensity` (RGB radiant intensity in W/sr). A delta light: it can only be
//! reached by explicit sampling (next-event estimation or, later, light tracing), never by a ray.
//!
//! ```ron
//! Point(position: (0, 1.9, 0), intensity: (5, 5, 5)),
//! ```

use super::LightSample;
use crate::color::{luminance, Rgb};
use crate::measure::PdfSolidAngle;
use glam::Vec3;
use std::f32::consts::PI;

/// Point light.
#[derive(Clone, Copy, Debug)]
pub struct PointLight {
    /// Position.
    pub position: Vec3,
    /// Radiant intensity.
    pub intensity: Rgb,
}

impl PointLight {
    /// Luminance of the emitted power, 4 pi I.
    pub fn power(&self) -> f32 {
        4.0 * PI * luminance(self.intensity)
    }

    /// An emitted ray in a uniformly chosen direction.
    pub fn sample_le(&self, u_dir: glam::Vec2) -> Option<super::EmissionSample> {
        let dir = crate::sampling::warp::sample_uniform_sphere(u_dir);
        Some(super::EmissionSample {
            p: self.position,
            p_error: Vec3::ZERO,
            n: dir,
            dir,
            le: self.intensity,
            pdf_pos: crate::measure::PdfArea(1.0),
            pdf_dir: PdfSolidAngle(crate::sampling::warp::pdf_uniform_sphere()),
        })
    }

    /// The light as seen from `p_ref`: I / r².
    pub fn sample_li(&self, p_ref: Vec3) -> Option<LightSample> {
        delta_sample(self.position, p_ref, |_| self.intensity)
    }
}

/// Shared by point and spot lights: intensity in the direction towards `p_ref`, over squared distance.
pub(super) fn delta_sample(position: Vec3, p_ref: Vec3, intensity: impl Fn(Vec3) -> Rgb) -> Option<LightSample> {
    let d = position - p_ref;
    let dist2 = d.length_squared();
    if !(dist2 > 0.0) || !dist2.is_finite() {
        return None;
    }
    let wi = d / dist2.sqrt();
    let li = intensity(-wi) / dist2;
    Some(LightSample { p: position, p_error: Vec3::ZERO, n: -wi, li, wi, pdf: PdfSolidAngle(1.0), delta: true })
}
