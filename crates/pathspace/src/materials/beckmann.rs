//! Beckmann microfacet distribution, isotropic: microfacet slopes normally distributed with RMS
//! slope alpha, as in Walter et al. 2007 and in Mitsuba's and pbrt's `beckmann` option.
//!
//! D(wm) = exp(-tan²θm / α²) / (π α² cos⁴θm), normalised so that ∫ D(wm) cos θm dwm = 1 (the
//! microfacets' projected area is the surface's). Smith's masking for this distribution has the
//! closed form Λ(w) = (exp(-a²) / (a √π) - erfc(a)) / 2 with a = 1 / (α tan θ); masking-shadowing is
//! height-correlated, G = 1 / (1 + Λ(wo) + Λ(wi)), as for [`Ggx`](super::Ggx).
//!
//! Sampling draws the normals visible from wo, density G1(wo) max(0, wo·wm) D(wm) / cos θo (the
//! approach of Heitz & d'Eon 2014): stretched to alpha = 1, the slope across the incident plane is
//! normal, and the slope along it has the closed-form CDF of `slope_cdf`, which the sampler inverts
//! by guarded Newton steps in f64 and the inverse evaluates directly. Normals lie in the upper
//! hemisphere; a `wo` below the surface is treated as its negation, as for GGX.
//!
//! Parameter: `alpha` in [0, 1] (a scene's `roughness`, used directly). Below
//! [`Beckmann::SMOOTH_ALPHA`] the surface counts as smooth; every function stays finite down to
//! alpha = 0 (alpha is floored at [`Beckmann::MIN_ALPHA`] internally).

use glam::{Vec2, Vec3};
use std::f64::consts::PI;

/// Isotropic Beckmann distribution with RMS slope alpha.
#[derive(Clone, Copy, Debug)]
pub struct Beckmann {
    /// RMS slope alpha.
    pub alpha: f32,
}

/// erfc(x) for x >= 0 with a relative error below 1.2e-7 (the Chebyshev fit of Press et al.,
/// Numerical Recipes, section 6.2).
pub(super) fn erfc(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.5 * x);
    const C: [f64; 10] = [
        -1.265_512_23,
        1.000_023_68,
        0.374_091_96,
        0.096_784_18,
        -0.186_288_06,
        0.278_868_07,
        -1.135_203_98,
        1.488_515_87,
        -0.822_152_23,
        0.170_872_77,
    ];
    let poly = C.iter().rev().fold(0.0, |acc, c| c + t * acc);
    t * (-x * x + poly).exp()
}

impl Beckmann {
    /// Below this alpha the distribution is treated as a perfect specular surface.
    pub const SMOOTH_ALPHA: f32 = super::Ggx::SMOOTH_ALPHA;
    /// Internal floor on alpha that keeps every function finite at alpha = 0.
    pub const MIN_ALPHA: f32 = super::Ggx::MIN_ALPHA;

    /// A distribution with the given alpha, clamped to [0, 1].
    pub fn new(alpha: f32) -> Self {
        Self { alpha: if alpha.is_finite() { alpha.clamp(0.0, 1.0) } else { 0.0 } }
    }

    /// True when alpha is so small that the surface behaves as a perfect specular one.
    pub fn effectively_smooth(&self) -> bool {
        self.alpha.is_nan() || self.alpha < Self::SMOOTH_ALPHA
    }

    #[inline]
    fn a(&self) -> f64 {
        self.alpha.max(Self::MIN_ALPHA) as f64
    }

    /// D(wm) per unit solid angle of normals; zero below the surface.
    pub fn d(&self, wm: Vec3) -> f32 {
        if wm.z <= 0.0 {
            return 0.0;
        }
        let z2 = (wm.z as f64).powi(2);
        let tan2 = (wm.x as f64).powi(2) + (wm.y as f64).powi(2);
        let a2 = self.a() * self.a();
        let v = (-tan2 / (z2 * a2)).exp() / (PI * a2 * z2 * z2);
        if v.is_finite() {
            v as f32
        } else {
            0.0
        }
    }

    /// |cos θ| Λ(w): finite at the horizon, where it tends to α sin θ / (2 √π).
    fn cos_lambda(&self, w: Vec3) -> f64 {
        let c = (w.z as f64).abs();
        let s = ((w.x as f64).powi(2) + (w.y as f64).powi(2)).sqrt();
        if s == 0.0 {
            return 0.0;
        }
        let al = self.a() * s;
        let a = c / al;
        (0.5 * (al * (-a * a).exp() / PI.sqrt() - c * erfc(a))).max(0.0)
    }

    /// Smith's Λ(w); infinite exactly at the horizon.
    pub fn lambda(&self, w: Vec3) -> f32 {
        let c = w.z.abs() as f64;
        if c == 0.0 {
            return f32::INFINITY;
        }
        (self.cos_lambda(w) / c) as f32
    }

    /// Smith masking G1(w) = 1 / (1 + Λ(w)), in [0, 1].
    pub fn g1(&self, w: Vec3) -> f32 {
        let c = w.z.abs() as f64;
        if c == 0.0 {
            return 0.0;
        }
        (c / (c + self.cos_lambda(w))) as f32
    }

    /// Height-correlated G(wo, wi) = 1 / (1 + Λ(wo) + Λ(wi)).
    pub fn g(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (co, ci) = (wo.z.abs() as f64, wi.z.abs() as f64);
        let den = co * ci + ci * self.cos_lambda(wo) + co * self.cos_lambda(wi);
        if den > 0.0 {
            ((co * ci) / den).min(1.0) as f32
        } else {
            0.0
        }
    }

    /// G(wo, wi) / (|cos o| |cos i|), finite at grazing angles.
    pub fn g_over_cos2(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (co, ci) = (wo.z.abs() as f64, wi.z.abs() as f64);
        let den = co * ci + ci * self.cos_lambda(wo) + co * self.cos_lambda(wi);
        if den > 0.0 {
            (1.0 / den) as f32
        } else {
            0.0
        }
    }

    /// Density of normals visible from `wo`: G1(wo) max(0, wo·wm) D(wm) / |cos wo|, the density of
    /// [`Beckmann::sample_wm`]. A `wo` below the surface is replaced by `-wo`.
    pub fn pdf(&self, wo: Vec3, wm: Vec3) -> f32 {
        let wo = if wo.z < 0.0 { -wo } else { wo };
        let c = wo.dot(wm);
        if c <= 0.0 || wo.z == 0.0 {
            return 0.0;
        }
        let (co, cl) = (wo.z as f64, self.cos_lambda(wo));
        // G1 / cos = 1 / (cos + cos Λ).
        (c as f64 * self.d(wm) as f64 / (co + cl)) as f32
    }

    /// The stretched incident direction: (tan θ, cos φ, sin φ) of `wo` (or `-wo`) with slopes divided
    /// by alpha, where the distribution is the one of alpha = 1.
    fn stretched(&self, wo: Vec3) -> (f64, f64, f64) {
        let wo = if wo.z < 0.0 { -wo } else { wo };
        let a = self.a();
        let (x, y, z) = (a * wo.x as f64, a * wo.y as f64, (wo.z as f64).max(1e-12));
        let r = (x * x + y * y).sqrt();
        if r == 0.0 {
            (0.0, 1.0, 0.0)
        } else {
            (r / z, x / r, y / r)
        }
    }

    /// Samples a normal visible from `wo` (or from `-wo` when below the surface): in the stretched
    /// configuration the slope across the incident plane is normal and independent of the slope
    /// along it, whose distribution has the closed-form CDF [`slope_cdf`], inverted numerically.
    pub fn sample_wm(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let (tan, cos_phi, sin_phi) = self.stretched(wo);
        let xs = invert(|x| slope_cdf(x, tan), |x| slope_density(x, tan), u.x as f64, slope_max(tan));
        let ys = invert(|y| 0.5 * (1.0 + erf(y)), |y| (-y * y).exp() / PI.sqrt(), u.y as f64, SLOPE_BOUND);
        let a = self.a();
        let (x, y) = (a * (cos_phi * xs - sin_phi * ys), a * (sin_phi * xs + cos_phi * ys));
        Vec3::new(-x as f32, -y as f32, 1.0).normalize_or(Vec3::Z)
    }

    /// Inverse of [`Beckmann::sample_wm`]: the `u` that produces `wm` (for wm visible from `wo`).
    pub fn invert_wm(&self, wo: Vec3, wm: Vec3) -> Vec2 {
        let (tan, cos_phi, sin_phi) = self.stretched(wo);
        let a = self.a();
        let z = (wm.z as f64).max(1e-30);
        let (x, y) = (-wm.x as f64 / (z * a), -wm.y as f64 / (z * a));
        let (xs, ys) = (cos_phi * x + sin_phi * y, -sin_phi * x + cos_phi * y);
        let ux = slope_cdf(xs.min(slope_max(tan)), tan);
        Vec2::new(ux as f32, (0.5 * (1.0 + erf(ys))) as f32).clamp(Vec2::ZERO, Vec2::ONE)
    }
}

/// Slopes beyond this many units are never drawn (erfc(6) is 2e-17).
const SLOPE_BOUND: f64 = 6.0;

/// erf(x) for any x, from [`erfc`].
fn erf(x: f64) -> f64 {
    if x >= 0.0 {
        1.0 - erfc(x)
    } else {
        erfc(-x) - 1.0
    }
}

/// The largest visible slope along the incident plane, cot θ (bounded).
fn slope_max(tan: f64) -> f64 {
    if tan * SLOPE_BOUND <= 1.0 {
        SLOPE_BOUND
    } else {
        1.0 / tan
    }
}

/// Unnormalised CDF of the slope x along the incident plane of the normals visible from a direction
/// at tan θ (alpha = 1): ∫ (1 - t tan θ) exp(-t²) / √π dt from -∞ to x, that is
/// (1 + erf x) / 2 + tan θ exp(-x²) / (2 √π); divided by its value at cot θ (which is 1 + Λ).
fn slope_cdf(x: f64, tan: f64) -> f64 {
    let c = |x: f64| 0.5 * (1.0 + erf(x)) + tan * (-x * x).exp() / (2.0 * PI.sqrt());
    (c(x) / c(slope_max(tan))).clamp(0.0, 1.0)
}

/// The derivative of [`slope_cdf`] up to its normalisation (Newton steps only need its shape near
/// the root, and are guarded by bisection).
fn slope_density(x: f64, tan: f64) -> f64 {
    let c = |x: f64| 0.5 * (1.0 + erf(x)) + tan * (-x * x).exp() / (2.0 * PI.sqrt());
    ((1.0 - x * tan) * (-x * x).exp() / PI.sqrt()) / c(slope_max(tan))
}

/// The x in [-SLOPE_BOUND, hi] with cdf(x) = u, by Newton steps kept inside a shrinking bracket.
fn invert(cdf: impl Fn(f64) -> f64, density: impl Fn(f64) -> f64, u: f64, hi: f64) -> f64 {
    let (mut lo, mut hi) = (-SLOPE_BOUND, hi);
    let mut x = 0.5 * (lo + hi);
    for _ in 0..64 {
        let f = cdf(x) - u;
        if f.abs() < 1e-12 {
            break;
        }
        if f > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let d = density(x);
        let newton = x - f / d;
        x = if d > 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        if hi - lo < 1e-12 {
            break;
        }
    }
    x
}
