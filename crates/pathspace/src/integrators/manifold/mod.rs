//! Specular manifold sampling (Zeltner, Georgiev and Jakob 2020; its single-solution ancestor is
//! manifold next-event estimation, Hanika et al. 2015): next-event estimation through chains of one
//! or two specular vertices (mirrors, smooth glass) to a light, for the caustics no other strategy of
//! the path tracer can connect: a small light seen through glass or water, a point light's caustic.
//!
//! At a diffuse or rough vertex x, for each chain length k = 1 .. `max_chain`: pick a light point y
//! (area, point or spot light, in proportion to power, as next-event estimation does), seed a chain by
//! tracing from x towards a point drawn uniformly on the casters ([`casters`]: every non-emitting
//! `Mirror` or `Glass` shape) with a random event at each vertex ([`seed`]), move it onto the specular
//! manifold with Newton's method on the half-vector constraint ([`constraint`], [`solver`]), check it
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
//! `render:` block (default on; the command line's `--no-manifold` turns it off as well):
//!
//! ```ron render
//! (max_depth: 8, manifold: false)
//! ```

mod bernoulli;
pub mod casters;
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
