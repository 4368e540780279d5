//! Selective Metropolisation (`--mlt-estimator selective`) plus the direct pass against the path
//! tracer, per pixel, on the diffuse box and the caustic box (tolerance from independent renders and
//! the reference's own variance); the same image at any thread count; and resume, time budgets and
//! shards refused before anything renders.

use crate::common::{assert_blocks_agree, cornell, mlt_session, shared_batch_stats, CornellExtras};
use crate::ALPHA;
use glam::Mat4;
use metropolis::render::{Budget, Session, SessionConfig, Shard};
use metropolis::{Estimator, MltSettings, MltTarget};
use pathspace::color::Rgb;
use pathspace::filters::{FilterDesc, TentDesc};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Glass, Material};
use pathspace::scene::Scene;
use pathspace::stats::Running;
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
    let pt = PathTracer { settings: PtSettings { max_depth: DEPTH, ..PtSettings::default() } };
    let reference = shared_batch_stats(scene, &pt, 256, 40, 9);
    let mut shares = Running::default();
    let images: Vec<Vec<Rgb>> = (0..16u64)
        .map(|k| {
            let session = mlt_session(scene, MltTarget::Multiplexed, DEPTH, &settings(512, 500 + k), true);
            assert!(session.bootstrap().is_some(), "the chains found no excess: the test has no power");
            assert_eq!(session.selective_base().expect("a selective render").sums.dropped(), 0);
            let (all, chains) = (session.image(), session.chains_image());
            let lum = |im: &[Rgb]| im.iter().map(|c| c.y as f64).sum::<f64>();
            shares.push(lum(&chains) / lum(&all));
            all
        })
        .collect();
    eprintln!("{what}: the chains carry {:.3} of the image", shares.mean());
    assert_blocks_agree(what, &images, (scene.camera.width, scene.camera.height), &reference, ALPHA);
}

#[test]
fn selective_matches_the_path_tracer_on_the_diffuse_box() {
    let scene = cornell(Mat4::IDENTITY, CornellExtras::default(), 16, 16);
    check_against_the_path_tracer("selective vs pt, diffuse box", &scene);
}

#[test]
fn selective_matches_the_path_tracer_on_the_caustic_box() {
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    let scene = cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(glass), light_half_size: 0.4 }, 16, 16);
    check_against_the_path_tracer("selective vs pt, caustic box", &scene);
}

/// Under a wide tent filter the partition is cut on the unfiltered splats and both parts are
/// filtered after: the image is still the path tracer's filtered image.
#[test]
fn selective_matches_the_path_tracer_under_a_tent_filter() {
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    let mut scene = cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(glass), light_half_size: 0.4 }, 16, 16);
    scene.camera.filter = FilterDesc::Tent(TentDesc { radius: 1.5 }).build();
    check_against_the_path_tracer("selective vs pt, caustic box, tent 1.5", &scene);
}

#[test]
fn selective_is_the_same_at_one_and_two_threads_and_refuses_what_it_cannot_do() {
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    let scene = cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(glass), ..CornellExtras::default() }, 12, 12);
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
