//! Perfect specular conductor (a mirror).
//!
//! Reflects every ray about the normal, scaled by `reflectance`, on either side of the surface. A Dirac
//! delta BSDF: it is only ever sampled, never evaluated.
//!
//! Parameters ([`MirrorDesc`]): `reflectance` (RGB in [0, 1]), default `(1, 1, 1)`, so `Mirror()` is a
//! perfect mirror.
//!
//! ```ron materials
//! "mirror": Mirror(reflectance: (0.95, 0.95, 0.95)),
//! "perfect": Mirror(),
//! ```

use super::BsdfSample;
use crate::color::Rgb;
use crate::measure::PdfSolidAngle;
use crate::scene::check::{Check, Checked};
use crate::scene::desc::{rgb, V3};
use glam::Vec3;
use serde::Deserialize;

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

fn default_reflectance() -> V3 {
    MirrorDesc::DEFAULT_REFLECTANCE
}

/// The scene format's `Mirror(reflectance: (r, g, b))`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Mirror", deny_unknown_fields)]
pub struct MirrorDesc {
    /// Reflectance per channel, in [0, 1]. Default [`MirrorDesc::DEFAULT_REFLECTANCE`].
    #[serde(default = "default_reflectance")]
    pub reflectance: V3,
}

impl MirrorDesc {
    /// Default [`MirrorDesc::reflectance`]: white.
    pub const DEFAULT_REFLECTANCE: V3 = [1.0; 3];

    /// Checks the fields of the material named by `field`.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        c.reflectance(&format!("{field}.reflectance"), self.reflectance)
    }

    /// The material.
    pub fn build(&self) -> Mirror {
        Mirror { reflectance: rgb(self.reflectance) }
    }
}
