//! Metropolis as `caustic bench` and `caustic trade` run it: the same render session and calibration
//! as `caustic render` ([`metropolis::render::Session`]), so what they measure is the product.

use metropolis::render::{Budget, Session, SessionConfig, Unobserved};
use metropolis::{ChainStats, MltSettings, MltTarget};
use pathspace::integrators::manifold::ManifoldSettings;
use pathspace::scene::Scene;
use std::time::Instant;

/// What [`mlt_for`] gives: the calibrated image, the mutations run, the acceptance counts, the
/// times of the bootstrap, the chains' start and the rounds, the dropped splats and samples, and
/// the session's time profile.
pub struct MltRun {
    /// Calibrated image (chains plus direct pass).
    pub image: Vec<pathspace::color::Rgb>,
    /// Mutations run.
    pub mutations: u64,
    /// Acceptance counts.
    pub stats: ChainStats,
    /// Seconds of the bootstrap.
    pub bootstrap_seconds: f64,
    /// Seconds of the chains' start from the bootstrap.
    pub start_seconds: f64,
    /// Seconds of the rounds: the chains' mutations with the direct pass running beside them.
    pub rounds_seconds: f64,
    /// The process's CPU seconds in the rounds (every thread's, idle spinning included).
    pub rounds_cpu_seconds: f64,
    /// Non-finite splats and direct samples dropped.
    pub dropped: u64,
    /// Where the session's time went across threads.
    pub profile: metropolis::profile::RunProfile,
}

/// Metropolis on `scene` (its max depth) with `target` and `settings`, unsharded, to `budget`: a
/// mutation count gives the image of `caustic render --mutations-per-pixel` with the same seed, bit
/// for bit; a time budget counts the bootstrap against it, as it would for a user. Manifold sampling
/// is off (as `caustic render` has it for mlt under the default `render.manifold: Auto`).
pub fn mlt_for(scene: &Scene, budget: Budget, target: MltTarget, settings: MltSettings) -> anyhow::Result<MltRun> {
    mlt_with_manifold(scene, budget, target, settings, ManifoldSettings::off())
}

/// [`mlt_for`] with specular manifold sampling as `manifold` says (its class leaves the chains for
/// the per-pixel manifold pass when it is enabled, as `caustic render --integrator mlt --manifold`).
pub fn mlt_with_manifold(
    scene: &Scene,
    budget: Budget,
    target: MltTarget,
    settings: MltSettings,
    manifold: ManifoldSettings,
) -> anyhow::Result<MltRun> {
    let config = SessionConfig { target, manifold, ..SessionConfig::new(settings, scene.settings.max_depth) };
    let t = Instant::now();
    let mut session = Session::new(scene, config)?;
    let boot = t.elapsed();
    let budget = match budget {
        Budget::Time(d) => Budget::Time(d.saturating_sub(boot)),
        b => b,
    };
    let t = Instant::now();
    session.start(budget, None)?;
    let start = t.elapsed();
    let (t, cpu) = (Instant::now(), super::cpu_time::CpuClock::start());
    let Ok(()) = session.run(&mut Unobserved);
    let (rounds, rounds_cpu) = (t.elapsed(), cpu.seconds());
    let total = session.chains_result();
    Ok(MltRun {
        image: session.image(),
        mutations: total.mutations,
        stats: total.total_stats(),
        bootstrap_seconds: boot.as_secs_f64(),
        start_seconds: start.as_secs_f64(),
        rounds_seconds: rounds.as_secs_f64(),
        rounds_cpu_seconds: rounds_cpu,
        dropped: total.sums.dropped() + session.direct().dropped(),
        profile: session.profile().clone(),
    })
}
