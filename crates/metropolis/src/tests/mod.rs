//! The crate's statistical and determinism tests, on the analytic targets.
//!
//! Significance: each test function rejects with probability at most
//! [`SIGNIFICANCE`](pathspace::stats::SIGNIFICANCE) = 1e-3 when the code is correct (Šidák-corrected
//! when one function runs several tests); thresholds come from the test statistics' distributions,
//! never from observed values.

mod bootstrap_sizes;
mod determinism;
mod erpt;
mod errors;
mod histogram;
mod lazy;
mod manifold;
mod manifold_counters;
mod normalisation;
mod selective;
mod selective_bdpt;
mod session;
mod starts;
mod stats;
