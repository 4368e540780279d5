//! Shards of `pt` and `bdpt` renders (`--shard I/N`): shard I renders its contiguous run of the
//! single render's passes ([`pathspace::integrators::shard_range`]) and writes, beside its preview
//! `part.exr`, the record `part.passes.ron` (what it rendered, and with what) and `part.sums` (the
//! exact fixed-point sums of its samples and splats, row-major: per pixel the three sample channels
//! then the three splat channels, each a 192-bit two's-complement integer in units of 2^-128 as
//! three little-endian u64 words, least significant first: 144 bytes per pixel). `caustic merge` adds
//! the sums of all N shards, which gives the single render's sums and so its EXR byte for byte.

use crate::mlt::shard::fnv1a;
use anyhow::{bail, Context, Result};
use pathspace::integrators::{PassState, PassSums, WORDS};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Everything that must agree between shards of one pixel-pass render, and what each shard did.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PassShardRecord {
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
    /// `pt` or `bdpt`.
    pub integrator: String,
    /// Seed of every sample.
    pub seed: u64,
    /// Longest path.
    pub max_depth: u32,
    /// Samples per pixel of the whole render.
    pub spp: u32,
    /// Samples per pixel of a pass.
    pub pass: u32,
    /// This shard, as (index, count).
    pub shard: (u32, u32),
    /// The samples per pixel it rendered: [first, end).
    pub samples: (u32, u32),
    /// Samples dropped as non-finite or out of range.
    pub dropped: u64,
}

impl PassShardRecord {
    /// The first field in which `o` belongs to another render than this, if any (a file the scene
    /// reads is named).
    pub fn difference(&self, o: &PassShardRecord) -> Option<String> {
        if self.scene_hash != o.scene_hash {
            return Some("scene file contents".into());
        }
        if let Some(what) = crate::inputs::difference(&self.inputs, &o.inputs) {
            return Some(what);
        }
        let checks = [
            ((self.width, self.height) == (o.width, o.height), "resolution"),
            (self.integrator == o.integrator, "integrator"),
            (self.seed == o.seed, "seed"),
            (self.max_depth == o.max_depth, "max depth"),
            (self.spp == o.spp, "samples per pixel"),
            (self.pass == o.pass, "pass size"),
            (self.shard.1 == o.shard.1, "shard count"),
        ];
        checks.iter().find(|(same, _)| !same).map(|(_, what)| what.to_string())
    }
}

/// The record beside a shard's image.
pub fn record_path(image: &Path) -> PathBuf {
    image.with_extension("passes.ron")
}

/// The sums beside a shard's image (the name Metropolis shards use too).
pub fn sums_path(image: &Path) -> PathBuf {
    image.with_extension("sums")
}

/// What a finished shard writes: its record and its sums.
pub(super) struct Finished<'a> {
    /// The render's arguments.
    pub(super) args: &'a super::RenderArgs,
    /// The render's setup.
    pub(super) setup: &'a super::Setup,
    /// (index, count).
    pub shard: (u32, u32),
    /// The state after the shard's last pass.
    pub state: &'a PassState,
}

/// Writes the record and sums of a complete shard.
pub(super) fn write(f: &Finished) -> Result<()> {
    let (a, s, st) = (f.args, f.setup, f.state);
    let record = PassShardRecord {
        scene: a.scene.display().to_string(),
        scene_hash: fnv1a(&std::fs::read(&a.scene).with_context(|| format!("cannot read {}", a.scene.display()))?),
        width: st.sums.width,
        height: st.sums.height,
        integrator: a.integrator.name().to_string(),
        seed: s.settings.seed,
        max_depth: s.settings.max_depth,
        spp: s.spp.context("a shard renders a sample count")?,
        pass: pathspace::integrators::PassSize::Image.samples(st.sums.width, st.sums.height),
        shard: f.shard,
        samples: (st.first, st.done),
        dropped: st.sums.dropped(),
        inputs: crate::inputs::hashes(&s.scene)?,
    };
    let text =
        ron::ser::to_string_pretty(&record, ron::ser::PrettyConfig::default()).context("encoding the shard record")?;
    let mut bytes = Vec::with_capacity(st.sums.samples().len() * 16);
    let per_pixel = 3 * WORDS;
    for (px, sp) in st.sums.samples().chunks_exact(per_pixel).zip(st.sums.splats().chunks_exact(per_pixel)) {
        for v in px.iter().chain(sp) {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    // Sums first, record last: a record is only ever beside the sums it describes.
    pathspace::film::write_atomic(&sums_path(&a.output), &bytes)?;
    pathspace::film::write_atomic(&record_path(&a.output), text.as_bytes())?;
    Ok(())
}

/// Removes the record and sums an earlier render of this output left (an interrupted shard).
pub fn remove_stale(image: &Path) {
    let _ = std::fs::remove_file(record_path(image));
    let _ = std::fs::remove_file(sums_path(image));
}

/// Reads the record beside `image` (None when there is none).
pub fn read_record(image: &Path) -> Option<Result<PassShardRecord>> {
    let path = record_path(image);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
        Err(e) => return Some(Err(anyhow::anyhow!("cannot read shard record {}: {e}", path.display()))),
    };
    Some(ron::from_str(&text).map_err(|e| anyhow::anyhow!("{}:{e}", path.display())))
}

/// Reads the sums beside `image` for `record`, refusing a file of the wrong length.
pub fn read_sums(image: &Path, record: &PassShardRecord) -> Result<PassSums> {
    let path = sums_path(image);
    let bytes = std::fs::read(&path).with_context(|| format!("cannot read shard sums {}", path.display()))?;
    let pixels = record.width as usize * record.height as usize;
    let per_pixel = 3 * WORDS;
    if bytes.len() != pixels * per_pixel * 16 {
        bail!(
            "{} holds {} bytes, expected {} for a {}x{} image (truncated or not this shard's)",
            path.display(),
            bytes.len(),
            pixels * per_pixel * 16,
            record.width,
            record.height
        );
    }
    let (mut samples, mut splats) = (Vec::with_capacity(pixels * per_pixel), Vec::with_capacity(pixels * per_pixel));
    for px in bytes.chunks_exact(per_pixel * 16) {
        let v: Vec<u64> = px.chunks_exact(8).map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes"))).collect();
        samples.extend_from_slice(&v[..per_pixel]);
        splats.extend_from_slice(&v[per_pixel..]);
    }
    PassSums::from_parts(record.width, record.height, samples, splats, record.dropped)
        .with_context(|| format!("{}: sums of the wrong size", path.display()))
}
