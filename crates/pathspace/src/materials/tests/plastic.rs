//! Plastic's energy: a white base conserves energy exactly (smooth coat) or to the accuracy of the
//! coat's table (rough coat), the smooth model's albedo agrees with an independent random walk
//! through the layer, and the rough model's sampled albedo with a cubature of its `eval`.

use super::sampling::bin_integrals;
use super::*;
use crate::stats::{self, Running};

/// Directional albedo ∫ f |cos| dwi (delta lobes included) of `m` by its own sampling, per channel.
fn sampled_albedo(m: &Material, wo: Vec3, n: usize, seed: u64) -> [Running; 3] {
    let mut s = IndependentSampler::new(seed);
    let mut acc = [Running::default(); 3];
    for _ in 0..n {
        let (uc, u) = draw(&mut s);
        let w = m.sample(wo, uc, u, TransportMode::Radiance).map_or(Vec3::ZERO, |b| b.f * b.wi.z.abs() / b.pdf.0);
        for c in 0..3 {
            acc[c].push(w[c] as f64);
        }
    }
    acc
}

/// The layer simulated photon by photon, without the model's closed form: reflected by the coat with
/// probability F(cos θo); else, until absorbed or out, scattered by the base (probability `albedo`)
/// into a cosine-distributed direction and reflected back by the coat from inside with its Fresnel
/// probability at that angle. The fraction that leaves.
fn random_walk(albedo: f32, eta: f32, cos_o: f32, n: usize, seed: u64) -> Running {
    let mut s = IndependentSampler::new(seed);
    let mut acc = Running::default();
    for _ in 0..n {
        let mut out = s.next_1d() < fresnel_dielectric(cos_o, eta);
        while !out {
            if s.next_1d() >= albedo {
                break;
            }
            let cos_in = s.next_1d().sqrt();
            out = s.next_1d() >= fresnel_dielectric(-cos_in, eta);
        }
        acc.push(if out { 1.0 } else { 0.0 });
    }
    acc
}

fn above() -> Vec<Vec3> {
    outgoing().into_iter().filter(|w| w.z > 0.0).collect()
}

#[test]
fn smooth_plastic_agrees_with_a_random_walk_through_the_layer() {
    let albedo = Vec3::new(0.3, 0.7, 1.0);
    let etas = [1.5f32, 1.8];
    let cases = etas.len() * above().len() * 3;
    let zc = stats::z_critical_two_sided(stats::sidak(stats::SIGNIFICANCE, cases));
    for (i, eta) in etas.into_iter().enumerate() {
        let m = Material::Plastic(Plastic::new(albedo, eta, true));
        for (j, wo) in above().into_iter().enumerate() {
            let seed = (10 * i + j) as u64;
            let model = sampled_albedo(&m, wo, 200_000, seed);
            for c in 0..3 {
                let walk = random_walk(albedo[c], eta, wo.z, 200_000, 100 + 3 * seed + c as u64);
                let se = (model[c].std_error().powi(2) + walk.std_error().powi(2)).sqrt();
                let z = (model[c].mean() - walk.mean()) / se;
                assert!(
                    z.abs() <= zc,
                    "eta {eta} wo {wo} a {}: model {} walk {} z {z}",
                    albedo[c],
                    model[c].mean(),
                    walk.mean()
                );
            }
        }
    }
}

#[test]
fn white_smooth_plastic_conserves_energy() {
    let m = Material::Plastic(Plastic::new(Vec3::ONE, 1.5, true));
    let zc = stats::z_critical_two_sided(stats::sidak(stats::SIGNIFICANCE, above().len()));
    for (k, wo) in above().into_iter().enumerate() {
        let r = &sampled_albedo(&m, wo, 100_000, 40 + k as u64)[0];
        let z = (r.mean() - 1.0) / r.std_error().max(1e-12);
        assert!(z.abs() <= zc || (r.mean() - 1.0).abs() < 1e-6, "wo {wo}: {} (z {z})", r.mean());
    }
}

/// The coat's tabulated reflectance E against an adaptive cubature of the coat lobe.
#[test]
fn rough_coat_table_matches_a_cubature() {
    for kind in [MicrofacetKind::Ggx, MicrofacetKind::Beckmann] {
        for a in ROUGHNESS {
            let mf = Microfacet::of(kind, a);
            let p = RoughPlastic::new(mf, Vec3::ZERO, 1.5, true);
            for wo in above() {
                let m = Material::RoughPlastic(p);
                let e = bin_integrals(|wi| (m.eval(wo, wi, TransportMode::Radiance)[0] * wi.z.max(0.0)) as f64, 8);
                let e: f64 = e.iter().sum();
                let t = p.e(wo.z) as f64;
                // Within 2e-3 everywhere tested: the cubature (8 × 8 cells per bin) itself is good to a
                // few 1e-4 at 89.99° (where 4 × 4 cells still missed 2e-3), the table's linear
                // interpolation between 32 cosines adds as much.
                assert!((t - e).abs() < 2e-3, "{kind:?} a {a} wo {wo}: table {t} cubature {e}");
            }
        }
    }
}

#[test]
fn rough_plastic_energy_against_cubature() {
    let albedo = Vec3::new(0.3, 0.7, 1.0);
    let mats: Vec<_> = [MicrofacetKind::Ggx, MicrofacetKind::Beckmann]
        .into_iter()
        .flat_map(|k| ROUGHNESS.map(move |a| (k, a)))
        .collect();
    let cases = mats.len() * above().len() * 3;
    let zc = stats::z_critical_two_sided(stats::sidak(stats::SIGNIFICANCE, cases));
    for (i, (kind, a)) in mats.into_iter().enumerate() {
        let m = rough_plastic(kind, a, albedo);
        for (j, wo) in above().into_iter().enumerate() {
            let sampled = sampled_albedo(&m, wo, 50_000, (100 * i + j) as u64);
            for c in 0..3 {
                let f = |wi: Vec3| (m.eval(wo, wi, TransportMode::Radiance)[c] * wi.z.max(0.0)) as f64;
                let cub: f64 = bin_integrals(f, 8).iter().sum();
                let r = &sampled[c];
                let z = (r.mean() - cub) / r.std_error();
                assert!(z.abs() <= zc, "{kind:?} a {a} wo {wo} ch {c}: sampled {} cubature {cub} z {z}", r.mean());
                // A white base: everything the coat does not reflect comes back out, up to the table.
                if albedo[c] == 1.0 {
                    assert!(cub <= 1.0 + 2e-3 && cub > 1.0 - 2e-3, "{kind:?} a {a} wo {wo}: white albedo {cub}");
                }
            }
        }
    }
}
