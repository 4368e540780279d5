//! Indices of refraction at the extremes: 1.0001, 4, 1/1.5 (a sphere in air) and an air bubble inside
//! glass. Non-absorbing glass inside a uniformly emitting enclosure leaves the furnace value unchanged;
//! beyond the critical angle the glass reflects everything; and glass of index 1 is invisible to
//! BDPT and MLT as well as to the path tracer.

use crate::common::{
    assert_agree, assert_chi2, batch_stats, camera, chi2_against, cube, mlt_session, pixel_stats, rect, run_stats,
};
use crate::ALPHA;
use glam::{Mat4, Vec2, Vec3};
use metropolis::{MltSettings, MltTarget};
use pathspace::color::Rgb;
use pathspace::film::Film;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, Progress};
use pathspace::materials::{fresnel_dielectric, Diffuse, Glass, Material, TransportMode};
use pathspace::scene::{RenderSettings, Scene, SceneBuilder};

const LE: Vec3 = Vec3::new(1.0, 2.0, 0.5);

fn glass(ior: f32) -> Material {
    Material::Glass(Glass { ior, tint: Rgb::ONE })
}

/// Adds a glass object to a scene.
type AddObject = Box<dyn Fn(&mut SceneBuilder)>;

/// The glass objects tested, by name.
fn objects() -> Vec<(&'static str, AddObject)> {
    vec![
        (
            "sphere of index 1.0001",
            Box::new(|b: &mut SceneBuilder| {
                let m = b.add_material(glass(1.0001));
                b.add_sphere(Vec3::ZERO, 1.0, m, Rgb::ZERO, false);
            }),
        ),
        (
            "cube of index 4",
            Box::new(|b: &mut SceneBuilder| {
                let m = b.add_material(glass(4.0));
                let xf = Mat4::from_rotation_y(0.5) * Mat4::from_rotation_x(0.3) * Mat4::from_scale(Vec3::splat(0.7));
                b.add_triangles(cube(xf), m, Rgb::ZERO, false);
            }),
        ),
        (
            "sphere of index 1/1.5 in air",
            Box::new(|b: &mut SceneBuilder| {
                let m = b.add_material(glass(1.0 / 1.5));
                b.add_sphere(Vec3::ZERO, 1.0, m, Rgb::ZERO, false);
            }),
        ),
        (
            "air bubble (1/1.5) in a glass sphere (1.5)",
            Box::new(|b: &mut SceneBuilder| {
                let outer = b.add_material(glass(1.5));
                let inner = b.add_material(glass(1.0 / 1.5));
                b.add_sphere(Vec3::ZERO, 1.0, outer, Rgb::ZERO, false);
                b.add_sphere(Vec3::new(0.2, 0.1, 0.0), 0.5, inner, Rgb::ZERO, false);
            }),
        ),
    ]
}

/// A diffuse sphere of albedo `albedo` and radius 5 emitting LE on both sides, with `object` inside
/// and the camera looking at it.
fn furnace(albedo: f32, object: &dyn Fn(&mut SceneBuilder)) -> Scene {
    let mut b = SceneBuilder::new();
    let wall = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(albedo) }));
    b.add_sphere(Vec3::ZERO, 5.0, wall, LE, true);
    object(&mut b);
    b.build(camera(Vec3::new(0.3, 0.4, 3.0), Vec3::ZERO, 35.0, 8, 8), RenderSettings::default())
}

#[test]
fn extremes_glass_of_any_index_leaves_the_grey_furnace_unchanged() {
    // Walls of albedo 1/2 emitting LE: every ray sees LE / (1 - 1/2) whatever glass it crosses.
    let pt = PathTracer { settings: PtSettings { max_depth: u32::MAX, rr_depth: 3, ..PtSettings::default() } };
    let exact = (LE * 2.0).as_dvec3();
    for (k, (name, object)) in objects().into_iter().enumerate() {
        let stats = pixel_stats(&furnace(0.5, object.as_ref()), &pt, 3000, 40 + k as u64);
        for c in 0..3 {
            assert_chi2(&format!("grey furnace, {name}, channel {c}"), chi2_against(&stats, c, |_| exact), ALPHA);
        }
    }
}

#[test]
fn extremes_glass_of_any_index_leaves_the_white_furnace_at_the_emission() {
    // Black walls emitting LE: a camera path crosses glass and ends on a wall, so every sample is LE
    // times the product of its weights through the glass, which is 1 up to f32 rounding (no Russian
    // roulette: it would turn a weight of 1 - 1e-7 into a rare zero). Reflection and transmission
    // each weigh exactly their share, and 1/eta² on the way in cancels eta² on the way out.
    let pt = PathTracer { settings: PtSettings { max_depth: 200, rr_depth: u32::MAX, ..PtSettings::default() } };
    let bdpt = Bdpt { settings: BdptSettings { max_depth: 200 } };
    for (name, object) in objects() {
        let scene = furnace(0.0, object.as_ref());
        let stats = pixel_stats(&scene, &pt, 256, 7);
        let n = 256f64;
        for (i, (m, v)) in stats.mean.iter().zip(&stats.var).enumerate() {
            // Relative error of a few hundred f32 roundings along the longest paths.
            let (err, sd) = ((*m - LE.as_dvec3()).abs() / LE.as_dvec3(), (*v * n).powf(0.5) / LE.as_dvec3());
            assert!(err.max_element() < 1e-5 && sd.max_element() < 1e-5, "pt, {name}, pixel {i}: {m} (sd {sd})");
        }
        let mut film = Film::new(8, 8);
        render_pass(&scene, &bdpt, 7, 0, 64, &mut film, &Progress::default()).unwrap();
        assert_eq!(film.dropped(), 0);
        for (i, p) in film.image(1.0 / 64.0, 1.0 / 64.0).iter().enumerate() {
            let err = ((*p - LE) / LE).abs().max_element();
            assert!(err < 1e-5, "bdpt, {name}, pixel {i}: {p} vs {LE}");
        }
    }
}

/// Directions at polar angle `theta` (radians) on the side `below`, at a few azimuths.
fn dirs(theta: f64, below: bool) -> Vec<Vec3> {
    [0.3f64, 2.0, 4.4]
        .iter()
        .map(|phi| {
            let (s, c) = theta.sin_cos();
            Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, if below { -c as f32 } else { c as f32 })
        })
        .collect()
}

#[test]
fn extremes_total_internal_reflection_reflects_everything() {
    for ior in [1.0001f32, 1.5, 4.0, 1.0 / 1.5] {
        // Light goes from the denser side: inside (below) when ior > 1, outside when ior < 1.
        let below = ior > 1.0;
        let critical = (1.0 / ior.max(1.0 / ior) as f64).asin();
        let materials = [glass(ior), Material::rough_glass(0.0, ior), Material::rough_glass(1e-4, ior)];
        for m in &materials {
            for theta in [critical + 1e-3, 0.5 * (critical + std::f64::consts::FRAC_PI_2), 89.99f64.to_radians()] {
                for wo in dirs(theta, below) {
                    assert_eq!(fresnel_dielectric(wo.z, ior), 1.0, "ior {ior}, theta {theta}: R < 1");
                    for k in 0..=1000 {
                        let uc = (k as f32 / 1000.0).min(1.0 - f32::EPSILON);
                        for mode in [TransportMode::Radiance, TransportMode::Importance] {
                            let s = m.sample(wo, uc, Vec2::splat(0.5), mode).expect("TIR always reflects");
                            assert!(s.delta && s.eta == 1.0 && s.pdf.0 == 1.0, "ior {ior} wo {wo} uc {uc}: {s:?}");
                            assert_eq!(s.wi, Vec3::new(-wo.x, -wo.y, wo.z), "ior {ior}: not the mirror direction");
                            let weight = s.f.x * s.wi.z.abs() / s.pdf.0;
                            assert!((weight - 1.0).abs() <= f32::EPSILON, "ior {ior} wo {wo}: weight {weight}");
                        }
                    }
                }
            }
            // Just inside the critical angle, some of the light is transmitted: the test can tell.
            let wo = dirs(critical - 1e-2, below)[0];
            let transmitted = (0..1000).any(|k| {
                let s = m.sample(wo, k as f32 / 1000.0, Vec2::splat(0.5), TransportMode::Radiance);
                s.is_some_and(|s| s.wi.z * wo.z < 0.0)
            });
            assert!(transmitted, "ior {ior}: nothing transmitted inside the critical angle");
        }
    }
}

/// A diffuse floor under a light facing down (which the camera cannot see), with `sphere` (if any)
/// between them. Only the floor scatters (the light's own surface is black), so every path has at
/// most one diffuse bounce and two crossings of the sphere on each side of it: depth 5 holds them
/// all, with the sphere and without.
fn floor_scene(sphere: Option<Material>, w: u32, h: u32) -> Scene {
    let mut b = SceneBuilder::new();
    let white = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(0.8) }));
    let black = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::ZERO }));
    use std::f32::consts::FRAC_PI_2;
    b.add_triangles(
        rect(Mat4::from_rotation_x(-FRAC_PI_2) * Mat4::from_scale(Vec3::splat(5.0))),
        white,
        Rgb::ZERO,
        false,
    );
    let light = Mat4::from_translation(Vec3::new(0.3, 2.0, -0.2))
        * Mat4::from_rotation_x(FRAC_PI_2)
        * Mat4::from_scale(Vec3::splat(0.4));
    b.add_triangles(rect(light), black, Rgb::splat(8.0), false);
    if let Some(m) = sphere {
        let m = b.add_material(m);
        b.add_sphere(Vec3::new(0.1, 0.6, 0.2), 0.5, m, Rgb::ZERO, false);
    }
    b.build(camera(Vec3::new(0.0, 1.2, 3.0), Vec3::new(0.0, 0.4, 0.0), 40.0, w, h), RenderSettings::default())
}

const FLOOR_DEPTH: u32 = 5;

#[test]
fn extremes_glass_of_index_one_is_invisible_to_bdpt() {
    let bdpt = Bdpt { settings: BdptSettings { max_depth: FLOOR_DEPTH } };
    let with = batch_stats(&floor_scene(Some(glass(1.0)), 16, 16), &bdpt, 8, 16, 1).blocks(2);
    let without = batch_stats(&floor_scene(None, 16, 16), &bdpt, 8, 16, 2).blocks(2);
    assert_agree("bdpt, ior 1 sphere vs no sphere", &with, &without, ALPHA);
}

#[test]
fn extremes_glass_of_index_one_is_invisible_to_mlt() {
    // Whole Metropolis images: the direct pass (depths 0 and 1) plus the chains (depths 2 and more,
    // which without the sphere carry nothing: the bootstrap then finds no light).
    let settings = MltSettings { mutations_per_pixel: 512, chains: 64, bootstrap: 4000, ..MltSettings::default() };
    let run = |sphere, seed: u64| {
        let scene = floor_scene(sphere, 8, 8);
        let images: Vec<Vec<Rgb>> = (0..16u64)
            .map(|k| {
                // The session's direct pass holds 512 samples per pixel (one per mutation per pixel);
                // without light for the chains it renders the direct pass alone.
                let s = MltSettings { seed: seed + k, ..settings };
                mlt_session(&scene, MltTarget::Multiplexed, FLOOR_DEPTH, &s, true).image()
            })
            .collect();
        run_stats(&images, 8, 8).blocks(2)
    };
    assert_agree("mlt, ior 1 sphere vs no sphere", &run(Some(glass(1.0)), 1), &run(None, 100), ALPHA);
}
