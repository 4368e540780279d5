//! Energy redistribution path tracing (Cline, Talbot and Egbert 2005) as a Metropolis estimator:
//! an image whose error is bounded by its seeds, with no global normalisation.
//!
//! Seed j of target d is a fresh primary sample ([`SeedDomain::ErptSeed`], index j · D + d for D
//! targets) evaluated once: c_j = f, its density in primary sample space being 1. N seeds per target
//! with weights c_j / N represent the measure c(x) dx in expectation, and a Metropolis chain of small
//! steps only (Kelemen's perturbation, accepted with min(1, c*/c)) preserves that measure, so a
//! chain started at a seed and run for L steps keeps representing it. Seed j starts
//! m_j = floor(λ_j + ξ) chains, λ_j = c_j / e, capped at `erpt_max_chains` (then m_j is the cap);
//! every step of each deposits c_j / (N L E[m_j]) · F(y) / c(y) at its state's splats
//! (expected-value splatting between proposal and current state). The expected deposit of a seed is
//! its own energy F(x_j) / N whatever e and the cap, so the image is unbiased; e (the deposit
//! quantum, `b / (D · erpt_chains_per_seed)` from the bootstrap, which is independent of the seeds)
//! only decides how the work is spread. A rare bright state carries one seed's worth of light
//! however long its chains stay on it.
//!
//! - [`params`]: the quantum, chain length and cap, and the seeds a mutation budget buys;
//! - [`worker`]: one seed and its chains, single-threaded, splatting through a callback;
//! - [`pass`]: seed ranges over rayon into exact [`SplatSums`], the state a session keeps
//!   ([`ErptState`]) and its calibration (pixels / N times the sums).
//!
//! The sums are exact fixed point and each seed's numbers depend only on (seed, j, d), so the image
//! depends only on the number of seeds processed: the same at any thread count and under any split
//! of the seed range into rounds, resumed runs or shards.
//!
//! [`SeedDomain::ErptSeed`]: pathspace::sampling::SeedDomain::ErptSeed

pub mod params;
pub mod pass;
pub mod worker;

pub use params::ErptParams;
pub use pass::{erpt_image, run_seeds, ErptState};
pub use worker::{run_seed, ErptStats};

use crate::splat_sums::SplatSums;
