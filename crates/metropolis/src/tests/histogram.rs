//! The chains' calibrated histograms match the analytic targets, and b matches their integrals.

use super::stats::hotelling;
use crate::analytic::Analytic;
use crate::{run_chains, Bootstrap, MltSettings};
use pathspace::stats::{sidak, z_critical_two_sided, SIGNIFICANCE};

/// Runs `groups` independent renders (bootstrap and chains, seeds `seed + g`) of `target` and
/// returns each one's calibrated histogram, in units of the target's integral per bin.
fn calibrated_histograms(target: &Analytic, groups: usize, seed: u64) -> Vec<Vec<f64>> {
    let (w, h) = target.film_size();
    let pixels = (w * h) as u64;
    (0..groups)
        .map(|g| {
            let settings = MltSettings {
                chains: 16,
                bootstrap: 4000,
                mutations_per_pixel: 24_000 / pixels,
                seed: seed + g as u64,
                ..Default::default()
            };
            let targets = [target];
            let total = settings.total_mutations(pixels);
            let boot = Bootstrap::new(&targets, &settings).unwrap();
            let result = run_chains(&targets, &boot, &settings, 0..settings.chains, total, (w, h)).unwrap();
            assert_eq!(result.mutations, total);
            // Pixel value = b * pixels / N * sums = pixels * (integral over the pixel), so divide
            // by the pixel count to compare with the bin integrals.
            result.image(&crate::Prior::of(&boot, &settings)).iter().map(|c| c.y as f64 / pixels as f64).collect()
        })
        .collect()
}

/// Hotelling's T² (the chi-square test over bins, with the bins' covariance estimated from
/// independent renders) of the calibrated histogram against the bin integrals. Bins where the
/// target vanishes must stay exactly empty; they are left out of the test.
fn check_histogram(name: &str, target: &Analytic, groups: usize, seed: u64, alpha: f64) {
    let expected = target.bin_integrals();
    let hist = calibrated_histograms(target, groups, seed);
    let live: Vec<usize> = (0..expected.len()).filter(|&j| expected[j] > 0.0).collect();
    for v in &hist {
        for (j, &e) in expected.iter().enumerate() {
            if e == 0.0 {
                assert_eq!(v[j], 0.0, "{name}: bin {j} where the target is zero received splats");
            }
        }
    }
    let observed: Vec<Vec<f64>> = hist.iter().map(|v| live.iter().map(|&j| v[j]).collect()).collect();
    let exp: Vec<f64> = live.iter().map(|&j| expected[j]).collect();
    let (t2, p) = hotelling(&observed, &exp);
    eprintln!("{name}: {} bins, {groups} renders, T² = {t2:.2}, p = {p:.4}", live.len());
    assert!(p >= alpha, "{name}: calibrated histogram differs from the target: T² = {t2}, p = {p}");
}

#[test]
fn one_dimensional_histograms_match_the_targets() {
    let alpha = sidak(SIGNIFICANCE, 3);
    check_histogram("peaks", &Analytic::peaks_1d(12), 60, 100, alpha);
    check_histogram("step", &Analytic::step_1d(12), 60, 200, alpha);
    check_histogram("half zero", &Analytic::half_zero_1d(12), 60, 300, alpha);
}

#[test]
fn two_dimensional_histogram_matches_the_target() {
    check_histogram("2D peaks", &Analytic::peaks_2d(6), 100, 400, SIGNIFICANCE);
}

#[test]
fn b_and_per_target_b_match_the_integrals() {
    let targets = [Analytic::peaks_1d(8), Analytic::step_1d(8), Analytic::half_zero_1d(8), Analytic::peaks_2d(4)];
    let settings = MltSettings { bootstrap: 200_000, seed: 11, ..Default::default() };
    let boot = Bootstrap::new(&targets, &settings).unwrap();
    // Five two-sided z-tests: each target's b_d, and b.
    let z = z_critical_two_sided(sidak(SIGNIFICANCE, targets.len() + 1));
    for (d, t) in targets.iter().enumerate() {
        let e = boot.per_target[d];
        assert!((e.mean - t.total()).abs() < z * e.std_error, "target {d}: {e:?} vs {}", t.total());
    }
    let exact: f64 = targets.iter().map(Analytic::total).sum();
    assert!((boot.b.mean - exact).abs() < z * boot.b.std_error, "b = {:?} vs {exact}", boot.b);
    assert_eq!(boot.invalid, 0);
}

#[test]
fn each_mutation_splats_total_luminance_one() {
    // Expected-value splatting: a / f* + (1 - a) / f times f-valued splats is 1 per mutation.
    let target = Analytic::peaks_2d(5);
    let settings = MltSettings { chains: 4, bootstrap: 1000, seed: 5, ..Default::default() };
    let targets = [&target];
    let boot = Bootstrap::new(&targets, &settings).unwrap();
    let result = run_chains(&targets, &boot, &settings, 0..4, 20_000, (5, 5)).unwrap();
    let total: f64 = result.sums.sums().iter().map(|s| s.y).sum();
    // Each weight and product is rounded twice in f32: at most 4 ulp of error per mutation.
    assert!((total - 20_000.0).abs() < 20_000.0 * 4.0 * f32::EPSILON as f64, "{total}");
}
