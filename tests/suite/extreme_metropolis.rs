//! Metropolis settings at their extremes, through the metropolis crate's API: 1 and 100,000 chains,
//! small steps of 1e-6 and 0.5, large-step probabilities 0 and 1, and a depth carrying 1e-9 of the
//! light all give the path tracer's brightness; settings out of range are refused; and a scene
//! whose light cannot reach the camera is a NoLight error with a black depth-0 image.

use crate::common::{
    assert_agree, assert_same_mean, closed_box, cornell, mean_luminance, pixel_stats, rect, run_stats, CornellExtras,
    PixelStats,
};
use crate::ALPHA;
use glam::{Mat4, Vec3};
use metropolis::{lost_share, render_targets, Bootstrap, ChainSet, MltError, MltSettings, MltTarget, RenderTarget};
use pathspace::color::{luminance, Rgb};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Diffuse, Material};
use pathspace::scene::{RenderSettings, Scene, SceneBuilder};

const DEPTH: u32 = 4;

fn scene() -> Scene {
    // A large light keeps b precise.
    cornell(Mat4::IDENTITY, CornellExtras { light_half_size: 0.6, ..CornellExtras::default() }, 8, 8)
}

/// The path tracer's image of depths `CHAIN_MIN_DEPTH` to `depth` without a specular prefix (what the
/// chains carry).
fn reference(scene: &Scene, depth: u32, spp: u32) -> PixelStats {
    let settings = PtSettings {
        max_depth: depth,
        rr_depth: 3,
        min_depth: metropolis::CHAIN_MIN_DEPTH,
        paths: metropolis::PT_CHAIN_PATHS,
        ..PtSettings::default()
    };
    pixel_stats(scene, &PathTracer { settings }, spp, 1)
}

fn image_mean(img: &[Rgb]) -> f64 {
    img.iter().map(|p| luminance(*p) as f64).sum::<f64>() / img.len() as f64
}

/// The chains' image of `settings` on `targets` from an existing bootstrap.
fn chains_image(targets: &[RenderTarget], boot: &Bootstrap, settings: &MltSettings, w: u32, h: u32) -> Vec<Rgb> {
    chains_image_and_mean(targets, boot, settings, w, h).0
}

/// [`chains_image`] and the mean it must have: each depth with chains splats a luminance of one per
/// mutation, calibrated by its pooled b_d (bootstrap and large steps) over the chance q_d it had
/// chains, so the image mean is the sum of b_d / q_d over those depths; with it, the pooled b.
fn chains_image_and_mean(
    targets: &[RenderTarget],
    boot: &Bootstrap,
    settings: &MltSettings,
    w: u32,
    h: u32,
) -> (Vec<Rgb>, f64, metropolis::Estimate) {
    let mut set = ChainSet::start(targets, boot, settings, 0..settings.chains).unwrap();
    let total = settings.total_mutations(w as u64 * h as u64);
    let r = set.run(targets, settings, total, w, h);
    assert_eq!((r.sums.dropped(), r.total_stats().invalid), (0, 0), "{settings:?}");
    let prior = metropolis::Prior::of(boot, settings);
    let img = r.image(&prior);
    assert!(img.iter().all(|p| p.is_finite()), "{settings:?}: non-finite pixels");
    let norm = metropolis::Normalisation::new(&prior, &r.sums);
    let expected = norm
        .targets
        .iter()
        .enumerate()
        .filter(|(t, _)| r.sums.layer(*t).is_some_and(|l| l.mutations > 0))
        .map(|(_, n)| n.combined.mean / n.selection)
        .sum();
    (img, expected, norm.b())
}

/// One render of `settings` (own bootstrap): every target has chains, the image mean is b (every
/// mutation splats luminance one, weighted per target), and b matches the path tracer's mean within
/// the two standard errors.
fn check_brightness(what: &str, scene: &Scene, kind: MltTarget, depth: u32, settings: &MltSettings, pt: (f64, f64)) {
    let targets = render_targets(scene, kind, depth);
    let boot = Bootstrap::new(&targets, settings).unwrap();
    let (img, expected, b) = chains_image_and_mean(&targets, &boot, settings, scene.camera.width, scene.camera.height);
    let (m, lost) = (image_mean(&img), lost_share(&boot, settings));
    assert!(lost < 1e-6, "{what}: targets without chains carry {lost} of b");
    assert!((m - b.mean).abs() <= 1e-4 * b.mean, "{what}: image mean {m} vs pooled b = {}", b.mean);
    assert!((m - expected).abs() <= 1e-4 * expected, "{what}: image mean {m} vs {expected}");
    assert_same_mean(&format!("{what}: mlt vs pt"), (m, b.std_error), pt, ALPHA);
}

#[test]
fn extremes_metropolis_chain_counts_and_step_sizes_keep_the_brightness() {
    let scene = scene();
    let pt = mean_luminance(&reference(&scene, DEPTH, 8000));
    let base = MltSettings { mutations_per_pixel: 64, chains: 256, bootstrap: 20_000, ..MltSettings::default() };
    let cases = [
        ("1 chain (full BDPT target)", MltTarget::Bdpt, MltSettings { chains: 1, seed: 1, ..base }),
        // Every chain runs at least once: 100,000 mutations over 64 pixels.
        (
            "100,000 chains",
            MltTarget::Multiplexed,
            MltSettings { chains: 100_000, mutations_per_pixel: 1563, seed: 2, ..base },
        ),
        ("sigma 1e-6", MltTarget::Multiplexed, MltSettings { sigma: 1e-6, seed: 3, ..base }),
        ("sigma 0.5", MltTarget::Multiplexed, MltSettings { sigma: 0.5, seed: 4, ..base }),
        ("large steps never", MltTarget::Multiplexed, MltSettings { large_step_prob: 0.0, seed: 5, ..base }),
        ("large steps always", MltTarget::Multiplexed, MltSettings { large_step_prob: 1.0, seed: 6, ..base }),
    ];
    for (what, kind, settings) in cases {
        check_brightness(what, &scene, kind, DEPTH, &settings, pt);
    }
    // One multiplexed chain runs one depth: the others have no chain in this render (reported), and
    // the one depth, owed less than a chain, is divided by the chance q_d = b_d / b it had one, so
    // the image carries b_d / q_d, all of b scaled by that depth's pooled b_d over its bootstrap
    // b_d (right in expectation over renders, not in each).
    let s = MltSettings { chains: 1, seed: 7, ..base };
    let targets = render_targets(&scene, MltTarget::Multiplexed, DEPTH);
    let boot = Bootstrap::new(&targets, &s).unwrap();
    let lost = lost_share(&boot, &s);
    assert!(lost > 0.05 && lost < 1.0, "one chain over {DEPTH} depths leaves some depths without, lost {lost}");
    let (img, expected, _) = chains_image_and_mean(&targets, &boot, &s, 8, 8);
    let m = image_mean(&img);
    assert!((m - expected).abs() <= 1e-4 * m, "1 multiplexed chain: mean {m}, expected {expected}");
}

#[test]
fn extremes_metropolis_step_sizes_give_the_path_tracers_image() {
    // Beyond the mean: the image itself, over 2 x 2 blocks, from 8 independent renders per setting
    // (the bootstrap of each seed is shared by the settings: it does not depend on them).
    let scene = scene();
    let reference = reference(&scene, DEPTH, 8000).blocks(2);
    let base = MltSettings { mutations_per_pixel: 64, chains: 256, bootstrap: 4000, ..MltSettings::default() };
    let variants = [
        ("sigma 1e-6", MltSettings { sigma: 1e-6, ..base }),
        ("sigma 0.5", MltSettings { sigma: 0.5, ..base }),
        ("large steps never", MltSettings { large_step_prob: 0.0, ..base }),
        ("large steps never, sigma 1e-6", MltSettings { large_step_prob: 0.0, sigma: 1e-6, ..base }),
        ("large steps always", MltSettings { large_step_prob: 1.0, ..base }),
    ];
    let targets = render_targets(&scene, MltTarget::Multiplexed, DEPTH);
    let mut images: Vec<Vec<Vec<Rgb>>> = vec![Vec::new(); variants.len()];
    for seed in 0..8 {
        let boot = Bootstrap::new(&targets, &MltSettings { seed, ..base }).unwrap();
        for (k, (_, s)) in variants.iter().enumerate() {
            images[k].push(chains_image(&targets, &boot, &MltSettings { seed, ..*s }, 8, 8));
        }
    }
    for ((what, _), imgs) in variants.iter().zip(&images) {
        assert_agree(&format!("mlt, {what}, vs pt"), &run_stats(imgs, 8, 8).blocks(2), &reference, ALPHA);
    }
}

#[test]
fn extremes_metropolis_settings_out_of_range_are_refused() {
    let scene = scene();
    let targets = render_targets(&scene, MltTarget::Multiplexed, DEPTH);
    let good = MltSettings { chains: 4, bootstrap: 100, ..MltSettings::default() };
    let boot = Bootstrap::new(&targets, &good).unwrap();
    let bad = [
        MltSettings { sigma: 0.0, ..good },
        MltSettings { sigma: -0.01, ..good },
        MltSettings { sigma: f32::NAN, ..good },
        MltSettings { sigma: f32::INFINITY, ..good },
        MltSettings { large_step_prob: -0.1, ..good },
        MltSettings { large_step_prob: 1.0 + 1e-6, ..good },
        MltSettings { large_step_prob: f32::NAN, ..good },
        MltSettings { chains: 0, ..good },
        MltSettings { bootstrap: 0, ..good },
    ];
    for s in bad {
        assert!(matches!(Bootstrap::new(&targets, &s), Err(MltError::InvalidSettings(_))), "{s:?}");
        assert!(
            matches!(ChainSet::start(&targets, &boot, &s, 0..s.chains), Err(MltError::InvalidSettings(_))),
            "{s:?}"
        );
    }
    // No mutations at all: a black image, not NaN.
    let mut set = ChainSet::start(&targets, &boot, &good, 0..4).unwrap();
    let r = set.run(&targets, &good, 0, 8, 8);
    assert!(r.image(&metropolis::Prior::of(&boot, &good)).iter().all(|p| *p == Rgb::ZERO));
}

/// A floor (albedo 1/2) and a back wall of albedo 1e-9 under a light whose own surface is black:
/// with two bounces at most, every path of depth 2 meets the wall, so depth 2 carries about 1e-9
/// of the light.
fn dim_second_bounce() -> Scene {
    let mut b = SceneBuilder::new();
    let floor = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(0.5) }));
    let wall = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(1e-9) }));
    let black = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::ZERO }));
    use std::f32::consts::FRAC_PI_2;
    b.add_triangles(
        rect(Mat4::from_rotation_x(-FRAC_PI_2) * Mat4::from_scale(Vec3::splat(2.0))),
        floor,
        Rgb::ZERO,
        false,
    );
    b.add_triangles(rect(Mat4::from_translation(Vec3::new(0.0, 1.0, -1.0))), wall, Rgb::ZERO, false);
    let light = Mat4::from_translation(Vec3::new(0.0, 1.5, 0.0))
        * Mat4::from_rotation_x(FRAC_PI_2)
        * Mat4::from_scale(Vec3::splat(0.5));
    b.add_triangles(rect(light), black, Rgb::splat(5.0), false);
    let cam = crate::common::camera(Vec3::new(0.0, 0.8, 3.0), Vec3::new(0.0, 0.3, 0.0), 45.0, 8, 8);
    b.build(cam, RenderSettings::default())
}

#[test]
fn extremes_metropolis_a_depth_with_1e_minus_9_of_the_light() {
    let scene = dim_second_bounce();
    let settings =
        MltSettings { mutations_per_pixel: 64, chains: 64, bootstrap: 20_000, seed: 9, ..MltSettings::default() };
    // The chains carry depth 2 alone; the direct pass, depths 0 and 1, holds the rest of the light.
    let targets = render_targets(&scene, MltTarget::Multiplexed, 2);
    assert_eq!(targets.len(), 1);
    let boot = Bootstrap::new(&targets, &settings).unwrap();
    let direct = mean_luminance(&pixel_stats(&scene, &metropolis::direct::direct_estimator(2), 64, 2)).0;
    let share = boot.b.mean / (boot.b.mean + direct);
    println!("depth 2 carries {share:e} of the light");
    assert!(share > 1e-11 && share < 1e-7, "the scene must put about 1e-9 of the light in depth 2: {share:e}");
    let pt = mean_luminance(&reference(&scene, 2, 8000));
    check_brightness("a depth with 1e-9 of the light", &scene, MltTarget::Multiplexed, 2, &settings, pt);
}

#[test]
fn extremes_metropolis_no_path_to_the_camera_is_a_no_light_error() {
    // The lights are inside a closed box and the camera outside: b = 0.
    let scene = closed_box(Mat4::IDENTITY, 8, 8);
    for kind in [MltTarget::Multiplexed, MltTarget::Bdpt, MltTarget::Pt] {
        let targets = render_targets(&scene, kind, 6);
        let s = MltSettings { bootstrap: 5000, ..MltSettings::default() };
        match Bootstrap::new(&targets, &s) {
            Err(MltError::NoLight { states, invalid }) => {
                assert_eq!((states, invalid), (5000 * targets.len() as u64, 0), "{kind:?}");
            }
            other => panic!("{kind:?}: expected NoLight, got {other:?}"),
        }
    }
    let direct = pixel_stats(&scene, &metropolis::direct::direct_estimator(6), 64, 2);
    assert!(direct.mean.iter().all(|p| *p == glam::DVec3::ZERO), "the direct pass must be black");
}
