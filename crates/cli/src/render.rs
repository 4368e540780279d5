//! `caustic render`: load a scene, render it on threads to a sample count or a time budget, and write
//! the EXR and the PNG preview; a render stopped before its total leaves a checkpoint that `--resume`
//! continues from to the image of one uninterrupted render ([`crate::checkpoint`]).

use crate::checkpoint::{self, Checkpoint, Fingerprint, Payload};
use crate::interrupt::Interrupt;
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use pathspace::film::{write_exr, write_png, Film};
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, PixelEstimator, Progress, RayStats};
use pathspace::scene::{load_scene_with, LoadOptions, Scene};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// Which integrator renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum IntegratorKind {
    /// Unidirectional path tracing with next-event estimation and MIS: the unbiased baseline.
    Pt,
    /// Bidirectional path tracing: every connection strategy, MIS-weighted.
    Bdpt,
    /// Primary-sample-space Metropolis over bidirectional paths, calibrated to the path tracer.
    Mlt,
}

/// Arguments of `caustic render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// The scene file (RON).
    pub scene: PathBuf,
    /// Output EXR; the PNG preview is written beside it with the same name.
    #[arg(short, long, default_value = "out.exr")]
    pub output: PathBuf,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorKind::Pt)]
    pub integrator: IntegratorKind,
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
    /// Largest number of bounces (overrides the scene's `render.max_depth`).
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

/// Pixel samples a pass aims at: 2^17, a fraction of a second for BDPT at typical speed, so a time
/// budget is kept closely and an interrupt (which discards the pass under way) loses little work.
const PASS_SAMPLES: u64 = 1 << 17;

/// Samples per pixel of a pass: about [`PASS_SAMPLES`] pixel samples, at least 1 and at most 64. A
/// function of the image size alone: passes start at multiples of it (the last one cut short at the
/// total), so an interrupted render's completed passes are exactly those of a `--spp` render of the
/// same count, and a resumed render's passes land on the same sample indices as a straight one's
/// (the film then adds the same per-pass sums in the same order, bit for bit).
fn pass_size(pixels: u64) -> u32 {
    (PASS_SAMPLES / pixels.max(1)).clamp(1, 64) as u32
}

/// Runs `estimator` to `spp` samples or for `time`; returns the film, the samples per pixel done and
/// the rays traced.
pub fn render_with(
    scene: &Scene,
    estimator: &dyn PixelEstimator,
    seed: u64,
    spp: Option<u32>,
    time: Option<Duration>,
    progress: &Progress,
) -> (Film, u32, RayStats) {
    let film = Film::new(scene.camera.width, scene.camera.height);
    render_from(scene, estimator, seed, film, 0, spp, time, progress, &mut |_, _| {})
}

/// [`render_with`] continued from `film` holding samples `0..done` of every pixel (`done` a multiple
/// of the pass size, or the total): runs to `spp` samples in all, or for `time` (at least one pass).
/// `after_pass` sees the film and the samples done after each pass.
pub fn render_from(
    scene: &Scene,
    estimator: &dyn PixelEstimator,
    seed: u64,
    mut film: Film,
    mut done: u32,
    spp: Option<u32>,
    time: Option<Duration>,
    progress: &Progress,
    after_pass: &mut dyn FnMut(&Film, u32),
) -> (Film, u32, RayStats) {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let pass = pass_size(w as u64 * h as u64);
    let start = Instant::now();
    let first = done;
    let mut rays = RayStats::default();
    loop {
        let count = match spp {
            Some(t) if done >= t => break,
            Some(t) => pass.min(t - done),
            None => pass,
        };
        if let Some(limit) = time {
            if start.elapsed() >= limit && done > first {
                break;
            }
        }
        match render_pass(scene, estimator, seed, done, count, &mut film, progress) {
            Some(r) => rays += r,
            None => break,
        }
        done += count;
        after_pass(&film, done);
    }
    (film, done, rays)
}

/// Everything a checkpoint of this render must share with it (see [`crate::checkpoint`]).
fn fingerprint(a: &RenderArgs, scene_bytes: &[u8], seed: u64, max_depth: u32, w: u32, h: u32) -> Fingerprint {
    let integrator = a.integrator.to_possible_value().map_or(String::new(), |v| v.get_name().to_string());
    let f = Fingerprint::default()
        .with("scene file contents (FNV-1a)", format!("{:016x}", crate::mlt::shard::fnv1a(scene_bytes)))
        .with("integrator", integrator)
        .with("seed", seed)
        .with("max depth", max_depth)
        .with("resolution", format!("{w}x{h}"));
    if a.integrator != IntegratorKind::Mlt {
        return f;
    }
    let m = &a.mlt;
    f.with("mlt target", m.mlt_target)
        .with("chains", m.chains)
        .with("bootstrap", m.bootstrap)
        .with("large step probability", m.large_step_prob)
        .with("sigma", m.sigma)
        .with("shard", m.shard.as_deref().unwrap_or("none").replace(' ', ""))
}

/// Renders and writes the images.
pub fn run(a: &RenderArgs) -> Result<Outcome> {
    let options = LoadOptions { allow_outside_paths: a.allow_outside_paths, ..LoadOptions::default() };
    let scene = load_scene_with(&a.scene, &options)?;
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
    let spp = if a.time.is_some() { None } else { Some(a.spp.unwrap_or(settings.spp)) };
    let time = a.time.map(Duration::from_secs_f64);
    let (w, h) = (scene.camera.width, scene.camera.height);
    let scene_bytes = std::fs::read(&a.scene).with_context(|| format!("cannot read {}", a.scene.display()))?;
    let print = fingerprint(a, &scene_bytes, settings.seed, settings.max_depth, w, h);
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

    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = a.threads {
        if n == 0 {
            bail!("--threads must be at least 1");
        }
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("cannot start worker threads")?;
    let budget = crate::limits::memory_budget(a.max_memory_mib)?;
    crate::limits::check_film(&scene, budget)?;
    let threads = pool.current_num_threads();

    if let Some(dir) = &a.strategies {
        if a.integrator != IntegratorKind::Bdpt {
            bail!("--strategies needs --integrator bdpt");
        }
        if time.is_some() {
            bail!("--strategies renders a sample count; use --spp instead of --time");
        }
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        check_writable(&dir.join("s0_t2_weighted.exr"))?;
        let bdpt = Bdpt { settings: BdptSettings { max_depth: settings.max_depth } };
        let spp = spp.unwrap_or(settings.spp);
        crate::strategies::run(&scene, &bdpt, spp, settings.seed, dir, &a.output, a.exposure, &pool)?;
        return Ok(Outcome::Complete);
    }

    let bvh = scene.geometry.bvh_stats();
    eprintln!(
        "{}: {}x{}, {} primitives, BVH built in {:.1} ms, {} lights, {} degenerate triangles dropped",
        a.scene.display(),
        w,
        h,
        bvh.primitives,
        bvh.build_time.as_secs_f64() * 1e3,
        scene.lights.len(),
        scene.dropped_triangles
    );
    if scene.lights.is_empty() {
        eprintln!("warning: the scene has no light; the image will be black");
    }
    if let Some(w) = crate::precision::far_from_origin(&scene.geometry.bounds()) {
        eprintln!("{w}");
    }

    if a.integrator == IntegratorKind::Mlt {
        if a.spp.is_some() {
            bail!("--integrator mlt takes --mutations-per-pixel (or --time), not --spp");
        }
        let interrupt = Interrupt::install();
        let resume = match resumed {
            Some(Payload::Mlt(m)) => Some(m),
            Some(Payload::Film { .. }) => bail!("{} is not a Metropolis checkpoint", ckpt_path.display()),
            None => None,
        };
        let job = crate::mlt::Job {
            scene: &scene,
            scene_path: &a.scene,
            max_depth: settings.max_depth,
            seed: settings.seed,
            time,
            output: &a.output,
            exposure: a.exposure,
            quiet: a.quiet,
            interrupt: &interrupt,
            memory_budget: budget,
            checkpoint: crate::mlt::Checkpointing { path: &ckpt_path, fingerprint: &print, resume },
        };
        return crate::mlt::run(&job, &a.mlt, &pool);
    }
    if a.mlt.shard.is_some() {
        bail!("--shard belongs to --integrator mlt");
    }
    let checkpoint_every = match a.mlt.snapshot_every {
        Some(s) if !(s.is_finite() && s > 0.0) => {
            bail!("--snapshot-every must be a positive number of seconds, got {s}")
        }
        s => s.map(Duration::from_secs_f64),
    };
    let pass = pass_size(w as u64 * h as u64);
    let (film0, done0) = match resumed {
        Some(Payload::Film { done, film }) => {
            if (film.width, film.height) != (w, h) {
                bail!("{} holds a {}x{} film, the scene is {w}x{h}", ckpt_path.display(), film.width, film.height);
            }
            if let Some(n) = spp.filter(|&n| done > n) {
                bail!("{} already holds {done} spp, more than --spp {n}", ckpt_path.display());
            }
            if done % pass != 0 && Some(done) != spp {
                bail!(
                    "{} holds {done} spp, not a whole number of passes of {pass}: it cannot be continued exactly",
                    ckpt_path.display()
                );
            }
            eprintln!("resuming from {} at {done} spp", ckpt_path.display());
            (film, done)
        }
        Some(Payload::Mlt(_)) => bail!("{} is a Metropolis checkpoint", ckpt_path.display()),
        None => (Film::new(w, h), 0),
    };

    let estimator: Box<dyn PixelEstimator> = match a.integrator {
        IntegratorKind::Pt => {
            Box::new(PathTracer { settings: PtSettings { max_depth: settings.max_depth, ..PtSettings::default() } })
        }
        IntegratorKind::Bdpt => Box::new(Bdpt { settings: BdptSettings { max_depth: settings.max_depth } }),
        IntegratorKind::Mlt => unreachable!("handled above"),
    };

    let progress = Progress::default();
    let interrupt = Interrupt::install();
    let pixels = w as u64 * h as u64;
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else if let Some(s) = spp {
        ProgressBar::new(pixels * s as u64)
    } else {
        ProgressBar::new((time.unwrap_or_default().as_secs_f64() * 10.0) as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {percent:>3}% {msg}")
            .expect("static template")
            .progress_chars("=> "),
    );
    let start = Instant::now();
    let scene_name = a.scene.display().to_string();
    let save = |film: &Film, done: u32| {
        let payload = Payload::Film { done, film: film.clone() };
        let c = Checkpoint { scene: scene_name.clone(), fingerprint: print.clone(), payload };
        checkpoint::write(&ckpt_path, &c)
    };
    let mut last_save = Instant::now();
    let mut periodic = |film: &Film, done: u32| {
        let due = checkpoint_every.is_some_and(|e| last_save.elapsed() >= e);
        if due && spp.is_none_or(|n| done < n) {
            if let Err(e) = save(film, done) {
                eprintln!("warning: {e:#}");
            }
            last_save = Instant::now();
        }
    };
    let (film, done, rays) = std::thread::scope(|s| {
        let worker = s.spawn(|| {
            pool.install(|| {
                let est = estimator.as_ref();
                render_from(&scene, est, settings.seed, film0, done0, spp, time, &progress, &mut periodic)
            })
        });
        while !worker.is_finished() {
            if interrupt.requested() {
                progress.cancel.store(true, Ordering::Relaxed);
            }
            let samples = progress.samples.load(Ordering::Relaxed) + pixels * done0 as u64;
            if spp.is_some() {
                bar.set_position(samples);
            } else {
                bar.set_position((start.elapsed().as_secs_f64() * 10.0) as u64);
            }
            bar.set_message(format!("{:.1} spp", samples as f64 / pixels as f64));
            std::thread::sleep(Duration::from_millis(100));
        }
        worker.join().expect("render thread panicked")
    });
    bar.finish_and_clear();
    let elapsed = start.elapsed().as_secs_f64();
    let interrupted = progress.cancel.load(Ordering::Relaxed);
    if interrupted && done == 0 {
        eprintln!("interrupted before the first pass finished: no sample completed, no image written");
        return Ok(Outcome::Interrupted);
    }

    let image = film.image(1.0 / done.max(1) as f64, 1.0 / done.max(1) as f64);
    write_exr(&a.output, w, h, &image)?;
    let png = png_path(&a.output);
    write_png(&png, w, h, &image, a.exposure)?;
    // A render short of its total (time budget, interrupt) leaves a checkpoint; a complete one removes
    // any stale checkpoint of this output.
    if spp.is_some_and(|n| done >= n) {
        let _ = std::fs::remove_file(&ckpt_path);
    } else {
        save(&film, done)?;
        eprintln!("wrote checkpoint {} at {done} spp (continue with --resume)", ckpt_path.display());
    }

    let samples = pixels * (done - done0) as u64;
    let total_rays = rays.extension + rays.shadow;
    if interrupted {
        eprintln!("interrupted: completed {done} spp (the pass under way was discarded); the image is the mean of those {done} samples per pixel");
    }
    if done0 > 0 {
        eprintln!(
            "rendered {} spp after the checkpoint's {done0} in {elapsed:.2} s on {threads} threads",
            done - done0
        );
    } else {
        eprintln!("rendered {done} spp in {elapsed:.2} s on {threads} threads");
    }
    eprintln!(
        "  {:.3} M samples/s, {:.3} M rays/s ({} extension, {} shadow)",
        samples as f64 / elapsed / 1e6,
        total_rays as f64 / elapsed / 1e6,
        rays.extension,
        rays.shadow
    );
    eprintln!("  dropped non-finite samples: {}", film.dropped());
    eprintln!("wrote {} and {}", a.output.display(), png.display());
    Ok(if interrupted { Outcome::Interrupted } else { Outcome::Complete })
}
