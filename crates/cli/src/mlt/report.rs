//! The report written beside every Metropolis image (`out.report.txt`, also printed): normalisation
//! (per depth b from the bootstrap, from the chains' large steps and pooled, with standard errors,
//! effective sample size and largest sample's share), chain starts shared,
//! acceptance, rejected proposals, the selective passes, the direct pass, the manifold counters (in
//! the lines `caustic render` prints for pt and bdpt, summed over every part of the render:
//! [`Session::manifold_counters`]), timings, and the convergence check over independent groups of chains (R-hat and the error image, computed by
//! [`metropolis::render::diagnostics`]).

use super::Job;
use anyhow::Result;
use metropolis::render::diagnostics::STATISTICS;
use metropolis::render::Session;
use metropolis::ChainStats;
use std::fmt::Write as _;

fn rate(a: u64, p: u64) -> f64 {
    if p > 0 {
        a as f64 / p as f64
    } else {
        0.0
    }
}

/// The selective passes' line (nothing for the other estimators).
fn selective(text: &mut String, session: &Session) {
    let (Some(p), Some(b)) = (session.selective_pilot(), session.selective_base()) else { return };
    let mean = |im: &[pathspace::color::Rgb]| {
        im.iter().map(|c| pathspace::color::luminance(*c) as f64).sum::<f64>() / im.len().max(1) as f64
    };
    let settings = &session.config().settings;
    if b.kind == metropolis::render::selective_bdpt::SelectiveBase::Bdpt {
        let _ = writeln!(
            text,
            "selective        pilot {} samples per depth ({} invalid), tiles of {} px, threshold {} x the tiles' median luminance; BDPT base pass {} samples per pixel ({} rays, {} values dropped), mean luminance {:.6e}; chains on the excess {:.6e}; the error image leaves out the base pass's variance",
            p.samples,
            p.invalid,
            p.thresholds.tile,
            settings.selective_threshold,
            b.samples,
            b.rays,
            b.invalid,
            mean(&b.image()),
            mean(&session.chains_image()),
        );
        return;
    }
    let _ = writeln!(
        text,
        "selective        pilot {} samples per depth ({} invalid), tiles of {} px, threshold {} x the tiles' median luminance; base pass {} samples per depth (the chains' bootstrap, {} invalid), mean luminance {:.6e}; chains on the excess {:.6e}; the error image leaves out the base pass's variance",
        p.samples,
        p.invalid,
        p.thresholds.tile,
        settings.selective_threshold,
        b.samples,
        b.invalid,
        mean(&b.image()),
        mean(&session.chains_image()),
    );
}

/// Writes the error image and the report of a finished session.
pub fn write(job: &Job, session: &Session) -> Result<()> {
    let diagnostics = session.diagnostics();
    let error_path = job.aux_file("error.exr")?;
    job.write_image(&error_path, &diagnostics.error)?;
    let mut text = String::new();
    match session.erpt_state() {
        Some(e) => super::erpt_report::lines(&mut text, job, session, e),
        None => chains(&mut text, job, session),
    }
    selective(&mut text, session);
    direct(&mut text, session);
    for line in crate::render::manifold::summary(&session.manifold_counters()) {
        let _ = writeln!(text, "{line}");
    }
    let pixels = job.pixels();
    let _ = writeln!(
        text,
        "time             bootstrap {:.2} s, chains {:.2} s",
        session.bootstrap_time().as_secs_f64(),
        session.chain_time().as_secs_f64()
    );
    let _ = writeln!(
        text,
        "convergence      {} independent groups of chains, {} rounds",
        diagnostics.groups, diagnostics.rounds
    );
    // The whole image's mean luminance is b in every round by construction, so only the quadrants
    // say anything about mixing.
    for (name, rh) in STATISTICS.iter().zip(&diagnostics.r_hat).skip(1) {
        let _ = match rh {
            Some(rh) => writeln!(text, "  R-hat {name:<22} {rh:.4}"),
            None => writeln!(text, "  R-hat {name:<22} n/a (too few groups or rounds)"),
        };
    }
    let mean_err =
        diagnostics.error.iter().map(|e| pathspace::color::luminance(*e) as f64).sum::<f64>() / pixels as f64;
    let _ = writeln!(
        text,
        "error image      {} (mean luminance of the per-pixel standard error: {mean_err:.4e})",
        error_path.display()
    );
    let report_path = job.aux_file("report.txt")?;
    pathspace::film::write_atomic(&report_path, text.as_bytes())?;
    eprint!("{text}");
    eprintln!(
        "wrote {} and {}{}",
        job.output.display(),
        job.output.with_extension("png").display(),
        if session.config().shard.is_some() { " (shard: merge with `caustic merge`)" } else { "" }
    );
    Ok(())
}

/// The scene, target, b, mutations and acceptance lines.
fn chains(text: &mut String, job: &Job, session: &Session) {
    let (config, targets) = (session.config(), session.targets());
    let (settings, range) = (&config.settings, config.chain_range());
    let bootstrap = session.bootstrap().expect("a report of a render with light");
    let total = session.chains_result();
    let pixels = job.pixels();
    let st = total.total_stats();
    let _ = writeln!(text, "scene            {}", job.scene_path.display());
    let _ = writeln!(
        text,
        "target           {:?}, max depth {}, {} chains ({}..{}), seed {}",
        config.target, config.max_depth, settings.chains, range.start, range.end, settings.seed
    );
    let _ = writeln!(
        text,
        "b                {:.6e} +- {:.2e} (bootstrap of {}, {} invalid)",
        bootstrap.b.mean,
        bootstrap.b.std_error,
        bootstrap.samples_text(),
        bootstrap.invalid
    );
    sizes(text, bootstrap);
    normalisation(text, session);
    starts(text, session);
    let _ = writeln!(
        text,
        "mutations        {} ({:.1} per pixel), {:.3} M/s",
        total.mutations,
        total.mutations as f64 / pixels as f64,
        total.mutations as f64 / session.chain_time().as_secs_f64() / 1e6
    );
    let _ = writeln!(
        text,
        "acceptance       {:.4} overall, {:.4} small steps, {:.4} large steps",
        rate(st.accepted(), st.proposed()),
        rate(st.small_accepted, st.small_proposed),
        rate(st.large_accepted, st.large_proposed)
    );
    if targets.len() > 1 {
        depths(text, session, &session.stats_per_target());
    }
    let _ = writeln!(text, "rejected invalid {} proposals (non-finite or negative f)", st.invalid);
}

/// The pilot that sized the bootstrap, if one ran: per depth its effective samples and largest
/// share, and the size N_d it chose.
fn sizes(text: &mut String, bootstrap: &metropolis::Bootstrap) {
    let Some(sz) = &bootstrap.sizes else { return };
    let per: Vec<String> = sz
        .targets
        .iter()
        .map(|c| {
            format!(
                "{} (effective {:.1}, largest {:.3})",
                c.samples,
                c.pilot.effective_samples(),
                c.pilot.largest_share()
            )
        })
        .collect();
    let _ = writeln!(
        text,
        "bootstrap sizes  pilot {} samples per target (b {:.4e}, own seed, not in b) chose N_d: {}; {} samples in all",
        sz.pilot_samples,
        sz.pilot_b,
        per.join(", "),
        bootstrap.counts.iter().sum::<usize>()
    );
}

/// What b rests on: per depth, b_d from the bootstrap, from the chains' large steps and pooled (the
/// image's), each with its standard error, and the pooled samples' effective size
/// (sum f)^2 / sum f^2 and largest sample's share of their sum.
fn normalisation(text: &mut String, session: &Session) {
    let (targets, bootstrap) = (session.targets(), session.bootstrap().expect("light"));
    let Some(norm) = session.normalisation() else { return };
    let rel = |e: &metropolis::Estimate| if e.mean > 0.0 { 100.0 * e.std_error / e.mean } else { 0.0 };
    let b = norm.b();
    let _ = writeln!(
        text,
        "b refined        {:.6e} +- {:.2e} ({:.1}%): bootstrap pooled with {} large steps (per depth below)",
        b.mean,
        b.std_error,
        rel(&b),
        norm.targets.iter().map(|t| t.large_samples).sum::<u64>()
    );
    for (t_index, (t, (n, sp))) in targets.iter().zip(norm.targets.iter().zip(&bootstrap.spread)).enumerate() {
        let name = match (t.depth(), targets.len() > 1) {
            (Some(d), true) => format!("  b[depth {d:>2}]    "),
            _ if t.is_manifold_class() => "  b[manifold]    ".to_string(),
            _ => "  b              ".to_string(),
        };
        let _ = writeln!(
            text,
            "{name}bootstrap {:.4e} +- {:.1}% (N_d {}, effective {:.1}, largest {:.4}); large steps {:.4e} +- {:.1}% ({} samples); pooled {:.4e} +- {:.1}%, effective samples {:.1}, largest sample {:.4} of the sum{}",
            n.bootstrap.mean,
            rel(&n.bootstrap),
            bootstrap.counts[t_index],
            sp.effective_samples(),
            sp.largest_share(),
            n.large.mean,
            rel(&n.large),
            n.large_samples,
            n.combined.mean,
            rel(&n.combined),
            n.effective_samples,
            n.largest_share,
            if n.refined { "" } else { " (large steps out of the fixed-point range: bootstrap alone)" }
        );
    }
}

/// How many chains share a start state (systematic resampling of the bootstrap), overall and per
/// depth.
fn starts(text: &mut String, session: &Session) {
    let (settings, bootstrap) = (&session.config().settings, session.bootstrap().expect("light"));
    let sharing = metropolis::start_sharing(bootstrap, settings);
    let _ = writeln!(
        text,
        "chain starts     {} distinct of {} chains, at most {} chains on one start",
        sharing.distinct, sharing.chains, sharing.largest
    );
    if session.targets().len() > 1 {
        let per: Vec<String> = session
            .targets()
            .iter()
            .zip(&sharing.per_target)
            .filter_map(|(t, &(c, d, l))| t.depth().filter(|_| c > 0).map(|depth| format!("{depth}: {d}/{c} max {l}")))
            .collect();
        let _ = writeln!(text, "  starts/depth   distinct/chains, most on one: {}", per.join(", "));
    }
}

/// The per-depth lines of a multiplexed render.
fn depths(text: &mut String, session: &Session, per: &[ChainStats]) {
    let (settings, bootstrap) = (&session.config().settings, session.bootstrap().expect("light"));
    let counts = metropolis::chains_per_target(bootstrap, settings);
    let _ = writeln!(text, "chains per depth {counts:?} (each depth calibrated by its own pooled b_d and mutations)");
    let prior = session.prior().expect("a chains render");
    let rare: Vec<String> = session
        .targets()
        .iter()
        .zip(&prior.targets)
        .filter(|(_, p)| p.selection < 1.0)
        .filter_map(|(t, p)| t.depth().map(|d| format!("{d}: {:.3}", p.selection)))
        .collect();
    if !rare.is_empty() {
        let _ = writeln!(
            text,
            "rare depths      owed under one chain, drew one with probability (its light divided by it): {}",
            rare.join(", ")
        );
    }
    let lost = metropolis::lost_share(bootstrap, settings);
    if lost > 0.0 {
        let _ = writeln!(text, "warning          depths without any chain in this render carry {:.3e} of b: absent from this image (present in expectation over seeds, so noisy, not biased); use more chains", lost);
    }
    for (t, s) in session.targets().iter().zip(per) {
        let name = match t.depth() {
            Some(d) => format!("depth {d:>2}  "),
            None if t.is_manifold_class() => "manifold  ".to_string(),
            None => continue,
        };
        if s.proposed() > 0 {
            let _ = writeln!(
                text,
                "  {name}     acceptance {:.4} over {} proposals",
                rate(s.accepted(), s.proposed()),
                s.proposed()
            );
        }
    }
}

/// The direct pass, dropped splats and interruption lines.
fn direct(text: &mut String, session: &Session) {
    let (config, direct) = (session.config(), session.direct());
    let image = direct.image();
    if config.runs_direct() {
        let _ = writeln!(
            text,
            "direct pass      specular-prefix paths{} per pixel: {} samples per pixel ({} per mutation per pixel), {:.2} Mrays, mean luminance {:.6e} (not in b), {} dropped samples",
            if config.manifold.enabled && config.settings.manifold_pass == metropolis::ManifoldPass::Direct {
                " and the manifold class"
            } else {
                ""
            },
            direct.spp(),
            config.settings.direct_ratio,
            session.direct_rays() as f64 / 1e6,
            image.iter().map(|p| pathspace::color::luminance(*p) as f64).sum::<f64>() / image.len() as f64,
            direct.dropped()
        );
    } else {
        let _ = writeln!(text, "direct pass      run by shard 0");
    }
    let _ = writeln!(text, "dropped splats   {}", session.chains_result().sums.dropped());
    if session.interrupted() {
        let (r, all) = (session.rounds_done(), session.all_mutations());
        let _ = writeln!(text, "interrupted      after {r} rounds; calibrated by the {all} mutations run");
    }
}
