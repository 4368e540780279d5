//! Exact sums of pixel passes: what a run of passes keeps between passes, so that passes rendered in
//! any grouping (one run, a resumed run, shards on different machines) add to the same bits.
//!
//! Each pass is rendered into a black [`Film`] (f64, samples summed in a fixed order), and its
//! per-pixel sums are then converted to 192-bit two's-complement fixed point with [`FRAC_BITS`]
//! fractional bits and added as integers. Integer addition is associative, so the sums of passes
//! 0..8 equal the sums of 0..3 plus those of 3..8 bit for bit, which is what `caustic merge` of `pt`
//! and `bdpt` shards relies on. Every f64 of magnitude at least 2^-76 converts without loss, so a
//! one-pass render's image is the f64 film's exactly, and two passes round once (to nearest, as
//! f64 addition does) when read back.
//!
//! A pixel's pass sum with a channel of magnitude 2^62 or more, or one that would take the sum to
//! 2^63 or more, is dropped and counted with the film's dropped samples.

use crate::film::Film;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Fractional bits of the fixed-point sums (a quantum of 2^-128).
pub const FRAC_BITS: i32 = 128;

/// 64-bit words of one fixed-point channel, least significant first.
pub const WORDS: usize = 3;

/// Largest magnitude a pass sum's channel may have.
const MAX_PASS_SUM: f64 = (1u64 << 62) as f64;

/// One channel: a 192-bit two's-complement integer, least significant word first.
type Fixed = [u64; WORDS];

/// Per-pixel RGB sums of samples and of splats in 192-bit fixed point, with the dropped count.
/// Serialised as its size, the words (row-major, three channels per pixel, [`WORDS`] words per
/// channel, least significant first) and the count; sums that do not fit the size are refused on
/// reading.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "PassSumsParts")]
pub struct PassSums {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    samples: Vec<u64>,
    splats: Vec<u64>,
    dropped: u64,
}

/// [`PassSums`] as read, before its sizes are checked.
#[derive(Deserialize)]
struct PassSumsParts {
    width: u32,
    height: u32,
    samples: Vec<u64>,
    splats: Vec<u64>,
    dropped: u64,
}

impl TryFrom<PassSumsParts> for PassSums {
    type Error = String;

    fn try_from(p: PassSumsParts) -> Result<Self, String> {
        let (w, h) = (p.width, p.height);
        PassSums::from_parts(w, h, p.samples, p.splats, p.dropped)
            .ok_or_else(|| format!("a {w}x{h} image needs {} words of sample and splat sums", words(w, h)))
    }
}

/// Words of one kind of sums of a `w` x `h` image.
fn words(w: u32, h: u32) -> usize {
    w as usize * h as usize * 3 * WORDS
}

fn negate(x: Fixed) -> Fixed {
    let mut out = [0; WORDS];
    let mut carry = 1u64;
    for (o, w) in out.iter_mut().zip(x) {
        let (v, c) = (!w).overflowing_add(carry);
        *o = v;
        carry = c as u64;
    }
    out
}

fn is_negative(x: &[u64]) -> bool {
    (x[WORDS - 1] as i64) < 0
}

/// `a + b`, None on signed overflow.
fn checked_add(a: &[u64], b: &[u64]) -> Option<Fixed> {
    let mut out = [0; WORDS];
    let mut carry = false;
    for i in 0..WORDS {
        let (v, c1) = a[i].overflowing_add(b[i]);
        let (v, c2) = v.overflowing_add(carry as u64);
        out[i] = v;
        carry = c1 || c2;
    }
    let (sa, sb, so) = (is_negative(a), is_negative(b), is_negative(&out));
    (sa != sb || sa == so).then_some(out)
}

/// One channel in fixed point (rounded to nearest below the quantum), None when out of range.
fn to_fixed(v: f64) -> Option<Fixed> {
    if !(v.is_finite() && v.abs() < MAX_PASS_SUM) {
        return None;
    }
    let bits = v.abs().to_bits();
    let (exp, frac) = ((bits >> 52) as i32, bits & ((1 << 52) - 1));
    // |v| = m 2^(e - 1075); in units of the quantum, m 2^(e - 1075 + FRAC_BITS).
    let (m, e) = if exp == 0 { (frac, 1) } else { (frac | 1 << 52, exp) };
    let shift = e - 1075 + FRAC_BITS;
    let mut x = [0u64; WORDS];
    if shift >= 0 {
        let (word, bit) = ((shift / 64) as usize, shift % 64);
        x[word] = m << bit;
        if bit > 0 && word + 1 < WORDS {
            x[word + 1] = m >> (64 - bit);
        }
    } else if -shift < 64 {
        let s = -shift;
        let (q, r, half) = (m >> s, m & ((1 << s) - 1), 1u64 << (s - 1));
        x[0] = q + u64::from(r > half || (r == half && q & 1 == 1));
    }
    Some(if v < 0.0 { negate(x) } else { x })
}

/// One channel back in f64, rounded to nearest (ties to even) once.
fn to_f64(x: &[u64]) -> f64 {
    let neg = is_negative(x);
    let mag = if neg { negate(x.try_into().expect("one channel")) } else { x.try_into().expect("one channel") };
    let Some(top) = (0..WORDS).rev().find(|&i| mag[i] != 0) else { return 0.0 };
    let p = top as i32 * 64 + 63 - mag[top].leading_zeros() as i32;
    let value = if p < 64 {
        mag[0] as f64 * 2f64.powi(-FRAC_BITS)
    } else {
        // The 64 bits below the top one included, and a sticky bit for everything under them, so
        // the u64 to f64 conversion rounds as the exact value would.
        let s = p - 63;
        let (word, bit) = ((s / 64) as usize, s % 64);
        let t = if bit == 0 { mag[word] } else { mag[word] >> bit | mag[word + 1] << (64 - bit) };
        let sticky = mag[..word].iter().any(|w| *w != 0) || (bit > 0 && mag[word] << (64 - bit) != 0);
        (t | sticky as u64) as f64 * 2f64.powi(s - FRAC_BITS)
    };
    if neg {
        -value
    } else {
        value
    }
}

/// Adds `from` (f64 per pixel) into `into` (three fixed-point channels per pixel); returns the
/// pixels dropped.
fn add_channels(into: &mut [u64], from: &[DVec3]) -> u64 {
    let mut dropped = 0;
    for (sum, v) in into.chunks_exact_mut(3 * WORDS).zip(from) {
        // A black pixel adds zero to every channel: nothing to do.
        if *v == DVec3::ZERO {
            continue;
        }
        let channel = |c: usize, x: f64| to_fixed(x).and_then(|f| checked_add(&sum[c * WORDS..(c + 1) * WORDS], &f));
        match (channel(0, v.x), channel(1, v.y), channel(2, v.z)) {
            (Some(r), Some(g), Some(b)) => {
                sum[..WORDS].copy_from_slice(&r);
                sum[WORDS..2 * WORDS].copy_from_slice(&g);
                sum[2 * WORDS..].copy_from_slice(&b);
            }
            _ => dropped += 1,
        }
    }
    dropped
}

/// The channel-wise sum of two sums, None on overflow.
fn add_all(a: &[u64], b: &[u64]) -> Option<Vec<u64>> {
    let mut out = Vec::with_capacity(a.len());
    for (x, y) in a.chunks_exact(WORDS).zip(b.chunks_exact(WORDS)) {
        out.extend_from_slice(&checked_add(x, y)?);
    }
    Some(out)
}

impl PassSums {
    /// Zero sums over a `width` x `height` image.
    pub fn new(width: u32, height: u32) -> Self {
        let n = words(width, height);
        Self { width, height, samples: vec![0; n], splats: vec![0; n], dropped: 0 }
    }

    /// Sums rebuilt from their words (as read by [`samples`](Self::samples) and
    /// [`splats`](Self::splats)), e.g. from a shard file; None when the lengths do not fit the size.
    pub fn from_parts(width: u32, height: u32, samples: Vec<u64>, splats: Vec<u64>, dropped: u64) -> Option<Self> {
        let n = words(width, height);
        (samples.len() == n && splats.len() == n).then_some(Self { width, height, samples, splats, dropped })
    }

    /// Adds one pass's film: each pixel's f64 sums in fixed point, and its dropped count.
    pub fn add_film(&mut self, film: &Film) {
        assert_eq!((self.width, self.height), (film.width, film.height), "sums and film of different sizes");
        let dropped =
            add_channels(&mut self.samples, film.sample_sums()) + add_channels(&mut self.splats, film.splat_sums());
        self.dropped += film.dropped() + dropped;
    }

    /// Adds other sums of the same size (another shard's); None (self unchanged) when the sizes
    /// differ or a sum would overflow.
    pub fn merge(&mut self, other: &PassSums) -> Option<()> {
        if (self.width, self.height) != (other.width, other.height) {
            return None;
        }
        let (samples, splats) = (add_all(&self.samples, &other.samples)?, add_all(&self.splats, &other.splats)?);
        (self.samples, self.splats, self.dropped) = (samples, splats, self.dropped + other.dropped);
        Some(())
    }

    /// Samples (and pixel pass sums) dropped as non-finite or out of range.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// The exact sample sums: [`WORDS`] words per channel, least significant first, in units of
    /// 2^-[`FRAC_BITS`] (row-major, three channels per pixel).
    pub fn samples(&self) -> &[u64] {
        &self.samples
    }

    /// The exact splat sums, as [`samples`](Self::samples).
    pub fn splats(&self) -> &[u64] {
        &self.splats
    }

    /// The sums as an f64 film (each rounded once).
    pub fn film(&self) -> Film {
        let f = |v: &[u64]| {
            v.chunks_exact(3 * WORDS)
                .map(|c| DVec3::new(to_f64(&c[..WORDS]), to_f64(&c[WORDS..2 * WORDS]), to_f64(&c[2 * WORDS..])))
                .collect()
        };
        Film::from_parts(self.width, self.height, f(&self.samples), f(&self.splats), self.dropped)
            .expect("sums of their own size")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;
    use glam::Vec2;

    fn film(values: &[(f32, f32)]) -> Film {
        let mut f = Film::new(2, 1);
        for (i, (s, p)) in values.iter().enumerate() {
            f.add_sample(i as u32 % 2, 0, Rgb::splat(*s));
            f.add_splat(Vec2::new((i % 2) as f32 + 0.5, 0.5), Rgb::splat(*p));
        }
        f
    }

    #[test]
    fn one_pass_gives_the_film_bit_for_bit() {
        let f = film(&[(0.1, 3.0e-3), (7.25e5, 0.3), (1.0e-3, 2.5)]);
        let mut s = PassSums::new(2, 1);
        s.add_film(&f);
        let back = s.film();
        assert_eq!(back.sample_sums(), f.sample_sums());
        assert_eq!(back.splat_sums(), f.splat_sums());
    }

    #[test]
    fn sums_do_not_depend_on_the_grouping_of_passes() {
        let passes: Vec<Film> =
            (0..7).map(|k| film(&[(0.1 * k as f32 + 1e-3, 1.0 / (k as f32 + 3.0)), (3.3, 1e4)])).collect();
        let mut whole = PassSums::new(2, 1);
        passes.iter().for_each(|p| whole.add_film(p));
        let (mut a, mut b) = (PassSums::new(2, 1), PassSums::new(2, 1));
        passes[..3].iter().for_each(|p| a.add_film(p));
        passes[3..].iter().for_each(|p| b.add_film(p));
        b.merge(&a).unwrap();
        assert_eq!(b, whole);
        assert!(PassSums::new(3, 1).merge(&whole).is_none());
    }

    #[test]
    fn out_of_range_pass_sums_are_dropped_and_counted() {
        let mut f = Film::new(2, 1);
        f.add_sample(0, 0, Rgb::new(1.0, 1e30, 1.0));
        f.add_sample(1, 0, Rgb::ONE);
        f.add_sample(1, 0, Rgb::new(f32::NAN, 0.0, 0.0));
        let mut s = PassSums::new(2, 1);
        s.add_film(&f);
        assert_eq!(s.dropped(), 2);
        assert!(s.samples()[..3 * WORDS].iter().all(|w| *w == 0));
        assert_eq!(s.film().sample_sums()[1], DVec3::ONE);
    }

    #[test]
    fn conversions_are_exact_and_sums_round_once() {
        let values = [0.0, 1.0, -1.0, 0.1, -0.1, 3.0e-20, -7.7e-23, 1.0e18, -4.0e18, f64::MIN_POSITIVE, 2f64.powi(-76)];
        for v in values {
            let x = to_fixed(v).unwrap();
            assert_eq!(to_f64(&x).to_bits(), if v == f64::MIN_POSITIVE { 0 } else { v.to_bits() }, "{v:e}");
        }
        // Pairs whose f64 sum rounds: the exact sum read back rounds the same way.
        for (a, b) in [(1.0, 2f64.powi(-53)), (1.0, 3.0 * 2f64.powi(-54)), (0.1, 0.2), (-1e-9, 1e3), (1e15, -0.3)] {
            let s = checked_add(&to_fixed(a).unwrap(), &to_fixed(b).unwrap()).unwrap();
            assert_eq!(to_f64(&s).to_bits(), (a + b).to_bits(), "{a:e} + {b:e}");
        }
        assert!(to_fixed(2f64.powi(62)).is_none() && to_fixed(f64::NAN).is_none());
        let big = to_fixed(2f64.powi(61) * 1.9).unwrap();
        // The sums hold magnitudes below 2^63: three of 1.9 2^61 overflow, in either sign.
        let (two, minus_two) = (checked_add(&big, &big).unwrap(), checked_add(&negate(big), &negate(big)).unwrap());
        assert!(checked_add(&two, &big).is_none() && checked_add(&minus_two, &negate(big)).is_none());
        assert_eq!(to_f64(&checked_add(&two, &minus_two).unwrap()), 0.0);
    }

    /// [`to_f64`] read bit by bit: the 64 bits below the top one and a sticky bit for the rest.
    fn to_f64_bitwise(x: &[u64]) -> f64 {
        let neg = is_negative(x);
        let mag = if neg { negate(x.try_into().unwrap()) } else { x.try_into().unwrap() };
        let bit = |i: i32| (mag[(i / 64) as usize] >> (i % 64)) & 1;
        let Some(p) = (0..64 * WORDS as i32).rev().find(|&i| bit(i) == 1) else { return 0.0 };
        let s = (p - 63).max(0);
        let t = (0..64.min(p + 1)).fold(0u64, |t, k| t | bit(s + k) << k);
        let sticky = (0..s).any(|i| bit(i) == 1);
        let v = (t | sticky as u64) as f64 * 2f64.powi(s - FRAC_BITS);
        if neg {
            -v
        } else {
            v
        }
    }

    #[test]
    fn reading_sums_back_matches_reading_them_bit_by_bit() {
        // Sums of values of many magnitudes and both signs, so the top bit and the sticky bits fall in
        // every word and at every offset within one.
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..20_000 {
            let mut sum = [0u64; WORDS];
            for _ in 0..1 + next() % 4 {
                let m = (next() >> 11) as f64 / (1u64 << 53) as f64;
                let e = (next() % 180) as i32 - 118;
                let v = if next() & 1 == 1 { -m } else { m } * 2f64.powi(e);
                sum = checked_add(&sum, &to_fixed(v).unwrap()).unwrap_or(sum);
            }
            assert_eq!(to_f64(&sum).to_bits(), to_f64_bitwise(&sum).to_bits(), "{sum:x?}");
        }
    }

    #[test]
    fn sums_round_trip_through_serde_and_refuse_the_wrong_size() {
        let mut s = PassSums::new(2, 1);
        s.add_film(&film(&[(0.5, -0.25), (1e-9, 2.0), (-3.0, 1e12)]));

        let text = ron::to_string(&s).unwrap();
        assert_eq!(ron::from_str::<PassSums>(&text).unwrap(), s);
        let wide = text.replacen("width:2", "width:3", 1);
        assert!(ron::from_str::<PassSums>(&wide).is_err());
    }
}
