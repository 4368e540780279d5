//! Metropolis with specular manifold sampling against the path tracer with it: the manifold class
//! left out of every chain target (the bootstrap's and the large steps' too) and rendered by the
//! direct pass's manifold walk is counted exactly once. Independent Metropolis renders (each with its
//! own bootstrap, chains and direct pass) against a path-traced reference in blocks of pixels
//! (chains deposit along their walks, so neighbouring pixels of one render are correlated),
//! chi-square at `ALPHA` with the variances measured from the renders' spread and the reference's
//! batches. Broken on purpose (the chains keeping the class, so it is counted twice), cornell-caustics
//! gave chi2 37.7 over 4 dof (z = 4.95) and point-caustic chi2 167.7 over 16 dof (z = 10.2).

use crate::common::{assert_agree, batch_stats, block_means, camera, mean_luminance, run_stats};
use crate::point_caustic::scene as point_caustic;
use crate::ALPHA;
use glam::Vec3;
use metropolis::render::{manifold, Budget, Session, SessionConfig};
use metropolis::MltSettings;
use pathspace::color::Rgb;
use pathspace::integrators::manifold::ManifoldSettings;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::scene::{load_scene_str, Scene};
use std::path::Path;

fn pt_with_manifold(max_depth: u32) -> PathTracer {
    PathTracer { settings: PtSettings { max_depth, manifold: ManifoldSettings::on(), ..PtSettings::default() } }
}

/// `runs` Metropolis renders with manifold sampling at `mpp` mutations per pixel, seeds from `seed`.
fn mlt_images(scene: &Scene, max_depth: u32, mpp: u64, runs: u64, seed: u64) -> Vec<Vec<Rgb>> {
    let pixels = scene.camera.width as u64 * scene.camera.height as u64;
    (0..runs)
        .map(|k| {
            let settings = MltSettings {
                mutations_per_pixel: mpp,
                chains: 64,
                bootstrap: 4000,
                seed: seed + k,
                ..MltSettings::default()
            };
            let config =
                SessionConfig { manifold: manifold::settings(true), ..SessionConfig::new(settings, max_depth) };
            let s = Session::render(scene, config, Budget::Mutations(settings.total_mutations(pixels))).unwrap();
            assert_eq!(s.chains_result().sums.dropped(), 0);
            assert_eq!(s.direct().dropped(), 0);
            s.image()
        })
        .collect()
}

/// `runs` = 16 Metropolis renders against 40 path-traced batches of `spp`, in `k` x `k` blocks.
fn check(what: &str, scene: &Scene, max_depth: u32, (spp, mpp, k): (u32, u64, u32), seed: u64) {
    let reference = batch_stats(scene, &pt_with_manifold(max_depth), spp, 40, seed);
    let images = mlt_images(scene, max_depth, mpp, 16, 100 * seed);
    let (w, h) = (scene.camera.width, scene.camera.height);
    let blocks: Vec<Vec<Rgb>> = images.iter().map(|im| block_means(im, w, k)).collect();
    let mlt = run_stats(&blocks, w / k, h / k);
    let (m, se) = mean_luminance(&mlt);
    let (r, rse) = mean_luminance(&reference);
    println!("{what}: mlt + manifold {m:.4} (se {se:.1e}), pt + manifold {r:.4} (se {rse:.1e})");
    assert_agree(what, &mlt, &reference.blocks(k), ALPHA);
}

/// `cornell-caustics` with its light 0.8 wide instead of 0.3 (the same radiance; the manifold
/// estimate's variance at the caustic's folds falls with the light's size), seen from the camera's
/// position turned to the glass sphere and its caustic, where the class is much of the light (the
/// floor seen through the sphere and lit through it, the chains' trapped states; the caustic).
#[test]
fn mlt_with_manifold_equals_pt_with_manifold_on_cornell_caustics() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/cornell-caustics.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let wide = text.replace("Scale((0.15, 0.15, 1))", "Scale((0.4, 0.4, 1))");
    assert_ne!(wide, text, "the light's transform is in the scene");
    let mut scene = load_scene_str(&wide, path.parent().unwrap(), "cornell-caustics").unwrap();
    scene.camera = camera(Vec3::new(0.0, 1.0, 3.6), Vec3::new(0.5, 0.25, 0.35), 20.0, 8, 8);
    check("mlt + manifold vs pt + manifold, cornell-caustics", &scene, 7, (64, 256, 4), 71);
}

#[test]
fn mlt_with_manifold_equals_pt_with_manifold_on_point_caustic() {
    check("mlt + manifold vs pt + manifold, point-caustic", &point_caustic(8), 8, (64, 256, 2), 73);
}
