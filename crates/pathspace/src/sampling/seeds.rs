//! The seed of every generator in Caustic, derived from (render seed, domain, index) by one function,
//! [`derive_seed`]. Domains keep generators apart whose indices coincide: pixel `p`'s sample `k`, the
//! Metropolis direct pass's sample of the same pixel, bootstrap state `i`, chain `i`'s decisions and
//! its mutations, and the offset of the chains' starts all draw different numbers. Nothing seeds itself from the clock or from entropy, so
//! the same render seed gives the same image at any thread count and under any split into shards.

/// Where a generator's numbers are used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeedDomain {
    /// The primary sample of Metropolis bootstrap state `i * targets + d`.
    Bootstrap = 1,
    /// A Metropolis chain's decisions: large or small steps, acceptance.
    ChainDecisions = 2,
    /// A Metropolis chain's primary-sample mutations after its start state was rebuilt.
    ChainMutations = 3,
    /// One sample of one pixel in the path tracer's and BDPT's pixel passes; index [`pixel_index`].
    PixelSample = 4,
    /// One sample of one pixel in the Metropolis direct pass; index [`pixel_index`].
    DirectPass = 5,
    /// A benchmark's reference render, kept apart from the render it is compared with; index 0.
    Reference = 6,
    /// The one offset of the systematic resampling of Metropolis chain starts; index 0.
    ChainStarts = 7,
    /// The primary sample of energy-redistribution seed `j * targets + d`.
    ErptSeed = 8,
    /// An energy-redistribution seed's chains: their number, decisions and mutations; index as
    /// [`SeedDomain::ErptSeed`].
    ErptChain = 9,
}

/// SplitMix64 finaliser: a bijection of u64 that scatters neighbouring inputs.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of generator `index` of `domain` under the render seed `seed`.
#[inline]
pub fn derive_seed(seed: u64, domain: SeedDomain, index: u64) -> u64 {
    mix64(mix64(mix64(seed) ^ (domain as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15)) ^ index)
}

/// The index of pixel `pixel`'s sample `sample` in a per-pixel domain: distinct for every pair,
/// since images have fewer than 2^32 pixels and a pixel fewer than 2^32 samples.
#[inline]
pub fn pixel_index(pixel: u64, sample: u32) -> u64 {
    debug_assert!(pixel < 1 << 32, "pixel index {pixel} out of range");
    (pixel << 32) | sample as u64
}

/// The seed of pixel `pixel`'s sample `sample` in `domain` ([`SeedDomain::PixelSample`] or
/// [`SeedDomain::DirectPass`]).
#[inline]
pub fn pixel_seed(seed: u64, domain: SeedDomain, pixel: u64, sample: u32) -> u64 {
    derive_seed(seed, domain, pixel_index(pixel, sample))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn domains_and_indices_give_distinct_seeds() {
        let mut seen = std::collections::HashSet::new();
        let domains = [
            SeedDomain::Bootstrap,
            SeedDomain::ChainDecisions,
            SeedDomain::ChainMutations,
            SeedDomain::PixelSample,
            SeedDomain::DirectPass,
            SeedDomain::Reference,
            SeedDomain::ChainStarts,
            SeedDomain::ErptSeed,
            SeedDomain::ErptChain,
        ];
        for d in domains {
            for i in 0..1000 {
                assert!(seen.insert(derive_seed(7, d, i)), "{d:?} {i} repeats a seed");
            }
        }
        assert_ne!(pixel_index(1, 0), pixel_index(0, 1));
        assert_eq!(pixel_index(3, 5), (3 << 32) | 5);
    }
}
