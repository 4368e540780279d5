//! The Metropolis render session: bootstrap, chain groups, rounds, the direct pass, diagnostics and
//! the resumable state of one render (or one shard of it), run to a mutation count or a time budget.
//!
//! [`Session::new`] runs the bootstrap; [`Session::start`] starts the chain groups from it (or
//! restores them from a [`SessionState`]) and fixes the [`Plan`]; [`Session::run`] runs the rounds,
//! telling an [`Observer`] after each one and asking it before each one whether to stop, so a stop
//! request always falls between rounds: every chain has then run the same rounds and the calibration
//! by the mutations run stays exact. After each round the direct pass catches up to the mutations
//! run ([`direct_spp_for`]).
//!
//! When the bootstrap finds no light (b = 0, or no target at all) the session renders the direct
//! pass alone: as many samples as the chains' mutations would have given, or passes until the time
//! budget (counted from [`Session::new`]) is spent.

use super::config::SessionConfig;
use super::diagnostics::Statistics;
use super::schedule::{Budget, Plan, PlanInput};
use super::state::{restore, Group, SessionState};
use super::targets::{manifold_class_target, render_targets_outside, specular_hits, RenderTarget};
use crate::bootstrap::Bootstrap;
use crate::direct::{direct_spp_for, DirectPass};
use crate::error::MltError;
use crate::normalisation::{Normalisation, Prior};
use crate::profile::{RegionLog, RunProfile, Work};
use crate::run::{ChainSet, ChainsResult};
use crate::settings::Estimator;
use pathspace::color::Rgb;
use pathspace::integrators::Progress;
use pathspace::scene::Scene;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// What a session tells its caller while it runs.
pub trait Observer {
    /// What [`after_round`](Self::after_round) may fail with.
    type Error;

    /// Asked before every round (and every step of a direct-only render): true stops the run there.
    fn stop(&mut self) -> bool {
        false
    }

    /// Told after every round (progress, snapshots); an error ends the run with it.
    fn after_round(&mut self, _session: &Session<'_>) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// An observer that watches nothing and never stops.
#[derive(Clone, Copy, Debug, Default)]
pub struct Unobserved;

impl Observer for Unobserved {
    type Error = std::convert::Infallible;
}

/// The chains of a started session and what they did.
#[derive(Debug)]
pub(super) struct Chains {
    pub(super) plan: Plan,
    pub(super) budget: Budget,
    pub(super) groups: Vec<Group>,
    pub(super) round: u64,
    pub(super) all_mutations: u64,
    pub(super) started: Instant,
    pub(super) time: Duration,
    /// The bootstrap's part of every target's normalisation.
    pub(super) prior: Prior,
}

/// One Metropolis render (or one shard of it); see the module documentation.
#[derive(Debug)]
pub struct Session<'a> {
    pub(super) scene: &'a Scene,
    pub(super) config: SessionConfig,
    pub(super) targets: Vec<RenderTarget<'a>>,
    pub(super) bootstrap: Result<Bootstrap, (u64, u64)>,
    created: Instant,
    pub(super) bootstrap_time: Duration,
    pub(super) direct: DirectPass,
    pub(super) direct_rays: u64,
    budget: Option<Budget>,
    pub(super) chains: Option<Chains>,
    pub(super) erpt: Option<super::erpt_run::ErptRun>,
    pub(super) selective: Option<super::selective_run::SelectiveRun>,
    pub(super) interrupted: bool,
    pub(super) profile: RunProfile,
}

impl<'a> Session<'a> {
    /// A session of `scene` under `config`, with its bootstrap run (in the current rayon pool).
    /// No light for the chains is not an error: see [`no_light`](Self::no_light).
    pub fn new(scene: &'a Scene, config: SessionConfig) -> Result<Self, MltError> {
        config.settings.validate()?;
        let created = Instant::now();
        super::manifold::check_target(config.target, &config.manifold)?;
        let mut targets = render_targets_outside(scene, config.target, config.max_depth, &config.manifold);
        if super::manifold::in_chains(&config) && !targets.is_empty() {
            targets.extend(manifold_class_target(scene, config.max_depth, &config.manifold));
        }
        let (targets, bootstrap, selective) = super::selective_run::prepare(targets, scene, &config)?;
        let bootstrap = match bootstrap {
            Ok(b) => Ok(b),
            Err(MltError::NoLight { states, invalid }) => Err((states, invalid)),
            Err(MltError::TargetCount { found: 0, .. }) => Err((0, 0)),
            Err(e) => return Err(e),
        };
        let direct_manifold = super::manifold::direct_settings(&config);
        let direct = DirectPass::new(scene, config.settings.seed, config.max_depth)
            .with_manifold(direct_manifold)
            .with_specular_hits(specular_hits(scene, config.target, &config.manifold));
        let bootstrap_time = created.elapsed();
        Ok(Self {
            scene,
            config,
            targets,
            bootstrap,
            created,
            bootstrap_time,
            direct,
            direct_rays: 0,
            budget: None,
            chains: None,
            erpt: None,
            selective,
            interrupted: false,
            profile: RunProfile::new(),
        })
    }

    /// [`new`](Self::new), [`start`](Self::start) and [`run`](Self::run) unobserved: the finished
    /// render, whose [`image`](Self::image) is the calibrated image.
    pub fn render(scene: &'a Scene, config: SessionConfig, budget: Budget) -> Result<Self, MltError> {
        let mut s = Self::new(scene, config)?;
        s.start(budget, None)?;
        let Ok(()) = s.run(&mut Unobserved);
        Ok(s)
    }

    /// Starts the chain groups from the bootstrap, or restores them (and the direct pass) from
    /// `resume`, and plans the rounds to `budget`. A session without light only keeps the budget.
    pub fn start(&mut self, budget: Budget, resume: Option<&SessionState>) -> Result<(), MltError> {
        let budget = self.start_selective(budget, resume)?;
        self.budget = Some(budget);
        let Ok(bootstrap) = &self.bootstrap else { return Ok(()) };
        if self.config.settings.estimator == Estimator::Erpt {
            let b = bootstrap.b.mean;
            return self.start_erpt(budget, resume, b);
        }
        let started = Instant::now();
        let settings = &self.config.settings;
        let ranges = self.config.group_ranges();
        let (w, h) = (self.scene.camera.width, self.scene.camera.height);
        let input = PlanInput {
            budget,
            pixels: w as u64 * h as u64,
            chains: settings.chains,
            mutations_per_pixel: settings.mutations_per_pixel,
        };
        let (groups, plan, round, all_mutations) = match resume {
            None => {
                // Every group's chains start in one parallel region.
                let log = RegionLog::new();
                let groups: Vec<Result<Group, MltError>> = ranges
                    .par_iter()
                    .map(|r| {
                        let set = ChainSet::start_logged(&self.targets, bootstrap, settings, r.clone(), &log)?;
                        Ok(Group { set, result: ChainsResult::new(w, h), series: Vec::new() })
                    })
                    .collect();
                self.profile.add_region(log);
                (groups.into_iter().collect::<Result<Vec<_>, _>>()?, Plan::fresh(&input, 0), 0, 0)
            }
            Some(m) => {
                let groups = restore(m, bootstrap, settings, &ranges)?;
                restore_direct(&mut self.direct, &self.config, (w, h), m)?;
                let plan = {
                    let chains: Vec<_> = groups.iter().flat_map(|g| g.set.chains()).collect();
                    Plan::resumed(&input, m.schedule, m.rounds, &chains)?
                };
                (groups, plan, m.rounds, m.all_mutations)
            }
        };
        let (time, prior) = (Duration::ZERO, Prior::of(bootstrap, settings));
        self.chains = Some(Chains { plan, budget, groups, round, all_mutations, started, time, prior });
        Ok(())
    }

    /// Runs the rounds of the plan (or, without light, the direct pass alone) until they are done,
    /// the time budget is spent, or `observer` asks to stop.
    pub fn run<O: Observer>(&mut self, observer: &mut O) -> Result<(), O::Error> {
        if self.erpt.is_some() {
            return self.run_erpt(observer);
        }
        if self.chains.is_none() && self.selective.is_some() {
            self.run_selective_alone(observer);
            return Ok(());
        }
        if self.chains.is_none() {
            if self.config.direct_pass {
                self.run_direct_only(observer);
            }
            return Ok(());
        }
        while !self.is_complete() {
            let c = self.chains.as_ref().expect("started");
            if observer.stop() {
                self.interrupted = true;
                break;
            }
            if let Budget::Time(limit) = c.budget {
                if c.started.elapsed() >= limit && c.round > c.plan.first {
                    break;
                }
            }
            self.run_round();
            observer.after_round(self)?;
        }
        if let Some(c) = &mut self.chains {
            c.time = c.started.elapsed();
        }
        Ok(())
    }

    /// Runs the next round of every group and advances the direct pass to the mutations run after
    /// it, all in one parallel region: every chain's part of the round, each group's bookkeeping
    /// once its chains are done (its round statistics and the merge of its sums) and the direct
    /// pass's rows are tasks of the current rayon pool, so the one barrier is the round's end.
    pub fn run_round(&mut self) {
        let selective_work = self.selective_work();
        let Some(c) = &mut self.chains else { return };
        let (settings, scene, profile) = (&self.config.settings, self.scene, &mut self.profile);
        let size = (scene.camera.width, scene.camera.height);
        let pixels = size.0 as u64 * size.1 as u64;
        let (r, plan) = (c.round, &c.plan);
        // The round's mutations per target over this process's chains: each group's round image
        // in the convergence series is calibrated as an estimate of the whole, under the bootstrap's
        // normalisation (fixed, so the series depends on the group's own chains alone).
        let per_target = profile.serial(|| {
            let mut per_target = vec![0u64; self.targets.len()];
            for ch in c.groups.iter().flat_map(|g| g.set.chains()) {
                per_target[ch.target()] += plan.chain_mutations(r, ch.index());
            }
            per_target
        });
        let work = c.all_mutations + plan.round_mutations(r) + selective_work;
        let direct_spp = self.config.runs_direct().then(|| direct_spp_for(settings.direct_ratio, work, pixels));
        let log = RegionLog::new();
        let norm = Normalisation::bootstrap_only(&c.prior);
        let round = RoundContext {
            targets: &self.targets,
            settings,
            plan,
            round: r,
            round_total: per_target.iter().sum(),
            per_target: &per_target,
            norm: &norm,
            size,
            log: &log,
        };
        let direct = &mut self.direct;
        let ((), rays) = rayon::join(
            || c.groups.par_iter_mut().for_each(|g| round.run_group(g)),
            || direct_spp.map(|spp| direct.advance_logged(scene, spp, &log)),
        );
        profile.add_region(log);
        profile.rounds += 1;
        c.all_mutations += plan.round_mutations(r);
        c.round += 1;
        if let Some(rays) = rays {
            self.direct_rays += rays.extension + rays.shadow;
        }
    }

    /// Where the session's time went across threads so far (the bootstrap left out).
    pub fn profile(&self) -> &RunProfile {
        &self.profile
    }

    /// Restores the direct pass from a checkpoint.
    pub(super) fn restore_direct(&mut self, m: &SessionState) -> Result<(), MltError> {
        let size = (self.scene.camera.width, self.scene.camera.height);
        restore_direct(&mut self.direct, &self.config, size, m)
    }

    fn run_direct_only<O: Observer>(&mut self, observer: &mut O) {
        let (ratio, scene) = (self.config.settings.direct_ratio, self.scene);
        let pixels = scene.camera.width as u64 * scene.camera.height as u64;
        let step = direct_spp_for(ratio, pixels, pixels);
        let goal = match self.budget {
            Some(Budget::Mutations(total)) => direct_spp_for(ratio, total, pixels),
            _ => u32::MAX,
        };
        while self.direct.spp() < goal {
            if self.direct.spp() > 0 && observer.stop() {
                self.interrupted = true;
                return;
            }
            let out_of_time = matches!(self.budget, Some(Budget::Time(t)) if self.created.elapsed() >= t);
            if out_of_time && self.direct.spp() > 0 {
                break;
            }
            let next = self.direct.spp().saturating_add(step).min(goal);
            self.direct.advance_to(scene, next, &Progress::default());
        }
    }
}

/// The direct pass of checkpoint `m`, checked against the image size `(w, h)`.
fn restore_direct(
    direct: &mut DirectPass,
    config: &SessionConfig,
    (w, h): (u32, u32),
    m: &SessionState,
) -> Result<(), MltError> {
    if let Some(d) = &m.direct {
        let sizes = [(d.sums.width(), d.sums.height()), (d.squares.width(), d.squares.height())];
        if sizes != [(w, h); 2] {
            return Err(MltError::StateMismatch(format!("the checkpoint's direct pass is not {w}x{h}")));
        }
        let hits = direct.specular_hits();
        *direct = DirectPass::from_state(d.clone(), config.settings.seed, config.max_depth)
            .with_manifold(super::manifold::direct_settings(config))
            .with_specular_hits(hits);
    }
    Ok(())
}

/// Rows of the image per bookkeeping task of a group's round.
const BOOKKEEPING_ROWS: usize = 16;

/// What every group's part of a round reads.
struct RoundContext<'r, 'a> {
    targets: &'r [RenderTarget<'a>],
    settings: &'r crate::settings::MltSettings,
    plan: &'r Plan,
    round: u64,
    /// The round's mutations per target, and in all, over this process's chains.
    per_target: &'r [u64],
    round_total: u64,
    norm: &'r Normalisation,
    size: (u32, u32),
    log: &'r RegionLog,
}

impl RoundContext<'_, '_> {
    /// Group `g`'s round: its chains' mutations (tasks of the region), then its bookkeeping in
    /// tasks of [`BOOKKEEPING_ROWS`] rows each (that part of the round image, formed pixel by pixel,
    /// and the move of those pixels' sums into the group's), and last the round image's statistics
    /// for the convergence series, summed in pixel order (one task).
    fn run_group(&self, g: &mut Group) {
        let (plan, r) = (self.plan, self.round);
        let counts = g.set.run_round(self.targets, self.settings, |i| plan.chain_mutations(r, i), self.size, self.log);
        let (w, h) = (self.size.0 as usize, self.size.1 as usize);
        let mut image = vec![Rgb::ZERO; w * h];
        let scales = match g.set.round_sums() {
            Some(sums) => self.norm.part_scales(sums, |t| self.per_target[t], self.round_total),
            None => return,
        };
        self.log.task(Work::Bookkeeping, || g.set.drain_round_counts(&mut g.result.sums));
        let (sums, total) = (g.set.round_sums().expect("a round ran"), &g.result.sums);
        let chunk = BOOKKEEPING_ROWS * w;
        image.par_chunks_mut(chunk.max(1)).enumerate().for_each(|(c, out)| {
            self.log.task(Work::Bookkeeping, || {
                let pixels = c * chunk..c * chunk + out.len();
                let mut at = out.iter_mut();
                sums.drain_pixels_with_image(total, &scales, pixels, |p| *at.next().expect("one per pixel") = p);
            })
        });
        self.log.task(Work::Bookkeeping, || {
            let mut stats = Statistics::new(w, h);
            image.iter().for_each(|&p| stats.push(p));
            g.series.push(stats.finish());
            g.result.stats.extend(counts.stats);
            g.result.mutations += counts.mutations;
        });
    }
}
