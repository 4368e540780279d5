//! Isotropic point light.
//!
//! Parameters ([`PointDesc`]), both required: `position`, and `intensity` (RGB radiant intensity in
//! W/sr, >= 0). A delta light: it can only be reached by explicit sampling (next-event estimation or
//! light tracing), never by a ray. It emits uniformly over the sphere of directions.
//!
//! ```ron lights
//! Point(position: (0, 1.9, 0), intensity: (5, 5, 5)),
//! ```

use super::LightSample;
use crate::color::{luminance, Rgb};
use crate::measure::{PdfArea, PdfSolidAngle};
use crate::scene::check::{Check, Checked};
use crate::scene::desc::{rgb, V3};
use crate::scene::transform::Xf;
use glam::Vec3;
use serde::Deserialize;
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
            pdf_pos: self.pdf_emission_position(),
            pdf_dir: self.pdf_emission_direction(dir),
        })
    }

    /// Density of the emitted ray's origin: 1, the position being a delta.
    pub fn pdf_emission_position(&self) -> PdfArea {
        PdfArea(1.0)
    }

    /// Density per solid angle of [`PointLight::sample_le`] choosing `_dir`: uniform over the sphere.
    pub fn pdf_emission_direction(&self, _dir: Vec3) -> PdfSolidAngle {
        PdfSolidAngle(crate::sampling::warp::pdf_uniform_sphere())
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

/// The scene format's `Point(position: (x, y, z), intensity: (r, g, b))`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Point", deny_unknown_fields)]
pub struct PointDesc {
    /// Position. Required.
    pub position: V3,
    /// Radiant intensity (RGB, W/sr), >= 0. Required.
    pub intensity: V3,
}

impl PointDesc {
    /// Checks the fields of the light named by `field`.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        c.v3(&format!("{field}.position"), self.position)?;
        c.emission(&format!("{field}.intensity"), self.intensity)
    }

    /// The light under the world transform `world`, its intensity multiplied by `s2` (the square of
    /// the world's scale, so irradiance is unchanged).
    pub fn build(&self, world: &Xf, s2: f32) -> PointLight {
        PointLight { position: world.point(self.position.into()).as_vec3(), intensity: rgb(self.intensity) * s2 }
    }
}
