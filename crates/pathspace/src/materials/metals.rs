//! Named metals and the complex index of refraction every conductor description takes.
//!
//! A conductor's index is given either by name, `metal: Gold`, or per RGB channel, `eta: (r, g, b)`
//! and `k: (r, g, b)` (the real and imaginary parts of the metal's index relative to the outside
//! medium: eta > 0, k >= 0), never both. Names: `Gold`, `Silver`, `Copper`, `Aluminium`, `Chromium`,
//! `Nickel`, `Tungsten`.
//!
//! Source of the values: the measured optical constants n(λ), k(λ) tabulated in the `data/ior` folder
//! of Mitsuba 0.5 (from the luxpop.com database of E. D. Palik, *Handbook of Optical Constants of
//! Solids*, Academic Press 1985; nickel from its Palik table). Reduction to RGB, by
//! `scenes/tools/metal_rgb.py` on those files: each channel is the mean of the tabulated eta and k
//! (linearly interpolated) over a band of wavelengths, red 600–700 nm, green 500–600 nm, blue
//! 400–500 nm. Eta and k are averaged separately, so the triple's reflectance is close to, not
//! equal to, the band average of the spectral reflectance. Normal-incidence reflectance of each
//! preset, R, G, B: gold 0.943, 0.811, 0.396; silver 0.970, 0.960, 0.919; copper 0.933, 0.667,
//! 0.550; aluminium 0.911, 0.920, 0.924; chromium 0.641, 0.659, 0.694; nickel 0.657, 0.611, 0.532;
//! tungsten 0.516, 0.497, 0.470.
//!
//! ```ron materials
//! "gold": Metal(metal: Gold),
//! "custom": Metal(eta: (0.2, 0.9, 1.1), k: (3.6, 2.6, 2.4)),
//! ```

use crate::color::Rgb;
use crate::scene::check::{fmt_v3, Check, Checked};
use crate::scene::desc::{rgb, V3};
use serde::Deserialize;

/// A metal with a tabulated index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
pub enum MetalName {
    /// Au.
    Gold,
    /// Ag.
    Silver,
    /// Cu.
    Copper,
    /// Al.
    Aluminium,
    /// Cr.
    Chromium,
    /// Ni.
    Nickel,
    /// W.
    Tungsten,
}

impl MetalName {
    /// Every name, in the order of the docs.
    pub const ALL: [MetalName; 7] = [
        MetalName::Gold,
        MetalName::Silver,
        MetalName::Copper,
        MetalName::Aluminium,
        MetalName::Chromium,
        MetalName::Nickel,
        MetalName::Tungsten,
    ];

    /// (eta, k) per RGB channel, relative to vacuum.
    pub fn ior(self) -> (V3, V3) {
        match self {
            MetalName::Gold => ([0.1761, 0.4118, 1.4180], [3.3020, 2.5955, 1.8807]),
            MetalName::Silver => ([0.1363, 0.1251, 0.1501], [4.1272, 3.3368, 2.4620]),
            MetalName::Copper => ([0.2427, 0.8757, 1.1624], [3.6046, 2.6447, 2.3807]),
            MetalName::Aluminium => ([1.4869, 0.9672, 0.6217], [7.7954, 6.6799, 5.4706]),
            MetalName::Chromium => ([3.6370, 3.0849, 1.9748], [4.3648, 4.4196, 4.1226]),
            MetalName::Nickel => ([2.0208, 1.7733, 1.6357], [3.8044, 3.2506, 2.6546]),
            MetalName::Tungsten => ([3.6965, 3.4902, 3.3347], [2.9130, 2.7559, 2.5299]),
        }
    }
}

/// Checks that a conductor's index is given one way (`metal`, or both `eta` and `k`), and its values;
/// `field` names the material.
pub fn validate_ior(c: &Check, field: &str, metal: Option<MetalName>, eta: Option<V3>, k: Option<V3>) -> Checked {
    match (metal, eta, k) {
        (Some(_), None, None) => Ok(()),
        (None, Some(eta), Some(k)) => {
            let f = format!("{field}.eta");
            c.v3(&f, eta)?;
            if eta.iter().any(|x| *x <= 0.0) {
                return c.err(&f, format!("must be > 0 in every channel, got {}", fmt_v3(eta)));
            }
            c.rgb(&format!("{field}.k"), k, 0.0, f64::INFINITY)
        }
        (Some(_), _, _) => c.err(field, "gives `metal` and also `eta` or `k`: give one or the other".into()),
        (None, _, _) => c.err(field, "needs `metal: Gold` (or another name) or both `eta` and `k`".into()),
    }
}

/// (eta, k) of a validated conductor description.
pub fn resolve_ior(metal: Option<MetalName>, eta: Option<V3>, k: Option<V3>) -> (Rgb, Rgb) {
    let (eta, k) = match metal {
        Some(m) => m.ior(),
        None => (eta.unwrap_or([1.0; 3]), k.unwrap_or([0.0; 3])),
    };
    (rgb(eta), rgb(k))
}
