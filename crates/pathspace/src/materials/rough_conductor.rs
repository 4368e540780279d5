//! GGX rough conductor (interim: not yet implemented).

use super::{BsdfSample, Ggx};
use crate::color::Rgb;
use crate::measure::PdfSolidAngle;
use glam::{Vec2, Vec3};

/// Rough conductor.
#[derive(Clone, Copy, Debug)]
pub struct RoughConductor {
    /// Microfacet distribution.
    pub distribution: Ggx,
    /// Reflectance at normal incidence per channel.
    pub reflectance: Rgb,
}

impl RoughConductor {
    /// f(wo, wi).
    pub fn eval(&self, _wo: Vec3, _wi: Vec3) -> Rgb {
        Rgb::ZERO
    }
    /// Density of wi.
    pub fn pdf(&self, _wo: Vec3, _wi: Vec3) -> PdfSolidAngle {
        PdfSolidAngle(0.0)
    }
    /// Samples wi.
    pub fn sample(&self, _wo: Vec3, _u: Vec2) -> Option<BsdfSample> {
        None
    }
}
