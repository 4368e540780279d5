//! The Beckmann distribution: normalisation, Smith's Λ against the projected-area identity (for GGX
//! too), masking bounds, its visible normals' density (integral, chi-square of the sampler against it)
//! and the sampler's inverse.

use super::sampling::{bin_integrals, chi2};
use super::*;
use crate::stats;

#[test]
fn beckmann_projected_area_is_one() {
    for a in ROUGHNESS {
        let b = Beckmann::new(a);
        // ∫ D cos dω over the upper hemisphere, by the adaptive cubature of the chi-square tests; the
        // tolerance is its own refinement difference plus the f32 rounding of D.
        let total = |sub| bin_integrals(|wm| (b.d(wm) * wm.z.max(0.0)) as f64, sub).iter().sum::<f64>();
        let (i1, i2) = (total(4), total(8));
        assert!((i2 - 1.0).abs() <= 10.0 * (i2 - i1).abs() + 1e-5, "alpha {a}: ∫D cos = {i2} ({i1})");
    }
}

/// Smith's Λ is defined by the microfacets' projected area seen from w: ∫ max(0, w·m) D(m) dm =
/// cos θ (1 + Λ(w)). Checked by cubature for both distributions.
#[test]
fn smith_lambda_satisfies_the_projected_area_identity() {
    for a in ROUGHNESS {
        for kind in [MicrofacetKind::Ggx, MicrofacetKind::Beckmann] {
            let mf = Microfacet::of(kind, a);
            for wo in outgoing().into_iter().filter(|w| w.z > 0.01) {
                let f = |m: Vec3| (wo.dot(m).max(0.0) * mf.d(m)) as f64;
                let total = |sub| bin_integrals(f, sub).iter().sum::<f64>();
                let (i1, i2) = (total(4), total(8));
                let want = wo.z as f64 * (1.0 + mf.lambda(wo) as f64);
                let tol = 10.0 * (i2 - i1).abs() + 1e-5 * want;
                assert!((i2 - want).abs() <= tol, "{kind:?} alpha {a} wo {wo}: {i2} vs {want}");
            }
        }
    }
}

#[test]
fn beckmann_masking_bounds() {
    let mut s = IndependentSampler::new(31);
    for a in ROUGHNESS {
        let b = Beckmann::new(a);
        for _ in 0..10_000 {
            let w = crate::sampling::warp::sample_uniform_sphere(s.next_2d());
            let v = crate::sampling::warp::sample_uniform_sphere(s.next_2d());
            let g1 = b.g1(w);
            assert!((0.0..=1.0).contains(&g1));
            assert!((g1 - 1.0 / (1.0 + b.lambda(w))).abs() < 1e-5);
            assert!(b.g(w, v) <= b.g1(w).min(b.g1(v)) + 1e-6);
            let go = b.g_over_cos2(w, v) * w.z.abs() * v.z.abs();
            assert!((go - b.g(w, v)).abs() < 1e-5, "G / cos² times cos² is G");
        }
        // Normal incidence: no masking.
        assert!((b.g1(Vec3::Z) - 1.0).abs() < 1e-6);
        assert_eq!(b.g1(Vec3::X), 0.0);
    }
}

#[test]
fn chi2_beckmann_normals() {
    let cases: Vec<_> = ROUGHNESS.iter().flat_map(|&a| outgoing().into_iter().map(move |wo| (a, wo))).collect();
    let level = stats::sidak(stats::SIGNIFICANCE, cases.len());
    for (k, (a, wo)) in cases.iter().enumerate() {
        let b = Beckmann::new(*a);
        let r = chi2(|s| Some(b.sample_wm(*wo, s.next_2d())), |wm| b.pdf(*wo, wm) as f64, 7000 + k as u64);
        assert!(r.passes(level), "alpha {a} wo {wo}: {r:?}");
    }
}

#[test]
fn beckmann_sampler_inverts() {
    let mut s = IndependentSampler::new(78);
    for a in ROUGHNESS {
        let b = Beckmann::new(a);
        for wo in outgoing().into_iter().filter(|w| w.z.abs() > 0.1) {
            for _ in 0..2000 {
                let u = s.next_2d().clamp(Vec2::splat(1e-3), Vec2::splat(1.0 - 1e-3));
                let back = b.invert_wm(wo, b.sample_wm(wo, u));
                assert!((back - u).abs().max_element() < 1e-3, "{u} -> {back} (alpha {a}, wo {wo})");
            }
        }
    }
}

#[test]
fn beckmann_visible_normals_integrate_to_one() {
    for a in ROUGHNESS {
        let b = Beckmann::new(a);
        for wo in outgoing() {
            let total = |sub| bin_integrals(|wm| b.pdf(wo, wm) as f64, sub).iter().sum::<f64>();
            let (i1, i2) = (total(4), total(8));
            assert!((i2 - 1.0).abs() <= 10.0 * (i2 - i1).abs() + 1e-5, "alpha {a} wo {wo}: {i2} ({i1})");
        }
    }
}

#[test]
fn beckmann_erfc_is_accurate() {
    for i in 0..=600 {
        let x = i as f64 / 100.0;
        let (got, want) = (crate::materials::beckmann::erfc(x), stats::erfc(x));
        assert!((got - want).abs() <= 2e-7 * want + 1e-300, "erfc({x}) = {got}, reference {want}");
    }
}
