//! The manifold counters of a Metropolis render ([`Session::manifold_counters`]) at a tiny budget:
//! non-zero where manifold sampling runs (the class's chains on `point-caustic`, the direct pass on
//! `pool`), zero in the part that leaves the class to the other, and the same at one and two
//! threads. (Resume and shards: `session.rs`.)

use crate::render::{manifold, Budget, Session, SessionConfig};
use crate::{Estimator, ManifoldPass, MltSettings};
use pathspace::integrators::manifold::ManifoldCounters;
use pathspace::scene::Scene;

fn scene(name: &str) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../scenes/{name}.ron"));
    let mut s = pathspace::scene::load_scene(&path).expect("the scene loads");
    (s.camera.width, s.camera.height) = (8, 8);
    s
}

fn config(pass: ManifoldPass, estimator: Estimator) -> SessionConfig {
    let settings = MltSettings {
        mutations_per_pixel: 8,
        chains: 16,
        bootstrap: 400,
        seed: 11,
        manifold_pass: pass,
        estimator,
        ..MltSettings::default()
    };
    SessionConfig { manifold: manifold::settings(true), ..SessionConfig::new(settings, 6) }
}

/// The render at `threads` threads: its counters, its chains' (or seeds') part and its direct
/// pass's part.
fn counted(scene: &Scene, config: SessionConfig, threads: usize) -> [ManifoldCounters; 3] {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let total = config.settings.total_mutations(64);
        let s = Session::render(scene, config, Budget::Mutations(total)).unwrap();
        let chains = match s.erpt_state() {
            Some(e) => e.stats.manifold,
            None => s.chains_result().total_stats().manifold,
        };
        [s.manifold_counters(), chains, s.direct().manifold_counters()]
    })
}

fn check(name: &str, pass: ManifoldPass, estimator: Estimator) -> [ManifoldCounters; 3] {
    let scene = scene(name);
    let one = counted(&scene, config(pass, estimator), 1);
    assert_eq!(one, counted(&scene, config(pass, estimator), 2), "{name}: 1 and 2 threads count differently");
    let [all, chains, direct] = one;
    assert!(all.estimates > 0 && all.solves > 0 && all.newton_iterations > 0, "{name}: {all:?}");
    assert!(all.solutions > 0 && all.trials > 0, "{name}: {all:?}");
    assert!(all.estimates >= chains.estimates + direct.estimates);
    one
}

#[test]
fn the_class_chains_count_their_estimates_on_point_caustic() {
    let [_, chains, direct] = check("point-caustic", ManifoldPass::Chains, Estimator::Chains);
    assert!(chains.estimates > 0, "the class's chains ran estimates: {chains:?}");
    assert_eq!(direct, ManifoldCounters::default(), "the direct pass leaves the class to the chains");
    let [_, seeds, _] = check("point-caustic", ManifoldPass::Chains, Estimator::Erpt);
    assert!(seeds.estimates > 0, "energy redistribution's seeds and steps ran estimates: {seeds:?}");
    let [all, chains, _] = check("point-caustic", ManifoldPass::Chains, Estimator::Selective);
    assert!(all.estimates > chains.estimates, "the selective pilot and base pass ran estimates: {all:?}");
}

#[test]
fn the_direct_pass_counts_its_estimates_on_pool() {
    let [_, chains, direct] = check("pool", ManifoldPass::Direct, Estimator::Chains);
    assert!(direct.estimates > 0, "the direct pass ran estimates: {direct:?}");
    assert_eq!(chains, ManifoldCounters::default(), "the chains leave the class to the direct pass");
}
