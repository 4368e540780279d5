//! What a session has made so far: the calibrated image, the merged chains' sums, the resumable
//! state, the diagnostics, and the figures a report prints.
//!
//! Among them the manifold counters ([`Session::manifold_counters`]): what specular manifold
//! sampling did in every evaluation of the render, summed over the parts that evaluate (the
//! bootstrap, the chains' proposals, energy redistribution's seeds and steps, the selective pilot and
//! base pass, the direct pass). Each part keeps its own counters (each chain in its statistics,
//! each worker of a pass in its own sum, added when it ends), so the sums are the same at any thread
//! count; the chains' and the direct pass's are in the checkpoint, so a resumed render counts
//! what an uninterrupted one does (its bootstrap is recomputed, and counted, once per process).

use super::calibrate::calibrate;
use super::config::SessionConfig;
use super::diagnostics::Diagnostics;
use super::session::Session;
use super::state::SessionState;
use super::targets::RenderTarget;
use crate::bootstrap::Bootstrap;
use crate::chain::ChainStats;
use crate::direct::DirectPass;
use crate::normalisation::{Normalisation, Prior};
use crate::run::ChainsResult;
use pathspace::color::Rgb;
use pathspace::integrators::manifold::ManifoldCounters;
use std::time::Duration;

impl<'a> Session<'a> {
    /// The configuration.
    pub fn config(&self) -> &SessionConfig {
        &self.config
    }

    /// The targets the chains run on.
    pub fn targets(&self) -> &[RenderTarget<'a>] {
        &self.targets
    }

    /// The bootstrap, unless it found no light.
    pub fn bootstrap(&self) -> Option<&Bootstrap> {
        self.bootstrap.as_ref().ok()
    }

    /// When the bootstrap found no light: the states it evaluated and how many were invalid.
    pub fn no_light(&self) -> Option<(u64, u64)> {
        self.bootstrap.as_ref().err().copied()
    }

    /// Time the bootstrap took.
    pub fn bootstrap_time(&self) -> Duration {
        self.bootstrap_time
    }

    /// Time the chains took, from [`start`](Self::start) to the end of [`run`](Self::run).
    pub fn chain_time(&self) -> Duration {
        if let Some(e) = &self.erpt {
            return e.time;
        }
        self.chains.as_ref().map_or(Duration::ZERO, |c| c.time)
    }

    /// The direct pass.
    pub fn direct(&self) -> &DirectPass {
        &self.direct
    }

    /// Rays the direct pass traced in this process.
    pub fn direct_rays(&self) -> u64 {
        self.direct_rays
    }

    /// Whether the observer stopped the run.
    pub fn interrupted(&self) -> bool {
        self.interrupted
    }

    /// Rounds run (resumed ones included).
    pub fn rounds_done(&self) -> u64 {
        if let Some(e) = &self.erpt {
            return e.rounds;
        }
        self.chains.as_ref().map_or(0, |c| c.round)
    }

    /// One past the last round of the plan (`u64::MAX` under a time budget).
    pub fn planned_rounds(&self) -> u64 {
        if let Some(e) = &self.erpt {
            return e.goal.map_or(u64::MAX, |g| e.rounds + (g - e.state.seeds).div_ceil(e.chunk));
        }
        self.chains.as_ref().map_or(0, |c| c.plan.rounds)
    }

    /// True once every planned round has run.
    pub fn is_complete(&self) -> bool {
        if let Some(e) = &self.erpt {
            return e.is_complete();
        }
        self.chains.as_ref().is_none_or(|c| c.round >= c.plan.rounds)
    }

    /// Mutations run so far over every chain of the render (shards included).
    pub fn all_mutations(&self) -> u64 {
        if let Some(e) = &self.erpt {
            return e.mutations();
        }
        self.chains.as_ref().map_or(0, |c| c.all_mutations)
    }

    /// The sums, statistics and mutations of this process's chains, all groups merged.
    pub fn chains_result(&self) -> ChainsResult {
        let (w, h) = (self.scene.camera.width, self.scene.camera.height);
        let mut total = ChainsResult::new(w, h);
        for g in self.chains.iter().flat_map(|c| &c.groups) {
            total.merge(&g.result);
        }
        total
    }

    /// The bootstrap's part of the normalisation (None before [`start`](Self::start), without
    /// light, or for energy redistribution).
    pub fn prior(&self) -> Option<&Prior> {
        self.chains.as_ref().map(|c| &c.prior)
    }

    /// Every target's normalisation so far: the bootstrap's pooled with this process's large steps
    /// (None as for [`prior`](Self::prior)).
    pub fn normalisation(&self) -> Option<Normalisation> {
        Some(Normalisation::new(self.prior()?, &self.chains_result().sums))
    }

    /// The chains' calibrated image so far, without the direct pass (black without light). A
    /// shard's own preview is calibrated by its chains' mutations and large steps, a whole render by
    /// all.
    pub fn chains_image(&self) -> Vec<Rgb> {
        let (w, h) = (self.scene.camera.width, self.scene.camera.height);
        if self.bootstrap.is_err() {
            return vec![Rgb::ZERO; w as usize * h as usize];
        }
        if let Some(e) = &self.erpt {
            return e.state.image();
        }
        match self.prior() {
            Some(prior) => calibrate(&self.chains_result().sums, prior, None),
            None => vec![Rgb::ZERO; w as usize * h as usize],
        }
    }

    /// The calibrated image so far: the chains' plus the direct pass's.
    pub fn image(&self) -> Vec<Rgb> {
        if self.bootstrap.is_err() {
            return self.plus_base(self.direct.image());
        }
        if let Some(e) = &self.erpt {
            return super::calibrate::calibrate_erpt(&e.state.sums(), e.state.seeds, Some(&self.direct.image()));
        }
        self.plus_base(match self.prior() {
            Some(prior) => calibrate(&self.chains_result().sums, prior, Some(&self.direct.image())),
            None => self.direct.image(),
        })
    }

    /// The resumable state after the rounds run so far (None before [`start`](Self::start) or
    /// without light).
    pub fn state(&self) -> Option<SessionState> {
        if self.erpt.is_some() {
            return self.erpt_session_state();
        }
        if self.selective.is_some() {
            return None;
        }
        let (c, b) = (self.chains.as_ref()?, self.bootstrap.as_ref().ok()?);
        Some(SessionState {
            schedule: c.plan.schedule(),
            rounds: c.round,
            all_mutations: c.all_mutations,
            b: b.b.mean,
            groups: c.groups.iter().map(|g| g.state()).collect(),
            direct: Some(self.direct.state()),
            erpt: None,
        })
    }

    /// R-hat over the chain groups, and the error image: the chains' standard error from the
    /// groups' spread combined with the direct pass's from its samples' spread.
    pub fn diagnostics(&self) -> Diagnostics {
        if let Some(e) = &self.erpt {
            let mut d = Diagnostics::new(&[], &e.state.group_images());
            d.groups = e.state.groups.len();
            return self.with_direct_error(d);
        }
        let groups = self.chains.iter().flat_map(|c| &c.groups);
        let series: Vec<Vec<[f64; 5]>> = groups.clone().map(|g| g.series.clone()).collect();
        let total = self.chains_result();
        let images: Vec<Vec<Rgb>> = match self.prior() {
            Some(prior) => {
                let norm = Normalisation::new(prior, &total.sums);
                let whole = |t: usize| total.sums.layer(t).map_or(0, |l| l.mutations);
                groups.map(|g| norm.part_image(&g.result.sums, whole, total.sums.mutations())).collect()
            }
            None => Vec::new(),
        };
        self.with_direct_error(Diagnostics::new(&series, &images))
    }

    /// `d` with the direct pass's standard error added to its error image.
    fn with_direct_error(&self, mut d: Diagnostics) -> Diagnostics {
        if self.config.runs_direct() && self.direct.spp() > 0 {
            // The image is the chains' plus the direct pass's, two independent estimates: their
            // variances add.
            for (e, de) in d.error.iter_mut().zip(self.direct.std_error()) {
                *e = (*e * *e + de * de).map(f32::sqrt);
            }
        }
        d
    }

    /// What specular manifold sampling did in this render so far: every part's counters added
    /// (see the module documentation); zero when it is off or the scene has no caster.
    pub fn manifold_counters(&self) -> ManifoldCounters {
        let mut m = self.bootstrap_manifold_counters();
        for g in self.chains.iter().flat_map(|c| &c.groups) {
            for (_, s) in &g.result.stats {
                m += s.manifold;
            }
        }
        if let Some(e) = &self.erpt {
            m += e.state.stats.manifold;
        }
        if let (Some(p), Some(b)) = (self.selective_pilot(), self.selective_base()) {
            m += p.manifold;
            m += b.manifold;
        }
        m += self.direct.manifold_counters();
        m
    }

    /// The part of [`manifold_counters`](Self::manifold_counters) the bootstrap did (every shard
    /// of a render repeats it).
    pub fn bootstrap_manifold_counters(&self) -> ManifoldCounters {
        self.bootstrap.as_ref().map_or(ManifoldCounters::default(), |b| b.manifold)
    }

    /// This process's share of a sharded render's manifold counters: all of them on shard 0 (and
    /// without shards), all but the bootstrap's on the others, which repeat shard 0's bootstrap; so
    /// the shares of every shard add up to what one process rendering them all counts.
    pub fn manifold_counters_share(&self) -> ManifoldCounters {
        let all = self.manifold_counters();
        match self.config.shard {
            Some(s) if s.index > 0 => all.since(&self.bootstrap_manifold_counters()),
            _ => all,
        }
    }

    /// The chains' counts so far, by target.
    pub fn stats_per_target(&self) -> Vec<ChainStats> {
        let mut per = vec![ChainStats::default(); self.targets.len()];
        for c in self.chains.iter().flat_map(|c| &c.groups).flat_map(|g| g.set.chains()) {
            per[c.target()].merge(&c.stats);
        }
        per
    }
}
