//! Primary-sample-space Metropolis light transport (Kelemen et al. 2002), with pbrt-v4's multiplexed
//! bootstrap and expected-value splatting.
//!
//! A chain's state is a vector of uniform numbers in [0, 1) ([`PrimarySample`]) that a [`Target`]
//! reads through pathspace's [`Sampler`](pathspace::sampling::Sampler) trait and turns into splats and
//! a scalar contribution f. The crate knows nothing about rendering beyond splats:
//!
//! 1. [`Bootstrap::new`] evaluates N fresh states per target and estimates the normalisation b (the
//!    integral of f over primary sample space, summed over targets) with its standard error.
//! 2. [`ChainSet::start`] starts each chain from a bootstrap state taken in proportion to f by
//!    systematic resampling ([`starts`]), rebuilt from its seed and checked against the bootstrap
//!    value.
//! 3. [`ChainSet::run`] runs a round of mutations on every chain in parallel and returns exact,
//!    order-independent splat sums per target with each target's large-step tally
//!    ([`ChainsResult`], [`TargetSums`]); [`Normalisation`] pools the bootstrap with the large steps
//!    into each target's b_d and turns the sums into pixels.
//!
//! [`render`] is the one module that knows pathspace's evaluators: it adapts them into targets (one
//! per depth for the multiplexed chains) and runs whole renders ([`render::Session`]: bootstrap,
//! chain groups, rounds, the direct pass, diagnostics, resumable state); the image is
//! [`render::calibrate()`] of the chains' sums plus the direct pass.
//!
//! Every random number derives from [`MltSettings::seed`] and a chain or bootstrap index, so results
//! are bit-identical at any thread count and under any split of the chains into shards.

pub mod analytic;
mod bootstrap;
pub mod bootstrap_sizes;
mod chain;
pub mod direct;
pub mod erpt;
mod error;
mod mutation;
pub mod normalisation;
mod primary_sample;
pub mod profile;
pub mod render;
mod run;
mod seeds;
mod settings;
mod splat_sums;
pub mod starts;
mod target;
pub mod target_sums;

pub use bootstrap::{Bootstrap, Estimate, Spread};
pub use chain::{replay, Chain, ChainState, ChainStats};
pub use direct::{
    direct_spp_for, DirectPass, DirectState, SpecularHits, CHAIN_MIN_DEPTH, CHAIN_PATHS, DIRECT_HITS, DIRECT_PATHS,
    PT_CHAIN_PATHS,
};
pub use error::MltError;
pub use mutation::{gaussian, small_step, uniform_f64, wrap_unit};
pub use normalisation::{Normalisation, Prior, TargetNormalisation, TargetPrior};
pub use primary_sample::{Coordinate, PrimarySample, SampleSnapshot, SampleState, STREAMS};
pub use render::{render_targets, MltTarget, RenderTarget};
pub use run::{
    calibration_scale, chains_per_target, lost_share, mutations_for_chain, run_chains, start_sharing, ChainSet,
    ChainsResult, RoundCounts,
};
pub use settings::{Estimator, ManifoldPass, MltSettings};
pub use splat_sums::{FixedSums, SplatSums, FRAC_BITS};
pub use target::{Evaluation, Target};
pub use target_sums::{LargeSteps, TargetLayer, TargetSums};

#[cfg(test)]
mod tests;
