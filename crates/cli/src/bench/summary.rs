//! The summary of `caustic trade` (`summary.md`), made from the ladder's rows: each integrator's
//! curve of error against time, the time it needs to reach the path tracer's error at its longest
//! budget (interpolated on the log-log curve, or extrapolated along 1 / time), the ratios, and the
//! log-log slope of each curve, and the spread of the error over the seeds ([`super::spread`]).

use super::trade::Row;
use crate::integrator::Integrator;
use std::fmt::Write as _;
use std::path::Path;

/// One integrator's curve: (mean seconds, mean relative MSE, mean |luminance error|, mean work per
/// pixel) per budget, over the seeds, in ascending budget order.
pub fn curve(rows: &[Row], integrator: Integrator) -> Vec<(f64, f64, f64, f64)> {
    let mut budgets: Vec<f64> = rows.iter().filter(|r| r.integrator == integrator).map(|r| r.budget).collect();
    budgets.sort_by(f64::total_cmp);
    budgets.dedup();
    budgets
        .iter()
        .map(|&b| {
            let sel: Vec<&Row> = rows.iter().filter(|r| r.integrator == integrator && r.budget == b).collect();
            let n = sel.len() as f64;
            let mean = |f: &dyn Fn(&Row) -> f64| sel.iter().map(|r| f(r)).sum::<f64>() / n;
            (mean(&|r| r.seconds), mean(&|r| r.rel_mse), mean(&|r| r.lum_error().abs()), mean(&|r| r.work_per_pixel))
        })
        .collect()
}

/// How a time-to-error was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Reach {
    /// Between two measured budgets, linearly in log time and log error.
    Interpolated(f64),
    /// Outside the measured budgets, assuming error proportional to 1 / time (an unbiased estimator's
    /// rate) from the nearest measured point.
    Extrapolated(f64),
}

impl Reach {
    pub fn seconds(self) -> f64 {
        match self {
            Reach::Interpolated(s) | Reach::Extrapolated(s) => s,
        }
    }
}

/// The time at which a curve of (seconds, error) points, ascending in seconds, first reaches
/// `target`; `None` for an empty curve or a non-positive target.
pub fn time_to_error(points: &[(f64, f64)], target: f64) -> Option<Reach> {
    if points.is_empty() || !(target > 0.0) {
        return None;
    }
    let tiny = f64::MIN_POSITIVE;
    for (i, &(t, e)) in points.iter().enumerate() {
        if e <= target {
            if i == 0 {
                return Some(Reach::Extrapolated(t * e.max(tiny) / target));
            }
            let (t0, e0) = points[i - 1];
            let f = (target.ln() - e0.max(tiny).ln()) / (e.max(tiny).ln() - e0.max(tiny).ln());
            return Some(Reach::Interpolated((t0.ln() + f * (t.ln() - t0.ln())).exp()));
        }
    }
    let &(t, e) = points.last()?;
    Some(Reach::Extrapolated(t * e / target))
}

/// Least-squares slope of log error against log time over the points from `from_seconds` on: -1 is
/// the Monte Carlo rate of an unbiased estimator, 0 an error that does not fall. None with fewer
/// than two such points or a non-positive error among them.
pub fn log_slope(points: &[(f64, f64)], from_seconds: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points.iter().filter(|p| p.0 >= from_seconds).copied().collect();
    if pts.len() < 2 || pts.iter().any(|p| !(p.0 > 0.0 && p.1 > 0.0)) {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (pts.iter().map(|p| p.0.ln()).sum::<f64>() / n, pts.iter().map(|p| p.1.ln()).sum::<f64>() / n);
    let sxy: f64 = pts.iter().map(|p| (p.0.ln() - mx) * (p.1.ln() - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0.ln() - mx).powi(2)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// The convergence table: per scene, the reference's own estimated error and each integrator's
/// log-log slope over the budgets from an eighth of the longest on, with its mean |luminance error|
/// at the longest budget.
pub fn slope_table(scenes: &[(String, Option<f64>, Vec<Row>)], integrators: &[Integrator]) -> String {
    let mut s = String::from("| scene | reference error |");
    for i in integrators {
        let name = i.name().to_uppercase();
        let _ = write!(s, " {name} slope | {name} luminance error |");
    }
    s.push('\n');
    s.push_str(&"|---".repeat(2 + 2 * integrators.len()));
    s.push_str("|\n");
    for (scene, floor, rows) in scenes {
        let top = rows.iter().map(|r| r.budget).fold(0.0, f64::max);
        let _ = write!(s, "| {scene} | {} |", floor.map_or("-".into(), |e| format!("{e:.1e}")));
        for &i in integrators {
            let c = curve(rows, i);
            let pts: Vec<(f64, f64)> = c.iter().map(|p| (p.0, p.1)).collect();
            let slope = log_slope(&pts, top / 8.0 * 0.9).map_or("-".into(), |v| format!("{v:.2}"));
            let lum = c.last().map_or("-".into(), |p| format!("{:.2}%", 100.0 * p.2));
            let _ = write!(s, " {slope} | {lum} |");
        }
        s.push('\n');
    }
    s
}

/// One summary line per scene and integrator.
#[derive(Clone, Debug)]
pub struct Summary {
    pub scene: String,
    pub target: f64,
    pub pt_budget: f64,
    pub reach: Vec<(Integrator, Option<Reach>)>,
}

/// The summary of one scene's rows: the path tracer's error at its longest budget and the time each
/// integrator needs to reach it.
pub fn summarize(scene: &str, rows: &[Row], integrators: &[Integrator]) -> Option<Summary> {
    let pt = curve(rows, Integrator::Pt);
    let &(_, target, _, _) = pt.last()?;
    let pt_budget = rows.iter().filter(|r| r.integrator == Integrator::Pt).map(|r| r.budget).fold(0.0, f64::max);
    let reach = integrators
        .iter()
        .map(|&i| {
            let pts: Vec<(f64, f64)> = curve(rows, i).iter().map(|p| (p.0, p.1)).collect();
            (i, time_to_error(&pts, target))
        })
        .collect();
    Some(Summary { scene: scene.to_string(), target, pt_budget, reach })
}

/// The summary as a Markdown table.
pub fn summary_table(sums: &[Summary]) -> String {
    let fmt = |r: &Option<Reach>| match r {
        Some(Reach::Interpolated(s)) => format!("{s:.2} s"),
        Some(Reach::Extrapolated(s)) => format!("~{s:.2} s (extrapolated)"),
        None => "-".into(),
    };
    let mut s = String::from("| scene | PT error at its longest budget | PT time | BDPT time | MLT time | PT / BDPT | PT / MLT |\n|---|---|---|---|---|---|---|\n");
    for m in sums {
        let get = |kind: Integrator| m.reach.iter().find(|(k, _)| *k == kind).and_then(|(_, r)| *r);
        let (pt, bd, ml) = (get(Integrator::Pt), get(Integrator::Bdpt), get(Integrator::Mlt));
        let ratio = |x: Option<Reach>| match (pt, x) {
            (Some(p), Some(x)) => format!("x{:.2}", p.seconds() / x.seconds()),
            _ => "-".into(),
        };
        let _ = writeln!(
            s,
            "| {} | {:.3e} (at {} s) | {} | {} | {} | {} | {} |",
            m.scene,
            m.target,
            m.pt_budget,
            fmt(&pt),
            fmt(&bd),
            fmt(&ml),
            ratio(bd),
            ratio(ml)
        );
    }
    s
}

/// Writes `dir/summary.md` (the time-to-error table, the convergence table and the spread over
/// seeds) for the scenes' rows, each with its reference's estimated error, and prints them.
pub fn write_summary(
    dir: &Path,
    scenes: &[(String, Option<f64>, Vec<Row>)],
    integrators: &[Integrator],
) -> anyhow::Result<()> {
    let sums: Vec<Summary> = scenes.iter().filter_map(|(name, _, rows)| summarize(name, rows, integrators)).collect();
    let table = summary_table(&sums);
    let slopes = slope_table(scenes, integrators);
    let spread = super::spread::spread_table(scenes, integrators);
    std::fs::write(dir.join("summary.md"), format!("{table}\n{slopes}\nspread over seeds:\n\n{spread}"))?;
    println!("time to reach the path tracer's error at its longest budget:\n{table}");
    println!(
        "log-log slope of the error from an eighth of the longest budget on (-1: the Monte Carlo rate):\n{slopes}"
    );
    println!("spread over seeds (mean relative MSE at the longest budget, largest over smallest seed):\n{spread}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use Integrator::{Mlt, Pt};

    #[test]
    fn interpolation_on_the_log_log_curve() {
        // Error 1/t: the time to reach 1/3 between t = 2 and t = 4 is exactly 3.
        let pts = [(1.0, 1.0), (2.0, 0.5), (4.0, 0.25), (8.0, 0.125)];
        match time_to_error(&pts, 1.0 / 3.0) {
            Some(Reach::Interpolated(t)) => assert!((t - 3.0).abs() < 1e-9, "{t}"),
            r => panic!("{r:?}"),
        }
        // A point on the curve is found exactly.
        assert!((time_to_error(&pts, 0.25).unwrap().seconds() - 4.0).abs() < 1e-9);
        // Already below at the first budget, and never reached: extrapolated along 1/t.
        assert_eq!(time_to_error(&pts, 2.0), Some(Reach::Extrapolated(0.5)));
        assert_eq!(time_to_error(&pts, 0.0625), Some(Reach::Extrapolated(16.0)));
        // The first crossing counts on a curve that is not monotone.
        let bumpy = [(1.0, 1.0), (2.0, 0.2), (4.0, 0.4), (8.0, 0.1)];
        assert!(time_to_error(&bumpy, 0.3).unwrap().seconds() < 2.0);
        assert_eq!(time_to_error(&[], 1.0), None);
        assert_eq!(time_to_error(&pts, 0.0), None);
    }

    #[test]
    fn slopes_of_falling_and_flat_errors() {
        let falling: Vec<(f64, f64)> = [1.0, 2.0, 4.0, 8.0].iter().map(|&t| (t, 3.0 / t)).collect();
        assert!((log_slope(&falling, 0.0).unwrap() + 1.0).abs() < 1e-12);
        let flat: Vec<(f64, f64)> = [1.0, 2.0, 4.0].iter().map(|&t| (t, 0.5)).collect();
        assert!(log_slope(&flat, 0.0).unwrap().abs() < 1e-12);
        assert_eq!(log_slope(&falling, 8.0), None);
        assert_eq!(log_slope(&[(1.0, 0.0), (2.0, 1.0)], 0.0), None);
        let rows: Vec<Row> = [1.0, 2.0, 4.0, 8.0].iter().map(|&t| Row::example(Pt, t, 0, 1.0 / t)).collect();
        let table = slope_table(&[("s".into(), Some(1e-4), rows)], &[Pt]);
        assert!(table.contains("| s | 1.0e-4 | -1.00 |"), "{table}");
    }

    #[test]
    fn curve_averages_seeds_and_summary_finds_the_ratio() {
        let mut rows = Vec::new();
        for (b, e) in [(1.0, 0.8), (2.0, 0.4), (4.0, 0.2)] {
            rows.push(Row::example(Pt, b, 0, e * 0.9));
            rows.push(Row::example(Pt, b, 1, e * 1.1));
            // Four times less error at every budget: reaches pt's 4 s error at 1 s.
            rows.push(Row::example(Mlt, b, 0, e / 4.0));
        }
        let c = curve(&rows, Pt);
        assert_eq!(c.len(), 3);
        assert!((c[1].1 - 0.4).abs() < 1e-12 && (c[1].2 - 0.1).abs() < 1e-12 && c[1].3 == 20.0);
        let s = summarize("s", &rows, &[Pt, Mlt]).unwrap();
        assert!((s.target - 0.2).abs() < 1e-12);
        assert_eq!(s.pt_budget, 4.0);
        let mlt = s.reach[1].1.unwrap();
        assert!((mlt.seconds() - 1.0).abs() < 1e-9, "{mlt:?}");
        let table = summary_table(&[s]);
        assert!(table.contains("| s | 2.000e-1 (at 4 s) | 4.00 s |"), "{table}");
        assert!(table.contains("x4.00"), "{table}");
        assert!(summarize("s", &rows[..0], &[Pt]).is_none());
    }
}
