//! Checkpoints of `caustic render`: what a render stopped before its total (by `--time`, or by Ctrl-C
//! or SIGTERM) needs to continue with `--resume` to exactly the image an uninterrupted render of the
//! same total gives.
//!
//! The checkpoint of output `out.exr` is `out.ckpt` beside it, written atomically (temporary file,
//! then rename) when a render stops before its total, and also at every `--snapshot-every` snapshot.
//! A render that reaches its total removes it.
//!
//! Format (version [`VERSION`]): magic `CAUSTCK\n`, the version (u32, little-endian), the body, then
//! FNV-1a 64 of everything before it (u64, little-endian), so a truncated or corrupt file is refused.
//! The body is postcard of [`Checkpoint`]: the scene path as given, the fingerprint ((name, value)
//! pairs: scene file hash, the hash of every other file the scene's load read (meshes, MTL files,
//! textures, environment maps: [`crate::inputs`], one entry per file, named relative to the scene's
//! folder), integrator, seed, max depth, resolution, and for Metropolis its target, chains, bootstrap
//! size, large-step probability, sigma, direct ratio and shard; resuming with any of them different
//! is refused, naming each difference, so a regenerated texture is named) and the payload, the
//! library's own resumable state:
//! [`pathspace::integrators::PassState`] for path tracing and BDPT (the sample range done, its exact
//! fixed-point sums) or [`metropolis::render::SessionState`] for Metropolis (chain groups with their
//! exact per-depth splat sums and large-step tallies, statistics and convergence series, every chain's full state, the direct pass's
//! sample count and exact sums). This file frames them and knows nothing of their layout. The
//! Metropolis bootstrap is recomputed on resume rather than stored, and the recomputed b is checked
//! against the stored one.
//!
//! The fingerprint is a list of named entries, so adding entries leaves the format (and
//! [`VERSION`]) as it was: a checkpoint written before the files a scene reads were fingerprinted
//! resumes a scene that reads none, and for one that does is refused by name (`contents of
//! sky.exr (FNV-1a) (... here) is not in the checkpoint`), never read as if it covered them.

use crate::mlt::shard::fnv1a;
use anyhow::{bail, Context, Result};
use metropolis::render::SessionState;
use pathspace::integrators::PassState;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Version of the format written (4: the whole body is postcard, the film payload the library's
/// `PassState`; 5: the Metropolis state may hold energy-redistribution seeds; 6: the film payload
/// holds exact fixed-point sums and the first sample of its run; 7: the chain groups' sums are per
/// depth, with each depth's mutations and large-step tally; 8: the chains' statistics, the direct
/// pass and energy redistribution's counts hold the manifold counters; 9: the direct pass of the
/// bidirectional Metropolis targets holds the specular hits, which their chains leave out).
pub const VERSION: u32 = 9;
const MAGIC: &[u8; 8] = b"CAUSTCK\n";

/// The checkpoint beside output `image`: `image` with extension `ckpt`.
pub fn path(image: &Path) -> PathBuf {
    image.with_extension("ckpt")
}

/// Everything that must match between a checkpoint and the render resuming it, as (name, value).
#[derive(Clone, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Fingerprint(pub Vec<(String, String)>);

impl Fingerprint {
    /// Adds an entry.
    pub fn with(mut self, name: &str, value: impl std::fmt::Display) -> Self {
        self.0.push((name.to_string(), value.to_string()));
        self
    }

    /// Fails, naming every difference, unless `stored` (the checkpoint's) equals this render's.
    pub fn check(&self, stored: &Fingerprint, ckpt: &Path) -> Result<()> {
        let mut diffs = Vec::new();
        for (name, value) in &self.0 {
            match stored.0.iter().find(|(n, _)| n == name) {
                Some((_, v)) if v == value => {}
                Some((_, v)) => diffs.push(format!("{name} is {value} here but {v} in the checkpoint")),
                None => diffs.push(format!("{name} ({value} here) is not in the checkpoint")),
            }
        }
        for (name, v) in &stored.0 {
            if !self.0.iter().any(|(n, _)| n == name) {
                diffs.push(format!("the checkpoint has {name} {v}, which this render does not use"));
            }
        }
        if !diffs.is_empty() {
            bail!("cannot resume from {}: it belongs to a different render: {}", ckpt.display(), diffs.join("; "));
        }
        Ok(())
    }
}

/// What was done: the library's resumable state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Payload {
    /// Path tracing or BDPT: the pixel passes' film and samples per pixel done.
    Film(PassState),
    /// Metropolis: the session's state.
    Mlt(Box<SessionState>),
}

/// A checkpoint.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Scene path as given.
    pub scene: String,
    /// What must match.
    pub fingerprint: Fingerprint,
    /// The work done.
    pub payload: Payload,
}

/// Writes `ckpt` to `path` atomically.
pub fn write(path: &Path, ckpt: &Checkpoint) -> Result<()> {
    let mut bytes = MAGIC.to_vec();
    bytes.extend_from_slice(&VERSION.to_le_bytes());
    let body = postcard::to_stdvec(ckpt).context("encoding the checkpoint")?;
    bytes.extend_from_slice(&body);
    let sum = fnv1a(&bytes);
    bytes.extend_from_slice(&sum.to_le_bytes());
    pathspace::film::write_atomic(path, &bytes).with_context(|| format!("cannot write checkpoint {}", path.display()))
}

/// Reads the checkpoint at `path`; a missing, truncated, corrupt or foreign file is a clear error.
pub fn read(path: &Path) -> Result<Checkpoint> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
            "cannot resume: there is no checkpoint {} (a render writes one beside its output when it stops before its total)",
            path.display()
        ),
        Err(e) => return Err(e).with_context(|| format!("cannot read checkpoint {}", path.display())),
    };
    parse(&bytes).with_context(|| format!("cannot resume from {}", path.display()))
}

fn parse(bytes: &[u8]) -> Result<Checkpoint> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        bail!("not a caustic checkpoint");
    }
    if bytes.len() < MAGIC.len() + 4 + 8 {
        bail!("the checkpoint is truncated");
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != VERSION {
        bail!("checkpoint format version {version}, this caustic reads version {VERSION}");
    }
    let (framed, tail) = bytes.split_at(bytes.len() - 8);
    if fnv1a(framed) != u64::from_le_bytes(tail.try_into().expect("8 bytes")) {
        bail!("the checkpoint is corrupt or truncated (checksum mismatch)");
    }
    let (ckpt, extra) =
        postcard::take_from_bytes::<Checkpoint>(&framed[12..]).context("the checkpoint is malformed")?;
    if !extra.is_empty() {
        bail!("{} unexpected bytes at the end of the checkpoint", extra.len());
    }
    Ok(ckpt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;
    use pathspace::color::Rgb;
    use pathspace::film::Film;

    #[test]
    fn film_round_trips_and_damage_is_refused() {
        let mut film = Film::new(3, 2);
        film.add_sample(1, 1, Rgb::new(0.1, 0.2, 0.3));
        film.add_splat(Vec2::new(2.5, 0.5), Rgb::new(1e-30, 5.0, -0.0));
        film.add_dropped(7);
        let mut state = PassState { first: 4, done: 12, ..PassState::new(3, 2) };
        state.sums.add_film(&film);
        let ckpt = Checkpoint {
            scene: "a.ron".into(),
            fingerprint: Fingerprint::default().with("seed", 3),
            payload: Payload::Film(state),
        };
        let dir = std::env::temp_dir().join(format!("caustic-ckpt-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("x.ckpt");
        write(&p, &ckpt).unwrap();
        let back = read(&p).unwrap();
        assert_eq!(back.scene, "a.ron");
        assert_eq!(back.fingerprint, ckpt.fingerprint);
        let (Payload::Film(a), Payload::Film(b)) = (&back.payload, &ckpt.payload) else { panic!("wrong payload") };
        assert_eq!((a.first, a.done), (4, 12));
        assert_eq!(a.sums, b.sums);
        assert_eq!(a.sums.dropped(), 7);
        let bytes = std::fs::read(&p).unwrap();
        for cut in [0, 5, 20, bytes.len() - 1] {
            assert!(parse(&bytes[..cut]).is_err(), "cut at {cut}");
        }
        let mut flipped = bytes.clone();
        flipped[30] ^= 1;
        assert!(format!("{:#}", parse(&flipped).unwrap_err()).contains("corrupt"));
        let other = Fingerprint::default().with("seed", 4);
        let e = format!("{:#}", other.check(&back.fingerprint, &p).unwrap_err());
        assert!(e.contains("seed is 4 here but 3 in the checkpoint"), "{e}");
        // A checkpoint written before the files a scene reads were fingerprinted.
        let now = back.fingerprint.clone().with(&crate::inputs::entry_name("sky.exr"), "00ff");
        let e = format!("{:#}", now.check(&back.fingerprint, &p).unwrap_err());
        assert!(e.contains("contents of sky.exr (FNV-1a) (00ff here) is not in the checkpoint"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
