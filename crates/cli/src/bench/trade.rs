//! `caustic trade`: speed versus accuracy. For each scene and each integrator (path tracer, BDPT,
//! MLT), a ladder of time budgets over several seeds; each render's relative MSE and mean-luminance
//! error against the scene's reference (`caustic trade refs`), the samples or mutations it ran, a CSV
//! and a log-log plot per scene, and a summary: the time each integrator needs to reach the path
//! tracer's error at the longest budget, interpolated on the log-log curve, and the ratio. Every scene
//! renders at `--width` (128) pixels wide. For the longest budget it also prints where each
//! integrator's error lies (dark, middle, bright third of the pixels) and writes
//! `<scene>-errors.png`: the reference and each integrator's image, and each one's error map below
//! (the images themselves as `<scene>-<integrator>-<budget>s.exr`).

use super::refs::{read_reference, recorded_error, RefsArgs};
use anyhow::Context;
use pathspace::film::metrics;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, PixelEstimator, Progress};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of `caustic trade`.
#[derive(clap::Args, Debug, Clone)]
pub struct TradeArgs {
    #[command(subcommand)]
    pub action: TradeAction,
}

/// What `caustic trade` does.
#[derive(clap::Subcommand, Debug, Clone)]
pub enum TradeAction {
    /// Render the references (mean of independent batches, with an error estimate).
    Refs(RefsArgs),
    /// Run the ladder of time budgets and write CSVs, plots and the summary.
    Run(RunArgs),
    /// Rebuild the summary from the CSVs of a folder (after rerunning some scenes on their own).
    Summary(super::resummarize::SummaryArgs),
}

/// Options of `caustic trade run`.
#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// Scenes to measure.
    #[arg(default_values = SUITE)]
    pub scenes: Vec<PathBuf>,
    /// Image width in pixels the scenes are rendered at (the height keeps the scene's aspect).
    #[arg(long, default_value_t = 128)]
    pub width: u32,
    /// Time budgets in seconds, comma-separated.
    #[arg(long, default_value = "1,2,4,8,16,32")]
    pub budgets: String,
    /// Seeds per budget.
    #[arg(long, default_value_t = 3)]
    pub seeds: u32,
    /// Integrators, comma-separated (pt, bdpt, mlt).
    #[arg(long, default_value = "pt,bdpt,mlt")]
    pub integrators: String,
    /// Folders searched in order for `<scene name>.exr` references.
    #[arg(long, value_delimiter = ',', default_value = "scenes/refs,out/bench-refs")]
    pub refs: Vec<PathBuf>,
    /// Output folder: `<scene>.csv`, `<scene>.svg`, `summary.md`.
    #[arg(long, default_value = "out/trade")]
    pub out_dir: PathBuf,
    /// What the mlt integrator's chains explore, as `caustic render --mlt-target`.
    #[arg(long, default_value_t = metropolis::MltTarget::default(), value_parser = crate::mlt::target_parser())]
    pub mlt_target: metropolis::MltTarget,
}

/// The scene suite, in the order of scenes/README.md.
pub const SUITE: [&str; 7] = [
    "scenes/cornell-diffuse.ron",
    "scenes/cornell-caustics.ron",
    "scenes/point-caustic.ron",
    "scenes/pool.ron",
    "scenes/door.ron",
    "scenes/ring.ron",
    "scenes/glossy-caustics.ron",
];

/// Loads a scene and sets its image to `width` pixels wide, the height keeping its aspect (at least
/// one pixel): the benchmark measures every scene at one small size.
pub fn load_at_width(path: &std::path::Path, width: u32) -> anyhow::Result<pathspace::scene::Scene> {
    anyhow::ensure!(width >= 1, "--width must be at least 1");
    let mut scene = pathspace::scene::load_scene(path)?;
    let (w, h) = (scene.camera.width as u64, scene.camera.height as u64);
    scene.camera.height = ((h * width as u64 + w / 2) / w).max(1) as u32;
    scene.camera.width = width;
    Ok(scene)
}

/// Runs `caustic trade`.
pub fn run(a: &TradeArgs) -> anyhow::Result<()> {
    match &a.action {
        TradeAction::Refs(r) => super::refs::run(r),
        TradeAction::Run(r) => run_ladder(r),
        TradeAction::Summary(r) => super::resummarize::run(r),
    }
}

/// A scene file's name without folder and extension.
pub fn scene_name(path: &Path) -> String {
    path.file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned())
}

/// Parses a comma-separated ladder of positive, finite seconds, sorted ascending without repeats.
pub fn parse_budgets(text: &str) -> anyhow::Result<Vec<f64>> {
    let mut v = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let s: f64 = part.parse().with_context(|| format!("budget {part:?} is not a number"))?;
        anyhow::ensure!(s.is_finite() && s > 0.0, "budget {part:?} must be a positive number of seconds");
        v.push(s);
    }
    anyhow::ensure!(!v.is_empty(), "no budgets in {text:?}");
    v.sort_by(f64::total_cmp);
    v.dedup();
    Ok(v)
}

/// Parses the integrator list.
pub fn parse_integrators(text: &str) -> anyhow::Result<Vec<String>> {
    let v: Vec<String> = text.split(',').map(|s| s.trim().to_lowercase()).filter(|s| !s.is_empty()).collect();
    for i in &v {
        anyhow::ensure!(matches!(i.as_str(), "pt" | "bdpt" | "mlt"), "unknown integrator {i:?} (pt, bdpt, mlt)");
    }
    anyhow::ensure!(!v.is_empty(), "no integrators in {text:?}");
    Ok(v)
}

/// One render of the ladder.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub scene: String,
    pub integrator: String,
    pub budget: f64,
    pub seed: u64,
    /// Wall time of the render, including MLT's bootstrap and direct pass.
    pub seconds: f64,
    /// Samples per pixel (pt, bdpt) or mutations per pixel (mlt).
    pub work_per_pixel: f64,
    pub rel_mse: f64,
    pub mean_lum: f64,
    pub ref_mean_lum: f64,
}

impl Row {
    /// Mean luminance relative to the reference's, minus one.
    pub fn lum_error(&self) -> f64 {
        if self.ref_mean_lum > 0.0 {
            self.mean_lum / self.ref_mean_lum - 1.0
        } else {
            f64::NAN
        }
    }
}

/// The CSV header.
pub const CSV_HEADER: &str =
    "scene,integrator,budget_s,seed,seconds,work_per_pixel,work_unit,rel_mse,mean_lum,ref_mean_lum,lum_rel_error";

/// The rows as CSV text, header first.
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let unit = if r.integrator == "mlt" { "mutations" } else { "spp" };
        let _ = writeln!(
            s,
            "{},{},{},{},{:.4},{:.3},{unit},{:.6e},{:.6e},{:.6e},{:.6e}",
            r.scene,
            r.integrator,
            r.budget,
            r.seed,
            r.seconds,
            r.work_per_pixel,
            r.rel_mse,
            r.mean_lum,
            r.ref_mean_lum,
            r.lum_error()
        );
    }
    s
}

/// One integrator's curve: (mean seconds, mean relative MSE, mean |luminance error|, mean work per
/// pixel) per budget, over the seeds, in ascending budget order.
pub fn curve(rows: &[Row], integrator: &str) -> Vec<(f64, f64, f64, f64)> {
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

/// Renders one scene with one integrator for `seconds`: the image and the work per pixel.
fn render_for(
    scene: &pathspace::scene::Scene,
    integrator: &str,
    mlt_target: metropolis::MltTarget,
    seconds: f64,
    seed: u64,
) -> anyhow::Result<(Vec<pathspace::color::Rgb>, f64)> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let depth = scene.settings.max_depth;
    let pt = PathTracer { settings: PtSettings { max_depth: depth, ..PtSettings::default() } };
    let bdpt = Bdpt { settings: BdptSettings { max_depth: depth } };
    let est: &dyn PixelEstimator = match integrator {
        "pt" => &pt,
        "bdpt" => &bdpt,
        _ => {
            let settings = metropolis::MltSettings { seed, ..Default::default() };
            let budget = metropolis::render::Budget::Time(std::time::Duration::from_secs_f64(seconds));
            let run = super::mlt_for(scene, budget, mlt_target, settings)?;
            return Ok((run.image, run.mutations as f64 / (w as f64 * h as f64)));
        }
    };
    // Passes of one sample per pixel, so a budget ends within one pass of its time (the renderer's
    // own passes are sized for throughput and can run ten times a short budget).
    let mut film = pathspace::film::Film::new(w, h);
    let start = Instant::now();
    let mut done = 0u32;
    while done == 0 || start.elapsed().as_secs_f64() < seconds {
        render_pass(scene, est, seed, done, 1, &mut film, &Progress::default()).context("render cancelled")?;
        done += 1;
    }
    let s = 1.0 / done as f64;
    Ok((film.image(s, s), done as f64))
}

fn find_reference(dirs: &[PathBuf], name: &str) -> anyhow::Result<PathBuf> {
    dirs.iter().map(|d| d.join(format!("{name}.exr"))).find(|p| p.exists()).with_context(|| {
        let list: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
        format!("no reference {name}.exr in {} (render one with `caustic trade refs`)", list.join(", "))
    })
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
pub fn slope_table(scenes: &[(String, Option<f64>, Vec<Row>)], integrators: &[String]) -> String {
    let mut s = String::from("| scene | reference error |");
    for i in integrators {
        let _ = write!(s, " {} slope | {} luminance error |", i.to_uppercase(), i.to_uppercase());
    }
    s.push('\n');
    s.push_str(&"|---".repeat(2 + 2 * integrators.len()));
    s.push_str("|\n");
    for (scene, floor, rows) in scenes {
        let top = rows.iter().map(|r| r.budget).fold(0.0, f64::max);
        let _ = write!(s, "| {scene} | {} |", floor.map_or("-".into(), |e| format!("{e:.1e}")));
        for i in integrators {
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
    pub reach: Vec<(String, Option<Reach>)>,
}

/// The summary of one scene's rows: the path tracer's error at its longest budget and the time each
/// integrator needs to reach it.
pub fn summarize(scene: &str, rows: &[Row], integrators: &[String]) -> Option<Summary> {
    let pt = curve(rows, "pt");
    let &(_, target, _, _) = pt.last()?;
    let pt_budget = rows.iter().filter(|r| r.integrator == "pt").map(|r| r.budget).fold(0.0, f64::max);
    let reach = integrators
        .iter()
        .map(|i| {
            let pts: Vec<(f64, f64)> = curve(rows, i).iter().map(|p| (p.0, p.1)).collect();
            (i.clone(), time_to_error(&pts, target))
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
        let get = |name: &str| m.reach.iter().find(|(n, _)| n == name).and_then(|(_, r)| *r);
        let (pt, bd, ml) = (get("pt"), get("bdpt"), get("mlt"));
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

fn run_ladder(a: &RunArgs) -> anyhow::Result<()> {
    let budgets = parse_budgets(&a.budgets)?;
    let integrators = parse_integrators(&a.integrators)?;
    anyhow::ensure!(a.seeds >= 1, "--seeds must be at least 1");
    std::fs::create_dir_all(&a.out_dir).with_context(|| format!("creating {}", a.out_dir.display()))?;
    // Check every scene and reference before spending minutes on the first.
    let mut jobs = Vec::new();
    for path in &a.scenes {
        let scene = load_at_width(path, a.width)?;
        let name = scene_name(path);
        let ref_path = find_reference(&a.refs, &name)?;
        let reference = read_reference(&ref_path, scene.camera.width, scene.camera.height)?;
        jobs.push((name, scene, ref_path, reference));
    }
    println!(
        "caustic trade: budgets {budgets:?} s, {} seed(s), integrators {} (mlt target {:?}), {} thread(s)",
        a.seeds,
        integrators.join(","),
        a.mlt_target,
        rayon::current_num_threads()
    );
    let mut all_rows = Vec::new();
    for (name, scene, ref_path, reference) in &jobs {
        let floor = recorded_error(ref_path).map_or("not recorded".into(), |e| format!("{e:.2e}"));
        println!("\n{name}: reference {} (its estimated relative MSE {floor})", ref_path.display());
        let mut rows = Vec::new();
        // The first seed's image at the longest budget, per integrator, for the error pictures.
        let mut longest: Vec<Vec<pathspace::color::Rgb>> = Vec::new();
        let top = budgets.iter().copied().fold(0.0, f64::max);
        for integ in &integrators {
            for &budget in &budgets {
                for k in 0..a.seeds {
                    let seed = 1000 + k as u64;
                    let t = Instant::now();
                    let (img, work) = render_for(scene, integ, a.mlt_target, budget, seed)?;
                    let seconds = t.elapsed().as_secs_f64();
                    let m = metrics::compare(&img, reference);
                    let row = Row {
                        scene: name.clone(),
                        integrator: integ.clone(),
                        budget,
                        seed,
                        seconds,
                        work_per_pixel: work,
                        rel_mse: m.rel_mse,
                        mean_lum: m.mean_lum_a,
                        ref_mean_lum: m.mean_lum_b,
                    };
                    println!(
                        "  {integ:<4} {budget:>5} s seed {seed}: {seconds:6.2} s, {work:9.1} {}/pixel, relative MSE {:.4e}, luminance {:+.2}%",
                        if integ == "mlt" { "mutations" } else { "samples" },
                        m.rel_mse,
                        100.0 * row.lum_error()
                    );
                    rows.push(row);
                    if k == 0 && budget == top {
                        let [dark, mid, bright] = super::errors::error_by_brightness(&img, reference);
                        println!(
                            "    share of its relative MSE in the dark / middle / bright third of the pixels: {:.0}% / {:.0}% / {:.0}%",
                            100.0 * dark,
                            100.0 * mid,
                            100.0 * bright
                        );
                        let exr = a.out_dir.join(format!("{name}-{integ}-{top}s.exr"));
                        pathspace::film::write_exr(&exr, scene.camera.width, scene.camera.height, &img)?;
                        longest.push(img);
                    }
                }
            }
        }
        std::fs::write(a.out_dir.join(format!("{name}.csv")), csv(&rows))?;
        let svg = a.out_dir.join(format!("{name}.svg"));
        super::plot::error_vs_time(&svg, name, &rows, &integrators)?;
        println!("  wrote {} and {}", a.out_dir.join(format!("{name}.csv")).display(), svg.display());
        let pictures = a.out_dir.join(format!("{name}-errors.png"));
        let views: Vec<&[pathspace::color::Rgb]> = longest.iter().map(|v| v.as_slice()).collect();
        super::errors::write_side_by_side(&pictures, scene.camera.width, scene.camera.height, reference, &views)?;
        println!(
            "  wrote {}: reference, then {} after {top} s (seed 1000); below, each one's per-pixel relative error (one scale: the largest RMS error is mid grey)",
            pictures.display(),
            integrators.join(", ")
        );
        all_rows.push((name.clone(), recorded_error(ref_path), rows));
    }
    println!();
    write_summary(&a.out_dir, &all_rows, &integrators)
}

/// Writes `dir/summary.md` (the time-to-error table and the convergence table) for the scenes'
/// rows, each with its reference's estimated error, and prints both.
pub fn write_summary(
    dir: &Path,
    scenes: &[(String, Option<f64>, Vec<Row>)],
    integrators: &[String],
) -> anyhow::Result<()> {
    let sums: Vec<Summary> = scenes.iter().filter_map(|(name, _, rows)| summarize(name, rows, integrators)).collect();
    let table = summary_table(&sums);
    let slopes = slope_table(scenes, integrators);
    std::fs::write(dir.join("summary.md"), format!("{table}\n{slopes}"))?;
    println!("time to reach the path tracer's error at its longest budget:\n{table}");
    println!(
        "log-log slope of the error from an eighth of the longest budget on (-1: the Monte Carlo rate):\n{slopes}"
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(integrator: &str, budget: f64, seed: u64, err: f64) -> Row {
        Row {
            scene: "s".into(),
            integrator: integrator.into(),
            budget,
            seed,
            seconds: budget,
            work_per_pixel: 10.0 * budget,
            rel_mse: err,
            mean_lum: 1.1,
            ref_mean_lum: 1.0,
        }
    }

    #[test]
    fn budgets_parse_sort_and_reject_bad_values() {
        assert_eq!(parse_budgets("4, 1,2,2").unwrap(), vec![1.0, 2.0, 4.0]);
        assert_eq!(parse_budgets("0.5").unwrap(), vec![0.5]);
        for bad in ["", "1,x", "0", "-1", "inf", "nan"] {
            assert!(parse_budgets(bad).is_err(), "{bad:?} accepted");
        }
        assert_eq!(parse_integrators("PT, mlt").unwrap(), vec!["pt", "mlt"]);
        assert!(parse_integrators("pt,vcm").is_err());
    }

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
        let rows: Vec<Row> = [1.0, 2.0, 4.0, 8.0].iter().map(|&t| row("pt", t, 0, 1.0 / t)).collect();
        let table = slope_table(&[("s".into(), Some(1e-4), rows)], &["pt".into()]);
        assert!(table.contains("| s | 1.0e-4 | -1.00 |"), "{table}");
    }

    #[test]
    fn curve_averages_seeds_and_summary_finds_the_ratio() {
        let mut rows = Vec::new();
        for (b, e) in [(1.0, 0.8), (2.0, 0.4), (4.0, 0.2)] {
            rows.push(row("pt", b, 0, e * 0.9));
            rows.push(row("pt", b, 1, e * 1.1));
            // Four times less error at every budget: reaches pt's 4 s error at 1 s.
            rows.push(row("mlt", b, 0, e / 4.0));
        }
        let c = curve(&rows, "pt");
        assert_eq!(c.len(), 3);
        assert!((c[1].1 - 0.4).abs() < 1e-12 && (c[1].2 - 0.1).abs() < 1e-12 && c[1].3 == 20.0);
        let s = summarize("s", &rows, &["pt".into(), "mlt".into()]).unwrap();
        assert!((s.target - 0.2).abs() < 1e-12);
        assert_eq!(s.pt_budget, 4.0);
        let mlt = s.reach[1].1.unwrap();
        assert!((mlt.seconds() - 1.0).abs() < 1e-9, "{mlt:?}");
        let table = summary_table(&[s]);
        assert!(table.contains("| s | 2.000e-1 (at 4 s) | 4.00 s |"), "{table}");
        assert!(table.contains("x4.00"), "{table}");
        assert!(summarize("s", &rows[..0], &["pt".into()]).is_none());
    }

    #[test]
    fn csv_has_a_header_and_one_line_per_row() {
        let rows = [row("pt", 1.0, 3, 0.5), row("mlt", 2.0, 4, 0.25)];
        let text = csv(&rows);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert_eq!(lines[0], CSV_HEADER);
        let cols = CSV_HEADER.split(',').count();
        assert!(lines.iter().all(|l| l.split(',').count() == cols));
        assert!(lines[1].starts_with("s,pt,1,3,1.0000,10.000,spp,5.000000e-1,"), "{}", lines[1]);
        assert!(lines[2].contains(",mutations,2.500000e-1,"), "{}", lines[2]);
        assert!(lines[1].ends_with(",1.000000e-1"), "{}", lines[1]);
    }

    #[test]
    fn error_metric_over_a_ladder_falls_with_less_noise() {
        // Images of a reference plus noise of amplitude 1/sqrt(budget): the metric must fall 2x per
        // doubling of the budget.
        let reference = vec![pathspace::color::Rgb::splat(1.0); 64];
        let errs: Vec<f64> = [1.0f32, 2.0, 4.0]
            .iter()
            .map(|b| {
                let img: Vec<_> = reference
                    .iter()
                    .enumerate()
                    .map(|(i, p)| *p + if i % 2 == 0 { 1.0 } else { -1.0 } / b.sqrt())
                    .collect();
                metrics::compare(&img, &reference).rel_mse
            })
            .collect();
        assert!((errs[0] / errs[1] - 2.0).abs() < 1e-4 && (errs[1] / errs[2] - 2.0).abs() < 1e-4, "{errs:?}");
    }
}
