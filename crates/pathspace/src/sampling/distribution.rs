//! Discrete distribution over a finite set, sampled by binary search of its cumulative sum.

/// Chooses index i with probability `w[i] / sum(w)`.
#[derive(Clone, Debug, Default)]
pub struct Distribution1d {
    cdf: Vec<f64>,
    weights: Vec<f64>,
    total: f64,
}

impl Distribution1d {
    /// Builds from non-negative weights. Negative or non-finite weights count as zero.
    pub fn new(weights: &[f32]) -> Self {
        let weights: Vec<f64> =
            weights.iter().map(|&w| if w.is_finite() && w > 0.0 { w as f64 } else { 0.0 }).collect();
        let mut cdf = Vec::with_capacity(weights.len());
        let mut acc = 0.0;
        for &w in &weights {
            acc += w;
            cdf.push(acc);
        }
        Self { cdf, weights, total: acc }
    }

    /// Number of entries.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// True when there are no entries.
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// Sum of the weights.
    pub fn total(&self) -> f64 {
        self.total
    }

    /// Samples an index with `u` in [0, 1); returns (index, probability, u remapped to [0, 1) within the
    /// chosen entry, so it can be reused). `None` when every weight is zero.
    pub fn sample(&self, u: f32) -> Option<(usize, f32, f32)> {
        if self.total <= 0.0 {
            return None;
        }
        let target = u as f64 * self.total;
        let i = self.cdf.partition_point(|&c| c <= target).min(self.cdf.len() - 1);
        // Skip zero-weight entries that the search can land on at their boundary.
        let i = (i..self.weights.len()).find(|&j| self.weights[j] > 0.0).unwrap_or(i);
        let lo = if i == 0 { 0.0 } else { self.cdf[i - 1] };
        let w = self.weights[i];
        let remapped = (((target - lo) / w) as f32).clamp(0.0, super::sampler::ONE_MINUS_EPSILON);
        Some((i, (w / self.total) as f32, remapped))
    }

    /// Probability of choosing index `i`.
    pub fn pmf(&self, i: usize) -> f32 {
        if self.total <= 0.0 || i >= self.weights.len() {
            0.0
        } else {
            (self.weights[i] / self.total) as f32
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequencies_follow_weights() {
        let d = Distribution1d::new(&[1.0, 0.0, 3.0, 4.0]);
        let n = 80_000;
        let mut counts = [0usize; 4];
        for k in 0..n {
            let u = (k as f32 + 0.5) / n as f32;
            let (i, p, r) = d.sample(u).unwrap();
            assert!((0.0..1.0).contains(&r));
            assert!((p - d.pmf(i)).abs() < 1e-7);
            counts[i] += 1;
        }
        assert_eq!(counts[1], 0);
        for (i, &c) in counts.iter().enumerate() {
            let expected = d.pmf(i) as f64 * n as f64;
            assert!((c as f64 - expected).abs() <= 2.0, "{i}: {c} vs {expected}");
        }
        assert!(Distribution1d::new(&[0.0, 0.0]).sample(0.3).is_none());
    }
}
