//! The set-up the Metropolis estimators' suites share (energy redistribution, selective with either
//! base): the boxes they are tested on and sixteen independent renders of an estimator against a
//! long path-traced reference in 2x2 blocks.

use super::{assert_blocks_agree, cornell, mlt_session, shared_batch_stats, CornellExtras};
use glam::Mat4;
use metropolis::render::Session;
use metropolis::{MltSettings, MltTarget};
use pathspace::color::Rgb;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Glass, Material};
use pathspace::scene::Scene;
use pathspace::stats::Running;

/// The diffuse box at `w` x `h`.
pub fn diffuse_box(w: u32, h: u32) -> Scene {
    cornell(Mat4::IDENTITY, CornellExtras::default(), w, h)
}

/// The box with a glass sphere (ior 1.5) under a light of half-size `light_half_size`.
pub fn glass_box(light_half_size: f32, w: u32, h: u32) -> Scene {
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(glass), light_half_size }, w, h)
}

/// The caustic box of the estimators' per-pixel tests: the glass box under a light of half-size 0.4.
pub fn caustic_box(w: u32, h: u32) -> Scene {
    glass_box(0.4, w, h)
}

/// Sixteen independent renders (seeds `first_seed..first_seed + 16`, each session with its own
/// bootstrap, estimator and direct pass, from `settings(seed)`, paths up to `depth` bounces) against
/// a long path-traced reference of the same depth, in 2x2 blocks at significance `alpha`. `inspect`
/// checks each finished session; the mean share of the image the chains carry is returned.
pub fn assert_estimator_matches_pt(
    what: &str,
    scene: &Scene,
    (depth, first_seed, alpha): (u32, u64, f64),
    settings: impl Fn(u64) -> MltSettings,
    inspect: impl Fn(&Session<'_>),
) -> f64 {
    let pt = PathTracer { settings: PtSettings { max_depth: depth, ..PtSettings::default() } };
    let reference = shared_batch_stats(scene, &pt, 256, 40, 9);
    let mut shares = Running::default();
    let images: Vec<Vec<Rgb>> = (0..16u64)
        .map(|k| {
            let session = mlt_session(scene, MltTarget::Multiplexed, depth, &settings(first_seed + k), true);
            inspect(&session);
            let (all, chains) = (session.image(), session.chains_image());
            let lum = |im: &[Rgb]| im.iter().map(|c| c.y as f64).sum::<f64>();
            shares.push(lum(&chains) / lum(&all));
            all
        })
        .collect();
    eprintln!("{what}: the chains carry {:.3} of the image", shares.mean());
    assert_blocks_agree(what, &images, (scene.camera.width, scene.camera.height), &reference, alpha);
    shares.mean()
}
