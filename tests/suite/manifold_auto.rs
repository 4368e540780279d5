//! Manifold sampling per light (`ManifoldMode::Auto`): in a scene with a small light that Auto
//! gives to manifold sampling and a large one it leaves to the integrators' own strategies, the
//! path tracer and BDPT with manifold sampling equal themselves without it per 2x2 block
//! (chi-square over the blocks' z-scores, variances measured, significance `ALPHA`), so every caustic
//! path is counted once whichever light it ends on; and the estimates the manifold counters charge
//! to the other light are the share that light's choice probability predicts.

use crate::common::{assert_agree, batch_stats, camera, pixel_stats, rect};
use crate::ALPHA;
use glam::{Mat4, Vec3};
use pathspace::color::Rgb;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings, ManifoldBdpt};
use pathspace::integrators::manifold::{ManifoldMode, ManifoldSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{PixelEstimator, SampleOutput};
use pathspace::materials::{Diffuse, Glass, Material};
use pathspace::sampling::{pixel_seed, IndependentSampler, SeedDomain};
use pathspace::scene::{RenderSettings, Scene, SceneBuilder};

const DEPTH: u32 = 5;

/// A glass sphere on a floor under two square lamps facing down: light 0, 0.15 across and 1.73 from
/// the sphere (size over distance 0.12: Auto's), and light 1, 0.8 across and 1.21 from it (0.93:
/// left to the strategies). Both cast a caustic through the sphere onto the floor.
fn two_lamps() -> Scene {
    let mut b = SceneBuilder::new();
    let grey = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(0.6) }));
    let glass = b.add_material(Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE }));
    let floor = Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2) * Mat4::from_scale(Vec3::splat(2.0));
    b.add_triangles(rect(floor), grey, Rgb::ZERO, false);
    b.add_sphere(Vec3::new(0.0, 0.5, 0.0), 0.4, glass, Rgb::ZERO, false);
    let lamp = |at: Vec3, half: f32| {
        Mat4::from_translation(at)
            * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2)
            * Mat4::from_scale(Vec3::splat(half))
    };
    b.add_triangles(rect(lamp(Vec3::new(0.3, 2.6, 0.2), 0.075)), grey, Rgb::splat(800.0), false);
    b.add_triangles(rect(lamp(Vec3::new(-0.5, 2.0, -0.3), 0.4)), grey, Rgb::splat(20.0), false);
    b.build(camera(Vec3::new(0.0, 1.6, 2.0), Vec3::new(0.0, 0.25, 0.0), 55.0, 12, 12), RenderSettings::default())
}

fn pt(manifold: ManifoldSettings) -> PathTracer {
    PathTracer { settings: PtSettings { max_depth: DEPTH, manifold, ..PtSettings::default() } }
}

fn bdpt() -> Bdpt {
    Bdpt { settings: BdptSettings { max_depth: DEPTH } }
}

#[test]
fn auto_takes_the_small_lamp_and_leaves_the_large_one() {
    let scene = two_lamps();
    let auto = ManifoldSettings::resolve(ManifoldMode::Auto, &scene);
    assert!(auto.enabled && auto.covers(&scene, 0) && !auto.covers(&scene, 1));
    let on = ManifoldSettings::resolve(ManifoldMode::On, &scene);
    assert!(on.covers(&scene, 0) && on.covers(&scene, 1));
    assert!(!ManifoldSettings::resolve(ManifoldMode::Off, &scene).enabled);
}

#[test]
fn path_tracer_with_manifold_sampling_per_light_equals_it_without() {
    let scene = two_lamps();
    let auto = ManifoldSettings::resolve(ManifoldMode::Auto, &scene);
    let plain = pixel_stats(&scene, &pt(ManifoldSettings::off()), 4000, 31).blocks(2);
    let sms = pixel_stats(&scene, &pt(auto), 800, 32).blocks(2);
    assert_agree("pt vs pt + manifold (Auto), two lamps", &plain, &sms, ALPHA);
}

#[test]
fn bdpt_with_manifold_sampling_per_light_equals_it_without() {
    let scene = two_lamps();
    let auto = ManifoldSettings::resolve(ManifoldMode::Auto, &scene);
    let a = batch_stats(&scene, &bdpt(), 24, 40, 33).blocks(2);
    let b = batch_stats(&scene, &ManifoldBdpt { bdpt: bdpt(), manifold: auto }, 12, 40, 34).blocks(2);
    assert_agree("bdpt vs bdpt + manifold (Auto), two lamps", &a, &b, ALPHA);
}

#[test]
fn estimates_on_the_lamp_auto_leaves_out_are_counted_as_such() {
    // Light choice is in proportion to power, so of n manifold estimates a binomial share p1 picks
    // the large lamp, and the counters must charge exactly those to `other_light`.
    let scene = two_lamps();
    let auto = ManifoldSettings::resolve(ManifoldMode::Auto, &scene);
    let est = pt(auto);
    let mut out = SampleOutput::default();
    let mut counters = pathspace::integrators::manifold::ManifoldCounters::default();
    for k in 0..2000u32 {
        let mut sampler = IndependentSampler::new(pixel_seed(35, SeedDomain::PixelSample, 66, k));
        out.rays = Default::default();
        est.estimate(&scene, 6, 6, &mut sampler, &mut out);
        counters += out.rays.manifold;
    }
    let (n, p1) = (counters.estimates as f64, scene.light_distribution.pmf(1) as f64);
    let z = (counters.other_light as f64 - n * p1) / (n * p1 * (1.0 - p1)).sqrt();
    println!("{} of {n} estimates on the large lamp, expected {:.1} (z = {z:.2})", counters.other_light, n * p1);
    assert!(n > 1000.0 && z.abs() < crate::common::normal_quantile_upper(ALPHA / 2.0), "z = {z}");
}
