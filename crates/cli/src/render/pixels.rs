//! `caustic render --integrator pt|bdpt`: the pixel passes
//! ([`pathspace::integrators::render_passes`]) on the worker threads while this thread moves the
//! progress bar and turns a signal into a stop; the periodic and final checkpoints, the images, the
//! files of a shard ([`super::shard`]) and the report.

use super::{png_path, Outcome, RenderArgs, Setup};
use crate::checkpoint::{self, Checkpoint, Fingerprint, Payload};
use crate::interrupt::Interrupt;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use pathspace::film::{write_exr, write_png};
use pathspace::integrators::{
    render_passes, shard_range, PassBudget, PassOutcome, PassPlan, PassSize, PassState, PixelEstimator, Progress,
    ResumeError,
};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// Renders with the path tracer or BDPT and writes the images and, short of the total, the
/// checkpoint.
pub(super) fn run(a: &RenderArgs, mut s: Setup, pool: &rayon::ThreadPool) -> Result<Outcome> {
    let shard = a.mlt.shard.as_deref().map(crate::mlt::parse_shard).transpose()?;
    let shard = shard
        .map(|sh| match (u32::try_from(sh.index), u32::try_from(sh.count)) {
            (Ok(i), Ok(n)) => Ok((i, n)),
            _ => Err(anyhow::anyhow!(
                "--shard {}/{}: a pt or bdpt render has at most 2^32 - 1 shards",
                sh.index,
                sh.count
            )),
        })
        .transpose()?;
    let checkpoint_every = match a.mlt.snapshot_every {
        Some(s) if !(s.is_finite() && s > 0.0) => {
            bail!("--snapshot-every must be a positive number of seconds, got {s}")
        }
        s => s.map(Duration::from_secs_f64),
    };
    if shard.is_some() {
        // A record and sums an earlier render of this output left must not outlive this run: a
        // task killed before it finishes would leave them beside its new checkpoint.
        super::shard::remove_stale(&a.output);
    }
    let plan = plan(&mut s, shard)?;
    let (first, end) = (plan.first, s.spp.map(|_| plan_end(&plan)));
    let estimator = a
        .integrator
        .pixel_estimator_with(s.settings.max_depth, s.manifold)
        .expect("pt and bdpt render by pixel passes");
    let progress = Progress::default();
    let interrupt = Interrupt::install();
    let pixels = s.scene.camera.width as u64 * s.scene.camera.height as u64;
    let watch = Watch {
        progress: &progress,
        interrupt: &interrupt,
        bar: progress_bar(a.quiet, pixels, end.map(|e| e - first), s.time),
        counted: s.spp.is_some(),
        pixels,
        start: Instant::now(),
    };
    let saver = Saver { path: &s.ckpt_path, scene: a.scene.display().to_string(), fingerprint: &s.print };
    let mut last_save = Instant::now();
    let mut periodic = |state: &PassState| {
        let due = checkpoint_every.is_some_and(|e| last_save.elapsed() >= e);
        if due && end.is_none_or(|n| state.done < n) {
            if let Err(e) = saver.save(state) {
                eprintln!("warning: {e:#}");
            }
            last_save = Instant::now();
        }
    };
    let out = drive(&s, estimator.as_ref(), plan, pool, &watch, &mut periodic)?;
    watch.bar.finish_and_clear();
    let elapsed = watch.start.elapsed().as_secs_f64();
    let interrupted = progress.cancel.load(Ordering::Relaxed);
    if interrupted && out.state.samples() == 0 {
        eprintln!("interrupted before the first pass finished: no sample completed, no image written");
        return Ok(Outcome::Interrupted);
    }
    let png = write_outputs(a, end, &saver, &out.state)?;
    if let Some(sh) = shard {
        if end == Some(out.state.done) {
            super::shard::write(&super::shard::Finished { args: a, setup: &s, shard: sh, state: &out.state })?;
            eprintln!(
                "shard {}/{}: samples {first}..{} per pixel; merge the parts with `caustic merge`",
                sh.0, sh.1, out.state.done
            );
        } else {
            super::shard::remove_stale(&a.output);
            eprintln!("an unfinished shard writes its preview and checkpoint but not its record and sums; complete it with --resume");
        }
    }
    if end.is_some_and(|n| out.state.done >= n) {
        // Only now that the shard's sums and record are written may its checkpoint go.
        let _ = std::fs::remove_file(saver.path);
    }
    let threads = pool.current_num_threads();
    report(&out, pixels, elapsed, threads, interrupted);
    eprintln!("wrote {} and {}", a.output.display(), png.display());
    Ok(if interrupted { Outcome::Interrupted } else { Outcome::Complete })
}

/// The last sample of a plan with a sample count.
fn plan_end(plan: &PassPlan) -> u32 {
    match plan.budget {
        PassBudget::Samples(n) => n,
        PassBudget::Time(_) => unreachable!("only plans with a sample count have an end"),
    }
}

/// The sample range `first..end` of shard `(index, count)` of the render's sample count.
fn shard_plan(s: &Setup, (index, count): (u32, u32)) -> Result<(u32, u32)> {
    let Some(total) = s.spp else {
        bail!("--shard splits the passes of a sample count, so it takes --spp (or the scene's render.spp), not --time: a time-limited shard would not render a known share of the passes; bound a task's time with the scheduler's limit and continue it with --resume");
    };
    let pass = PassSize::Image.samples(s.scene.camera.width, s.scene.camera.height);
    shard_range(total, pass, index, count).with_context(|| {
        format!("--shard {index}/{count}: {total} spp in passes of {pass} make {} passes, fewer than {count} shards; use fewer shards or more samples", total.div_ceil(pass))
    })
}

/// The passes to run: to the sample count or for the time (a shard's share of the sample count),
/// from the checkpoint's state with `--resume` (refused when it cannot be continued exactly).
fn plan(s: &mut Setup, shard: Option<(u32, u32)>) -> Result<PassPlan> {
    let range = shard.map(|sh| shard_plan(s, sh)).transpose()?;
    let path = s.ckpt_path.display();
    let resume = match s.resumed.take() {
        Some(Payload::Mlt(_)) => bail!("{path} is a Metropolis checkpoint"),
        Some(Payload::Film(state)) => Some(state),
        None => None,
    };
    let resumed_at = resume.as_ref().map(|r| r.done);
    let mut plan = PassPlan { resume, ..PassPlan::new(s.pass_budget(), s.settings.seed) };
    if let Some((first, end)) = range {
        (plan.first, plan.budget) = (first, PassBudget::Samples(end));
    }
    let (w, h) = (s.scene.camera.width, s.scene.camera.height);
    match plan.check(w, h) {
        Ok(()) => {}
        Err(ResumeError::Size { film: (fw, fh), .. }) => bail!("{path} holds a {fw}x{fh} film, the scene is {w}x{h}"),
        Err(ResumeError::Beyond { done, total }) => bail!("{path} already holds {done} spp, more than --spp {total}"),
        Err(ResumeError::Start { state, plan }) => {
            bail!("{path} holds samples from {state} on, this shard's start at {plan}: it is another shard's")
        }
        Err(ResumeError::Partial { done, pass }) => {
            bail!("{path} holds {done} spp, not a whole number of passes of {pass}: it cannot be continued exactly")
        }
    }
    if let Some(done) = resumed_at {
        eprintln!("resuming from {path} at {done} spp");
    }
    Ok(plan)
}

/// The bar: pixel samples towards the run's samples per pixel `spp`, or tenths of a second towards
/// `--time`.
fn progress_bar(quiet: bool, pixels: u64, spp: Option<u32>, time: Option<Duration>) -> ProgressBar {
    let bar = if quiet {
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
    bar
}

/// What the watching thread needs while the passes run.
struct Watch<'a> {
    progress: &'a Progress,
    interrupt: &'a Interrupt,
    bar: ProgressBar,
    /// The bar counts samples (a sample count), not time.
    counted: bool,
    pixels: u64,
    start: Instant,
}

impl Watch<'_> {
    /// Passes a signal on as a stop and moves the bar; `resumed_at` samples per pixel were done before.
    fn tick(&self, resumed_at: u32) {
        if self.interrupt.requested() {
            self.progress.cancel.store(true, Ordering::Relaxed);
        }
        let samples = self.progress.samples.load(Ordering::Relaxed) + self.pixels * resumed_at as u64;
        if self.counted {
            self.bar.set_position(samples);
        } else {
            self.bar.set_position((self.start.elapsed().as_secs_f64() * 10.0) as u64);
        }
        self.bar.set_message(format!("{:.1} spp", samples as f64 / self.pixels as f64));
    }
}

/// Runs the passes on `pool` while this thread watches them.
fn drive(
    s: &Setup,
    estimator: &dyn PixelEstimator,
    plan: PassPlan,
    pool: &rayon::ThreadPool,
    watch: &Watch,
    after_pass: &mut (dyn FnMut(&PassState) + Send),
) -> Result<PassOutcome> {
    let resumed_at = plan.resume.as_ref().map_or(0, |r| r.samples());
    let out = std::thread::scope(|scope| {
        let worker =
            scope.spawn(|| pool.install(|| render_passes(&s.scene, estimator, plan, watch.progress, after_pass)));
        while !worker.is_finished() {
            watch.tick(resumed_at);
            std::thread::sleep(Duration::from_millis(100));
        }
        worker.join().expect("render thread panicked")
    });
    Ok(out?)
}

/// Writes the checkpoints of this render.
struct Saver<'a> {
    path: &'a Path,
    scene: String,
    fingerprint: &'a Fingerprint,
}

impl Saver<'_> {
    fn save(&self, state: &PassState) -> Result<()> {
        let payload = Payload::Film(state.clone());
        let c = Checkpoint { scene: self.scene.clone(), fingerprint: self.fingerprint.clone(), payload };
        checkpoint::write(self.path, &c)
    }
}

/// Writes the EXR and the PNG (returned), and the checkpoint of a render short of its last sample
/// `end` (a complete one's stale checkpoint is removed by the caller, after a shard's record).
fn write_outputs(a: &RenderArgs, end: Option<u32>, saver: &Saver, state: &PassState) -> Result<PathBuf> {
    let (w, h, done) = (state.sums.width, state.sums.height, state.done);
    let image = state.image();
    write_exr(&a.output, w, h, &image)?;
    let png = png_path(&a.output);
    write_png(&png, w, h, &image, a.exposure)?;
    if end.is_none_or(|n| done < n) {
        saver.save(state)?;
        eprintln!("wrote checkpoint {} at {done} spp (continue with --resume)", saver.path.display());
    }
    Ok(png)
}

/// Prints what was rendered, how fast, and the samples dropped.
fn report(out: &PassOutcome, pixels: u64, elapsed: f64, threads: usize, interrupted: bool) {
    let first = out.state.first;
    let (done, done0, rays) = (out.state.samples(), out.resumed_at - first, out.rays);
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
    eprintln!("  dropped non-finite samples: {}", out.state.sums.dropped());
    for line in super::manifold::summary(&rays.manifold) {
        eprintln!("{line}");
    }
}
