//! `caustic render --integrator mlt`: the command-line driver of metropolis's render session
//! ([`metropolis::render::Session`]): arguments, the progress bar, snapshots and checkpoints, shard
//! files, the image and its report. The session owns the bootstrap, the chain groups, the rounds,
//! the direct pass and the calibration.

mod args;
pub mod erpt_report;
pub mod report;
pub mod shard;

pub use args::{estimator_parser, manifold_pass_parser, parse_shard, selective_base_parser, target_parser, MltArgs};

use crate::checkpoint::{self, Checkpoint, Fingerprint, Payload};
use crate::interrupt::Interrupt;
use crate::render::Outcome;
use anyhow::{bail, Context, Result};
use indicatif::ProgressBar;
use metropolis::render::{Budget, Observer, Session, SessionConfig, SessionState};
use metropolis::Estimator;
use pathspace::film::{write_exr, write_png};
use pathspace::scene::Scene;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Where checkpoints go, what they must match, and the state resumed from (if any).
pub struct Checkpointing<'a> {
    /// The checkpoint file.
    pub path: &'a Path,
    /// What must match.
    pub fingerprint: &'a Fingerprint,
    /// The state resumed from.
    pub resume: Option<Box<SessionState>>,
}

/// What the render needs from the rest of `caustic render`.
pub struct Job<'a> {
    /// The loaded scene.
    pub scene: &'a Scene,
    /// Scene path (for the shard record).
    pub scene_path: &'a Path,
    /// Longest path.
    pub max_depth: u32,
    /// Seed.
    pub seed: u64,
    /// Specular manifold sampling as the scene's `render.manifold` with the command line's override
    /// resolves ([`ManifoldSettings::resolve`](pathspace::integrators::manifold::ManifoldSettings::resolve)):
    /// its class leaves the path targets for the direct pass or chains of its own (`--manifold-pass`).
    pub manifold: pathspace::integrators::manifold::ManifoldSettings,
    /// Time budget instead of a mutation count.
    pub time: Option<Duration>,
    /// Output EXR.
    pub output: &'a Path,
    /// The render is a shard (`--shard`): its auxiliary files go into its folder.
    pub shard: bool,
    /// PNG exposure.
    pub exposure: f32,
    /// Progress bar hidden.
    pub quiet: bool,
    /// Stop request (Ctrl-C, SIGTERM): honoured between rounds, so every chain has run the same
    /// rounds and the calibration by the mutations run stays exact.
    pub interrupt: &'a Interrupt,
    /// Memory the render may take, in bytes.
    pub memory_budget: u64,
    /// Checkpoint file, fingerprint, and the state resumed from (`--resume`).
    pub checkpoint: Checkpointing<'a>,
}

impl Job<'_> {
    fn pixels(&self) -> u64 {
        self.scene.camera.width as u64 * self.scene.camera.height as u64
    }

    /// The path of an auxiliary file `name` (`error.exr`, `report.txt`, `direct.exr`): beside the
    /// output (`out.error.exr`), or for a shard in its folder `out.aux/` (created), so that no glob
    /// for the parts matches it ([`shard::aux_dir`]).
    fn aux_file(&self, name: &str) -> Result<PathBuf> {
        if !self.shard {
            return Ok(self.output.with_extension(name));
        }
        let dir = shard::aux_dir(self.output);
        std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(dir.join(name))
    }

    /// Writes the EXR and its PNG preview.
    fn write_image(&self, path: &Path, image: &[pathspace::color::Rgb]) -> Result<()> {
        let (w, h) = (self.scene.camera.width, self.scene.camera.height);
        write_exr(path, w, h, image)?;
        if path == self.output {
            write_png(&path.with_extension("png"), w, h, image, self.exposure)?;
        }
        Ok(())
    }

    /// Writes the checkpoint of the session's rounds so far.
    fn save(&self, session: &Session) -> Result<()> {
        let state = session.state().context("a session without chains has no checkpoint")?;
        let ckpt = Checkpoint {
            scene: self.scene_path.display().to_string(),
            fingerprint: self.checkpoint.fingerprint.clone(),
            payload: Payload::Mlt(Box::new(state)),
        };
        checkpoint::write(self.checkpoint.path, &ckpt)
    }
}

/// The session's configuration from the options, checked.
fn config(job: &Job, a: &MltArgs) -> Result<SessionConfig> {
    let settings = a.settings(job.seed);
    settings.validate()?;
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    if shard.is_some() && job.time.is_some() {
        // Time-limited shards would run different rounds, and their direct passes would differ.
        bail!("--shard splits the chains of a mutation budget: give --mutations-per-pixel, not --time; bound a task's time with the scheduler's limit and continue it with --resume");
    }
    if settings.estimator == Estimator::Selective {
        // Refused before anything renders: the session state holds no base pass, and the pilot, the
        // base pass and the chains split a mutation budget.
        if shard.is_some() {
            bail!("--mlt-estimator selective does not split into shards: render it whole");
        }
        if job.time.is_some() {
            bail!("--mlt-estimator selective splits a mutation budget between its passes: give --mutations-per-pixel, not --time");
        }
        if job.checkpoint.resume.is_some() {
            bail!("--mlt-estimator selective keeps no checkpoint: render it again instead of --resume");
        }
        if a.snapshot_every.is_some() {
            bail!("--mlt-estimator selective keeps no checkpoint: --snapshot-every is not supported with it");
        }
    }
    if let Some(s) = a.snapshot_every {
        if !(s.is_finite() && s > 0.0) {
            bail!("--snapshot-every must be a positive number of seconds, got {s}");
        }
    }
    if job.time.is_none() && a.mutations_per_pixel == 0 {
        bail!("--mutations-per-pixel must be at least 1");
    }
    let manifold = job.manifold;
    Ok(SessionConfig { settings, target: a.mlt_target, max_depth: job.max_depth, shard, direct_pass: true, manifold })
}

/// Runs the Metropolis render.
pub fn run(job: &Job, a: &MltArgs, pool: &rayon::ThreadPool) -> Result<Outcome> {
    let config = config(job, a)?;
    crate::limits::check_mlt(job.scene, &config, job.memory_budget)?;
    if config.shard.is_some() {
        // A record and sums an earlier render of this output left must not outlive this run.
        shard::remove_stale(job.output);
    }
    // Until the first round of chains has run there is nothing to save: a signal during the bootstrap
    // or the chains' start (neither of which can stop part-way) ends the process.
    job.interrupt.set_nothing_to_save(true);
    if job.interrupt.requested() {
        eprintln!("interrupted before any work completed: no image written");
        return Ok(Outcome::Interrupted);
    }
    let budget = job.time.map_or(Budget::Mutations(config.settings.total_mutations(job.pixels())), Budget::Time);
    let mut session = pool.install(|| Session::new(job.scene, config))?;
    if let Some((states, invalid)) = session.no_light() {
        job.interrupt.set_nothing_to_save(false);
        return direct_only(job, &mut session, budget, (states, invalid), pool);
    }
    let b = session.bootstrap().expect("light");
    eprintln!(
        "bootstrap: b = {:.6e} +- {:.2e} from {}, {} targets, in {:.2} s ({} invalid)",
        b.b.mean,
        b.b.std_error,
        b.samples_text(),
        b.targets,
        session.bootstrap_time().as_secs_f64(),
        b.invalid
    );
    if job.interrupt.requested() {
        eprintln!("interrupted during the bootstrap: no mutation ran, no image written");
        return Ok(Outcome::Interrupted);
    }
    let resume = job.checkpoint.resume.as_deref();
    pool.install(|| session.start(budget, resume))?;
    if let Some(m) = resume {
        let p = job.checkpoint.path.display();
        eprintln!("resuming from {p} after {} rounds, {} mutations", m.rounds, m.all_mutations);
    }
    job.interrupt.set_nothing_to_save(false);
    let mut driver = Driver::new(job, a.snapshot_every, &session);
    pool.install(|| session.run(&mut driver))?;
    driver.bar.finish_and_clear();
    finish(job, &session)
}

/// The progress bar and the snapshots of a running session.
struct Driver<'a, 'j> {
    job: &'a Job<'j>,
    every: Option<f64>,
    bar: ProgressBar,
    started: Instant,
    last_snapshot: Instant,
}

impl<'a, 'j> Driver<'a, 'j> {
    fn new(job: &'a Job<'j>, every: Option<f64>, session: &Session) -> Self {
        let total = job.time.map_or(session.config().settings.total_mutations(job.pixels()), |_| 0);
        let bar = if job.quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(job.time.map_or(total, |t| (t.as_secs_f64() * 10.0) as u64))
        };
        if job.time.is_none() {
            bar.set_position(session.all_mutations().min(total));
        }
        Self { job, every, bar, started: Instant::now(), last_snapshot: Instant::now() }
    }
}

impl Observer for Driver<'_, '_> {
    type Error = anyhow::Error;

    fn stop(&mut self) -> bool {
        self.job.interrupt.requested()
    }

    fn after_round(&mut self, session: &Session) -> Result<()> {
        if self.job.time.is_some() {
            self.bar.set_position((self.started.elapsed().as_secs_f64() * 10.0) as u64);
        } else {
            self.bar.set_position(session.all_mutations());
        }
        let due = self.every.is_some_and(|e| self.last_snapshot.elapsed().as_secs_f64() >= e);
        if due && !session.is_complete() {
            if session.config().shard.is_none() {
                self.job.write_image(self.job.output, &session.image())?;
            }
            self.job.save(session)?;
            self.last_snapshot = Instant::now();
        }
        Ok(())
    }
}

/// The direct pass alone, for a render whose chains carry nothing (b = 0).
fn direct_only(
    job: &Job,
    session: &mut Session,
    budget: Budget,
    (states, invalid): (u64, u64),
    pool: &rayon::ThreadPool,
) -> Result<Outcome> {
    pool.install(|| session.start(budget, None))?;
    let mut stop = Stop(job.interrupt);
    let Ok(()) = pool.install(|| session.run(&mut stop));
    let image = session.image();
    let spp = session.direct().spp();
    if image.iter().all(|p| *p == pathspace::color::Rgb::ZERO) {
        eprintln!("no light reaches the camera: all {states} bootstrap paths carry nothing ({invalid} invalid), so b = 0, and the direct pass ({spp} samples per pixel) found no light either; writing a black image");
    } else {
        eprintln!("b = 0 for paths of depth {} and more ({states} bootstrap paths carry nothing): the image holds only the direct pass (the paths with a specular prefix, {spp} samples per pixel)", metropolis::CHAIN_MIN_DEPTH);
    }
    for line in crate::render::manifold::summary(&session.manifold_counters()) {
        eprintln!("{line}");
    }
    job.write_image(job.output, &image)?;
    let interrupted = session.interrupted() || job.interrupt.requested();
    Ok(if interrupted { Outcome::Interrupted } else { Outcome::Complete })
}

/// An observer that only stops on request.
struct Stop<'a>(&'a Interrupt);

impl Observer for Stop<'_> {
    type Error = std::convert::Infallible;

    fn stop(&mut self) -> bool {
        self.0.requested()
    }
}

/// After the rounds: the image, the checkpoint or its removal, the shard files and the report.
fn finish(job: &Job, session: &Session) -> Result<Outcome> {
    let (r, all) = (session.rounds_done(), session.all_mutations());
    let interrupted = session.interrupted();
    if interrupted && r == 0 {
        eprintln!("interrupted before the first round of mutations finished: no image written");
        return Ok(Outcome::Interrupted);
    }
    if interrupted {
        let of = if job.time.is_some() { String::new() } else { format!(" of {}", session.planned_rounds()) };
        eprintln!(
            "interrupted: completed {r}{of} rounds, {all} mutations; the image is calibrated by those {all} mutations"
        );
    }
    job.write_image(job.output, &session.image())?;
    // A render short of its total leaves a checkpoint for --resume; a complete one removes any stale
    // one, but only once a shard's sums and record are written.
    let short = interrupted || job.time.is_some();
    if short && session.config().settings.estimator == Estimator::Selective {
        eprintln!("a selective render keeps no checkpoint: render it again to continue");
    } else if short {
        job.save(session)?;
        eprintln!("wrote checkpoint {} after {r} rounds (continue with --resume)", job.checkpoint.path.display());
    }
    shard::finish(job, session)?;
    if !short {
        let _ = std::fs::remove_file(job.checkpoint.path);
    }
    report::write(job, session)?;
    Ok(if interrupted { Outcome::Interrupted } else { Outcome::Complete })
}
