//! Checkpoints of `caustic render`: what a render stopped before its total (by `--time`, or by Ctrl-C
//! or SIGTERM) needs to continue with `--resume` to exactly the image an uninterrupted render of the
//! same total gives.
//!
//! The checkpoint of output `out.exr` is `out.ckpt` beside it, written atomically (temporary file,
//! then rename) when a render stops before its total, and also at every `--snapshot-every` snapshot.
//! A render that reaches its total removes it.
//!
//! Format (version [`VERSION`]), little-endian binary:
//! - magic `CAUSTCK\n`, version (u32);
//! - the scene path as given (string: u32 length + UTF-8), then the fingerprint: a count (u32) and as
//!   many (name, value) strings: scene file hash, integrator, seed, max depth, resolution, and for
//!   Metropolis its target, chains, bootstrap size, large-step probability, sigma and shard. Resuming
//!   with any of them different is refused, naming each difference;
//! - the payload: tag 1, path tracing or BDPT: samples per pixel done (u32), dropped count (u64),
//!   then the film's f64 sample sums and splat sums (3 f64 per pixel each, row-major); tag 2,
//!   Metropolis: the session's own state ([`metropolis::render::SessionState`]: chain groups with
//!   their exact splat sums, statistics and convergence series, every chain's full state, the direct
//!   pass's sample count and exact sums) encoded with postcard, to the end of the payload;
//! - FNV-1a 64 of everything before it (u64): a truncated or corrupt file is refused.
//!
//! The Metropolis state's layout is the metropolis crate's (serde); this file only frames it. The
//! bootstrap is recomputed on resume rather than stored, and the recomputed b is checked against the
//! stored one.

use anyhow::{bail, Context, Result};
use glam::DVec3;
use metropolis::render::SessionState;
use pathspace::film::Film;
use std::path::{Path, PathBuf};

/// Version of the format written (3: the Metropolis payload is the session's serde state).
pub const VERSION: u32 = 3;
const MAGIC: &[u8; 8] = b"CAUSTCK\n";

/// The checkpoint beside output `image`: `image` with extension `ckpt`.
pub fn path(image: &Path) -> PathBuf {
    image.with_extension("ckpt")
}

/// Everything that must match between a checkpoint and the render resuming it, as (name, value).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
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

/// What was done.
#[derive(Clone, Debug)]
pub enum Payload {
    /// Path tracing or BDPT: the film after `done` samples per pixel.
    Film {
        /// Samples per pixel done.
        done: u32,
        /// The film.
        film: Film,
    },
    /// Metropolis: the session's state.
    Mlt(Box<SessionState>),
}

/// A checkpoint.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// Scene path as given.
    pub scene: String,
    /// What must match.
    pub fingerprint: Fingerprint,
    /// The work done.
    pub payload: Payload,
}

// The pixel passes' state (pt, bdpt) in the checkpoint: the film payload is the library's
// `PassState`, converted here and nowhere else.
impl From<pathspace::integrators::PassState> for Payload {
    fn from(s: pathspace::integrators::PassState) -> Self {
        Payload::Film { done: s.done, film: s.film }
    }
}

impl Payload {
    /// The pixel passes' state of a film payload; None for a Metropolis one.
    pub fn into_passes(self) -> Option<pathspace::integrators::PassState> {
        match self {
            Payload::Film { done, film } => Some(pathspace::integrators::PassState { done, film }),
            Payload::Mlt(_) => None,
        }
    }
}

use crate::mlt::shard::fnv1a;

/// Writes `ckpt` to `path` atomically.
pub fn write(path: &Path, ckpt: &Checkpoint) -> Result<()> {
    let mut w = Writer(Vec::new());
    w.0.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.str(&ckpt.scene);
    w.u32(ckpt.fingerprint.0.len() as u32);
    for (n, v) in &ckpt.fingerprint.0 {
        w.str(n);
        w.str(v);
    }
    match &ckpt.payload {
        Payload::Film { done, film } => {
            w.u8(1);
            write_film(&mut w, *done, film);
        }
        Payload::Mlt(m) => {
            w.u8(2);
            let bytes = postcard::to_stdvec(m.as_ref()).context("encoding the Metropolis state")?;
            w.0.extend_from_slice(&bytes);
        }
    }
    let sum = fnv1a(&w.0);
    w.u64(sum);
    pathspace::film::write_atomic(path, &w.0).with_context(|| format!("cannot write checkpoint {}", path.display()))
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
    let (body, tail) = bytes.split_at(bytes.len() - 8);
    if fnv1a(body) != u64::from_le_bytes(tail.try_into().expect("8 bytes")) {
        bail!("the checkpoint is corrupt or truncated (checksum mismatch)");
    }
    let mut r = Reader { bytes: body, at: 12 };
    let scene = r.str()?;
    let n = r.len(2)?;
    let mut fingerprint = Fingerprint::default();
    for _ in 0..n {
        fingerprint.0.push((r.str()?, r.str()?));
    }
    let payload = match r.u8()? {
        1 => read_film(&mut r)?,
        2 => {
            let m: SessionState =
                postcard::from_bytes(&r.bytes[r.at..]).context("the checkpoint's Metropolis state is malformed")?;
            r.at = r.bytes.len();
            Payload::Mlt(Box::new(m))
        }
        t => bail!("unknown checkpoint payload {t}"),
    };
    if r.remaining() != 0 {
        bail!("{} unexpected bytes at the end of the checkpoint", r.remaining());
    }
    Ok(Checkpoint { scene, fingerprint, payload })
}

// The path-tracing and BDPT film payload.

fn write_film(w: &mut Writer, done: u32, film: &Film) {
    w.u32(film.width);
    w.u32(film.height);
    w.u32(done);
    w.u64(film.dropped());
    for v in film.sample_sums().iter().chain(film.splat_sums()) {
        w.dvec3(*v);
    }
}

fn read_film(r: &mut Reader) -> Result<Payload> {
    let (width, height, done, dropped) = (r.u32()?, r.u32()?, r.u32()?, r.u64()?);
    let n = width as usize * height as usize;
    if n.saturating_mul(48) != r.remaining() {
        bail!("the checkpoint's film does not hold {width}x{height} pixels");
    }
    let samples = (0..n).map(|_| r.dvec3()).collect::<Result<Vec<_>>>()?;
    let splats = (0..n).map(|_| r.dvec3()).collect::<Result<Vec<_>>>()?;
    let film = Film::from_parts(width, height, samples, splats, dropped).context("film of the wrong size")?;
    Ok(Payload::Film { done, film })
}

// The framing's byte writer and reader.

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    fn dvec3(&mut self, v: DVec3) {
        [v.x, v.y, v.z].into_iter().for_each(|x| self.f64(x));
    }
    fn str(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }
    fn take<const N: usize>(&mut self) -> Result<[u8; N]> {
        if self.remaining() < N {
            bail!("the checkpoint is truncated");
        }
        let b = self.bytes[self.at..self.at + N].try_into().expect("N bytes");
        self.at += N;
        Ok(b)
    }
    fn u8(&mut self) -> Result<u8> {
        Ok(self.take::<1>()?[0])
    }
    fn u32(&mut self) -> Result<u32> {
        Ok(u32::from_le_bytes(self.take()?))
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take()?))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn dvec3(&mut self) -> Result<DVec3> {
        Ok(DVec3::new(self.f64()?, self.f64()?, self.f64()?))
    }
    /// A count of items of at least `min_bytes` each, checked against the bytes left.
    fn len(&mut self, min_bytes: usize) -> Result<usize> {
        let n = self.u32()? as usize;
        if n.saturating_mul(min_bytes) > self.remaining() {
            bail!("the checkpoint is truncated (a count of {n} past its end)");
        }
        Ok(n)
    }
    fn str(&mut self) -> Result<String> {
        let n = self.len(1)?;
        let s = std::str::from_utf8(&self.bytes[self.at..self.at + n]).context("a string is not UTF-8")?;
        self.at += n;
        Ok(s.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;
    use pathspace::color::Rgb;

    #[test]
    fn film_round_trips_and_damage_is_refused() {
        let mut film = Film::new(3, 2);
        film.add_sample(1, 1, Rgb::new(0.1, 0.2, 0.3));
        film.add_splat(Vec2::new(2.5, 0.5), Rgb::new(1e-30, 5.0, -0.0));
        film.add_dropped(7);
        let ckpt = Checkpoint {
            scene: "a.ron".into(),
            fingerprint: Fingerprint::default().with("seed", 3),
            payload: Payload::Film { done: 12, film },
        };
        let dir = std::env::temp_dir().join(format!("caustic-ckpt-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("x.ckpt");
        write(&p, &ckpt).unwrap();
        let back = read(&p).unwrap();
        assert_eq!(back.scene, "a.ron");
        assert_eq!(back.fingerprint, ckpt.fingerprint);
        let (Payload::Film { done, film: a }, Payload::Film { film: b, .. }) = (&back.payload, &ckpt.payload) else {
            panic!("wrong payload")
        };
        assert_eq!(*done, 12);
        assert_eq!(a.sample_sums(), b.sample_sums());
        assert_eq!(a.splat_sums(), b.splat_sums());
        assert_eq!(a.dropped(), 7);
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
        let _ = std::fs::remove_dir_all(&dir);
    }
}
