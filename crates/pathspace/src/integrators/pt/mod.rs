//! Unidirectional path tracing: the unbiased baseline every other integrator is measured against.
//!
//! At each surface the path samples a light (next-event estimation) and the BSDF, and weights the two
//! ways of finding the same light by the power heuristic. Delta BSDFs (mirror, glass) and delta lights
//! (point, spot) take part without MIS. Russian roulette starts after `rr_depth` bounces.
//!
//! Settings ([`PtSettings`]) are not part of the scene format. A scene file gives only the path
//! length, in its `render:` block (the command line's `--max-depth` overrides it); the other fields
//! keep their defaults unless code sets them (the Metropolis direct pass sets `paths`):
//!
//! ```ron render
//! (max_depth: 16)
//! ```

mod settings;
mod worker;

pub use settings::PtSettings;
pub use worker::{evaluate, PathTracer};
