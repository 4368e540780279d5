//! Exact, order-independent per-pixel splat sums.
//!
//! Each splat value is rounded once to a fixed-point number with [`FRAC_BITS`] fractional bits
//! (a quantum of 2^-72, far below any splat that matters) and added as a 128-bit two's-complement
//! integer kept in two atomic 64-bit words (the carry out of the low word is detected from the
//! value `fetch_add` returns, so concurrent adds are exact). Integer addition is associative and
//! commutative: the sums are bit-identical whatever the number of threads, the order in which
//! chains run, or how chains are split into shards and merged. All threads share one buffer, so
//! memory is 48 bytes per pixel whatever the thread count.
//!
//! Splats that are non-finite, or too large for the fixed-point range (|v| >= 2^54), are dropped
//! and counted; splats off the image are ignored, as on pathspace's film.

use glam::{DVec3, Vec2};
use pathspace::color::Rgb;
use pathspace::film::Film;
use std::sync::atomic::{AtomicU64, Ordering};

/// Fractional bits of the fixed-point sums.
pub const FRAC_BITS: i32 = 72;

/// Largest magnitude a single splat component may have.
const MAX_SPLAT: f64 = (1u64 << 54) as f64;

/// Per-pixel RGB splat sums in 128-bit fixed point; serialised as their exact values
/// ([`FixedSums`]).
#[derive(Debug, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "FixedSums", into = "FixedSums")]
pub struct SplatSums {
    width: u32,
    height: u32,
    /// (low, high) words of each pixel's three channels: 6 words per pixel.
    words: Vec<AtomicU64>,
    dropped: AtomicU64,
}

impl Clone for SplatSums {
    fn clone(&self) -> Self {
        let words = self.words.iter().map(|w| AtomicU64::new(w.load(Ordering::Relaxed))).collect();
        Self { width: self.width, height: self.height, words, dropped: AtomicU64::new(self.dropped()) }
    }
}

/// The serialised form of [`SplatSums`]: size, dropped count and the exact fixed-point values
/// (row-major, three channels per pixel).
#[derive(serde::Serialize, serde::Deserialize)]
pub struct FixedSums {
    width: u32,
    height: u32,
    dropped: u64,
    values: Vec<i128>,
}

impl From<SplatSums> for FixedSums {
    fn from(s: SplatSums) -> Self {
        Self { width: s.width, height: s.height, dropped: s.dropped(), values: s.fixed_values() }
    }
}

impl TryFrom<FixedSums> for SplatSums {
    type Error = String;

    fn try_from(f: FixedSums) -> Result<Self, String> {
        SplatSums::from_fixed(f.width, f.height, &f.values, f.dropped)
            .ok_or_else(|| format!("{} splat sums do not fit a {}x{} image", f.values.len(), f.width, f.height))
    }
}

impl PartialEq for SplatSums {
    fn eq(&self, other: &Self) -> bool {
        (self.width, self.height, self.dropped()) == (other.width, other.height, other.dropped())
            && self.words.iter().zip(&other.words).all(|(a, b)| a.load(Ordering::Relaxed) == b.load(Ordering::Relaxed))
    }
}

impl SplatSums {
    /// Zero sums over a `width` x `height` image.
    pub fn new(width: u32, height: u32) -> Self {
        let n = width as usize * height as usize * 6;
        Self { width, height, words: (0..n).map(|_| AtomicU64::new(0)).collect(), dropped: AtomicU64::new(0) }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Splats dropped because they were non-finite or out of range.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }

    /// Adds `value` to the pixel containing raster position `p` (safe to call from many threads).
    pub fn add(&self, p: Vec2, value: Rgb) {
        let fixed = |v: f32| {
            let v = v as f64;
            (v.is_finite() && v.abs() < MAX_SPLAT).then(|| (v * 2f64.powi(FRAC_BITS)).round() as i128)
        };
        let (Some(r), Some(g), Some(b)) = (fixed(value.x), fixed(value.y), fixed(value.z)) else {
            self.dropped.fetch_add(1, Ordering::Relaxed);
            return;
        };
        let Some(pixel) = pathspace::film::pixel_index(p, self.width, self.height) else { return };
        let base = pixel * 6;
        for (c, v) in [r, g, b].into_iter().enumerate() {
            if v != 0 {
                self.add_word(base + 2 * c, v);
            }
        }
    }

    fn add_word(&self, at: usize, v: i128) {
        let bits = v as u128;
        let (lo, hi) = (bits as u64, (bits >> 64) as u64);
        let old = self.words[at].fetch_add(lo, Ordering::Relaxed);
        let carry = u64::from(old.checked_add(lo).is_none());
        let hi = hi.wrapping_add(carry);
        if hi != 0 {
            self.words[at + 1].fetch_add(hi, Ordering::Relaxed);
        }
    }

    fn word(&self, at: usize) -> i128 {
        let lo = self.words[at].load(Ordering::Relaxed) as u128;
        let hi = self.words[at + 1].load(Ordering::Relaxed) as u128;
        (lo | (hi << 64)) as i128
    }

    /// The exact fixed-point sum of pixel (x, y), channel c, in units of 2^-[`FRAC_BITS`].
    pub fn fixed(&self, x: u32, y: u32, c: usize) -> i128 {
        self.word((y as usize * self.width as usize + x as usize) * 6 + 2 * c)
    }

    /// Sums rebuilt from their exact fixed-point values (as read by [`fixed`](Self::fixed), row-major,
    /// three channels per pixel), e.g. from a shard file.
    pub fn from_fixed(width: u32, height: u32, values: &[i128], dropped: u64) -> Option<Self> {
        if values.len() != width as usize * height as usize * 3 {
            return None;
        }
        let sums = Self::new(width, height);
        for (k, &v) in values.iter().enumerate() {
            let bits = v as u128;
            sums.words[2 * k].store(bits as u64, Ordering::Relaxed);
            sums.words[2 * k + 1].store((bits >> 64) as u64, Ordering::Relaxed);
        }
        sums.dropped.store(dropped, Ordering::Relaxed);
        Some(sums)
    }

    /// All exact fixed-point values, row-major, three channels per pixel.
    pub fn fixed_values(&self) -> Vec<i128> {
        (0..self.words.len() / 2).map(|k| self.word(2 * k)).collect()
    }

    /// Adds other sums of the same size into these (exact).
    pub fn merge(&mut self, other: &SplatSums) {
        assert_eq!((self.width, self.height), (other.width, other.height), "sums of different sizes");
        for at in (0..self.words.len()).step_by(2) {
            let v = other.word(at);
            if v != 0 {
                self.add_word(at, v);
            }
        }
        self.dropped.fetch_add(other.dropped(), Ordering::Relaxed);
    }

    /// Adds `other` into these and leaves it zero (exact, as [`merge`](Self::merge) would).
    pub fn absorb(&mut self, other: &mut SplatSums) {
        self.absorb_pixels(other, 0..self.words.len() / 6);
        self.absorb_dropped(other);
    }

    /// Moves `other`'s dropped count into these sums'.
    pub fn absorb_dropped(&mut self, other: &mut SplatSums) {
        *self.dropped.get_mut() += std::mem::take(other.dropped.get_mut());
    }

    /// Adds pixels `pixels` (row-major indices) of `other` into these and zeroes them there; exact
    /// as long as nothing else adds to those pixels of either meanwhile, so disjoint ranges can be
    /// absorbed at once from many threads. The dropped count is [`absorb_dropped`](Self::absorb_dropped)'s.
    pub fn absorb_pixels(&self, other: &SplatSums, pixels: std::ops::Range<usize>) {
        assert_eq!((self.width, self.height), (other.width, other.height), "sums of different sizes");
        for at in (pixels.start * 6..pixels.end * 6).step_by(2) {
            let v = other.word(at);
            if v != 0 {
                let bits = self.word(at).wrapping_add(v) as u128;
                self.words[at].store(bits as u64, Ordering::Relaxed);
                self.words[at + 1].store((bits >> 64) as u64, Ordering::Relaxed);
                other.words[at].store(0, Ordering::Relaxed);
                other.words[at + 1].store(0, Ordering::Relaxed);
            }
        }
    }

    /// Pixel `p`'s sums (row-major index) in f64, each rounded once from the exact value.
    pub fn pixel_sum(&self, p: usize) -> DVec3 {
        to_f64([0, 1, 2].map(|c| self.word(p * 6 + 2 * c)))
    }

    /// Moves pixel `p`'s exact sums into `into` (as [`absorb_pixels`](Self::absorb_pixels) does
    /// for one pixel) and returns them in f64 as [`pixel_sum`](Self::pixel_sum) would have.
    pub fn move_pixel(&self, p: usize, into: &SplatSums) -> DVec3 {
        let v = [0, 1, 2].map(|c| self.word(p * 6 + 2 * c));
        for (c, &x) in v.iter().enumerate().filter(|(_, &x)| x != 0) {
            let at = p * 6 + 2 * c;
            let bits = into.word(at).wrapping_add(x) as u128;
            into.words[at].store(bits as u64, Ordering::Relaxed);
            into.words[at + 1].store((bits >> 64) as u64, Ordering::Relaxed);
            self.words[at].store(0, Ordering::Relaxed);
            self.words[at + 1].store(0, Ordering::Relaxed);
        }
        to_f64(v)
    }

    /// Per-pixel sums in f64 (each rounded once from the exact value), row-major.
    pub fn sums(&self) -> Vec<DVec3> {
        (0..self.words.len() / 6).map(|p| self.pixel_sum(p)).collect()
    }

    /// The sums times `scale`, as an image (row-major).
    pub fn image(&self, scale: f64) -> Vec<Rgb> {
        self.sums().into_iter().map(|s| (s * scale).as_vec3()).collect()
    }

    /// A pathspace film whose splat sums are exactly [`sums`](Self::sums) (each f64 is written as
    /// three f32 splats whose f64 sum is exact) and whose dropped count is these sums'.
    pub fn to_film(&self) -> Film {
        let mut film = Film::new(self.width, self.height);
        for (i, s) in self.sums().into_iter().enumerate() {
            let p = Vec2::new((i as u32 % self.width) as f32 + 0.5, (i as u32 / self.width) as f32 + 0.5);
            let hi = s.as_vec3();
            let rest = s - hi.as_dvec3();
            let mid = rest.as_vec3();
            let lo = (rest - mid.as_dvec3()).as_vec3();
            for part in [hi, mid, lo] {
                if part != Rgb::ZERO {
                    film.add_splat(p, part);
                }
            }
        }
        film.add_dropped(self.dropped());
        film
    }
}

/// Exact fixed-point channel sums in f64, each rounded once (zero skips the 128-bit conversion,
/// for the many empty pixels).
fn to_f64(v: [i128; 3]) -> DVec3 {
    let scale = 2f64.powi(-FRAC_BITS);
    let c = |x: i128| if x == 0 { 0.0 } else { x as f64 * scale };
    DVec3::new(c(v[0]), c(v[1]), c(v[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_are_exact_and_order_independent_and_the_film_holds_them() {
        let values = [1.0f32, 1e-12, -3.5, 7e8, 1e-20, 0.1, -7e8, 2.5e-7];
        let mut forward = SplatSums::new(2, 1);
        let backward = SplatSums::new(2, 1);
        for &v in &values {
            forward.add(Vec2::new(0.5, 0.5), Rgb::new(v, -v, 2.0 * v));
        }
        for &v in values.iter().rev() {
            backward.add(Vec2::new(0.5, 0.5), Rgb::new(v, -v, 2.0 * v));
        }
        assert!(forward == backward);
        let exact: i128 = values.iter().map(|&v| (v as f64 * 2f64.powi(FRAC_BITS)).round() as i128).sum();
        assert_eq!(forward.fixed(0, 0, 0), exact);
        assert_eq!(forward.fixed(0, 0, 1), -exact);
        let s = forward.sums()[0];
        let film = forward.to_film();
        assert_eq!(film.splat_sums()[0], s);
        assert_eq!(film.splat_sums()[1], DVec3::ZERO);
        // Non-finite and huge splats are dropped and counted; off-image ones ignored.
        forward.add(Vec2::new(0.5, 0.5), Rgb::new(f32::NAN, 0.0, 0.0));
        forward.add(Vec2::new(0.5, 0.5), Rgb::new(1e30, 0.0, 0.0));
        forward.add(Vec2::new(5.5, 0.5), Rgb::ONE);
        assert_eq!(forward.dropped(), 2);
        assert_eq!(forward.sums()[0], s);
        forward.merge(&backward);
        assert_eq!(forward.fixed(0, 0, 0), 2 * exact);
        // Absorbing adds exactly as merging does and empties the other sums.
        let (mut merged, mut absorbed, mut other) = (forward.clone(), forward.clone(), backward.clone());
        other.add(Vec2::new(1.5, 0.5), Rgb::new(-1e-9, 2.0, 3.0));
        other.add(Vec2::new(1.5, 0.5), Rgb::new(f32::NAN, 0.0, 0.0));
        merged.merge(&other);
        absorbed.absorb(&mut other);
        assert!(absorbed == merged && other == SplatSums::new(2, 1));
        assert_eq!(absorbed.pixel_sum(1), absorbed.sums()[1]);
    }
}
