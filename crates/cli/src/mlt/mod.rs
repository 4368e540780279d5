//! `caustic render --integrator mlt`: the command-line driver of metropolis's render session
//! ([`metropolis::render::Session`]): arguments, the progress bar, snapshots and checkpoints, shard
//! files, the image and its report. The session owns the bootstrap, the chain groups, the rounds,
//! the direct pass and the calibration.

pub mod erpt_report;
pub mod report;
pub mod shard;

use crate::checkpoint::{self, Checkpoint, Fingerprint, Payload};
use crate::interrupt::Interrupt;
use crate::render::Outcome;
use anyhow::{bail, Context, Result};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use indicatif::ProgressBar;
use metropolis::render::selective_bdpt::SelectiveBase;
use metropolis::render::{Budget, Observer, Session, SessionConfig, SessionState, Shard};
use metropolis::{Estimator, ManifoldPass, MltSettings, MltTarget};
use pathspace::film::{write_exr, write_png};
use pathspace::scene::Scene;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The command-line values of `--mlt-target`: the targets' own names.
pub fn target_parser() -> impl TypedValueParser<Value = MltTarget> {
    PossibleValuesParser::new(MltTarget::ALL.map(MltTarget::name))
        .map(|s| s.parse::<MltTarget>().expect("a possible value"))
}

/// The command-line values of `--mlt-estimator`: the estimators' own names.
pub fn estimator_parser() -> impl TypedValueParser<Value = Estimator> {
    PossibleValuesParser::new(Estimator::ALL.map(Estimator::name))
        .map(|s| s.parse::<Estimator>().expect("a possible value"))
}

/// Parses `--selective-base`.
pub fn selective_base_parser() -> impl TypedValueParser<Value = SelectiveBase> {
    PossibleValuesParser::new(SelectiveBase::ALL.map(SelectiveBase::name))
        .map(|s| s.parse::<SelectiveBase>().expect("a possible value"))
}

/// The command-line values of `--manifold-pass`: the passes' own names.
pub fn manifold_pass_parser() -> impl TypedValueParser<Value = ManifoldPass> {
    PossibleValuesParser::new(ManifoldPass::ALL.map(ManifoldPass::name))
        .map(|s| s.parse::<ManifoldPass>().expect("a possible value"))
}

/// Metropolis options of `caustic render`; every default is [`MltSettings::default`]'s.
#[derive(Debug, Args)]
pub struct MltArgs {
    /// Evaluator the Metropolis chains explore.
    #[arg(long, default_value_t = MltTarget::default(), value_parser = target_parser())]
    pub mlt_target: MltTarget,
    /// Mutations per pixel (total mutations = pixels x this).
    #[arg(long, default_value_t = MltSettings::default().mutations_per_pixel)]
    pub mutations_per_pixel: u64,
    /// Number of Markov chains.
    #[arg(long, default_value_t = MltSettings::default().chains)]
    pub chains: usize,
    /// Bootstrap samples per path depth.
    #[arg(long, default_value_t = MltSettings::default().bootstrap)]
    pub bootstrap: usize,
    /// Samples per path depth of an independent pilot that sizes each depth's bootstrap: depths
    /// whose light rests on a few samples get up to `--bootstrap-cap` times `--bootstrap` samples
    /// (0: no pilot, every depth takes `--bootstrap`).
    #[arg(long, default_value_t = MltSettings::default().bootstrap_pilot)]
    pub bootstrap_pilot: usize,
    /// With `--bootstrap-pilot`: the share of b a state as bright as the pilot's brightest may
    /// carry; each depth's bootstrap is sized to keep it below this.
    #[arg(long, default_value_t = MltSettings::default().bootstrap_max_share)]
    pub bootstrap_max_share: f64,
    /// With `--bootstrap-pilot`: most bootstrap samples of one depth, as a multiple of `--bootstrap`.
    #[arg(long, default_value_t = MltSettings::default().bootstrap_cap)]
    pub bootstrap_cap: f64,
    /// Probability of a large step (fresh numbers).
    #[arg(long, default_value_t = MltSettings::default().large_step_prob)]
    pub large_step_prob: f32,
    /// Standard deviation of a small step.
    #[arg(long, default_value_t = MltSettings::default().sigma)]
    pub sigma: f32,
    /// Samples per pixel of the direct pass (emitters seen directly and direct lighting, rendered
    /// per pixel beside the chains) per mutation per pixel.
    #[arg(long, default_value_t = MltSettings::default().direct_ratio)]
    pub direct_ratio: f64,
    /// Metropolis estimator: multiplexed chains normalised by the bootstrap, or energy
    /// redistribution (seeds spawning short chains that carry their own energy).
    #[arg(long, default_value_t = MltSettings::default().estimator, value_parser = estimator_parser())]
    pub mlt_estimator: Estimator,
    /// Small steps of each energy-redistribution chain (`--mlt-estimator erpt`).
    #[arg(long, default_value_t = MltSettings::default().erpt_chain_length)]
    pub erpt_chain_length: u32,
    /// Most chains one energy-redistribution seed starts.
    #[arg(long, default_value_t = MltSettings::default().erpt_max_chains)]
    pub erpt_max_chains: u32,
    /// Chains an energy-redistribution seed starts on average (sets the deposit quantum).
    #[arg(long, default_value_t = MltSettings::default().erpt_chains_per_seed)]
    pub erpt_chains_per_seed: f64,
    /// Kelemen's weights for large steps: a large step's proposal also counts as an independent
    /// sample of its depth (multiplexed chains).
    #[arg(long)]
    pub kelemen_weights: bool,
    /// Selective Metropolisation's threshold (`--mlt-estimator selective`): a splat keeps in the
    /// base pass up to this many times the pilot's robust luminance around its pixel.
    #[arg(long, default_value_t = MltSettings::default().selective_threshold)]
    pub selective_threshold: f64,
    /// Share of the mutation budget the selective base pass (independent samples) spends.
    #[arg(long, default_value_t = MltSettings::default().selective_base_share)]
    pub selective_base_share: f64,
    /// Share of the mutation budget the selective pilot (which fixes the thresholds) spends.
    #[arg(long, default_value_t = MltSettings::default().selective_pilot_share)]
    pub selective_pilot_share: f64,
    /// Selective Metropolisation's base pass: `chains` (independent samples of the chains' own
    /// targets) or `bdpt` (per-pixel BDPT, every strategy cut at the threshold).
    #[arg(long, default_value_t = MltSettings::default().selective_base, value_parser = selective_base_parser())]
    pub selective_base: SelectiveBase,
    /// Samples per pixel of the BDPT base pass (`--selective-base bdpt`) per mutation per pixel.
    #[arg(long, default_value_t = MltSettings::default().selective_bdpt_ratio)]
    pub selective_bdpt_ratio: f64,
    /// With manifold sampling on, where its class of paths is rendered: per pixel in the direct
    /// pass (`direct`), or by chains of their own over the estimate's primary samples (`chains`).
    #[arg(long, default_value_t = MltSettings::default().manifold_pass, value_parser = manifold_pass_parser())]
    pub manifold_pass: ManifoldPass,
    /// Run shard I of N (chains split into N contiguous ranges); write exact sums for `caustic merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Write the calibrated image (Metropolis) and the checkpoint (every integrator) every this many
    /// seconds while rendering.
    #[arg(long, value_name = "SECONDS")]
    pub snapshot_every: Option<f64>,
}

impl MltArgs {
    /// The Metropolis settings these options give with `seed`.
    pub fn settings(&self, seed: u64) -> MltSettings {
        MltSettings {
            mutations_per_pixel: self.mutations_per_pixel,
            chains: self.chains,
            bootstrap: self.bootstrap,
            bootstrap_pilot: self.bootstrap_pilot,
            bootstrap_max_share: self.bootstrap_max_share,
            bootstrap_cap: self.bootstrap_cap,
            large_step_prob: self.large_step_prob,
            sigma: self.sigma,
            seed,
            direct_ratio: self.direct_ratio,
            estimator: self.mlt_estimator,
            erpt_chain_length: self.erpt_chain_length,
            erpt_max_chains: self.erpt_max_chains,
            erpt_chains_per_seed: self.erpt_chains_per_seed,
            kelemen_weights: self.kelemen_weights,
            selective_threshold: self.selective_threshold,
            selective_base_share: self.selective_base_share,
            selective_pilot_share: self.selective_pilot_share,
            selective_base: self.selective_base,
            selective_bdpt_ratio: self.selective_bdpt_ratio,
            manifold_pass: self.manifold_pass,
        }
    }
}

/// Parses `--shard I/N`.
pub fn parse_shard(s: &str) -> Result<Shard> {
    let (i, n) = s.split_once('/').context("--shard takes I/N, e.g. 0/4")?;
    let (i, n): (usize, usize) = (
        i.trim().parse().context("--shard I must be a whole number")?,
        n.trim().parse().context("--shard N must be a whole number")?,
    );
    if n == 0 || i >= n {
        bail!("--shard {i}/{n}: need 0 <= I < N");
    }
    Ok(Shard { index: i, count: n })
}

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
