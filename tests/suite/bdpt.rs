//! Bidirectional path tracing against the path tracer: the full estimator, each strategy alone, and
//! light tracing alone converge to the same images.

use crate::common::{assert_agree, batch_stats, cornell, mean_luminance, pixel_stats, CornellExtras, PixelStats};
use crate::ALPHA;
use glam::Mat4;
use pathspace::color::Rgb;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{PixelEstimator, SampleOutput};
use pathspace::materials::Material;
use pathspace::sampling::Sampler;
use pathspace::scene::Scene;

/// The bidirectional estimator restricted to the strategies `keep` accepts, weighted or not.
pub struct Strategies<F: Fn(usize, usize) -> bool + Sync> {
    pub bdpt: Bdpt,
    pub keep: F,
    pub weighted: bool,
}

impl<F: Fn(usize, usize) -> bool + Sync> PixelEstimator for Strategies<F> {
    fn estimate(&self, scene: &Scene, x: u32, y: u32, sampler: &mut dyn Sampler, out: &mut SampleOutput) {
        let mut value = Rgb::ZERO;
        let mut splats = Vec::new();
        let mut scratch = SampleOutput::default();
        self.bdpt.estimate_recorded(scene, x, y, sampler, &mut scratch, &mut |r| {
            if (self.keep)(r.s, r.t) {
                let v = if self.weighted { r.l * r.weight } else { r.l };
                if r.t == 1 {
                    splats.push((r.raster, v));
                } else {
                    value += v;
                }
            }
        });
        out.value = value;
        out.splats = splats;
        out.rays += scratch.rays;
    }
}

fn pt(max_depth: u32, min_depth: u32) -> PathTracer {
    PathTracer { settings: PtSettings { max_depth, min_depth, ..PtSettings::default() } }
}

fn bdpt(max_depth: u32) -> Bdpt {
    Bdpt { settings: BdptSettings { max_depth } }
}

fn diffuse_box() -> Scene {
    cornell(Mat4::IDENTITY, CornellExtras::default(), 16, 16)
}

fn assert_mean_luminance_close(what: &str, a: &PixelStats, b: &PixelStats, rel: f64) {
    let (ma, sa) = mean_luminance(a);
    let (mb, sb) = mean_luminance(b);
    let se = (sa * sa + sb * sb).sqrt();
    println!("{what}: mean luminance {ma:.5} vs {mb:.5} (se {sa:.2e} and {sb:.2e}, {:.3}%)", 100.0 * (ma / mb - 1.0));
    // The measurement must be able to resolve the tolerance, and the difference must be within it.
    assert!(se < 0.25 * rel * mb, "{what}: too noisy to check {rel} (se {se})");
    assert!((ma - mb).abs() < rel * mb, "{what}: mean luminance {ma} vs {mb}");
    let z = (ma - mb) / se;
    assert!(
        z.abs() < crate::common::normal_quantile_upper(ALPHA / 2.0),
        "{what}: means differ significantly (z = {z:.2})"
    );
}

#[test]
fn bdpt_matches_the_path_tracer_on_the_diffuse_box() {
    let scene = diffuse_box();
    let a = batch_stats(&scene, &bdpt(5), 16, 40, 1);
    let b = pixel_stats(&scene, &pt(5, 0), 2000, 2);
    assert_agree("bdpt vs pt, diffuse box", &a, &b, ALPHA);
}

#[test]
fn bdpt_and_the_path_tracer_agree_on_mean_luminance() {
    // The image mean needs many samples but no resolution: 4 x 4 pixels.
    let scenes = [
        ("diffuse box", CornellExtras::default()),
        (
            "rough conductor",
            CornellExtras {
                sphere: Some(Material::rough_conductor(0.3, Rgb::new(0.9, 0.7, 0.5))),
                ..CornellExtras::default()
            },
        ),
        ("rough glass", CornellExtras { sphere: Some(Material::rough_glass(0.2, 1.5)), ..CornellExtras::default() }),
    ];
    for (name, extras) in scenes {
        let scene = cornell(Mat4::IDENTITY, extras, 4, 4);
        // Light seen directly is left out of both (its pixel-edge noise is large and identical in
        // kind); every path of depth 1 to 5 is compared.
        let est = Strategies { bdpt: bdpt(5), keep: |s, t| s + t > 2, weighted: true };
        let a = batch_stats(&scene, &est, 2000, 40, 21);
        let b = pixel_stats(&scene, &pt(5, 1), 250_000, 22);
        assert_mean_luminance_close(&format!("bdpt vs pt, {name}"), &a, &b, 0.005);
    }
}

#[test]
fn bdpt_matches_the_path_tracer_with_rough_materials() {
    for m in [Material::rough_conductor(0.3, Rgb::new(0.9, 0.7, 0.5)), Material::rough_glass(0.2, 1.5)] {
        let scene = cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(m), ..CornellExtras::default() }, 16, 16);
        let a = batch_stats(&scene, &bdpt(5), 16, 40, 3).blocks(2);
        let b = pixel_stats(&scene, &pt(5, 0), 3000, 4).blocks(2);
        assert_agree(&format!("bdpt vs pt, {m:?}"), &a, &b, ALPHA);
    }
}

#[test]
fn each_strategy_alone_matches_the_path_tracer_of_its_depth() {
    // A larger light, so that s = 0 (the camera path hitting the light by itself) finds it often enough
    // for its per-block means to be near normal.
    let scene = cornell(Mat4::IDENTITY, CornellExtras { light_half_size: 0.6, ..CornellExtras::default() }, 16, 16);
    for depth in 1..=3usize {
        let reference = pixel_stats(&scene, &pt(depth as u32, depth as u32), 3000, 10 + depth as u64);
        for s in 0..=depth + 1 {
            let t = depth + 2 - s;
            let est = Strategies { bdpt: bdpt(depth as u32), keep: move |a, b| a == s && b == t, weighted: false };
            let a = batch_stats(&scene, &est, 16, 40, 100 + s as u64);
            // Unweighted strategies are noisy where they are poor; 4 x 4 blocks keep the normal
            // approximation.
            assert_agree(
                &format!("strategy ({s}, {t}) alone vs pt depth {depth}"),
                &a.blocks(4),
                &reference.blocks(4),
                ALPHA,
            );
        }
    }
}

#[test]
fn light_tracing_alone_matches_the_path_tracer() {
    let scene = diffuse_box();
    let est = Strategies { bdpt: bdpt(5), keep: |_, t| t == 1, weighted: false };
    let a = batch_stats(&scene, &est, 16, 40, 7);
    // Light tracing cannot see the light itself (depth 0), so the path tracer skips it too.
    let b = pixel_stats(&scene, &pt(5, 1), 2000, 8);
    assert_agree("light tracing vs pt", &a, &b, ALPHA);
}

#[test]
fn strategy_images_sum_to_the_bidirectional_image() {
    use pathspace::film::Film;
    use pathspace::integrators::bdpt::{render_strategy_images, strategy_list};
    use pathspace::integrators::{render_pass, Progress};
    let scene = cornell(
        Mat4::IDENTITY,
        CornellExtras {
            sphere: Some(Material::Glass(pathspace::materials::Glass { ior: 1.5, tint: Rgb::ONE })),
            ..CornellExtras::default()
        },
        12,
        12,
    );
    let b = bdpt(4);
    let images = render_strategy_images(&scene, &b, 5, 4, 9, &Progress::default()).unwrap();
    assert_eq!(images.len(), strategy_list(4).len());
    let mut film = Film::new(12, 12);
    render_pass(&scene, &b, 9, 0, 4, &mut film, &Progress::default()).unwrap();
    let reference = film.image(0.25, 0.25);
    let mut sum = vec![Rgb::ZERO; reference.len()];
    for im in &images {
        for (s, p) in sum.iter_mut().zip(im.weighted.image(0.25, 0.25)) {
            *s += p;
        }
    }
    // The same samples, summed in another order: equal up to float rounding.
    for (i, (a, r)) in sum.iter().zip(&reference).enumerate() {
        assert!((*a - *r).abs().max_element() <= 1e-4 * r.max_element().max(1e-3), "pixel {i}: {a} vs {r}");
    }
    assert!(reference.iter().any(|p| p.max_element() > 0.0));
}

#[test]
fn light_tracing_through_a_thin_lens_matches_the_path_tracer() {
    let mut scene = diffuse_box();
    scene.camera.lens_radius = 0.15;
    scene.camera.focus_distance = 3.0;
    let est = Strategies { bdpt: bdpt(3), keep: |_, t| t == 1, weighted: false };
    let a = batch_stats(&scene, &est, 16, 40, 31);
    let b = pixel_stats(&scene, &pt(3, 1), 2000, 32);
    assert_agree("light tracing vs pt, thin lens", &a, &b, ALPHA);
    let full = batch_stats(&scene, &bdpt(3), 16, 40, 33);
    let b0 = pixel_stats(&scene, &pt(3, 0), 2000, 34);
    assert_agree("bdpt vs pt, thin lens", &full, &b0, ALPHA);
}
