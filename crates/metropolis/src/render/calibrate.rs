//! The calibration: exact splat sums, the normalisation b and the mutation count, plus the direct
//! pass, into the image. The one place it is applied: `caustic render` (a whole render or a shard's
//! preview), `caustic merge` (shards added), the benchmarks and the tests all come here.
//!
//! Box pixel filter of integral 1: a chain step splats a luminance of exactly 1 in all (expected-value
//! splats, see [`Chain::step`](crate::Chain::step)), weighted per depth by (b_d / b) / (chain share)
//! while the chains run ([`target_weights`](crate::target_weights)), so the image of the chains is
//! b · pixels / mutations · splat sum ([`calibration_scale`]), and the image is that plus the direct
//! pass's own image (the paths with a specular prefix, which are not in b). Energy redistribution
//! ([`crate::erpt`]) needs no b: its image is pixels / seeds times its sums ([`calibrate_erpt`]).

use crate::run::calibration_scale;
use crate::splat_sums::SplatSums;
use pathspace::color::Rgb;

/// The chains' image: `sums` times b · pixels / `mutations`.
pub fn chains_image(sums: &SplatSums, b: f64, mutations: u64) -> Vec<Rgb> {
    let pixels = sums.width() as u64 * sums.height() as u64;
    sums.image(calibration_scale(b, pixels, mutations))
}

/// The calibrated image: the chains' sums `sums` (of one render, one shard, or merged shards) under
/// normalisation `b` after `mutations` mutations, plus the direct pass's image `direct` when there
/// is one (a merge without shard 0 has none).
pub fn calibrate(sums: &SplatSums, b: f64, mutations: u64, direct: Option<&[Rgb]>) -> Vec<Rgb> {
    let chains = chains_image(sums, b, mutations);
    match direct {
        Some(d) => chains.iter().zip(d).map(|(c, d)| *c + *d).collect(),
        None => chains,
    }
}

/// The calibrated image of an energy-redistribution render: its exact deposit sums `sums` after
/// `seeds` seed indices (of one render, one shard, or merged shards), plus the direct pass's image
/// `direct` when there is one.
pub fn calibrate_erpt(sums: &SplatSums, seeds: u64, direct: Option<&[Rgb]>) -> Vec<Rgb> {
    let chains = crate::erpt::erpt_image(sums, seeds);
    match direct {
        Some(d) => chains.iter().zip(d).map(|(c, d)| *c + *d).collect(),
        None => chains,
    }
}
