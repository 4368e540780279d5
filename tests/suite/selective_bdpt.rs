//! Selective Metropolisation with the per-pixel BDPT base (`--selective-base bdpt`) plus the direct
//! pass against the path tracer in 2x2 blocks on the diffuse box and the caustic box (tolerance from
//! independent renders and the reference's own variance), and the same image at one and two
//! threads.

use crate::common::{assert_estimator_matches_pt, caustic_box, diffuse_box, glass_box, CornellExtras};
use crate::ALPHA;
use metropolis::render::selective_bdpt::SelectiveBase;
use metropolis::render::{Budget, Session, SessionConfig};
use metropolis::{Estimator, MltSettings, MltTarget};
use pathspace::filters::{FilterDesc, TentDesc};
use pathspace::scene::Scene;

const DEPTH: u32 = 4;

/// Threshold 0.1 (a strategy keeps at most a tenth of the pilot's luminance around it), so the chains carry a large share of the light and are tested with the base.
fn settings(mpp: u64, seed: u64) -> MltSettings {
    MltSettings {
        mutations_per_pixel: mpp,
        seed,
        estimator: Estimator::Selective,
        selective_base: SelectiveBase::Bdpt,
        selective_bdpt_ratio: 0.125,
        selective_threshold: 0.1,
        chains: 200,
        bootstrap: 20_000,
        ..MltSettings::default()
    }
}

/// Independent renders (each with its own pilot, BDPT base pass, chains and direct pass) against
/// a long path-traced reference (the one the chains' selective test uses) in 2x2 blocks.
fn check_against_the_path_tracer(what: &str, scene: &Scene) {
    let inspect = |session: &Session<'_>| {
        assert!(session.bootstrap().is_some(), "the chains found no excess: the test has no power");
        let base = session.selective_base().expect("a selective render");
        assert_eq!((base.kind, base.invalid), (SelectiveBase::Bdpt, 0));
    };
    let share = assert_estimator_matches_pt(what, scene, (DEPTH, 700, ALPHA), |seed| settings(128, seed), inspect);
    assert!(share > 0.08, "the chains carry too little to be tested");
}

#[test]
fn selective_bdpt_matches_the_path_tracer_on_the_diffuse_box() {
    check_against_the_path_tracer("selective (bdpt base) vs pt, diffuse box", &diffuse_box(16, 16));
}

#[test]
fn selective_bdpt_matches_the_path_tracer_on_the_caustic_box() {
    check_against_the_path_tracer("selective (bdpt base) vs pt, caustic box", &caustic_box(16, 16));
}

#[test]
fn selective_bdpt_is_the_same_at_one_and_two_threads() {
    let scene = glass_box(CornellExtras::default().light_half_size, 12, 12);
    let config = SessionConfig::new(settings(100, 5), DEPTH);
    let budget = Budget::Mutations(config.settings.total_mutations(144));
    let pool = |n: usize| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let straight = |n: usize| pool(n).install(|| Session::render(&scene, config, budget).unwrap().image());
    let one = straight(1);
    assert!(one == straight(2), "1 and 2 threads differ");
    let pt = SessionConfig { target: MltTarget::Pt, ..config };
    let e = Session::new(&scene, pt).unwrap_err().to_string();
    assert!(e.contains("--selective-base bdpt") && e.contains("pt"), "{e}");
}

/// Under a wide tent filter the chains' camera-side splats carry the window's weight w > 1 and
/// light tracing is cut at w tau: the image is still the path tracer's filtered image.
#[test]
fn selective_bdpt_matches_the_path_tracer_under_a_tent_filter() {
    let mut scene = caustic_box(16, 16);
    scene.camera.filter = FilterDesc::Tent(TentDesc { radius: 1.5 }).build();
    check_against_the_path_tracer("selective (bdpt base) vs pt, caustic box, tent 1.5", &scene);
}
