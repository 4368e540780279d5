//! Specular manifold sampling (Zeltner, Georgiev and Jakob 2020; its single-solution ancestor is
//! manifold next-event estimation, Hanika et al. 2015): next-event estimation through chains of one
//! or two specular vertices (mirrors, smooth glass) to a light, for the caustics no other strategy of
//! the path tracer can connect: a small light seen through glass or water, a point light's caustic.
//!
//! At a diffuse or rough vertex x, for each chain length k = 1 .. `max_chain`: pick a light point y
//! (area, point or spot light, in proportion to power, as next-event estimation does), seed a chain
//! ([`seed`]: a mixture of the caster crossings of the straight segment from x to y, of tracing
//! from x towards a point drawn uniformly on the casters ([`casters`]: every non-emitting `Mirror`
//! or `Glass` shape), reflecting or refracting at glass by Fresnel, and, for two vertices, of a
//! first vertex found that way followed by the crossings of the segment from it to y), move it onto the
//! specular manifold with Newton's method ([`solver`]; constraints and derivatives in
//! [`constraint`]; steps on meshes walk over shared edges, [`walk`]), check it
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
//! `render:` block, a [`ManifoldMode`]: `Auto` (the default), `On` or `Off` (`true` and `false`
//! read as On and Off; the command line's `--manifold` and `--no-manifold` override it):
//!
//! ```ron render
//! (max_depth: 8, manifold: Auto)
//! ```
//!
//! Which light's caustics manifold sampling renders is one question, [`ManifoldSettings::covers`]
//! (the light has a position, and under Auto it is one [`auto`] takes: point and spot lights, small
//! area lights), asked by the path tracer, by BDPT's partition and by the estimate itself; the
//! settings for a scene come from [`ManifoldSettings::resolve`].
//!
//! Why Auto (measured on `water-tank` with its light made 400, 200, 100, 40 and 4 mm across at the
//! same power, 64x64, 128 samples per pixel on one thread, seeds 1 and 2, against a 1024-sample
//! reference by pt with manifold sampling; relative MSE times user seconds for pt with manifold
//! sampling, BDPT and pt, at light size over caster distance 0.40: 0.43, 0.14, 0.09; at 0.20: 0.41,
//! 0.44, 0.32; at 0.10: 0.22, 2.05, 1.12; at 0.04: 0.31, 15.4, 3.5; at 0.004 pt and BDPT miss 12-15%
//! of the light (luminance 0.85-0.88 of the reference), pt with manifold sampling gives 0.996-0.999.
//! `pool` (0.126; 128x128, 16 samples, against the Metropolis reference, now
//! `scenes/refs/pool-mlt.exr`; `scenes/refs/pool.exr` is now pt with manifold sampling): 0.36, 30,
//! 18. Hence Auto below 0.15 ([`auto::MAX_SIZE_RATIO`]).
//!
//! Known limit: the estimate is exact but, on a point light's caustic through a glass sphere,
//! extremely heavy-tailed per pixel. The estimator itself has no measured
//! bias: against closed-form integrals on a flat glass interface (Fresnel, the radiance scale of
//! refraction, the area density of the light) and a flat mirror (`analytic_tests.rs`), and against
//! light tracing on `point-caustic`, both at points off the fold and for the power landing in a
//! 3 cm disc holding the whole focused caustic, axial peak and fold ring included (1.479, se 0.054,
//! against 1.476, se 0.001: `caustic_tests.rs`). No Bernoulli estimate reached its cap in those
//! tests. But that caustic is smaller than a pixel and diverges at its fold (irradiance like
//! d^(-1/2)) and on its axis while the merging solutions' Newton basins shrink (so the Bernoulli
//! count, of mean 1/p, grows): over that disc one estimate's standard deviation is 23 times its mean,
//! more over a pixel, and the pixel mean is usually low and creeps up with the sample count: `point-caustic`'s shadow region measured
//! 0.26 at 64 and 0.32 at 512 samples per pixel (0.355, se 0.051, at another seed) against BDPT's
//! 0.497. With the light made a 0.8 x 0.8 square of the same power, the shadow measured 0.350 (se
//! 0.055) at 100 samples per pixel and 0.549 (se 0.18) at 800 against the plain path tracer's 0.519
//! (se 0.020). Away from folds it agrees with the plain path tracer and with BDPT per block
//! (`tests/suite/manifold.rs`).
//!
#[cfg(test)]
mod analytic_tests;
pub mod auto;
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
pub mod walk;
#[cfg(test)]
mod water_tests;

pub use bernoulli::{distinct, trials_until, KeyedStream};
pub use casters::{CasterKind, Casters};
pub use counters::ManifoldCounters;
pub use estimate::{keyed_numbers, next_event, next_event_with, Trials};
pub use partition::Partition;
pub use settings::{ManifoldMode, ManifoldSettings, Reciprocal};
