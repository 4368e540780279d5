//! Reciprocal probabilities of solutions.
//!
//! A seed drawn at random converges to solution s with some probability p(s) that has no closed
//! form. Counting s with weight 1/p(s) makes the sum over solutions exact: E[f(S)/p(S)] = Σ_s f(s).
//! The number N of fresh, independent seeds drawn until s is found again (the successful one
//! included) is geometric with mean exactly 1/p(s), so f(S) N is unbiased (Zeltner et al. 2020), and
//! its expected cost is one solve per reachable solution. The biased alternative runs a fixed number
//! of seeds and counts each distinct solution once.
//!
//! The trials may draw from a [`KeyedStream`]: SplitMix64's counter-based sequence, whose k-th number
//! is a fixed function of (key, k), keyed by one uniform number. An estimate whose trials draw from
//! it reads a fixed count of numbers from its own sampler, however many trials run.

use crate::sampling::{mix64, Sampler, Stream};

/// SplitMix64's increment (the golden ratio in 64 bits).
const GOLDEN: u64 = 0x9e37_79b9_7f4a_7c15;

/// Domain tag mixed into a key, so that a key number equal to some other generator's seed does not
/// reproduce its numbers.
const KEY_TAG: u64 = 0x6d61_6e69_666f_6c64;

/// A counter-based stream of uniform numbers keyed by one uniform number: number k is
/// mix64(key + (k + 1) x golden ratio), its top 24 bits as a float in [0, 1). The same key gives the
/// same numbers; every key in [0, 1) a different stream (the key's f32 bits are the key). Streams
/// are ignored: the trials read one sequence.
#[derive(Clone, Debug)]
pub struct KeyedStream {
    state: u64,
}

impl KeyedStream {
    /// The stream keyed by `u` (a uniform number from the caller's sampler).
    pub fn new(u: f32) -> Self {
        Self { state: mix64(u.to_bits() as u64 ^ KEY_TAG) }
    }
}

impl Sampler for KeyedStream {
    fn start_stream(&mut self, _stream: Stream) {}

    fn next_1d(&mut self) -> f32 {
        self.state = self.state.wrapping_add(GOLDEN);
        (mix64(self.state) >> 40) as f32 * (1.0 / (1u32 << 24) as f32)
    }
}

/// Trials until `found()` first returns true, the successful one included, at most `cap`; and
/// whether the cap was reached (then the count is `cap`, an estimate biased low).
pub fn trials_until(cap: u32, mut found: impl FnMut() -> bool) -> (u32, bool) {
    let mut n = 0u32;
    while n < cap {
        n += 1;
        if found() {
            return (n, false);
        }
    }
    (n, true)
}

/// The distinct results of `trials` runs of `trial` (`same` decides equality).
pub fn distinct<T>(trials: u32, mut trial: impl FnMut() -> Option<T>, same: impl Fn(&T, &T) -> bool) -> Vec<T> {
    let mut out: Vec<T> = Vec::new();
    for _ in 0..trials {
        if let Some(t) = trial() {
            if !out.iter().any(|o| same(o, &t)) {
                out.push(t);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::{IndependentSampler, Sampler};

    /// Three solutions of probabilities 0.5, 0.2, 0.02 (and 0.28 of failing) with values 1, 3, 10.
    const P: [f64; 3] = [0.5, 0.2, 0.02];
    const F: [f64; 3] = [1.0, 3.0, 10.0];

    fn draw(s: &mut IndependentSampler) -> Option<usize> {
        draw_from(s)
    }

    fn draw_from(s: &mut dyn Sampler) -> Option<usize> {
        let u = s.next_1d() as f64;
        let mut c = 0.0;
        for (i, p) in P.iter().enumerate() {
            c += p;
            if u < c {
                return Some(i);
            }
        }
        None
    }

    fn mean_and_se(xs: &[f64]) -> (f64, f64) {
        let n = xs.len() as f64;
        let m = xs.iter().sum::<f64>() / n;
        let v = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
        (m, (v / n).sqrt())
    }

    #[test]
    fn bernoulli_trials_estimate_the_sum_over_solutions_without_bias() {
        let mut s = IndependentSampler::new(11);
        let xs: Vec<f64> = (0..400_000)
            .map(|_| match draw(&mut s) {
                Some(i) => F[i] * trials_until(u32::MAX, || draw(&mut s) == Some(i)).0 as f64,
                None => 0.0,
            })
            .collect();
        let (m, se) = mean_and_se(&xs);
        let exact: f64 = F.iter().sum();
        let z = (m - exact) / se;
        println!("Bernoulli: {m:.4} vs {exact} (se {se:.4}, z = {z:.2})");
        // Two-sided, significance 1e-4.
        assert!(z.abs() < 3.89, "z = {z}");
    }

    #[test]
    fn trials_from_keyed_streams_keep_the_estimate_unbiased() {
        // The first draw from the sampler, the trials from the stream keyed by its next number.
        let mut s = IndependentSampler::new(13);
        let xs: Vec<f64> = (0..400_000)
            .map(|_| {
                let first = draw(&mut s);
                let mut keyed = KeyedStream::new(s.next_1d());
                match first {
                    Some(i) => F[i] * trials_until(u32::MAX, || draw_from(&mut keyed) == Some(i)).0 as f64,
                    None => 0.0,
                }
            })
            .collect();
        let (m, se) = mean_and_se(&xs);
        let exact: f64 = F.iter().sum();
        let z = (m - exact) / se;
        println!("Bernoulli, keyed trials: {m:.4} vs {exact} (se {se:.4}, z = {z:.2})");
        assert!(z.abs() < 3.89, "z = {z}");
    }

    #[test]
    fn a_keyed_stream_is_a_function_of_its_key_and_uniform() {
        let numbers = |u: f32| -> Vec<f32> {
            let mut k = KeyedStream::new(u);
            (0..64).map(|_| k.next_1d()).collect()
        };
        assert_eq!(numbers(0.25), numbers(0.25));
        assert_ne!(numbers(0.25), numbers(0.25 + f32::EPSILON / 4.0));
        let mut k = KeyedStream::new(0.5);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| k.next_1d() as f64).collect();
        assert!(xs.iter().all(|x| (0.0..1.0).contains(x)));
        // Mean of U(0, 1): standard error sqrt(1 / 12 / n), two-sided at 1e-4.
        let z = (xs.iter().sum::<f64>() / n as f64 - 0.5) / (1.0 / 12.0 / n as f64).sqrt();
        assert!(z.abs() < 3.89, "z = {z}");
    }

    #[test]
    fn fixed_trials_miss_rare_solutions_by_the_predicted_amount() {
        let mut s = IndependentSampler::new(12);
        let m_trials = 8;
        let xs: Vec<f64> = (0..200_000)
            .map(|_| distinct(m_trials, || draw(&mut s), |a, b| a == b).iter().map(|&i| F[i]).sum())
            .collect();
        let (m, se) = mean_and_se(&xs);
        let predicted: f64 = F.iter().zip(P).map(|(f, p)| f * (1.0 - (1.0 - p).powi(m_trials as i32))).sum();
        let exact: f64 = F.iter().sum();
        let z = (m - predicted) / se;
        println!(
            "fixed {m_trials}: {m:.4}, predicted {predicted:.4}, exact {exact} (bias {:.1}%)",
            100.0 * (m / exact - 1.0)
        );
        assert!(z.abs() < 3.89, "z = {z}");
        assert!(m < exact - 10.0 * se, "the fixed-trial estimate must be measurably low");
    }

    #[test]
    fn the_cap_is_reported() {
        assert_eq!(trials_until(5, || false), (5, true));
        let mut k = 0;
        assert_eq!(
            trials_until(5, || {
                k += 1;
                k == 3
            }),
            (3, false)
        );
    }
}
