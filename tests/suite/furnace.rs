//! White furnace: inside a closed diffuse enclosure of albedo a that emits Le everywhere, every
//! camera ray sees exactly Le / (1 - a).

use crate::common::{assert_chi2, camera, chi2_against, pixel_stats};
use crate::ALPHA;
use glam::{DVec3, Mat4, Vec3};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Diffuse, Material};
use pathspace::scene::{RenderSettings, Scene, SceneBuilder};

const ALBEDO: Vec3 = Vec3::new(0.5, 0.3, 0.8);
const LE: Vec3 = Vec3::new(1.0, 2.0, 0.5);

fn exact() -> DVec3 {
    (LE / (Vec3::ONE - ALBEDO)).as_dvec3()
}

fn sphere_furnace() -> Scene {
    let mut b = SceneBuilder::new();
    let m = b.add_material(Material::Diffuse(Diffuse { albedo: ALBEDO }));
    b.add_sphere(Vec3::ZERO, 1.0, m, LE, true);
    b.build(camera(Vec3::new(0.2, 0.1, 0.3), Vec3::new(0.0, 0.0, -1.0), 90.0, 8, 8), RenderSettings::default())
}

fn cube_furnace() -> Scene {
    let mut b = SceneBuilder::new();
    let m = b.add_material(Material::Diffuse(Diffuse { albedo: ALBEDO }));
    use std::f32::consts::FRAC_PI_2;
    let faces = [
        Mat4::from_translation(Vec3::Z),
        Mat4::from_translation(-Vec3::Z) * Mat4::from_rotation_x(std::f32::consts::PI),
        Mat4::from_translation(Vec3::X) * Mat4::from_rotation_y(FRAC_PI_2),
        Mat4::from_translation(-Vec3::X) * Mat4::from_rotation_y(-FRAC_PI_2),
        Mat4::from_translation(Vec3::Y) * Mat4::from_rotation_x(-FRAC_PI_2),
        Mat4::from_translation(-Vec3::Y) * Mat4::from_rotation_x(FRAC_PI_2),
    ];
    let tris: Vec<_> = faces.iter().flat_map(|&f| crate::common::rect(f)).collect();
    b.add_triangles(tris, m, LE, true);
    b.build(camera(Vec3::new(0.3, -0.2, 0.1), Vec3::new(1.0, 0.5, -1.0), 100.0, 8, 8), RenderSettings::default())
}

fn check(name: &str, scene: &Scene) {
    let pt = PathTracer { settings: PtSettings { max_depth: u32::MAX, rr_depth: 3, ..PtSettings::default() } };
    let stats = pixel_stats(scene, &pt, 4000, 1);
    for c in 0..3 {
        assert_chi2(&format!("{name} furnace, channel {c}"), chi2_against(&stats, c, |_| exact()), ALPHA);
    }
}

#[test]
fn sphere_furnace_converges_to_le_over_one_minus_albedo() {
    check("sphere", &sphere_furnace());
}

#[test]
fn cube_furnace_converges_to_le_over_one_minus_albedo() {
    check("cube", &cube_furnace());
}

#[test]
fn furnace_mean_is_within_its_standard_error() {
    let pt = PathTracer { settings: PtSettings { max_depth: u32::MAX, rr_depth: 3, ..PtSettings::default() } };
    let stats = pixel_stats(&sphere_furnace(), &pt, 4000, 9);
    let n = stats.mean.len() as f64;
    let mean = stats.mean.iter().fold(DVec3::ZERO, |a, &b| a + b) / n;
    let se = (stats.var.iter().fold(DVec3::ZERO, |a, &b| a + b) / (n * n)).powf(0.5);
    let z = (mean - exact()) / se;
    println!("furnace mean {mean} exact {} z {z}", exact());
    let crit = crate::common::normal_quantile_upper(ALPHA / 2.0);
    assert!(z.abs().max_element() < crit, "mean {mean} vs {} (z = {z})", exact());
}
