//! GGX (Trowbridge–Reitz) microfacet distribution, isotropic.
//!
//! Provides the normal distribution D(wm), Smith's masking Lambda / G1, the height-correlated
//! masking-shadowing G, the distribution of normals visible from a direction D_wo(wm), and a sampler for
//! that distribution (the spherical-cap construction of Dupuy & Benyoub 2023, which is equivalent to
//! Heitz 2018) with its pdf and inverse. Microfacet normals lie in the upper hemisphere (z > 0); a
//! direction below the surface is treated as its negation (the distribution is point-symmetric), so
//! `sample_wm(wo)` and `pdf(wo, wm)` describe the normals visible from `wo` or from `-wo`.
//!
//! Parameter: `alpha` in [0, 1]. Below [`Ggx::SMOOTH_ALPHA`] the surface counts as smooth
//! ([`Ggx::effectively_smooth`]) and materials use their specular counterpart instead; the functions here
//! still return finite values there (alpha is floored at [`Ggx::MIN_ALPHA`] internally).

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// Isotropic GGX distribution with width parameter alpha.
#[derive(Clone, Copy, Debug)]
pub struct Ggx {
    /// Width parameter alpha (Caustic's scene files map `roughness` to alpha directly).
    pub alpha: f32,
}

impl Ggx {
    /// Below this alpha the distribution is treated as a perfect specular surface.
    pub const SMOOTH_ALPHA: f32 = 1e-3;
    /// Internal floor on alpha that keeps every function finite at alpha = 0.
    pub const MIN_ALPHA: f32 = 1e-4;

    /// A distribution with the given alpha, clamped to [0, 1].
    pub fn new(alpha: f32) -> Self {
        Self { alpha: if alpha.is_finite() { alpha.clamp(0.0, 1.0) } else { 0.0 } }
    }

    /// True when alpha is so small that the surface behaves as a perfect specular one.
    pub fn effectively_smooth(&self) -> bool {
        self.alpha.is_nan() || self.alpha < Self::SMOOTH_ALPHA
    }

    #[inline]
    fn a(&self) -> f32 {
        self.alpha.max(Self::MIN_ALPHA)
    }

    /// Normal distribution D(wm) per unit solid angle of normals, normalised so that
    /// ∫ D(wm) cos(theta_m) dwm = 1. Zero for normals below the surface.
    pub fn d(&self, wm: Vec3) -> f32 {
        if wm.z <= 0.0 {
            return 0.0;
        }
        let a2 = self.a() * self.a();
        // cos²(a² - 1) + 1 written as sin² + a² cos², which stays accurate near the pole.
        let t = wm.x * wm.x + wm.y * wm.y + a2 * wm.z * wm.z;
        a2 * FRAC_1_PI / (t * t)
    }

    /// sqrt(cos² + a² sin²) of a direction: the one expression Lambda, G1 and G are built from.
    #[inline]
    fn root(&self, w: Vec3) -> f32 {
        let a2 = self.a() * self.a();
        (w.z * w.z + a2 * (w.x * w.x + w.y * w.y)).sqrt()
    }

    /// Smith's Lambda(w) = (sqrt(1 + a² tan²) - 1) / 2; infinite exactly at the horizon.
    pub fn lambda(&self, w: Vec3) -> f32 {
        let c = w.z.abs();
        if c == 0.0 {
            return f32::INFINITY;
        }
        0.5 * (self.root(w) / c - 1.0).max(0.0)
    }

    /// Smith masking G1(w) = 1 / (1 + Lambda(w)), in [0, 1].
    pub fn g1(&self, w: Vec3) -> f32 {
        let c = w.z.abs();
        (2.0 * c / (c + self.root(w))).min(1.0)
    }

    /// G1(w) / |cos theta|, finite even at the horizon.
    #[inline]
    fn g1_over_cos(&self, w: Vec3) -> f32 {
        2.0 / (w.z.abs() + self.root(w))
    }

    /// Height-correlated masking-shadowing G(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi)).
    pub fn g(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (co, ci) = (wo.z.abs(), wi.z.abs());
        let den = self.root(wo) * ci + self.root(wi) * co;
        if den > 0.0 {
            (2.0 * co * ci / den).min(1.0)
        } else {
            0.0
        }
    }

    /// G(wo, wi) / (|cos o| |cos i|), finite at grazing angles.
    pub fn g_over_cos2(&self, wo: Vec3, wi: Vec3) -> f32 {
        let den = self.root(wo) * wi.z.abs() + self.root(wi) * wo.z.abs();
        if den > 0.0 {
            2.0 / den
        } else {
            0.0
        }
    }

    /// Density of normals visible from `wo`: G1(wo) max(0, wo·wm) D(wm) / |cos wo|. Integrates to one
    /// over wm. A `wo` below the surface is replaced by `-wo`.
    pub fn d_visible(&self, wo: Vec3, wm: Vec3) -> f32 {
        let wo = if wo.z < 0.0 { -wo } else { wo };
        let c = wo.dot(wm);
        if c <= 0.0 {
            return 0.0;
        }
        self.g1_over_cos(wo) * c * self.d(wm)
    }

    /// Density (per unit solid angle of normals) of [`Ggx::sample_wm`]; equal to [`Ggx::d_visible`].
    pub fn pdf(&self, wo: Vec3, wm: Vec3) -> f32 {
        self.d_visible(wo, wm)
    }

    /// Direction of `wo` in the stretched configuration, where the distribution is a unit hemisphere.
    #[inline]
    fn stretched(&self, wo: Vec3) -> Vec3 {
        let wo = if wo.z < 0.0 { -wo } else { wo };
        let a = self.a();
        Vec3::new(a * wo.x, a * wo.y, wo.z).normalize_or(Vec3::Z)
    }

    /// Samples a normal from the distribution visible from `wo` (or `-wo` when below the surface).
    pub fn sample_wm(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let a = self.a();
        let wh = self.stretched(wo);
        // Uniform point on the unit sphere's cap z > -wh.z; adding wh gives a cosine-distributed
        // normal on the hemisphere around wh (the visible normals of the stretched unit sphere).
        let z = (1.0 - u.y) * (1.0 + wh.z) - wh.z;
        let s = (1.0 - z * z).max(0.0).sqrt();
        let (sin_phi, cos_phi) = (2.0 * PI * u.x).sin_cos();
        let h = Vec3::new(s * cos_phi, s * sin_phi, z) + wh;
        Vec3::new(a * h.x, a * h.y, h.z.max(0.0)).normalize_or(Vec3::Z)
    }

    /// Inverse of [`Ggx::sample_wm`]: the `u` that produces `wm` (for wm visible from `wo`).
    pub fn invert_wm(&self, wo: Vec3, wm: Vec3) -> Vec2 {
        let a = self.a();
        let wh = self.stretched(wo);
        let hn = Vec3::new(wm.x / a, wm.y / a, wm.z).normalize_or(Vec3::Z);
        // h = t hn with |h - wh| = 1  =>  t = 2 hn·wh.
        let c = 2.0 * hn.dot(wh) * hn - wh;
        let mut phi = c.y.atan2(c.x);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let uy = 1.0 - (c.z + wh.z) / (1.0 + wh.z);
        Vec2::new(phi / (2.0 * PI), uy).clamp(Vec2::ZERO, Vec2::ONE)
    }
}
