//! Analytic targets: functions of the first one or two numbers of the camera stream whose integrals
//! over any box are known in closed form, for testing chains against exact answers.
//!
//! An [`Analytic`] target is f(x, y) = sum of terms `weight * g_x(x) * g_y(y)`, each factor a
//! [`Factor`]: a constant or a Gaussian restricted to an interval (so steps, peaks and functions
//! that vanish on part of the domain are all expressible). It reads x (and y when `dims == 2`),
//! and splats the value f as a grey colour (luminance f) at raster position (x * bins, y * bins), or
//! (x * bins, 0.5) in 1D: a film of bins x bins (bins x 1 in 1D) then holds the chain's histogram,
//! and [`Analytic::bin_integrals`] gives its exact expectation.

use crate::target::{Evaluation, Target};
use glam::Vec2;
use pathspace::color::Rgb;
use pathspace::sampling::{Sampler, Stream};
use pathspace::stats::erfc;

/// One factor of a term: a constant or a Gaussian density shape, restricted to [lo, hi).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Factor {
    /// Start of the support.
    pub lo: f64,
    /// End of the support (exclusive).
    pub hi: f64,
    /// `Some((mean, sigma))`: exp(-(x - mean)^2 / (2 sigma^2)) on the support; `None`: 1.
    pub gaussian: Option<(f64, f64)>,
}

impl Factor {
    /// 1 everywhere.
    pub const ONE: Factor = Factor { lo: 0.0, hi: 1.0, gaussian: None };

    /// 1 on [lo, hi), 0 elsewhere.
    pub fn interval(lo: f64, hi: f64) -> Self {
        Self { lo, hi, gaussian: None }
    }

    /// An unnormalised Gaussian bump over the whole domain.
    pub fn peak(mean: f64, sigma: f64) -> Self {
        Self { lo: 0.0, hi: 1.0, gaussian: Some((mean, sigma)) }
    }

    /// The factor's value at `x`.
    pub fn value(&self, x: f64) -> f64 {
        if !(x >= self.lo && x < self.hi) {
            return 0.0;
        }
        match self.gaussian {
            None => 1.0,
            Some((m, s)) => (-(x - m) * (x - m) / (2.0 * s * s)).exp(),
        }
    }

    /// The integral of the factor over [a, b).
    pub fn integral(&self, a: f64, b: f64) -> f64 {
        let (a, b) = (a.max(self.lo), b.min(self.hi));
        if !(b > a) {
            return 0.0;
        }
        match self.gaussian {
            None => b - a,
            Some((m, s)) => {
                let k = 1.0 / (s * std::f64::consts::SQRT_2);
                // The integral of exp(-t^2 / 2s^2) is s sqrt(pi/2) (erf(b') - erf(a')).
                s * (std::f64::consts::PI / 2.0).sqrt() * (erfc((a - m) * k) - erfc((b - m) * k))
            }
        }
    }
}

/// A term `weight * x_factor(x) * y_factor(y)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    /// Weight.
    pub weight: f64,
    /// Factor in x.
    pub x: Factor,
    /// Factor in y (ignored in 1D).
    pub y: Factor,
}

/// A sum of separable terms over [0, 1)^dims, histogrammed on a bins x bins film.
#[derive(Clone, Debug, PartialEq)]
pub struct Analytic {
    /// 1 or 2.
    pub dims: u32,
    /// Bins per axis of the histogram film.
    pub bins: u32,
    /// The terms.
    pub terms: Vec<Term>,
}

impl Analytic {
    /// f at (x, y).
    pub fn value(&self, x: f64, y: f64) -> f64 {
        self.terms
            .iter()
            .map(|t| {
                let fy = if self.dims == 2 { t.y.value(y) } else { 1.0 };
                t.weight * t.x.value(x) * fy
            })
            .sum()
    }

    /// The integral of f over the box [x0, x1) x [y0, y1) (y ignored in 1D).
    pub fn integral(&self, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
        self.terms
            .iter()
            .map(|t| {
                let iy = if self.dims == 2 { t.y.integral(y0, y1) } else { 1.0 };
                t.weight * t.x.integral(x0, x1) * iy
            })
            .sum()
    }

    /// The integral of f over the whole domain: the exact b.
    pub fn total(&self) -> f64 {
        self.integral(0.0, 1.0, 0.0, 1.0)
    }

    /// Width and height of the histogram film.
    pub fn film_size(&self) -> (u32, u32) {
        (self.bins, if self.dims == 2 { self.bins } else { 1 })
    }

    /// The integral of f over each bin, row-major over the histogram film.
    pub fn bin_integrals(&self) -> Vec<f64> {
        let (w, h) = self.film_size();
        let n = self.bins as f64;
        let mut out = Vec::with_capacity((w * h) as usize);
        for j in 0..h {
            for i in 0..w {
                let (x0, x1) = (i as f64 / n, (i + 1) as f64 / n);
                let (y0, y1) = (j as f64 / n, (j + 1) as f64 / n);
                out.push(self.integral(x0, x1, y0, y1));
            }
        }
        out
    }

    /// 1D: two narrow peaks (sigma 0.03 and 0.05) on a floor of 0.05.
    pub fn peaks_1d(bins: u32) -> Self {
        let one = Factor::ONE;
        Self {
            dims: 1,
            bins,
            terms: vec![
                Term { weight: 0.05, x: one, y: one },
                Term { weight: 1.0, x: Factor::peak(0.2, 0.03), y: one },
                Term { weight: 0.5, x: Factor::peak(0.7, 0.05), y: one },
            ],
        }
    }

    /// 1D: a step, 1 below 0.3 and 4 above (the edge falls inside a bin for most bin counts).
    pub fn step_1d(bins: u32) -> Self {
        let one = Factor::ONE;
        Self {
            dims: 1,
            bins,
            terms: vec![
                Term { weight: 1.0, x: Factor::interval(0.0, 0.3), y: one },
                Term { weight: 4.0, x: Factor::interval(0.3, 1.0), y: one },
            ],
        }
    }

    /// 1D: zero on [0, 0.5), a floor of 0.2 and a peak at 0.8 on [0.5, 1).
    pub fn half_zero_1d(bins: u32) -> Self {
        let one = Factor::ONE;
        Self {
            dims: 1,
            bins,
            terms: vec![
                Term { weight: 0.2, x: Factor::interval(0.5, 1.0), y: one },
                Term { weight: 1.0, x: Factor { lo: 0.5, hi: 1.0, gaussian: Some((0.8, 0.04)) }, y: one },
            ],
        }
    }

    /// 2D: two peaks on a floor, zero where y < 0.25.
    pub fn peaks_2d(bins: u32) -> Self {
        let support = Factor::interval(0.25, 1.0);
        let peak_y = |m, s| Factor { lo: 0.25, hi: 1.0, gaussian: Some((m, s)) };
        Self {
            dims: 2,
            bins,
            terms: vec![
                Term { weight: 0.1, x: Factor::ONE, y: support },
                Term { weight: 1.0, x: Factor::peak(0.3, 0.05), y: peak_y(0.7, 0.05) },
                Term { weight: 0.6, x: Factor::peak(0.75, 0.08), y: peak_y(0.4, 0.06) },
            ],
        }
    }

    /// Zero everywhere: a scene without light.
    pub fn zero(dims: u32, bins: u32) -> Self {
        Self { dims, bins, terms: Vec::new() }
    }
}

impl Target for Analytic {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        sampler.start_stream(Stream::Camera);
        let x = sampler.next_1d();
        let y = if self.dims == 2 { sampler.next_1d() } else { 0.5 };
        let f = self.value(x as f64, y as f64) as f32;
        if f == 0.0 {
            return Evaluation::zero();
        }
        let n = self.bins as f32;
        let raster = Vec2::new(x * n, if self.dims == 2 { y * n } else { 0.5 });
        Evaluation { f, splats: vec![(raster, Rgb::splat(f))], ..Evaluation::default() }
    }
}

/// Wraps a target and makes a state invalid (f = NaN, splats NaN) where its first number lies in
/// [lo, hi): for testing that chains reject and count invalid proposals and never splat them.
#[derive(Clone, Debug)]
pub struct PoisonedTarget<T> {
    /// The wrapped target.
    pub inner: T,
    /// Start of the poisoned interval of the first camera number.
    pub lo: f32,
    /// End of the poisoned interval.
    pub hi: f32,
}

impl<T: Target> Target for PoisonedTarget<T> {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        let mut probe = Recording { inner: sampler, first: None };
        let e = self.inner.evaluate(&mut probe);
        match probe.first {
            Some(x) if x >= self.lo && x < self.hi => {
                let splats = e.splats.iter().map(|(p, _)| (*p, Rgb::splat(f32::NAN))).collect();
                Evaluation { f: f32::NAN, splats, ..Evaluation::default() }
            }
            _ => e,
        }
    }
}

/// Passes numbers through, remembering the first one of the camera stream.
struct Recording<'a> {
    inner: &'a mut dyn Sampler,
    first: Option<f32>,
}

impl Sampler for Recording<'_> {
    fn start_stream(&mut self, stream: Stream) {
        self.inner.start_stream(stream);
    }

    fn next_1d(&mut self) -> f32 {
        let x = self.inner.next_1d();
        self.first.get_or_insert(x);
        x
    }
}
