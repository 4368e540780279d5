//! `caustic`: render caustic-heavy scenes described in RON, compare images, and benchmark.

use caustic::{bench, compare, import, interrupt, merge, message, pipe, render};
use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Caustic renders scenes with light focused by glass and mirrors, and measures how fast each
/// integrator gets the image right.
#[derive(Debug, Parser)]
#[command(name = "caustic", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Render a scene to EXR (linear) and PNG (tone-mapped preview). Ctrl-C or SIGTERM writes the
    /// image of the work completed so far and exits with code 130.
    Render(render::RenderArgs),
    /// Compare two EXR images: relative MSE, RMSE and mean luminance. Pixels that are not finite
    /// (NaN, infinite) in either image are left out and counted, and the command then fails.
    Compare(compare::CompareArgs),
    /// Import a Mitsuba 0.6 or 3 XML scene as a RON scene, listing what could not be carried over
    /// (element, file:line, what was chosen instead); `--render -- <render arguments>` renders it too.
    Import(import::ImportArgs),
    /// Merge the shards of one render (`render --shard I/N`; files or folders) into its image.
    Merge(merge::MergeArgs),
    /// Measure BVH build and traversal, and integrator throughput.
    Bench(bench::BenchArgs),
    /// Speed versus accuracy: references, and error against time for PT, BDPT and MLT.
    Trade(bench::trade::TradeArgs),
}

fn main() -> ExitCode {
    pipe::install();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(a) => match render::run(&a) {
            Ok(render::Outcome::Interrupted) => return ExitCode::from(interrupt::EXIT_INTERRUPTED),
            Ok(render::Outcome::Complete) => Ok(()),
            Err(e) => Err(e),
        },
        Command::Compare(a) => compare::run(&a),
        Command::Import(a) => import::run(&a),
        Command::Merge(a) => merge::run(&a),
        Command::Bench(a) => bench::run(&a),
        Command::Trade(a) => bench::trade::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", message::one_line(&e));
            ExitCode::FAILURE
        }
    }
}
