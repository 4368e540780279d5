//! The manifold class rendered by chains of its own (`manifold_pass: Chains`) against the path
//! tracer with manifold sampling, on `scenes/point-caustic.ron` at 8 x 8 pixels: independent
//! Metropolis renders (each with its own bootstrap, chains and direct pass) against path-traced
//! batches, in 2 x 2 blocks of pixels (a chain deposits along its walk, so neighbouring pixels of
//! one render are correlated, blocks far less), in luminance (the scene is grey). Each block's z is
//! the difference of the two means over the standard error measured from the renders' and the
//! batches' spreads; the sum of z² over the blocks is chi-square with one degree of freedom per
//! block, its expectation inflated by Student's nu / (nu - 2) for variances estimated from nu + 1
//! renders, tested at [`SIGNIFICANCE`]. Broken on purpose (the class target dropped, so nothing
//! renders the class), it failed with chi2 257 over 16 blocks (p = 2e-38; the mean 0.245 against
//! 0.313).

use crate::render::{manifold, Budget, Session, SessionConfig};
use crate::{ManifoldPass, MltSettings};
use glam::DVec3;
use pathspace::color::LUMINANCE_WEIGHTS;
use pathspace::film::Film;
use pathspace::integrators::manifold::ManifoldSettings;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, Progress};
use pathspace::scene::Scene;
use pathspace::stats::{chi2_sf, SIGNIFICANCE};

const DEPTH: u32 = 8;
const BLOCK: usize = 2;

fn point_caustic(res: u32) -> Scene {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/point-caustic.ron");
    let mut s = pathspace::scene::load_scene(&path).expect("point-caustic.ron loads");
    s.camera.width = res;
    s.camera.height = res;
    s
}

/// Per-block means of an image of width `w` (channels in f64).
fn blocks(image: &[pathspace::color::Rgb], w: usize) -> Vec<DVec3> {
    let h = image.len() / w;
    let (bw, bh) = (w / BLOCK, h / BLOCK);
    let mut out = vec![DVec3::ZERO; bw * bh];
    for (i, p) in image.iter().enumerate() {
        let (x, y) = (i % w / BLOCK, i / w / BLOCK);
        out[y * bw + x] += p.as_dvec3() / (BLOCK * BLOCK) as f64;
    }
    out
}

/// Mean and variance of the mean, per block, over independent images' blocks.
fn spread(runs: &[Vec<DVec3>]) -> (Vec<DVec3>, Vec<DVec3>) {
    let n = runs.len() as f64;
    let mean: Vec<DVec3> = (0..runs[0].len()).map(|b| runs.iter().map(|r| r[b]).sum::<DVec3>() / n).collect();
    let var = (0..runs[0].len())
        .map(|b| runs.iter().map(|r| (r[b] - mean[b]) * (r[b] - mean[b])).sum::<DVec3>() / ((n - 1.0) * n))
        .collect();
    (mean, var)
}

fn mlt_blocks(scene: &Scene, pass: ManifoldPass, runs: u64) -> Vec<Vec<DVec3>> {
    let pixels = (scene.camera.width * scene.camera.height) as u64;
    (0..runs)
        .map(|k| {
            let settings = MltSettings {
                mutations_per_pixel: 128,
                chains: 64,
                bootstrap: 4000,
                seed: 7100 + k,
                manifold_pass: pass,
                ..MltSettings::default()
            };
            let config = SessionConfig { manifold: manifold::settings(true), ..SessionConfig::new(settings, DEPTH) };
            let s = Session::render(scene, config, Budget::Mutations(settings.total_mutations(pixels))).unwrap();
            assert_eq!(s.chains_result().sums.dropped(), 0);
            assert_eq!(s.direct().dropped(), 0);
            blocks(&s.image(), scene.camera.width as usize)
        })
        .collect()
}

fn pt_blocks(scene: &Scene, spp: u32, batches: u64) -> Vec<Vec<DVec3>> {
    let pt = PathTracer {
        settings: PtSettings { max_depth: DEPTH, manifold: ManifoldSettings::on(), ..PtSettings::default() },
    };
    let (w, h) = (scene.camera.width, scene.camera.height);
    (0..batches)
        .map(|b| {
            let mut film = Film::new(w, h);
            render_pass(scene, &pt, 7200 + b, 0, spp, &mut film, &Progress::default()).unwrap();
            assert_eq!(film.dropped(), 0);
            blocks(&film.image(1.0 / spp as f64, 1.0 / spp as f64), w as usize)
        })
        .collect()
}

#[test]
fn chains_of_the_manifold_class_reproduce_the_path_tracer_with_manifold_sampling() {
    let scene = point_caustic(8);
    let (runs, batches) = (16, 40);
    let (m, mv) = spread(&mlt_blocks(&scene, ManifoldPass::Chains, runs));
    let (r, rv) = spread(&pt_blocks(&scene, 32, batches));
    let nu = (runs.min(batches) - 1) as f64;
    let inflation = nu / (nu - 2.0);
    let lum = |v: &DVec3| v.dot(LUMINANCE_WEIGHTS);
    let mean = |v: &[DVec3]| v.iter().map(lum).sum::<f64>() / v.len() as f64;
    println!("point-caustic, mlt with the class in chains {:.4}, pt with manifold sampling {:.4}", mean(&m), mean(&r));
    let (mut chi2, mut dof) = (0.0, 0usize);
    for b in 0..m.len() {
        // The luminance's variance from the channels' (the scene is grey: they are one).
        let var = lum(&mv[b]) + lum(&rv[b]);
        if var > 0.0 {
            chi2 += (lum(&m[b]) - lum(&r[b])).powi(2) / var;
            dof += 1;
        }
    }
    let p = chi2_sf(chi2 / inflation, dof as f64);
    println!("chi2 {chi2:.1} over {dof} blocks (p = {p:.3e})");
    assert!(dof >= 12, "too few blocks carry light: {dof}");
    assert!(p > SIGNIFICANCE, "chi2 {chi2:.1} over {dof} blocks, p = {p:.3e} < {SIGNIFICANCE:.1e}");
}
