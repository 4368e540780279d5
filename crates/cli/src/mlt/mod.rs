//! `caustic render --integrator mlt`: bootstrap, chains in groups and rounds, snapshots, shards,
//! the calibrated image and its report. The chain mathematics lives in the metropolis crate; this
//! module only schedules it and writes files.

pub mod report;
pub mod resume;
pub mod shard;

use crate::interrupt::Interrupt;
use crate::render::Outcome;
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use indicatif::ProgressBar;
use metropolis::{render_targets, Bootstrap, ChainsResult, DirectPass, MltError, MltSettings, MltTarget};
use pathspace::color::Rgb;
use pathspace::film::{write_exr, write_png};
use pathspace::integrators::Progress;
use pathspace::scene::Scene;
use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

/// Which evaluator the chains explore (command-line names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum TargetArg {
    /// One path depth per chain, one bidirectional strategy per state (default).
    Multiplexed,
    /// Full bidirectional samples, all strategies per state.
    Bdpt,
    /// Unidirectional path tracing (Kelemen's original).
    Pt,
}

impl TargetArg {
    /// The Metropolis target of this name.
    pub fn target(self) -> MltTarget {
        match self {
            TargetArg::Multiplexed => MltTarget::Multiplexed,
            TargetArg::Bdpt => MltTarget::Bdpt,
            TargetArg::Pt => MltTarget::Pt,
        }
    }
}

/// Metropolis options of `caustic render`.
#[derive(Debug, Args)]
pub struct MltArgs {
    /// Evaluator the Metropolis chains explore.
    #[arg(long, value_enum, default_value_t = TargetArg::Multiplexed)]
    pub mlt_target: TargetArg,
    /// Mutations per pixel (total mutations = pixels x this).
    #[arg(long, default_value_t = 100)]
    pub mutations_per_pixel: u64,
    /// Number of Markov chains.
    #[arg(long, default_value_t = 1000)]
    pub chains: usize,
    /// Bootstrap samples per path depth.
    #[arg(long, default_value_t = 100_000)]
    pub bootstrap: usize,
    /// Probability of a large step (fresh numbers).
    #[arg(long, default_value_t = 0.3)]
    pub large_step_prob: f32,
    /// Standard deviation of a small step.
    #[arg(long, default_value_t = 0.01)]
    pub sigma: f32,
    /// Samples per pixel of the direct pass (emitters seen directly and direct lighting, rendered
    /// per pixel beside the chains) per mutation per pixel.
    #[arg(long, default_value_t = 1.0)]
    pub direct_ratio: f64,
    /// Run shard I of N (chains split into N contiguous ranges); write exact sums for `caustic merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Write the calibrated image (Metropolis) and the checkpoint (every integrator) every this many
    /// seconds while rendering.
    #[arg(long, value_name = "SECONDS")]
    pub snapshot_every: Option<f64>,
}

/// Independent groups of chains for the convergence check.
const GROUPS: usize = 8;

/// Chains' image plus the direct pass's image.
pub fn add_images(a: &[Rgb], b: &[Rgb]) -> Vec<Rgb> {
    a.iter().zip(b).map(|(x, y)| *x + *y).collect()
}

fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let (i, n) = s.split_once('/').context("--shard takes I/N, e.g. 0/4")?;
    let (i, n): (usize, usize) = (
        i.trim().parse().context("--shard I must be a whole number")?,
        n.trim().parse().context("--shard N must be a whole number")?,
    );
    if n == 0 || i >= n {
        bail!("--shard {i}/{n}: need 0 <= I < N");
    }
    Ok((i, n))
}

/// Chains of shard i of n: a contiguous range.
pub fn shard_range(chains: usize, (i, n): (usize, usize)) -> std::ops::Range<usize> {
    (i * chains / n)..((i + 1) * chains / n)
}

/// Number of rounds of a render of `total` mutations: a function of the total alone, so every shard
/// and every thread count runs the same schedule.
pub(crate) fn rounds_for(total: u64) -> u64 {
    (total / 250_000).clamp(8, 10_000)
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
    /// Time budget instead of a mutation count.
    pub time: Option<Duration>,
    /// Output EXR.
    pub output: &'a Path,
    /// PNG exposure.
    pub exposure: f32,
    /// Progress bar hidden.
    pub quiet: bool,
    /// Stop request (Ctrl-C, SIGTERM): honoured between rounds, so every chain has run the same
    /// rounds and the calibration by the mutations run stays exact.
    pub interrupt: &'a Interrupt,
    /// Checkpoint file, fingerprint, and the state resumed from (`--resume`).
    pub checkpoint: resume::Checkpointing<'a>,
}

/// Runs the Metropolis render.
pub fn run(job: &Job, a: &MltArgs, pool: &rayon::ThreadPool) -> Result<Outcome> {
    let scene = job.scene;
    let (w, h) = (scene.camera.width, scene.camera.height);
    let pixels = w as u64 * h as u64;
    let settings = MltSettings {
        mutations_per_pixel: a.mutations_per_pixel,
        chains: a.chains,
        bootstrap: a.bootstrap,
        large_step_prob: a.large_step_prob,
        sigma: a.sigma,
        seed: job.seed,
        direct_ratio: a.direct_ratio,
    };
    settings.validate()?;
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    if let Some(s) = a.snapshot_every {
        if !(s.is_finite() && s > 0.0) {
            bail!("--snapshot-every must be a positive number of seconds, got {s}");
        }
    }
    if job.time.is_none() && a.mutations_per_pixel == 0 {
        bail!("--mutations-per-pixel must be at least 1");
    }
    let kind = a.mlt_target.target();
    // Until the first round of chains has run there is nothing to save: a signal during the bootstrap
    // or the chains' start (neither of which can stop part-way) ends the process.
    job.interrupt.set_nothing_to_save(true);
    if job.interrupt.requested() {
        eprintln!("interrupted before any work completed: no image written");
        return Ok(Outcome::Interrupted);
    }
    let targets = render_targets(scene, kind, job.max_depth);
    // The direct pass belongs to the render once: shard 0 (or an unsharded render) runs it.
    let runs_direct = shard.is_none_or(|s| s.0 == 0);
    let mut direct = DirectPass::new(scene, job.seed, job.max_depth);

    let t0 = Instant::now();
    let bootstrap = match if targets.is_empty() {
        Err(MltError::NoLight { states: 0, invalid: 0 })
    } else {
        pool.install(|| Bootstrap::new(&targets, &settings))
    } {
        Ok(b) => b,
        Err(MltError::NoLight { states, invalid }) => {
            job.interrupt.set_nothing_to_save(false);
            let interrupted = direct_only(job, &settings, &mut direct, pool, t0)?;
            let image = direct.image();
            if image.iter().all(|p| *p == Rgb::ZERO) {
                eprintln!("no light reaches the camera: all {states} bootstrap paths carry nothing ({invalid} invalid), so b = 0, and the direct pass ({} samples per pixel) found no light either; writing a black image", direct.spp());
            } else {
                eprintln!("b = 0 for paths of depth {} and more ({states} bootstrap paths carry nothing): the image holds only the direct pass (the paths with a specular prefix, {} samples per pixel)", metropolis::CHAIN_MIN_DEPTH, direct.spp());
            }
            write_exr(job.output, w, h, &image)?;
            write_png(&job.output.with_extension("png"), w, h, &image, job.exposure)?;
            return Ok(if interrupted || job.interrupt.requested() { Outcome::Interrupted } else { Outcome::Complete });
        }
        Err(e) => return Err(e.into()),
    };
    let bootstrap_time = t0.elapsed();
    eprintln!(
        "bootstrap: b = {:.6e} +- {:.2e} from {} samples x {} targets in {:.2} s ({} invalid)",
        bootstrap.b.mean,
        bootstrap.b.std_error,
        bootstrap.samples,
        bootstrap.targets,
        bootstrap_time.as_secs_f64(),
        bootstrap.invalid
    );

    if job.interrupt.requested() {
        eprintln!("interrupted during the bootstrap: no mutation ran, no image written");
        return Ok(Outcome::Interrupted);
    }
    let range = shard.map_or(0..settings.chains, |s| shard_range(settings.chains, s));
    let groups: Vec<std::ops::Range<usize>> = (0..GROUPS.min(range.len().max(1)))
        .map(|g| {
            let n = range.len();
            let k = GROUPS.min(n.max(1));
            (range.start + g * n / k)..(range.start + (g + 1) * n / k)
        })
        .filter(|r| !r.is_empty())
        .collect();
    let t1 = Instant::now();
    // Chains started from the bootstrap, or restored from the checkpoint with their sums so far.
    let resume::Groups { mut sets, results: mut group_results, mut series, mut all_mutations, direct: restored } =
        resume::start_or_restore(job, &targets, &bootstrap, &settings, &groups, (w, h), pool)?;
    if let Some((spp, sums)) = restored {
        direct = DirectPass::from_parts(sums, spp, job.seed, job.max_depth);
    }
    job.interrupt.set_nothing_to_save(false);

    // The round schedule depends on the total only; with a time budget, rounds of one mutation per
    // pixel run until the time is spent.
    let total_planned = job.time.map_or(settings.total_mutations(pixels), |_| 0);
    let plan = resume::Plan::new(
        job.time.map_or(Some(total_planned), |_| None),
        pixels,
        &settings,
        &sets,
        job.checkpoint.resume.as_deref(),
    )?;
    let rounds = plan.rounds;
    let bar = if job.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(job.time.map_or(total_planned, |t| (t.as_secs_f64() * 10.0) as u64))
    };
    if job.time.is_none() {
        bar.set_position(all_mutations.min(total_planned));
    }
    let mut last_snapshot = Instant::now();
    let mut r = plan.first;
    let mut interrupted = false;
    let mut direct_rays = 0u64;
    while r < rounds {
        if job.interrupt.requested() {
            interrupted = true;
            break;
        }
        if let Some(limit) = job.time {
            if t1.elapsed() >= limit && r > plan.first {
                break;
            }
        }
        let rt = plan.round_mutations(r);
        pool.install(|| {
            for (g, set) in sets.iter_mut().enumerate() {
                let res = set.run_counts(&targets, &settings, |i| plan.chain_mutations(r, i), w, h);
                let scale = metropolis::calibration_scale(bootstrap.b.mean, pixels, res.mutations);
                series[g].push(report::statistics(&res.sums, scale));
                group_results[g].merge(&res);
            }
        });
        all_mutations += rt;
        r += 1;
        if runs_direct {
            let spp = metropolis::direct_spp_for(settings.direct_ratio, all_mutations, pixels);
            if let Some(rays) = pool.install(|| direct.advance_to(scene, spp, &Progress::default())) {
                direct_rays += rays.extension + rays.shadow;
            }
        }
        if job.time.is_some() {
            bar.set_position((t1.elapsed().as_secs_f64() * 10.0) as u64);
        } else {
            bar.inc(rt);
        }
        if let Some(every) = a.snapshot_every {
            if last_snapshot.elapsed().as_secs_f64() >= every && r < rounds {
                if shard.is_none() {
                    let total = merged(&group_results, w, h);
                    let img = add_images(&total.image(bootstrap.b.mean, all_mutations), &direct.image());
                    write_exr(job.output, w, h, &img)?;
                    write_png(&job.output.with_extension("png"), w, h, &img, job.exposure)?;
                }
                let b = bootstrap.b.mean;
                let c = &job.checkpoint;
                resume::save(c, job.scene_path, &plan, r, all_mutations, b, &sets, &group_results, &series, &direct)?;
                last_snapshot = Instant::now();
            }
        }
    }
    bar.finish_and_clear();
    let chain_time = t1.elapsed();
    if interrupted && r == 0 {
        eprintln!("interrupted before the first round of mutations finished: no image written");
        return Ok(Outcome::Interrupted);
    }
    if interrupted {
        let of = if job.time.is_some() { String::new() } else { format!(" of {rounds}") };
        eprintln!("interrupted: completed {r}{of} rounds, {all_mutations} mutations; the image is calibrated by those {all_mutations} mutations");
    }

    let total = merged(&group_results, w, h);
    let shard_mutations = total.mutations;
    // A shard's own preview is calibrated by the mutations its chains ran; the full render by all.
    let chains_image = total.image(bootstrap.b.mean, if shard.is_some() { shard_mutations } else { all_mutations });
    let direct_image = direct.image();
    let image = add_images(&chains_image, &direct_image);
    write_exr(job.output, w, h, &image)?;
    write_png(&job.output.with_extension("png"), w, h, &image, job.exposure)?;
    // A render short of its total leaves a checkpoint for --resume; a complete one removes any stale one.
    if interrupted || job.time.is_some() {
        let c = &job.checkpoint;
        let b = bootstrap.b.mean;
        resume::save(c, job.scene_path, &plan, r, all_mutations, b, &sets, &group_results, &series, &direct)?;
        eprintln!("wrote checkpoint {} after {r} rounds (continue with --resume)", c.path.display());
    } else {
        let _ = std::fs::remove_file(job.checkpoint.path);
    }
    if interrupted && shard.is_some() {
        // A record and sums left by an earlier render of this output do not describe this image.
        let (rec, sums) = shard::paths(job.output);
        let _ = (std::fs::remove_file(rec), std::fs::remove_file(sums));
        eprintln!("an interrupted shard writes its own preview and a checkpoint but not its record and sums: merged with complete shards it would be weighted wrongly; complete it with --resume");
    }
    if let Some(s) = shard.filter(|_| !interrupted) {
        let record = shard::ShardRecord {
            scene: job.scene_path.display().to_string(),
            scene_hash: shard::fnv1a(&std::fs::read(job.scene_path).unwrap_or_default()),
            width: w,
            height: h,
            settings,
            target: kind,
            max_depth: job.max_depth,
            b: bootstrap.b.mean,
            b_std_error: bootstrap.b.std_error,
            bootstrap_samples: bootstrap.samples,
            shard: s,
            chains: (range.start, range.end),
            mutations: shard_mutations,
            dropped: total.sums.dropped(),
            direct_spp: metropolis::direct_spp_for(settings.direct_ratio, all_mutations, pixels),
        };
        shard::write(job.output, &record, &total.sums)?;
        // The direct pass belongs to the render once: shard 0 carries it.
        if s.0 == 0 {
            write_exr(&shard::direct_path(job.output), w, h, &direct_image)?;
        }
    }

    // Report.
    let group_images: Vec<Vec<Rgb>> = group_results.iter().map(|g| g.image(bootstrap.b.mean, g.mutations)).collect();
    let error = report::error_image(&group_images);
    write_exr(&job.output.with_extension("error.exr"), w, h, &error)?;
    let mut text = String::new();
    let st = total.total_stats();
    let rate = |a: u64, p: u64| if p > 0 { a as f64 / p as f64 } else { 0.0 };
    let _ = writeln!(text, "scene            {}", job.scene_path.display());
    let _ = writeln!(
        text,
        "target           {kind:?}, max depth {}, {} chains ({}..{}), seed {}",
        job.max_depth, settings.chains, range.start, range.end, settings.seed
    );
    let _ = writeln!(
        text,
        "b                {:.6e} +- {:.2e} ({} bootstrap samples per target, {} invalid)",
        bootstrap.b.mean, bootstrap.b.std_error, bootstrap.samples, bootstrap.invalid
    );
    for (t, e) in targets.iter().zip(&bootstrap.per_target) {
        if let (Some(d), true) = (t.depth(), targets.len() > 1) {
            let _ = writeln!(text, "  b[depth {d:>2}]    {:.6e} +- {:.2e}", e.mean, e.std_error);
        }
    }
    let _ = writeln!(
        text,
        "mutations        {} ({:.1} per pixel), {:.3} M/s",
        total.mutations,
        total.mutations as f64 / pixels as f64,
        total.mutations as f64 / chain_time.as_secs_f64() / 1e6
    );
    let _ = writeln!(
        text,
        "acceptance       {:.4} overall, {:.4} small steps, {:.4} large steps",
        rate(st.accepted(), st.proposed()),
        rate(st.small_accepted, st.small_proposed),
        rate(st.large_accepted, st.large_proposed)
    );
    if targets.len() > 1 {
        let counts = metropolis::chains_per_target(&bootstrap, &settings);
        let weights = metropolis::target_weights(&bootstrap, &settings);
        let _ = writeln!(text, "chains per depth {counts:?}");
        let _ = writeln!(
            text,
            "depth weights    {:?} ((b_d / b) / (chain share); they calibrate each depth by its own b_d)",
            weights.iter().map(|w| (w * 1000.0).round() / 1000.0).collect::<Vec<_>>()
        );
        let lost = metropolis::lost_share(&bootstrap, &settings);
        if lost > 0.0 {
            let _ = writeln!(text, "warning          depths without any chain carry {:.3e} of b, which is missing from the image; use more chains", lost);
        }
        let mut per = vec![metropolis::ChainStats::default(); targets.len()];
        for set in &sets {
            for c in set.chains() {
                per[c.target()].merge(&c.stats);
            }
        }
        for (t, s) in targets.iter().zip(&per) {
            if let (Some(d), true) = (t.depth(), s.proposed() > 0) {
                let _ = writeln!(
                    text,
                    "  depth {d:>2}       acceptance {:.4} over {} proposals",
                    rate(s.accepted(), s.proposed()),
                    s.proposed()
                );
            }
        }
    }
    let _ = writeln!(text, "rejected invalid {} proposals (non-finite or negative f)", st.invalid);
    if runs_direct {
        let _ = writeln!(
            text,
            "direct pass      specular-prefix paths per pixel: {} samples per pixel ({} per mutation per pixel), {:.2} Mrays, mean luminance {:.6e} (not in b), {} dropped samples",
            direct.spp(),
            settings.direct_ratio,
            direct_rays as f64 / 1e6,
            direct_image.iter().map(|p| pathspace::color::luminance(*p) as f64).sum::<f64>() / pixels as f64,
            direct.dropped()
        );
    } else {
        let _ = writeln!(text, "direct pass      run by shard 0");
    }
    let _ = writeln!(text, "dropped splats   {}", total.sums.dropped());
    if interrupted {
        let _ = writeln!(text, "interrupted      after {r} rounds; calibrated by the {all_mutations} mutations run");
    }
    let _ = writeln!(
        text,
        "time             bootstrap {:.2} s, chains {:.2} s",
        bootstrap_time.as_secs_f64(),
        chain_time.as_secs_f64()
    );
    let names =
        ["mean luminance", "top-left quadrant", "top-right quadrant", "bottom-left quadrant", "bottom-right quadrant"];
    let _ = writeln!(
        text,
        "convergence      {} independent groups of chains, {} rounds",
        sets.len(),
        series.first().map_or(0, |s| s.len())
    );
    // The whole image's mean luminance is b in every round by construction (each step splats a
    // luminance of exactly 1, weighted per depth), so only the quadrants say anything about mixing.
    for (k, name) in names.iter().enumerate().skip(1) {
        let per_group: Vec<Vec<f64>> = series.iter().map(|s| s.iter().map(|v| v[k]).collect()).collect();
        match report::r_hat(&per_group) {
            Some(rh) => {
                let _ = writeln!(text, "  R-hat {name:<22} {rh:.4}");
            }
            None => {
                let _ = writeln!(text, "  R-hat {name:<22} n/a (too few groups or rounds)");
            }
        }
    }
    let mean_err = error.iter().map(|e| pathspace::color::luminance(*e) as f64).sum::<f64>() / pixels as f64;
    let _ = writeln!(
        text,
        "error image      {} (mean luminance of the per-pixel standard error: {mean_err:.4e})",
        job.output.with_extension("error.exr").display()
    );
    let report_path = job.output.with_extension("report.txt");
    pathspace::film::write_atomic(&report_path, text.as_bytes())?;
    eprint!("{text}");
    eprintln!(
        "wrote {} and {}{}",
        job.output.display(),
        job.output.with_extension("png").display(),
        if shard.is_some() { " (shard: merge with `caustic merge`)" } else { "" }
    );
    Ok(if interrupted { Outcome::Interrupted } else { Outcome::Complete })
}

fn merged(groups: &[ChainsResult], w: u32, h: u32) -> ChainsResult {
    let mut total = ChainsResult::new(w, h);
    for g in groups {
        total.merge(g);
    }
    total
}

/// The direct pass alone, for a render whose chains carry nothing (b = 0): as many samples as the
/// chains' mutations would have given, or passes until the time budget is spent. Returns whether an
/// interrupt stopped it.
fn direct_only(
    job: &Job,
    settings: &MltSettings,
    direct: &mut DirectPass,
    pool: &rayon::ThreadPool,
    start: Instant,
) -> Result<bool> {
    let pixels = job.scene.camera.width as u64 * job.scene.camera.height as u64;
    let step = metropolis::direct_spp_for(settings.direct_ratio, pixels, pixels);
    let goal = match job.time {
        Some(_) => u32::MAX,
        None => metropolis::direct_spp_for(settings.direct_ratio, settings.total_mutations(pixels), pixels),
    };
    while direct.spp() < goal {
        if job.interrupt.requested() && direct.spp() > 0 {
            return Ok(true);
        }
        if job.time.is_some_and(|t| start.elapsed() >= t) && direct.spp() > 0 {
            break;
        }
        let next = direct.spp().saturating_add(step).min(goal);
        pool.install(|| direct.advance_to(job.scene, next, &Progress::default()));
    }
    Ok(false)
}
