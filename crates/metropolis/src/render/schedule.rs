//! The round schedule of a Metropolis render: which mutations each chain runs in each round.
//!
//! A render of `total` mutations runs [`rounds_for`]`(total)` rounds, round r giving the whole render
//! (every shard) [`round_total`]`(total, r)` mutations, split over the chains by
//! [`mutations_for_chain`]. Both are functions of the total alone, so every shard and every thread
//! count runs the same schedule. A time budget runs rounds of one mutation per pixel.
//!
//! The image is a function of each chain's step count alone (a chain's path depends only on its index
//! and the steps it took, and the splat sums are exact), so a render resumed from its
//! [state](super::state) goes on as follows:
//! - to a mutation count from a state of the same count, it runs the remaining rounds of that
//!   schedule: the same rounds, the same report;
//! - to a mutation count from any other state (a time budget, another count), each chain runs the
//!   steps it lacks of the count's schedule, spread over [`rounds_for`] rounds; refused when a chain
//!   already ran more than that schedule gives it;
//! - under a time budget it runs rounds of one mutation per pixel.

use crate::chain::Chain;
use crate::error::MltError;
use crate::run::mutations_for_chain;
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// How long a render runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Budget {
    /// This many mutations in all (pixels times mutations per pixel), in [`rounds_for`] rounds.
    Mutations(u64),
    /// Rounds of one mutation per pixel until this much time has passed since the chains started
    /// (at least one round).
    Time(Duration),
}

/// Number of rounds of a render of `total` mutations: a function of the total alone, so every shard
/// and every thread count runs the same schedule.
pub fn rounds_for(total: u64) -> u64 {
    (total / 250_000).clamp(8, 10_000)
}

/// Mutations round `r` of the schedule of `total` mutations gives the whole render.
pub fn round_total(total: u64, r: u64) -> u64 {
    let rounds = rounds_for(total);
    total / rounds + u64::from(r < total % rounds)
}

/// Steps chain `i` has taken after the first `n` rounds of the schedule of `total` mutations.
fn steps_after(total: u64, n: u64, chains: usize, i: usize) -> u64 {
    (0..n).map(|r| mutations_for_chain(round_total(total, r), chains, i)).sum()
}

/// Where the rounds run so far came from, which decides how a resumed render goes on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Schedule {
    /// The first rounds of the schedule of this total number of mutations.
    Count(u64),
    /// Rounds of one mutation per pixel (a time budget).
    Time,
    /// Anything else (a render resumed under another schedule): only each chain's step count counts.
    Mixed,
}

/// Which mutations each chain runs in each round.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The round to run first (rounds run before it come from the resumed state).
    pub first: u64,
    /// One past the last round (`u64::MAX` under a time budget).
    pub rounds: u64,
    kind: Kind,
    /// Schedule of the state resumed from, if any.
    resumed: Option<Schedule>,
}

#[derive(Clone, Debug)]
enum Kind {
    /// The schedule of `total` mutations in `rounds_for(total)` rounds.
    Schedule { total: u64, chains: usize },
    /// Rounds of one mutation per pixel.
    Time { pixels: u64, chains: usize },
    /// Chain `offset + k` runs `lacking[k]` more steps over the rounds after `first`.
    CatchUp { offset: usize, lacking: Vec<u64> },
}

/// What a plan needs to know about the render it schedules.
#[derive(Clone, Copy, Debug)]
pub struct PlanInput {
    /// The budget (its time, if any, is the session's to keep).
    pub budget: Budget,
    /// Pixels of the image.
    pub pixels: u64,
    /// Chains of the whole render (every shard).
    pub chains: usize,
    /// Mutations per pixel asked for (for the error message of a resume that cannot go back).
    pub mutations_per_pixel: u64,
}

impl Plan {
    /// The plan of a fresh render.
    pub fn fresh(input: &PlanInput, first: u64) -> Plan {
        let chains = input.chains;
        match input.budget {
            Budget::Mutations(total) => {
                Plan { first, rounds: rounds_for(total), kind: Kind::Schedule { total, chains }, resumed: None }
            }
            Budget::Time(_) => {
                Plan { first, rounds: u64::MAX, kind: Kind::Time { pixels: input.pixels, chains }, resumed: None }
            }
        }
    }

    /// The plan of a render resumed after `rounds` rounds of `schedule`, whose chains (in index order,
    /// those held by this process) are `chains`.
    pub fn resumed(input: &PlanInput, schedule: Schedule, rounds: u64, chains: &[&Chain]) -> Result<Plan, MltError> {
        let n = input.chains;
        let plan = match (input.budget, schedule) {
            (Budget::Time(_), s) => Plan { resumed: Some(s), ..Plan::fresh(input, rounds) },
            (Budget::Mutations(t), Schedule::Count(c)) if t == c => {
                if let Some(c) = chains.iter().find(|c| c.steps() != steps_after(t, rounds, n, c.index())) {
                    return Err(MltError::StateMismatch(format!(
                        "the checkpoint's chain {} took {} steps, not the {} of {} rounds of its schedule",
                        c.index(),
                        c.steps(),
                        steps_after(t, rounds, n, c.index()),
                        rounds
                    )));
                }
                Plan { resumed: Some(schedule), ..Plan::fresh(input, rounds) }
            }
            (Budget::Mutations(t), s) => {
                let offset = chains.first().map_or(0, |c| c.index());
                let full = rounds_for(t);
                let mut lacking = Vec::with_capacity(chains.len());
                for c in chains {
                    let want = steps_after(t, full, n, c.index());
                    if c.steps() > want {
                        return Err(MltError::StateMismatch(format!(
                            "the checkpoint's chains already ran more mutations than --mutations-per-pixel {} gives them (chain {}: {} steps of {}); resume with a larger --mutations-per-pixel, or with --time",
                            input.mutations_per_pixel,
                            c.index(),
                            c.steps(),
                            want
                        )));
                    }
                    lacking.push(want - c.steps());
                }
                let lacking_total: u64 = lacking.iter().sum();
                let k = if lacking_total == 0 { 0 } else { rounds_for(lacking_total) };
                Plan { first: rounds, rounds: rounds + k, kind: Kind::CatchUp { offset, lacking }, resumed: Some(s) }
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

    /// The schedule of the rounds run so far, for the resumable state.
    pub fn schedule(&self) -> Schedule {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rounds_of_a_schedule_add_up_to_its_total() {
        for total in [0u64, 7, 1000, 2_000_003, 10_000_000_000] {
            let sum: u64 = (0..rounds_for(total)).map(|r| round_total(total, r)).sum();
            assert_eq!(sum, total);
        }
        assert_eq!(rounds_for(0), 8);
        assert_eq!(rounds_for(u64::MAX), 10_000);
    }
}
