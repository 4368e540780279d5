//! Reference statistics computed once per run of the suite and shared by every test that asks for
//! the same ones: several tests compare against the same long render (the same scene, estimator,
//! sample counts and seed), which they would otherwise each compute again, number for number.
//!
//! The key is the whole input written out (the scene's and the estimator's `Debug`, the counts and
//! the seed; less the BVH's build time, a clock reading), so two requests share a result only when
//! they would compute the same one: a render depends on nothing else (same seed, same image at any
//! thread count). Tests running at the same
//! time wait for one computation instead of each starting their own.

use super::{batch_stats, pixel_stats, PixelStats};
use pathspace::integrators::PixelEstimator;
use pathspace::scene::Scene;
use std::collections::HashMap;
use std::fmt::Debug;
use std::sync::{Arc, Mutex, OnceLock};

type Cell = Arc<OnceLock<PixelStats>>;

/// The statistics stored under `key`, computed by `compute` on the first request.
fn shared(key: String, compute: impl FnOnce() -> PixelStats) -> PixelStats {
    static CELLS: OnceLock<Mutex<HashMap<String, Cell>>> = OnceLock::new();
    let cell = CELLS.get_or_init(Default::default).lock().unwrap().entry(key).or_default().clone();
    cell.get_or_init(compute).clone()
}

/// `Debug` of the scene with the BVH's build time (which differs between two builds of one scene)
/// left out.
fn scene_key(scene: &Scene) -> String {
    let mut s = format!("{scene:?}");
    while let Some(at) = s.find("build_time: ") {
        let end = s[at..].find(", ").map_or(s.len(), |e| at + e + 2);
        s.replace_range(at..end, "");
    }
    s
}

/// [`batch_stats`], computed once per run for each distinct input.
pub fn shared_batch_stats<E: PixelEstimator + Debug>(
    scene: &Scene,
    est: &E,
    spp: u32,
    batches: u32,
    seed: u64,
) -> PixelStats {
    let key = format!("batch_stats {} {est:?} {spp} {batches} {seed}", scene_key(scene));
    shared(key, || batch_stats(scene, est, spp, batches, seed))
}

/// [`pixel_stats`], computed once per run for each distinct input.
pub fn shared_pixel_stats<E: PixelEstimator + Debug>(scene: &Scene, est: &E, n: u32, seed: u64) -> PixelStats {
    let key = format!("pixel_stats {} {est:?} {n} {seed}", scene_key(scene));
    shared(key, || pixel_stats(scene, est, n, seed))
}

#[test]
fn shared_statistics_are_those_of_their_own_input() {
    use glam::Vec3;
    use pathspace::integrators::pt::{PathTracer, PtSettings};
    let scene = |albedo| super::plane_under_point_light(albedo, Vec3::new(0.2, 0.1, 2.0), 5.0, 4, 4);
    let pt = PathTracer { settings: PtSettings::default() };
    let (a, b) = (scene(0.5), scene(0.6));
    assert_eq!(scene_key(&a), scene_key(&scene(0.5)), "two builds of one scene must share");
    assert!(!scene_key(&a).contains("build_time"));
    let same = |x: &PixelStats, y: &PixelStats| x.mean == y.mean && x.var == y.var;
    let first = shared_pixel_stats(&a, &pt, 16, 1);
    assert!(same(&first, &pixel_stats(&a, &pt, 16, 1)));
    assert!(same(&first, &shared_pixel_stats(&a, &pt, 16, 1)));
    assert!(!same(&first, &shared_pixel_stats(&a, &pt, 16, 2)), "another seed");
    assert!(!same(&first, &shared_pixel_stats(&a, &pt, 32, 1)), "another sample count");
    assert!(!same(&first, &shared_pixel_stats(&b, &pt, 16, 1)), "another scene");
    let batches = shared_batch_stats(&a, &pt, 4, 8, 1);
    assert!(same(&batches, &batch_stats(&a, &pt, 4, 8, 1)));
    assert!(!same(&batches, &shared_batch_stats(&a, &pt, 4, 8, 3)), "another seed");
    assert!(!same(&batches, &shared_batch_stats(&a, &pt, 4, 16, 1)), "another batch count");
}
