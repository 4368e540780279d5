//! Small and large steps on one primary-sample coordinate.
//!
//! - Large step (probability `large_step_prob`, default 0.3): the coordinate is redrawn uniformly.
//! - Small step (sigma default 0.01): the coordinate moves by a Gaussian of standard deviation
//!   sigma and wraps into [0, 1). n small steps in a row are one Gaussian of sigma sqrt(n), which is
//!   how [`PrimarySample`](crate::PrimarySample) applies the steps a coordinate missed lazily.
//!
//! The Gaussian is Box–Muller on two 53-bit uniforms of the caller's PCG32; coordinates are kept in
//! f64 so a long random walk does not lose precision.

use rand::RngCore;
use rand_pcg::Pcg32;

/// A uniform number in [0, 1) with 53 random bits.
#[inline]
pub fn uniform_f64(rng: &mut Pcg32) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal number (Box–Muller, cosine branch).
#[inline]
pub fn gaussian(rng: &mut Pcg32) -> f64 {
    // 1 - u lies in (0, 1], so the logarithm is finite.
    let r = (-2.0 * (1.0 - uniform_f64(rng)).ln()).sqrt();
    r * (std::f64::consts::TAU * uniform_f64(rng)).cos()
}

/// `x` wrapped into [0, 1); the result is strictly below 1 even when `x` is a tiny negative number
/// (whose wrapped value rounds to 1).
#[inline]
pub fn wrap_unit(x: f64) -> f64 {
    let w = x - x.floor();
    if w >= 1.0 {
        0.0
    } else {
        w
    }
}

/// `n` small steps of standard deviation `sigma` applied to `x` at once.
#[inline]
pub fn small_step(x: f64, sigma: f64, n: u64, rng: &mut Pcg32) -> f64 {
    if n == 0 {
        return x;
    }
    wrap_unit(x + sigma * (n as f64).sqrt() * gaussian(rng))
}
