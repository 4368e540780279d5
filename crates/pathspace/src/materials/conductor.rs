//! Perfect specular conductor (a mirror).
//!
//! Reflects every ray about the normal, scaled by `reflectance` (RGB in [0, 1], default 1), on either
//! side of the surface. A Dirac delta BSDF: it is only ever sampled, never evaluated.
//!
//! ```ron
//! "mirror": Mirror(reflectance: (0.95, 0.95, 0.95)),
//! ```

use super::BsdfSample;
use crate::color::Rgb;
use crate::measure::PdfSolidAngle;
use glam::Vec3;

/// Perfect mirror.
#[derive(Clone, Copy, Debug)]
pub struct Mirror {
    /// Reflectance per channel.
    pub reflectance: Rgb,
}

impl Mirror {
    /// The mirror direction, with f chosen so that f |cos| / pdf = reflectance.
    pub fn sample(&self, wo: Vec3) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        let wi = Vec3::new(-wo.x, -wo.y, wo.z);
        Some(BsdfSample { wi, f: self.reflectance / wi.z.abs(), pdf: PdfSolidAngle(1.0), delta: true, eta: 1.0 })
    }
}
