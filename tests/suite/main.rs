//! The cross-crate statistical suite: integrators against analytic answers and against each other.
//!
//! Every tolerance is derived from the measured variance (chi-square over pixels at a stated
//! significance), so a test fails when the estimator is biased, not when it is merely noisy.

mod bdpt;
mod combined;
mod common;
mod degenerate;
mod determinism;
mod direct_light;
mod environment;
mod erpt;
mod extreme_ior;
mod extreme_metropolis;
mod extreme_roughness;
mod extreme_scale;
mod extremes;
mod filters;
mod finite;
mod furnace;
mod glass_invisible;
mod hostile_mesh;
mod manifold;
mod manifold_auto;
mod manifold_bdpt;
mod manifold_mlt;
mod materials;
mod mis;
mod mlt;
mod planted_nan;
mod point_caustic;
mod scale;
mod scene_fuzz;
mod seam;
mod selective;
mod selective_bdpt;
mod shading_normals;
mod textures;
mod tiny_light;

/// Significance level of each statistical assertion.
pub const ALPHA: f64 = 1e-4;
