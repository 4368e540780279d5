//! Selective Metropolisation inside a render session ([`super::selective`]): the pilot, the
//! thresholded targets, the base pass and the chains' bootstrap from it at [`Session::new`]; the
//! chains' part of the mutation budget at [`Session::start`]; the refusals (resume, shards, time
//! budgets) before anything renders. With the BDPT base ([`super::selective_bdpt`]) the pilot is
//! the same, the base pass is per-pixel BDPT cut per strategy, and the chains on the excess take
//! their own bootstrap; the base pass then comes on top of the mutation budget.

use super::config::SessionConfig;
use super::schedule::Budget;
use super::selective::{BasePass, Pilot, SelectiveBase};
use super::selective_bdpt;
use super::session::{Observer, Session};
use super::state::SessionState;
use super::targets::RenderTarget;
use crate::bootstrap::Bootstrap;
use crate::direct::direct_spp_for;
use crate::error::MltError;
use crate::settings::Estimator;
use pathspace::color::Rgb;
use pathspace::integrators::Progress;
use pathspace::scene::Scene;
use std::sync::Arc;

/// The selective part of a session.
#[derive(Debug)]
pub(super) struct SelectiveRun {
    /// What the pilot measured, its thresholds included.
    pub(super) pilot: Pilot,
    /// The base pass.
    pub(super) base: BasePass,
    /// Depth targets.
    depths: u64,
}

impl SelectiveRun {
    /// Mutations the pilot and the base pass take from the chains' budget (over every depth): the
    /// chains' base is counted in evaluations, the BDPT base comes on top of the budget.
    pub(super) fn work(&self) -> u64 {
        let base = if self.base.kind == SelectiveBase::Chains { self.base.samples } else { 0 };
        (self.pilot.samples + base).saturating_mul(self.depths)
    }
}

/// Refuses what a selective render cannot do, with the reason.
fn refuse(what: &str) -> MltError {
    MltError::InvalidSettings(format!("--mlt-estimator selective {what}"))
}

/// The targets, their bootstrap and the selective part of a session of `settings` (the pilot and
/// the base pass run here when it is selective; otherwise the plain bootstrap of `targets`).
pub(super) type Prepared<'a> = (Vec<RenderTarget<'a>>, Result<Bootstrap, MltError>, Option<SelectiveRun>);

/// Prepares the targets and bootstrap of a session of `scene` under `config`; see [`Prepared`].
pub(super) fn prepare<'a>(
    targets: Vec<RenderTarget<'a>>,
    scene: &Scene,
    config: &SessionConfig,
) -> Result<Prepared<'a>, MltError> {
    let settings = &config.settings;
    let size = (scene.camera.width, scene.camera.height);
    if settings.estimator != Estimator::Selective || targets.is_empty() {
        let bootstrap = Bootstrap::new(&targets, settings);
        return Ok((targets, bootstrap, None));
    }
    if config.shard.is_some() {
        return Err(refuse("does not split into shards (its pilot and base pass are not sharded): render it whole"));
    }
    if settings.bootstrap_pilot > 0 && settings.selective_base == SelectiveBase::Chains {
        return Err(refuse("with its chains base pass takes that pass as its bootstrap, sized by its share: leave --bootstrap-pilot out"));
    }
    let d = targets.len();
    let total = settings.total_mutations(size.0 as u64 * size.1 as u64);
    if settings.selective_base == SelectiveBase::Bdpt {
        selective_bdpt::check(config)?;
    }
    let pilot = Pilot::run(&targets, settings, Pilot::samples_for(settings, total, d), size);
    if settings.selective_base == SelectiveBase::Bdpt {
        let base = selective_bdpt::run_base(scene, config, &pilot.thresholds);
        let targets = selective_bdpt::cut_targets(targets, scene, &pilot.thresholds);
        let bootstrap = Bootstrap::new(&targets, settings);
        return Ok((targets, bootstrap, Some(SelectiveRun { pilot, base, depths: d as u64 })));
    }
    let thresholds = Arc::new(pilot.thresholds.clone());
    let n = BasePass::samples_for(settings, total, d);
    let (base, values) = BasePass::run(&targets, &thresholds, settings.seed, n, size);
    let bootstrap = Bootstrap::from_values(values, n as usize, d, settings.seed);
    let targets = targets.into_iter().map(|t| t.with_threshold(thresholds.clone())).collect();
    Ok((targets, bootstrap, Some(SelectiveRun { pilot, base, depths: d as u64 })))
}

impl Session<'_> {
    /// The chains' part of `budget` in a selective session (`budget` itself otherwise); refuses a
    /// resume and a time budget.
    pub(super) fn start_selective(
        &mut self,
        budget: Budget,
        resume: Option<&SessionState>,
    ) -> Result<Budget, MltError> {
        let Some(s) = &self.selective else { return Ok(budget) };
        if resume.is_some() {
            return Err(refuse(
                "keeps no checkpoint (its base pass is not in the session state): render it again instead of --resume",
            ));
        }
        let Budget::Mutations(total) = budget else {
            return Err(refuse("splits a mutation budget between its passes: give --mutations-per-pixel, not --time"));
        };
        Ok(Budget::Mutations(total.saturating_sub(s.work())))
    }

    /// Evaluations of the pilot and the base pass (0 for other estimators).
    pub(super) fn selective_work(&self) -> u64 {
        self.selective.as_ref().map_or(0, SelectiveRun::work)
    }

    /// A selective render whose excess carries no light: the direct pass beside the base pass.
    pub(super) fn run_selective_alone<O: Observer>(&mut self, observer: &mut O) {
        if !self.config.runs_direct() || observer.stop() {
            return;
        }
        let pixels = self.scene.camera.width as u64 * self.scene.camera.height as u64;
        let total = self.config.settings.total_mutations(pixels);
        let spp = direct_spp_for(self.config.settings.direct_ratio, total, pixels);
        if let Some(rays) = self.direct.advance_to(self.scene, spp, &Progress::default()) {
            self.direct_rays += rays.extension + rays.shadow;
        }
    }

    /// The base pass (None unless the session is selective).
    pub fn selective_base(&self) -> Option<&BasePass> {
        self.selective.as_ref().map(|s| &s.base)
    }

    /// The selective pilot (None unless the session is selective).
    pub fn selective_pilot(&self) -> Option<&Pilot> {
        self.selective.as_ref().map(|s| &s.pilot)
    }

    /// `image` plus the base pass's image (unchanged unless the session is selective).
    pub(super) fn plus_base(&self, mut image: Vec<Rgb>) -> Vec<Rgb> {
        if let Some(s) = &self.selective {
            for (a, b) in image.iter_mut().zip(s.base.image()) {
                *a += b;
            }
        }
        image
    }
}
