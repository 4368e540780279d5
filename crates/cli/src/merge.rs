//! `caustic merge parts... -o image.exr`: adds Metropolis shards into the image the single-process
//! render gives, bit for bit, after checking that they belong to one render. The calibration itself
//! is metropolis's ([`metropolis::render::calibrate()`]), the same as `caustic render`'s.

use crate::mlt::shard;
use anyhow::{bail, Result};
use clap::Args;
use metropolis::render::calibrate;
use metropolis::ChainsResult;
use pathspace::film::{write_exr, write_png};
use std::path::PathBuf;

/// Arguments of `caustic merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard images (their `.mlt.ron` and `.sums` files are read from beside them).
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Merged EXR (the PNG preview is written beside it).
    #[arg(short, long, default_value = "merged.exr")]
    pub output: PathBuf,
    /// Exposure of the PNG preview in stops.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
}

/// Merges the shards.
pub fn run(a: &MergeArgs) -> Result<()> {
    crate::render::check_writable(&a.output)?;
    let mut parts = Vec::new();
    for p in &a.parts {
        parts.push((p, shard::read(p)?));
    }
    let (first_path, (first, _)) = &parts[0];
    let mut seen = vec![false; first.shard.1];
    for (p, (rec, _)) in &parts {
        if !first.same_render(rec) {
            bail!(
                "{} and {} are shards of different renders (scene, size, seed, settings or shard count differ)",
                first_path.display(),
                p.display()
            );
        }
        if std::mem::replace(&mut seen[rec.shard.0], true) {
            bail!("shard {}/{} is given twice ({})", rec.shard.0, rec.shard.1, p.display());
        }
    }
    let missing: Vec<usize> = seen.iter().enumerate().filter(|(_, s)| !**s).map(|(i, _)| i).collect();
    if !missing.is_empty() {
        eprintln!(
            "warning: shards {missing:?} of {} are missing; the image is calibrated for the mutations present",
            first.shard.1
        );
    }
    let mut total = ChainsResult::new(first.width, first.height);
    for (_, (rec, sums)) in &parts {
        total.sums.merge(sums);
        total.mutations += rec.mutations;
    }
    let direct = match parts.iter().find(|(_, (rec, _))| rec.shard.0 == 0) {
        Some((p, _)) => {
            let direct_path = shard::direct_path(&p.with_extension("exr"));
            let (dw, dh, direct) = pathspace::film::read_exr(&direct_path).map_err(anyhow::Error::msg)?;
            if (dw, dh) != (first.width, first.height) {
                bail!("{} is {dw}x{dh}, the shards are {}x{}", direct_path.display(), first.width, first.height);
            }
            Some(direct)
        }
        None => {
            eprintln!("warning: shard 0, which carries the direct pass (emitters seen directly and direct lighting), is missing");
            None
        }
    };
    let image = if first.settings.estimator == metropolis::Estimator::Erpt {
        let seeds = parts.iter().map(|(_, (rec, _))| rec.erpt_seeds).sum();
        metropolis::render::calibrate_erpt(&total.sums.total(), seeds, direct.as_deref())
    } else {
        calibrate(&total.sums, shard::prior(first)?, direct.as_deref())
    };
    write_exr(&a.output, first.width, first.height, &image)?;
    write_png(&a.output.with_extension("png"), first.width, first.height, &image, a.exposure)?;
    eprintln!(
        "merged {} shards ({} mutations, b = {:.6e}) into {}",
        parts.len(),
        total.mutations,
        first.b,
        a.output.display()
    );
    Ok(())
}
