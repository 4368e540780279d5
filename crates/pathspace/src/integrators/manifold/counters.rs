//! What specular manifold sampling did, counted per sample and summed over a render: Newton solves
//! and their steps, solutions found, failures and rejections, and the Bernoulli trials spent on the
//! reciprocal probabilities.
//!
//! They are plain sums, so per-worker counters added in any order give the same totals at any
//! thread count, and serde data, so a render's checkpoint and its shard records carry them (a
//! record written before they were recorded reads as zero counters).

use serde::{Deserialize, Serialize};

/// Counters of the manifold next-event estimates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ManifoldCounters {
    /// Manifold next-event estimates started (one per chain length per shading point).
    pub estimates: u64,
    /// Estimates whose light was not one manifold sampling covers (a light at infinity, or an area
    /// light Auto leaves to the integrator's strategies): zero at the cost of the light choice.
    pub other_light: u64,
    /// Newton solves run (first solves and trials).
    pub solves: u64,
    /// Newton steps taken over all solves.
    pub newton_iterations: u64,
    /// Solves that did not reach the tolerance.
    pub failed: u64,
    /// Of the failed solves: those that ran out of iterations.
    pub failed_iterations: u64,
    /// Of the failed solves: those given up early, their residual growing or the chain on the wrong
    /// side of a surface.
    pub failed_diverged: u64,
    /// Of the failed solves: those whose steps kept leaving the caster.
    pub failed_step: u64,
    /// Of the failed solves: those that met total internal reflection or a singular Jacobian.
    pub failed_undefined: u64,
    /// Seeds that gave no chain (the trace left the casters or was totally reflected).
    pub no_seed: u64,
    /// Converged solves that were not the physical event they claimed (wrong side, shading-normal
    /// disagreement).
    pub rejected: u64,
    /// Estimates whose first solve gave a physical solution.
    pub solutions: u64,
    /// Solutions that carried no light (blocked, facing away from the light, or outside the BSDF).
    pub blocked: u64,
    /// Bernoulli trials spent estimating reciprocal probabilities.
    pub trials: u64,
    /// Estimates whose trials reached the cap (each one a small downward bias).
    pub capped: u64,
    /// Estimates dropped because their value was not finite.
    pub nonfinite: u64,
}

impl std::ops::AddAssign for ManifoldCounters {
    fn add_assign(&mut self, o: Self) {
        self.estimates += o.estimates;
        self.other_light += o.other_light;
        self.solves += o.solves;
        self.newton_iterations += o.newton_iterations;
        self.failed += o.failed;
        self.failed_iterations += o.failed_iterations;
        self.failed_step += o.failed_step;
        self.failed_diverged += o.failed_diverged;
        self.failed_undefined += o.failed_undefined;
        self.no_seed += o.no_seed;
        self.rejected += o.rejected;
        self.solutions += o.solutions;
        self.blocked += o.blocked;
        self.trials += o.trials;
        self.capped += o.capped;
        self.nonfinite += o.nonfinite;
    }
}

impl ManifoldCounters {
    /// The counts added since `before` (an earlier copy of these counters).
    pub fn since(&self, before: &ManifoldCounters) -> ManifoldCounters {
        ManifoldCounters {
            estimates: self.estimates - before.estimates,
            other_light: self.other_light - before.other_light,
            solves: self.solves - before.solves,
            newton_iterations: self.newton_iterations - before.newton_iterations,
            failed: self.failed - before.failed,
            failed_iterations: self.failed_iterations - before.failed_iterations,
            failed_diverged: self.failed_diverged - before.failed_diverged,
            failed_step: self.failed_step - before.failed_step,
            failed_undefined: self.failed_undefined - before.failed_undefined,
            no_seed: self.no_seed - before.no_seed,
            rejected: self.rejected - before.rejected,
            solutions: self.solutions - before.solutions,
            blocked: self.blocked - before.blocked,
            trials: self.trials - before.trials,
            capped: self.capped - before.capped,
            nonfinite: self.nonfinite - before.nonfinite,
        }
    }

    /// Mean Bernoulli trials per solution that carried light (0 when none did).
    pub fn trials_per_solution(&self) -> f64 {
        let lit = self.solutions.saturating_sub(self.blocked);
        if lit == 0 {
            0.0
        } else {
            self.trials as f64 / lit as f64
        }
    }

    /// Mean Newton steps per solve (0 when none ran).
    pub fn iterations_per_solve(&self) -> f64 {
        if self.solves == 0 {
            0.0
        } else {
            self.newton_iterations as f64 / self.solves as f64
        }
    }
}
