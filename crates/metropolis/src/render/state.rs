//! The resumable state of a Metropolis render between rounds, as serde data owned by this crate: a
//! checkpoint stores [`SessionState`] as it is and never mirrors a private layout.
//!
//! It holds the chain groups (every chain's full state, each group's exact splat sums, statistics
//! and convergence series), the rounds run and their [`Schedule`], and the direct pass's exact sums
//! and sample count. The bootstrap is a deterministic function of the scene and the settings, so it
//! is recomputed on resume rather than stored; the recomputed b is checked against the stored one.

use super::schedule::Schedule;
use crate::bootstrap::Bootstrap;
use crate::chain::{Chain, ChainState, ChainStats};
use crate::direct::DirectState;
use crate::error::MltError;
use crate::run::{ChainSet, ChainsResult};
use crate::settings::MltSettings;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;

/// One group of chains between rounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupState {
    /// Chain indices.
    pub range: Range<usize>,
    /// Exact splat sums, statistics (one entry per chain) and mutations of the rounds run.
    pub result: ChainsResult,
    /// Convergence statistics after each round.
    pub series: Vec<[f64; 5]>,
    /// Every chain, in index order.
    pub chains: Vec<ChainState>,
}

/// A Metropolis render between rounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionState {
    /// How the rounds run were scheduled.
    pub schedule: Schedule,
    /// Rounds run.
    pub rounds: u64,
    /// Mutations run over every chain of the render (shards included).
    pub all_mutations: u64,
    /// The bootstrap's b (recomputed on resume and checked against this).
    pub b: f64,
    /// The chain groups.
    pub groups: Vec<GroupState>,
    /// The direct pass's samples per pixel and exact sums.
    pub direct: Option<DirectState>,
    /// The energy-redistribution seeds done and their exact sums (None for multiplexed chains,
    /// whose `groups` this render then has none of).
    pub erpt: Option<crate::erpt::ErptState>,
}

/// One group of chains of a running render: its chains, what they did, and its convergence series.
#[derive(Clone, Debug)]
pub(crate) struct Group {
    pub set: ChainSet,
    pub result: ChainsResult,
    pub series: Vec<[f64; 5]>,
}

impl Group {
    /// The group as plain data, with one statistics entry per chain (the report only needs their
    /// totals).
    pub fn state(&self) -> GroupState {
        let mut per: BTreeMap<usize, ChainStats> = BTreeMap::new();
        for (i, s) in &self.result.stats {
            per.entry(*i).or_default().merge(s);
        }
        let r = &self.result;
        GroupState {
            range: self.set.range(),
            result: ChainsResult { sums: r.sums.clone(), stats: per.into_iter().collect(), mutations: r.mutations },
            series: self.series.clone(),
            chains: self.set.chains().iter().map(|ch| ch.state()).collect(),
        }
    }
}

/// The chain groups of `ranges` restored from `m`. Fails unless the groups are those ranges and
/// every chain is consistent with `bootstrap`.
pub(crate) fn restore(
    m: &SessionState,
    bootstrap: &Bootstrap,
    settings: &MltSettings,
    ranges: &[Range<usize>],
) -> Result<Vec<Group>, MltError> {
    let bad = |s: String| Err(MltError::StateMismatch(s));
    if m.b.to_bits() != bootstrap.b.mean.to_bits() {
        return bad(format!(
            "the bootstrap gives b = {:e}, the checkpoint was rendered with b = {:e} (a mesh file changed?)",
            bootstrap.b.mean, m.b
        ));
    }
    if m.groups.len() != ranges.len() || m.groups.iter().zip(ranges).any(|(g, r)| g.range != *r) {
        return bad("the checkpoint's chain groups are not this render's".into());
    }
    let mut groups = Vec::with_capacity(m.groups.len());
    for g in &m.groups {
        let mut chains = Vec::with_capacity(g.chains.len());
        for s in &g.chains {
            let (i, d) = s.start;
            let ok = s.index < settings.chains
                && d == s.target
                && bootstrap.counts.get(d).is_some_and(|&n| i < n)
                && Chain::start_target(bootstrap, settings, s.index) == s.target;
            match Chain::from_state(s.clone()).filter(|_| ok) {
                Some(chain) => chains.push(chain),
                None => return bad(format!("the checkpoint's chain {} does not fit this render", s.index)),
            }
        }
        let set = ChainSet::from_chains(bootstrap, settings, g.range.clone(), chains)?;
        groups.push(Group { set, result: g.result.clone(), series: g.series.clone() });
    }
    Ok(groups)
}
