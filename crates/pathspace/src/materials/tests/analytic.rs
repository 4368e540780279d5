//! Closed-form values: Lambert, Fresnel (normal incidence, Brewster, total internal reflection),
//! Schlick, and the normalisation of the GGX distribution and of its visible normals.

use super::sampling::bin_integrals;
use super::*;
use std::f32::consts::FRAC_1_PI;

#[test]
fn lambert_is_albedo_over_pi_on_one_side() {
    let albedo = Vec3::new(0.8, 0.5, 0.2);
    let m = Material::Diffuse(Diffuse { albedo });
    let (a, b) = (Vec3::new(0.3, 0.1, 0.948_683_3), Vec3::new(-0.6, 0.0, 0.8));
    for sign in [1.0, -1.0] {
        let (a, b) = (a * Vec3::new(1.0, 1.0, sign), b * Vec3::new(1.0, 1.0, sign));
        let f = m.eval(a, b, TransportMode::Radiance);
        assert!((f - albedo * FRAC_1_PI).abs().max_element() <= 2.0 * f32::EPSILON);
        assert_eq!(m.eval(a, -b, TransportMode::Radiance), Vec3::ZERO);
        assert!((m.pdf(a, b, TransportMode::Radiance).0 - b.z.abs() * FRAC_1_PI).abs() < 1e-7);
    }
}

#[test]
fn fresnel_closed_forms() {
    // f32 evaluation of short rational expressions: a few ulps of error.
    let tol = 8.0 * f32::EPSILON;
    for n in [1.33f32, 1.5, 2.4] {
        let r0 = ((n - 1.0) / (n + 1.0)).powi(2);
        assert!((fresnel_dielectric(1.0, n) - r0).abs() < tol);
        assert!((fresnel_dielectric(-1.0, n) - r0).abs() < tol, "same from inside");
        // Brewster's angle: tan(theta_B) = n, p-polarised reflectance vanishes.
        let tb = n.atan();
        let (rs, rp) = fresnel_dielectric_polarized(tb.cos(), n);
        assert!(rp < 1e-6 && rs > 0.0, "Brewster: rs {rs} rp {rp}");
        // Total internal reflection beyond the critical angle, seen from inside.
        let crit = (1.0 / n).asin();
        let cos_beyond = -(crit + 0.01).cos();
        assert_eq!(fresnel_dielectric(cos_beyond, n), 1.0);
        let w = Vec3::new((crit + 0.01).sin(), 0.0, cos_beyond);
        assert!(refract(w, -Vec3::Z, 1.0 / n).is_none());
        // Just inside the critical angle something is transmitted.
        assert!(fresnel_dielectric(-(crit - 0.01).cos(), n) < 1.0);
        // Grazing incidence reflects everything.
        assert!((fresnel_dielectric(1e-7, n) - 1.0).abs() < 1e-5);
    }
    let f0 = Vec3::new(0.9, 0.5, 0.1);
    assert_eq!(fresnel_schlick(1.0, f0), f0);
    assert_eq!(fresnel_schlick(0.0, f0), Vec3::ONE);
}

/// Composite 4-point Gauss–Legendre on [0, 1] with `sub` pieces.
fn gl01(f: impl Fn(f64) -> f64, sub: usize) -> f64 {
    const N: [(f64, f64); 2] =
        [(0.339_981_043_584_856_3, 0.652_145_154_862_546_1), (0.861_136_311_594_052_6, 0.347_854_845_137_453_8)];
    let h = 1.0 / sub as f64;
    (0..sub)
        .map(|k| {
            let mid = (k as f64 + 0.5) * h;
            N.iter().map(|&(x, w)| 0.5 * h * w * (f(mid - 0.5 * h * x) + f(mid + 0.5 * h * x))).sum::<f64>()
        })
        .sum()
}

#[test]
fn ggx_normalisation_and_masking_bounds() {
    for a in [0.05f32, 0.3, 1.0] {
        let ggx = Ggx::new(a);
        // ∫ D cos dω = 2π ∫ D(z) z dz = π ∫ D dw with w = z². The tolerance is the quadrature's own error
        // estimate (difference between step h and h/2) plus the f32 rounding of D (~1e-6 relative).
        let d_of_w = |w: f64| {
            let z = w.sqrt();
            std::f64::consts::PI * ggx.d(Vec3::new((1.0 - w).max(0.0).sqrt() as f32, 0.0, z as f32)) as f64
        };
        let (i1, i2) = (gl01(d_of_w, 2000), gl01(d_of_w, 4000));
        assert!((i2 - 1.0).abs() <= 10.0 * (i2 - i1).abs() + 1e-5, "alpha {a}: ∫D cos = {i2} ({i1})");
        // G1 in [0, 1], equal to 1/(1 + Lambda); G at most min(G1(wo), G1(wi)).
        let mut s = IndependentSampler::new(3);
        for _ in 0..10_000 {
            let w = crate::sampling::warp::sample_uniform_sphere(s.next_2d());
            let v = crate::sampling::warp::sample_uniform_sphere(s.next_2d());
            let g1 = ggx.g1(w);
            assert!((0.0..=1.0).contains(&g1));
            assert!((g1 - 1.0 / (1.0 + ggx.lambda(w))).abs() < 1e-5);
            assert!(ggx.g(w, v) <= ggx.g1(w).min(ggx.g1(v)) + 1e-6);
        }
    }
}

#[test]
fn visible_normals_integrate_to_one() {
    for a in ROUGHNESS {
        let ggx = Ggx::new(a);
        for wo in outgoing() {
            let total = |sub| bin_integrals(|wm| ggx.d_visible(wo, wm) as f64, sub).iter().sum::<f64>();
            let (i1, i2) = (total(4), total(8));
            assert!((i2 - 1.0).abs() <= 10.0 * (i2 - i1).abs() + 1e-5, "alpha {a} wo {wo}: {i2} ({i1})");
        }
    }
}
