//! The hook of a cut pixel sample ([`Bdpt::estimate_cut`](super::Bdpt::estimate_cut)): a caller
//! that splits each strategy's contribution between two estimators (selective Metropolisation's
//! base pass keeps part of it and leaves the rest to Markov chains) sees every strategy's
//! MIS-weighted value where it lands and returns the part the sample keeps. The sample draws its
//! subpaths and evaluates its strategies exactly as the whole pixel sample does; without a cut
//! nothing of the pixel estimator changes.

use crate::color::Rgb;
use crate::integrators::manifold::ManifoldSettings;
use crate::integrators::PathClass;
use glam::Vec2;

/// One strategy's MIS-weighted contribution in a pixel sample, as the sample would add it to the
/// image: `value` is the connection's contribution times its MIS weight, `raster` the film point it
/// lands on (the light-tracing position for t = 1, the camera sample's raster position otherwise,
/// before the pixel filter's weight).
#[derive(Clone, Copy, Debug)]
pub struct StrategyValue {
    /// Light vertices.
    pub s: usize,
    /// Camera vertices.
    pub t: usize,
    /// Where it lands.
    pub raster: Vec2,
    /// MIS-weighted contribution.
    pub value: Rgb,
}

/// A pixel sample restricted to some paths and cut
/// ([`Bdpt::estimate_cut`](super::Bdpt::estimate_cut)): only strategies forming paths of at least
/// `min_depth` scattering events, of class `paths` and outside the manifold class of `manifold`
/// count (the class is left out, not estimated), and each adds `keep` of its [`StrategyValue`]
/// instead of the value itself.
#[derive(Clone, Copy)]
pub struct Cut<'a> {
    /// Shortest path counted.
    pub min_depth: u32,
    /// Class of paths counted.
    pub paths: PathClass,
    /// Manifold class left out (off: none).
    pub manifold: ManifoldSettings,
    /// The part of each strategy's value the sample keeps.
    pub keep: &'a (dyn Fn(StrategyValue) -> Rgb + Sync),
}
