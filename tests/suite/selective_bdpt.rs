//! Selective Metropolisation with the per-pixel BDPT base (`--selective-base bdpt`) plus the direct
//! pass against the path tracer in 2x2 blocks on the diffuse box and the caustic box (tolerance from
//! independent renders and the reference's own variance), and the same image at one and two
//! threads.

use crate::common::{assert_blocks_agree, cornell, mlt_session, shared_batch_stats, CornellExtras};
use crate::ALPHA;
use glam::Mat4;
use metropolis::render::selective_bdpt::SelectiveBase;
use metropolis::render::{Budget, Session, SessionConfig};
use metropolis::{Estimator, MltSettings, MltTarget};
use pathspace::color::Rgb;
use pathspace::filters::{FilterDesc, TentDesc};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Glass, Material};
use pathspace::scene::Scene;
use pathspace::stats::Running;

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
    let pt = PathTracer { settings: PtSettings { max_depth: DEPTH, ..PtSettings::default() } };
    let reference = shared_batch_stats(scene, &pt, 256, 40, 9);
    let mut shares = Running::default();
    let images: Vec<Vec<Rgb>> = (0..16u64)
        .map(|k| {
            let session = mlt_session(scene, MltTarget::Multiplexed, DEPTH, &settings(128, 700 + k), true);
            assert!(session.bootstrap().is_some(), "the chains found no excess: the test has no power");
            let base = session.selective_base().expect("a selective render");
            assert_eq!((base.kind, base.invalid), (SelectiveBase::Bdpt, 0));
            let (all, chains) = (session.image(), session.chains_image());
            let lum = |im: &[Rgb]| im.iter().map(|c| c.y as f64).sum::<f64>();
            shares.push(lum(&chains) / lum(&all));
            all
        })
        .collect();
    eprintln!("{what}: the chains carry {:.3} of the image", shares.mean());
    assert!(shares.mean() > 0.08, "the chains carry too little to be tested");
    assert_blocks_agree(what, &images, (scene.camera.width, scene.camera.height), &reference, ALPHA);
}

#[test]
fn selective_bdpt_matches_the_path_tracer_on_the_diffuse_box() {
    let scene = cornell(Mat4::IDENTITY, CornellExtras::default(), 16, 16);
    check_against_the_path_tracer("selective (bdpt base) vs pt, diffuse box", &scene);
}

#[test]
fn selective_bdpt_matches_the_path_tracer_on_the_caustic_box() {
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    let scene = cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(glass), light_half_size: 0.4 }, 16, 16);
    check_against_the_path_tracer("selective (bdpt base) vs pt, caustic box", &scene);
}

#[test]
fn selective_bdpt_is_the_same_at_one_and_two_threads() {
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    let scene = cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(glass), ..CornellExtras::default() }, 12, 12);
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
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    let mut scene = cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(glass), light_half_size: 0.4 }, 16, 16);
    scene.camera.filter = FilterDesc::Tent(TentDesc { radius: 1.5 }).build();
    check_against_the_path_tracer("selective (bdpt base) vs pt, caustic box, tent 1.5", &scene);
}
