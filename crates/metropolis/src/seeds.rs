//! The crate's generators: every seed comes from [`pathspace::sampling::derive_seed`] (one function,
//! one set of domains for pixels, the direct pass, the bootstrap and the chains); this module only
//! turns a derived seed into a PCG32 generator.

use pathspace::sampling::mix64;
use rand_pcg::Pcg32;

/// A PCG32 generator fully determined by `key`.
#[inline]
pub(crate) fn pcg(key: u64) -> Pcg32 {
    Pcg32::new(key, mix64(key ^ 0x5851_f42d_4c95_7f2d) | 1)
}
