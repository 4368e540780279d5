//! The energy-redistribution estimator inside a render session: rounds of seeds to a mutation
//! budget (the seeds it buys, [`ErptParams::seeds_for`]) or a time budget (rounds of the seeds of one
//! mutation per pixel until the time is spent), the direct pass paced by the nominal chain steps,
//! and the resumable state. The image is calibrated by the seeds done, so rounds, interrupts and
//! resumes never change it beyond the number of seeds. A shard runs its contiguous part of the seed
//! range of a mutation budget ([`Shard::chains`](super::Shard::chains) of the seed count); merged
//! shards are calibrated by their seeds together ([`calibrate_erpt`](super::calibrate_erpt)).

use super::schedule::{rounds_for, Budget, Schedule};
use super::session::{Observer, Session};
use super::state::SessionState;
use crate::direct::direct_spp_for;
use crate::erpt::{ErptParams, ErptState};
use crate::error::MltError;
use pathspace::integrators::Progress;
use std::time::{Duration, Instant};

/// The energy-redistribution part of a started session.
#[derive(Debug)]
pub(super) struct ErptRun {
    pub(super) budget: Budget,
    /// Seed indices this process runs (None under a time budget).
    pub(super) goal: Option<u64>,
    /// Seed indices of the whole render, every shard (None under a time budget).
    pub(super) render_seeds: Option<u64>,
    /// Seed indices per round.
    pub(super) chunk: u64,
    /// Nominal chain steps per seed index.
    pub(super) steps_per_seed: u64,
    pub(super) state: ErptState,
    pub(super) rounds: u64,
    pub(super) first: u64,
    pub(super) started: Instant,
    pub(super) time: Duration,
}

impl ErptRun {
    /// Nominal chain steps of the seeds done, scaled to the whole render in a shard (what the
    /// direct pass and progress count).
    pub(super) fn mutations(&self) -> u64 {
        let seeds = match (self.goal, self.render_seeds) {
            (Some(g), Some(t)) if g > 0 => (self.state.seeds as u128 * t as u128 / g as u128) as u64,
            _ => self.state.seeds,
        };
        seeds.saturating_mul(self.steps_per_seed)
    }

    /// True once the goal is reached (never under a time budget).
    pub(super) fn is_complete(&self) -> bool {
        self.goal.is_some_and(|g| self.state.seeds >= g)
    }
}

impl Session<'_> {
    /// Starts (or restores from `resume`) the energy-redistribution seeds under normalisation `b`.
    pub(super) fn start_erpt(&mut self, budget: Budget, resume: Option<&SessionState>, b: f64) -> Result<(), MltError> {
        let settings = &self.config.settings;
        let (w, h) = (self.scene.camera.width, self.scene.camera.height);
        let pixels = w as u64 * h as u64;
        let d = self.targets.len();
        let params = ErptParams::new(settings, d, b);
        let steps_per_seed = ErptParams::steps_per_seed(settings, d);
        let (range, render_seeds, chunk) = match (budget, self.config.shard) {
            (Budget::Mutations(total), shard) => {
                let all = ErptParams::seeds_for(settings, d, total);
                if let Some(s) = shard.filter(|s| (s.count as u64) > all) {
                    return Err(MltError::InvalidSettings(format!(
                        "{} erpt shards for {all} seeds: some shards would get none; give a larger --mutations-per-pixel or fewer shards",
                        s.count
                    )));
                }
                let range = shard.map_or(0..all, |s| {
                    let r = s.chains(all as usize);
                    r.start as u64..r.end as u64
                });
                let chunk = (range.end - range.start).div_ceil(rounds_for(total)).max(1);
                (range, Some(all), chunk)
            }
            (Budget::Time(_), None) => (0..u64::MAX, None, ErptParams::seeds_for(settings, d, pixels)),
            (Budget::Time(_), Some(_)) => {
                return Err(MltError::InvalidSettings(
                    "erpt shards split the seeds of a mutation budget: give --mutations-per-pixel, not --time".into(),
                ))
            }
        };
        let goal = render_seeds.map(|_| range.end - range.start);
        let (state, rounds) = match resume {
            None => (ErptState::new(params, range.start, (w, h)), 0),
            Some(m) => {
                let bad = |s: &str| Err(MltError::StateMismatch(s.to_string()));
                let Some(e) = &m.erpt else { return bad("the checkpoint holds multiplexed chains, not erpt seeds") };
                if e.params != params || e.start != range.start || m.b.to_bits() != b.to_bits() {
                    return bad("the checkpoint's erpt parameters or b are not this render's");
                }
                let sized = e.groups.iter().all(|g| (g.width(), g.height()) == (w, h));
                if e.groups.len() != crate::erpt::pass::GROUPS || !sized {
                    return bad("the checkpoint's erpt sums are not this image's size");
                }
                if goal.is_some_and(|g| e.seeds > g) {
                    return bad("the checkpoint already ran more seeds than --mutations-per-pixel buys; resume with a larger --mutations-per-pixel, or with --time");
                }
                self.restore_direct(m)?;
                (e.clone(), m.rounds)
            }
        };
        let (started, time, first) = (Instant::now(), Duration::ZERO, rounds);
        self.erpt =
            Some(ErptRun { budget, goal, render_seeds, chunk, steps_per_seed, state, rounds, first, started, time });
        Ok(())
    }

    /// Runs rounds of seeds until the goal, the time budget or a stop request.
    pub(super) fn run_erpt<O: Observer>(&mut self, observer: &mut O) -> Result<(), O::Error> {
        loop {
            let e = self.erpt.as_ref().expect("started");
            if e.is_complete() {
                break;
            }
            if observer.stop() {
                self.interrupted = true;
                break;
            }
            if let Budget::Time(limit) = e.budget {
                if e.started.elapsed() >= limit && e.rounds > e.first {
                    break;
                }
            }
            self.erpt_round();
            observer.after_round(self)?;
        }
        if let Some(e) = &mut self.erpt {
            e.time = e.started.elapsed();
        }
        Ok(())
    }

    /// One round of seeds, then the direct pass caught up to the nominal steps run.
    fn erpt_round(&mut self) {
        let Some(e) = &mut self.erpt else { return };
        let end = e.state.seeds.saturating_add(e.chunk);
        let end = e.goal.map_or(end, |g| end.min(g));
        e.state.advance_to(&self.targets, end);
        e.rounds += 1;
        if self.config.runs_direct() {
            let scene = self.scene;
            let pixels = scene.camera.width as u64 * scene.camera.height as u64;
            let spp = direct_spp_for(self.config.settings.direct_ratio, e.mutations(), pixels);
            if let Some(rays) = self.direct.advance_to(scene, spp, &Progress::default()) {
                self.direct_rays += rays.extension + rays.shadow;
            }
        }
    }

    /// The resumable state of the seeds (None unless the session runs them).
    pub(super) fn erpt_session_state(&self) -> Option<SessionState> {
        let (e, b) = (self.erpt.as_ref()?, self.bootstrap.as_ref().ok()?);
        let schedule = match e.budget {
            Budget::Mutations(total) => Schedule::Count(total),
            Budget::Time(_) => Schedule::Time,
        };
        Some(SessionState {
            schedule,
            rounds: e.rounds,
            all_mutations: e.mutations(),
            b: b.b.mean,
            groups: Vec::new(),
            direct: Some(self.direct.state()),
            erpt: Some(e.state.clone()),
        })
    }

    /// The energy-redistribution state (None when the session runs the multiplexed chains).
    pub fn erpt_state(&self) -> Option<&ErptState> {
        self.erpt.as_ref().map(|e| &e.state)
    }
}
