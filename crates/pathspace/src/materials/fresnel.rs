//! Fresnel reflectance of a smooth dielectric interface (unpolarised and per polarisation), the exact
//! Fresnel reflectance of a conductor (complex index of refraction per channel), Schlick's
//! approximation for conductors, and Snell refraction.

use crate::color::Rgb;
use glam::Vec3;

/// Unpolarised Fresnel reflectance for a wave arriving with cosine `cos_i` (against the normal on the
/// side it arrives from; negative means it arrives from inside) at an interface of relative index `eta`
/// (inside over outside). Returns 1 under total internal reflection.
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    let (rs, rp) = fresnel_dielectric_polarized(cos_i, eta);
    let r = 0.5 * (rs + rp);
    if r.is_finite() {
        r.clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// Fresnel reflectance for s- (perpendicular) and p- (parallel) polarised light, same arguments as
/// [`fresnel_dielectric`]. Both are 1 under total internal reflection; p vanishes at Brewster's angle.
pub fn fresnel_dielectric_polarized(cos_i: f32, eta: f32) -> (f32, f32) {
    let (mut cos_i, mut eta) = (cos_i.clamp(-1.0, 1.0), eta);
    if cos_i < 0.0 {
        eta = 1.0 / eta;
        cos_i = -cos_i;
    }
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (eta * eta);
    if sin2_t >= 1.0 {
        return (1.0, 1.0);
    }
    let cos_t = (1.0 - sin2_t).max(0.0).sqrt();
    let r_parl = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r_perp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    (r_perp * r_perp, r_parl * r_parl)
}

/// Exact unpolarised Fresnel reflectance, per channel, of a conductor whose complex index of refraction
/// relative to the outside medium is `eta + i k`, for a wave with cosine `cos_i` (its absolute value is
/// used) from the outside. Evaluated in f64: ((n-1)² + k²) / ((n+1)² + k²) at normal incidence, 1 at
/// grazing incidence, and [`fresnel_dielectric`] when k = 0.
pub fn fresnel_conductor(cos_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    let c = cos_i.abs().min(1.0) as f64;
    Rgb::new(conductor_channel(c, eta.x, k.x), conductor_channel(c, eta.y, k.y), conductor_channel(c, eta.z, k.z))
}

/// One channel of [`fresnel_conductor`], from the s- and p-polarised reflectances written with
/// a² + b² = |(n + ik)² - sin²θ| and a = Re sqrt((n + ik)² - sin²θ).
fn conductor_channel(c: f64, eta: f32, k: f32) -> f32 {
    let (n, k) = (eta as f64, k as f64);
    let (c2, s2) = (c * c, 1.0 - c * c);
    let t0 = n * n - k * k - s2;
    let a2b2 = (t0 * t0 + 4.0 * n * n * k * k).sqrt();
    let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
    let (t1, t2) = (a2b2 + c2, 2.0 * a * c);
    let rs = (t1 - t2) / (t1 + t2);
    let (t3, t4) = (c2 * a2b2 + s2 * s2, t2 * s2);
    let rp = rs * (t3 - t4) / (t3 + t4);
    let r = 0.5 * (rs + rp);
    if r.is_finite() {
        r.clamp(0.0, 1.0) as f32
    } else {
        1.0
    }
}

/// Schlick's approximation F0 + (1 - F0)(1 - cos)^5 per channel, for |cos| in [0, 1].
pub fn fresnel_schlick(cos: f32, f0: Rgb) -> Rgb {
    let m = (1.0 - cos.abs().min(1.0)).max(0.0);
    let m5 = (m * m) * (m * m) * m;
    f0 + (Rgb::ONE - f0) * m5
}

/// Refracts `wi` (pointing away from the surface) through the interface with normal `n` (on wi's side)
/// and relative index `eta` (index on the far side over index on wi's side). Returns the transmitted
/// direction, or None under total internal reflection.
pub fn refract(wi: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = n.dot(wi);
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some((-wi / eta + (cos_i / eta - cos_t) * n).normalize())
}
