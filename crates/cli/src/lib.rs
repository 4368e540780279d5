//! The `caustic` command line as a library: each subcommand's arguments and driver, so the binary
//! (`main.rs`) stays a thin dispatcher and tests can call the paths the commands take (for example
//! [`bench::mlt_for`], the Metropolis render `caustic bench` and `caustic trade` measure).

pub mod bench;
pub mod checkpoint;
pub mod compare;
pub mod import;
pub mod inputs;
pub mod integrator;
pub mod interrupt;
pub mod limits;
pub mod merge;
pub mod message;
pub mod mlt;
pub mod pipe;
pub mod precision;
pub mod render;
pub mod strategies;
