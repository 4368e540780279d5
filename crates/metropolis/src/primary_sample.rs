//! The primary sample: a lazily extended vector of uniform numbers that a target reads through
//! pathspace's [`Sampler`] trait, mutated by small and large steps, with exact backup and restore.
//!
//! Layout: the k-th number of stream s sits at index `s + 3 k`, so a change in the number of values
//! one stream consumes does not shift the others. Each evaluation starts every stream at k = 0
//! ([`PrimarySample::start_iteration`]); [`Sampler::start_stream`] switches stream and continues it
//! where it left off in this evaluation (the semantics of pathspace's independent sampler).
//!
//! Laziness (pbrt-v4's scheme): a coordinate remembers the iteration at which it was last modified.
//! When read in a small-step iteration it first catches up: if a large step was accepted since, it
//! is redrawn uniformly as of that step, then it gets one Gaussian of sigma sqrt(n) for the n
//! iterations it missed (including this one). In a large-step iteration it is redrawn. Rejected
//! iterations do not count: [`PrimarySample::reject`] restores the iteration counter and the exact
//! prior value of every coordinate touched, and drops the coordinates created.
//!
//! All randomness comes from a PCG32 owned by the sample; its key is given at construction (the
//! crate derives it from (seed, bootstrap or chain index)), never from entropy.

use crate::mutation::{small_step, uniform_f64};
use crate::seeds::pcg;
use pathspace::sampling::{Sampler, Stream};
use rand_pcg::Pcg32;
use serde::{Deserialize, Serialize};

/// Number of interleaved streams.
pub const STREAMS: usize = 3;

/// Largest f32 below one.
const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// One coordinate of the primary sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coordinate {
    /// The value as of iteration `modified`, in [0, 1).
    pub value: f64,
    /// Iteration at which `value` was last set; -1 for a coordinate never drawn.
    pub modified: i64,
}

/// Everything that defines the state of a primary sample apart from its generator.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SampleState {
    /// The coordinates, by index `stream + 3 k`.
    pub coords: Vec<Coordinate>,
    /// Number of accepted iterations, plus one while an iteration is in progress.
    pub iteration: i64,
    /// Iteration of the last accepted large step (0 before any).
    pub last_large_step: i64,
}

/// A primary sample between iterations, as plain data (for checkpoints): [`PrimarySample::snapshot`]
/// and [`PrimarySample::from_snapshot`] round-trip it exactly. Between iterations nothing is backed
/// up and the vector's length is its length when the next iteration starts, so these fields are all.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SampleSnapshot {
    /// Coordinates and counters.
    pub state: SampleState,
    /// Standard deviation of a small step.
    pub sigma: f64,
    /// Whether the last iteration was a large step.
    pub large: bool,
    /// The mutation generator.
    pub rng: Pcg32,
    /// Stream read last.
    pub stream: usize,
    /// Numbers read from each stream in the last iteration.
    pub counters: [usize; STREAMS],
}

/// The lazily mutated primary-sample vector of one chain (or one bootstrap state).
#[derive(Clone, Debug, PartialEq)]
pub struct PrimarySample {
    state: SampleState,
    sigma: f64,
    large: bool,
    rng: Pcg32,
    stream: usize,
    counters: [usize; STREAMS],
    /// Coordinates touched in this iteration that existed before it, with their prior values.
    backup: Vec<(usize, Coordinate)>,
    /// Length of the vector when the iteration started.
    len_before: usize,
}

impl PrimarySample {
    /// An empty sample whose generator is keyed by `key`; small steps have standard deviation
    /// `sigma`. Its first iteration should be a large step.
    pub fn new(key: u64, sigma: f64) -> Self {
        Self {
            state: SampleState::default(),
            sigma,
            large: true,
            rng: pcg(key),
            stream: 0,
            counters: [0; STREAMS],
            backup: Vec::new(),
            len_before: 0,
        }
    }

    /// Replaces the generator (a chain rebuilt from a bootstrap state continues with its own).
    pub fn reseed(&mut self, key: u64) {
        self.rng = pcg(key);
    }

    /// The sample as plain data; call it between iterations (after [`accept`](Self::accept) or
    /// [`reject`](Self::reject)), where nothing is backed up.
    pub fn snapshot(&self) -> SampleSnapshot {
        debug_assert!(self.backup.is_empty() && self.len_before == self.state.coords.len(), "mid-iteration");
        SampleSnapshot {
            state: self.state.clone(),
            sigma: self.sigma,
            large: self.large,
            rng: self.rng.clone(),
            stream: self.stream,
            counters: self.counters,
        }
    }

    /// The sample a [`snapshot`](Self::snapshot) was taken of; None when the stream is out of range.
    pub fn from_snapshot(s: SampleSnapshot) -> Option<Self> {
        (s.stream < STREAMS).then(|| Self {
            len_before: s.state.coords.len(),
            state: s.state,
            sigma: s.sigma,
            large: s.large,
            rng: s.rng,
            stream: s.stream,
            counters: s.counters,
            backup: Vec::new(),
        })
    }

    /// Starts a proposal: a large step (every coordinate redrawn) or a small one.
    pub fn start_iteration(&mut self, large: bool) {
        self.state.iteration += 1;
        self.large = large;
        self.stream = 0;
        self.counters = [0; STREAMS];
        self.backup.clear();
        self.len_before = self.state.coords.len();
    }

    /// Keeps the proposal.
    pub fn accept(&mut self) {
        if self.large {
            self.state.last_large_step = self.state.iteration;
        }
        self.backup.clear();
        self.len_before = self.state.coords.len();
    }

    /// Discards the proposal: the state becomes bit-exactly what it was before
    /// [`start_iteration`](Self::start_iteration) (the generator moves on).
    pub fn reject(&mut self) {
        for &(i, c) in self.backup.iter().rev() {
            self.state.coords[i] = c;
        }
        self.state.coords.truncate(self.len_before);
        self.backup.clear();
        self.state.iteration -= 1;
    }

    /// The state (coordinates and counters).
    pub fn state(&self) -> &SampleState {
        &self.state
    }

    /// True when the iteration in progress is a large step.
    pub fn is_large_step(&self) -> bool {
        self.large
    }

    /// The value of coordinate `index` in this iteration, mutating it first if needed.
    pub fn coordinate(&mut self, index: usize) -> f64 {
        let iteration = self.state.iteration;
        if index >= self.state.coords.len() {
            self.state.coords.resize(index + 1, Coordinate { value: 0.0, modified: -1 });
        }
        let c = self.state.coords[index];
        if c.modified == iteration {
            return c.value;
        }
        if index < self.len_before {
            self.backup.push((index, c));
        }
        let value = if self.large {
            uniform_f64(&mut self.rng)
        } else {
            let last_large = self.state.last_large_step;
            let (base, since) =
                if c.modified < last_large { (uniform_f64(&mut self.rng), last_large) } else { (c.value, c.modified) };
            small_step(base, self.sigma, (iteration - since) as u64, &mut self.rng)
        };
        self.state.coords[index] = Coordinate { value, modified: iteration };
        value
    }
}

impl Sampler for PrimarySample {
    fn start_stream(&mut self, stream: Stream) {
        self.stream = stream as usize;
    }

    fn next_1d(&mut self) -> f32 {
        let k = self.counters[self.stream];
        self.counters[self.stream] += 1;
        let v = self.coordinate(self.stream + STREAMS * k);
        (v as f32).min(ONE_MINUS_EPSILON)
    }
}
