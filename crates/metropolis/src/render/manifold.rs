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
//! Measured for the direct pass before the chains' variant (128 x 128, one thread, seeds 0 to 4,
//! relative MSE against `scenes/refs`): on `cornell-caustics` at 64 mutations per pixel, with it
//! 0.082/0.034/0.143/0.032/0.067 at 30-34 s user, without it 0.022/0.106/0.114/0.052/0.064 at
//! 5-6 s; at equal time (512 mutations per pixel without it, 25-30 s)
//! 0.0042/0.018/0.091/0.026/0.018. On `point-caustic` (a point light's caustic, where the estimate
//! is heaviest-tailed) at 64 mutations per pixel, with it 0.136/6.26/0.174/0.158/0.067, without it
//! 0.120/0.0044/0.0075/0.0045/0.0085.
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
