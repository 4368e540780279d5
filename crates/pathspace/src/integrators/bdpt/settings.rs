//! Settings of bidirectional path tracing.

use serde::Deserialize;

/// Bidirectional path tracing settings. Not read from a scene file: `max_depth` is copied by the
/// caller from the scene's `render:` block (or the command line).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BdptSettings {
    /// Largest number of scattering events on a path (1 = direct light only). Default 16.
    pub max_depth: u32,
}

impl Default for BdptSettings {
    fn default() -> Self {
        Self { max_depth: 16 }
    }
}
