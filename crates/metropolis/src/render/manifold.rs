//! The manifold class in a Metropolis render: the paths specular manifold sampling renders (read
//! from the light: the light, one or two caster vertices on mirrors or smooth glass, then a
//! non-specular vertex; pathspace's [`ManifoldBdpt`](pathspace::integrators::bdpt::ManifoldBdpt)
//! defines the class) leave the chains' path targets and are rendered by one of two passes,
//! [`ManifoldPass`] (the settings' `manifold_pass`, the command line's `--manifold-pass`).
//!
//! With manifold sampling on ([`SessionConfig::manifold`](super::SessionConfig::manifold): the
//! scene's `render.manifold` or the command line's `--manifold`), every path target skips the class
//! with the predicate BDPT's partition uses ([`evaluate_strategy_outside`],
//! [`evaluate_full_outside`]), and so do the bootstrap, the large steps, energy redistribution and
//! selective Metropolisation, which evaluate the same targets. The class itself is
//! [`ManifoldClass`]: a camera subpath with the manifold estimate at every non-specular vertex. It
//! has no specular prefix (its last scattering vertex is a caster after a non-specular one), so
//! the three parts (direct, class, chains) are disjoint and hold every path.
//!
//! - `Direct` (the default): the [direct pass](crate::direct) adds the estimate to each of its
//!   samples, drawn from the same seeded sample stream after the path tracer's numbers, into the
//!   same exact sums: no share of b, no chain correlation.
//! - `Chains`: the estimate, as a function of a primary sample (the raster position uniform over
//!   the camera's window, the subpath, the estimates; [`ManifoldClass::evaluate`]), is one more
//!   chain target ([`manifold_class_target`](super::targets::manifold_class_target)) beside the
//!   depths, with its own b_c from the bootstrap and the large steps and its own share of the
//!   chains in proportion to b_c, like a depth. One function, [`ManifoldClass::radiance`], builds the
//!   estimate for both passes, from whatever sampler it is given.
//!
//! Every number of a chain state comes from its primary sample, and f is a deterministic function
//! of it, including the Bernoulli trials' unbounded count: each estimate reads a fixed set of
//! coordinates (its light point, one key, its first seed;
//! [`keyed_numbers`](pathspace::integrators::manifold::keyed_numbers)) and its trials read a
//! counter-based stream keyed by that one coordinate
//! ([`Trials::Keyed`](pathspace::integrators::manifold::Trials::Keyed)). Drawing the trials from
//! the lazy primary sample itself would be exact too, but it would grow a chain's vector (and its
//! checkpoint) by 4 + k coordinates per trial, up to the cap of 100,000 trials, make every small
//! step perturb all of them, and shift the coordinates of every later estimate whenever a trial
//! count changed, so that a small step at one vertex would redraw the estimates after it; keyed,
//! a state reads 9 + k coordinates per estimate, and a small step of the key redraws the count
//! (a fresh, unbiased estimate of the same reciprocal probability) and nothing else. The per-pixel
//! pass uses the same keyed trials.
//!
//! Why the class would leave the path targets at all: the chains' trapped states on
//! `cornell-caustics` (16,000 to 100,000 times their depth's mean) are class paths, the floor seen
//! through the glass sphere and lit through it, which BDPT's strategies find with tiny
//! probability; the manifold estimate finds them at every sample.
//!
//! Measured at equal work (one thread, mutation counts set from pilot runs for about 20 s of user
//! time each, which came out at 18-30 s; the machine was shared, so CPU time rather than wall time),
//! 128 x 128, seeds 0 and 1, relative MSE by `caustic compare` against `scenes/refs/<scene>.exr`:
//! `caustic render S --integrator mlt --no-manifold | --manifold --manifold-pass direct|chains
//! --mutations-per-pixel N --seed 0|1 --threads 1`. Per scene: off, direct, chains (N; user s).
//!
//! | scene | off | direct | chains |
//! |---|---|---|---|
//! | point-caustic | 0.0042, 0.0008 (466; 18 s) | 6.2, 1.05 (170; 22 s) | 0.014, 0.015 (61; 24-28 s) |
//! | cornell-caustics | 0.0063, 0.026 (300; 18-20 s) | 0.14, 0.049 (40; 23 s) | 0.0092, 0.20 (90; 20-21 s) |
//! | pool | 0.077, 0.047 (270; 25-28 s) | 0.023, 0.022 (26; 29-30 s) | 0.10, 0.12 (10; 25-26 s) |
//! | water-tank | 1.07, 0.049 (365; 25-30 s) | 0.071, 0.11 (51; 24-25 s) | 0.025, 0.024 (40; 26 s) |
//!
//! The point-caustic figures are against its first reference, plain BDPT, which lacked the caustic
//! seen through the sphere (no strategy connects it from a point light), so they favour leaving the
//! class out; against the corrected reference (BDPT with manifold sampling, 2026-12-24) the chains
//! alone gave 3.0e-3 to 3.8e-3 at 200 mutations per pixel (7 s) and the direct pass 9.5e-3 to 0.12
//! (24 s), the ordering unchanged (`caustic::Integrator::manifold_settings` has the figures).
//!
//! water-tank has no reference in `scenes/refs`: its provisional one is `pt` with manifold
//! sampling (Auto), 1024 samples per pixel (two shards of 512, seed 4242, merged; the two halves
//! differ by a relative MSE of 0.18). cornell-caustics' light is one Auto leaves out, so those
//! figures are `--manifold`'s (On) alone. The chains' variant spends most of its mutations on the
//! class where the class holds most of b (pool: 10 mutations per pixel in 26 s against the direct
//! pass's 26), and a class state costs the manifold estimates at several vertices; the direct pass
//! pays one estimate per vertex per sample with no share of b. Neither pass wins everywhere: the
//! chains are best on water-tank (3-4x below the direct pass), the direct pass on pool (5x below
//! the chains, which lose to no manifold sampling there), and no manifold sampling on the point
//! light's caustic seen directly (point-caustic, found by light tracing and explored well by the
//! chains) and on cornell-caustics. Hence the defaults: `manifold_pass: Direct` (never worse
//! than no manifold sampling on the two scenes Auto takes, pool and water-tank), and Auto in
//! `mlt` (the `caustic` binary's `resolve_manifold`) takes the small area lights Auto picks and
//! leaves point and spot lights to the chains
//! ([`ManifoldSettings::delta_lights`](pathspace::integrators::manifold::ManifoldSettings::delta_lights)).
//!
//! This file is the one place the Metropolis render touches pathspace's manifold API. The target
//! `pt` (`--mlt-target pt`) does not leave the class out and is refused with manifold sampling on.

use super::config::SessionConfig;
use super::targets::MltTarget;
use crate::direct::{CHAIN_MIN_DEPTH, CHAIN_PATHS};
use crate::error::MltError;
use crate::settings::ManifoldPass;
use pathspace::integrators::bdpt::{
    evaluate_full_outside, evaluate_strategy_outside, BdptSettings, ManifoldClass, PathContribution,
};
use pathspace::integrators::manifold::ManifoldSettings;
use pathspace::integrators::PixelEstimator;
use pathspace::sampling::Sampler;
use pathspace::scene::Scene;

/// The manifold settings of a render whose switch is `enabled` (the scene's `render.manifold` with
/// the command line's override), the library's defaults otherwise.
pub fn settings(enabled: bool) -> ManifoldSettings {
    ManifoldSettings { enabled, ..ManifoldSettings::default() }
}

/// Refuses a target that cannot leave the class out when manifold sampling is on.
pub(crate) fn check_target(target: MltTarget, manifold: &ManifoldSettings) -> Result<(), MltError> {
    if manifold.enabled && target == MltTarget::Pt {
        return Err(MltError::InvalidSettings(
            "--mlt-target pt does not leave the manifold class out of its chains: use --mlt-target multiplexed or bdpt with manifold sampling, or turn it off (--no-manifold)".into(),
        ));
    }
    Ok(())
}

/// One multiplexed state of `depth` without the class: the chains' paths ([`CHAIN_PATHS`]).
pub(crate) fn strategy(
    scene: &Scene,
    depth: u32,
    manifold: &ManifoldSettings,
    sampler: &mut dyn Sampler,
) -> PathContribution {
    evaluate_strategy_outside(scene, (depth, None), CHAIN_PATHS, manifold, sampler)
}

/// One full bidirectional state without the class: the chains' paths of [`CHAIN_MIN_DEPTH`] and more.
pub(crate) fn full(
    scene: &Scene,
    settings: &BdptSettings,
    manifold: &ManifoldSettings,
    sampler: &mut dyn Sampler,
) -> PathContribution {
    evaluate_full_outside(scene, settings, (CHAIN_MIN_DEPTH, CHAIN_PATHS), manifold, sampler)
}

/// The class at `max_depth`, or None when manifold sampling renders nothing in `scene` (off, or no
/// caster).
pub(crate) fn class(scene: &Scene, max_depth: u32, manifold: &ManifoldSettings) -> Option<ManifoldClass> {
    (manifold.longest_chain() > 0 && !scene.casters.is_empty())
        .then_some(ManifoldClass { max_depth, manifold: *manifold })
}

/// The per-pixel estimator of the class at `max_depth`, or None when manifold sampling renders
/// nothing in `scene`: the direct pass then draws exactly what it drew without.
pub(crate) fn class_estimator(
    scene: &Scene,
    max_depth: u32,
    manifold: &ManifoldSettings,
) -> Option<impl PixelEstimator> {
    class(scene, max_depth, manifold)
}

/// The manifold settings the direct pass renders the class under: the render's under
/// [`ManifoldPass::Direct`], off under [`ManifoldPass::Chains`] (the class is the chains' then).
pub(crate) fn direct_settings(config: &SessionConfig) -> ManifoldSettings {
    match config.settings.manifold_pass {
        ManifoldPass::Direct => config.manifold,
        ManifoldPass::Chains => ManifoldSettings::off(),
    }
}

/// Whether the render's chains include the class's own target.
pub(crate) fn in_chains(config: &SessionConfig) -> bool {
    config.settings.manifold_pass == ManifoldPass::Chains && config.manifold.longest_chain() > 0
}
