//! Chain starts by systematic resampling: chains that share a start diverge, every shard takes the
//! same starts, and a multiplexed render started this way is still calibrated to the targets.

use super::stats::hotelling;
use crate::analytic::Analytic;
use crate::{run_chains, start_sharing, Bootstrap, Chain, ChainSet, MltSettings};
use pathspace::stats::SIGNIFICANCE;

#[test]
fn chains_sharing_a_start_diverge() {
    let target = Analytic::peaks_2d(5);
    let targets = [&target];
    // Few bootstrap states for many chains: most starts are shared.
    let settings = MltSettings { chains: 64, bootstrap: 8, seed: 3, ..Default::default() };
    let boot = Bootstrap::new(&targets, &settings).unwrap();
    let sharing = start_sharing(&boot, &settings);
    assert!(sharing.largest > 1 && sharing.distinct < settings.chains, "{sharing:?}");
    let set = ChainSet::start(&targets, &boot, &settings, 0..settings.chains).unwrap();
    let chains = set.chains();
    let (a, b) = (0..chains.len())
        .flat_map(|i| (i + 1..chains.len()).map(move |j| (i, j)))
        .find(|&(i, j)| chains[i].start_state() == chains[j].start_state())
        .expect("two chains on one start");
    let (mut x, mut y) = (chains[a].clone(), chains[b].clone());
    assert_eq!(x.current().f.to_bits(), y.current().f.to_bits(), "a shared start is one state");
    let mut differ = 0;
    for _ in 0..50 {
        x.step(&target, &settings, &mut |_, _| {});
        y.step(&target, &settings, &mut |_, _| {});
        differ += usize::from(x.sample().snapshot() != y.sample().snapshot());
    }
    // Independent streams: after a few steps the two chains are never in the same state again.
    assert!(differ >= 45, "chains {a} and {b} on one start moved apart in only {differ} of 50 steps");
}

#[test]
fn every_shard_takes_the_starts_of_the_single_run() {
    let target = Analytic::peaks_1d(8);
    let targets = [&target];
    let settings = MltSettings { chains: 40, bootstrap: 100, seed: 9, ..Default::default() };
    let boot = Bootstrap::new(&targets, &settings).unwrap();
    let all = ChainSet::start(&targets, &boot, &settings, 0..40).unwrap();
    let shard = ChainSet::start(&targets, &boot, &settings, 13..29).unwrap();
    for c in shard.chains() {
        assert_eq!(c.start_state(), all.chains()[c.index()].start_state());
        assert_eq!(c.start_state(), Chain::start_of(&boot, &settings, c.index()));
    }
}

#[test]
fn each_target_gets_floor_or_ceil_of_its_share_of_the_chains() {
    let targets = [Analytic::peaks_1d(8), Analytic::step_1d(8), Analytic::half_zero_1d(8), Analytic::peaks_2d(4)];
    for (chains, seed) in [(10usize, 1u64), (37, 2), (1000, 3)] {
        let settings = MltSettings { chains, bootstrap: 500, seed, ..Default::default() };
        let boot = Bootstrap::new(&targets, &settings).unwrap();
        let counts = crate::chains_per_target(&boot, &settings);
        for (d, (&c, e)) in counts.iter().zip(&boot.per_target).enumerate() {
            let share = chains as f64 * e.mean / boot.b.mean;
            assert!((c as f64 - share).abs() < 1.0 + 1e-9, "target {d}: {c} chains for a share of {share}");
        }
    }
}

/// Hotelling's T² of a multiplexed render (two targets on one film, each calibrated by its own
/// b_d through the target weights) against the sum of the targets' bin integrals. The targets carry
/// similar shares of b, so each always has chains (a target owed less than one chain is the next
/// test's).
#[test]
fn a_multiplexed_render_with_systematic_starts_is_calibrated() {
    multiplexed_histogram_is_calibrated(700, false);
}

/// Hotelling's T² of 60 multiplexed renders (seeds from `seed0`, with Kelemen's weights when
/// `kelemen`) of the peaks and half-zero targets against the sum of their bin integrals.
pub(super) fn multiplexed_histogram_is_calibrated(seed0: u64, kelemen: bool) {
    let (peaks, half) = (Analytic::peaks_1d(10), Analytic::half_zero_1d(10));
    let targets = [&peaks, &half];
    let expected: Vec<f64> = peaks.bin_integrals().iter().zip(half.bin_integrals()).map(|(a, b)| a + b).collect();
    let (w, h) = peaks.film_size();
    let pixels = (w * h) as u64;
    let hist: Vec<Vec<f64>> = (0..60u64)
        .map(|g| {
            let settings = MltSettings {
                chains: 24,
                bootstrap: 2000,
                mutations_per_pixel: 24_000 / pixels,
                seed: seed0 + g,
                kelemen_weights: kelemen,
                ..Default::default()
            };
            let total = settings.total_mutations(pixels);
            let boot = Bootstrap::new(&targets, &settings).unwrap();
            let result = run_chains(&targets, &boot, &settings, 0..settings.chains, total, (w, h)).unwrap();
            assert!(result.sums.layers().values().all(|l| l.large_sums.is_some() == kelemen));
            result.image(&crate::Prior::of(&boot, &settings)).iter().map(|c| c.y as f64 / pixels as f64).collect()
        })
        .collect();
    let (t2, p) = hotelling(&hist, &expected);
    eprintln!(
        "multiplexed (Kelemen's weights {kelemen}): {} bins, 60 renders, T² = {t2:.2}, p = {p:.4}",
        expected.len()
    );
    assert!(p >= SIGNIFICANCE, "calibrated histogram differs from the targets: T² = {t2}, p = {p}");
}

/// A target scaled by a constant: a depth that carries little of b.
struct Scaled<T>(T, f32);

impl<T: crate::Target> crate::Target for Scaled<T> {
    fn evaluate(&self, sampler: &mut dyn pathspace::sampling::Sampler) -> crate::Evaluation {
        let mut e = self.0.evaluate(sampler);
        e.f *= self.1;
        e.splats.iter_mut().for_each(|(_, v)| *v *= self.1);
        e
    }
}

/// A target owed less than one chain gets one with probability n x its share; its light must still
/// be in the image in expectation over renders (weight 1 when it has its chain), not only when it
/// drew one. z-test of the mean total over renders against the analytic total.
#[test]
fn a_target_owed_less_than_one_chain_keeps_its_light_in_expectation() {
    let (peaks, half) = (Analytic::peaks_1d(10), Analytic::half_zero_1d(10));
    let rare = Scaled(&half, 0.02);
    let targets: [&dyn crate::Target; 2] = [&peaks, &rare];
    let truth = peaks.total() + 0.02 * half.total();
    let (w, h) = peaks.film_size();
    let pixels = (w * h) as u64;
    let totals: Vec<f64> = (0..200u64)
        .map(|g| {
            let settings = MltSettings {
                chains: 10,
                bootstrap: 2000,
                mutations_per_pixel: 4000 / pixels,
                seed: 9000 + g,
                ..Default::default()
            };
            let total = settings.total_mutations(pixels);
            let boot = Bootstrap::new(&targets, &settings).unwrap();
            let share = boot.per_target[1].mean / boot.b.mean * settings.chains as f64;
            assert!(share < 1.0, "the rare target is owed {share} chains");
            let result = run_chains(&targets, &boot, &settings, 0..settings.chains, total, (w, h)).unwrap();
            result.image(&crate::Prior::of(&boot, &settings)).iter().map(|c| c.y as f64 / pixels as f64).sum()
        })
        .collect();
    let n = totals.len() as f64;
    let mean = totals.iter().sum::<f64>() / n;
    let var = totals.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let z = (mean - truth) / (var / n).sqrt();
    let limit = pathspace::stats::z_critical_two_sided(SIGNIFICANCE);
    eprintln!("rare target: mean total {mean:.5} against {truth:.5}, z = {z:.2} (limit {limit:.2})");
    assert!(z.abs() < limit, "mean total {mean} against {truth}: z = {z}");
}
