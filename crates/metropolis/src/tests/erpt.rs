//! Energy redistribution on the analytic targets: calibrated histograms (no global b), a planted
//! bright state that stays one seed's worth of light, and images independent of threads and of how
//! the seeds are split.

use super::stats::hotelling;
use crate::analytic::{Analytic, Factor, Term};
use crate::erpt::{ErptParams, ErptState};
use crate::{Estimator, MltSettings};
use pathspace::stats::{sidak, z_critical_two_sided, Running, SIGNIFICANCE};

fn settings(seed: u64, chain_length: u32, max_chains: u32) -> MltSettings {
    MltSettings {
        seed,
        estimator: Estimator::Erpt,
        erpt_chain_length: chain_length,
        erpt_max_chains: max_chains,
        erpt_chains_per_seed: 1.0,
        ..MltSettings::default()
    }
}

/// `seeds` seeds of one render of `target` (the deposit quantum from its exact integral, a pilot
/// independent of the seeds), as the state after them.
fn render(target: &Analytic, s: &MltSettings, seeds: u64) -> ErptState {
    let (w, h) = target.film_size();
    let mut state = ErptState::new(ErptParams::new(s, 1, target.total()), 0, (w, h));
    state.advance_to(&[target], seeds);
    state
}

/// The state's calibrated histogram in units of the target's integral per bin.
fn histogram(state: &ErptState) -> Vec<f64> {
    let image = state.image();
    image.iter().map(|c| c.y as f64 / image.len() as f64).collect()
}

/// Hotelling's T² of `runs` independent renders' histograms against the bin integrals; bins where
/// the target vanishes must stay exactly empty.
fn check(name: &str, target: &Analytic, runs: u64, seed: u64, alpha: f64) {
    let expected = target.bin_integrals();
    let live: Vec<usize> = (0..expected.len()).filter(|&j| expected[j] > 0.0).collect();
    let hists: Vec<Vec<f64>> =
        (0..runs).map(|k| histogram(&render(target, &settings(seed + k, 30, 8), 1500))).collect();
    for h in &hists {
        for (j, &e) in expected.iter().enumerate() {
            assert!(e > 0.0 || h[j] == 0.0, "{name}: bin {j}, where the target is zero, received deposits");
        }
    }
    let observed: Vec<Vec<f64>> = hists.iter().map(|h| live.iter().map(|&j| h[j]).collect()).collect();
    let exp: Vec<f64> = live.iter().map(|&j| expected[j]).collect();
    let (t2, p) = hotelling(&observed, &exp);
    eprintln!("erpt {name}: {} bins, {runs} renders, T² = {t2:.2}, p = {p:.4}", live.len());
    assert!(p >= alpha, "erpt {name}: histogram differs from the target: T² = {t2}, p = {p}");
}

#[test]
fn erpt_histograms_match_the_analytic_targets() {
    let alpha = sidak(SIGNIFICANCE, 4);
    check("peaks", &Analytic::peaks_1d(12), 60, 1000, alpha);
    check("step", &Analytic::step_1d(12), 60, 2000, alpha);
    check("half zero", &Analytic::half_zero_1d(12), 60, 3000, alpha);
    check("2D peaks", &Analytic::peaks_2d(6), 100, 4000, alpha);
}

/// A floor of 1 with a planted spike 1e5 times as bright on [0.4, 0.4 + 1e-5) (integral 1).
fn spiked() -> Analytic {
    let one = Factor::ONE;
    let terms =
        vec![Term { weight: 1.0, x: one, y: one }, Term { weight: 1e5, x: Factor::interval(0.4, 0.4 + 1e-5), y: one }];
    Analytic { dims: 1, bins: 10, terms }
}

#[test]
fn a_planted_bright_state_stays_one_seeds_worth_of_light() {
    let target = spiked();
    let expected = target.bin_integrals();
    let (runs, seeds, cap) = (200u64, 20_000u64, 8u32);
    let mut per_bin = vec![Running::default(); expected.len()];
    let mut floor = Vec::new();
    for k in 0..runs {
        let state = render(&target, &settings(50_000 + k, 20, cap), seeds);
        let h = histogram(&state);
        // Bounded by its seeds: a capped seed (only spike seeds are: a floor seed expects 0.91
        // chains) deposits exactly its own c = 1e5 + 1, every other lit seed one quantum e at most.
        let e = state.params.quantum;
        let (capped, lit) = (state.stats.capped as f64, state.stats.lit as f64);
        let bound = (capped * (1e5 + 1.0) + (lit - capped) * e) / seeds as f64;
        let total: f64 = h.iter().sum();
        assert!(total <= bound * (1.0 + 1e-4), "run {k}: total {total} exceeds its seeds' energy {bound}");
        for (r, v) in per_bin.iter_mut().zip(&h) {
            r.push(*v);
        }
        floor.push(h.iter().enumerate().filter(|&(j, _)| j != 4).map(|(_, v)| *v).collect::<Vec<f64>>());
    }
    // The floor bins stay calibrated whatever the spike does.
    let floor_exp: Vec<f64> = expected.iter().enumerate().filter(|&(j, _)| j != 4).map(|(_, v)| *v).collect();
    let (t2, p) = hotelling(&floor, &floor_exp);
    let alpha = sidak(SIGNIFICANCE, 2);
    eprintln!("planted spike: floor bins T² = {t2:.2}, p = {p:.4}");
    assert!(p >= alpha, "floor bins miscalibrated by the spike: T² = {t2}, p = {p}");
    // The spike's bin, pooled over every run, matches its integral (1.1) within the runs' spread.
    let s = &per_bin[4];
    let z = (s.mean() - expected[4]) / s.std_error();
    eprintln!("planted spike: bin 4 {:.4} +- {:.4} vs {:.4}, z = {z:.2}", s.mean(), s.std_error(), expected[4]);
    assert!(z.abs() < z_critical_two_sided(alpha), "spike bin miscalibrated: z = {z}");
}

#[test]
fn erpt_is_independent_of_threads_and_of_how_the_seeds_are_split() {
    let target = Analytic::peaks_2d(5);
    let s = settings(7, 40, 4);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| render(&target, &s, 700))
    };
    let one = run(1);
    assert!(one == run(2), "the seeds differ at 1 and 2 threads");
    // Two rounds, the first one through a serialised checkpoint.
    let first = render(&target, &s, 300);
    let bytes = postcard::to_allocvec(&first).unwrap();
    let mut resumed: ErptState = postcard::from_bytes(&bytes).unwrap();
    resumed.advance_to(&[&target], 700);
    assert!(one == resumed, "two rounds through a checkpoint differ from one");
    assert!(one.stats.chains > 0 && one.image().iter().any(|p| p.y > 0.0));
}
