//! Numerical extremes: radiance scaled by 1e-6 and 1e12 scales the image exactly (same seed, same
//! random decisions, only float rounding differs); light caught between two parallel mirrors with a
//! depth limit of 1000 and with no limit at all (u32::MAX, Russian roulette only) ends, stays finite
//! and matches the geometric series of the reflections.

use crate::common::{batch_stats, mean_luminance, normal_quantile_upper};
use crate::ALPHA;
use pathspace::film::Film;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, PixelEstimator, Progress};
use pathspace::scene::{load_scene_str, Scene};
use std::path::Path;

fn lit_box(scale: f64) -> Scene {
    let e = 12.0 * scale;
    let text = format!(
        r#"Scene(
    camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), fov: 40, resolution: (16, 12)),
    materials: {{ "white": Diffuse(albedo: (0.7, 0.7, 0.7)), "glass": Glass(ior: 1.5), "mirror": Mirror(reflectance: (0.9, 0.8, 0.7)) }},
    shapes: [
        Rect(transform: [RotateX(-90)], material: "white"),
        Rect(transform: [Translate((0, 1, -1))], material: "mirror"),
        Sphere(center: (0.3, 0.4, 0), radius: 0.35, material: "glass"),
        Rect(transform: [Scale(0.3), RotateX(90), Translate((0, 1.95, 0))], material: "white", emission: ({e:e}, {e:e}, {e:e})),
    ],
    lights: [ Point(position: (-0.5, 1.5, 0.5), intensity: ({p:e}, {p:e}, {p:e})) ],
)"#,
        p = 2.0 * scale
    );
    load_scene_str(&text, Path::new("."), "lit-box.ron").unwrap()
}

fn render(scene: &Scene, est: &dyn PixelEstimator, spp: u32) -> Vec<glam::Vec3> {
    let mut film = Film::new(scene.camera.width, scene.camera.height);
    render_pass(scene, est, 9, 0, spp, &mut film, &Progress::default()).unwrap();
    assert_eq!(film.dropped(), 0, "non-finite samples");
    film.image(1.0 / spp as f64, 1.0 / spp as f64)
}

#[test]
fn radiance_is_linear_from_1e_minus_6_to_1e12() {
    let estimators: [(&str, Box<dyn PixelEstimator>); 2] = [
        ("pt", Box::new(PathTracer { settings: PtSettings { max_depth: 8, ..PtSettings::default() } })),
        ("bdpt", Box::new(Bdpt { settings: BdptSettings { max_depth: 8 } })),
    ];
    let base = lit_box(1.0);
    for (name, est) in &estimators {
        let reference = render(&base, est.as_ref(), 8);
        assert!(reference.iter().any(|p| p.max_element() > 0.0));
        for k in [1e-6, 1e12] {
            let scaled = render(&lit_box(k), est.as_ref(), 8);
            for (i, (a, b)) in reference.iter().zip(&scaled).enumerate() {
                for c in 0..3 {
                    let (want, got) = (a[c] as f64 * k, b[c] as f64);
                    // f32 rounding of the emission and of every product along the path: a few ulps.
                    assert!(
                        (got - want).abs() <= 1e-5 * want.abs() + 1e-30,
                        "{name}, scale {k:e}: pixel {i} channel {c}: {got:e} vs {want:e}"
                    );
                }
            }
        }
    }
}

/// Two emitting mirrors of reflectance `r` facing each other 1 apart, large enough that no ray in
/// the narrow view escapes; the camera between them looks at one perpendicularly. Every camera ray
/// sees Le + r Le + r² Le + ... up to its depth limit.
fn mirrors(r: f32) -> Scene {
    let text = format!(
        r#"Scene(
    camera: (position: (0, 0, 0), look_at: (0, 0, -1), fov: 2, resolution: (6, 6)),
    materials: {{ "m": Mirror(reflectance: ({r:?}, {r:?}, {r:?})) }},
    shapes: [
        Rect(transform: [Scale(10000), Translate((0, 0, -0.5))], material: "m", emission: (1, 1, 1)),
        Rect(transform: [Scale(10000), RotateY(180), Translate((0, 0, 0.5))], material: "m", emission: (1, 1, 1)),
    ],
)"#
    );
    load_scene_str(&text, Path::new("."), "mirrors.ron").unwrap()
}

/// Σ_{k=0}^{depth} r^k: radiance of paths with up to `depth` reflections (Le = 1).
fn series(r: f64, depth: u32) -> f64 {
    if depth == u32::MAX {
        1.0 / (1.0 - r)
    } else {
        (1.0 - r.powi(depth as i32 + 1)) / (1.0 - r)
    }
}

fn check_mirrors(name: &str, est: &dyn PixelEstimator, r: f32, depth: u32, spp: u32, batches: u32) {
    let scene = mirrors(r);
    let stats = batch_stats(&scene, est, spp, batches, 21);
    let (m, se) = mean_luminance(&stats);
    let want = series(r as f64, depth);
    let z = normal_quantile_upper(ALPHA / 2.0);
    println!("{name}, r = {r}, depth {depth}: mean {m:.4} +- {se:.4}, geometric series {want:.4}");
    assert!(m.is_finite() && se.is_finite());
    assert!(
        (m - want).abs() <= z * se + 1e-4 * want,
        "{name}, r = {r}, depth {depth}: mean {m} +- {se}, expected {want}"
    );
}

#[test]
fn between_parallel_mirrors_the_path_tracer_sums_the_geometric_series() {
    // r = 0.999: depth 1000 gives 632.5, unlimited 1000; paths average 1000 bounces.
    let pt = |max_depth| PathTracer { settings: PtSettings { max_depth, ..PtSettings::default() } };
    check_mirrors("pt", &pt(1000), 0.999, 1000, 8, 12);
    check_mirrors("pt", &pt(u32::MAX), 0.999, u32::MAX, 8, 12);
}

#[test]
fn between_parallel_mirrors_bdpt_sums_the_geometric_series() {
    // BDPT has no Russian roulette: its walks end when the throughput underflows, so r = 0.5 keeps
    // them short (about 150 bounces); the series is then 2 for both limits.
    let bdpt = |max_depth| Bdpt { settings: BdptSettings { max_depth } };
    check_mirrors("bdpt", &bdpt(1000), 0.5, 1000, 2, 8);
    check_mirrors("bdpt", &bdpt(u32::MAX), 0.5, u32::MAX, 2, 8);
}
