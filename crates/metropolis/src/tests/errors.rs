//! No light, invalid proposals and non-reproducible targets are reported, not propagated as NaN.

use crate::analytic::{Analytic, PoisonedTarget};
use crate::{run_chains, Bootstrap, ChainSet, Evaluation, MltError, MltSettings, Target};
use pathspace::sampling::Sampler;
use std::sync::atomic::{AtomicU32, Ordering};

#[test]
fn an_all_zero_target_is_a_no_light_error() {
    let s = MltSettings { bootstrap: 500, ..Default::default() };
    let err = Bootstrap::new(&[Analytic::zero(2, 4)], &s).unwrap_err();
    assert_eq!(err, MltError::NoLight { states: 500, invalid: 0 });
    assert!(err.to_string().contains("no light"));
}

#[test]
fn invalid_proposals_are_counted_and_never_splatted() {
    // NaN wherever the first number lies in [0.6, 0.8), over the peak at 0.7: bins 6 and 7 of 10.
    let target = PoisonedTarget { inner: Analytic::peaks_1d(10), lo: 0.6, hi: 0.8 };
    let s = MltSettings { chains: 8, bootstrap: 2000, seed: 3, ..Default::default() };
    let targets = [&target];
    let boot = Bootstrap::new(&targets, &s).unwrap();
    assert!(boot.invalid > 0);
    assert!(boot.b.mean.is_finite());
    let r = run_chains(&targets, &boot, &s, 0..8, 40_000, (10, 1)).unwrap();
    let stats = r.total_stats();
    assert!(stats.invalid > 0, "{stats:?}");
    assert_eq!(r.sums.dropped(), 0);
    let sums = r.sums.sums();
    assert_eq!((sums[6].y, sums[7].y), (0.0, 0.0));
    assert!(sums.iter().all(|v| v.y.is_finite()));
    // Every mutation still splats total luminance one (invalid proposals leave it to the current
    // state), within f32 rounding of the weights.
    let total: f64 = sums.iter().map(|v| v.y).sum();
    assert!((total - 40_000.0).abs() < 40_000.0 * 4.0 * f32::EPSILON as f64);
    assert!(r.image(&crate::Prior::of(&boot, &s)).iter().all(|c| c.is_finite()));
}

/// A target whose value changes on every call: not a function of its numbers.
struct Drifting(AtomicU32);

impl Target for Drifting {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        let x = sampler.next_1d();
        let k = self.0.fetch_add(1, Ordering::Relaxed);
        Evaluation { f: x + 1.0 + k as f32, ..Evaluation::default() }
    }
}

#[test]
fn a_non_reproducible_target_fails_the_bootstrap_check() {
    let s = MltSettings { chains: 2, bootstrap: 50, ..Default::default() };
    let targets = [Drifting(AtomicU32::new(0))];
    let boot = Bootstrap::new(&targets, &s).unwrap();
    let err = ChainSet::start(&targets, &boot, &s, 0..2).unwrap_err();
    assert!(matches!(err, MltError::BootstrapMismatch { .. }), "{err}");
    assert!(matches!(ChainSet::start(&targets, &boot, &s, 1..3), Err(MltError::ChainRange { .. })));
}

#[test]
fn a_chain_whose_start_is_the_only_lit_state_stays_finite_and_calibrated() {
    use crate::analytic::{Factor, Term};
    // Light only on x in [0.5, 0.5 + 1e-5), bin 5 of 10: a bootstrap of 20,000 finds it about 0.2
    // times, so some seed finds it exactly once and every chain starts from that one state.
    let target = Analytic {
        dims: 1,
        bins: 10,
        terms: vec![Term { weight: 1.0, x: Factor::interval(0.5, 0.5 + 1e-5), y: Factor::ONE }],
    };
    let targets = [&target];
    let (boot, s) = (0..200u64)
        .find_map(|seed| {
            let s = MltSettings { chains: 4, bootstrap: 20_000, seed, ..Default::default() };
            let b = Bootstrap::new(&targets, &s).ok()?;
            let lit = (0..b.samples).filter(|&i| b.value(i, 0) > 0.0).count();
            (lit == 1).then_some((b, s))
        })
        .expect("some seed's bootstrap finds the lit interval exactly once");
    // b is that one state's share: f / N.
    assert!((boot.b.mean * 20_000.0 - 1.0).abs() < 1e-12, "{}", boot.b.mean);
    let mutations = 20_000;
    let r = run_chains(&targets, &boot, &s, 0..4, mutations, (10, 1)).unwrap();
    let image = r.image(&crate::Prior::of(&boot, &s));
    assert!(image.iter().all(|c| c.is_finite()));
    // All light stays in the lit bin, and the image integrates to b (mean over 10 bins = b, the
    // bootstrap pooled with the large steps, which all missed the lit interval or found it).
    assert!(image.iter().enumerate().all(|(i, c)| i == 5 || c.y == 0.0), "{image:?}");
    let mean = image.iter().map(|c| c.y as f64).sum::<f64>() / 10.0;
    let b = crate::Normalisation::new(&crate::Prior::of(&boot, &s), &r.sums).b().mean;
    assert!((mean - b).abs() < 1e-6 * b, "{mean} vs b {b}");
    // With sigma 0.01 against a support of 1e-5, almost every proposal falls off it and is rejected.
    let st = r.total_stats();
    assert!(st.accepted() < st.proposed() / 10, "{st:?}");
}
