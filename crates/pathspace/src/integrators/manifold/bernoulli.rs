//! Reciprocal probabilities of solutions.
//!
//! A seed drawn at random converges to solution s with some probability p(s) that has no closed
//! form. Counting s with weight 1/p(s) makes the sum over solutions exact: E[f(S)/p(S)] = Σ_s f(s).
//! The number N of fresh, independent seeds drawn until s is found again (the successful one
//! included) is geometric with mean exactly 1/p(s), so f(S) N is unbiased (Zeltner et al. 2020), and
//! its expected cost is one solve per reachable solution. The biased alternative runs a fixed number
//! of seeds and counts each distinct solution once.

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
