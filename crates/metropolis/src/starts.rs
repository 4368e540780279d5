//! Chain starts by systematic (stratified) resampling of the bootstrap, and how many chains share one.
//!
//! The n chains of a render (every shard) take the bootstrap states at the points (k + u) / n of the
//! cumulative weights (k the chain index; the bootstrap orders its states target by target), with
//! one offset u in [0, 1) from [`SeedDomain::ChainStarts`]: every shard computes the same starts from
//! the seed alone. A state, or a target, of weight w out of W gets floor(n w / W) or ceil(n w / W)
//! chains, never the many more (or none) that independent draws give by chance. Chains on the same start still diverge: each
//! has its own decision and mutation streams, keyed by its index.

use pathspace::sampling::{derive_seed, SeedDomain};

/// The offset u in [0, 1) of the systematic resampling under render seed `seed`.
pub fn offset(seed: u64) -> f64 {
    (derive_seed(seed, SeedDomain::ChainStarts, 0) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Inclusive prefix sums of `weights` (all finite and non-negative), in f64.
pub fn cumulative(weights: &[f64]) -> Vec<f64> {
    let mut sum = 0.0;
    weights
        .iter()
        .map(|&w| {
            sum += w;
            sum
        })
        .collect()
}

/// The index chosen for chain `k` of `n` with offset `u` from the inclusive prefix sums
/// `cumulative` (whose last entry, the total, is positive): the first index whose prefix sum
/// exceeds (k + u) / n of the total, so always one of positive weight.
pub fn systematic(cumulative: &[f64], n: usize, u: f64, k: usize) -> usize {
    let total = cumulative.last().copied().unwrap_or(0.0);
    let t = (k as f64 + u) / n.max(1) as f64 * total;
    let i = cumulative.partition_point(|&c| c <= t);
    if i < cumulative.len() {
        return i;
    }
    // t rounded up to the total: the last state of positive weight.
    let last = cumulative.iter().rposition(|&c| c < total).map_or(0, |j| j + 1);
    last.min(cumulative.len().saturating_sub(1))
}

/// How the chains of a render share their start states.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StartSharing {
    /// Chains counted.
    pub chains: usize,
    /// Distinct start states among them.
    pub distinct: usize,
    /// The largest number of chains on one start state.
    pub largest: usize,
    /// Per target: (chains, distinct starts, largest number on one start).
    pub per_target: Vec<(usize, usize, usize)>,
}

impl StartSharing {
    /// The sharing of the starts `(sample, target)` of chains 0, 1, ..., over `targets` targets.
    pub fn of(starts: impl IntoIterator<Item = (usize, usize)>, targets: usize) -> Self {
        let mut count = std::collections::BTreeMap::<(usize, usize), usize>::new();
        for s in starts {
            *count.entry(s).or_default() += 1;
        }
        let mut per_target = vec![(0, 0, 0); targets];
        for (&(_, d), &c) in &count {
            let t = &mut per_target[d];
            *t = (t.0 + c, t.1 + 1, t.2.max(c));
        }
        Self {
            chains: count.values().sum(),
            distinct: count.len(),
            largest: count.values().copied().max().unwrap_or(0),
            per_target,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_state_gets_floor_or_ceil_of_its_share_of_the_chains() {
        let weights: Vec<f64> = (0..500u32)
            .map(|i| match i % 7 {
                0 => 0.0,
                1 => 1000.0,
                _ => (mix(i) % 1000) as f64 / 37.0,
            })
            .collect();
        let c = cumulative(&weights);
        let total = *c.last().unwrap();
        for (n, u) in [(1000usize, 0.0), (1000, 0.999_999), (337, 0.25), (5000, 0.6180)] {
            let mut counts = vec![0usize; weights.len()];
            for k in 0..n {
                counts[systematic(&c, n, u, k)] += 1;
            }
            for (i, (&w, &got)) in weights.iter().zip(&counts).enumerate() {
                let share = n as f64 * w / total;
                assert!(
                    got == share.floor() as usize || got == share.ceil() as usize,
                    "state {i}: {got} chains for a share of {share} (n {n}, u {u})"
                );
            }
            assert_eq!(counts.iter().sum::<usize>(), n);
        }
    }

    #[test]
    fn the_offset_is_in_the_unit_interval_and_the_end_never_picks_a_zero_weight() {
        for seed in 0..100 {
            let u = offset(seed);
            assert!((0.0..1.0).contains(&u));
        }
        let c = cumulative(&[0.0, 2.0, 0.0, 0.0]);
        assert_eq!(systematic(&c, 1, 1.0, 0), 1);
        assert_eq!(systematic(&c, 3, 0.0, 0), 1);
    }

    #[test]
    fn sharing_counts_distinct_starts_and_the_largest_group() {
        let s = StartSharing::of([(3, 0), (3, 0), (3, 0), (4, 1), (5, 1), (5, 1)], 2);
        assert_eq!((s.chains, s.distinct, s.largest), (6, 3, 3));
        assert_eq!(s.per_target, vec![(3, 1, 3), (3, 2, 2)]);
    }

    fn mix(i: u32) -> u64 {
        pathspace::sampling::mix64(i as u64)
    }
}
