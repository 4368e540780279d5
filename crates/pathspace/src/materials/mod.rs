//! Materials: how a surface scatters light.
//!
//! One enum, [`Material`], and the record of a sampled direction, [`BsdfSample`]. Every model lives in
//! its own file, beside its description in the scene format (`DiffuseDesc`, ...: the fields, their
//! defaults, their checks and the build into the model), which
//! [`MaterialDesc`](crate::scene::desc::MaterialDesc) wraps. All directions are unit vectors in the local shading frame (z is the shading normal),
//! both pointing away from the surface: `wo` towards where the light goes (the camera side when tracing
//! from the camera) and `wi` towards where it comes from. Values exclude the cosine factor.
//!
//! Surfaces scatter on both sides. Dielectrics take the side the shading normal points to as outside.
//!
//! Adding a material touches: its own file here (the model and its description, opening with a `//!`
//! doc of its parameters, their defaults and a ```` ```ron materials ```` example); this file (the
//! module, a [`Material`] variant and its arms); `scene/desc.rs` (a `MaterialDesc` variant and its
//! arms in `validate` and `build`); the materials table of `scenes/README.md`; and its tests
//! (`materials/tests`). The test of the docs' RON examples fails until the new kind has an example.

pub(crate) mod beckmann;
mod conductor;
mod dielectric;
mod diffuse;
mod distribution;
mod fresnel;
mod metal;
pub mod metals;
mod microfacet;
mod plastic;
mod rough_conductor;
mod rough_dielectric;
mod rough_metal;
mod rough_plastic;
#[cfg(test)]
mod tests;

pub use beckmann::Beckmann;
pub use conductor::{Mirror, MirrorDesc};
pub use dielectric::{Glass, GlassDesc};
pub use diffuse::{Diffuse, DiffuseDesc};
pub use distribution::{Microfacet, MicrofacetKind};
pub use fresnel::{fresnel_conductor, fresnel_dielectric, fresnel_dielectric_polarized, fresnel_schlick, refract};
pub use metal::{Metal, MetalDesc};
pub use metals::MetalName;
pub use microfacet::Ggx;
pub use plastic::{mean_fresnel_outside, Plastic, PlasticDesc};
pub use rough_conductor::{RoughConductor, RoughConductorDesc};
pub use rough_dielectric::{RoughGlass, RoughGlassDesc};
pub use rough_metal::{RoughMetal, RoughMetalDesc};
pub use rough_plastic::{coat_reflectance, RoughPlastic, RoughPlasticDesc};

use crate::color::Rgb;
use crate::measure::PdfSolidAngle;
use glam::{Vec2, Vec3};

/// Which quantity a path carries. Refraction scales radiance by 1/eta² but not importance, so BSDFs
/// that refract need to know which way the path was built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TransportMode {
    /// Path built from the camera: carries radiance.
    Radiance,
    /// Path built from a light: carries importance.
    Importance,
}

/// A sampled incident direction.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// Sampled direction (local frame).
    pub wi: Vec3,
    /// BSDF value for (wo, wi), without the cosine.
    pub f: Rgb,
    /// Density of `wi`. For a delta lobe this is the discrete probability of choosing that lobe, and `f`
    /// carries the matching delta weight, so `f * |cos| / pdf` is the path throughput either way.
    pub pdf: PdfSolidAngle,
    /// True when `wi` was chosen from a Dirac delta lobe.
    pub delta: bool,
    /// Relative index of refraction crossed (1 for reflection), used to keep Russian roulette unbiased
    /// and independent of the radiance scaling at refractive interfaces.
    pub eta: f32,
}

/// A surface material.
#[derive(Clone, Copy, Debug)]
pub enum Material {
    /// Lambertian reflector.
    Diffuse(Diffuse),
    /// Perfect specular conductor.
    Mirror(Mirror),
    /// Smooth dielectric.
    Glass(Glass),
    /// GGX microfacet conductor.
    RoughConductor(RoughConductor),
    /// GGX microfacet dielectric.
    RoughGlass(RoughGlass),
    /// Smooth conductor with a complex index per channel.
    Metal(Metal),
    /// Microfacet conductor with a complex index per channel.
    RoughMetal(RoughMetal),
    /// Lambertian base under a smooth dielectric coat.
    Plastic(Plastic),
    /// Lambertian base under a rough dielectric coat.
    RoughPlastic(RoughPlastic),
}

impl Material {
    /// A GGX rough conductor of width `alpha` (clamped to [0, 1]) with Schlick F0 `reflectance`.
    pub fn rough_conductor(alpha: f32, reflectance: Rgb) -> Self {
        Material::RoughConductor(RoughConductor::new(alpha, reflectance))
    }

    /// A GGX rough dielectric of width `alpha` (clamped to [0, 1]) and index of refraction `ior`.
    pub fn rough_glass(alpha: f32, ior: f32) -> Self {
        Material::RoughGlass(RoughGlass::new(alpha, ior))
    }

    /// BSDF value f(wo, wi), without the cosine. Zero for delta materials (including rough ones whose
    /// roughness is below [`Ggx::SMOOTH_ALPHA`]).
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> Rgb {
        match self {
            Material::Diffuse(m) => m.eval(wo, wi),
            Material::Mirror(_) | Material::Glass(_) => Rgb::ZERO,
            Material::RoughConductor(m) => m.eval(wo, wi),
            Material::RoughGlass(m) => m.eval(wo, wi, mode),
            Material::Metal(_) => Rgb::ZERO,
            Material::RoughMetal(m) => m.eval(wo, wi),
            Material::Plastic(m) => m.eval(wo, wi),
            Material::RoughPlastic(m) => m.eval(wo, wi),
        }
    }

    /// Density of sampling `wi` given `wo`. Zero for delta materials.
    pub fn pdf(&self, wo: Vec3, wi: Vec3, mode: TransportMode) -> PdfSolidAngle {
        match self {
            Material::Diffuse(m) => m.pdf(wo, wi),
            Material::Mirror(_) | Material::Glass(_) => PdfSolidAngle(0.0),
            Material::RoughConductor(m) => m.pdf(wo, wi),
            Material::RoughGlass(m) => m.pdf(wo, wi, mode),
            Material::Metal(_) => PdfSolidAngle(0.0),
            Material::RoughMetal(m) => m.pdf(wo, wi),
            Material::Plastic(m) => m.pdf(wo, wi),
            Material::RoughPlastic(m) => m.pdf(wo, wi),
        }
    }

    /// Samples `wi` given `wo` from one uniform number `uc` (lobe choice) and two more `u` (direction).
    pub fn sample(&self, wo: Vec3, uc: f32, u: Vec2, mode: TransportMode) -> Option<BsdfSample> {
        match self {
            Material::Diffuse(m) => m.sample(wo, u),
            Material::Mirror(m) => m.sample(wo),
            Material::Glass(m) => m.sample(wo, uc, mode),
            Material::RoughConductor(m) => m.sample(wo, u),
            Material::RoughGlass(m) => m.sample(wo, uc, u, mode),
            Material::Metal(m) => m.sample(wo),
            Material::RoughMetal(m) => m.sample(wo, u),
            Material::Plastic(m) => m.sample(wo, uc, u),
            Material::RoughPlastic(m) => m.sample(wo, uc, u),
        }
    }

    /// True when every lobe is a Dirac delta: light sampling and connections are pointless there.
    pub fn is_delta(&self) -> bool {
        match self {
            Material::Diffuse(_) => false,
            Material::Mirror(_) | Material::Glass(_) => true,
            Material::RoughConductor(m) => m.distribution.effectively_smooth(),
            Material::RoughGlass(m) => m.distribution.effectively_smooth(),
            Material::Metal(_) => true,
            Material::RoughMetal(m) => m.distribution.effectively_smooth(),
            Material::Plastic(_) | Material::RoughPlastic(_) => false,
        }
    }

    /// True when the material can transmit light to the other side.
    pub fn transmits(&self) -> bool {
        matches!(self, Material::Glass(_) | Material::RoughGlass(_))
    }
}

/// Cosine of the angle with the local normal.
#[inline]
pub fn cos_theta(w: Vec3) -> f32 {
    w.z
}

/// True when both directions lie on the same side of the local surface.
#[inline]
pub fn same_hemisphere(a: Vec3, b: Vec3) -> bool {
    a.z * b.z > 0.0
}
