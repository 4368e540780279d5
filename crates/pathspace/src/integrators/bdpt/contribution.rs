//! What a bidirectional sample reports: one strategy's record for the debug images, a path's
//! contribution to the chains, and the number of strategies of a depth.

use crate::color::{luminance, Rgb};
use crate::integrators::RayStats;
use glam::Vec2;

/// One strategy's result on one sample, for the per-strategy debug images. With manifold sampling
/// ([`ManifoldBdpt`](super::ManifoldBdpt)), s = t = 0 (no strategy of BDPT's) carries the manifold
/// estimate, of weight 1.
#[derive(Clone, Copy, Debug)]
pub struct StrategyRecord {
    /// Light vertices.
    pub s: usize,
    /// Camera vertices.
    pub t: usize,
    /// Where it lands.
    pub raster: Vec2,
    /// Unweighted contribution.
    pub l: Rgb,
    /// MIS weight.
    pub weight: f32,
}

/// The value of a path evaluated from a sample stream: where its light lands and the scalar that a
/// Metropolis chain targets.
#[derive(Clone, Debug, Default)]
pub struct PathContribution {
    /// Contributions to raster positions.
    pub splats: Vec<(Vec2, Rgb)>,
    /// Luminance of the sum of the splats.
    pub contribution: f32,
    /// Rays traced.
    pub rays: RayStats,
}

impl PathContribution {
    pub(super) fn finish(mut self) -> Self {
        let sum = self.splats.iter().fold(Rgb::ZERO, |a, (_, v)| a + *v);
        self.contribution = luminance(sum);
        self
    }
}

/// Number of strategies (s, t) with t >= 1 for paths of `depth` scattering events.
pub fn strategy_count(depth: u32) -> u32 {
    if depth == 0 {
        1
    } else {
        depth + 2
    }
}
