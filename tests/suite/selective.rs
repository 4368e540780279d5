//! Selective Metropolisation (`--mlt-estimator selective`) plus the direct pass against the path
//! tracer, per pixel, on the diffuse box and the caustic box (tolerance from independent renders and
//! the reference's own variance); the same image at any thread count; and resume, time budgets and
//! shards refused before anything renders.

use crate::common::{assert_estimator_matches_pt, caustic_box, diffuse_box, glass_box, CornellExtras};
use crate::ALPHA;
use metropolis::render::{Budget, Session, SessionConfig, Shard};
use metropolis::{Estimator, MltSettings};
use pathspace::filters::{FilterDesc, TentDesc};
use pathspace::scene::Scene;
use std::time::Duration;

const DEPTH: u32 = 4;

/// Threshold 1 (a splat keeps in the base pass at most the pilot's luminance around it), so the
/// chains carry a large share of the light and are tested with the base pass.
fn settings(mpp: u64, seed: u64) -> MltSettings {
    MltSettings {
        mutations_per_pixel: mpp,
        seed,
        estimator: Estimator::Selective,
        selective_threshold: 1.0,
        chains: 200,
        ..MltSettings::default()
    }
}

/// Independent selective renders (each with its own pilot, base pass, chains and direct pass)
/// against a long path-traced reference in 2x2 blocks.
fn check_against_the_path_tracer(what: &str, scene: &Scene) {
    let inspect = |session: &Session<'_>| {
        assert!(session.bootstrap().is_some(), "the chains found no excess: the test has no power");
        assert_eq!(session.selective_base().expect("a selective render").sums.dropped(), 0);
    };
    assert_estimator_matches_pt(what, scene, (DEPTH, 500, ALPHA), |seed| settings(512, seed), inspect);
}

#[test]
fn selective_matches_the_path_tracer_on_the_diffuse_box() {
    check_against_the_path_tracer("selective vs pt, diffuse box", &diffuse_box(16, 16));
}

#[test]
fn selective_matches_the_path_tracer_on_the_caustic_box() {
    check_against_the_path_tracer("selective vs pt, caustic box", &caustic_box(16, 16));
}

/// Under a wide tent filter the partition is cut on the unfiltered splats and both parts are
/// filtered after: the image is still the path tracer's filtered image.
#[test]
fn selective_matches_the_path_tracer_under_a_tent_filter() {
    let mut scene = caustic_box(16, 16);
    scene.camera.filter = FilterDesc::Tent(TentDesc { radius: 1.5 }).build();
    check_against_the_path_tracer("selective vs pt, caustic box, tent 1.5", &scene);
}

#[test]
fn selective_is_the_same_at_one_and_two_threads_and_refuses_what_it_cannot_do() {
    let scene = glass_box(CornellExtras::default().light_half_size, 12, 12);
    let config = SessionConfig::new(settings(200, 5), DEPTH);
    let budget = Budget::Mutations(config.settings.total_mutations(144));
    let pool = |n: usize| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let straight = |n: usize| pool(n).install(|| Session::render(&scene, config, budget).unwrap().image());
    let one = straight(1);
    assert!(one == straight(2), "1 and 2 threads differ");
    let other = pool(2).install(|| {
        let c = SessionConfig::new(settings(200, 6), DEPTH);
        Session::render(&scene, c, budget).unwrap().image()
    });
    assert!(one != other, "another seed must give another image");
    // A time budget and a resume are refused at start, a shard at the session's creation.
    let mut s = Session::new(&scene, config).unwrap();
    let e = s.start(Budget::Time(Duration::from_secs(1)), None).unwrap_err().to_string();
    assert!(e.contains("selective") && e.contains("--time"), "{e}");
    let sharded = SessionConfig { shard: Some(Shard { index: 0, count: 2 }), ..config };
    let e = Session::new(&scene, sharded).unwrap_err().to_string();
    assert!(e.contains("selective") && e.contains("shards"), "{e}");
    let chains = SessionConfig::new(MltSettings { estimator: Estimator::Chains, ..config.settings }, DEPTH);
    let state = Session::render(&scene, chains, budget).unwrap().state().unwrap();
    let e = Session::new(&scene, config).unwrap().start(budget, Some(&state)).unwrap_err().to_string();
    assert!(e.contains("selective") && e.contains("--resume"), "{e}");
}
