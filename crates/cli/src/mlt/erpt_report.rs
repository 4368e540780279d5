//! The report lines of an energy-redistribution render: b (which only sets the deposit quantum),
//! the seeds, their chains and acceptance.

use super::Job;
use metropolis::erpt::ErptState;
use metropolis::render::Session;
use std::fmt::Write as _;

/// The scene, b, seeds, chains and acceptance lines.
pub fn lines(text: &mut String, job: &Job, session: &Session, e: &ErptState) {
    let (config, s) = (session.config(), &e.stats);
    let settings = &config.settings;
    let _ = writeln!(text, "scene            {}", job.scene_path.display());
    let _ = writeln!(
        text,
        "estimator        erpt, target {:?}, max depth {}, seed {}: chain length {}, at most {} chains per seed, {} per seed on average",
        config.target, config.max_depth, settings.seed, e.params.chain_length, e.params.max_chains, settings.erpt_chains_per_seed
    );
    if let Some(b) = session.bootstrap() {
        let _ = writeln!(
            text,
            "b                {:.6e} +- {:.2e} ({} bootstrap samples per target; sets the deposit quantum {:.4e} only)",
            b.b.mean, b.b.std_error, b.samples, e.params.quantum
        );
    }
    let lit = if s.seeds > 0 { s.lit as f64 / s.seeds as f64 } else { 0.0 };
    let _ = writeln!(
        text,
        "seeds            {} per target ({} in all, {:.4} lit, {} capped, largest expected chains {:.1})",
        e.seeds, s.seeds, lit, s.capped, s.max_lambda
    );
    let acc = if s.steps > 0 { s.accepted as f64 / s.steps as f64 } else { 0.0 };
    let rate = s.steps as f64 / session.chain_time().as_secs_f64().max(1e-9) / 1e6;
    let per_pixel = s.steps as f64 / job.pixels() as f64;
    let _ = writeln!(
        text,
        "chains           {} chains, {} small steps ({per_pixel:.1} per pixel), {rate:.3} M/s, acceptance {acc:.4}",
        s.chains, s.steps
    );
    let _ = writeln!(text, "rejected invalid {} seeds and proposals (non-finite or negative f)", s.invalid);
}
