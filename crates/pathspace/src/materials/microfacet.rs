//! GGX (Trowbridge–Reitz) microfacet distribution.

/// Isotropic GGX distribution with roughness parameter alpha.
#[derive(Clone, Copy, Debug)]
pub struct Ggx {
    /// Width parameter alpha (roughness squared is a common user mapping; Caustic takes alpha directly).
    pub alpha: f32,
}
