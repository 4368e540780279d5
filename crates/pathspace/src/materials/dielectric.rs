//! Smooth dielectric (glass, water): specular reflection and refraction weighted by the exact
//! unpolarised Fresnel equations, with total internal reflection.
//!
//! Radiance is scaled by 1/eta² on refraction; importance is not. A Dirac delta BSDF: it is only ever
//! sampled.
//!
//! Parameters ([`GlassDesc`]), all optional: `ior`, the index of refraction of the inside (the side
//! the surface normal points away from), positive, default 1.5; `exterior_ior`, the index of the
//! outside, positive, default 1 (air): the interface refracts and reflects by the ratio
//! `ior / exterior_ior`, so glass in water is `ior: 1.5, exterior_ior: 1.33` and an air bubble in
//! water `ior: 1.0, exterior_ior: 1.33`; `tint`, the RGB factor in [0, 1] applied to each
//! transmission, default `(1, 1, 1)`.
//!
//! ```ron materials
//! "glass": Glass(ior: 1.5),
//! "water": Glass(ior: 1.33, tint: (0.9, 0.97, 1.0)),
//! "default": Glass(),
//! "glass_in_water": Glass(ior: 1.5, exterior_ior: 1.33),
//! ```

use super::{fresnel_dielectric, refract, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::measure::PdfSolidAngle;
use crate::scene::check::{Check, Checked};
use crate::scene::desc::{rgb, V3};
use glam::Vec3;
use serde::Deserialize;

/// Smooth dielectric interface.
#[derive(Clone, Copy, Debug)]
pub struct Glass {
    /// Index of refraction (inside over outside), positive.
    pub ior: f32,
    /// Factor applied to transmitted light.
    pub tint: Rgb,
}

impl Glass {
    /// Chooses reflection with probability R (Fresnel) and refraction otherwise, using `uc`.
    pub fn sample(&self, wo: Vec3, uc: f32, mode: TransportMode) -> Option<BsdfSample> {
        let cos_o = wo.z;
        if cos_o == 0.0 {
            return None;
        }
        let r = fresnel_dielectric(cos_o, self.ior);
        let t = 1.0 - r;
        if uc < r || t <= 0.0 {
            let wi = Vec3::new(-wo.x, -wo.y, wo.z);
            return Some(BsdfSample {
                wi,
                f: Rgb::splat(r / wi.z.abs()),
                pdf: PdfSolidAngle(r),
                delta: true,
                eta: 1.0,
            });
        }
        // Relative index across the interface as seen from wo's side.
        let (n, eta) = if cos_o > 0.0 { (Vec3::Z, self.ior) } else { (-Vec3::Z, 1.0 / self.ior) };
        let wi = refract(wo, n, eta)?;
        if wi.z == 0.0 {
            return None;
        }
        let mut f = self.tint * (t / wi.z.abs());
        if mode == TransportMode::Radiance {
            f /= eta * eta;
        }
        Some(BsdfSample { wi, f, pdf: PdfSolidAngle(t), delta: true, eta })
    }
}

fn default_ior() -> f64 {
    GlassDesc::DEFAULT_IOR
}

fn default_tint() -> V3 {
    GlassDesc::DEFAULT_TINT
}

pub(super) fn default_exterior_ior() -> f64 {
    GlassDesc::DEFAULT_EXTERIOR_IOR
}

/// The scene format's `Glass(ior: 1.5, exterior_ior: 1.0, tint: (r, g, b))`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Glass", deny_unknown_fields)]
pub struct GlassDesc {
    /// Index of refraction of the inside, > 0. Default [`GlassDesc::DEFAULT_IOR`].
    #[serde(default = "default_ior")]
    pub ior: f64,
    /// Index of refraction of the outside, > 0. Default [`GlassDesc::DEFAULT_EXTERIOR_IOR`].
    #[serde(default = "default_exterior_ior")]
    pub exterior_ior: f64,
    /// Factor on transmitted light per channel, in [0, 1]. Default [`GlassDesc::DEFAULT_TINT`].
    #[serde(default = "default_tint")]
    pub tint: V3,
}

impl GlassDesc {
    /// Default [`GlassDesc::ior`].
    pub const DEFAULT_IOR: f64 = 1.5;
    /// Default [`GlassDesc::exterior_ior`]: vacuum (or air).
    pub const DEFAULT_EXTERIOR_IOR: f64 = 1.0;
    /// Default [`GlassDesc::tint`]: white.
    pub const DEFAULT_TINT: V3 = [1.0; 3];

    /// Checks the fields of the material named by `field`.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        c.ior(&format!("{field}.ior"), self.ior)?;
        c.ior(&format!("{field}.exterior_ior"), self.exterior_ior)?;
        c.reflectance(&format!("{field}.tint"), self.tint)
    }

    /// The material, whose index is the ratio of the inside's to the outside's.
    pub fn build(&self) -> Glass {
        Glass { ior: (self.ior / self.exterior_ior) as f32, tint: rgb(self.tint) }
    }
}
