//! Statistical tests for Monte Carlo code: Pearson's chi-square goodness of fit (with pooling of
//! sparse bins, as Mitsuba does), z-tests, running mean and variance, and the special functions they
//! need (log-gamma, regularised incomplete gamma, erfc, normal quantiles).
//!
//! Conventions: a test *rejects* when its p-value falls below a significance level. The default level
//! is [`SIGNIFICANCE`] = 1e-3 for a whole test function; when a function runs `n` independent tests,
//! each uses [`sidak`]`(SIGNIFICANCE, n)` so that the chance of any false rejection stays 1e-3.

/// Default family-wise significance level of the crate's statistical tests.
pub const SIGNIFICANCE: f64 = 1e-3;

/// Expected counts below this are pooled together before the chi-square test.
pub const MIN_EXPECTED: f64 = 5.0;

/// Šidák correction: the per-test level that keeps the family-wise level `alpha` over `n` tests.
pub fn sidak(alpha: f64, n: usize) -> f64 {
    1.0 - (1.0 - alpha).powf(1.0 / n.max(1) as f64)
}

/// ln Γ(x) for x > 0 (Lanczos approximation, g = 7, 9 terms; relative error ~1e-15).
pub fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection formula.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, &c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularised upper incomplete gamma function Q(a, x) = Γ(a, x) / Γ(a), for a > 0, x ≥ 0.
/// Series for x < a + 1, Lentz's continued fraction otherwise.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let ln_pre = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        // P(a, x) = e^-x x^a / Γ(a+1) Σ x^n / ((a+1)...(a+n)).
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        (1.0 - sum * ln_pre.exp()).clamp(0.0, 1.0)
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        (ln_pre.exp() * h).clamp(0.0, 1.0)
    }
}

/// Survival function of the chi-square distribution: P(X ≥ `stat`) with `dof` degrees of freedom.
pub fn chi2_sf(stat: f64, dof: f64) -> f64 {
    gamma_q(0.5 * dof, 0.5 * stat)
}

/// Complementary error function, via erfc(x) = Q(1/2, x²) for x ≥ 0.
pub fn erfc(x: f64) -> f64 {
    if x >= 0.0 {
        gamma_q(0.5, x * x)
    } else {
        2.0 - gamma_q(0.5, x * x)
    }
}

/// Two-sided p-value of a standard normal statistic z.
pub fn z_test_p(z: f64) -> f64 {
    erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// The z with P(|Z| > z) = `p` for a standard normal Z (two-sided critical value), by bisection.
pub fn z_critical_two_sided(p: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 40.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if z_test_p(mid) > p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The z with P(Z > z) = `p` (one-sided critical value).
pub fn z_critical_one_sided(p: f64) -> f64 {
    z_critical_two_sided(2.0 * p)
}

/// Outcome of [`chi2_test`].
#[derive(Clone, Debug)]
pub struct Chi2 {
    /// Pearson's statistic Σ (O - E)² / E over the (pooled) bins.
    pub statistic: f64,
    /// Degrees of freedom: number of (pooled) bins minus one.
    pub dof: usize,
    /// P(X ≥ statistic); zero if a sample fell where nothing was expected.
    pub p_value: f64,
    /// How many original bins were pooled into the low-count bin.
    pub pooled: usize,
}

impl Chi2 {
    /// True when the test does not reject at significance `alpha`.
    pub fn passes(&self, alpha: f64) -> bool {
        self.p_value >= alpha
    }
}

/// Pearson's chi-square test of observed counts against expected counts (same total assumed).
///
/// Bins are visited in increasing order of expected count; those expected below `min_expected` are
/// merged into one pooled bin (which keeps absorbing bins until it reaches `min_expected`). A bin with
/// zero expected but nonzero observed count makes the p-value zero.
pub fn chi2_test(observed: &[f64], expected: &[f64], min_expected: f64) -> Chi2 {
    assert_eq!(observed.len(), expected.len());
    let mut idx: Vec<usize> = (0..observed.len()).collect();
    idx.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut stat, mut bins, mut pooled) = (0.0, 0usize, 0usize);
    let (mut pool_o, mut pool_e) = (0.0, 0.0);
    let mut impossible = false;
    for &i in &idx {
        let (o, e) = (observed[i], expected[i]);
        if e <= 0.0 {
            impossible |= o > 0.0;
        } else if e < min_expected || (pool_e > 0.0 && pool_e < min_expected) {
            pool_o += o;
            pool_e += e;
            pooled += 1;
        } else {
            stat += (o - e) * (o - e) / e;
            bins += 1;
        }
    }
    if pool_e > 0.0 {
        stat += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
        bins += 1;
    }
    let dof = bins.saturating_sub(1);
    let p_value = if impossible {
        0.0
    } else if dof == 0 {
        1.0
    } else {
        chi2_sf(stat, dof as f64)
    };
    Chi2 { statistic: stat, dof, p_value, pooled }
}

/// Welford's running mean and variance.
#[derive(Clone, Copy, Debug, Default)]
pub struct Running {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Running {
    /// Adds one observation.
    pub fn push(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }
    /// Number of observations.
    pub fn count(&self) -> u64 {
        self.n
    }
    /// Sample mean.
    pub fn mean(&self) -> f64 {
        self.mean
    }
    /// Unbiased sample variance.
    pub fn variance(&self) -> f64 {
        if self.n > 1 {
            self.m2 / (self.n - 1) as f64
        } else {
            0.0
        }
    }
    /// Standard error of the mean.
    pub fn std_error(&self) -> f64 {
        if self.n > 0 {
            (self.variance() / self.n as f64).sqrt()
        } else {
            0.0
        }
    }
}

/// z statistic of `successes` out of `trials` against success probability `p` (normal approximation
/// of the binomial). Zero when the outcome is certain and was observed as such.
pub fn binomial_z(successes: u64, trials: u64, p: f64) -> f64 {
    let n = trials as f64;
    let sd = (n * p * (1.0 - p)).sqrt();
    let dev = successes as f64 - n * p;
    if sd > 0.0 {
        dev / sd
    } else if dev.abs() < 0.5 {
        0.0
    } else {
        f64::INFINITY
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn special_functions_match_known_values() {
        // Γ(5) = 24, Γ(1/2) = √π.
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-12);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-12);
        // Q(1, x) = e^-x on both branches.
        for x in [0.1, 1.5, 2.5, 30.0] {
            assert!((gamma_q(1.0, x) - (-x).exp()).abs() < 1e-12);
        }
        // Chi-square quantiles from tables: P(X > 3.841) = 0.05 (1 dof), P(X > 18.307) = 0.05 (10 dof).
        assert!((chi2_sf(3.841_458_820_694_124, 1.0) - 0.05).abs() < 1e-9);
        assert!((chi2_sf(18.307_038_053_275_146, 10.0) - 0.05).abs() < 1e-9);
        assert!((z_critical_two_sided(0.05) - 1.959_963_984_540_054).abs() < 1e-9);
        assert!((erfc(-1.0) - 1.842_700_792_949_715).abs() < 1e-12);
        assert!((sidak(0.05, 1) - 0.05).abs() < 1e-15);
    }

    #[test]
    fn chi2_pools_and_flags() {
        let e = [100.0, 100.0, 2.0, 2.0, 2.0];
        let r = chi2_test(&[100.0, 100.0, 2.0, 2.0, 2.0], &e, MIN_EXPECTED);
        assert_eq!((r.pooled, r.dof), (3, 2));
        assert!(r.statistic.abs() < 1e-12 && r.p_value > 0.99);
        assert_eq!(chi2_test(&[1.0, 9.0], &[0.0, 10.0], MIN_EXPECTED).p_value, 0.0);
        assert!(!chi2_test(&[150.0, 50.0], &[100.0, 100.0], MIN_EXPECTED).passes(SIGNIFICANCE));
        let mut r = Running::default();
        for x in [1.0, 2.0, 3.0, 4.0] {
            r.push(x);
        }
        assert!((r.mean() - 2.5).abs() < 1e-15 && (r.variance() - 5.0 / 3.0).abs() < 1e-15);
    }
}
