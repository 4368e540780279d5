//! The calibration: exact per-target splat sums, the bootstrap's prior and the large steps, plus the
//! direct pass, into the image. The one place it is applied: `caustic render` (a whole render or a
//! shard's preview), `caustic merge` (shards added), the benchmarks and the tests all come here.
//!
//! Box pixel filter of integral 1: a chain step splats a luminance of exactly 1 in all (expected-value
//! splats, see [`Chain::step`](crate::Chain::step)), so target d's image is pixels · b_d / (M_d q_d)
//! times its splat sums, with b_d the bootstrap pooled with the large steps recorded in the sums
//! ([`crate::normalisation`]), M_d its chains' mutations and q_d the probability it has chains; the
//! image is the sum over targets plus the direct pass's own image (the paths with a specular prefix,
//! which are not in b). Energy redistribution ([`crate::erpt`]) needs no b: its image is pixels /
//! seeds times its sums ([`calibrate_erpt`]).

use crate::normalisation::{Normalisation, Prior};
use crate::splat_sums::SplatSums;
use crate::target_sums::TargetSums;
use pathspace::color::Rgb;

/// The chains' image of `sums` under `prior`, refined by the large steps in `sums`.
pub fn chains_image(sums: &TargetSums, prior: &Prior) -> Vec<Rgb> {
    Normalisation::new(prior, sums).image(sums)
}

/// `a` plus `direct` when there is one.
fn plus(a: Vec<Rgb>, direct: Option<&[Rgb]>) -> Vec<Rgb> {
    match direct {
        Some(d) => a.iter().zip(d).map(|(c, d)| *c + *d).collect(),
        None => a,
    }
}

/// The calibrated image: the chains' per-target sums `sums` (of one render, one shard, or merged
/// shards) under the bootstrap's `prior`, refined by their large steps, plus the direct pass's image
/// `direct` when there is one (a merge without shard 0 has none).
pub fn calibrate(sums: &TargetSums, prior: &Prior, direct: Option<&[Rgb]>) -> Vec<Rgb> {
    plus(chains_image(sums, prior), direct)
}

/// The calibrated image of an energy-redistribution render: its exact deposit sums `sums` after
/// `seeds` seed indices (of one render, one shard, or merged shards), plus the direct pass's image
/// `direct` when there is one.
pub fn calibrate_erpt(sums: &SplatSums, seeds: u64, direct: Option<&[Rgb]>) -> Vec<Rgb> {
    plus(crate::erpt::erpt_image(sums, seeds), direct)
}
