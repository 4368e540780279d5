//! Error metrics between an image and a reference.

use crate::color::{luminance, Rgb};

/// How far an image is from a reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// Mean over pixels and channels of (a - b)² / (b² + 0.01): relative MSE, with the offset keeping
    /// black reference pixels from dominating.
    pub rel_mse: f64,
    /// Root mean squared error over pixels and channels.
    pub rmse: f64,
    /// Mean luminance of the image.
    pub mean_lum_a: f64,
    /// Mean luminance of the reference.
    pub mean_lum_b: f64,
}

/// Compares `a` against reference `b` (same length).
pub fn compare(a: &[Rgb], b: &[Rgb]) -> Metrics {
    assert_eq!(a.len(), b.len(), "images of different sizes");
    let n = a.len().max(1) as f64;
    let (mut rel, mut sq, mut la, mut lb) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (pa, pb) in a.iter().zip(b) {
        for c in 0..3 {
            let (x, y) = (pa[c] as f64, pb[c] as f64);
            let d = x - y;
            sq += d * d;
            rel += d * d / (y * y + 0.01);
        }
        la += luminance(*pa) as f64;
        lb += luminance(*pb) as f64;
    }
    Metrics { rel_mse: rel / (3.0 * n), rmse: (sq / (3.0 * n)).sqrt(), mean_lum_a: la / n, mean_lum_b: lb / n }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_zero_error() {
        let a = vec![Rgb::new(1.0, 0.5, 0.0); 4];
        let m = compare(&a, &a);
        assert_eq!(m.rel_mse, 0.0);
        assert_eq!(m.rmse, 0.0);
        let b = vec![Rgb::new(2.0, 1.0, 0.0); 4];
        let m = compare(&b, &a);
        assert!((m.mean_lum_a / m.mean_lum_b - 2.0).abs() < 1e-9);
        assert!((m.rmse - ((1.0 + 0.25) / 3.0f64).sqrt()).abs() < 1e-6);
    }
}
