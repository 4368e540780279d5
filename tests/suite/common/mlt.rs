//! Metropolis images for the suite, rendered by the product's own session
//! ([`metropolis::render::Session`]) and calibrated by its one calibration function.

use super::{run_stats, PixelStats};
use pathspace::color::Rgb;
use pathspace::scene::Scene;

/// A finished Metropolis render session of `scene` (unsharded, to `settings`' mutations per pixel),
/// with the direct pass when `direct_pass`: the product's own render, whose `image()` is calibrated
/// by `metropolis::render::calibrate`.
pub fn mlt_session<'a>(
    scene: &'a Scene,
    kind: metropolis::MltTarget,
    max_depth: u32,
    settings: &metropolis::MltSettings,
    direct_pass: bool,
) -> metropolis::render::Session<'a> {
    use metropolis::render::{Budget, Session, SessionConfig};
    let config = SessionConfig { target: kind, shard: None, direct_pass, ..SessionConfig::new(*settings, max_depth) };
    let total = settings.total_mutations(scene.camera.width as u64 * scene.camera.height as u64);
    Session::render(scene, config, Budget::Mutations(total)).expect("a valid render")
}

/// The chains' image (paths of `metropolis::CHAIN_MIN_DEPTH` bounces and more, without the direct
/// pass) of one Metropolis render with its own bootstrap, and that bootstrap.
pub fn mlt_chains_image(
    scene: &Scene,
    kind: metropolis::MltTarget,
    max_depth: u32,
    settings: &metropolis::MltSettings,
) -> (Vec<Rgb>, metropolis::Bootstrap) {
    let session = mlt_session(scene, kind, max_depth, settings, false);
    let b = session.bootstrap().expect("the scene carries light").clone();
    let r = session.chains_result();
    assert_eq!(r.sums.dropped(), 0, "non-finite splats were dropped");
    assert_eq!(r.total_stats().invalid, 0, "invalid proposals");
    let img = session.chains_image();
    assert!(img.iter().all(|p| p.is_finite()));
    (img, b)
}

/// Independent Metropolis chains' images from seeds `seed..seed + runs` with `settings` otherwise,
/// as [`PixelStats`] whose variance comes from their spread.
pub fn mlt_run_stats(
    scene: &Scene,
    kind: metropolis::MltTarget,
    max_depth: u32,
    settings: &metropolis::MltSettings,
    runs: u32,
    seed: u64,
) -> PixelStats {
    let images: Vec<Vec<Rgb>> = (0..runs as u64)
        .map(|k| mlt_chains_image(scene, kind, max_depth, &metropolis::MltSettings { seed: seed + k, ..*settings }).0)
        .collect();
    run_stats(&images, scene.camera.width, scene.camera.height)
}
