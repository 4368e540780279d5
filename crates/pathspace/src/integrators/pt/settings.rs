//! Settings of the path tracer.

use crate::integrators::manifold::ManifoldSettings;
use crate::integrators::PathClass;
use serde::Deserialize;

/// Path tracer settings. Not read from a scene file: only `max_depth` has a scene-file counterpart,
/// the `render:` block's `max_depth`, which the caller copies here.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PtSettings {
    /// Largest number of scattering events on a path (1 = direct light only). Default 16.
    pub max_depth: u32,
    /// Number of bounces before Russian roulette may end a path. Default 3.
    pub rr_depth: u32,
    /// Paths with fewer scattering events than this contribute nothing. Default 0. With
    /// `min_depth = max_depth = d` the image holds the light of depth d alone, which the tests compare
    /// with single bidirectional strategies.
    pub min_depth: u32,
    /// Which paths are counted (see [`PathClass`]). Default all.
    pub paths: PathClass,
    /// Specular manifold sampling at non-specular vertices (see
    /// [`manifold`](crate::integrators::manifold)). Default off here; the `caustic` binary turns it
    /// on.
    pub manifold: ManifoldSettings,
}

impl Default for PtSettings {
    fn default() -> Self {
        Self { max_depth: 16, rr_depth: 3, min_depth: 0, paths: PathClass::All, manifold: ManifoldSettings::default() }
    }
}
