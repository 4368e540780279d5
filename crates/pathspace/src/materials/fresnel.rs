//! Fresnel reflectance of a smooth dielectric interface (unpolarised and per polarisation), Schlick's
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
