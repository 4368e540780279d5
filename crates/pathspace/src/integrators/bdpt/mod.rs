//! Bidirectional path tracing: a camera subpath and a light subpath, joined by every connection
//! strategy (s light vertices, t camera vertices), weighted by multiple importance sampling.
//!
//! s = 0 is the camera path finding an emitter, s = 1 next-event estimation, t = 1 light tracing
//! (splatted to the pixel the light vertex projects to: the strategy that renders a point light's
//! caustic through glass), and s, t >= 2 a connection with a visibility ray. Weights use the balance
//! heuristic (see [`mis`]). Subpaths are not ended by Russian roulette: they run to `max_depth`, so the
//! stored densities are exactly the densities of the walk.
//!
//! Settings ([`BdptSettings`]) are not part of the scene format: their one field, the path length,
//! comes from the scene's `render:` block (the command line's `--max-depth` overrides it):
//!
//! ```ron render
//! (max_depth: 16)
//! ```
//!
//! Besides the pixel estimator, this module is the evaluation seam of the Metropolis chains
//! ([`evaluate_full`], [`evaluate_strategy`]): a path evaluated from whatever numbers a sampler gives;
//! and [`Bdpt::estimate_cut`] is the pixel sample with a hook on every strategy's value ([`Cut`]),
//! which selective Metropolisation's BDPT base pass splits between itself and the chains.

mod connect;
mod contribution;
mod cut;
mod manifold;
pub mod mis;
mod settings;
mod strategies;
mod vertex;
mod walk;
mod worker;

pub use connect::{connect, Connection};
pub use contribution::{strategy_count, PathContribution, StrategyRecord};
pub use cut::{Cut, StrategyValue};
pub use manifold::{ManifoldBdpt, ManifoldClass};
pub use mis::mis_weight;
pub use settings::BdptSettings;
pub use strategies::{render_strategy_images, strategy_list, StrategyImages};
pub use vertex::{Vertex, VertexKind};
pub use walk::{camera_subpath, light_subpath, random_walk};
pub use worker::{
    evaluate_full, evaluate_full_from, evaluate_full_outside, evaluate_strategy, evaluate_strategy_outside, Bdpt,
};
