//! Shading normals that disagree with the geometry neither leak light through a surface nor create
//! energy.

use crate::common::{camera, normal_quantile_upper, pixel_stats, rect};
use crate::ALPHA;
use glam::{DVec3, Mat4, Vec3};
use pathspace::color::Rgb;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::lights::{Light, PointLight};
use pathspace::materials::{Diffuse, Material};
use pathspace::scene::{RenderSettings, Scene, SceneBuilder};

/// Vertex normals tilted by about 60 degrees, differently at each vertex.
fn tilted(tris: Vec<([Vec3; 3], Option<[Vec3; 3]>)>) -> Vec<([Vec3; 3], Option<[Vec3; 3]>)> {
    tris.into_iter()
        .enumerate()
        .map(|(k, (p, _))| {
            let ng = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
            let tangent = (p[1] - p[0]).normalize();
            let n = [0.0f32, 2.1, 4.2].map(|phase| {
                let dir = tangent * (phase + k as f32).cos() + ng.cross(tangent) * (phase + k as f32).sin();
                (ng * 0.5 + dir * 0.866).normalize()
            });
            (p, Some(n))
        })
        .collect()
}

#[test]
fn light_behind_a_surface_never_leaks_through_tilted_normals() {
    let mut b = SceneBuilder::new();
    let m = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(0.8) }));
    b.add_triangles(tilted(rect(Mat4::from_scale(Vec3::splat(5.0)))), m, Rgb::ZERO, false);
    // The light is under the plane; the camera looks at the plane from above.
    b.add_light(Light::Point(PointLight { position: Vec3::new(0.0, 0.0, -0.5), intensity: Rgb::splat(100.0) }));
    let scene = b.build(camera(Vec3::new(0.0, 0.5, 2.0), Vec3::ZERO, 60.0, 16, 16), RenderSettings::default());
    let pt = PathTracer { settings: PtSettings::default() };
    let stats = pixel_stats(&scene, &pt, 64, 5);
    let max = stats.mean.iter().fold(0.0f64, |m, v| m.max(v.max_element()));
    assert_eq!(max, 0.0, "light leaked through the plane");
}

fn tilted_furnace(albedo: f32, le: f32) -> Scene {
    let mut b = SceneBuilder::new();
    let m = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(albedo) }));
    use std::f32::consts::{FRAC_PI_2, PI};
    let faces = [
        Mat4::from_translation(Vec3::Z) * Mat4::from_rotation_x(PI),
        Mat4::from_translation(-Vec3::Z),
        Mat4::from_translation(Vec3::X) * Mat4::from_rotation_y(-FRAC_PI_2),
        Mat4::from_translation(-Vec3::X) * Mat4::from_rotation_y(FRAC_PI_2),
        Mat4::from_translation(Vec3::Y) * Mat4::from_rotation_x(FRAC_PI_2),
        Mat4::from_translation(-Vec3::Y) * Mat4::from_rotation_x(-FRAC_PI_2),
    ];
    let tris: Vec<_> = faces.iter().flat_map(|&f| rect(f)).collect();
    b.add_triangles(tilted(tris), m, Rgb::splat(le), false);
    b.build(camera(Vec3::new(0.1, 0.2, 0.0), Vec3::new(0.3, -1.0, -1.0), 100.0, 8, 8), RenderSettings::default())
}

#[test]
fn tilted_normals_in_a_furnace_never_gain_energy() {
    let (albedo, le) = (0.7, 1.0);
    let pt = PathTracer { settings: PtSettings { max_depth: u32::MAX, rr_depth: 3, ..PtSettings::default() } };
    let stats = pixel_stats(&tilted_furnace(albedo, le), &pt, 2000, 4);
    let n = stats.mean.len() as f64;
    let mean = stats.mean.iter().fold(DVec3::ZERO, |a, &v| a + v).x / n;
    let se = (stats.var.iter().fold(DVec3::ZERO, |a, &v| a + v).x / (n * n)).sqrt();
    let bound = le as f64 / (1.0 - albedo as f64);
    let z = (mean - bound) / se;
    println!("tilted furnace: mean {mean:.4} bound {bound:.4} z {z:.2}");
    assert!(z < normal_quantile_upper(ALPHA), "energy gained: mean {mean} above {bound} (z = {z:.2})");
}
