//! A light of area 1e-10 with the power of a normal one (radiance 1e6 times higher) lights the
//! Cornell box as a light of the same power 1e6 times larger at the same spot does, for the path
//! tracer, BDPT and MLT, with no sample lost to overflow.

use crate::common::{
    assert_agree, assert_same_mean, batch_stats, cornell_camera, cornell_walls, mean_luminance, pixel_stats, rect,
};
use crate::ALPHA;
use glam::{Mat4, Vec3};
use metropolis::{render_targets, Bootstrap, MltSettings, MltTarget};
use pathspace::color::Rgb;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Diffuse, Material};
use pathspace::scene::{RenderSettings, Scene};

const DEPTH: u32 = 4;

/// Area (in f64) of triangles as stored in f32: what the renderer integrates over.
fn area(tris: &[([Vec3; 3], Option<[Vec3; 3]>)]) -> f64 {
    tris.iter().map(|(p, _)| 0.5 * (p[1] - p[0]).as_dvec3().cross((p[2] - p[0]).as_dvec3()).length()).sum()
}

/// The Cornell box lit by a square of half side `half` facing the ceiling from half-way up, so
/// that the camera (below it) sees only its back; its radiance makes its power that of a square of
/// half side 0.01 with radiance 50.
fn box_with_light(half: f32, w: u32, h: u32) -> (Scene, f64) {
    let mut b = cornell_walls(Mat4::IDENTITY);
    let black = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::ZERO }));
    let square = |half: f32| {
        rect(
            Mat4::from_translation(Vec3::new(0.1, 0.5, -0.2))
                * Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2)
                * Mat4::from_scale(Vec3::new(half, half, 1.0)),
        )
    };
    let (tris, normal) = (square(half), area(&square(0.01)));
    let a = area(&tris);
    b.add_triangles(tris, black, Rgb::splat((50.0 * normal / a) as f32), false);
    (b.build(cornell_camera(Mat4::IDENTITY, w, h), RenderSettings::default()), a)
}

#[test]
fn extremes_a_light_of_area_1e_minus_10_gives_the_brightness_of_a_normal_one() {
    let (tiny, a) = box_with_light(5e-6, 16, 16);
    assert!((a - 1e-10).abs() < 1e-12, "area {a:e}");
    let (normal, _) = box_with_light(0.01, 16, 16);
    // A light 0.02 wide half a box away from the nearest wall differs from a point by (0.01/0.5)²,
    // well below the noise here.
    let pt = PathTracer { settings: PtSettings { max_depth: DEPTH, ..PtSettings::default() } };
    let reference = pixel_stats(&normal, &pt, 2000, 1);
    let want = mean_luminance(&reference);

    let pt_tiny = pixel_stats(&tiny, &pt, 2000, 2);
    assert_same_mean("pt, tiny light vs normal light", mean_luminance(&pt_tiny), want, ALPHA);
    assert_agree("pt, tiny light vs normal light", &pt_tiny.blocks(2), &reference.blocks(2), ALPHA);

    let bdpt = batch_stats(&tiny, &Bdpt { settings: BdptSettings { max_depth: DEPTH } }, 16, 16, 3);
    assert_same_mean("bdpt, tiny light vs normal light", mean_luminance(&bdpt), want, ALPHA);
    assert_agree("bdpt, tiny light vs normal light", &bdpt.blocks(2), &reference.blocks(2), ALPHA);

    // MLT: the chains' image has mean b (checked in extreme_metropolis.rs), the direct pass adds
    // depths 0 and 1; their sum against the path tracer's mean, each with its standard error.
    let settings = MltSettings { bootstrap: 40_000, seed: 4, ..MltSettings::default() };
    let boot = Bootstrap::new(&render_targets(&tiny, MltTarget::Multiplexed, DEPTH), &settings).unwrap();
    assert_eq!(boot.invalid, 0);
    let (d, d_se) = mean_luminance(&pixel_stats(&tiny, &metropolis::direct::direct_estimator(DEPTH), 2000, 5));
    let (b, b_se) = (boot.b.mean, boot.b.std_error);
    assert_same_mean("mlt's b + direct pass, tiny light vs normal light", (b + d, b_se.hypot(d_se)), want, ALPHA);
}
