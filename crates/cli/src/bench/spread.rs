//! The spread over seeds of `caustic trade`'s summary: per scene and integrator, the mean relative
//! MSE at the integrator's longest budget and the largest over the smallest of the seeds' errors
//! there. A mean can hide a heavy tail (one seed far off, the others close); the spread shows it.

use super::trade::Row;
use super::variant::Variant;
use std::fmt::Write as _;

/// The seeds' relative MSE at one integrator's longest budget.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeedSpread {
    /// The budget (seconds).
    pub budget: f64,
    /// Seeds measured there.
    pub seeds: usize,
    /// Their mean relative MSE.
    pub mean: f64,
    /// The smallest and largest of them.
    pub min: f64,
    pub max: f64,
}

impl SeedSpread {
    /// Largest over smallest relative MSE (infinite when the smallest is 0 and the largest is not;
    /// 1 when both are 0).
    pub fn ratio(&self) -> f64 {
        if self.min > 0.0 {
            self.max / self.min
        } else if self.max > 0.0 {
            f64::INFINITY
        } else {
            1.0
        }
    }
}

/// The spread of `integrator`'s rows at its longest budget; None without rows.
pub fn seed_spread(rows: &[Row], integrator: Variant) -> Option<SeedSpread> {
    let own: Vec<&Row> = rows.iter().filter(|r| r.integrator == integrator).collect();
    let budget = own.iter().map(|r| r.budget).reduce(f64::max)?;
    let errs: Vec<f64> = own.iter().filter(|r| r.budget == budget).map(|r| r.rel_mse).collect();
    let n = errs.len();
    Some(SeedSpread {
        budget,
        seeds: n,
        mean: errs.iter().sum::<f64>() / n as f64,
        min: errs.iter().copied().fold(f64::INFINITY, f64::min),
        max: errs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    })
}

/// The table "spread over seeds": per scene, each integrator's mean relative MSE at its longest
/// budget and the largest over the smallest seed's (with the number of seeds).
pub fn spread_table(scenes: &[(String, Option<f64>, Vec<Row>)], integrators: &[Variant]) -> String {
    let mut s = String::from("| scene |");
    for i in integrators {
        let name = i.name().to_uppercase();
        let _ = write!(s, " {name} mean rel. MSE at longest budget | {name} spread (max / min over seeds) |");
    }
    s.push('\n');
    s.push_str(&"|---".repeat(1 + 2 * integrators.len()));
    s.push_str("|\n");
    for (scene, _, rows) in scenes {
        let _ = write!(s, "| {scene} |");
        for &i in integrators {
            let _ = match seed_spread(rows, i) {
                Some(p) => write!(
                    s,
                    " {:.3e} (at {} s) | x{:.2} over {} seeds ({:.3e} .. {:.3e}) |",
                    p.mean,
                    p.budget,
                    p.ratio(),
                    p.seeds,
                    p.min,
                    p.max
                ),
                None => write!(s, " - | - |"),
            };
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Integrator::{Bdpt, Mlt, Pt};

    #[test]
    fn spread_is_largest_over_smallest_at_the_longest_budget() {
        let mut rows = Vec::new();
        for (seed, e) in [0.002, 0.46, 0.01, 0.004, 0.003].iter().enumerate() {
            rows.push(Row::example(Mlt, 32.0, seed as u64, *e));
            // A shorter budget's far larger errors do not count.
            rows.push(Row::example(Mlt, 16.0, seed as u64, 10.0 * e));
        }
        rows.push(Row::example(Pt, 32.0, 0, 0.01));
        rows.push(Row::example(Pt, 32.0, 1, 0.01));
        let m = seed_spread(&rows, Mlt.into()).unwrap();
        assert_eq!((m.budget, m.seeds), (32.0, 5));
        assert!((m.ratio() - 230.0).abs() < 1e-9, "{m:?}");
        assert!((m.mean - 0.479 / 5.0).abs() < 1e-12, "{m:?}");
        assert_eq!(seed_spread(&rows, Pt.into()).unwrap().ratio(), 1.0);
        assert!(seed_spread(&rows, Bdpt.into()).is_none());
        let zero = SeedSpread { budget: 1.0, seeds: 2, mean: 0.5, min: 0.0, max: 1.0 };
        assert_eq!(zero.ratio(), f64::INFINITY);
        let table = spread_table(&[("s".into(), None, rows)], &[Pt.into(), Bdpt.into(), Mlt.into()]);
        assert!(table.contains("| s | 1.000e-2 (at 32 s) | x1.00 over 2 seeds"), "{table}");
        assert!(table.contains("| - | - |"), "{table}");
        assert!(table.contains("x230.00 over 5 seeds (2.000e-3 .. 4.600e-1) |"), "{table}");
    }
}
