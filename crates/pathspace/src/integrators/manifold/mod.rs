//! Specular manifold sampling (Zeltner, Georgiev and Jakob 2020; its single-solution ancestor is
//! manifold next-event estimation, Hanika et al. 2015): next-event estimation through chains of one
//! or two specular vertices (mirrors, smooth glass) to a light, for the caustics no other strategy of
//! the path tracer can connect: a small light seen through glass or water, a point light's caustic.
//!
//! At a diffuse or rough vertex x, for each chain length k = 1 .. `max_chain`: pick a light point y
//! (area, point or spot light, in proportion to power, as next-event estimation does), seed a chain by
//! tracing from x towards a point drawn uniformly on the casters ([`casters`]: every non-emitting
//! `Mirror` or `Glass` shape) with a random event at each vertex ([`seed`]), move it onto the specular
//! manifold with Newton's method ([`solver`]; constraints and derivatives in [`constraint`]), check it
//! by tracing every segment, and weight it by the generalized geometry term |dω/dA_y| (the solid
//! angle at x per unit area of y, which for a flat mirror is the ordinary geometry term of the
//! mirrored light). The solution's reciprocal probability is estimated without bias by Bernoulli
//! trials ([`bernoulli`]), or, as an option, by a fixed number of seeds ([`Reciprocal::Fixed`],
//! biased low).
//!
//! The path tracer then drops the paths it would find itself that this estimate covers (a
//! non-specular vertex, then k caster vertices, then the light), so every path is counted once.
//!
//! Settings ([`ManifoldSettings`]) are not part of the scene format except the switch in the
//! `render:` block (default off; the command line's `--manifold` and `--no-manifold` override it):
//!
//! ```ron render
//! (max_depth: 8, manifold: true)
//! ```
//!
//! Known limit (why it is off by default): near the fold of a caustic (on `point-caustic`, the ring
//! where the glass sphere's marginal rays cross) the solutions' Newton basins shrink while their
//! geometry terms diverge, so the estimate is extremely heavy-tailed: with `point-caustic`'s light
//! made a 0.8 x 0.8 square of the same power, the sphere's shadow measured 0.350 (se 0.055) at 100
//! samples per pixel and 0.549 (se 0.18) at 800 against the plain path tracer's 0.519 (se 0.020).
//! Away from the fold it agrees with light tracing (`caustic_tests.rs`) and, on the test scenes of
//! `tests/suite/manifold.rs`, with BDPT per block.
//!
mod bernoulli;
pub mod casters;
#[cfg(test)]
mod caustic_tests;
pub mod constraint;
mod counters;
mod estimate;
mod partition;
pub mod seed;
mod settings;
pub mod solver;
#[cfg(test)]
mod tests;

pub use bernoulli::{distinct, trials_until};
pub use casters::{CasterKind, Casters};
pub use counters::ManifoldCounters;
pub use estimate::next_event;
pub use partition::Partition;
pub use settings::{ManifoldSettings, Reciprocal};
