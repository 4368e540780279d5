//! `caustic trade refs`: reference images for the speed-versus-accuracy benchmark.
//!
//! Each reference is the mean of `--batches` independent renders (different seeds, equal time), so
//! its own error can be estimated from their spread: the variance of the mean of K batches is the
//! batches' sample variance over K. The estimate is reported in the reference's relative-MSE units
//! (`pathspace::film::metrics`), i.e. the noise floor below which the benchmark cannot resolve error.

use crate::integrator::Integrator;
use anyhow::Context;
use pathspace::color::{luminance, Rgb};
use pathspace::film::{read_exr, write_exr};
use pathspace::integrators::manifold::ManifoldSettings;
use pathspace::integrators::{PassBudget, PassPlan};
use pathspace::scene::Scene;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Options of `caustic trade refs`.
#[derive(clap::Args, Debug, Clone)]
pub struct RefsArgs {
    /// Scenes to render references of (each written as `<out-dir>/<scene name>.exr` and `.txt`).
    #[arg(required = true)]
    pub scenes: Vec<PathBuf>,
    /// Folder of the references.
    #[arg(long, default_value = "scenes/refs")]
    pub out_dir: PathBuf,
    /// Total seconds per scene, split evenly over the batches.
    #[arg(long, default_value_t = 120.0)]
    pub time: f64,
    /// Independent batches (seeds) per scene; at least 2, for the error estimate.
    #[arg(long, default_value_t = 8)]
    pub batches: u32,
    /// Integrator of the references (mlt batches are weighted by their mutations).
    #[arg(long, value_enum, default_value_t = Integrator::Bdpt)]
    pub integrator: Integrator,
    /// Image width in pixels (the height keeps the scene's aspect), as `caustic trade run --width`.
    #[arg(long, default_value_t = 128)]
    pub width: u32,
    /// Bootstrap samples per target of each mlt batch (a larger bootstrap makes each batch's
    /// normalisation b more precise).
    #[arg(long, default_value_t = metropolis::MltSettings::default().bootstrap)]
    pub bootstrap: usize,
}

/// The mean of independent batches, weighted by their sample counts, and the estimated relative MSE
/// of that mean: per pixel and channel, sum_k w_k² (x_k - mean)² · K / (K - 1) (the variance of a
/// weighted mean, with Bessel's correction), over (mean² + 0.01), averaged.
pub fn combine_batches(batches: &[(Vec<Rgb>, u32)]) -> anyhow::Result<(Vec<Rgb>, f64)> {
    anyhow::ensure!(batches.len() >= 2, "need at least 2 batches to estimate an error, got {}", batches.len());
    let n = batches[0].0.len();
    anyhow::ensure!(batches.iter().all(|(b, _)| b.len() == n), "batches of different sizes");
    let total: f64 = batches.iter().map(|(_, s)| *s as f64).sum();
    anyhow::ensure!(total > 0.0, "batches with no samples");
    let k = batches.len() as f64;
    let mut mean = vec![Rgb::ZERO; n];
    let mut rel = 0.0f64;
    for (i, m) in mean.iter_mut().enumerate() {
        for c in 0..3 {
            let mu: f64 = batches.iter().map(|(b, s)| b[i][c] as f64 * *s as f64 / total).sum();
            let var: f64 =
                batches.iter().map(|(b, s)| (*s as f64 / total).powi(2) * (b[i][c] as f64 - mu).powi(2)).sum::<f64>()
                    * k
                    / (k - 1.0);
            m[c] = mu as f32;
            rel += var / (mu * mu + 0.01);
        }
    }
    Ok((mean, rel / (3.0 * n as f64)))
}

/// The estimated relative MSE recorded in a reference's `.txt` (`estimated_rel_mse = ...`), if any.
pub fn recorded_error(exr: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(exr.with_extension("txt")).ok()?;
    text.lines().find_map(|l| l.strip_prefix("estimated_rel_mse = ")).and_then(|v| v.trim().parse().ok())
}

/// Renders and writes the references.
pub fn run(a: &RefsArgs) -> anyhow::Result<()> {
    anyhow::ensure!(a.batches >= 2, "--batches must be at least 2, got {}", a.batches);
    anyhow::ensure!(a.time > 0.0, "--time must be > 0, got {}", a.time);
    std::fs::create_dir_all(&a.out_dir).with_context(|| format!("creating {}", a.out_dir.display()))?;
    for path in &a.scenes {
        let scene = super::trade::load_at_width(path, a.width)?;
        let name = super::trade::scene_name(path);
        let (w, h) = (scene.camera.width, scene.camera.height);
        let start = Instant::now();
        let (batches, dropped) = render_batches(a, &scene)?;
        let wall = start.elapsed().as_secs_f64();
        let (mean, err) = combine_batches(&batches)?;
        let exr = a.out_dir.join(format!("{name}.exr"));
        write_exr(&exr, w, h, &mean)?;
        let total: u64 = batches.iter().map(|(_, s)| *s as u64).sum();
        let record = Record { path, scene: &scene, batches: &batches, mean: &mean, err, wall, dropped };
        std::fs::write(exr.with_extension("txt"), record.text(a)?)?;
        println!(
            "{name}: {total} {} in {wall:.1} s, estimated relative MSE {err:.3e}, {dropped} dropped -> {}",
            if a.integrator == Integrator::Mlt { "mutations/pixel" } else { "spp" },
            exr.display()
        );
    }
    Ok(())
}

/// One batch of a reference: its image and its samples (or mutations) per pixel.
type Batch = (Vec<Rgb>, u32);

/// The batches of one scene, and the samples dropped over all of them.
fn render_batches(a: &RefsArgs, scene: &Scene) -> anyhow::Result<(Vec<Batch>, u64)> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let per_batch = a.time / a.batches as f64;
    let mut batches = Vec::new();
    let mut dropped = 0;
    for k in 0..a.batches {
        let seed = 0x5eed_0000 + k as u64;
        if a.integrator == Integrator::Mlt {
            let settings = metropolis::MltSettings { seed, bootstrap: a.bootstrap, ..Default::default() };
            let budget = metropolis::render::Budget::Time(Duration::from_secs_f64(per_batch));
            let run = super::mlt_for(scene, budget, metropolis::MltTarget::Multiplexed, settings)?;
            let per_pixel = run.mutations / (w as u64 * h as u64).max(1);
            dropped += run.dropped;
            batches.push((run.image, per_pixel.min(u32::MAX as u64) as u32));
            continue;
        }
        let plan = PassPlan::new(PassBudget::Time(Duration::from_secs_f64(per_batch)), seed);
        let state = a.integrator.render_pixels(scene, plan)?.state;
        dropped += state.sums.dropped();
        batches.push((state.image(), state.done));
    }
    Ok((batches, dropped))
}

/// What a reference's `.txt` records.
struct Record<'a> {
    path: &'a Path,
    scene: &'a Scene,
    batches: &'a [Batch],
    mean: &'a [Rgb],
    err: f64,
    wall: f64,
    dropped: u64,
}

impl Record<'_> {
    /// The `.txt` beside the reference: how it was made, and its estimated error.
    fn text(&self, a: &RefsArgs) -> anyhow::Result<String> {
        let (w, h) = (self.scene.camera.width, self.scene.camera.height);
        let per_batch = a.time / a.batches as f64;
        let spp: Vec<String> = self.batches.iter().map(|(_, s)| s.to_string()).collect();
        let total: u64 = self.batches.iter().map(|(_, s)| *s as u64).sum();
        let lum = self.mean.iter().map(|p| luminance(*p) as f64).sum::<f64>() / self.mean.len() as f64;
        let mlt = a.integrator == Integrator::Mlt;
        let mut t = String::new();
        writeln!(t, "# reference of {} ({w}x{h})", self.path.display())?;
        writeln!(t, "command = {}", std::env::args().collect::<Vec<_>>().join(" "))?;
        writeln!(t, "integrator = {}", a.integrator)?;
        // As render_batches renders: pt and BDPT resolve the scene's switch, mlt runs without.
        let manifold = !mlt && ManifoldSettings::resolve(self.scene.settings.manifold, self.scene).enabled;
        writeln!(t, "manifold = {} ({})", self.scene.settings.manifold, if manifold { "on" } else { "off" })?;
        writeln!(t, "max_depth = {}", self.scene.settings.max_depth)?;
        if mlt {
            writeln!(t, "bootstrap = {} samples per target and batch", a.bootstrap)?;
        }
        writeln!(t, "threads = {}", rayon::current_num_threads())?;
        writeln!(t, "batches = {} (seeds 0x5eed0000 + k), {per_batch:.1} s each", a.batches)?;
        writeln!(t, "wall_seconds = {:.1}", self.wall)?;
        let unit = if mlt { "mutations_per_pixel" } else { "samples_per_pixel" };
        writeln!(t, "{unit} = {total} (per batch: {})", spp.join(", "))?;
        writeln!(t, "dropped_samples = {}", self.dropped)?;
        writeln!(t, "mean_luminance = {lum:.6}")?;
        writeln!(t, "# relative MSE of the mean against the converged image, estimated from the batches' spread")?;
        writeln!(t, "estimated_rel_mse = {:.4e}", self.err)?;
        Ok(t)
    }
}

/// Reads a reference EXR of the scene's size.
pub fn read_reference(path: &Path, w: u32, h: u32) -> anyhow::Result<Vec<Rgb>> {
    let (rw, rh, px) = read_exr(path).map_err(anyhow::Error::msg)?;
    anyhow::ensure!((rw, rh) == (w, h), "{} is {rw}x{rh}, the scene renders {w}x{h}", path.display());
    Ok(px)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_mean_and_spread() {
        // Two equal batches at 1 and 3: mean 2, variance of the mean ((1-2)² + (3-2)²)/4 * 2 = 1.
        let a = vec![Rgb::splat(1.0); 4];
        let b = vec![Rgb::splat(3.0); 4];
        let (m, e) = combine_batches(&[(a.clone(), 10), (b, 10)]).unwrap();
        assert!(m.iter().all(|p| (p.x - 2.0).abs() < 1e-6));
        assert!((e - 1.0 / 4.01).abs() < 1e-9, "{e}");
        // Identical batches have no spread.
        let (_, e) = combine_batches(&[(a.clone(), 3), (a.clone(), 5)]).unwrap();
        assert_eq!(e, 0.0);
        // Weights follow the sample counts.
        let (m, _) = combine_batches(&[(a, 1), (vec![Rgb::splat(5.0); 4], 3)]).unwrap();
        assert!((m[0].x - 4.0).abs() < 1e-6);
        assert!(combine_batches(&[(vec![Rgb::ZERO; 4], 1)]).is_err());
    }
}
