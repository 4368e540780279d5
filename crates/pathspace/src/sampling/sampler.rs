//! The sampler trait and the independent (pseudo-random) sampler.

use glam::Vec2;
use rand::RngCore;
use super::seeds::mix64;
use rand_pcg::Pcg32;

/// The three sample streams of a bidirectional path. Keeping them apart means a change in the length
/// of one subpath does not shift the numbers that another subpath reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stream {
    /// Camera subpath (pixel position, lens, then each bounce).
    Camera = 0,
    /// Light subpath (light choice, emission, then each bounce).
    Light = 1,
    /// Connections between subpaths (light choice for next-event estimation, strategy choice).
    Connection = 2,
}

/// Source of every random number an integrator uses. Values lie in [0, 1).
pub trait Sampler {
    /// Subsequent numbers come from `stream`.
    fn start_stream(&mut self, stream: Stream);
    /// One uniform number in [0, 1).
    fn next_1d(&mut self) -> f32;
    /// Two uniform numbers in [0, 1).
    fn next_2d(&mut self) -> Vec2 {
        let x = self.next_1d();
        let y = self.next_1d();
        Vec2::new(x, y)
    }
}

/// Largest f32 below one; uniform numbers are kept strictly under 1.
pub const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// Independent uniform random numbers from PCG32: one generator per stream, all derived from one seed.
#[derive(Clone, Debug)]
pub struct IndependentSampler {
    streams: [Pcg32; 3],
    current: usize,
}

impl IndependentSampler {
    /// A sampler whose three streams are fully determined by `seed`.
    pub fn new(seed: u64) -> Self {
        let s = mix64(seed);
        Self {
            streams: [
                Pcg32::new(s, 0x0a02_bdbf_7bb3_c0a7),
                Pcg32::new(s, 0x5851_f42d_4c95_7f2d),
                Pcg32::new(s, 0x1405_7b7e_f767_814f),
            ],
            current: 0,
        }
    }

    /// One uniform u32 from the current stream.
    pub fn next_u32(&mut self) -> u32 {
        self.streams[self.current].next_u32()
    }
}

/// Maps 32 random bits to a uniform f32 in [0, 1) with 24 bits of precision.
#[inline]
pub fn u32_to_unit_f32(bits: u32) -> f32 {
    (bits >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

impl Sampler for IndependentSampler {
    fn start_stream(&mut self, stream: Stream) {
        self.current = stream as usize;
    }

    fn next_1d(&mut self) -> f32 {
        u32_to_unit_f32(self.streams[self.current].next_u32())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_numbers_and_streams_are_independent() {
        let mut a = IndependentSampler::new(7);
        let mut b = IndependentSampler::new(7);
        let xa: Vec<f32> = (0..8).map(|_| a.next_1d()).collect();
        let xb: Vec<f32> = (0..8).map(|_| b.next_1d()).collect();
        assert_eq!(xa, xb);
        // Reading the light stream does not shift the camera stream.
        let mut c = IndependentSampler::new(7);
        c.start_stream(Stream::Light);
        let _ = c.next_1d();
        c.start_stream(Stream::Camera);
        let xc: Vec<f32> = (0..8).map(|_| c.next_1d()).collect();
        assert_eq!(xa, xc);
    }

    #[test]
    fn uniform_mean_and_range() {
        let mut s = IndependentSampler::new(1);
        let n = 200_000;
        let mut sum = 0.0f64;
        for _ in 0..n {
            let x = s.next_1d();
            assert!((0.0..1.0).contains(&x));
            sum += x as f64;
        }
        // Mean of U(0,1) has standard error sqrt(1/12/n); allow 5 sigma.
        let se = (1.0 / 12.0 / n as f64).sqrt();
        assert!((sum / n as f64 - 0.5).abs() < 5.0 * se);
    }
}
