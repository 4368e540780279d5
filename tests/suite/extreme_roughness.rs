//! Roughness at the extremes and grazing glass: rough conductors and rough glass of roughness 0 and
//! 1e-4 render exactly the images of Mirror and Glass (they fall back to the delta lobes below
//! alpha 1e-3); at roughness 1 they create no energy in a furnace; and a glass slab seen at 89.99°
//! from its normal leaves a furnace unchanged.
//!
//! (GGX sampling, density and evaluation at 89.99° and at cosines down to 1e-7 are checked for
//! finiteness by pathspace's material tests, `finite_everywhere`.)

use crate::common::{
    assert_agree, assert_chi2, camera, chi2_against, cornell, cube, mlt_chains_image, normal_quantile_upper,
    pixel_stats, CornellExtras,
};
use crate::ALPHA;
use glam::{DVec3, Mat4, Vec3};
use metropolis::{MltSettings, MltTarget};
use pathspace::color::Rgb;
use pathspace::film::Film;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, PixelEstimator, Progress};
use pathspace::materials::{Diffuse, Glass, Material, Mirror};
use pathspace::scene::{RenderSettings, Scene, SceneBuilder};

fn render(scene: &Scene, est: &dyn PixelEstimator) -> Film {
    let mut film = Film::new(scene.camera.width, scene.camera.height);
    render_pass(scene, est, 5, 0, 16, &mut film, &Progress::default()).unwrap();
    assert_eq!(film.dropped(), 0);
    film
}

#[test]
fn extremes_roughness_0_and_1e_minus_4_render_the_mirror_and_glass_images_bit_for_bit() {
    let box_with = |m| cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(m), light_half_size: 0.4 }, 16, 16);
    // Schlick's Fresnel with F0 = 1 is exactly 1, the mirror's reflectance.
    let pairs = [
        (
            Material::Mirror(Mirror { reflectance: Rgb::ONE }),
            [0.0, 1e-4].map(|a| Material::rough_conductor(a, Rgb::ONE)),
        ),
        (Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE }), [0.0, 1e-4].map(|a| Material::rough_glass(a, 1.5))),
    ];
    let pt = PathTracer { settings: PtSettings { max_depth: 6, ..PtSettings::default() } };
    let bdpt = Bdpt { settings: BdptSettings { max_depth: 6 } };
    let settings =
        MltSettings { mutations_per_pixel: 8, chains: 16, bootstrap: 1000, seed: 3, ..MltSettings::default() };
    for (smooth, rough) in pairs {
        let reference = box_with(smooth);
        let (a_pt, a_bdpt) = (render(&reference, &pt), render(&reference, &bdpt));
        let a_mlt = mlt_chains_image(&reference, MltTarget::Multiplexed, 6, &settings).0;
        for m in rough {
            let scene = box_with(m);
            let what = format!("{m:?} against {smooth:?}");
            let b_pt = render(&scene, &pt);
            assert_eq!(a_pt.sample_sums(), b_pt.sample_sums(), "pt: {what}");
            let b_bdpt = render(&scene, &bdpt);
            assert_eq!(a_bdpt.sample_sums(), b_bdpt.sample_sums(), "bdpt: {what}");
            assert_eq!(a_bdpt.splat_sums(), b_bdpt.splat_sums(), "bdpt splats: {what}");
            assert_eq!(a_mlt, mlt_chains_image(&scene, MltTarget::Multiplexed, 6, &settings).0, "mlt: {what}");
        }
    }
}

const LE: Vec3 = Vec3::new(1.0, 2.0, 0.5);

/// A sphere of `m` inside a sphere of radius 5, of albedo `albedo`, emitting LE on both sides.
fn furnace(m: Material, albedo: f32) -> Scene {
    let mut b = SceneBuilder::new();
    let wall = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(albedo) }));
    b.add_sphere(Vec3::ZERO, 5.0, wall, LE, true);
    let m = b.add_material(m);
    b.add_sphere(Vec3::ZERO, 1.0, m, Rgb::ZERO, false);
    b.build(camera(Vec3::new(0.2, 0.5, 3.0), Vec3::ZERO, 40.0, 8, 8), RenderSettings::default())
}

#[test]
fn extremes_roughness_1_creates_no_energy_in_the_white_furnace() {
    // Black walls emitting LE: a pixel sees LE times the directional albedo of what it looks at, at
    // most LE (single scattering loses some). One-sided test of every pixel and channel, Šidák-
    // corrected; and the path tracer and BDPT (light sampling, MIS at roughness 1) agree.
    let pt = PathTracer { settings: PtSettings { max_depth: 64, ..PtSettings::default() } };
    let bdpt = Bdpt { settings: BdptSettings { max_depth: 64 } };
    for m in [Material::rough_conductor(1.0, Rgb::ONE), Material::rough_glass(1.0, 1.5)] {
        let scene = furnace(m, 0.0);
        let a = pixel_stats(&scene, &pt, 2000, 1);
        let n = (a.mean.len() * 3) as f64;
        let crit = normal_quantile_upper(1.0 - (1.0 - ALPHA).powf(1.0 / n));
        let mut darker = 0;
        for (i, (mean, var)) in a.mean.iter().zip(&a.var).enumerate() {
            for c in 0..3 {
                let excess = mean[c] - LE[c] as f64;
                // A pixel of zero variance sees the wall alone: exactly LE.
                let z = if var[c] > 0.0 { excess / var[c].sqrt() } else { excess.signum() * excess.abs() * 1e12 };
                assert!(z < crit, "{m:?}, pixel {i} channel {c}: {} exceeds {} (z = {z})", mean[c], LE[c]);
                darker += usize::from(c == 0 && z < -crit);
            }
        }
        println!("{m:?}: {darker} of {} pixels significantly below LE", a.mean.len());
        let b = crate::common::batch_stats(&scene, &bdpt, 64, 16, 2);
        assert_agree(&format!("white furnace, {m:?}, pt vs bdpt"), &a, &b, ALPHA);
    }
}

/// A glass slab of index `ior`, 1 thick and 4e4 wide with its top at y = 0, inside a sphere of
/// radius 1e5 and albedo `albedo` emitting LE; the camera 1 above the slab looks at it 89.99° from
/// its normal, through a field of 0.001°, so every camera ray meets the slab at grazing incidence
/// (about 5730 away).
fn grazing_slab(ior: f32, albedo: f32) -> Scene {
    let mut b = SceneBuilder::new();
    let wall = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(albedo) }));
    b.add_sphere(Vec3::ZERO, 1e5, wall, LE, true);
    let glass = b.add_material(Material::Glass(Glass { ior, tint: Rgb::ONE }));
    let slab = Mat4::from_translation(Vec3::new(0.0, -0.5, 0.0)) * Mat4::from_scale(Vec3::new(2e4, 0.5, 2e4));
    b.add_triangles(cube(slab), glass, Rgb::ZERO, false);
    let theta = 89.99f64.to_radians();
    let dir = DVec3::new(theta.sin(), -theta.cos(), 0.0).as_vec3();
    let pos = Vec3::new(0.0, 1.0, 0.0);
    b.build(camera(pos, pos + 1000.0 * dir, 0.001, 8, 8), RenderSettings::default())
}

#[test]
fn extremes_glass_slab_at_grazing_incidence_leaves_the_furnace_unchanged() {
    // Light that enters the slab meets its faces from inside just short of the critical angle and
    // leaves with probability about 7e-4 per bounce: paths need thousands of bounces, so neither
    // a depth limit nor Russian roulette (which may not end them) is used in the white furnace.
    // Index 4 is left out: there the inner angle is within 2e-8 of the critical one, which f32
    // cannot resolve, and the light would be trapped by total internal reflection for ever.
    for ior in [1.5] {
        // Grey walls: LE / (1 - 1/2) everywhere.
        let pt = PathTracer { settings: PtSettings { max_depth: u32::MAX, rr_depth: 3, ..PtSettings::default() } };
        let stats = pixel_stats(&grazing_slab(ior, 0.5), &pt, 2000, 8);
        for c in 0..3 {
            let what = format!("grazing slab of ior {ior}, grey furnace, channel {c}");
            assert_chi2(&what, chi2_against(&stats, c, |_| (2.0 * LE).as_dvec3()), ALPHA);
        }
        // Black walls: every sample is LE to f32 rounding, whether the glass reflects or transmits.
        let pt =
            PathTracer { settings: PtSettings { max_depth: u32::MAX, rr_depth: u32::MAX, ..PtSettings::default() } };
        let stats = pixel_stats(&grazing_slab(ior, 0.0), &pt, 256, 9);
        for (i, (m, v)) in stats.mean.iter().zip(&stats.var).enumerate() {
            let (err, sd) = ((*m - LE.as_dvec3()).abs() / LE.as_dvec3(), (*v * 256.0).powf(0.5) / LE.as_dvec3());
            assert!(err.max_element() < 1e-5 && sd.max_element() < 1e-5, "ior {ior}, pixel {i}: {m} (sd {sd})");
        }
    }
}
