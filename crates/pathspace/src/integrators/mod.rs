//! Integrators: estimators of the light reaching each pixel, and the orchestrator that runs them over
//! the image on threads.
//!
//! A worker ([`PixelEstimator`]) computes one sample of one pixel from a sampler and never touches
//! threads; [`render_pass`] runs a worker over tiles in parallel and merges their results in a fixed
//! order, so the image is the same bit for bit at any thread count; [`render_passes`] runs pass after
//! pass to a sample count or a time budget, stoppable and resumable.

pub mod bdpt;
pub mod manifold;
mod orchestrator;
mod pass_sums;
mod passes;
mod path_class;
pub mod pt;
mod shading;

pub use orchestrator::{render_pass, run_bands, Progress, BAND_HEIGHT};
pub use pass_sums::{PassSums, WORDS};
pub use passes::{
    pass_size, render_passes, shard_range, PassBudget, PassOutcome, PassPlan, PassSize, PassState, ResumeError,
};
pub use path_class::{has_specular_prefix, is_specular, PathClass};
pub use shading::{Scatter, ShadingPoint};

use crate::color::Rgb;
use crate::sampling::Sampler;
use crate::scene::Scene;
use glam::Vec2;

/// Rays traced, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayStats {
    /// Closest-hit rays (camera rays and bounces).
    pub extension: u64,
    /// Any-hit visibility rays.
    pub shadow: u64,
    /// What specular manifold sampling did.
    pub manifold: manifold::ManifoldCounters,
}

impl std::ops::AddAssign for RayStats {
    fn add_assign(&mut self, o: Self) {
        self.extension += o.extension;
        self.shadow += o.shadow;
        self.manifold += o.manifold;
    }
}

/// What one sample produces.
#[derive(Clone, Debug, Default)]
pub struct SampleOutput {
    /// Value for the pixel the sample belongs to.
    pub value: Rgb,
    /// Contributions to arbitrary raster positions (light tracing).
    pub splats: Vec<(Vec2, Rgb)>,
    /// Rays traced.
    pub rays: RayStats,
}

/// One Monte Carlo estimator of pixel values; the unit of work of the orchestrator.
pub trait PixelEstimator: Sync {
    /// Adds one sample of pixel (x, y) to `out`, drawing every random number from `sampler`.
    fn estimate(&self, scene: &Scene, x: u32, y: u32, sampler: &mut dyn Sampler, out: &mut SampleOutput);
}

/// Power heuristic (beta = 2) weight of a strategy with density `a` against one with density `b`.
#[inline]
pub fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2.is_infinite() {
        return 1.0;
    }
    if a2 + b2 > 0.0 {
        a2 / (a2 + b2)
    } else {
        0.0
    }
}
