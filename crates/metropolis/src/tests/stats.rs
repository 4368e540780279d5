//! Test statistics the pathspace stats module lacks: the F distribution (for Hotelling's T², the
//! chi-square test of correlated bins with an estimated covariance) and the two-sample
//! Kolmogorov–Smirnov test.

use pathspace::stats::ln_gamma;

/// Continued fraction of the incomplete beta function (modified Lentz).
fn beta_continued_fraction(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let mut c = 1.0;
    let mut d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
    let mut h = d;
    for m in 1..10_000 {
        let m = m as f64;
        let even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
        d = 1.0 / guard(1.0 + even * d);
        c = guard(1.0 + even / c);
        h *= d * c;
        let odd = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
        d = 1.0 / guard(1.0 + odd * d);
        c = guard(1.0 + odd / c);
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Regularised incomplete beta function I_x(a, b).
pub fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_continued_fraction(a, b, x) / a
    } else {
        1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b
    }
}

/// P(F > f) for F with (d1, d2) degrees of freedom.
pub fn f_sf(f: f64, d1: f64, d2: f64) -> f64 {
    if !(f > 0.0) {
        return 1.0;
    }
    incomplete_beta(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * f))
}

/// Solves S x = r for symmetric positive definite S (Cholesky); None if S is not positive definite.
fn solve_spd(s: &[Vec<f64>], r: &[f64]) -> Option<Vec<f64>> {
    let k = r.len();
    let mut l = vec![vec![0.0; k]; k];
    for i in 0..k {
        for j in 0..=i {
            let sum: f64 = (0..j).map(|m| l[i][m] * l[j][m]).sum();
            if i == j {
                let d = s[i][i] - sum;
                if !(d > 0.0) {
                    return None;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (s[i][j] - sum) / l[j][j];
            }
        }
    }
    let mut y = vec![0.0; k];
    for i in 0..k {
        y[i] = (r[i] - (0..i).map(|m| l[i][m] * y[m]).sum::<f64>()) / l[i][i];
    }
    let mut x = vec![0.0; k];
    for i in (0..k).rev() {
        x[i] = (y[i] - (i + 1..k).map(|m| l[m][i] * x[m]).sum::<f64>()) / l[i][i];
    }
    Some(x)
}

/// Hotelling's T² test that the mean of the independent vectors `groups` is `expected`: the
/// chi-square test over correlated bins whose covariance is estimated from the groups. Returns
/// (T², p-value) from the exact F(k, G - k) law of (G - k) T² / (k (G - 1)) for normal vectors.
pub fn hotelling(groups: &[Vec<f64>], expected: &[f64]) -> (f64, f64) {
    let (g, k) = (groups.len(), expected.len());
    assert!(g > k + 1, "Hotelling's test needs more groups ({g}) than bins ({k})");
    let mean: Vec<f64> = (0..k).map(|j| groups.iter().map(|v| v[j]).sum::<f64>() / g as f64).collect();
    let mut cov = vec![vec![0.0; k]; k];
    for v in groups {
        for i in 0..k {
            for j in 0..k {
                cov[i][j] += (v[i] - mean[i]) * (v[j] - mean[j]) / (g - 1) as f64;
            }
        }
    }
    let diff: Vec<f64> = mean.iter().zip(expected).map(|(m, e)| m - e).collect();
    let Some(x) = solve_spd(&cov, &diff) else {
        return (f64::INFINITY, 0.0);
    };
    let t2 = g as f64 * diff.iter().zip(&x).map(|(d, x)| d * x).sum::<f64>();
    let f = (g - k) as f64 / (k as f64 * (g - 1) as f64) * t2;
    (t2, f_sf(f, k as f64, (g - k) as f64))
}

/// Two-sample Kolmogorov–Smirnov test: (D, asymptotic p-value with Stephens' correction).
pub fn ks_two_sample(a: &[f64], b: &[f64]) -> (f64, f64) {
    let mut a = a.to_vec();
    let mut b = b.to_vec();
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let (mut i, mut j, mut d) = (0usize, 0usize, 0.0f64);
    while i < a.len() && j < b.len() {
        let x = a[i].min(b[j]);
        while i < a.len() && a[i] <= x {
            i += 1;
        }
        while j < b.len() && b[j] <= x {
            j += 1;
        }
        d = d.max((i as f64 / na - j as f64 / nb).abs());
    }
    let ne = (na * nb / (na + nb)).sqrt();
    (d, kolmogorov_sf((ne + 0.12 + 0.11 / ne) * d))
}

/// One-sample Kolmogorov–Smirnov test of `a` against the cdf `cdf`.
pub fn ks_one_sample(a: &[f64], cdf: impl Fn(f64) -> f64) -> (f64, f64) {
    let mut a = a.to_vec();
    a.sort_by(f64::total_cmp);
    let n = a.len() as f64;
    let d = a
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let c = cdf(x);
            (c - i as f64 / n).abs().max(((i + 1) as f64 / n - c).abs())
        })
        .fold(0.0, f64::max);
    let ne = n.sqrt();
    (d, kolmogorov_sf((ne + 0.12 + 0.11 / ne) * d))
}

/// P(K > lambda) for the Kolmogorov distribution.
fn kolmogorov_sf(lambda: f64) -> f64 {
    if lambda < 0.2 {
        return 1.0;
    }
    let mut sum = 0.0;
    for k in 1..200 {
        let k = k as f64;
        let term = 2.0 * (-1f64).powf(k - 1.0) * (-2.0 * k * k * lambda * lambda).exp();
        sum += term;
        if term.abs() < 1e-16 {
            break;
        }
    }
    sum.clamp(0.0, 1.0)
}

#[test]
fn the_test_statistics_match_known_values() {
    // I_x(1, 1) = x; I_0.5(a, a) = 1/2; F(2, d2) tail = (1 + 2f/d2)^(-d2/2).
    assert!((incomplete_beta(1.0, 1.0, 0.3) - 0.3).abs() < 1e-12);
    assert!((incomplete_beta(7.5, 7.5, 0.5) - 0.5).abs() < 1e-12);
    let (f, d2) = (1.7, 13.0);
    assert!((f_sf(f, 2.0, d2) - (1.0 + 2.0 * f / d2).powf(-d2 / 2.0)).abs() < 1e-12);
    // Kolmogorov: P(K > 1.36) is about 0.05, P(K > 1.63) about 0.01.
    assert!((kolmogorov_sf(1.358) - 0.05).abs() < 1e-3);
    assert!((kolmogorov_sf(1.628) - 0.01).abs() < 1e-3);
    // Hotelling on vectors centred exactly on the expectation gives T² = 0.
    let groups: Vec<Vec<f64>> = (0..10).map(|i| vec![(i % 3) as f64, (i % 4) as f64 - (i % 2) as f64]).collect();
    let mean: Vec<f64> = (0..2).map(|j| groups.iter().map(|v| v[j]).sum::<f64>() / 10.0).collect();
    let (t2, p) = hotelling(&groups, &mean);
    assert!(t2.abs() < 1e-12 && (p - 1.0).abs() < 1e-12);
}
