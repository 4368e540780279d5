//! The evaluation seam that Metropolis chains run on: a path evaluated from a stream of independent
//! numbers (full bidirectional, one multiplexed strategy per depth, or unidirectional) gives an
//! unbiased image when its splats are averaged and scaled by the pixel count.

use crate::common::{
    assert_agree, cornell, mean_luminance, pixel_stats, shared_pixel_stats, CornellExtras, PixelStats,
};
use crate::ALPHA;
use glam::{DVec3, Mat4};
use metropolis::{SpecularHits, CHAIN_PATHS, DIRECT_PATHS, PT_CHAIN_PATHS};
use pathspace::color::Rgb;
use pathspace::film::Film;
use pathspace::integrators::bdpt::{
    evaluate_full, evaluate_full_from, evaluate_strategy, BdptSettings, PathContribution,
};
use pathspace::integrators::pt::{self, PathTracer, PtSettings};
use pathspace::integrators::{PathClass, PixelEstimator};
use pathspace::materials::{Glass, Material, RoughConductor};
use pathspace::sampling::{pixel_seed, IndependentSampler, SeedDomain};
use pathspace::scene::Scene;
use rayon::prelude::*;

const DEPTH: u32 = 4;

/// Per-pixel statistics of `batches` images, each from `per_batch` evaluations of `eval`.
fn seam_stats(
    scene: &Scene,
    per_batch: u64,
    batches: u32,
    eval: impl Fn(&mut IndependentSampler) -> PathContribution + Sync,
) -> PixelStats {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let npix = (w * h) as f64;
    let images: Vec<Vec<DVec3>> = (0..batches)
        .into_par_iter()
        .map(|b| {
            let mut film = Film::new(w, h);
            for k in 0..per_batch {
                let mut s = IndependentSampler::new(pixel_seed(77, SeedDomain::PixelSample, b as u64, k as u32));
                let c = eval(&mut s);
                for (p, v) in c.splats {
                    film.add_splat(p, v);
                }
            }
            assert_eq!(film.dropped(), 0);
            film.image(0.0, npix / per_batch as f64).iter().map(|v| v.as_dvec3()).collect()
        })
        .collect();
    let n = (w * h) as usize;
    let bf = batches as f64;
    let mean: Vec<DVec3> = (0..n).map(|i| images.iter().map(|im| im[i]).sum::<DVec3>() / bf).collect();
    let var = (0..n)
        .map(|i| images.iter().map(|im| (im[i] - mean[i]) * (im[i] - mean[i])).sum::<DVec3>() / (bf - 1.0) / bf)
        .collect();
    PixelStats { width: w, height: h, mean, var, batches: Some(batches) }
}

fn scene() -> Scene {
    cornell(
        Mat4::IDENTITY,
        CornellExtras { sphere: Some(Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE })), ..CornellExtras::default() },
        8,
        8,
    )
}

fn reference(scene: &Scene) -> PixelStats {
    let pt = PathTracer { settings: PtSettings { max_depth: DEPTH, ..PtSettings::default() } };
    shared_pixel_stats(scene, &pt, 20_000, 5).blocks(2)
}

#[test]
fn full_bidirectional_evaluation_is_unbiased() {
    let scene = scene();
    let settings = BdptSettings { max_depth: DEPTH };
    let a = seam_stats(&scene, 64 * 64, 40, |s| evaluate_full(&scene, &settings, s)).blocks(2);
    assert_agree("evaluate_full vs pt", &a, &reference(&scene), ALPHA);
}

#[test]
fn multiplexed_strategies_summed_over_depths_are_unbiased() {
    let scene = scene();
    let a = seam_stats(&scene, 64 * 160, 40, |s| {
        // One independent strategy choice per depth; their sum estimates every depth at once.
        let mut all = PathContribution::default();
        for d in 0..=DEPTH {
            let mut sd = IndependentSampler::new(pixel_seed(d as u64, SeedDomain::PixelSample, s.next_u32() as u64, 1));
            all.splats.extend(evaluate_strategy(&scene, d, None, PathClass::All, &mut sd).splats);
        }
        all
    })
    .blocks(2);
    assert_agree("multiplexed evaluate_strategy vs pt", &a, &reference(&scene), ALPHA);
}

#[test]
fn unidirectional_evaluation_is_unbiased() {
    let scene = scene();
    let settings = PtSettings { max_depth: DEPTH, ..PtSettings::default() };
    let a = seam_stats(&scene, 64 * 256, 40, |s| pt::evaluate(&scene, &settings, s)).blocks(2);
    assert_agree("pt::evaluate vs pt", &a, &reference(&scene), ALPHA);
}

/// The Cornell box of [`scene`] with a sphere of `sphere` instead of the glass one.
fn scene_with(sphere: Material) -> Scene {
    cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(sphere), ..CornellExtras::default() }, 8, 8)
}

/// Spheres through or in which the camera sees the light along a specular prefix: glass, and a
/// metal smooth enough to be a mirror (below the smooth threshold of the microfacet model).
fn specular_spheres() -> [(&'static str, Material); 2] {
    [
        ("glass", Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE })),
        ("smooth metal", Material::RoughConductor(RoughConductor::new(1e-4, Rgb::splat(0.9)))),
    ]
}

/// Two independent estimates added.
fn sum(a: &PixelStats, b: &PixelStats) -> PixelStats {
    PixelStats {
        width: a.width,
        height: a.height,
        mean: a.mean.iter().zip(&b.mean).map(|(x, y)| *x + *y).collect(),
        var: a.var.iter().zip(&b.var).map(|(x, y)| *x + *y).collect(),
        batches: a.batches.into_iter().chain(b.batches).min(),
    }
}

#[test]
fn specular_prefix_paths_and_the_rest_add_up_to_the_image() {
    // Metropolis renders the specular-prefix paths in its direct pass (the path tracer) and the
    // rest in its chains; each chain target restricted to the rest, plus the direct pass, must be
    // the path tracer's whole image.
    let pt_of = |paths, min_depth| PathTracer {
        settings: PtSettings { max_depth: DEPTH, min_depth, paths, ..PtSettings::default() },
    };
    for (name, sphere) in specular_spheres() {
        let scene = scene_with(sphere);
        let reference = reference(&scene);
        let prefix = pixel_stats(&scene, &pt_of(DIRECT_PATHS, 0), 20_000, 6).blocks(2);
        // The test has power only if the specular-prefix paths beyond direct lighting carry light.
        let (deep, deep_err) = mean_luminance(&pixel_stats(&scene, &pt_of(DIRECT_PATHS, 2), 20_000, 7));
        let (all, _) = mean_luminance(&reference);
        println!("{name}: specular-prefix paths of depth 2 and more carry {:.2}% of the light", 100.0 * deep / all);
        assert!(deep > 20.0 * deep_err && deep > 0.01 * all, "{name}: {deep} +- {deep_err} of {all}");
        // The bidirectional targets' direct pass also holds the specular hits (the floor lit by the
        // light seen in or through the sphere), which must carry light too.
        let hits = SpecularHits { max_depth: DEPTH, manifold: Default::default() };
        let hits = pixel_stats(&scene, &hits, 20_000, 9).blocks(2);
        let (lit, lit_err) = mean_luminance(&hits);
        println!("{name}: specular hits carry {:.2}% of the light", 100.0 * lit / all);
        assert!(lit > 5.0 * lit_err, "{name}: hits {lit} +- {lit_err} of {all}");
        // The glass sphere's hits (1.8% of the light) give the comparisons below their power.
        assert!(name != "glass" || lit > 0.01 * all, "{name}: hits {lit} of {all}");
        let direct = sum(&prefix, &hits);

        let multiplexed = seam_stats(&scene, 64 * 160, 40, |s| {
            let mut all = PathContribution::default();
            for d in 0..=DEPTH {
                let mut sd = IndependentSampler::new(pixel_seed(d as u64, SeedDomain::PixelSample, s.next_u32() as u64, 1));
                all.splats.extend(evaluate_strategy(&scene, d, None, CHAIN_PATHS, &mut sd).splats);
            }
            all
        });
        assert_agree(
            &format!("{name}: direct pass + multiplexed rest"),
            &sum(&direct, &multiplexed.blocks(2)),
            &reference,
            ALPHA,
        );

        let settings = BdptSettings { max_depth: DEPTH };
        let full = seam_stats(&scene, 64 * 64, 40, |s| evaluate_full_from(&scene, &settings, 0, CHAIN_PATHS, s));
        assert_agree(
            &format!("{name}: direct pass + full bidirectional rest"),
            &sum(&direct, &full.blocks(2)),
            &reference,
            ALPHA,
        );

        // The path tracer's target keeps the specular hits: its direct pass is the prefix alone.
        let rest = PtSettings { max_depth: DEPTH, paths: PT_CHAIN_PATHS, ..PtSettings::default() };
        let uni = seam_stats(&scene, 64 * 256, 40, |s| pt::evaluate(&scene, &rest, s));
        assert_agree(
            &format!("{name}: direct pass + unidirectional rest"),
            &sum(&prefix, &uni.blocks(2)),
            &reference,
            ALPHA,
        );
    }
}

#[test]
fn bidirectional_and_path_traced_specular_prefix_paths_agree() {
    // The specular-prefix part of full bidirectional samples (all strategies minus those the chains
    // keep, on the same numbers) against the path tracer's, from depth 2 on, where the two classify
    // differently built paths (a camera path that hits the light, next-event estimation). A large
    // light gives every strategy its share.
    let settings = BdptSettings { max_depth: DEPTH };
    let tracer = PathTracer {
        settings: PtSettings { max_depth: DEPTH, min_depth: 2, paths: DIRECT_PATHS, ..PtSettings::default() },
    };
    for (name, sphere) in specular_spheres() {
        let extras = CornellExtras { sphere: Some(sphere), light_half_size: 0.5 };
        let scene = cornell(Mat4::IDENTITY, extras, 8, 8);
        let bidirectional = seam_stats(&scene, 64 * 64, 40, |s| {
            let mut rest_sampler = s.clone();
            let mut c = evaluate_full_from(&scene, &settings, 2, PathClass::All, s);
            let rest = evaluate_full_from(&scene, &settings, 2, PathClass::Remainder, &mut rest_sampler);
            c.splats.extend(rest.splats.into_iter().map(|(p, v)| (p, -v)));
            c
        });
        let traced = pixel_stats(&scene, &tracer, 20_000, 8).blocks(2);
        let (m, e) = mean_luminance(&traced);
        assert!(m > 20.0 * e, "{name}: the specular-prefix paths of depth 2 and more must carry light: {m} +- {e}");
        assert_agree(&format!("{name}: specular-prefix paths, bdpt vs pt"), &bidirectional.blocks(2), &traced, ALPHA);
    }
}

#[test]
fn the_path_tracer_splits_each_sample_exactly() {
    // Every path-traced sample is the sum of its specular-prefix part and its remainder: the walk
    // of the direct pass stops only where no specular-prefix path can follow.
    for (name, sphere) in specular_spheres() {
        let scene = scene_with(sphere);
        let tracer = |paths| PathTracer { settings: PtSettings { max_depth: 8, paths, ..PtSettings::default() } };
        let (all, direct, rest) = (tracer(PathClass::All), tracer(DIRECT_PATHS), tracer(PT_CHAIN_PATHS));
        let (mut both_lit, mut samples) = (0, 0);
        for y in 0..8 {
            for x in 0..8 {
                for k in 0..400 {
                    let value = |est: &PathTracer| {
                        let mut s = IndependentSampler::new(pixel_seed(3, SeedDomain::PixelSample, (y * 8 + x) as u64, k));
                        let mut out = pathspace::integrators::SampleOutput::default();
                        est.estimate(&scene, x, y, &mut s, &mut out);
                        out.value
                    };
                    let (a, d, r) = (value(&all), value(&direct), value(&rest));
                    let tol = 1e-5 * (d.max_element() + r.max_element()) + 1e-12;
                    assert!(
                        (a - (d + r)).abs().max_element() <= tol,
                        "{name} pixel ({x}, {y}) sample {k}: {a:?} != {d:?} + {r:?}"
                    );
                    both_lit += u32::from(d.max_element() > 0.0 && r.max_element() > 0.0);
                    samples += 1;
                }
            }
        }
        println!("{name}: {both_lit} of {samples} samples carry light of both classes");
        assert!(both_lit > samples / 20, "{name}: too few samples with both classes to test the split");
    }
}
