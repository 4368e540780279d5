//! GGX rough dielectric (interim: not yet implemented).

use super::{BsdfSample, Ggx, TransportMode};
use crate::color::Rgb;
use crate::measure::PdfSolidAngle;
use glam::{Vec2, Vec3};

/// Rough dielectric.
#[derive(Clone, Copy, Debug)]
pub struct RoughGlass {
    /// Microfacet distribution.
    pub distribution: Ggx,
    /// Index of refraction (inside over outside).
    pub ior: f32,
}

impl RoughGlass {
    /// f(wo, wi).
    pub fn eval(&self, _wo: Vec3, _wi: Vec3, _mode: TransportMode) -> Rgb {
        Rgb::ZERO
    }
    /// Density of wi.
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3, _mode: TransportMode) -> PdfSolidAngle {
        PdfSolidAngle(0.0)
    }
    /// Samples wi.
    pub fn sample(&self, _wo: Vec3, _uc: f32, _u: Vec2, _mode: TransportMode) -> Option<BsdfSample> {
        None
    }
}
