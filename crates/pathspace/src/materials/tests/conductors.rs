//! The conductor Fresnel term against the formula with complex numbers, its closed forms, the named
//! metals' documented reflectances, and the one-sided option.

use super::*;

/// A complex number, for the reference Fresnel formula.
#[derive(Clone, Copy)]
struct C(f64, f64);

impl C {
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C((self.0 * o.0 + self.1 * o.1) / d, (self.1 * o.0 - self.0 * o.1) / d)
    }
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn norm2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }
    /// Principal square root.
    fn sqrt(self) -> C {
        let r = self.norm2().sqrt();
        let re = (0.5 * (r + self.0)).max(0.0).sqrt();
        let im = (0.5 * (r - self.0)).max(0.0).sqrt().copysign(self.1);
        C(re, im)
    }
}

/// Unpolarised reflectance from the amplitude coefficients r_s, r_p with complex index N = n + ik:
/// cos t = sqrt(1 - sin² / N²), r_s = (cos i - N cos t) / (cos i + N cos t), r_p = (N cos i - cos t) /
/// (N cos i + cos t).
fn reference(cos: f64, n: f64, k: f64) -> f64 {
    let eta = C(n, k);
    let ci = C(cos, 0.0);
    let sin2 = C(1.0 - cos * cos, 0.0);
    let ct = C(1.0, 0.0).sub(sin2.div(eta.mul(eta))).sqrt();
    let rs = ci.sub(eta.mul(ct)).div(ci.add(eta.mul(ct)));
    let rp = eta.mul(ci).sub(ct).div(eta.mul(ci).add(ct));
    0.5 * (rs.norm2() + rp.norm2())
}

#[test]
fn conductor_fresnel_matches_the_complex_formula() {
    let mut s = IndependentSampler::new(5);
    for _ in 0..20_000 {
        let (n, k, c) = (0.05 + 4.0 * s.next_1d(), 8.0 * s.next_1d(), s.next_1d());
        let got = fresnel_conductor(c, Vec3::splat(n), Vec3::splat(k)).x as f64;
        let want = reference(c as f64, n as f64, k as f64);
        // f64 evaluation rounded to f32 once: half an f32 ulp of a value <= 1, plus slack.
        assert!((got - want).abs() < 4.0 * f32::EPSILON as f64, "n {n} k {k} cos {c}: {got} vs {want}");
    }
}

#[test]
fn conductor_fresnel_closed_forms() {
    for (n, k) in [(0.18f32, 3.4f32), (1.5, 0.0), (0.2, 1.0), (2.9, 3.1)] {
        let r0 = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
        let f = |c: f32| fresnel_conductor(c, Vec3::splat(n), Vec3::splat(k)).x;
        assert!((f(1.0) - r0).abs() < 4.0 * f32::EPSILON, "n {n} k {k}: {} vs {r0}", f(1.0));
        assert!((f(-1.0) - r0).abs() < 4.0 * f32::EPSILON, "the sign of the cosine is ignored");
        assert_eq!(f(0.0), 1.0, "grazing");
        assert!(f(1e-6) > 1.0 - 1e-4 && f(1e-6) <= 1.0);
    }
    // k = 0: the dielectric's reflectance, total internal reflection (n < 1) included.
    for n in [1.33f32, 1.5, 2.4, 0.75] {
        for i in 0..=100 {
            let c = i as f32 / 100.0;
            let (got, want) = (fresnel_conductor(c, Vec3::splat(n), Vec3::ZERO).x, fresnel_dielectric(c, n));
            assert!((got - want).abs() < 1e-5, "n {n} cos {c}: {got} vs {want}");
        }
    }
}

#[test]
fn named_metals_have_their_documented_reflectance() {
    let doc = [
        (MetalName::Gold, [0.943, 0.811, 0.396]),
        (MetalName::Silver, [0.970, 0.960, 0.919]),
        (MetalName::Copper, [0.933, 0.667, 0.550]),
        (MetalName::Aluminium, [0.911, 0.920, 0.924]),
        (MetalName::Chromium, [0.641, 0.659, 0.694]),
        (MetalName::Nickel, [0.657, 0.611, 0.532]),
        (MetalName::Tungsten, [0.516, 0.497, 0.470]),
    ];
    assert_eq!(doc.len(), MetalName::ALL.len());
    for (m, r) in doc {
        let (eta, k) = m.ior();
        let f = fresnel_conductor(1.0, crate::scene::desc::rgb(eta), crate::scene::desc::rgb(k));
        for c in 0..3 {
            // The docs give three decimals.
            assert!((f[c] as f64 - r[c]).abs() <= 5e-4 + 1e-6, "{m:?} channel {c}: {} vs {}", f[c], r[c]);
        }
    }
}

#[test]
fn smooth_metal_reflects_by_its_fresnel_term() {
    let (eta, k) = (Vec3::new(0.2, 0.9, 1.1), Vec3::new(3.6, 2.6, 2.4));
    let m = Metal { eta, k, two_sided: true };
    for wo in outgoing() {
        let b = m.sample(wo).unwrap();
        let w = b.f * b.wi.z.abs() / b.pdf.0;
        assert!((w - fresnel_conductor(wo.z, eta, k)).abs().max_element() < 1e-6);
        assert!(b.delta && b.wi == Vec3::new(-wo.x, -wo.y, wo.z));
    }
}

#[test]
fn one_sided_conductors_are_black_behind() {
    let (eta, k) = (Vec3::new(0.2, 0.9, 1.1), Vec3::new(3.6, 2.6, 2.4));
    let smooth = Material::Metal(Metal { eta, k, two_sided: false });
    let rough = rough_metal(MicrofacetKind::Ggx, 0.3, false);
    let both = rough_metal(MicrofacetKind::Ggx, 0.3, true);
    let mut s = IndependentSampler::new(12);
    let flip = |w: Vec3| Vec3::new(w.x, w.y, -w.z);
    for wo in outgoing().into_iter().filter(|w| w.z < 0.0) {
        let mode = TransportMode::Radiance;
        for _ in 0..200 {
            let (uc, u) = draw(&mut s);
            assert!(smooth.sample(wo, uc, u, mode).is_none() && rough.sample(wo, uc, u, mode).is_none());
            let wi = -crate::sampling::warp::sample_cosine_hemisphere(u);
            assert_eq!(rough.eval(wo, wi, mode), Vec3::ZERO);
            assert_eq!(rough.pdf(wo, wi, mode).0, 0.0);
            // Two-sided: the back is the front's mirror image.
            assert_eq!(both.eval(wo, wi, mode), both.eval(flip(wo), flip(wi), mode));
            assert_eq!(both.eval(flip(wo), flip(wi), mode), rough.eval(flip(wo), flip(wi), mode));
        }
    }
}
