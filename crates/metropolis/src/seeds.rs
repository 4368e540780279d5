//! Seeds of every generator in the crate, derived from (global seed, domain, index) by the SplitMix64
//! finaliser. Domains keep the bootstrap's, a chain's decisions' and a chain's mutations' generators
//! apart even when their indices coincide.

use rand_pcg::Pcg32;

/// Generator domains.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Domain {
    /// The primary sample of bootstrap state `i * targets + d`.
    Bootstrap = 1,
    /// A chain's decisions: its start state, large or small steps, acceptance.
    ChainDecisions = 2,
    /// A chain's primary-sample mutations after its start state was rebuilt.
    ChainMutations = 3,
}

/// SplitMix64 finaliser: a bijection of u64 that scatters neighbouring inputs.
#[inline]
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The 64-bit key of generator `index` of `domain` under `seed`.
#[inline]
pub(crate) fn key(seed: u64, domain: Domain, index: u64) -> u64 {
    mix64(mix64(mix64(seed) ^ (domain as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)) ^ index)
}

/// A PCG32 generator fully determined by `key`.
#[inline]
pub(crate) fn pcg(key: u64) -> Pcg32 {
    Pcg32::new(key, mix64(key ^ 0x5851_f42d_4c95_7f2d) | 1)
}
