//! The bootstrap: the normalisation b and the chains' start states.
//!
//! Target d gets N_d samples: `settings.bootstrap` (N) for every target, or per target as an
//! independent pilot chose them ([`crate::bootstrap_sizes`]). Sample i < N_d of target d (D targets)
//! is a fresh [`PrimarySample`] keyed by (seed, i * D + d) (pbrt-v4's indexing), evaluated once with
//! a large step. Then
//!
//! - b_d = mean over i of f(i, d), with its standard error (invalid f counted and taken as 0);
//! - b = sum over d of b_d: the integral of f over primary sample space summed over targets. With
//!   equal sizes its standard error comes from the per-i sums over d (independent across i); with
//!   unequal ones the targets' standard errors add in quadrature (their samples are independent);
//! - per target, the sum, sum of squares and largest of the f ([`Spread`]): the effective sample
//!   size and the largest sample's share of b_d, which say how far b_d rests on a few samples;
//! - start states are taken from all (i, d) in proportion to f(i, d) / N_d (each state's part of
//!   b) by systematic resampling ([`crate::starts`]), and rebuilt exactly from their key:
//!   [`Bootstrap::rebuild`] re-evaluates the state and fails with
//!   [`MltError::BootstrapMismatch`] unless it reproduces f bit for bit.
//!
//! The states are evaluated in parallel, but every sum is formed in index order afterwards, so the
//! result does not depend on the thread count. If every f is zero the scene carries no light and
//! [`Bootstrap::new`] returns [`MltError::NoLight`].

use crate::bootstrap_sizes::{bootstrap_sizes, BootstrapSizes};
use crate::error::MltError;
use crate::primary_sample::PrimarySample;
use crate::settings::MltSettings;
use crate::starts;
use crate::target::{Evaluation, Target};
use pathspace::integrators::manifold::ManifoldCounters;
use pathspace::sampling::{derive_seed, SeedDomain};
use pathspace::stats::Running;
use rayon::prelude::*;

/// Bootstrap states evaluated per parallel task.
const CHUNK: usize = 64;

/// A Monte Carlo estimate with its standard error.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Estimate {
    /// The estimate.
    pub mean: f64,
    /// Its standard error.
    pub std_error: f64,
}

/// How one target's bootstrap samples spread: what its b_d rests on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spread {
    /// Sum of the samples' f.
    pub sum: f64,
    /// Sum of their squares.
    pub sum_sq: f64,
    /// The largest f.
    pub max: f64,
}

impl Spread {
    fn push(&mut self, f: f64) {
        self.sum += f;
        self.sum_sq += f * f;
        self.max = self.max.max(f);
    }

    /// Effective sample size (sum f)^2 / sum f^2 (0 without light).
    pub fn effective_samples(&self) -> f64 {
        if self.sum_sq > 0.0 {
            self.sum * self.sum / self.sum_sq
        } else {
            0.0
        }
    }

    /// The largest sample's share of the sum (0 without light).
    pub fn largest_share(&self) -> f64 {
        if self.sum > 0.0 {
            self.max / self.sum
        } else {
            0.0
        }
    }
}

/// The outcome of the bootstrap.
#[derive(Clone, Debug)]
pub struct Bootstrap {
    /// Global seed it was run with.
    pub seed: u64,
    /// The settings' samples per target (N): every target's when no pilot chose sizes.
    pub samples: usize,
    /// Samples of each target (N_d).
    pub counts: Vec<usize>,
    /// The pilot that chose the sizes, if one ran.
    pub sizes: Option<BootstrapSizes>,
    /// Number of targets (D).
    pub targets: usize,
    /// The normalisation b = sum of the per-target means, with its standard error.
    pub b: Estimate,
    /// b_d for each target.
    pub per_target: Vec<Estimate>,
    /// How each target's samples spread.
    pub spread: Vec<Spread>,
    /// Invalid states (f NaN, infinite or negative), counted as 0.
    pub invalid: u64,
    /// What specular manifold sampling did in the states' evaluations (zero for a bootstrap made
    /// [`from_values`](Self::from_values)).
    pub manifold: ManifoldCounters,
    /// f of the states target by target (state (i, d) at `offsets[d] + i`; 0 for invalid states).
    values: Vec<f32>,
    /// Where each target's states begin in `values`, and their total at the end.
    offsets: Vec<usize>,
    /// Inclusive prefix sums of the states' weights f N / N_d in the order of `values`, for the
    /// systematic resampling of starts: each target's states are one interval, so a target gets
    /// floor or ceil of its share of the chains as well as each state.
    cumulative: Vec<f64>,
}

impl Bootstrap {
    /// Runs the bootstrap: `settings.bootstrap` samples per target, or per target as the pilot of
    /// `settings.bootstrap_pilot` samples chooses ([`crate::bootstrap_sizes`]).
    pub fn new<T: Target>(targets: &[T], settings: &MltSettings) -> Result<Self, MltError> {
        settings.validate()?;
        if targets.is_empty() {
            return Err(MltError::TargetCount { expected: 1, found: 0 });
        }
        let (counts, sizes) = bootstrap_sizes(targets, settings)?;
        let offsets = offsets(&counts);
        let d = targets.len();
        let total = offsets[d];
        // In chunks, each with its own counters: per-state counters would cost more memory than
        // the values themselves.
        let chunks: Vec<(Vec<f32>, ManifoldCounters)> = (0..total.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut m = ManifoldCounters::default();
                let f = (c * CHUNK..((c + 1) * CHUNK).min(total))
                    .map(|position| {
                        let t = offsets.partition_point(|&o| o <= position) - 1;
                        let index = (position - offsets[t]) * d + t;
                        let mut e = evaluate_state(targets, settings.seed, index);
                        m += e.take_manifold();
                        e.f
                    })
                    .collect();
                (f, m)
            })
            .collect();
        let mut manifold = ManifoldCounters::default();
        let mut raw = Vec::with_capacity(total);
        for (f, m) in chunks {
            raw.extend(f);
            manifold += m;
        }
        let mut boot = Self::from_parts(raw, counts, settings.bootstrap, settings.seed)?;
        boot.sizes = sizes;
        boot.manifold = manifold;
        Ok(boot)
    }

    /// The bootstrap of `n` samples of `d` targets whose f (state i * D + d at i * D + d, as
    /// evaluated from their keys under `seed`, invalid ones included) are `raw`: what
    /// [`new`](Self::new) computes after evaluating them, for a pass that evaluated them itself (the
    /// selective base pass).
    pub fn from_values(raw: Vec<f32>, n: usize, d: usize, seed: u64) -> Result<Self, MltError> {
        if d == 0 {
            return Err(MltError::TargetCount { expected: 1, found: 0 });
        }
        if raw.len() != n * d {
            return Err(MltError::InvalidSettings(format!(
                "{} bootstrap values for {n} samples of {d} targets",
                raw.len()
            )));
        }
        Self::from_parts(by_target(&raw, d), vec![n; d], n, seed)
    }

    /// The bootstrap whose f are `raw`, target by target (`counts[d]` states of target d, in
    /// sample order), with `n` the settings' samples per target.
    fn from_parts(raw: Vec<f32>, counts: Vec<usize>, n: usize, seed: u64) -> Result<Self, MltError> {
        let d = counts.len();
        let offsets = offsets(&counts);
        let invalid = raw.iter().filter(|&&f| !(f.is_finite() && f >= 0.0)).count() as u64;
        let values: Vec<f32> = raw.iter().map(|&f| if f.is_finite() && f >= 0.0 { f } else { 0.0 }).collect();
        if values.iter().all(|&f| f == 0.0) {
            return Err(MltError::NoLight { states: values.len() as u64, invalid });
        }
        let mut per = vec![Running::default(); d];
        let mut spread = vec![Spread::default(); d];
        for t in 0..d {
            for &f in &values[offsets[t]..offsets[t + 1]] {
                per[t].push(f as f64);
                spread[t].push(f as f64);
            }
        }
        let per_target: Vec<Estimate> =
            per.iter().map(|r| Estimate { mean: r.mean(), std_error: r.std_error() }).collect();
        let b = if counts.iter().all(|&c| c == counts[0]) {
            // Equal sizes: per-i sums over the targets, in sample order.
            let mut total = Running::default();
            for i in 0..counts[0] {
                total.push((0..d).map(|t| values[offsets[t] + i] as f64).sum());
            }
            Estimate { mean: total.mean(), std_error: total.std_error() }
        } else {
            let mean = per_target.iter().map(|e| e.mean).sum();
            Estimate { mean, std_error: per_target.iter().map(|e| e.std_error.powi(2)).sum::<f64>().sqrt() }
        };
        let weights: Vec<f64> = (0..d)
            .flat_map(|t| {
                let w = n as f64 / counts[t] as f64;
                values[offsets[t]..offsets[t + 1]].iter().map(move |&f| f as f64 * w)
            })
            .collect();
        Ok(Self {
            seed,
            samples: n,
            counts,
            sizes: None,
            targets: d,
            b,
            per_target,
            spread,
            invalid,
            manifold: ManifoldCounters::default(),
            cumulative: starts::cumulative(&weights),
            offsets,
            values,
        })
    }

    /// How many samples it drew: "N per target", or the total when a pilot chose the sizes.
    pub fn samples_text(&self) -> String {
        match &self.sizes {
            None => format!("{} samples per target", self.samples),
            Some(_) => format!("{} samples (N_d per target from a pilot)", self.counts.iter().sum::<usize>()),
        }
    }

    /// f of bootstrap state (i, d) as recorded (0 if it was invalid).
    pub fn value(&self, sample: usize, target: usize) -> f32 {
        self.values[self.offsets[target] + sample]
    }

    /// The start state (i, d) of chain `k` of `chains`: systematic resampling in proportion to f,
    /// with the offset of [`starts::offset`] under the bootstrap's seed.
    pub fn start(&self, chains: usize, k: usize) -> (usize, usize) {
        // `new` guarantees a positive total, so the chosen state has positive f.
        let position = starts::systematic(&self.cumulative, chains, starts::offset(self.seed), k);
        let target = self.offsets.partition_point(|&o| o <= position) - 1;
        (position - self.offsets[target], target)
    }

    /// Rebuilds bootstrap state (i, d) from its key: the primary sample after its one accepted
    /// large step, and its evaluation, checked against the recorded f.
    pub fn rebuild<T: Target>(
        &self,
        targets: &[T],
        settings: &MltSettings,
        sample: usize,
        target: usize,
    ) -> Result<(PrimarySample, Evaluation), MltError> {
        if targets.len() != self.targets {
            return Err(MltError::TargetCount { expected: self.targets, found: targets.len() });
        }
        if sample >= self.counts[target] {
            return Err(MltError::BootstrapMismatch { sample, target, expected: 0.0, found: f32::NAN });
        }
        let index = sample * self.targets + target;
        let mut ps =
            PrimarySample::new(derive_seed(self.seed, SeedDomain::Bootstrap, index as u64), settings.sigma as f64);
        ps.start_iteration(true);
        let e = targets[target].evaluate(&mut ps);
        ps.accept();
        let expected = self.value(sample, target);
        let found = if e.is_valid() { e.f } else { 0.0 };
        if found.to_bits() != expected.to_bits() {
            return Err(MltError::BootstrapMismatch { sample, target, expected, found: e.f });
        }
        Ok((ps, e))
    }
}

/// Where each target's states begin, target by target, and their total at the end.
fn offsets(counts: &[usize]) -> Vec<usize> {
    std::iter::once(0)
        .chain(counts.iter().scan(0, |acc, &c| {
            *acc += c;
            Some(*acc)
        }))
        .collect()
}

/// `values` (state (i, d) at i D + d) reordered target by target (state (i, d) at d N + i).
fn by_target(values: &[f32], targets: usize) -> Vec<f32> {
    (0..targets).flat_map(|d| values.iter().skip(d).step_by(targets).copied()).collect()
}

/// Evaluates bootstrap state `index` = i * D + d.
fn evaluate_state<T: Target>(targets: &[T], seed: u64, index: usize) -> Evaluation {
    // Sigma is irrelevant: a bootstrap state is one large step.
    let mut ps = PrimarySample::new(derive_seed(seed, SeedDomain::Bootstrap, index as u64), 0.0);
    ps.start_iteration(true);
    targets[index % targets.len()].evaluate(&mut ps)
}
