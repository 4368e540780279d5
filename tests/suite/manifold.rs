//! The path tracer with specular manifold sampling against BDPT (which has no manifold sampling):
//! the same image where both converge (per block, variance measured), so the partition between
//! manifold chains and the path tracer's own light hits counts every path once; and on
//! `point-caustic` the caustic the plain path tracer cannot render.

use crate::common::{
    assert_agree, assert_same_mean, batch_stats, cornell, mean_luminance, pixel_stats, shared_batch_stats,
    CornellExtras, PixelStats,
};
use crate::point_caustic::{masked, scene as point_caustic, shadow_mask};
use crate::ALPHA;
use glam::Mat4;
use pathspace::color::Rgb;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::manifold::ManifoldSettings;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Glass, Material};
use pathspace::scene::{load_scene, load_scene_str, Scene};
use std::path::Path;

fn pt(max_depth: u32, manifold: ManifoldSettings) -> PathTracer {
    PathTracer { settings: PtSettings { max_depth, manifold, ..PtSettings::default() } }
}

fn bdpt(max_depth: u32) -> Bdpt {
    Bdpt { settings: BdptSettings { max_depth } }
}

fn shipped(name: &str, res: u32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes").join(name);
    let mut s = load_scene(&path).expect("the scene loads");
    s.camera.width = res;
    s.camera.height = res;
    s
}

#[test]
fn manifold_sampling_agrees_with_bdpt_on_cornell_caustics() {
    // The mirror and glass spheres of the shipped box; depth 4 keeps the glass-floor-glass paths
    // (which only the light hits of both estimators find) out.
    let scene = shipped("cornell-caustics.ron", 16);
    let a = batch_stats(&scene, &bdpt(4), 16, 40, 41).blocks(2);
    let b = pixel_stats(&scene, &pt(4, ManifoldSettings::on()), 600, 42).blocks(2);
    assert_agree("pt + manifold vs bdpt, cornell-caustics", &a, &b, ALPHA);
}

#[test]
fn manifold_sampling_agrees_with_bdpt_under_a_large_light() {
    let glass = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
    let extras = CornellExtras { sphere: Some(glass), light_half_size: 0.6 };
    let scene = cornell(Mat4::IDENTITY, extras, 16, 16);
    let a = batch_stats(&scene, &bdpt(5), 16, 40, 43).blocks(2);
    let b = pixel_stats(&scene, &pt(5, ManifoldSettings::on()), 500, 44).blocks(2);
    assert_agree("pt + manifold vs bdpt, glass sphere, large light", &a, &b, ALPHA);
}

/// `water-tank` with its light made 400 mm across at the same power (the largest of
/// scenes/tools/shrink_light.py's variants), large enough for BDPT to converge.
fn water_tank_under_a_large_light(res: u32) -> Scene {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let text = std::fs::read_to_string(dir.join("water-tank.ron")).expect("the scene is shipped");
    let large = text
        .replace("Scale((0.02, 0.02, 1))", "Scale((0.2, 0.2, 1))")
        .replace("emission: (4000, 3840, 3520)", "emission: (40, 38.4, 35.2)");
    assert!(large.contains("Scale((0.2, 0.2, 1))") && large.contains("(40, 38.4, 35.2)"), "the light was not found");
    let mut s = load_scene_str(&large, &dir, "water-tank.ron").expect("the scene loads");
    s.camera.width = res;
    s.camera.height = res;
    s
}

/// With the light large enough for BDPT to converge, the path tracer with manifold sampling against
/// BDPT without it: per 2x2 block and in mean luminance (which catches a small share of the light
/// counted twice or lost everywhere, below the blocks' power). BDPT's samples here are heavy-tailed,
/// so its variance comes from 160 batches (with 40, one seed's variance estimate was too small for a
/// block test at 1e-4).
#[test]
fn manifold_sampling_agrees_with_bdpt_on_water_tank_under_a_large_light() {
    // Depth 3 holds the class: the floor seen through the tank's front face, lit through the wavy
    // surface (a chain of one refraction), and the floor seen directly, lit through the water (two).
    let scene = water_tank_under_a_large_light(16);
    let a = batch_stats(&scene, &bdpt(3), 16, 160, 45);
    let b = batch_stats(&scene, &pt(3, ManifoldSettings::on()), 16, 40, 46);
    let what = "pt + manifold vs bdpt, water-tank, 400 mm light";
    assert_same_mean(what, mean_luminance(&a), mean_luminance(&b), ALPHA);
    assert_agree(what, &a.blocks(2), &b.blocks(2), ALPHA);
}

/// `point-caustic` with its point light replaced by a square area light of half size `half` and
/// the same power, large enough for the plain path tracer to find the caustic by hitting it.
fn sphere_over_floor(half: f32, res: u32) -> Scene {
    let radiance = 20.0 / (half * half * 4.0);
    let text = format!(
        "Scene(camera: (position: (0, 2.2, 3.2), look_at: (0, 0.35, 0), fov: 40, resolution: ({res}, {res})),
         materials: {{ \"floor\": Diffuse(albedo: (0.8, 0.8, 0.8)), \"glass\": Glass(ior: 1.5) }},
         shapes: [
             Rect(transform: [Scale(4), RotateX(-90)], material: \"floor\"),
             Sphere(center: (0, 1, 0), radius: 0.5, material: \"glass\"),
             Rect(transform: [Scale(({half}, {half}, 1)), RotateX(90), Translate((0.25, 3, -0.2))], material: \"floor\",
                  emission: ({radiance}, {radiance}, {radiance})),
         ],
         render: (max_depth: 8))"
    );
    pathspace::scene::load_scene_str(&text, Path::new("."), "sphere over floor").expect("the scene loads")
}

#[test]
fn manifold_sampling_takes_over_exactly_the_caustic_the_path_tracer_finds() {
    // The floor in the sphere's shadow sees the light only through the glass: there, the caustic
    // is almost all the light, so rendering it twice (or not at all) shows.
    let scene = sphere_over_floor(0.4, 24);
    // The point light's shadow (same camera): mostly in the area light's umbra.
    let mask = shadow_mask(&point_caustic(24));
    assert!(mask.iter().filter(|&&m| m).count() > 20);
    let plain = masked(&pixel_stats(&scene, &pt(8, ManifoldSettings::default()), 400, 61), &mask);
    let sms = masked(&pixel_stats(&scene, &pt(8, ManifoldSettings::on()), 100, 62), &mask);
    let z = mean_z(sms, plain);
    println!(
        "shadow region: pt {:.4} (se {:.1e}), pt + manifold {:.4} (se {:.1e}), z = {z:.2}",
        plain.0, plain.1, sms.0, sms.1
    );
    assert!(plain.0 > 20.0 * plain.1, "the path tracer must resolve the caustic here");
    assert!(z.abs() < crate::common::normal_quantile_upper(ALPHA / 2.0), "z = {z}");
}

fn mean_z(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0) / (a.1 * a.1 + b.1 * b.1).sqrt()
}

#[test]
fn manifold_sampling_renders_the_point_light_caustic() {
    let scene = point_caustic(32);
    let mask = shadow_mask(&scene);
    let plain = masked(&pixel_stats(&scene, &pt(8, ManifoldSettings::default()), 64, 51), &mask);
    let sms = masked(&pixel_stats(&scene, &pt(8, ManifoldSettings::on()), 64, 52), &mask);
    let bd = masked(&shared_batch_stats(&scene, &bdpt(8), 8, 40, 53), &mask);
    println!(
        "caustic region: pt {:.4}, pt + manifold {:.4} (se {:.1e}), bdpt {:.4} (se {:.1e})",
        plain.0, sms.0, sms.1, bd.0, bd.1
    );
    assert!(sms.0 > 5.0 * (plain.0 + 3.0 * plain.1), "manifold sampling must render the caustic");
}

/// The caustic is smaller than a pixel and diverges at its fold and on its axis, so the estimate is
/// heavy-tailed per pixel (its power over a disc holding fold and axis equals light tracing's: see
/// the manifold module's documentation): the shadow region's mean is usually low at few samples and
/// creeps up with their count. Measured: 0.355 (se 0.051, z = -2.74) at 512 samples per pixel,
/// 0.505 (se 0.090) and 0.476 (se 0.099) at 4096 (seeds 52, 152), 0.472 (se 0.041) at 16384,
/// against BDPT's 0.497 (se 0.009); hence 4096 here.
#[test]
fn manifold_sampling_agrees_with_bdpt_on_the_point_light_caustic() {
    let scene = point_caustic(32);
    let mask = shadow_mask(&scene);
    let sms_stats: PixelStats = pixel_stats(&scene, &pt(8, ManifoldSettings::on()), 4096, 52);
    let sms = masked(&sms_stats, &mask);
    let bd_stats = shared_batch_stats(&scene, &bdpt(8), 8, 40, 53);
    let bd = masked(&bd_stats, &mask);
    let z = mean_z(sms, bd);
    println!(
        "caustic region: pt + manifold {:.4} (se {:.1e}), bdpt {:.4} (se {:.1e}), z = {z:.2}",
        sms.0, sms.1, bd.0, bd.1
    );
    assert!(z.abs() < crate::common::normal_quantile_upper(ALPHA / 2.0), "caustic brightness differs: z = {z}");
    assert_agree("pt + manifold vs bdpt, point-caustic", &bd_stats.blocks(4), &sms_stats.blocks(4), ALPHA);
}

/// A floor (y = 0) under a specular plane at y = 1 (`spec`, facing `facing`, a RotateX angle) and a
/// square light of half size 0.3 centred at `light` facing `light_facing`, seen from between them.
fn floor_under_plane(spec: &str, facing: i32, light: (f32, f32, f32), light_facing: i32, res: u32) -> Scene {
    let (lx, ly, lz) = light;
    let text = format!(
        "Scene(camera: (position: (0, 0.7, 2.5), look_at: (0.4, 0, 0), fov: 45, resolution: ({res}, {res})),
         materials: {{ \"floor\": Diffuse(albedo: (0.8, 0.8, 0.8)), \"spec\": {spec} }},
         shapes: [
             Rect(transform: [Scale(4), RotateX(-90)], material: \"floor\"),
             Rect(transform: [Scale(4), RotateX({facing}), Translate((0, 1, 0))], material: \"spec\"),
             Rect(transform: [Scale((0.3, 0.3, 1)), RotateX({light_facing}), Translate(({lx}, {ly}, {lz}))],
                  material: \"floor\", emission: (4, 4, 4)),
         ],
         render: (max_depth: 3))"
    );
    pathspace::scene::load_scene_str(&text, Path::new("."), "floor under a plane").expect("the scene loads")
}

/// The floor lit only through one specular vertex (a mirror ceiling over a light facing it; a glass
/// plane under a light above it): every light path the plain path tracer finds there ends with the
/// chain manifold sampling renders, so dropping those hits from it must leave its image unchanged,
/// and counting them twice (or not at all) doubles (or removes) the light. Also checks the path
/// tracer's reflect-or-refract choice at glass against the manifold estimate's Fresnel weights.
#[test]
fn manifold_sampling_counts_the_mirrored_and_refracted_light_once() {
    let cases = [
        ("flat mirror", floor_under_plane("Mirror(reflectance: (0.9, 0.9, 0.9))", 90, (0.8, 0.5, 0.0), -90, 16)),
        ("flat glass", floor_under_plane("Glass(ior: 1.5)", -90, (0.8, 2.0, 0.0), 90, 16)),
    ];
    for (i, (name, scene)) in cases.iter().enumerate() {
        let plain = pixel_stats(scene, &pt(3, ManifoldSettings::default()), 400, 70 + i as u64);
        let sms = pixel_stats(scene, &pt(3, ManifoldSettings::on()), 100, 80 + i as u64);
        let (a, b) = (mean_luminance(&plain), mean_luminance(&sms));
        let z = mean_z(b, a);
        println!("{name}: pt {:.4} (se {:.1e}), pt + manifold {:.4} (se {:.1e}), z = {z:.2}", a.0, a.1, b.0, b.1);
        assert!(a.0 > 20.0 * a.1, "{name}: the path tracer must resolve the light here");
        assert!(z.abs() < crate::common::normal_quantile_upper(ALPHA / 2.0), "{name}: z = {z}");
        assert_agree(&format!("pt + manifold vs pt, {name}"), &plain.blocks(2), &sms.blocks(2), ALPHA);
    }
}
