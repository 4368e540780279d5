//! What `caustic render` says about specular manifold sampling: before rendering, which lights it
//! covers (the scene's `render.manifold` resolved with the command line's override); after, its
//! counters (estimates, Newton solves and steps, solutions, failures by cause, rejections, Bernoulli
//! trials per solution).

use pathspace::integrators::manifold::{auto, ManifoldCounters, ManifoldMode, ManifoldSettings};
use pathspace::scene::Scene;

/// One line naming the mode and the lights manifold sampling covers, or None when the scene has
/// no caster (then nothing is spent on it and there is nothing to say).
pub fn coverage(scene: &Scene, mode: ManifoldMode, settings: &ManifoldSettings) -> Option<String> {
    if scene.casters.is_empty() {
        return None;
    }
    let covered: Vec<usize> = (0..scene.lights.len()).filter(|&i| settings.covers(scene, i)).collect();
    let ratios: Vec<String> = (0..scene.lights.len())
        .filter_map(|i| {
            let r = auto::size_ratio(&scene.lights[i], &scene.geometry, &scene.casters)?;
            Some(format!("{i}: {r:.3}"))
        })
        .collect();
    let ratios = if ratios.is_empty() {
        String::new()
    } else {
        format!(
            "; area lights' size over distance to the casters {} (Auto takes < {})",
            ratios.join(", "),
            auto::MAX_SIZE_RATIO
        )
    };
    Some(if covered.is_empty() {
        format!("manifold sampling ({mode}): off (no light it covers){ratios}")
    } else {
        let list: Vec<String> = covered.iter().map(|i| i.to_string()).collect();
        let (n, of) = (covered.len(), scene.lights.len());
        format!("manifold sampling ({mode}): on for {n} of {of} lights ({}){ratios}", list.join(", "))
    })
}

/// The counters' lines for the render summary (none when no estimate ran).
pub fn summary(m: &ManifoldCounters) -> Vec<String> {
    if m.estimates == 0 {
        return Vec::new();
    }
    vec![
        format!(
            "  manifold sampling: {} estimates ({} on lights it leaves to the other strategies), {} solves, {} Newton steps ({:.2} per solve), {} seeds without a chain",
            m.estimates,
            m.other_light,
            m.solves,
            m.newton_iterations,
            m.iterations_per_solve(),
            m.no_seed
        ),
        format!(
            "    {} solutions ({} carried no light), {:.2} Bernoulli trials per solution, {} estimates capped, {} non-finite dropped",
            m.solutions,
            m.blocked,
            m.trials_per_solution(),
            m.capped,
            m.nonfinite
        ),
        format!(
            "    {} failed solves ({} out of iterations, {} diverged, {} stepped off the caster, {} undefined: total internal reflection or a singular Jacobian), {} rejected (converged but not physical)",
            m.failed, m.failed_iterations, m.failed_diverged, m.failed_step, m.failed_undefined, m.rejected
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_names_every_counter_and_is_silent_without_estimates() {
        assert!(summary(&ManifoldCounters::default()).is_empty());
        let m = ManifoldCounters {
            estimates: 10,
            other_light: 1,
            solves: 20,
            newton_iterations: 50,
            failed: 7,
            failed_iterations: 1,
            failed_diverged: 2,
            failed_step: 3,
            failed_undefined: 1,
            no_seed: 4,
            rejected: 5,
            solutions: 6,
            blocked: 2,
            trials: 8,
            capped: 0,
            nonfinite: 0,
        };
        let text = summary(&m).join("\n");
        for needle in [
            "10 estimates",
            "1 on lights",
            "20 solves",
            "50 Newton steps (2.50 per solve)",
            "4 seeds",
            "6 solutions (2 carried no light)",
            "2.00 Bernoulli trials",
            "7 failed solves (1 out of iterations, 2 diverged, 3 stepped off the caster, 1 undefined",
            "5 rejected",
        ] {
            assert!(text.contains(needle), "{needle:?} missing from\n{text}");
        }
    }
}
