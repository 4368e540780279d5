//! Shard files: the exact splat sums of a range of chains and what they were rendered with, so
//! `caustic merge` can add shards into the image a single process would have made, bit for bit.
//!
//! A shard written as `out.exr` (its own calibrated preview) comes with `out.mlt.ron` (this record,
//! with the bootstrap's part of the normalisation, [`metropolis::Prior`]) and `out.sums` (the
//! chains' exact per-target sums, mutations and large-step tallies, [`metropolis::TargetSums`], in
//! postcard; energy redistribution's deposits as one layer), so the merge pools every shard's large
//! steps into b_d as the single process would. Its auxiliary
//! images go into the folder `out.aux/` ([`aux_dir`]: `direct.exr`, the direct pass, for shard 0;
//! `error.exr` and `report.txt`), so no glob for the parts (`parts/*.exr`, `parts/part-*.exr`)
//! matches them.

use anyhow::{bail, Context, Result};
use metropolis::render::Session;
use metropolis::{MltSettings, MltTarget, Prior, TargetSums};
use pathspace::integrators::manifold::ManifoldCounters;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Everything that must agree between shards of one render, and what each shard did.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ShardRecord {
    /// Scene file as given.
    pub scene: String,
    /// FNV-1a hash of the scene file's bytes.
    pub scene_hash: u64,
    /// (name, FNV-1a hash) of every other file the scene's load read ([`crate::inputs`]); empty in
    /// records written before they were recorded.
    #[serde(default)]
    pub inputs: Vec<(String, u64)>,
    /// Image size.
    pub width: u32,
    /// Image size.
    pub height: u32,
    /// Chain settings (including the seed).
    pub settings: MltSettings,
    /// Evaluator explored.
    pub target: MltTarget,
    /// Longest path.
    pub max_depth: u32,
    /// Normalisation b.
    pub b: f64,
    /// Its standard error.
    pub b_std_error: f64,
    /// Bootstrap samples per target.
    pub bootstrap_samples: usize,
    /// This shard, as (index, count).
    pub shard: (usize, usize),
    /// Chains run: [start, end).
    pub chains: (usize, usize),
    /// Mutations run by these chains.
    pub mutations: u64,
    /// Splats dropped as non-finite.
    pub dropped: u64,
    /// Samples per pixel of the direct pass (specular-prefix paths, carried by shard 0 as `out.direct.exr`).
    pub direct_spp: u32,
    /// Energy-redistribution seed indices run (0 for multiplexed chains); the merged image is
    /// calibrated by their sum.
    #[serde(default)]
    pub erpt_seeds: u64,
    /// The bootstrap's part of every depth's normalisation (multiplexed chains; None for energy
    /// redistribution).
    #[serde(default)]
    pub prior: Option<Prior>,
    /// Specular manifold sampling on: its class is in shard 0's direct pass, not in the chains.
    #[serde(default)]
    pub manifold: bool,
    /// The specular hits in shard 0's direct pass, not in the chains ([`metropolis::SpecularHits`]);
    /// false in records written before they moved there, which do not merge with newer ones.
    #[serde(default)]
    pub specular_hits: bool,
    /// This shard's share of the render's manifold counters
    /// ([`Session::manifold_counters_share`]: its chains' or seeds', shard 0's direct pass, and the
    /// bootstrap, which every shard repeats, in shard 0's share alone), so the merge's sum over the
    /// shards is what one process rendering them all counts. Zero in records written before they
    /// were recorded.
    #[serde(default)]
    pub manifold_counters: ManifoldCounters,
}

impl ShardRecord {
    /// The first field in which `o` belongs to another render than this, if any (a file the scene
    /// reads is named).
    pub fn difference(&self, o: &ShardRecord) -> Option<String> {
        if self.scene_hash != o.scene_hash {
            return Some("scene file contents".into());
        }
        if let Some(what) = crate::inputs::difference(&self.inputs, &o.inputs) {
            return Some(what);
        }
        let checks = [
            ((self.width, self.height) == (o.width, o.height), "resolution"),
            (self.settings.seed == o.settings.seed, "seed"),
            (self.settings == o.settings, "Metropolis settings"),
            (self.target == o.target, "target"),
            (self.max_depth == o.max_depth, "max depth"),
            (self.b.to_bits() == o.b.to_bits(), "normalisation b"),
            (self.shard.1 == o.shard.1, "shard count"),
            (self.direct_spp == o.direct_spp, "direct pass samples"),
            (self.prior == o.prior, "bootstrap normalisation"),
            (self.manifold == o.manifold, "manifold sampling"),
            (self.specular_hits == o.specular_hits, "specular hits in the direct pass"),
        ];
        checks.iter().find(|(same, _)| !same).map(|(_, what)| what.to_string())
    }
}

/// FNV-1a over bytes.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

/// The record and sums paths beside an image.
pub fn paths(image: &Path) -> (PathBuf, PathBuf) {
    (image.with_extension("mlt.ron"), image.with_extension("sums"))
}

/// The folder of a shard's auxiliary images: `parts/part-3.exr` has `parts/part-3.aux/`.
pub fn aux_dir(image: &Path) -> PathBuf {
    image.with_extension("aux")
}

/// The direct-pass image of shard 0 of `image`.
pub fn direct_path(image: &Path) -> PathBuf {
    aux_dir(image).join("direct.exr")
}

/// Removes the record and sums an earlier render of `image` left.
pub fn remove_stale(image: &Path) {
    let (rec, sums) = paths(image);
    let _ = (std::fs::remove_file(rec), std::fs::remove_file(sums));
}

/// Writes the record and sums beside `image`.
pub fn write(image: &Path, record: &ShardRecord, sums: &TargetSums) -> Result<()> {
    let (rec, bin) = paths(image);
    let text =
        ron::ser::to_string_pretty(record, ron::ser::PrettyConfig::default()).context("encoding the shard record")?;
    let bytes = postcard::to_stdvec(sums).context("encoding the shard sums")?;
    pathspace::film::write_atomic(&bin, &bytes)?;
    pathspace::film::write_atomic(&rec, text.as_bytes())?;
    Ok(())
}

/// The shard files of a finished session: for a complete shard its record and sums (and, for shard
/// 0, the direct pass's image); an interrupted shard removes those an earlier render left.
pub fn finish(job: &super::Job, session: &Session) -> Result<()> {
    let Some(s) = session.config().shard else { return Ok(()) };
    if session.interrupted() {
        // A record and sums left by an earlier render of this output do not describe this image.
        remove_stale(job.output);
        eprintln!("an interrupted shard writes its own preview and a checkpoint but not its record and sums: merged with complete shards it would be weighted wrongly; complete it with --resume");
        return Ok(());
    }
    let (config, bootstrap) = (session.config(), session.bootstrap().context("a shard without light")?);
    let mut total = session.chains_result();
    let mut range = config.chain_range();
    let erpt = session.erpt_state();
    if let Some(e) = erpt {
        // The seed indices take the place of the chains.
        total.sums = TargetSums::single(e.sums());
        range = e.start as usize..(e.start + e.seeds) as usize;
    }
    let record = ShardRecord {
        scene: job.scene_path.display().to_string(),
        scene_hash: fnv1a(&std::fs::read(job.scene_path).unwrap_or_default()),
        width: job.scene.camera.width,
        height: job.scene.camera.height,
        settings: config.settings,
        target: config.target,
        max_depth: config.max_depth,
        b: bootstrap.b.mean,
        b_std_error: bootstrap.b.std_error,
        bootstrap_samples: bootstrap.samples,
        shard: (s.index, s.count),
        chains: (range.start, range.end),
        mutations: total.mutations,
        dropped: total.sums.dropped(),
        direct_spp: metropolis::direct_spp_for(config.settings.direct_ratio, session.all_mutations(), job.pixels()),
        erpt_seeds: erpt.map_or(0, |e| e.seeds),
        prior: session.prior().cloned(),
        inputs: crate::inputs::hashes(job.scene)?,
        manifold: config.manifold.enabled,
        specular_hits: session.direct().specular_hits().is_some(),
        manifold_counters: session.manifold_counters_share(),
    };
    // The direct pass belongs to the render once: shard 0 carries it. The record goes last, so a
    // record is only ever beside the files it describes.
    if s.index == 0 {
        job.write_image(&job.aux_file("direct.exr")?, &session.direct().image())?;
    }
    write(job.output, &record, &total.sums)?;
    Ok(())
}

/// Reads the record beside `image`.
pub fn read_record(image: &Path) -> Result<ShardRecord> {
    let rec = paths(image).0;
    let text = std::fs::read_to_string(&rec).with_context(|| format!("cannot read shard record {}", rec.display()))?;
    ron::from_str(&text).map_err(|e| anyhow::anyhow!("{}:{e}", rec.display()))
}

/// Reads the sums beside `image` for `record`, refusing a file of the wrong length.
pub fn read_sums(image: &Path, record: &ShardRecord) -> Result<TargetSums> {
    let bin = paths(image).1;
    let bytes = std::fs::read(&bin).with_context(|| format!("cannot read shard sums {}", bin.display()))?;
    let (sums, rest): (TargetSums, _) = postcard::take_from_bytes(&bytes)
        .with_context(|| format!("{} does not hold shard sums (truncated or not this shard's)", bin.display()))?;
    if !rest.is_empty() {
        bail!("{} holds {} bytes after the shard sums (not this shard's file)", bin.display(), rest.len());
    }
    sums.check().map_err(|e| anyhow::anyhow!("{}: {e}", bin.display()))?;
    if (sums.width(), sums.height()) != (record.width, record.height) {
        bail!(
            "{} holds sums of a {}x{} image, its record says {}x{}",
            bin.display(),
            sums.width(),
            sums.height(),
            record.width,
            record.height
        );
    }
    if sums.dropped() != record.dropped {
        bail!("{} does not match its record (dropped splats differ)", bin.display());
    }
    Ok(sums)
}

/// The prior a chains shard was rendered with (refused when absent: a shard of an older format).
pub fn prior(record: &ShardRecord) -> Result<&Prior> {
    record.prior.as_ref().with_context(|| {
        format!(
            "the shard record of {} has no normalisation prior: it was written by an older caustic; render it again",
            record.scene
        )
    })
}
