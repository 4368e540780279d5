//! `caustic trade`: speed versus accuracy. For each scene and each integrator (path tracer, BDPT,
//! MLT, each with specular manifold sampling as the scene says or forced on or off: [`Variant`]), a
//! ladder of time budgets over several seeds; each render's relative MSE and mean-luminance error
//! against the scene's reference (`caustic trade refs`), the samples or mutations it ran, a CSV
//! and a log-log plot per scene, and a summary: the time each integrator needs to reach the path
//! tracer's error at the longest budget, interpolated on the log-log curve, and the ratio. Every scene
//! renders at `--width` (128) pixels wide. For the longest budget it also prints where each
//! integrator's error lies (dark, middle, bright third of the pixels) and writes
//! `<scene>-errors.png`: the reference and each integrator's image, and each one's error map below
//! (the images themselves as `<scene>-<integrator>-<budget>s.exr`).
//!
//! This file holds the ladder (the renders over the budgets and seeds, and their CSV rows);
//! [`super::summary`] makes the tables of `summary.md` from the rows.

use super::refs::{read_reference, recorded_error, RefsArgs};
use super::variant::Variant;
use crate::integrator::Integrator;
use anyhow::Context;
use pathspace::color::Rgb;
use pathspace::film::metrics;
use pathspace::integrators::{PassBudget, PassPlan, PassSize};
use pathspace::scene::Scene;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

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
    /// Seeds per budget (the summary gives the spread over them: largest over smallest error).
    #[arg(long, default_value_t = 5)]
    pub seeds: u32,
    /// Integrators, comma-separated: pt, bdpt, mlt, each with specular manifold sampling as the
    /// scene's render.manifold says (Auto by default, resolved as `caustic render` resolves it),
    /// or with `-manifold` (On) or `-nomanifold` (Off) appended, e.g. `pt,bdpt,bdpt-nomanifold`.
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
pub const SUITE: [&str; 8] = [
    "scenes/cornell-diffuse.ron",
    "scenes/cornell-caustics.ron",
    "scenes/point-caustic.ron",
    "scenes/pool.ron",
    "scenes/door.ron",
    "scenes/ring.ron",
    "scenes/glossy-caustics.ron",
    "scenes/water-tank.ron",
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

/// One render of the ladder.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub scene: String,
    /// The integrator and its manifold switch.
    pub integrator: Variant,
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

#[cfg(test)]
impl Row {
    /// A row of scene `s` whose render took its budget, ran 10 samples (or mutations) per pixel per
    /// second and came out 10% too bright.
    pub fn example(integrator: impl Into<Variant>, budget: f64, seed: u64, err: f64) -> Row {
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
}

/// The CSV header.
pub const CSV_HEADER: &str =
    "scene,integrator,budget_s,seed,seconds,work_per_pixel,work_unit,rel_mse,mean_lum,ref_mean_lum,lum_rel_error";

/// The rows as CSV text, header first.
pub fn csv(rows: &[Row]) -> String {
    let mut s = String::from(CSV_HEADER);
    s.push('\n');
    for r in rows {
        let unit = r.integrator.work_unit();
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

/// Renders one scene with one integrator for `seconds`: the image and the work per pixel.
fn render_for(
    scene: &Scene,
    integrator: Variant,
    mlt_target: metropolis::MltTarget,
    seconds: f64,
    seed: u64,
) -> anyhow::Result<(Vec<Rgb>, f64)> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    if integrator.integrator == Integrator::Mlt {
        let settings = metropolis::MltSettings { seed, ..Default::default() };
        let budget = metropolis::render::Budget::Time(Duration::from_secs_f64(seconds));
        let manifold = integrator.settings(scene);
        let run = super::mlt::mlt_with_manifold(scene, budget, mlt_target, settings, manifold)?;
        return Ok((run.image, run.mutations as f64 / (w as f64 * h as f64)));
    }
    // Passes of one sample per pixel, so a budget ends within one pass of its time (the renderer's
    // own passes are sized for throughput and can run ten times a short budget).
    let budget = PassBudget::Time(Duration::from_secs_f64(seconds));
    let plan = PassPlan { pass: PassSize::Fixed(1), ..PassPlan::new(budget, seed) };
    let state = integrator.render_pixels(scene, plan)?.state;
    Ok((state.image(), state.done as f64))
}

fn find_reference(dirs: &[PathBuf], name: &str) -> anyhow::Result<PathBuf> {
    dirs.iter().map(|d| d.join(format!("{name}.exr"))).find(|p| p.exists()).with_context(|| {
        let list: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
        format!("no reference {name}.exr in {} (render one with `caustic trade refs`)", list.join(", "))
    })
}

/// The integrators' names joined by `sep`.
fn names(integrators: &[Variant], sep: &str) -> String {
    integrators.iter().map(|i| i.name()).collect::<Vec<_>>().join(sep)
}

/// One scene of the ladder, with its reference.
struct Job {
    name: String,
    scene: Scene,
    ref_path: PathBuf,
    reference: Vec<Rgb>,
}

fn run_ladder(a: &RunArgs) -> anyhow::Result<()> {
    let budgets = parse_budgets(&a.budgets)?;
    let integrators = Variant::parse_list(&a.integrators)?;
    anyhow::ensure!(a.seeds >= 1, "--seeds must be at least 1");
    std::fs::create_dir_all(&a.out_dir).with_context(|| format!("creating {}", a.out_dir.display()))?;
    // Check every scene and reference before spending minutes on the first.
    let mut jobs = Vec::new();
    for path in &a.scenes {
        let scene = load_at_width(path, a.width)?;
        let name = scene_name(path);
        let ref_path = find_reference(&a.refs, &name)?;
        let reference = read_reference(&ref_path, scene.camera.width, scene.camera.height)?;
        jobs.push(Job { name, scene, ref_path, reference });
    }
    println!(
        "caustic trade: budgets {budgets:?} s, {} seed(s), integrators {} (mlt target {:?}), {} thread(s)",
        a.seeds,
        names(&integrators, ","),
        a.mlt_target,
        rayon::current_num_threads()
    );
    let mut all_rows = Vec::new();
    for job in &jobs {
        let rows = run_scene(a, job, &budgets, &integrators)?;
        all_rows.push((job.name.clone(), recorded_error(&job.ref_path), rows));
    }
    println!();
    super::summary::write_summary(&a.out_dir, &all_rows, &integrators)
}

/// The ladder of one scene: every integrator, budget and seed; writes its CSV, its plot, the images
/// at the longest budget and the error pictures.
fn run_scene(a: &RunArgs, job: &Job, budgets: &[f64], integrators: &[Variant]) -> anyhow::Result<Vec<Row>> {
    let Job { name, scene, ref_path, reference } = job;
    let floor = recorded_error(ref_path).map_or("not recorded".into(), |e| format!("{e:.2e}"));
    println!("\n{name}: reference {} (its estimated relative MSE {floor})", ref_path.display());
    let switches: Vec<String> =
        integrators.iter().map(|v| format!("{v} {}", if v.settings(scene).enabled { "on" } else { "off" })).collect();
    println!("  manifold sampling: {}", switches.join(", "));
    let mut rows = Vec::new();
    // The first seed's image at the longest budget, per integrator, for the error pictures.
    let mut longest: Vec<Vec<Rgb>> = Vec::new();
    let top = budgets.iter().copied().fold(0.0, f64::max);
    for &integ in integrators {
        for &budget in budgets {
            for k in 0..a.seeds {
                let seed = 1000 + k as u64;
                let (row, img) = render_row(a, job, integ, budget, seed)?;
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
    super::plot::error_vs_time(&svg, name, &rows, integrators)?;
    println!("  wrote {} and {}", a.out_dir.join(format!("{name}.csv")).display(), svg.display());
    let pictures = a.out_dir.join(format!("{name}-errors.png"));
    let views: Vec<&[Rgb]> = longest.iter().map(|v| v.as_slice()).collect();
    super::errors::write_side_by_side(&pictures, scene.camera.width, scene.camera.height, reference, &views)?;
    println!(
        "  wrote {}: reference, then {} after {top} s (seed 1000); below, each one's per-pixel relative error (one scale: the largest RMS error is mid grey)",
        pictures.display(),
        names(integrators, ", ")
    );
    Ok(rows)
}

/// One render of the ladder, measured against the reference and printed: its row and its image.
fn render_row(a: &RunArgs, job: &Job, integ: Variant, budget: f64, seed: u64) -> anyhow::Result<(Row, Vec<Rgb>)> {
    let t = Instant::now();
    let (img, work) = render_for(&job.scene, integ, a.mlt_target, budget, seed)?;
    let seconds = t.elapsed().as_secs_f64();
    let m = metrics::compare(&img, &job.reference);
    let row = Row {
        scene: job.name.clone(),
        integrator: integ,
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
        if integ.integrator == Integrator::Mlt { "mutations" } else { "samples" },
        m.rel_mse,
        100.0 * row.lum_error()
    );
    Ok((row, img))
}

#[cfg(test)]
mod tests {
    use super::*;
    use Integrator::{Mlt, Pt};

    #[test]
    fn budgets_parse_sort_and_reject_bad_values() {
        assert_eq!(parse_budgets("4, 1,2,2").unwrap(), vec![1.0, 2.0, 4.0]);
        assert_eq!(parse_budgets("0.5").unwrap(), vec![0.5]);
        for bad in ["", "1,x", "0", "-1", "inf", "nan"] {
            assert!(parse_budgets(bad).is_err(), "{bad:?} accepted");
        }
        assert_eq!(Integrator::parse_list("PT, mlt").unwrap(), vec![Pt, Mlt]);
        assert!(Integrator::parse_list("pt,vcm").is_err());
    }

    #[test]
    fn csv_has_a_header_and_one_line_per_row() {
        let rows = [Row::example(Pt, 1.0, 3, 0.5), Row::example(Mlt, 2.0, 4, 0.25)];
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
