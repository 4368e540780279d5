//! Unidirectional path tracing: the unbiased baseline every other integrator is measured against.
//!
//! At each surface the path samples a light (next-event estimation) and the BSDF, and weights the two
//! ways of finding the same light by the power heuristic. Delta BSDFs (mirror, glass) and delta lights
//! (point, spot) take part without MIS. Russian roulette starts after `rr_depth` bounces.
//!
//! Settings (all optional):
//!
//! ```ron
//! (max_depth: 16, rr_depth: 3)
//! ```

mod settings;
mod worker;

pub use settings::PtSettings;
pub use worker::{evaluate, PathTracer};
