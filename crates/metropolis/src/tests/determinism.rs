//! The same seed gives bit-identical results at any thread count, under any split of the chains
//! into shards, and in rounds; a chain's state is reproducible from its index alone.

use crate::analytic::Analytic;
use crate::{mutations_for_chain, replay, run_chains, Bootstrap, ChainSet, ChainsResult, MltSettings};

fn settings() -> MltSettings {
    MltSettings { chains: 10, bootstrap: 3000, seed: 42, ..Default::default() }
}

fn targets() -> Vec<Analytic> {
    vec![Analytic::peaks_2d(8), Analytic::step_1d(8)]
}

const TOTAL: u64 = 10 * 3000 + 7;

fn render(threads: usize) -> (Bootstrap, ChainsResult) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let (t, s) = (targets(), settings());
        let boot = Bootstrap::new(&t, &s).unwrap();
        let r = run_chains(&t, &boot, &s, 0..s.chains, TOTAL, (8, 8)).unwrap();
        (boot, r)
    })
}

#[test]
fn identical_at_one_and_two_threads() {
    let (b1, r1) = render(1);
    let (b2, r2) = render(2);
    assert_eq!(b1.b.mean.to_bits(), b2.b.mean.to_bits());
    assert_eq!(b1.b.std_error.to_bits(), b2.b.std_error.to_bits());
    assert_eq!(r1, r2);
    assert_eq!(r1.mutations, TOTAL);
    let f1 = r1.film();
    let f2 = r2.film();
    assert_eq!(f1.splat_sums(), f2.splat_sums());
    assert_eq!(f1.splat_sums(), r1.sums.sums().as_slice());
    assert!(r1.sums.sums().iter().any(|s| s.x > 0.0));
}

#[test]
fn shards_merged_in_order_equal_one_call() {
    let (t, s) = (targets(), settings());
    let boot = Bootstrap::new(&t, &s).unwrap();
    let whole = run_chains(&t, &boot, &s, 0..10, TOTAL, (8, 8)).unwrap();
    for k in [0, 3, 9] {
        let mut merged = run_chains(&t, &boot, &s, 0..k, TOTAL, (8, 8)).unwrap();
        merged.merge(&run_chains(&t, &boot, &s, k..10, TOTAL, (8, 8)).unwrap());
        assert_eq!(merged, whole, "split at {k}");
        assert_eq!(merged.film().splat_sums(), whole.film().splat_sums());
    }
}

#[test]
fn rounds_equal_one_run_and_replay_reproduces_every_chain() {
    let (t, s) = (targets(), settings());
    let boot = Bootstrap::new(&t, &s).unwrap();
    // Round totals that are multiples of the chain count run the same mutations as one call.
    let rounds = [1000u64, 20_000, 9000];
    let total: u64 = rounds.iter().sum();
    let whole = run_chains(&t, &boot, &s, 0..10, total, (8, 8)).unwrap();
    let mut set = ChainSet::start(&t, &boot, &s, 0..10).unwrap();
    let mut merged = ChainsResult::new(8, 8);
    for r in rounds {
        merged.merge(&set.run(&t, &s, r, 8, 8));
    }
    assert_eq!(merged.sums, whole.sums);
    assert_eq!(merged.total_stats(), whole.total_stats());
    for chain in set.chains() {
        let steps: u64 = rounds.iter().map(|&r| mutations_for_chain(r, s.chains, chain.index())).sum();
        assert_eq!(chain.steps(), steps);
        let again = replay(&t, &boot, &s, chain.index(), steps).unwrap();
        assert_eq!(again.sample(), chain.sample());
        assert_eq!(again.current(), chain.current());
        assert_eq!(again.stats, chain.stats);
        assert_eq!(again.start_state(), chain.start_state());
    }
}

#[test]
fn mutation_counts_split_exactly() {
    for (total, chains) in [(0u64, 3usize), (7, 3), (1_000_003, 1000), (5, 10)] {
        let sum: u64 = (0..chains).map(|i| mutations_for_chain(total, chains, i)).sum();
        assert_eq!(sum, total);
    }
}

#[test]
fn chains_restored_from_their_states_continue_bit_for_bit() {
    let (t, s) = (targets(), settings());
    let boot = Bootstrap::new(&t, &s).unwrap();
    let mut straight = ChainSet::start(&t, &boot, &s, 0..s.chains).unwrap();
    let mut first = straight.run(&t, &s, 4000, 8, 8);
    first.merge(&straight.run(&t, &s, 6007, 8, 8));

    let mut cut = ChainSet::start(&t, &boot, &s, 0..s.chains).unwrap();
    let mut resumed = cut.run(&t, &s, 4000, 8, 8);
    let states: Vec<crate::ChainState> = cut.chains().iter().map(|c| c.state()).collect();
    let chains: Vec<crate::Chain> = states.into_iter().map(|st| crate::Chain::from_state(st).unwrap()).collect();
    for (a, b) in chains.iter().zip(cut.chains()) {
        assert_eq!(a.state(), b.state());
        assert_eq!(a.sample(), b.sample());
    }
    let mut restored = ChainSet::from_chains(&boot, &s, 0..s.chains, chains).unwrap();
    // The second round as per-chain counts: the same mutations as `run(6007)`.
    resumed.merge(&restored.run_counts(&t, &s, |i| mutations_for_chain(6007, s.chains, i), 8, 8));
    assert_eq!(resumed.sums, first.sums);
    assert_eq!(resumed.mutations, first.mutations);
    for (a, b) in restored.chains().iter().zip(straight.chains()) {
        assert_eq!(a.state(), b.state());
    }
    // Chains out of order, or fewer than the range, are refused.
    let mut wrong: Vec<crate::Chain> = straight.chains().to_vec();
    wrong.swap(0, 1);
    assert!(ChainSet::from_chains(&boot, &s, 0..s.chains, wrong).is_err());
    assert!(ChainSet::from_chains(&boot, &s, 0..s.chains, straight.chains()[1..].to_vec()).is_err());
}
