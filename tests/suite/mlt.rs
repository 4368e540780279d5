//! Metropolis light transport against the unbiased integrators: calibrated brightness, error falling
//! with mutations, and agreement with a long BDPT reference on the caustic box, within a tolerance
//! estimated from independent renders.

use crate::common::{
    assert_agree, batch_stats, cornell, mean_luminance, mlt_session, normal_quantile_upper, pixel_stats, run_stats,
    CornellExtras,
};
use crate::ALPHA;
use glam::Mat4;
use metropolis::{MltSettings, MltTarget};
use pathspace::color::Rgb;
use pathspace::film::metrics;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Glass, Material};
use pathspace::scene::Scene;

const DEPTH: u32 = 4;

/// A calibrated MLT image (chains plus the direct pass at `direct_ratio` samples per mutation, the
/// render session's own) and the b it is calibrated by (the bootstrap pooled with the chains' large
/// steps) with standard error.
fn mlt_with(
    scene: &Scene,
    kind: MltTarget,
    mpp: u64,
    bootstrap: usize,
    seed: u64,
    direct_ratio: f64,
) -> (Vec<Rgb>, f64, f64) {
    let settings =
        MltSettings { mutations_per_pixel: mpp, chains: 256, bootstrap, seed, direct_ratio, ..MltSettings::default() };
    let session = mlt_session(scene, kind, DEPTH, &settings, true);
    assert!(session.bootstrap().is_some(), "the box carries light");
    let b = session.normalisation().expect("a chains render").b();
    assert_eq!(session.chains_result().sums.dropped(), 0);
    (session.image(), b.mean, b.std_error)
}

/// [`mlt_with`] at the default direct ratio.
fn mlt(scene: &Scene, kind: MltTarget, mpp: u64, bootstrap: usize, seed: u64) -> (Vec<Rgb>, f64, f64) {
    mlt_with(scene, kind, mpp, bootstrap, seed, MltSettings::default().direct_ratio)
}

fn image_mean_luminance(img: &[Rgb]) -> f64 {
    img.iter().map(|p| pathspace::color::luminance(*p) as f64).sum::<f64>() / img.len() as f64
}

#[test]
fn mlt_brightness_matches_the_path_tracer_within_one_percent() {
    // A large light keeps the bootstrap's estimate of b (the image's brightness) precise.
    let scene = cornell(Mat4::IDENTITY, CornellExtras { light_half_size: 0.6, ..CornellExtras::default() }, 16, 16);
    let pt = pixel_stats(
        &scene,
        &PathTracer { settings: PtSettings { max_depth: DEPTH, ..PtSettings::default() } },
        20_000,
        1,
    );
    let (pt_mean, pt_se) = mean_luminance(&pt);
    for kind in [MltTarget::Multiplexed, MltTarget::Bdpt, MltTarget::Pt] {
        // The direct pass (depths 0 and 1) at 1024 samples per pixel keeps its own error small.
        let (img, b, b_se) = mlt_with(&scene, kind, 16, 100_000, 2, 64.0);
        let m = image_mean_luminance(&img);
        // The chains' image has mean luminance b exactly (each depth calibrated by its pooled b_d);
        // depths 0 and 1 come from the per-pixel direct pass, whose error is added.
        let direct = metropolis::direct::direct_image(&scene, 2, DEPTH, 1024);
        let d_mean = image_mean_luminance(&direct);
        assert!((m - d_mean - b).abs() <= 1e-4 * b, "{kind:?}: image mean {m} vs b {b} + direct {d_mean}");
        // The depth-0 pass's standard error, from an independent run of the same size.
        let (_, direct_se) =
            mean_luminance(&pixel_stats(&scene, &metropolis::direct::direct_estimator(DEPTH), 1024, 77));
        let se = (b_se * b_se + pt_se * pt_se + direct_se * direct_se).sqrt();
        let z = (m - pt_mean) / se;
        println!(
            "{kind:?}: mlt {m:.5} (b se {b_se:.1e}) vs pt {pt_mean:.5} (se {pt_se:.1e}): {:.3}%, z {z:.2}",
            100.0 * (m / pt_mean - 1.0)
        );
        assert!(se < 0.25 * 0.01 * pt_mean, "too noisy to check 1%: se {se}");
        assert!((m - pt_mean).abs() < 0.01 * pt_mean, "{kind:?}: brightness off by more than 1%");
        assert!(
            z.abs() < normal_quantile_upper(ALPHA / 2.0),
            "{kind:?}: brightness differs significantly (z = {z:.2})"
        );
    }
}

#[test]
fn mlt_error_falls_as_mutations_grow() {
    let scene = cornell(Mat4::IDENTITY, CornellExtras::default(), 16, 16);
    let reference = pixel_stats(
        &scene,
        &PathTracer { settings: PtSettings { max_depth: DEPTH, ..PtSettings::default() } },
        20_000,
        3,
    );
    let refimg: Vec<Rgb> = reference.mean.iter().map(|v| v.as_vec3()).collect();
    let mut errors = Vec::new();
    for mpp in [4, 16, 64, 256] {
        let (img, _, _) = mlt(&scene, MltTarget::Multiplexed, mpp, 50_000, 4);
        errors.push(metrics::compare(&img, &refimg).rel_mse);
    }
    println!("relative MSE at 4, 16, 64, 256 mutations per pixel: {errors:?}");
    assert!(errors.windows(2).all(|w| w[1] < w[0]), "error must fall with mutations: {errors:?}");
    assert!(errors[3] < 0.25 * errors[0], "16x the mutations must cut the error well below a quarter: {errors:?}");
}

#[test]
fn mlt_matches_bdpt_on_the_caustic_box() {
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    let scene = cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(glass), light_half_size: 0.4 }, 16, 16);
    let reference = batch_stats(&scene, &Bdpt { settings: BdptSettings { max_depth: DEPTH } }, 64, 40, 5);
    // Independent renders (each with its own bootstrap and chains) give the tolerance.
    let runs = 16u32;
    let images: Vec<Vec<Rgb>> =
        (0..runs).map(|k| mlt(&scene, MltTarget::Multiplexed, 64, 40_000, 100 + k as u64).0).collect();
    let mlt_stats = run_stats(&images, 16, 16);
    assert_agree("mlt vs bdpt, caustic box", &mlt_stats.blocks(2), &reference.blocks(2), ALPHA);
}
