//! Chi-square tests of every sampler against its pdf over a binned sphere, and the agreement of
//! `sample`'s f and pdf with `eval` and `pdf`.

use super::*;
use crate::stats::{self, Chi2};
use std::f64::consts::PI;

/// Polar bins (equal angle over [0, pi]) and azimuthal bins, as in Mitsuba's chi-square tests.
const THETA_BINS: usize = 10;
const PHI_BINS: usize = 20;
/// Initial cells per bin and axis when integrating a pdf over a bin.
const SUB: usize = 4;
/// Samples per chi-square test.
const SAMPLES: usize = 100_000;

/// 4-point Gauss–Legendre nodes and weights on [-1, 1].
const GL4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_8),
];

/// Composite Gauss–Legendre nodes (x, weight) on [a, b]; no node lies on a bin edge, where pdfs
/// of refractive materials jump.
fn nodes(a: f64, b: f64, sub: usize) -> Vec<(f64, f64)> {
    let h = (b - a) / sub as f64;
    let mut v = Vec::with_capacity(4 * sub);
    for k in 0..sub {
        let mid = a + (k as f64 + 0.5) * h;
        for (x, w) in GL4 {
            v.push((mid + 0.5 * h * x, 0.5 * h * w));
        }
    }
    v
}

/// 4×4 Gauss–Legendre estimate of ∫∫ f(θ, φ) sin θ dθ dφ over one rectangle.
fn rect(f: &impl Fn(Vec3) -> f64, t0: f64, t1: f64, p0: f64, p1: f64) -> f64 {
    let (nt, np) = (nodes(t0, t1, 1), nodes(p0, p1, 1));
    let mut acc = 0.0;
    for &(t, wt) in &nt {
        let st = t.sin();
        for &(p, wp) in &np {
            acc += f(dir(t, p, false)) * st * wt * wp;
        }
    }
    acc
}

/// Adaptive cubature: splits a rectangle in four until the children's sum agrees with the parent's
/// estimate to `tol` (a per-piece tolerance, deliberately not halved per level). Needed at grazing incidence, where reflection pdfs have a (integrable) spike
/// at wi = -wo, just across the horizon.
fn adaptive(f: &impl Fn(Vec3) -> f64, t: (f64, f64), p: (f64, f64), whole: f64, tol: f64, depth: u32) -> f64 {
    let (tm, pm) = (0.5 * (t.0 + t.1), 0.5 * (p.0 + p.1));
    let quads = [(t.0, tm, p.0, pm), (tm, t.1, p.0, pm), (t.0, tm, pm, p.1), (tm, t.1, pm, p.1)];
    let parts = quads.map(|(a, b, c, d)| rect(f, a, b, c, d));
    let sum: f64 = parts.iter().sum();
    if depth == 0 || (sum - whole).abs() <= tol {
        return sum;
    }
    quads.iter().zip(parts).map(|(&(a, b, c, d), q)| adaptive(f, (a, b), (c, d), q, tol, depth - 1)).sum()
}

/// Cell edges in theta for bin `i` over [t0, t1]: `sub` equal cells, and in the two bins that touch
/// the horizon the cell next to it is further cut geometrically (halving down to 2^-30 of its width).
/// At grazing incidence lobes can live entirely in a sliver |cos| < 1e-3 next to the horizon that a
/// uniform grid of nodes would never see, so adaptivity alone would not find them.
fn theta_cells(t0: f64, t1: f64, sub: usize, i: usize) -> Vec<f64> {
    let h = (t1 - t0) / sub as f64;
    let mut e: Vec<f64> = (0..=sub).map(|k| t0 + k as f64 * h).collect();
    let halves = (1..=30).map(|k| 0.5f64.powi(k) * h);
    if i + 1 == THETA_BINS / 2 {
        e.pop();
        e.extend(halves.map(|d| t1 - d));
        e.push(t1);
    } else if i == THETA_BINS / 2 {
        e.remove(0);
        let mut front: Vec<f64> = halves.map(|d| t0 + d).collect();
        front.reverse();
        front.insert(0, t0);
        front.extend(e);
        e = front;
    }
    e
}

/// ∫ pdf dω over every (theta, phi) bin of the sphere: each bin is cut into `sub` × `sub` cells, each
/// integrated adaptively until refining changes it by at most 1e-8 per piece (far below the 1/√N resolution
/// of the histograms).
pub(super) fn bin_integrals(pdf: impl Fn(Vec3) -> f64, sub: usize) -> Vec<f64> {
    let mut out = vec![0.0; THETA_BINS * PHI_BINS];
    let (dt, dp) = (PI / THETA_BINS as f64, 2.0 * PI / PHI_BINS as f64);
    let hp = dp / sub as f64;
    for i in 0..THETA_BINS {
        let t_cells = theta_cells(i as f64 * dt, (i + 1) as f64 * dt, sub, i);
        for j in 0..PHI_BINS {
            let mut acc = 0.0;
            for t in t_cells.windows(2) {
                let t = (t[0], t[1]);
                for b in 0..sub {
                    let p = (j as f64 * dp + b as f64 * hp, j as f64 * dp + (b + 1) as f64 * hp);
                    let whole = rect(&pdf, t.0, t.1, p.0, p.1);
                    acc += adaptive(&pdf, t, p, whole, 1e-8, 20);
                }
            }
            out[i * PHI_BINS + j] = acc;
        }
    }
    out
}

fn bin_of(w: Vec3) -> usize {
    let t = (w.z as f64).clamp(-1.0, 1.0).acos();
    let mut p = (w.y as f64).atan2(w.x as f64);
    if p < 0.0 {
        p += 2.0 * PI;
    }
    let i = ((t / PI * THETA_BINS as f64) as usize).min(THETA_BINS - 1);
    let j = ((p / (2.0 * PI) * PHI_BINS as f64) as usize).min(PHI_BINS - 1);
    i * PHI_BINS + j
}

/// Histogram of `n` draws of `sample` (None = sample lost) against n times the binned `pdf`.
pub(super) fn chi2(
    sample: impl Fn(&mut IndependentSampler) -> Option<Vec3>,
    pdf: impl Fn(Vec3) -> f64,
    seed: u64,
) -> Chi2 {
    let mut s = IndependentSampler::new(seed);
    let mut obs = vec![0.0; THETA_BINS * PHI_BINS];
    for _ in 0..SAMPLES {
        if let Some(w) = sample(&mut s) {
            assert!(w.is_finite() && (w.length() - 1.0).abs() < 1e-4, "bad direction {w}");
            obs[bin_of(w)] += 1.0;
        }
    }
    let exp: Vec<f64> = bin_integrals(pdf, SUB).iter().map(|p| p * SAMPLES as f64).collect();
    stats::chi2_test(&obs, &exp, stats::MIN_EXPECTED)
}

/// Runs the chi-square test for every (material, wo, mode) with the Šidák-corrected level.
fn chi2_materials(mats: &[(String, Material)]) {
    let cases: Vec<_> =
        mats.iter().flat_map(|m| outgoing().into_iter().flat_map(move |wo| MODES.map(|mode| (m, wo, mode)))).collect();
    let level = stats::sidak(stats::SIGNIFICANCE, cases.len());
    let mut failures = Vec::new();
    for (k, ((name, m), wo, mode)) in cases.iter().enumerate() {
        let r = chi2(
            |s| {
                let (uc, u) = draw(s);
                m.sample(*wo, uc, u, *mode).filter(|b| !b.delta).map(|b| b.wi)
            },
            |wi| m.pdf(*wo, wi, *mode).0 as f64,
            1000 + k as u64,
        );
        if !r.passes(level) {
            failures.push(format!("{name} wo={wo} {mode:?}: {r:?}"));
        }
    }
    assert!(failures.is_empty(), "chi-square rejects at level {level:e}:\n{}", failures.join("\n"));
}

#[test]
fn chi2_diffuse_and_conductors() {
    let other = |n: &str| n.starts_with("glass") || n.starts_with("metal") || n.starts_with("plastic");
    let mats: Vec<_> = rough_materials().into_iter().filter(|(n, _)| !other(n)).collect();
    chi2_materials(&mats);
}

#[test]
fn chi2_metals() {
    let mats: Vec<_> = rough_materials().into_iter().filter(|(n, _)| n.starts_with("metal")).collect();
    chi2_materials(&mats);
}

#[test]
fn chi2_plastics() {
    let mats: Vec<_> = rough_materials().into_iter().filter(|(n, _)| n.starts_with("plastic")).collect();
    chi2_materials(&mats);
}

#[test]
fn chi2_rough_glass() {
    let mats: Vec<_> = rough_materials().into_iter().filter(|(n, _)| n.starts_with("glass")).collect();
    chi2_materials(&mats);
}

#[test]
fn chi2_visible_normals() {
    let cases: Vec<_> =
        ROUGHNESS.iter().flat_map(|&a| outgoing().into_iter().map(move |wo| (Ggx::new(a), wo))).collect();
    let level = stats::sidak(stats::SIGNIFICANCE, cases.len());
    for (k, (ggx, wo)) in cases.iter().enumerate() {
        let r = chi2(|s| Some(ggx.sample_wm(*wo, s.next_2d())), |wm| ggx.pdf(*wo, wm) as f64, 5000 + k as u64);
        assert!(r.passes(level), "alpha {} wo {wo}: {r:?}", ggx.alpha);
    }
}

#[test]
fn visible_normal_sampler_inverts() {
    let mut s = IndependentSampler::new(77);
    for a in ROUGHNESS {
        let ggx = Ggx::new(a);
        for wo in outgoing().into_iter().filter(|w| w.z.abs() > 0.1) {
            for _ in 0..2000 {
                let u = s.next_2d();
                let back = ggx.invert_wm(wo, ggx.sample_wm(wo, u));
                // Azimuth wraps around at 0/1; compare on the circle.
                let dx = (back.x - u.x).abs().min(1.0 - (back.x - u.x).abs());
                assert!(dx < 1e-3 && (back.y - u.y).abs() < 1e-3, "{u} -> {back} (alpha {a}, wo {wo})");
            }
        }
    }
}

/// Relative agreement of two f32 results that went through different (but equivalent) rounding:
/// `sample` reuses the sampled normal, `eval` rebuilds it from wo and wi.
fn agree(a: f32, b: f32) -> bool {
    (a - b).abs() <= 1e-3 * a.abs().max(b.abs()) + f32::MIN_POSITIVE
}

#[test]
fn sample_matches_eval_and_pdf() {
    let mut s = IndependentSampler::new(91);
    for (name, m) in rough_materials() {
        for wo in outgoing() {
            for mode in MODES {
                for _ in 0..5000 {
                    let (uc, u) = draw(&mut s);
                    let Some(b) = m.sample(wo, uc, u, mode) else { continue };
                    if b.delta {
                        // Plastic's coat; every other material here has no delta lobe.
                        assert!(name.starts_with("plastic smooth"), "{name}: delta sample");
                        continue;
                    }
                    let (f, pdf) = (m.eval(wo, b.wi, mode), m.pdf(wo, b.wi, mode).0);
                    let ok = (0..3).all(|c| agree(b.f[c], f[c])) && agree(b.pdf.0, pdf);
                    assert!(ok, "{name} wo {wo} wi {} {mode:?}: sample {:?} / eval {f} pdf {pdf}", b.wi, b);
                }
            }
        }
    }
}
