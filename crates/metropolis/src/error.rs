//! Errors of the Metropolis stage.

use thiserror::Error;

/// Why chains could not be started or run.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum MltError {
    /// Every bootstrap state carried zero (or invalid) contribution: the scene has no light the
    /// targets can reach, and the normalisation b would be 0.
    #[error("no light: all {states} bootstrap states have zero contribution ({invalid} invalid), so b = 0")]
    NoLight {
        /// Bootstrap states evaluated (samples x targets).
        states: u64,
        /// How many of them were invalid (f NaN, infinite or negative).
        invalid: u64,
    },
    /// Re-evaluating a bootstrap state from its seed did not reproduce its contribution: the target
    /// is not a deterministic function of the numbers it reads (a bug).
    #[error(
        "bootstrap state {sample} of target {target} is not reproducible: f was {expected}, \
         re-evaluation gave {found}"
    )]
    BootstrapMismatch {
        /// Bootstrap sample index i.
        sample: usize,
        /// Target index d.
        target: usize,
        /// f recorded by the bootstrap.
        expected: f32,
        /// f of the rebuilt state.
        found: f32,
    },
    /// Settings out of range.
    #[error("invalid Metropolis settings: {0}")]
    InvalidSettings(String),
    /// The number of targets differs from the bootstrap's, or is zero.
    #[error("expected {expected} targets, got {found}")]
    TargetCount {
        /// Targets the bootstrap was run with.
        expected: usize,
        /// Targets given.
        found: usize,
    },
    /// A chain index at or beyond the number of chains.
    #[error("chain range {start}..{end} exceeds the {chains} chains")]
    ChainRange {
        /// Start of the requested range.
        start: usize,
        /// End of the requested range.
        end: usize,
        /// Chains in the settings.
        chains: usize,
    },
    /// A resumed state does not fit the render resuming it (another bootstrap, other chain groups,
    /// another image size, or chains past the schedule asked for).
    #[error("{0}")]
    StateMismatch(String),
}
