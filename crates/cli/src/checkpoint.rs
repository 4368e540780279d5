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
//!   Metropolis: see [`MltState`] (chain groups with their exact splat sums, zigzag-LEB128 i128, their
//!   statistics and convergence series, every chain's full state, and the direct pass's sample
//!   count and exact sums);
//! - FNV-1a 64 of everything before it (u64): a truncated or corrupt file is refused.
//!
//! The bootstrap is a deterministic function of the scene and the settings, so it is recomputed on
//! resume rather than stored; the recomputed b is checked against the stored one.

use anyhow::{bail, Context, Result};
use glam::{DVec3, Vec2};
use metropolis::{
    ChainState, ChainStats, ChainsResult, Coordinate, Evaluation, SampleSnapshot, SampleState, SplatSums,
};
use pathspace::color::Rgb;
use pathspace::film::Film;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Version of the format written.
pub const VERSION: u32 = 2;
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

/// Where the Metropolis rounds run so far came from, which decides how a resumed render goes on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Schedule {
    /// The first `rounds` rounds of the schedule of this total number of mutations.
    Count(u64),
    /// Rounds of one mutation per pixel (`--time`).
    Time,
    /// Anything else (a render resumed under another schedule): only each chain's step count counts.
    Mixed,
}

/// One group of Metropolis chains.
#[derive(Clone, Debug)]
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
#[derive(Clone, Debug)]
pub struct MltState {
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
    pub direct: Option<(u32, SplatSums)>,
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
    /// Metropolis.
    Mlt(Box<MltState>),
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
            w.u32(film.width);
            w.u32(film.height);
            w.u32(*done);
            w.u64(film.dropped());
            for v in film.sample_sums().iter().chain(film.splat_sums()) {
                w.dvec3(*v);
            }
        }
        Payload::Mlt(m) => {
            w.u8(2);
            write_mlt(&mut w, m);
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
        1 => {
            let (width, height, done, dropped) = (r.u32()?, r.u32()?, r.u32()?, r.u64()?);
            let n = width as usize * height as usize;
            if n.saturating_mul(48) != r.remaining() {
                bail!("the checkpoint's film does not hold {width}x{height} pixels");
            }
            let samples = (0..n).map(|_| r.dvec3()).collect::<Result<Vec<_>>>()?;
            let splats = (0..n).map(|_| r.dvec3()).collect::<Result<Vec<_>>>()?;
            let film = Film::from_parts(width, height, samples, splats, dropped).context("film of the wrong size")?;
            Payload::Film { done, film }
        }
        2 => Payload::Mlt(Box::new(read_mlt(&mut r)?)),
        t => bail!("unknown checkpoint payload {t}"),
    };
    if r.remaining() != 0 {
        bail!("{} unexpected bytes at the end of the checkpoint", r.remaining());
    }
    Ok(Checkpoint { scene, fingerprint, payload })
}

fn write_mlt(w: &mut Writer, m: &MltState) {
    match m.schedule {
        Schedule::Count(t) => {
            w.u8(1);
            w.u64(t);
        }
        Schedule::Time => w.u8(2),
        Schedule::Mixed => w.u8(3),
    }
    w.u64(m.rounds);
    w.u64(m.all_mutations);
    w.f64(m.b);
    w.u32(m.groups.len() as u32);
    for g in &m.groups {
        w.u64(g.range.start as u64);
        w.u64(g.range.end as u64);
        w.u64(g.result.mutations);
        write_sums(w, &g.result.sums);
        w.u32(g.result.stats.len() as u32);
        for (i, s) in &g.result.stats {
            w.u64(*i as u64);
            w.stats(s);
        }
        w.u32(g.series.len() as u32);
        for s in &g.series {
            s.iter().for_each(|v| w.f64(*v));
        }
        w.u32(g.chains.len() as u32);
        for c in &g.chains {
            write_chain(w, c);
        }
    }
    match &m.direct {
        Some((spp, sums)) => {
            w.u8(1);
            w.u32(*spp);
            write_sums(w, sums);
        }
        None => w.u8(0),
    }
}

/// Exact splat sums: size, dropped count, then each fixed-point value as a zigzag varint.
fn write_sums(w: &mut Writer, sums: &SplatSums) {
    w.u32(sums.width());
    w.u32(sums.height());
    w.u64(sums.dropped());
    for v in sums.fixed_values() {
        w.varint(((v << 1) ^ (v >> 127)) as u128);
    }
}

fn read_sums(r: &mut Reader) -> Result<SplatSums> {
    let (width, height, dropped) = (r.u32()?, r.u32()?, r.u64()?);
    let count = (width as usize).saturating_mul(height as usize).saturating_mul(3);
    if count > r.remaining() {
        bail!("the checkpoint's splat sums are truncated");
    }
    let values = (0..count)
        .map(|_| {
            let z = r.varint()?;
            Ok((z >> 1) as i128 ^ -((z & 1) as i128))
        })
        .collect::<Result<Vec<i128>>>()?;
    SplatSums::from_fixed(width, height, &values, dropped).context("splat sums of the wrong size")
}

fn read_mlt(r: &mut Reader) -> Result<MltState> {
    let schedule = match r.u8()? {
        1 => Schedule::Count(r.u64()?),
        2 => Schedule::Time,
        3 => Schedule::Mixed,
        t => bail!("unknown Metropolis schedule {t}"),
    };
    let (rounds, all_mutations, b) = (r.u64()?, r.u64()?, r.f64()?);
    let n = r.len(16)?;
    let mut groups = Vec::with_capacity(n);
    for _ in 0..n {
        let range = r.usize()?..r.usize()?;
        let mutations = r.u64()?;
        let sums = read_sums(r)?;
        let k = r.len(48)?;
        let stats = (0..k).map(|_| Ok((r.usize()?, r.stats()?))).collect::<Result<Vec<_>>>()?;
        let k = r.len(40)?;
        let series = (0..k)
            .map(|_| Ok([r.f64()?, r.f64()?, r.f64()?, r.f64()?, r.f64()?]))
            .collect::<Result<Vec<[f64; 5]>>>()?;
        let k = r.len(64)?;
        let chains = (0..k).map(|_| read_chain(r)).collect::<Result<Vec<_>>>()?;
        groups.push(GroupState { range, result: ChainsResult { sums, stats, mutations }, series, chains });
    }
    let direct = match r.u8()? {
        0 => None,
        1 => {
            let spp = r.u32()?;
            Some((spp, read_sums(r)?))
        }
        k => bail!("unknown direct-pass marker {k} in the checkpoint"),
    };
    Ok(MltState { schedule, rounds, all_mutations, b, groups, direct })
}

fn write_chain(w: &mut Writer, c: &ChainState) {
    for v in [c.index, c.target, c.start.0, c.start.1] {
        w.u64(v as u64);
    }
    w.u64(c.steps);
    w.stats(&c.stats);
    w.f32(c.current.f);
    w.u32(c.current.splats.len() as u32);
    for (p, v) in &c.current.splats {
        for x in [p.x, p.y, v.x, v.y, v.z] {
            w.f32(x);
        }
    }
    let s = &c.sample;
    w.u32(s.state.coords.len() as u32);
    for co in &s.state.coords {
        w.f64(co.value);
        w.u64(co.modified as u64);
    }
    w.u64(s.state.iteration as u64);
    w.u64(s.state.last_large_step as u64);
    w.f64(s.sigma);
    w.u8(u8::from(s.large));
    w.u64(s.stream as u64);
    s.counters.iter().for_each(|k| w.u64(*k as u64));
    w.str(&ron::to_string(&s.rng).expect("a generator serialises"));
    w.str(&ron::to_string(&c.rng).expect("a generator serialises"));
}

fn read_chain(r: &mut Reader) -> Result<ChainState> {
    let (index, target, s0, s1) = (r.usize()?, r.usize()?, r.usize()?, r.usize()?);
    let (steps, stats) = (r.u64()?, r.stats()?);
    let f = r.f32()?;
    let n = r.len(20)?;
    let splats = (0..n)
        .map(|_| Ok((Vec2::new(r.f32()?, r.f32()?), Rgb::new(r.f32()?, r.f32()?, r.f32()?))))
        .collect::<Result<Vec<_>>>()?;
    let n = r.len(16)?;
    let coords =
        (0..n).map(|_| Ok(Coordinate { value: r.f64()?, modified: r.u64()? as i64 })).collect::<Result<Vec<_>>>()?;
    let (iteration, last_large_step) = (r.u64()? as i64, r.u64()? as i64);
    let (sigma, large, stream) = (r.f64()?, r.u8()? != 0, r.usize()?);
    let mut counters = [0usize; metropolis::STREAMS];
    for k in &mut counters {
        *k = r.usize()?;
    }
    let sample_rng = ron::from_str(&r.str()?).context("a chain's generator is unreadable")?;
    let rng = ron::from_str(&r.str()?).context("a chain's generator is unreadable")?;
    Ok(ChainState {
        index,
        target,
        start: (s0, s1),
        sample: SampleSnapshot {
            state: SampleState { coords, iteration, last_large_step },
            sigma,
            large,
            rng: sample_rng,
            stream,
            counters,
        },
        current: Evaluation { f, splats },
        rng,
        steps,
        stats,
    })
}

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
    fn f32(&mut self, v: f32) {
        self.u32(v.to_bits());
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
    fn varint(&mut self, mut v: u128) {
        while v >= 0x80 {
            self.0.push(v as u8 | 0x80);
            v >>= 7;
        }
        self.0.push(v as u8);
    }
    fn stats(&mut self, s: &ChainStats) {
        for v in [s.small_proposed, s.small_accepted, s.large_proposed, s.large_accepted, s.invalid] {
            self.u64(v);
        }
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
    fn usize(&mut self) -> Result<usize> {
        usize::try_from(self.u64()?).context("an index out of range")
    }
    fn f32(&mut self) -> Result<f32> {
        Ok(f32::from_bits(self.u32()?))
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
    fn varint(&mut self) -> Result<u128> {
        let mut v = 0u128;
        for shift in (0..128).step_by(7) {
            let b = self.u8()?;
            v |= ((b & 0x7f) as u128) << shift;
            if b < 0x80 {
                return Ok(v);
            }
        }
        bail!("a splat sum is malformed")
    }
    fn stats(&mut self) -> Result<ChainStats> {
        Ok(ChainStats {
            small_proposed: self.u64()?,
            small_accepted: self.u64()?,
            large_proposed: self.u64()?,
            large_accepted: self.u64()?,
            invalid: self.u64()?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn zigzag_varints_round_trip_extreme_sums() {
        let mut w = Writer(Vec::new());
        let values = [0i128, 1, -1, i128::MAX, i128::MIN, 1 << 80, -(1 << 100) + 3];
        for v in values {
            w.varint(((v << 1) ^ (v >> 127)) as u128);
        }
        let mut r = Reader { bytes: &w.0, at: 0 };
        for v in values {
            let z = r.varint().unwrap();
            assert_eq!((z >> 1) as i128 ^ -((z & 1) as i128), v);
        }
        assert_eq!(r.remaining(), 0);
    }
}
