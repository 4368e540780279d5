//! What a chain runs on: a deterministic function of the primary sample that returns splats and a
//! scalar contribution.
//!
//! A [`Target`] reads uniform numbers through [`Sampler`] (in any stream) and returns an
//! [`Evaluation`]: the splats (raster position, value) the state contributes, and `f`, the scalar the
//! chain's stationary density is proportional to (for rendering, the luminance of the sum of the
//! splats). The splat values divided by `f` are what the chain accumulates, so the film estimates
//! the integral of the splats over primary sample space, times b.
//!
//! A state whose `f` is NaN, infinite or negative is invalid: chains reject it and count it, the
//! bootstrap counts it and treats it as zero.
//!
//! An evaluation also says what specular manifold sampling did to compute it
//! ([`Evaluation::manifold`]); whoever evaluates (a chain, the bootstrap, a seed) adds those
//! counters into its own and takes them out of the evaluation it keeps, so a stored state never
//! holds them.

use glam::Vec2;
use pathspace::color::Rgb;
use pathspace::integrators::manifold::ManifoldCounters;
use pathspace::sampling::Sampler;

/// The value of one primary-sample state.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Evaluation {
    /// Scalar contribution (the chain's unnormalised density); must be finite and non-negative.
    pub f: f32,
    /// Contributions to raster positions.
    pub splats: Vec<(Vec2, Rgb)>,
    /// What specular manifold sampling did while evaluating the state (zero for a target without
    /// it); not part of the state, so never stored.
    #[serde(skip)]
    pub manifold: ManifoldCounters,
}

impl Evaluation {
    /// A state carrying no light.
    pub fn zero() -> Self {
        Self::default()
    }

    /// The manifold counters of this evaluation, taken out of it (left zero).
    #[inline]
    pub fn take_manifold(&mut self) -> ManifoldCounters {
        std::mem::take(&mut self.manifold)
    }

    /// True when `f` is finite and non-negative.
    #[inline]
    pub fn is_valid(&self) -> bool {
        self.f.is_finite() && self.f >= 0.0
    }
}

/// A function of the primary sample that chains can run on. Must be deterministic: the same
/// numbers read give the same evaluation (bootstrap states are rebuilt from their seeds).
pub trait Target: Sync {
    /// Evaluates the state whose numbers `sampler` returns.
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation;
}

impl<T: Target + ?Sized> Target for &T {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        (**self).evaluate(sampler)
    }
}

impl<T: Target + ?Sized> Target for Box<T> {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        (**self).evaluate(sampler)
    }
}
