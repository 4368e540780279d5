//! The Metropolis render: pathspace's evaluators as [targets], and the [`Session`] that
//! runs one render (or one shard of it) from the bootstrap to the calibrated image.
//!
//! - [`targets`]: the evaluators the chains explore ([`MltTarget`], [`render_targets`]);
//! - [`manifold`]: the paths specular manifold sampling renders, left out of the chains and
//!   rendered per pixel by the direct pass;
//! - [`config`]: what a session is built from ([`SessionConfig`], [`Shard`]), its chain groups and
//!   its memory estimate;
//! - [`schedule`]: the rounds ([`Budget`], [`Plan`], [`rounds_for`]), a function of the total alone;
//! - [`session`]: the bootstrap, the chain groups, the rounds and the direct pass ([`Session`],
//!   [`Observer`]); [`outputs`](Session::image): what it has made;
//! - [`diagnostics`]: R-hat and the error image over the groups;
//! - [`state`]: the resumable state ([`SessionState`]), serde data;
//! - [`calibrate`](mod@calibrate): exact sums, b, mutations and the direct pass into the image, the one place the
//!   calibration is applied (renders, merged shards, benchmarks and tests alike).
//!
//! A calibrated image of a small scene:
//!
//! ```
//! use metropolis::render::{Budget, Session, SessionConfig};
//! use metropolis::MltSettings;
//!
//! let scene = pathspace::scene::load_scene_str(
//!     r#"Scene(
//!         camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), resolution: (8, 6)),
//!         materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)) },
//!         shapes: [
//!             Rect(transform: [RotateX(-90)], material: "white"),
//!             Rect(transform: [Translate((0, 1, -1))], material: "white"),
//!             Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 1.9, 0))], material: "white",
//!                  emission: (10, 10, 10)),
//!         ],
//!     )"#,
//!     std::path::Path::new("."),
//!     "example",
//! )?;
//! let settings = MltSettings { chains: 16, bootstrap: 2000, seed: 1, ..MltSettings::default() };
//! let session = Session::render(&scene, SessionConfig::new(settings, 5), Budget::Mutations(8 * 6 * 4))?;
//! let image = session.image();
//! assert!(session.bootstrap().is_some_and(|b| b.b.mean > 0.0));
//! assert!(image.len() == 48 && image.iter().all(|p| p.is_finite()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod calibrate;
pub mod config;
pub mod diagnostics;
mod erpt_run;
pub mod manifold;
mod outputs;
pub mod schedule;
pub mod selective;
pub mod selective_bdpt;
mod selective_run;
pub mod session;
pub mod state;
pub mod targets;

pub use calibrate::{calibrate, calibrate_erpt};
pub use config::{
    bytes_per_pixel, chain_bytes, MemoryEstimate, SessionConfig, Shard, GROUPS, LAYER_BYTES_PER_PIXEL,
    MLT_BYTES_PER_PIXEL,
};
pub use diagnostics::Diagnostics;
pub use schedule::{rounds_for, Budget, Plan, Schedule};
pub use session::{Observer, Session, Unobserved};
pub use state::{GroupState, SessionState};
pub use targets::{render_targets, render_targets_outside, MltTarget, RenderTarget};
