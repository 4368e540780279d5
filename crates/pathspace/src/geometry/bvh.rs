//! The acceleration structure over the scene's primitives.
//!
//! Interim implementation: a linear scan, correct at any scale; replaced by an obvhs BVH.

use super::{Primitive, Ray};
use std::time::Duration;

/// Build statistics.
#[derive(Clone, Copy, Debug, Default)]
pub struct BvhStats {
    /// Wall-clock build time.
    pub build_time: Duration,
    /// Number of primitives.
    pub primitives: usize,
    /// Number of nodes.
    pub nodes: usize,
}

/// Acceleration structure.
#[derive(Debug)]
pub struct Bvh {
    stats: BvhStats,
}

impl Bvh {
    /// Builds over `prims`.
    pub fn build(prims: &[Primitive]) -> Self {
        Self { stats: BvhStats { primitives: prims.len(), ..Default::default() } }
    }

    /// Build statistics.
    pub fn stats(&self) -> BvhStats {
        self.stats
    }

    /// Closest primitive hit in (0, t_max): (primitive index, t).
    pub fn closest(&self, ray: &Ray, prims: &[Primitive]) -> Option<(u32, f32)> {
        let mut best: Option<(u32, f32)> = None;
        let mut r = *ray;
        for (i, p) in prims.iter().enumerate() {
            let t = p.intersect_t(&r);
            if t < r.t_max {
                r.t_max = t;
                best = Some((i as u32, t));
            }
        }
        best
    }

    /// True when any primitive is hit in (0, t_max).
    pub fn any(&self, ray: &Ray, prims: &[Primitive]) -> bool {
        prims.iter().any(|p| p.intersect_t(ray) < ray.t_max)
    }
}
