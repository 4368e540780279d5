//! The summary of `caustic trade` (`summary.md`), made from the ladder's rows: each integrator's
//! curve of error against time, the time it needs to reach the path tracer's error at its longest
//! budget (interpolated on the log-log curve, or extrapolated along 1 / time), the ratios, and the
//! log-log slope of each curve, and the spread of the error over the seeds ([`super::spread`]).
//! With integrators run with manifold sampling forced off (`bdpt-nomanifold`, see
//! [`super::variant`]), one more table: their error over the others'.

use super::spread::seed_spread;
use super::trade::Row;
use super::variant::{Switch, Variant};
use std::fmt::Write as _;
use std::path::Path;

/// One integrator's curve: (mean seconds, mean relative MSE, mean |luminance error|, mean work per
/// pixel) per budget, over the seeds, in ascending budget order.
pub fn curve(rows: &[Row], integrator: Variant) -> Vec<(f64, f64, f64, f64)> {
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
pub fn slope_table(scenes: &[(String, Option<f64>, Vec<Row>)], integrators: &[Variant]) -> String {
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
    pub reach: Vec<(Variant, Option<Reach>)>,
}

/// The summary of one scene's rows: the path tracer's error (`pt`, manifold sampling as the scene
/// says) at its longest budget and the time each integrator needs to reach it.
pub fn summarize(scene: &str, rows: &[Row], integrators: &[Variant]) -> Option<Summary> {
    let pt = curve(rows, Variant::PT);
    let &(_, target, _, _) = pt.last()?;
    let pt_budget = rows.iter().filter(|r| r.integrator == Variant::PT).map(|r| r.budget).fold(0.0, f64::max);
    let reach = integrators
        .iter()
        .map(|&i| {
            let pts: Vec<(f64, f64)> = curve(rows, i).iter().map(|p| (p.0, p.1)).collect();
            (i, time_to_error(&pts, target))
        })
        .collect();
    Some(Summary { scene: scene.to_string(), target, pt_budget, reach })
}

/// The summary as a Markdown table: the path tracer's error, then each integrator's time to reach
/// it (`integrators` order, the path tracer's own first), then the path tracer's time over each
/// other integrator's.
pub fn summary_table(sums: &[Summary], integrators: &[Variant]) -> String {
    let fmt = |r: &Option<Reach>| match r {
        Some(Reach::Interpolated(s)) => format!("{s:.2} s"),
        Some(Reach::Extrapolated(s)) => format!("~{s:.2} s (extrapolated)"),
        None => "-".into(),
    };
    let mut columns = vec![Variant::PT];
    columns.extend(integrators.iter().copied().filter(|&i| i != Variant::PT));
    let upper = |i: &Variant| i.name().to_uppercase();
    let mut s = String::from("| scene | PT error at its longest budget |");
    for i in &columns {
        let _ = write!(s, " {} time |", upper(i));
    }
    for i in &columns[1..] {
        let _ = write!(s, " PT / {} |", upper(i));
    }
    let _ = writeln!(s, "\n{}|", "|---".repeat(2 * columns.len() + 1));
    for m in sums {
        let get = |kind: Variant| m.reach.iter().find(|(k, _)| *k == kind).and_then(|(_, r)| *r);
        let pt = get(Variant::PT);
        let _ = write!(s, "| {} | {:.3e} (at {} s) |", m.scene, m.target, m.pt_budget);
        for &i in &columns {
            let _ = write!(s, " {} |", fmt(&get(i)));
        }
        for &i in &columns[1..] {
            let _ = match (pt, get(i)) {
                (Some(p), Some(x)) => write!(s, " x{:.2} |", p.seconds() / x.seconds()),
                _ => write!(s, " - |"),
            };
        }
        s.push('\n');
    }
    s
}

/// With manifold sampling forced off for some integrators (`-nomanifold`): per scene, each such
/// integrator's mean relative MSE at its longest budget over each other integrator's, i.e. how many
/// times lower the error is with manifold sampling as the scene has it (or forced on). None when no
/// integrator runs with it off, or no other one.
pub fn manifold_table(scenes: &[(String, Option<f64>, Vec<Row>)], integrators: &[Variant]) -> Option<String> {
    let off: Vec<Variant> = integrators.iter().copied().filter(|i| i.manifold == Switch::Off).collect();
    let others: Vec<Variant> = integrators.iter().copied().filter(|i| i.manifold != Switch::Off).collect();
    if off.is_empty() || others.is_empty() {
        return None;
    }
    let mut s = String::from("| scene |");
    let pairs: Vec<(Variant, Variant)> = off.iter().flat_map(|&o| others.iter().map(move |&x| (o, x))).collect();
    for (o, x) in &pairs {
        let _ = write!(s, " {} / {} |", o.name().to_uppercase(), x.name().to_uppercase());
    }
    let _ = writeln!(s, "\n{}|", "|---".repeat(pairs.len() + 1));
    for (scene, _, rows) in scenes {
        let _ = write!(s, "| {scene} |");
        for &(o, x) in &pairs {
            let _ = match (seed_spread(rows, o), seed_spread(rows, x)) {
                (Some(a), Some(b)) if b.mean > 0.0 => {
                    write!(s, " x{:.1} ({:.2e} / {:.2e} at {} s) |", a.mean / b.mean, a.mean, b.mean, b.budget)
                }
                _ => write!(s, " - |"),
            };
        }
        s.push('\n');
    }
    Some(s)
}

/// The caption of [`manifold_table`] in the summary.
const MANIFOLD_CAPTION: &str =
    "manifold sampling forced off: each -nomanifold integrator's mean relative MSE at the longest budget over each other's";

/// Writes `dir/summary.md` (the time-to-error table, the convergence table and the spread over
/// seeds) for the scenes' rows, each with its reference's estimated error, and prints them.
pub fn write_summary(
    dir: &Path,
    scenes: &[(String, Option<f64>, Vec<Row>)],
    integrators: &[Variant],
) -> anyhow::Result<()> {
    let sums: Vec<Summary> = scenes.iter().filter_map(|(name, _, rows)| summarize(name, rows, integrators)).collect();
    let table = summary_table(&sums, integrators);
    let slopes = slope_table(scenes, integrators);
    let spread = super::spread::spread_table(scenes, integrators);
    let manifold = manifold_table(scenes, integrators);
    let off = manifold.as_ref().map_or(String::new(), |t| format!("\n{MANIFOLD_CAPTION}:\n\n{t}"));
    std::fs::write(dir.join("summary.md"), format!("{table}\n{slopes}\nspread over seeds:\n\n{spread}{off}"))?;
    println!("time to reach the path tracer's error at its longest budget:\n{table}");
    println!(
        "log-log slope of the error from an eighth of the longest budget on (-1: the Monte Carlo rate):\n{slopes}"
    );
    println!("spread over seeds (mean relative MSE at the longest budget, largest over smallest seed):\n{spread}");
    if let Some(t) = manifold {
        println!("{MANIFOLD_CAPTION}:\n{t}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Integrator::{Bdpt, Mlt, Pt};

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
        let table = slope_table(&[("s".into(), Some(1e-4), rows)], &[Pt.into()]);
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
        let c = curve(&rows, Pt.into());
        assert_eq!(c.len(), 3);
        assert!((c[1].1 - 0.4).abs() < 1e-12 && (c[1].2 - 0.1).abs() < 1e-12 && c[1].3 == 20.0);
        let s = summarize("s", &rows, &[Pt.into(), Mlt.into()]).unwrap();
        assert!((s.target - 0.2).abs() < 1e-12);
        assert_eq!(s.pt_budget, 4.0);
        let mlt = s.reach[1].1.unwrap();
        assert!((mlt.seconds() - 1.0).abs() < 1e-9, "{mlt:?}");
        let table = summary_table(&[s], &[Pt.into(), Mlt.into()]);
        assert!(table.contains("| s | 2.000e-1 (at 4 s) | 4.00 s |"), "{table}");
        assert!(table.contains("x4.00"), "{table}");
        assert!(
            table.starts_with(
                "| scene | PT error at its longest budget | PT time | MLT time | PT / MLT |\n|---|---|---|---|---|\n"
            ),
            "{table}"
        );
        assert!(summarize("s", &rows[..0], &[Pt.into()]).is_none());
    }

    #[test]
    fn manifold_table_divides_the_error_without_by_the_error_with() {
        let off: Variant = "bdpt-nomanifold".parse().unwrap();
        let mut rows = Vec::new();
        for seed in 0..2 {
            rows.push(Row::example(Pt, 32.0, seed, 0.01));
            rows.push(Row::example(Bdpt, 32.0, seed, 0.05));
            rows.push(Row::example(off, 32.0, seed, 0.5 + 0.2 * seed as f64));
            rows.push(Row::example(off, 16.0, seed, 9.0));
        }
        let scenes = [("s".to_string(), None, rows)];
        let list = [Pt.into(), Bdpt.into(), off];
        let t = manifold_table(&scenes, &list).unwrap();
        assert!(t.starts_with("| scene | BDPT-NOMANIFOLD / PT | BDPT-NOMANIFOLD / BDPT |\n|---|---|---|\n"), "{t}");
        assert!(t.contains("| s | x60.0 (6.00e-1 / 1.00e-2 at 32 s) | x12.0 (6.00e-1 / 5.00e-2 at 32 s) |"), "{t}");
        assert!(manifold_table(&scenes, &list[..2]).is_none());
        let sums: Vec<Summary> = scenes.iter().filter_map(|(n, _, r)| summarize(n, r, &list)).collect();
        let table = summary_table(&sums, &list);
        assert!(table.contains("| BDPT-NOMANIFOLD time | PT / BDPT | PT / BDPT-NOMANIFOLD |"), "{table}");
    }
}
