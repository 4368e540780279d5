//! Smooth dielectric (glass, water): specular reflection and refraction weighted by the exact
//! unpolarised Fresnel equations, with total internal reflection.
//!
//! Parameters: `ior` (index of refraction inside over outside, default 1.5; the side the surface normal
//! points to is outside), `tint` (RGB factor applied to each transmission, default white). Radiance is
//! scaled by 1/eta² on refraction; importance is not. A Dirac delta BSDF: it is only ever sampled.
//!
//! ```ron
//! "glass": Glass(ior: 1.5),
//! "water": Glass(ior: 1.33, tint: (0.9, 0.97, 1.0)),
//! ```

use super::{fresnel_dielectric, refract, BsdfSample, TransportMode};
use crate::color::Rgb;
use crate::measure::PdfSolidAngle;
use glam::Vec3;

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
