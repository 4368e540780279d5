//! Bootstrap sizes chosen by an independent pilot ([`crate::bootstrap_sizes`]): each target's b_d
//! stays unbiased although its sample count depends on the pilot, the chains' starts follow b_d,
//! and the result is the same at any thread count.

use crate::analytic::{Analytic, Factor, Term};
use crate::{chains_per_target, Bootstrap, MltSettings};
use pathspace::stats::{sidak, z_critical_two_sided, SIGNIFICANCE};

/// f = 1 + 400 on [0, 1/400): integral 2, half of it in a region a 200-sample pilot hits with
/// probability 1 - (399/400)^200 ~ 0.39.
fn rare() -> Analytic {
    let one = Factor::ONE;
    let bright = Term { weight: 400.0, x: Factor::interval(0.0, 1.0 / 400.0), y: one };
    Analytic { dims: 1, bins: 1, terms: vec![Term { weight: 1.0, x: one, y: one }, bright] }
}

/// f = 1: integral 1, never concentrated.
fn flat() -> Analytic {
    let one = Factor::ONE;
    Analytic { dims: 1, bins: 1, terms: vec![Term { weight: 1.0, x: one, y: one }] }
}

/// 200 pilot samples per target, 200 bootstrap samples, at most 8 x 200: a pilot that hits the
/// bright region k >= 1 times (largest f 401 against a pilot b of 2 + 2k) asks for 4010 / (1 + k)
/// samples of the rare target (the cap of 1600 for k = 1); one that misses it leaves 200.
fn settings(seed: u64) -> MltSettings {
    MltSettings {
        chains: 50,
        bootstrap: 200,
        bootstrap_pilot: 200,
        bootstrap_max_share: 0.05,
        bootstrap_cap: 8.0,
        seed,
        ..Default::default()
    }
}

/// 2000 independent seeds: the rare target's b_d and b each have the analytic mean (two-sided z,
/// Šidák over two at [`SIGNIFICANCE`], the variance measured over the seeds), the pilot grew the rare
/// target in about 39% of them (so the test sees the dependence of N_d on the pilot), and the flat target keeps N.
/// Letting the pilot's samples into b (keying the pilot under the render's own seed, so its
/// samples are the bootstrap's first) fails it: a pilot that missed the bright region leaves 200
/// samples that miss it too, b_d is then 1 against 2.
#[test]
fn b_with_pilot_chosen_sizes_has_the_analytic_mean() {
    let targets = [flat(), rare()];
    let (runs, mut grown) = (2000u64, 0u64);
    let (mut rare_b, mut total_b) = (Vec::new(), Vec::new());
    for seed in 0..runs {
        let boot = Bootstrap::new(&targets, &settings(seed)).unwrap();
        assert_eq!(boot.counts[0], 200, "the flat target keeps N");
        assert!((200..=1600).contains(&boot.counts[1]), "sizes {:?}", boot.counts);
        grown += (boot.counts[1] > 200) as u64;
        assert!(boot.sizes.is_some());
        rare_b.push(boot.per_target[1].mean);
        total_b.push(boot.b.mean);
    }
    let n = runs as f64;
    let z = |x: &[f64], truth: f64| {
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, var, (mean - truth) / (var / n).sqrt())
    };
    let (mr, vr, zr) = z(&rare_b, 2.0);
    let (mt, vt, zt) = z(&total_b, 3.0);
    eprintln!(
        "grown {grown} of {runs}; rare b_d mean {mr:.4} var {vr:.3e} z {zr:.2}; b mean {mt:.4} var {vt:.3e} z {zt:.2}"
    );
    let share = grown as f64 / n;
    assert!((0.3..0.5).contains(&share), "the pilot grew the rare target in {share} of the runs, not about 0.39");
    let limit = z_critical_two_sided(sidak(SIGNIFICANCE, 2));
    assert!(zr.abs() < limit, "the rare target's b_d misses its integral: z = {zr}");
    assert!(zt.abs() < limit, "b misses the integral: z = {zt}");
}

/// With unequal sizes the chains still split in proportion to b_d (floor or ceil of n b_d / b),
/// every start is a state of its target, and the whole bootstrap is the same at 1 and 2 threads.
#[test]
fn unequal_sizes_start_chains_by_b_d_and_do_not_depend_on_threads() {
    let targets = [flat(), rare()];
    let seed = (0..100).find(|&s| Bootstrap::new(&targets, &settings(s)).unwrap().counts[1] > 200).unwrap();
    let s = settings(seed);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| Bootstrap::new(&targets, &s).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert_eq!((one.b.mean.to_bits(), &one.counts), (two.b.mean.to_bits(), &two.counts));
    let starts: Vec<_> = (0..s.chains).map(|k| one.start(s.chains, k)).collect();
    assert_eq!(starts, (0..s.chains).map(|k| two.start(s.chains, k)).collect::<Vec<_>>());
    for &(i, d) in &starts {
        assert!(i < one.counts[d] && one.value(i, d) > 0.0);
        one.rebuild(&targets, &s, i, d).unwrap();
    }
    let counts = chains_per_target(&one, &s);
    for (d, &c) in counts.iter().enumerate() {
        let owed = s.chains as f64 * one.per_target[d].mean / one.b.mean;
        assert!(c == owed.floor() as usize || c == owed.ceil() as usize, "target {d}: {c} chains, owed {owed}");
    }
}
