//! Reciprocity, energy conservation, discrete lobe probabilities of delta materials, finiteness.

use super::*;
use crate::sampling::warp::sample_uniform_sphere;
use crate::stats::{self, Running};

/// Agreement of f32 values computed along different (equivalent) roundings: relative 1e-3, plus an
/// absolute 1e-6 — the f32 resolution of a product of order-one factors — for values in the far tails
/// (near the critical angle 1 - F is ill-conditioned and values there are ~1e-8).
fn close(a: f32, b: f32) -> bool {
    (a - b).abs() <= 1e-3 * a.abs().max(b.abs()) + 1e-6
}

#[test]
fn reciprocity() {
    let mut s = IndependentSampler::new(21);
    let ior = 1.5f32;
    for (name, m) in rough_materials() {
        for _ in 0..20_000 {
            let (wo, wi) = (sample_uniform_sphere(s.next_2d()), sample_uniform_sphere(s.next_2d()));
            if wo.z.abs() < 1e-3 || wi.z.abs() < 1e-3 {
                continue;
            }
            let r = TransportMode::Radiance;
            let i = TransportMode::Importance;
            let (f, b) = (m.eval(wo, wi, r)[0], m.eval(wi, wo, r)[0]);
            if same_hemisphere(wo, wi) {
                assert!(close(f, b), "{name}: f(wo,wi)={f} f(wi,wo)={b}");
                continue;
            }
            // Adjoint: importance-mode f(wo, wi) = radiance-mode f(wi, wo).
            let fi = m.eval(wo, wi, i)[0];
            assert!(close(fi, b), "{name}: f_imp({wo},{wi})={fi} f_rad(wi,wo)={b}");
            // Radiance mode: f(wo, wi) / n_o² = f(wi, wo) / n_i².
            let (n_o, n_i) = if wo.z > 0.0 { (1.0, ior) } else { (ior, 1.0) };
            assert!(close(f / (n_o * n_o), b / (n_i * n_i)), "{name}: {f} vs {b}");
        }
    }
}

/// Directional albedo ∫ f |cos| dwi by importance sampling, in importance units: radiance-mode weights
/// are multiplied by the crossed eta² to undo the non-conserved radiance scaling.
fn albedo(m: &Material, wo: Vec3, mode: TransportMode, n: usize, seed: u64) -> [Running; 3] {
    let mut s = IndependentSampler::new(seed);
    let mut acc = [Running::default(); 3];
    for _ in 0..n {
        let (uc, u) = draw(&mut s);
        let w = match m.sample(wo, uc, u, mode) {
            Some(b) => {
                let scale = if mode == TransportMode::Radiance { b.eta * b.eta } else { 1.0 };
                b.f * b.wi.z.abs() / b.pdf.0 * scale
            }
            None => Vec3::ZERO,
        };
        for c in 0..3 {
            acc[c].push(w[c] as f64);
        }
    }
    acc
}

#[test]
fn energy_is_conserved() {
    let mats: Vec<_> = rough_materials().into_iter().chain(delta_materials()).collect();
    let n_tests = mats.len() * outgoing().len() * MODES.len() * 3;
    let k = stats::z_critical_one_sided(stats::sidak(stats::SIGNIFICANCE, n_tests));
    // f32 rounding of one weight f |cos| / pdf (a handful of operations) when the variance is zero.
    let rounding = 16.0 * f32::EPSILON as f64;
    for (seed, (name, m)) in mats.iter().enumerate() {
        for wo in outgoing() {
            for mode in MODES {
                for (c, r) in albedo(m, wo, mode, 20_000, seed as u64).iter().enumerate() {
                    let bound = 1.0 + k * r.std_error() + rounding;
                    assert!(r.mean() <= bound, "{name} wo {wo} {mode:?} ch {c}: {} > {bound}", r.mean());
                }
            }
        }
    }
}

#[test]
fn lambert_albedo_is_exact() {
    let albedo_rgb = Vec3::new(0.8, 0.5, 0.2);
    let m = Material::Diffuse(Diffuse { albedo: albedo_rgb });
    for wo in outgoing() {
        for (c, r) in albedo(&m, wo, TransportMode::Radiance, 5000, 1).iter().enumerate() {
            assert!((r.mean() - albedo_rgb[c] as f64).abs() < 1e-5, "{wo}: {}", r.mean());
        }
    }
}

#[test]
fn smooth_glass_reflects_plus_transmits_one() {
    for (name, m) in delta_materials().into_iter().filter(|(n, _)| n.starts_with("glass")) {
        for wo in outgoing() {
            let t = TransportMode::Importance;
            let r = m.sample(wo, 0.0, Vec2::ZERO, t).unwrap();
            let weight = |b: &BsdfSample| (b.f[0] * b.wi.z.abs() / b.pdf.0) as f64;
            let mut total = r.pdf.0 as f64 * weight(&r);
            if r.pdf.0 < 1.0 {
                let tr = m.sample(wo, 1.0 - 1e-7, Vec2::ZERO, t).unwrap();
                assert!(tr.wi.z * wo.z < 0.0);
                assert!((r.pdf.0 + tr.pdf.0 - 1.0).abs() < 1e-6);
                total += tr.pdf.0 as f64 * weight(&tr);
            }
            assert!((total - 1.0).abs() < 1e-6, "{name} wo {wo}: R+T = {total}");
        }
    }
}

#[test]
fn delta_lobe_probabilities() {
    let n = 20_000u64;
    let cases = delta_materials().len() * outgoing().len() * MODES.len();
    let zc = stats::z_critical_two_sided(stats::sidak(stats::SIGNIFICANCE, cases));
    let mut s = IndependentSampler::new(8);
    for (name, m) in delta_materials() {
        assert!(m.is_delta(), "{name}");
        for wo in outgoing() {
            for mode in MODES {
                let p_reflect = if m.transmits() { fresnel_dielectric(wo.z, 1.5) as f64 } else { 1.0 };
                let mut k = 0;
                for _ in 0..n {
                    let (uc, u) = draw(&mut s);
                    let b = m.sample(wo, uc, u, mode).unwrap();
                    assert!(b.delta && m.eval(wo, b.wi, mode) == Vec3::ZERO && m.pdf(wo, b.wi, mode).0 == 0.0);
                    if same_hemisphere(wo, b.wi) {
                        assert!((b.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-6);
                        k += 1;
                    }
                }
                let z = stats::binomial_z(k, n, p_reflect);
                assert!(z.abs() <= zc, "{name} wo {wo}: {k}/{n} reflected, expected p {p_reflect}, z {z}");
            }
        }
    }
    // Rough conductor made smooth: the reflection is weighted by Schlick's Fresnel at the angle.
    let f0 = Vec3::new(0.95, 0.6, 0.3);
    let b = Material::rough_conductor(0.0, f0).sample(Vec3::new(0.6, 0.0, 0.8), 0.5, Vec2::splat(0.5), MODES[0]);
    let b = b.unwrap();
    let w = b.f * b.wi.z.abs() / b.pdf.0;
    assert!((w - fresnel_schlick(0.8, f0)).abs().max_element() < 1e-6);
}

#[test]
fn finite_everywhere() {
    let mut mats = rough_materials();
    mats.extend(delta_materials());
    for a in [0.0, 1e-4, 1e-3, 1.0] {
        mats.push((format!("conductor {a}"), Material::rough_conductor(a, Vec3::ONE)));
        mats.push((format!("glass {a}"), Material::rough_glass(a, 1.5)));
    }
    let mut dirs: Vec<Vec3> = Vec::new();
    for c in [1e-7f32, 1e-4, 0.01, 0.5, 1.0] {
        for phi in [0.0f32, 1.0, 3.0] {
            let s = (1.0 - c * c).sqrt();
            dirs.push(Vec3::new(s * phi.cos(), s * phi.sin(), c));
            dirs.push(Vec3::new(s * phi.cos(), s * phi.sin(), -c));
        }
    }
    let mut s = IndependentSampler::new(4);
    for (name, m) in &mats {
        for &wo in &dirs {
            for mode in MODES {
                for &wi in &dirs {
                    let (f, p) = (m.eval(wo, wi, mode), m.pdf(wo, wi, mode).0);
                    assert!(f.is_finite() && f.min_element() >= 0.0, "{name} f({wo},{wi}) = {f}");
                    assert!(p.is_finite() && p >= 0.0, "{name} pdf({wo},{wi}) = {p}");
                }
                for _ in 0..200 {
                    let (uc, u) = draw(&mut s);
                    if let Some(b) = m.sample(wo, uc, u, mode) {
                        let ok = b.wi.is_finite() && b.f.is_finite() && b.pdf.0.is_finite() && b.pdf.0 > 0.0;
                        assert!(ok && b.eta.is_finite(), "{name} wo {wo}: {b:?}");
                    }
                }
            }
        }
    }
}
