//! b refined by the chains' large steps, on the analytic targets: it converges to the analytic
//! integral, with a variance measurably below the bootstrap's alone, and the image calibrated by it
//! stays unbiased.

use crate::analytic::Analytic;
use crate::{run_chains, Bootstrap, MltSettings, Normalisation, Prior, Target};
use pathspace::stats::{sidak, z_critical_one_sided, z_critical_two_sided, SIGNIFICANCE};

/// Mean, variance, and the estimated variance of the natural log of the sample variance (delta
/// method with the sample fourth central moment: Var(s^2) ~ (m4 - s^4 (n - 3) / (n - 1)) / n).
fn moments(x: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let m4 = x.iter().map(|v| (v - mean).powi(4)).sum::<f64>() / n;
    let var_s2 = (m4 - var * var * (n - 3.0) / (n - 1.0)) / n;
    (mean, var, var_s2 / (var * var))
}

/// One render of the two targets (seed `seed`): (bootstrap b, pooled b, the image's total in units
/// of the targets' integral).
fn render(targets: &[&dyn Target], seed: u64) -> (f64, f64, f64) {
    let (w, h) = Analytic::peaks_1d(10).film_size();
    let pixels = (w * h) as u64;
    let settings =
        MltSettings { chains: 16, bootstrap: 2000, mutations_per_pixel: 24_000 / pixels, seed, ..Default::default() };
    let total = settings.total_mutations(pixels);
    let boot = Bootstrap::new(targets, &settings).unwrap();
    let result = run_chains(targets, &boot, &settings, 0..settings.chains, total, (w, h)).unwrap();
    let prior = Prior::of(&boot, &settings);
    let pooled = Normalisation::new(&prior, &result.sums).b().mean;
    let image: f64 = result.image(&prior).iter().map(|c| c.y as f64 / pixels as f64).sum();
    (boot.b.mean, pooled, image)
}

/// 150 renders with the bootstrap's b alone (seeds 0..150) and 150 others refined by their large
/// steps (seeds 150..300), so the two variances are independent. Tests (Šidák over three at
/// [`SIGNIFICANCE`]): the refined b's mean equals the analytic integral (two-sided z), its variance
/// is below the bootstrap's (one-sided z on the log of the variance ratio, each log variance's own
/// variance from its sample fourth moment), and the calibrated image's mean total equals the
/// integral (two-sided z).
#[test]
fn b_refined_by_large_steps_converges_with_less_variance_and_the_image_stays_unbiased() {
    let (peaks, half) = (Analytic::peaks_1d(10), Analytic::half_zero_1d(10));
    let targets: [&dyn Target; 2] = [&peaks, &half];
    let truth = peaks.total() + half.total();
    let alpha = sidak(SIGNIFICANCE, 3);
    let runs = 150u64;
    let boot_only: Vec<f64> = (0..runs).map(|s| render(&targets, s).0).collect();
    let refined: Vec<(f64, f64, f64)> = (runs..2 * runs).map(|s| render(&targets, s)).collect();
    let pooled: Vec<f64> = refined.iter().map(|r| r.1).collect();
    let images: Vec<f64> = refined.iter().map(|r| r.2).collect();
    let n = runs as f64;
    let (mb, vb, lb) = moments(&boot_only);
    let (mp, vp, lp) = moments(&pooled);
    let (mi, vi, _) = moments(&images);
    let z_mean = (mp - truth) / (vp / n).sqrt();
    let z_var = (vb.ln() - vp.ln()) / (lb + lp).sqrt();
    let z_image = (mi - truth) / (vi / n).sqrt();
    eprintln!(
        "b: truth {truth:.5}; bootstrap mean {mb:.5} var {vb:.3e}; pooled mean {mp:.5} var {vp:.3e} (ratio {:.2}, z {z_var:.2}); pooled z {z_mean:.2}; image mean {mi:.5}, z {z_image:.2}",
        vb / vp
    );
    let two = z_critical_two_sided(alpha);
    assert!(z_mean.abs() < two, "the pooled b misses the integral: z = {z_mean}");
    assert!(z_var > z_critical_one_sided(alpha), "the pooled b is not measurably less variable: z = {z_var}");
    assert!(z_image.abs() < two, "the image calibrated by the pooled b is biased: z = {z_image}");
}

/// Hotelling's T² of 60 multiplexed renders with Kelemen's weights for large steps against the sum
/// of the two targets' bin integrals: the chains' part (calibrated by the pooled b_d) and the large
/// steps' part (by the bootstrap's b_d they were weighted with) add up to the targets.
#[test]
fn kelemen_weights_keep_the_multiplexed_histogram_calibrated() {
    super::starts::multiplexed_histogram_is_calibrated(4700, true);
}
