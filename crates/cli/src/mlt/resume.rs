//! Checkpoints of Metropolis renders and `--resume`.
//!
//! A render stopped before its total (by `--time`, or by a signal between rounds) writes, beside its
//! output, a checkpoint ([`crate::checkpoint`]) of its chains (every chain's full state), its chain
//! groups' exact splat sums, statistics and convergence series, the rounds it ran, and the direct
//! pass's exact sums and sample count. The bootstrap is recomputed from the seed on resume.
//!
//! The image is a function of each chain's step count alone: a chain's path depends only on its
//! index and the steps it took, and the splat sums are exact integers, so any grouping of a chain's
//! steps into rounds gives the same sums. The direct pass likewise depends on its sample count alone,
//! which follows the render's mutation count. `--resume` therefore goes on as follows:
//! - with `--mutations-per-pixel M` from a checkpoint of the same M, it runs the remaining rounds of
//!   M's schedule: the same rounds, the same report;
//! - with `--mutations-per-pixel M` from any other checkpoint (a `--time` run, another M), each chain
//!   runs the steps it lacks of M's schedule, spread over [`rounds_for`] rounds; refused when a chain
//!   already ran more than M's schedule gives it;
//! - with `--time T` it runs rounds of one mutation per pixel for T more seconds.
//!
//! Either way the EXR equals, bit for bit, that of one uninterrupted render of M (or of the same
//! chain step counts).
//!
//! Shards: an interrupted `--shard I/N` writes its own preview and a checkpoint but no record or sums
//! (its chains ran fewer mutations than the other shards', and the per-depth weights assume every
//! chain of the render ran its share, so merging it would bias the image); `--resume` completes it,
//! and then writes the record and sums that `caustic merge` uses.

use super::rounds_for;
use crate::checkpoint::{self, Checkpoint, Fingerprint, GroupState, MltState, Payload, Schedule};
use anyhow::{bail, Result};
use metropolis::{mutations_for_chain, Bootstrap, Chain, ChainSet, ChainStats, ChainsResult, MltSettings};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

/// Where checkpoints go, what they must match, and the checkpoint being resumed (if any).
pub struct Checkpointing<'a> {
    /// The checkpoint file.
    pub path: &'a Path,
    /// What must match.
    pub fingerprint: &'a Fingerprint,
    /// The state resumed from.
    pub resume: Option<Box<MltState>>,
}

/// Which mutations each chain runs in each round.
#[derive(Debug)]
pub struct Plan {
    /// The round to run first (rounds run before it come from the checkpoint).
    pub first: u64,
    /// One past the last round (`u64::MAX` under `--time`).
    pub rounds: u64,
    kind: Kind,
    /// Schedule of the checkpoint resumed from, if any.
    resumed: Option<Schedule>,
}

#[derive(Debug)]
enum Kind {
    /// The schedule of `total` mutations in `rounds_for(total)` rounds.
    Schedule { total: u64, chains: usize },
    /// Rounds of one mutation per pixel.
    Time { pixels: u64, chains: usize },
    /// Chain `offset + k` runs `lacking[k]` more steps over the rounds after `first`.
    CatchUp { offset: usize, lacking: Vec<u64> },
}

/// Mutations round `r` of the schedule of `total` mutations gives the whole render.
fn round_total(total: u64, r: u64) -> u64 {
    let rounds = rounds_for(total);
    total / rounds + u64::from(r < total % rounds)
}

/// Steps chain `i` has taken after the first `n` rounds of the schedule of `total` mutations.
fn steps_after(total: u64, n: u64, chains: usize, i: usize) -> u64 {
    (0..n).map(|r| mutations_for_chain(round_total(total, r), chains, i)).sum()
}

impl Plan {
    /// The plan of a render of `total` mutations (`None`: `--time`) over `pixels` pixels, resumed from
    /// `resume` whose chains are `sets`.
    pub fn new(
        total: Option<u64>,
        pixels: u64,
        settings: &MltSettings,
        sets: &[ChainSet],
        resume: Option<&MltState>,
    ) -> Result<Plan> {
        let chains = settings.chains;
        let fresh = |first| match total {
            Some(total) => {
                Plan { first, rounds: rounds_for(total), kind: Kind::Schedule { total, chains }, resumed: None }
            }
            None => Plan { first, rounds: u64::MAX, kind: Kind::Time { pixels, chains }, resumed: None },
        };
        let Some(m) = resume else { return Ok(fresh(0)) };
        let all = || sets.iter().flat_map(|s| s.chains());
        let plan = match (total, m.schedule) {
            (None, s) => Plan { resumed: Some(s), ..fresh(m.rounds) },
            (Some(t), Schedule::Count(c)) if t == c => {
                if let Some(c) = all().find(|c| c.steps() != steps_after(t, m.rounds, chains, c.index())) {
                    bail!(
                        "the checkpoint's chain {} took {} steps, not the {} of {} rounds of its schedule",
                        c.index(),
                        c.steps(),
                        steps_after(t, m.rounds, chains, c.index()),
                        m.rounds
                    );
                }
                Plan { resumed: Some(m.schedule), ..fresh(m.rounds) }
            }
            (Some(t), s) => {
                let offset = sets.first().map_or(0, |s| s.range().start);
                let full = rounds_for(t);
                let mut lacking = Vec::new();
                for c in all() {
                    let want = steps_after(t, full, chains, c.index());
                    if c.steps() > want {
                        bail!(
                            "the checkpoint's chains already ran more mutations than --mutations-per-pixel {} gives them (chain {}: {} steps of {}); resume with a larger --mutations-per-pixel, or with --time",
                            settings.mutations_per_pixel,
                            c.index(),
                            c.steps(),
                            want
                        );
                    }
                    lacking.push(want - c.steps());
                }
                let lacking_total: u64 = lacking.iter().sum();
                let k = if lacking_total == 0 { 0 } else { rounds_for(lacking_total) };
                Plan {
                    first: m.rounds,
                    rounds: m.rounds + k,
                    kind: Kind::CatchUp { offset, lacking },
                    resumed: Some(s),
                }
            }
        };
        Ok(plan)
    }

    /// Mutations chain `i` runs in round `r`.
    pub fn chain_mutations(&self, r: u64, i: usize) -> u64 {
        match &self.kind {
            Kind::Schedule { total, chains } => mutations_for_chain(round_total(*total, r), *chains, i),
            Kind::Time { pixels, chains } => mutations_for_chain(*pixels, *chains, i),
            Kind::CatchUp { offset, lacking } => {
                let (n, k) = (lacking[i - offset], self.rounds - self.first);
                n / k + u64::from(r - self.first < n % k)
            }
        }
    }

    /// Mutations of round `r` over every chain of the render (shards included); when catching up,
    /// over the chains held.
    pub fn round_mutations(&self, r: u64) -> u64 {
        match &self.kind {
            Kind::Schedule { total, .. } => round_total(*total, r),
            Kind::Time { pixels, .. } => *pixels,
            Kind::CatchUp { offset, lacking } => (0..lacking.len()).map(|k| self.chain_mutations(r, offset + k)).sum(),
        }
    }

    /// The schedule of the rounds run so far, for the checkpoint.
    fn schedule(&self) -> Schedule {
        let own = match self.kind {
            Kind::Schedule { total, .. } => Schedule::Count(total),
            Kind::Time { .. } => Schedule::Time,
            Kind::CatchUp { .. } => Schedule::Mixed,
        };
        match self.resumed {
            None => own,
            Some(s) if s == own => own,
            Some(_) => Schedule::Mixed,
        }
    }
}

/// The chain groups of a render and what they did so far.
pub struct Groups {
    /// The chains of each group.
    pub sets: Vec<ChainSet>,
    /// Each group's sums, statistics and mutations so far.
    pub results: Vec<ChainsResult>,
    /// Each group's convergence statistics after each round so far.
    pub series: Vec<Vec<[f64; 5]>>,
    /// Mutations so far over every chain of the render, shards included.
    pub all_mutations: u64,
    /// The direct pass's samples per pixel and exact sums, when restored from a checkpoint.
    pub direct: Option<(u32, metropolis::SplatSums)>,
}

/// Chain groups `groups` started from the bootstrap, or restored from the checkpoint resumed.
pub fn start_or_restore<T: metropolis::Target>(
    job: &super::Job,
    targets: &[T],
    bootstrap: &Bootstrap,
    settings: &MltSettings,
    groups: &[Range<usize>],
    (w, h): (u32, u32),
    pool: &rayon::ThreadPool,
) -> Result<Groups> {
    if let Some(m) = job.checkpoint.resume.as_deref() {
        let g = restore(m, bootstrap, settings, groups)?;
        if g.direct.as_ref().is_some_and(|(_, s)| (s.width(), s.height()) != (w, h)) {
            bail!("the checkpoint's direct pass is not {w}x{h}");
        }
        eprintln!(
            "resuming from {} after {} rounds, {} mutations",
            job.checkpoint.path.display(),
            m.rounds,
            m.all_mutations
        );
        return Ok(g);
    }
    let sets = pool.install(|| {
        groups.iter().map(|r| ChainSet::start(targets, bootstrap, settings, r.clone())).collect::<Result<Vec<_>, _>>()
    })?;
    Ok(Groups {
        sets,
        results: groups.iter().map(|_| ChainsResult::new(w, h)).collect(),
        series: groups.iter().map(|_| Vec::new()).collect(),
        all_mutations: 0,
        direct: None,
    })
}

/// The chain groups restored from the checkpoint `m`. Fails unless the groups are `groups` and
/// every chain is consistent with `bootstrap`.
fn restore(m: &MltState, bootstrap: &Bootstrap, settings: &MltSettings, groups: &[Range<usize>]) -> Result<Groups> {
    if m.b.to_bits() != bootstrap.b.mean.to_bits() {
        bail!(
            "the bootstrap gives b = {:e}, the checkpoint was rendered with b = {:e} (a mesh file changed?)",
            bootstrap.b.mean,
            m.b
        );
    }
    if m.groups.len() != groups.len() || m.groups.iter().zip(groups).any(|(g, r)| g.range != *r) {
        bail!("the checkpoint's chain groups are not this render's");
    }
    let mut sets = Vec::new();
    for g in &m.groups {
        let mut chains = Vec::with_capacity(g.chains.len());
        for s in &g.chains {
            let (i, d) = s.start;
            let ok = s.index < settings.chains
                && d == s.target
                && i < bootstrap.samples
                && Chain::start_target(bootstrap, settings, s.index) == s.target;
            let chain = Chain::from_state(s.clone()).filter(|_| ok);
            let Some(chain) = chain else { bail!("the checkpoint's chain {} does not fit this render", s.index) };
            chains.push(chain);
        }
        sets.push(ChainSet::from_chains(bootstrap, settings, g.range.clone(), chains)?);
    }
    let results = m.groups.iter().map(|g| g.result.clone()).collect();
    let series = m.groups.iter().map(|g| g.series.clone()).collect();
    Ok(Groups { sets, results, series, all_mutations: m.all_mutations, direct: m.direct.clone() })
}

/// Writes the checkpoint of the rounds before `r`.
pub fn save(
    c: &Checkpointing,
    scene: &Path,
    plan: &Plan,
    r: u64,
    all_mutations: u64,
    b: f64,
    sets: &[ChainSet],
    results: &[ChainsResult],
    series: &[Vec<[f64; 5]>],
    direct: &metropolis::DirectPass,
) -> Result<()> {
    let groups = sets
        .iter()
        .zip(results)
        .zip(series)
        .map(|((set, res), ser)| {
            // One statistics entry per chain: the report only needs their totals.
            let mut per: BTreeMap<usize, ChainStats> = BTreeMap::new();
            for (i, s) in &res.stats {
                per.entry(*i).or_default().merge(s);
            }
            let result =
                ChainsResult { sums: res.sums.clone(), stats: per.into_iter().collect(), mutations: res.mutations };
            GroupState {
                range: set.range(),
                result,
                series: ser.clone(),
                chains: set.chains().iter().map(|ch| ch.state()).collect(),
            }
        })
        .collect();
    let direct = Some((direct.spp(), direct.sums().clone()));
    let state = MltState { schedule: plan.schedule(), rounds: r, all_mutations, b, groups, direct };
    let ckpt = Checkpoint {
        scene: scene.display().to_string(),
        fingerprint: c.fingerprint.clone(),
        payload: Payload::Mlt(Box::new(state)),
    };
    checkpoint::write(c.path, &ckpt)
}
