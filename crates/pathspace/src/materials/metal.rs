//! Smooth conductor (polished metal) with a complex index of refraction per RGB channel: a perfect
//! reflection weighted by the exact conductor Fresnel term F(cos θ; eta, k) of
//! [`fresnel_conductor`], unlike [`Mirror`](super::Mirror), whose reflectance is a constant colour.
//! A Dirac delta BSDF: it is only ever sampled.
//!
//! Parameters ([`MetalDesc`]): the index, either `metal` (a name from [`MetalName`]: `Gold`,
//! `Silver`, `Copper`, `Aluminium`, `Chromium`, `Nickel`, `Tungsten`; values and their source in
//! `metals.rs`) or both `eta` (> 0 per channel) and `k` (>= 0 per channel), relative to the outside
//! medium; no default, one of the two is required. `two_sided` (default `true`): the back of the
//! surface reflects as its front does; `false` makes the back black (light arriving from below is
//! absorbed).
//!
//! ```ron materials
//! "polished_gold": Metal(metal: Gold),
//! "one_sided_silver": Metal(metal: Silver, two_sided: false),
//! "measured": Metal(eta: (0.27, 0.68, 1.32), k: (3.61, 2.62, 2.29)),
//! ```

use super::metals::{resolve_ior, validate_ior, MetalName};
use super::{fresnel::fresnel_conductor, BsdfSample};
use crate::color::Rgb;
use crate::measure::PdfSolidAngle;
use crate::scene::check::{Check, Checked};
use crate::scene::desc::V3;
use glam::Vec3;
use serde::Deserialize;

/// Smooth conductor.
#[derive(Clone, Copy, Debug)]
pub struct Metal {
    /// Real part of the relative index per channel.
    pub eta: Rgb,
    /// Imaginary part per channel.
    pub k: Rgb,
    /// Whether the back side reflects too.
    pub two_sided: bool,
}

impl Metal {
    /// The mirror direction, weighted so that f |cos| / pdf = F(cos θo).
    pub fn sample(&self, wo: Vec3) -> Option<BsdfSample> {
        if wo.z == 0.0 || (wo.z < 0.0 && !self.two_sided) {
            return None;
        }
        let wi = Vec3::new(-wo.x, -wo.y, wo.z);
        let f = fresnel_conductor(wo.z, self.eta, self.k) / wi.z.abs();
        Some(BsdfSample { wi, f, pdf: PdfSolidAngle(1.0), delta: true, eta: 1.0 })
    }
}

pub(super) fn default_two_sided() -> bool {
    true
}

/// The scene format's `Metal(metal: Gold)` or `Metal(eta: (r, g, b), k: (r, g, b))`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Metal", deny_unknown_fields)]
pub struct MetalDesc {
    /// A named metal; or give `eta` and `k`.
    #[serde(default)]
    pub metal: Option<MetalName>,
    /// Real part of the index per channel, > 0.
    #[serde(default)]
    pub eta: Option<V3>,
    /// Imaginary part of the index per channel, >= 0.
    #[serde(default)]
    pub k: Option<V3>,
    /// Whether the back reflects as the front. Default `true`.
    #[serde(default = "default_two_sided")]
    pub two_sided: bool,
}

impl MetalDesc {
    /// Checks the fields of the material named by `field`.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        validate_ior(c, field, self.metal, self.eta, self.k)
    }

    /// The material.
    pub fn build(&self) -> Metal {
        let (eta, k) = resolve_ior(self.metal, self.eta, self.k);
        Metal { eta, k, two_sided: self.two_sided }
    }
}
