//! `caustic merge PARTS... -o image.exr`: adds the shards of one render (`render --shard I/N`, any
//! integrator) into the image the single-process render gives, byte for byte, after checking that
//! they are all N shards of one render, each once.
//!
//! The inputs are files and folders ([`inputs`]); a part is recognised by the record beside its
//! image, and every other file is skipped with the reason printed. A set with a shard missing or
//! given twice, a shard of another render (scene, a file the scene reads, size, seed, settings,
//! shard count), sums of the wrong length, or no part at all is refused, naming the file. Metropolis shards are calibrated by
//! metropolis's [`metropolis::render::calibrate()`], the function `caustic render` uses; `pt` and
//! `bdpt` shards add their exact pass sums into the single render's sums
//! ([`pathspace::integrators::PassSums`]), whose image is the single render's.

pub mod inputs;

use crate::mlt::shard::{self, ShardRecord};
use crate::render::shard::PassShardRecord;
use anyhow::{bail, Context, Result};
use clap::Args;
use inputs::Part;
use metropolis::render::calibrate;
use metropolis::ChainsResult;
use pathspace::color::Rgb;
use pathspace::film::{write_exr, write_png};
use pathspace::integrators::{PassState, PassSums};
use std::path::{Path, PathBuf};

/// Arguments of `caustic merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard parts: their images (`part-N.exr`, with `part-N.mlt.ron` or `part-N.passes.ron` and
    /// `part-N.sums` beside them) or folders holding them. Other files are skipped, and said so.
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
    let found = inputs::find(&a.parts)?;
    for (file, why) in &found.skipped {
        eprintln!("skipped {}: {why}", file.display());
    }
    let parts = found.parts;
    let Some(first) = parts.first() else {
        let given: Vec<String> = a.parts.iter().map(|p| p.display().to_string()).collect();
        bail!("no shard parts in {} (a part is an image with its shard record and sums beside it)", given.join(", "));
    };
    let m = match first {
        Part::Mlt(..) => merge_mlt(&parts)?,
        Part::Passes(..) => merge_passes(&parts)?,
    };
    let (w, h) = (m.width, m.height);
    write_exr(&a.output, w, h, &m.image)?;
    write_png(&a.output.with_extension("png"), w, h, &m.image, a.exposure)?;
    eprintln!("merged {} shards ({}) into {}", parts.len(), m.what, a.output.display());
    for line in &m.notes {
        eprintln!("{line}");
    }
    Ok(())
}

/// A merged image and what to say about it.
struct Merged {
    width: u32,
    height: u32,
    image: Vec<Rgb>,
    /// The one-line description.
    what: String,
    /// Lines printed after it (a Metropolis render's manifold counters, summed over the shards).
    notes: Vec<String>,
}

/// Fails unless the parts' shard indices are 0..count, each once.
fn check_indices(parts: &[(&Path, (usize, usize))]) -> Result<()> {
    let count = parts[0].1 .1;
    if count > parts.len() {
        // Some shard is missing; find the first without allocating by a count read from a file.
        let mut present: Vec<usize> = parts.iter().map(|(_, (i, _))| *i).collect();
        present.sort_unstable();
        present.dedup();
        let first_missing = present.iter().enumerate().find(|(k, i)| *k != **i).map_or(present.len(), |(k, _)| k);
        bail!(
            "shard {first_missing} of {count} is missing (found {} of {count} parts, such as {}); render it, or complete it with --resume if its task failed",
            parts.len(),
            parts[0].0.display()
        );
    }
    let mut seen: Vec<Option<&Path>> = vec![None; count];
    for (p, (i, n)) in parts {
        if i >= n {
            bail!("{} records shard {i}/{n}, which cannot be", p.display());
        }
        if let Some(q) = seen[*i].replace(p) {
            bail!("shard {i}/{count} is given twice: {} and {}", q.display(), p.display());
        }
    }
    let missing: Vec<String> =
        seen.iter().enumerate().filter(|(_, s)| s.is_none()).map(|(i, _)| i.to_string()).collect();
    if !missing.is_empty() {
        bail!(
            "shard {} of {count} is missing (found {} of {count} parts, such as {}); render it, or complete it with --resume if its task failed",
            missing.join(", "),
            count - missing.len(),
            parts[0].0.display()
        );
    }
    Ok(())
}

/// The refusal of a part of another render.
fn foreign(first: &Path, p: &Path, what: &str) -> anyhow::Error {
    anyhow::anyhow!(
        "{} and {} are shards of different renders ({what} differs); merge the parts of one render only",
        first.display(),
        p.display()
    )
}

/// The parts as Metropolis shards, checked against the first.
fn mlt_records(parts: &[Part]) -> Result<Vec<(&Path, &ShardRecord)>> {
    let Part::Mlt(first_path, first) = &parts[0] else { unreachable!("called on Metropolis parts") };
    let mut out = Vec::new();
    for part in parts {
        match part {
            Part::Mlt(p, rec) => {
                if let Some(what) = first.difference(rec) {
                    return Err(foreign(first_path, p, &what));
                }
                out.push((p.as_path(), &**rec));
            }
            Part::Passes(p, rec) => {
                return Err(foreign(first_path, p, &format!("integrator: mlt and {}", rec.integrator)))
            }
        }
    }
    Ok(out)
}

/// Metropolis shards: their splat sums and mutations added, calibrated with the direct pass of
/// shard 0.
fn merge_mlt(parts: &[Part]) -> Result<Merged> {
    let records = mlt_records(parts)?;
    check_indices(&records.iter().map(|(p, r)| (*p, r.shard)).collect::<Vec<_>>())?;
    let first = records[0].1;
    let mut total = ChainsResult::new(first.width, first.height);
    for (p, rec) in &records {
        total.sums.merge(&shard::read_sums(p, rec)?);
        total.mutations += rec.mutations;
    }
    let (p0, _) = records.iter().find(|(_, r)| r.shard.0 == 0).expect("every index is present");
    let direct_path = shard::direct_path(p0);
    let (dw, dh, direct) = pathspace::film::read_exr(&direct_path)
        .map_err(anyhow::Error::msg)
        .with_context(|| format!("shard 0 carries the direct pass in {}", direct_path.display()))?;
    if (dw, dh) != (first.width, first.height) {
        bail!("{} is {dw}x{dh}, the shards are {}x{}", direct_path.display(), first.width, first.height);
    }
    let image = if first.settings.estimator == metropolis::Estimator::Erpt {
        let seeds = records.iter().map(|(_, rec)| rec.erpt_seeds).sum();
        metropolis::render::calibrate_erpt(&total.sums.total(), seeds, Some(&direct))
    } else {
        calibrate(&total.sums, shard::prior(first)?, Some(&direct))
    };
    let what = format!(
        "mlt, {} mutations, bootstrap b = {:.6e}, refined per depth by the shards' large steps",
        total.mutations, first.b
    );
    let mut counters = pathspace::integrators::manifold::ManifoldCounters::default();
    for (_, rec) in &records {
        counters += rec.manifold_counters;
    }
    Ok(Merged {
        width: first.width,
        height: first.height,
        image,
        what,
        notes: crate::render::manifold::summary(&counters),
    })
}

/// `pt` and `bdpt` shards: their exact pass sums added; the image of samples 0..spp.
fn merge_passes(parts: &[Part]) -> Result<Merged> {
    let Part::Passes(first_path, first) = &parts[0] else { unreachable!("called on pass parts") };
    let mut records: Vec<(&Path, &PassShardRecord)> = Vec::new();
    for part in parts {
        match part {
            Part::Passes(p, rec) => match first.difference(rec) {
                Some(what) => return Err(foreign(first_path, p, &what)),
                None => records.push((p, rec)),
            },
            Part::Mlt(p, _) => {
                return Err(foreign(first_path, p, &format!("integrator: {} and mlt", first.integrator)))
            }
        }
    }
    let indices: Vec<_> = records.iter().map(|(p, r)| (*p, (r.shard.0 as usize, r.shard.1 as usize))).collect();
    check_indices(&indices)?;
    let mut sums = PassSums::new(first.width, first.height);
    for (p, rec) in &records {
        let range = pathspace::integrators::shard_range(rec.spp, rec.pass, rec.shard.0, rec.shard.1);
        if range != Some(rec.samples) {
            bail!(
                "{} records samples {:?}, not shard {}/{}'s share of {} spp",
                p.display(),
                rec.samples,
                rec.shard.0,
                rec.shard.1,
                rec.spp
            );
        }
        let part = crate::render::shard::read_sums(p, rec)?;
        sums.merge(&part).with_context(|| format!("{}: the sums overflow", p.display()))?;
    }
    let state = PassState { first: 0, done: first.spp, sums };
    let what = format!("{}, {} spp, {} dropped samples", first.integrator, first.spp, state.sums.dropped());
    Ok(Merged { width: first.width, height: first.height, image: state.image(), what, notes: Vec::new() })
}
