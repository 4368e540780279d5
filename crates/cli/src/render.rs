//! `caustic render`: load a scene, render it on threads to a sample count or a time budget, and write
//! the EXR and the PNG preview; a render stopped before its total leaves a checkpoint that `--resume`
//! continues from to the image of one uninterrupted render ([`crate::checkpoint`]).

pub(crate) mod manifold;
mod pixels;
pub mod shard;

use crate::checkpoint::{self, Fingerprint, Payload};
use crate::integrator::Integrator;
use crate::interrupt::Interrupt;
use anyhow::{bail, Context, Result};
use clap::Args;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings, ManifoldBdpt};
use pathspace::integrators::manifold::{ManifoldMode, ManifoldSettings};
use pathspace::integrators::PassBudget;
use pathspace::scene::{load_scene_with, LoadOptions, RenderSettings, Scene};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Arguments of `caustic render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file (RON).
    pub scene: PathBuf,
    /// Output EXR (the name must end in `.exr`); the PNG preview is written beside it with the same
    /// name.
    #[arg(short, long, default_value = "out.exr")]
    pub output: PathBuf,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = Integrator::Pt)]
    pub integrator: Integrator,
    /// Samples per pixel (overrides the scene's `render.spp`).
    #[arg(long, conflicts_with = "time")]
    pub spp: Option<u32>,
    /// Render for this many seconds instead of a sample count.
    #[arg(long)]
    pub time: Option<f64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Seed of every random number (overrides the scene's `render.seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Longest path, in bounces (overrides the scene's `render.max_depth`). A path of depth D
    /// scatters D times and has D + 1 segments: 1 is direct light only, 2 adds one indirect bounce;
    /// light seen directly (depth 0) is always counted. Mitsuba's `max_depth` and Tungsten's
    /// `max_bounces` count segments: their N is `--max-depth` N - 1 here.
    #[arg(long)]
    pub max_depth: Option<u32>,
    /// Exposure of the PNG preview in stops.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Debug mode of `--integrator bdpt`: write, into this folder, the MIS-weighted and the unweighted
    /// image of every strategy (s, t) up to depth 5, and their sum to the output.
    #[arg(long, value_name = "DIR")]
    pub strategies: Option<PathBuf>,
    /// Let mesh paths leave the scene file's folder (absolute paths, `..` past the folder, symbolic
    /// links pointing outside). Refused by default, so a scene file cannot read arbitrary files.
    #[arg(long)]
    pub allow_outside_paths: bool,
    /// Memory the render's image buffers may take, in MiB (default: half the machine's memory, or
    /// 8 GiB when it cannot be read). A render that would need more is refused before it starts.
    #[arg(long, value_name = "MIB")]
    pub max_memory_mib: Option<u64>,
    /// Continue the render whose checkpoint (`<output>` with extension `ckpt`, written when a render
    /// stops before its total) lies beside the output, to `--spp` samples per pixel or
    /// `--mutations-per-pixel` in all (the same image, bit for bit, as one uninterrupted render), or for
    /// `--time` more seconds. Every setting that shapes the image must be the checkpoint's.
    #[arg(long)]
    pub resume: bool,
    /// Sample the caustics of every light with a position through mirrors and glass by specular
    /// manifold sampling (`render.manifold: On`; overrides the scene's setting, whose default Auto
    /// takes point and spot lights and small area lights, in `mlt` the small area lights alone);
    /// with `--integrator mlt` the class of paths it renders leaves the chains' path targets for
    /// the direct pass or chains of its own (`--manifold-pass`).
    #[arg(long, conflicts_with = "no_manifold")]
    pub manifold: bool,
    /// No specular manifold sampling (`render.manifold: Off`; overrides the scene's setting).
    #[arg(long)]
    pub no_manifold: bool,
    /// Metropolis settings.
    #[command(flatten)]
    pub mlt: crate::mlt::MltArgs,
}

/// How a render ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// It did all the work asked for.
    Complete,
    /// A signal stopped it; the image of the work completed (if any) was written.
    Interrupted,
}

/// The PNG written beside an EXR.
pub fn png_path(exr: &Path) -> PathBuf {
    exr.with_extension("png")
}

/// Refuses an output whose name does not end in `.exr` (any case): the image is always written as
/// OpenEXR, and its PNG preview beside it under the `.png` name, so `-o out.jpg` or `-o out.png`
/// would put EXR bytes under another format's name (or the preview over the image).
pub fn check_exr_name(path: &Path) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("exr") => Ok(()),
        _ => bail!(
            "output {}: the image is written as OpenEXR, so its name must end in .exr (a PNG preview is written beside it as {})",
            path.display(),
            png_path(&path.with_extension("exr")).display()
        ),
    }
}

/// Fails early when an output file cannot be created (creating its folder if needed).
pub fn check_writable(path: &Path) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.exists() {
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot write {}: cannot create folder {}", path.display(), dir.display()))?;
    }
    if !dir.is_dir() {
        bail!("cannot write {}: {} is not a folder", path.display(), dir.display());
    }
    if path.is_dir() {
        bail!("cannot write {}: it is a folder", path.display());
    }
    let probe = dir.join(format!(".caustic-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"").with_context(|| format!("cannot write {}", path.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Everything a checkpoint of this render must share with it (see [`crate::checkpoint`]).
fn fingerprint(a: &RenderArgs, scene_bytes: &[u8], seed: u64, max_depth: u32, w: u32, h: u32) -> Fingerprint {
    let f = Fingerprint::default()
        .with("scene file contents (FNV-1a)", format!("{:016x}", crate::mlt::shard::fnv1a(scene_bytes)))
        .with("integrator", a.integrator)
        .with("seed", seed)
        .with("max depth", max_depth)
        .with("resolution", format!("{w}x{h}"));
    if a.integrator != Integrator::Mlt {
        // A shard's checkpoint holds its share of the passes of one sample count.
        return match &a.mlt.shard {
            Some(sh) => f
                .with("shard", sh.replace(' ', ""))
                .with("samples per pixel", a.spp.map_or("scene".into(), |n| n.to_string())),
            None => f,
        };
    }
    let m = &a.mlt;
    let f = f
        .with("mlt target", m.mlt_target)
        .with("chains", m.chains)
        .with("bootstrap", m.bootstrap)
        .with("large step probability", m.large_step_prob)
        .with("sigma", m.sigma)
        .with("direct ratio", m.direct_ratio)
        .with("shard", m.shard.as_deref().unwrap_or("none").replace(' ', ""));
    // A pilot that sizes the bootstrap (none keeps the fingerprint it always had).
    let f = match m.bootstrap_pilot {
        0 => f,
        p => f
            .with("bootstrap pilot", p)
            .with("bootstrap max share", m.bootstrap_max_share)
            .with("bootstrap cap", m.bootstrap_cap),
    };
    // Multiplexed chains keep the fingerprint they always had (Kelemen's weights added when on).
    if m.mlt_estimator == metropolis::Estimator::Chains {
        return if m.kelemen_weights { f.with("kelemen weights", true) } else { f };
    }
    if m.mlt_estimator == metropolis::Estimator::Selective {
        let f = f
            .with("mlt estimator", m.mlt_estimator)
            .with("selective threshold", m.selective_threshold)
            .with("selective base share", m.selective_base_share)
            .with("selective pilot share", m.selective_pilot_share);
        // The chains' base keeps the fingerprint it always had.
        if m.selective_base == metropolis::render::selective_bdpt::SelectiveBase::Chains {
            return f;
        }
        return f.with("selective base", m.selective_base).with("selective bdpt ratio", m.selective_bdpt_ratio);
    }
    f.with("mlt estimator", m.mlt_estimator)
        .with("erpt chain length", m.erpt_chain_length)
        .with("erpt max chains", m.erpt_max_chains)
        .with("erpt chains per seed", m.erpt_chains_per_seed)
}

/// A render's scene and settings, checked, with the checkpoint it resumes from.
struct Setup {
    scene: Scene,
    /// The scene's settings with the command line's overrides.
    settings: RenderSettings,
    /// Manifold sampling as `settings.manifold` resolves in the scene (pt and BDPT).
    manifold: ManifoldSettings,
    /// Samples per pixel in all; None with `--time`.
    spp: Option<u32>,
    /// `--time`.
    time: Option<Duration>,
    print: Fingerprint,
    ckpt_path: PathBuf,
    /// The checkpoint's payload with `--resume`.
    resumed: Option<Payload>,
}

impl Setup {
    /// When the pixel passes end: at the sample count, or after `--time`.
    fn pass_budget(&self) -> PassBudget {
        match (self.spp, self.time) {
            (Some(n), _) => PassBudget::Samples(n),
            (None, t) => PassBudget::Time(t.unwrap_or_default()),
        }
    }
}

/// Renders and writes the images.
pub fn run(a: &RenderArgs) -> Result<Outcome> {
    let s = setup(a)?;
    let pool = thread_pool(a.threads)?;
    let budget = crate::limits::memory_budget(a.max_memory_mib)?;
    crate::limits::check_film(&s.scene, budget)?;
    if let Some(dir) = &a.strategies {
        run_strategies(a, &s, dir, &pool)?;
        return Ok(Outcome::Complete);
    }
    describe(a, &s.scene);
    if let Some(line) = manifold::coverage(&s.scene, s.settings.manifold, &s.manifold) {
        eprintln!("{line}");
        let point_lights = s.scene.lights.iter().any(|l| l.is_delta() && !l.is_infinite());
        if a.integrator == Integrator::Mlt && s.settings.manifold == ManifoldMode::Auto && point_lights {
            eprintln!(
                "  (Auto in mlt leaves point and spot lights to the chains, which cannot render the paths from them \
                 that only manifold sampling connects, such as a caustic seen through glass: they are absent \
                 from this image; --manifold takes them too)"
            );
        }
    }
    if a.integrator == Integrator::Mlt {
        return run_mlt(a, s, budget, &pool);
    }
    pixels::run(a, s, &pool)
}

/// Loads the scene, checks the arguments and the outputs, applies the overrides, and reads and
/// checks the checkpoint with `--resume`.
fn setup(a: &RenderArgs) -> Result<Setup> {
    let options = LoadOptions { allow_outside_paths: a.allow_outside_paths, ..LoadOptions::default() };
    let scene = load_scene_with(&a.scene, &options)?;
    check_exr_name(&a.output)?;
    check_writable(&a.output)?;
    check_writable(&png_path(&a.output))?;
    if let Some(t) = a.time {
        if !(t.is_finite() && t > 0.0) {
            bail!("--time must be a positive number of seconds, got {t}");
        }
    }
    if a.spp == Some(0) {
        bail!("--spp must be at least 1");
    }
    let mut settings = scene.settings;
    if let Some(d) = a.max_depth {
        settings.max_depth = d;
    }
    if let Some(s) = a.seed {
        settings.seed = s;
    }
    settings.manifold = manifold_mode(a, settings.manifold);
    let manifold = a.integrator.manifold_settings(settings.manifold, &scene);
    let spp = if a.time.is_some() { None } else { Some(a.spp.unwrap_or(settings.spp)) };
    let time = a.time.map(Duration::from_secs_f64);
    let (w, h) = (scene.camera.width, scene.camera.height);
    let scene_bytes = std::fs::read(&a.scene).with_context(|| format!("cannot read {}", a.scene.display()))?;
    let mut print = fingerprint(a, &scene_bytes, settings.seed, settings.max_depth, w, h);
    if manifold.enabled {
        // On keeps the entry it always had; Auto's choice of lights follows from the scene file.
        print =
            if manifold.auto { print.with("manifold sampling", "auto") } else { print.with("manifold sampling", true) };
        if a.integrator == Integrator::Mlt && a.mlt.manifold_pass != metropolis::ManifoldPass::Direct {
            print = print.with("manifold pass", a.mlt.manifold_pass);
        }
    }
    for (name, hash) in crate::inputs::hashes(&scene)? {
        print = print.with(&crate::inputs::entry_name(&name), format!("{hash:016x}"));
    }
    let ckpt_path = checkpoint::path(&a.output);
    if a.resume && a.strategies.is_some() {
        bail!("--strategies cannot be resumed");
    }
    let resumed = if a.resume {
        let c = checkpoint::read(&ckpt_path)?;
        print.check(&c.fingerprint, &ckpt_path)?;
        Some(c.payload)
    } else {
        None
    };
    Ok(Setup { scene, settings, manifold, spp, time, print, ckpt_path, resumed })
}

/// The scene's `render.manifold` with the command line's override: `--manifold` On, `--no-manifold`
/// Off.
fn manifold_mode(a: &RenderArgs, scene: ManifoldMode) -> ManifoldMode {
    match (a.manifold, a.no_manifold) {
        (true, _) => ManifoldMode::On,
        (_, true) => ManifoldMode::Off,
        _ => scene,
    }
}

/// The worker threads: `--threads`, or one per core.
fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            bail!("--threads must be at least 1");
        }
        pool = pool.num_threads(n);
    }
    pool.build().context("cannot start worker threads")
}

/// `--strategies DIR`: the image of every bidirectional strategy ([`crate::strategies`]).
fn run_strategies(a: &RenderArgs, s: &Setup, dir: &Path, pool: &rayon::ThreadPool) -> Result<()> {
    if a.integrator != Integrator::Bdpt {
        bail!("--strategies needs --integrator bdpt");
    }
    if s.time.is_some() {
        bail!("--strategies renders a sample count; use --spp instead of --time");
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    check_writable(&dir.join("s0_t2_weighted.exr"))?;
    let bdpt = ManifoldBdpt {
        bdpt: Bdpt { settings: BdptSettings { max_depth: s.settings.max_depth } },
        manifold: s.manifold,
    };
    let out = crate::strategies::Outputs {
        spp: s.spp.unwrap_or(s.settings.spp),
        seed: s.settings.seed,
        dir,
        output: &a.output,
        exposure: a.exposure,
    };
    crate::strategies::run(&s.scene, &bdpt, &out, pool)
}

/// Prints the scene's size, primitives, BVH and lights, and warns of a scene without light or far
/// from the origin.
fn describe(a: &RenderArgs, scene: &Scene) {
    let bvh = scene.geometry.bvh_stats();
    eprintln!(
        "{}: {}x{}, {} primitives, BVH built in {:.1} ms, {} lights, {} degenerate triangles dropped",
        a.scene.display(),
        scene.camera.width,
        scene.camera.height,
        bvh.primitives,
        bvh.build_time.as_secs_f64() * 1e3,
        scene.lights.len(),
        scene.dropped_triangles
    );
    if scene.lights.is_empty() {
        eprintln!("warning: the scene has no light; the image will be black");
    }
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(w) = crate::precision::far_from_origin(&scene.geometry.bounds()) {
        eprintln!("{w}");
    }
}

/// `--integrator mlt`: the Metropolis render ([`crate::mlt::run`]).
fn run_mlt(a: &RenderArgs, s: Setup, budget: u64, pool: &rayon::ThreadPool) -> Result<Outcome> {
    let Setup { scene, settings, manifold, time, print, ckpt_path, resumed, .. } = s;
    if a.spp.is_some() {
        bail!("--integrator mlt takes --mutations-per-pixel (or --time), not --spp");
    }
    let interrupt = Interrupt::install();
    let resume = match resumed {
        Some(Payload::Mlt(m)) => Some(m),
        Some(Payload::Film(_)) => bail!("{} is not a Metropolis checkpoint", ckpt_path.display()),
        None => None,
    };
    let job = crate::mlt::Job {
        scene: &scene,
        scene_path: &a.scene,
        max_depth: settings.max_depth,
        seed: settings.seed,
        manifold,
        time,
        output: &a.output,
        shard: a.mlt.shard.is_some(),
        exposure: a.exposure,
        quiet: a.quiet,
        interrupt: &interrupt,
        memory_budget: budget,
        checkpoint: crate::mlt::Checkpointing { path: &ckpt_path, fingerprint: &print, resume },
    };
    crate::mlt::run(&job, &a.mlt, pool)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_in_mlt_takes_the_small_area_lights_and_leaves_point_lights_to_the_chains() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let load = |name: &str| load_scene_with(&root.join(name), &LoadOptions::default()).unwrap();
        let (point, pool) = (load("point-caustic.ron"), load("pool.ron"));
        assert!(!Integrator::Mlt.manifold_settings(ManifoldMode::Auto, &point).enabled);
        assert!(Integrator::Pt.manifold_settings(ManifoldMode::Auto, &point).covers(&point, 0));
        assert!(Integrator::Mlt.manifold_settings(ManifoldMode::On, &point).covers(&point, 0));
        let m = Integrator::Mlt.manifold_settings(ManifoldMode::Auto, &pool);
        assert!(m.enabled && (0..pool.lights.len()).any(|i| m.covers(&pool, i)));
        assert_eq!(m, ManifoldSettings { delta_lights: false, ..ManifoldSettings::auto() });
    }
}
