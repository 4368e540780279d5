//! Convergence diagnostics of a Metropolis render over independent groups of chains.
//!
//! The chains are split into groups that share nothing. Each group's image is an estimate on its own,
//! so the spread of the group images estimates the error of their mean ([`error_image`]), and the
//! potential scale reduction R-hat (Gelman and Rubin, [`r_hat`]) compares, for a few image
//! statistics ([`statistics`]), the spread between groups with the spread of each group over the
//! rounds of the render. R-hat near 1 says the groups agree; well above 1 (say 1.1) says the chains
//! have not mixed.

use glam::DVec3;
use pathspace::color::Rgb;

/// Names of the entries of [`statistics`].
pub const STATISTICS: [&str; 5] =
    ["mean luminance", "top-left quadrant", "top-right quadrant", "bottom-left quadrant", "bottom-right quadrant"];

/// What the groups of a render say about its convergence.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostics {
    /// Independent groups of chains.
    pub groups: usize,
    /// Rounds in each group's series.
    pub rounds: usize,
    /// R-hat of each entry of [`STATISTICS`] (None: too few groups or rounds). The whole image's
    /// mean luminance is b in every round by construction (each step splats a luminance of exactly 1,
    /// weighted per depth), so only the quadrants say anything about mixing.
    pub r_hat: [Option<f64>; 5],
    /// Per-pixel standard error of the mean of the group images.
    pub error: Vec<glam::Vec3>,
}

impl Diagnostics {
    /// The diagnostics of groups whose statistics after each round are `series[g]` and whose
    /// calibrated images are `images[g]`.
    pub fn new(series: &[Vec<[f64; 5]>], images: &[Vec<glam::Vec3>]) -> Self {
        let r_hat = std::array::from_fn(|k| {
            let per_group: Vec<Vec<f64>> = series.iter().map(|s| s.iter().map(|v| v[k]).collect()).collect();
            r_hat(&per_group)
        });
        Self { groups: series.len(), rounds: series.first().map_or(0, |s| s.len()), r_hat, error: error_image(images) }
    }
}

/// Statistics of an image (row-major, `w` pixels wide) used by the convergence check: mean luminance
/// of the whole image and of its four quadrants.
pub fn statistics(image: &[Rgb], w: usize) -> [f64; 5] {
    let w = w.max(1);
    let mut s = Statistics::new(w, image.len() / w);
    image.iter().for_each(|&p| s.push(p));
    s.finish()
}

/// [`statistics`] of an image handed over pixel by pixel in row-major order (the same values bit
/// for bit), so that the image need not be formed.
#[derive(Clone, Debug)]
pub struct Statistics {
    w: usize,
    h: usize,
    next: usize,
    out: [f64; 5],
    counts: [usize; 5],
}

impl Statistics {
    /// No pixels yet of a `w` x `h` image.
    pub fn new(w: usize, h: usize) -> Self {
        Self { w: w.max(1), h, next: 0, out: [0.0; 5], counts: [0; 5] }
    }

    /// The next pixel.
    pub fn push(&mut self, s: Rgb) {
        let (x, y) = (self.next % self.w, self.next / self.w);
        self.next += 1;
        let v = s.as_dvec3().dot(pathspace::color::LUMINANCE_WEIGHTS);
        let q = 1 + (x * 2 / self.w) + 2 * (y * 2 / self.h.max(1));
        self.out[0] += v;
        self.counts[0] += 1;
        self.out[q] += v;
        self.counts[q] += 1;
    }

    /// The statistics of the pixels pushed.
    pub fn finish(self) -> [f64; 5] {
        let mut out = self.out;
        for (o, &n) in out.iter_mut().zip(&self.counts) {
            *o /= n.max(1) as f64;
        }
        out
    }
}

/// Gelman–Rubin R-hat of one statistic: `series[g][r]` is group g's value in round r. None with fewer
/// than two groups or two rounds, or no variance at all.
pub fn r_hat(series: &[Vec<f64>]) -> Option<f64> {
    let m = series.len();
    let n = series.iter().map(|s| s.len()).min()?;
    if m < 2 || n < 2 {
        return None;
    }
    let means: Vec<f64> = series.iter().map(|s| s[..n].iter().sum::<f64>() / n as f64).collect();
    let grand = means.iter().sum::<f64>() / m as f64;
    let between = n as f64 / (m as f64 - 1.0) * means.iter().map(|x| (x - grand).powi(2)).sum::<f64>();
    let within = series
        .iter()
        .zip(&means)
        .map(|(s, mu)| s[..n].iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (n as f64 - 1.0))
        .sum::<f64>()
        / m as f64;
    if within <= 0.0 {
        return None;
    }
    let var = (n as f64 - 1.0) / n as f64 * within + between / n as f64;
    Some((var / within).sqrt())
}

/// Per-pixel standard error of the mean of the group images.
pub fn error_image(groups: &[Vec<glam::Vec3>]) -> Vec<glam::Vec3> {
    let g = groups.len();
    if g < 2 {
        return vec![glam::Vec3::ZERO; groups.first().map_or(0, |v| v.len())];
    }
    (0..groups[0].len())
        .map(|i| {
            let mean = groups.iter().map(|im| im[i].as_dvec3()).sum::<DVec3>() / g as f64;
            let var = groups.iter().map(|im| (im[i].as_dvec3() - mean).powf(2.0)).sum::<DVec3>() / (g as f64 - 1.0);
            (var / g as f64).powf(0.5).as_vec3()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn r_hat_is_one_for_agreeing_groups_and_large_for_disagreeing_ones() {
        let noise = |k: usize| ((k as f64 * 12.9898).sin() * 43758.5453).fract() - 0.5;
        let agree: Vec<Vec<f64>> = (0..4).map(|g| (0..50).map(|r| 1.0 + noise(g * 50 + r)).collect()).collect();
        let r = r_hat(&agree).unwrap();
        assert!(r < 1.05, "{r}");
        let apart: Vec<Vec<f64>> = (0..4).map(|g| (0..50).map(|r| g as f64 + noise(g * 50 + r)).collect()).collect();
        assert!(r_hat(&apart).unwrap() > 2.0);
        assert!(r_hat(&agree[..1]).is_none());
    }
}
