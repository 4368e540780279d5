//! The render session on a tiny scene: a render stopped between rounds and resumed from its
//! (serialised) state, and a render split into shards and merged, give the image of one straight
//! render bit for bit; with manifold sampling on too (its class in the direct pass), where the image
//! is also the same at one and two threads. The manifold counters survive the resume (the resumed
//! render counts what the straight one does) and the shards' shares add up to the whole render's.

use crate::render::{calibrate, Budget, Observer, Session, SessionConfig, SessionState, Shard, Unobserved};
use crate::{MltSettings, TargetSums};
use pathspace::scene::Scene;

fn scene() -> Scene {
    let text = r#"Scene(
        camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), resolution: (8, 6)),
        materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)) },
        shapes: [
            Rect(transform: [RotateX(-90)], material: "white"),
            Rect(transform: [Translate((0, 1, -1))], material: "white"),
            Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 1.9, 0))], material: "white",
                 emission: (10, 10, 10)),
        ],
    )"#;
    pathspace::scene::load_scene_str(text, std::path::Path::new("."), "test").unwrap()
}

/// The box with a glass sphere casting a caustic on the floor: the manifold class is not empty.
fn caster_scene() -> Scene {
    let text = r#"Scene(
        camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), resolution: (8, 6)),
        materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)), "glass": Glass(ior: 1.5) },
        shapes: [
            Rect(transform: [RotateX(-90)], material: "white"),
            Rect(transform: [Translate((0, 1, -1))], material: "white"),
            Sphere(center: (0, 0.5, 0), radius: 0.4, material: "glass"),
            Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 1.9, 0))], material: "white",
                 emission: (10, 10, 10)),
        ],
    )"#;
    pathspace::scene::load_scene_str(text, std::path::Path::new("."), "test").unwrap()
}

fn manifold_config() -> SessionConfig {
    SessionConfig { manifold: crate::render::manifold::settings(true), ..config() }
}

fn config() -> SessionConfig {
    SessionConfig::new(MltSettings { chains: 24, bootstrap: 2000, seed: 3, ..MltSettings::default() }, 5)
}

const TOTAL: u64 = 8 * 6 * 16;

/// Stops after `rounds` rounds.
struct StopAfter(u64);

impl Observer for StopAfter {
    type Error = std::convert::Infallible;

    fn stop(&mut self) -> bool {
        self.0 == 0 || {
            self.0 -= 1;
            false
        }
    }
}

#[test]
fn a_stopped_and_resumed_session_gives_the_straight_image() {
    resumed_of(&scene(), config());
}

#[test]
fn with_manifold_sampling_the_session_resumes_merges_and_ignores_the_thread_count() {
    let scene = caster_scene();
    let pool = |n: usize| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let image = |n: usize| {
        pool(n).install(|| Session::render(&scene, manifold_config(), Budget::Mutations(TOTAL)).unwrap().image())
    };
    let one = image(1);
    assert!(one == image(2), "1 and 2 threads differ");
    // The class is in the direct pass and out of the chains: switching it on changes both.
    let plain = Session::render(&scene, config(), Budget::Mutations(TOTAL)).unwrap();
    let with = Session::render(&scene, manifold_config(), Budget::Mutations(TOTAL)).unwrap();
    let b = |s: &Session| s.bootstrap().unwrap().b.mean;
    assert!(plain.direct().sums() != with.direct().sums(), "the direct pass renders the class");
    assert!(b(&with) < b(&plain), "the chains leave the class out: {} vs {}", b(&with), b(&plain));
    resumed_of(&scene, manifold_config());
    merged_shards_on(&scene, manifold_config());
}

#[test]
fn with_the_manifold_class_in_chains_the_session_resumes_merges_and_ignores_the_thread_count() {
    let scene = caster_scene();
    let chains = || {
        let mut c = manifold_config();
        c.settings.manifold_pass = crate::ManifoldPass::Chains;
        c
    };
    let pool = |n: usize| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let image = |n: usize| pool(n).install(|| Session::render(&scene, chains(), Budget::Mutations(TOTAL)).unwrap());
    let (one, two) = (image(1), image(2));
    assert!(one.image() == two.image(), "1 and 2 threads differ");
    // The class is one more target and out of the direct pass, which is the plain render's.
    let plain = Session::render(&scene, config(), Budget::Mutations(TOTAL)).unwrap();
    assert_eq!(one.targets().len(), plain.targets().len() + 1);
    assert!(one.targets().last().is_some_and(|t| t.is_manifold_class()));
    assert_eq!(one.direct().sums(), plain.direct().sums(), "the direct pass leaves the class to the chains");
    let class_b = one.bootstrap().unwrap().per_target.last().unwrap().mean;
    assert!(class_b > 0.0, "the class carries light");
    resumed_of(&scene, chains());
    merged_shards_on(&scene, chains());
}

fn resumed_of(scene: &Scene, config: SessionConfig) {
    let config = || config;
    let straight = Session::render(scene, config(), Budget::Mutations(TOTAL)).unwrap();
    assert!(straight.is_complete() && !straight.interrupted());
    let mut first = Session::new(scene, config()).unwrap();
    first.start(Budget::Mutations(TOTAL), None).unwrap();
    let Ok(()) = first.run(&mut StopAfter(3));
    assert!(first.interrupted() && first.rounds_done() == 3);
    let bytes = postcard::to_stdvec(&first.state().unwrap()).unwrap();
    let state: SessionState = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(state, first.state().unwrap());
    let mut resumed = Session::new(scene, config()).unwrap();
    resumed.start(Budget::Mutations(TOTAL), Some(&state)).unwrap();
    let Ok(()) = resumed.run(&mut Unobserved);
    assert_eq!(resumed.rounds_done(), straight.rounds_done());
    assert_eq!(resumed.image(), straight.image());
    assert!(straight.image().iter().any(|p| p.max_element() > 0.0));
    // The per-depth sums, mutations and large-step tallies, and so the refined b, are the same.
    assert_eq!(resumed.chains_result().sums, straight.chains_result().sums);
    assert_eq!(resumed.normalisation(), straight.normalisation());
    assert_eq!(resumed.manifold_counters(), straight.manifold_counters());
}

#[test]
fn merged_shards_give_the_unsharded_image() {
    merged_shards_of(config());
}

#[test]
fn merged_shards_with_kelemen_weights_give_the_unsharded_image() {
    let mut c = config();
    c.settings.kelemen_weights = true;
    merged_shards_of(c);
}

fn merged_shards_of(config: SessionConfig) {
    merged_shards_on(&scene(), config);
}

fn merged_shards_on(scene: &Scene, config: SessionConfig) {
    let config = || config;
    let whole = Session::render(scene, config(), Budget::Mutations(TOTAL)).unwrap();
    let mut sums = TargetSums::new(8, 6);
    let mut mutations = 0;
    let mut direct = None;
    let mut counters = pathspace::integrators::manifold::ManifoldCounters::default();
    for index in 0..3 {
        let c = SessionConfig { shard: Some(Shard { index, count: 3 }), ..config() };
        let s = Session::render(scene, c, Budget::Mutations(TOTAL)).unwrap();
        counters += s.manifold_counters_share();
        let r = s.chains_result();
        sums.merge(&r.sums);
        mutations += r.mutations;
        if index == 0 {
            direct = Some(s.direct().image());
        }
    }
    let prior = whole.prior().unwrap();
    assert_eq!(mutations, TOTAL);
    assert_eq!(counters, whole.manifold_counters(), "the shards' manifold counters add up to the whole's");
    // Every depth's sums, mutations and large-step tally add up to the whole render's exactly, so
    // the merge pools the same large steps into b_d.
    let whole_sums = whole.chains_result().sums;
    assert_eq!(sums, whole_sums);
    assert!(whole_sums.layers().values().all(|l| l.large.count > 0));
    assert!(whole_sums.layers().values().any(|l| l.large.sum > 0));
    let norm = crate::Normalisation::new(prior, &sums);
    assert_eq!(Some(&norm), whole.normalisation().as_ref());
    assert!(norm.targets.iter().any(|t| t.large_samples > 0 && t.combined != t.bootstrap));
    assert_eq!(calibrate(&sums, prior, direct.as_deref()), whole.image());
}

/// With bootstrap sizes chosen by a pilot (some depths grown past N): the session resumes, merges
/// from shards and ignores the thread count, bit for bit.
#[test]
fn with_pilot_sized_bootstraps_the_session_resumes_merges_and_ignores_the_thread_count() {
    let piloted = || {
        let mut c = config();
        (c.settings.bootstrap_pilot, c.settings.bootstrap_max_share) = (2000, 0.002);
        c
    };
    let scene = scene();
    let pool = |n: usize| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let render = |n: usize| pool(n).install(|| Session::render(&scene, piloted(), Budget::Mutations(TOTAL)).unwrap());
    let (one, two) = (render(1), render(2));
    assert!(one.image() == two.image(), "1 and 2 threads differ");
    let counts = &one.bootstrap().unwrap().counts;
    assert!(counts.iter().any(|&n| n > 2000) && counts.iter().all(|&n| n >= 2000), "sizes {counts:?}");
    resumed_of(&scene, piloted());
    merged_shards_on(&scene, piloted());
}
