//! The evaluation seam that Metropolis chains run on: a path evaluated from a stream of independent
//! numbers (full bidirectional, one multiplexed strategy per depth, or unidirectional) gives an
//! unbiased image when its splats are averaged and scaled by the pixel count.

use crate::common::{assert_agree, cornell, pixel_stats, CornellExtras, PixelStats};
use crate::ALPHA;
use glam::{DVec3, Mat4};
use pathspace::film::Film;
use pathspace::integrators::bdpt::{evaluate_full, evaluate_strategy, BdptSettings, PathContribution};
use pathspace::integrators::pt::{self, PathTracer, PtSettings};
use pathspace::materials::{Glass, Material};
use pathspace::sampling::{pixel_seed, IndependentSampler};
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
                let mut s = IndependentSampler::new(pixel_seed(77, b as u64, k));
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
        CornellExtras {
            sphere: Some(Material::Glass(Glass { ior: 1.5, tint: pathspace::color::Rgb::ONE })),
            ..CornellExtras::default()
        },
        8,
        8,
    )
}

fn reference(scene: &Scene) -> PixelStats {
    let pt = PathTracer { settings: PtSettings { max_depth: DEPTH, ..PtSettings::default() } };
    pixel_stats(scene, &pt, 20_000, 5).blocks(2)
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
            let mut sd = IndependentSampler::new(pixel_seed(d as u64, s.next_u32() as u64, 1));
            all.splats.extend(evaluate_strategy(&scene, d, None, &mut sd).splats);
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
