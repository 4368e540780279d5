//! `scenes/point-caustic.ron`: a point light's caustic through a glass sphere. The path tracer cannot
//! sample it (its region stays black), BDPT renders it brightly, and BDPT's caustic agrees with light
//! tracing, the one strategy that can sample it.

use crate::bdpt::Strategies;
use crate::common::{assert_agree, batch_stats, pixel_stats, shared_batch_stats, PixelStats};
use crate::ALPHA;
use glam::{DVec3, Vec2};
use pathspace::geometry::spawn_ray_between;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::lights::Light;
use pathspace::scene::{load_scene, Scene};
use std::path::Path;

pub fn scene(res: u32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/point-caustic.ron");
    let mut s = load_scene(&path).expect("point-caustic.ron loads");
    s.camera.width = res;
    s.camera.height = res;
    s
}

/// Pixels whose whole footprint sees the floor inside the sphere's shadow.
pub fn shadow_mask(scene: &Scene) -> Vec<bool> {
    let Light::Point(light) = scene.lights[0] else { panic!("the scene's light is a point light") };
    let (w, h) = (scene.camera.width, scene.camera.height);
    (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f32, (i / w) as f32);
            [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (0.5, 0.5)].iter().all(|&(dx, dy)| {
                let ray = scene.camera.generate_ray(Vec2::new(x + dx, y + dy), Vec2::ZERO);
                let Some(hit) = scene.intersect(&ray) else { return false };
                let on_floor = scene.shapes[hit.shape as usize].light.is_none() && hit.ng.y > 0.99;
                let shadow =
                    spawn_ray_between(hit.p, hit.p_error, hit.ng, light.position, glam::Vec3::ZERO, glam::Vec3::ZERO);
                on_floor && scene.occluded(&shadow)
            })
        })
        .collect()
}

pub fn masked(stats: &PixelStats, mask: &[bool]) -> (f64, f64) {
    let n = mask.iter().filter(|&&m| m).count() as f64;
    let (mut m, mut v) = (0.0, 0.0);
    for (i, &inside) in mask.iter().enumerate() {
        if inside {
            m += stats.mean[i].dot(DVec3::ONE) / 3.0;
            v += stats.var[i].dot(DVec3::ONE) / 3.0;
        }
    }
    (m / n, (v / (n * n)).sqrt())
}

#[test]
fn the_path_tracer_misses_the_caustic_and_bdpt_finds_it() {
    let scene = scene(32);
    let mask = shadow_mask(&scene);
    let count = mask.iter().filter(|&&m| m).count();
    assert!(count > 30, "the shadow must cover some pixels, got {count}");
    // Up to two bounces the path tracer sees nothing at all in the shadow: no direct light, and the
    // floor cannot see itself.
    let short = PathTracer { settings: PtSettings { max_depth: 2, ..PtSettings::default() } };
    let (short_mean, _) = masked(&pixel_stats(&scene, &short, 64, 1), &mask);
    assert_eq!(short_mean, 0.0);
    // With every depth, the path tracer only finds the dim light that reaches the shadow from the lit
    // floor through the sphere; the caustic (light, glass, glass, floor) is missing.
    let pt = PathTracer { settings: PtSettings { max_depth: 8, ..PtSettings::default() } };
    let (pt_mean, pt_se) = masked(&pixel_stats(&scene, &pt, 512, 2), &mask);
    let bd = Bdpt { settings: BdptSettings { max_depth: 8 } };
    let (bd_mean, bd_se) = masked(&shared_batch_stats(&scene, &bd, 8, 40, 3), &mask);
    println!(
        "caustic region: pt {pt_mean:.4} (se {pt_se:.1e}), bdpt {bd_mean:.4} (se {bd_se:.1e}) over {count} pixels"
    );
    assert!(bd_mean > 10.0 * bd_se, "BDPT must render the caustic: {bd_mean} (se {bd_se})");
    assert!(
        bd_mean > 5.0 * (pt_mean + 3.0 * pt_se),
        "the caustic must dominate the region: bdpt {bd_mean}, pt {pt_mean}"
    );
}

#[test]
fn bdpt_caustic_matches_light_tracing() {
    let scene = scene(32);
    let mask = shadow_mask(&scene);
    let bdpt = Bdpt { settings: BdptSettings { max_depth: 8 } };
    let light_tracing = Strategies { bdpt, keep: |_, t| t == 1, weighted: false };
    let a = shared_batch_stats(&scene, &bdpt, 8, 40, 3);
    let b = batch_stats(&scene, &light_tracing, 8, 40, 4);
    // Compare inside the shadow only: elsewhere the camera sees the floor through the sphere, which
    // light tracing cannot connect to.
    let keep = |s: &PixelStats| PixelStats {
        width: s.width,
        height: s.height,
        mean: s.mean.iter().zip(&mask).filter(|(_, &m)| m).map(|(v, _)| *v).collect(),
        var: s.var.iter().zip(&mask).filter(|(_, &m)| m).map(|(v, _)| *v).collect(),
        batches: s.batches,
    };
    assert_agree("bdpt vs light tracing in the caustic", &keep(&a), &keep(&b), ALPHA);
}
