//! `caustic render --integrator bdpt --strategies DIR`: one image per bidirectional strategy, and
//! with manifold sampling on (the scene's `render.manifold` or `--manifold`) one more,
//! `manifold_weighted.exr` (and `manifold_unweighted.exr`, the same), of the manifold estimate that
//! renders the paths the strategies then leave out.

use anyhow::{Context, Result};
use pathspace::color::Rgb;
use pathspace::film::{write_exr, write_png};
use pathspace::integrators::bdpt::{render_strategy_images, ManifoldBdpt};
use pathspace::integrators::Progress;
use pathspace::scene::Scene;
use std::path::Path;
use std::time::Instant;

/// Deepest strategies written.
const MAX_DEBUG_DEPTH: u32 = 5;

/// What to render and where to write it.
#[derive(Debug)]
pub struct Outputs<'a> {
    /// Samples per pixel.
    pub spp: u32,
    /// Render seed.
    pub seed: u64,
    /// Folder of the strategy images.
    pub dir: &'a Path,
    /// The EXR of their sum (its PNG beside it).
    pub output: &'a Path,
    /// Exposure of the PNGs in stops.
    pub exposure: f32,
}

/// Renders the strategy images and writes them into `out.dir`, with their sum to `out.output`.
pub fn run(scene: &Scene, bdpt: &ManifoldBdpt, out: &Outputs, pool: &rayon::ThreadPool) -> Result<()> {
    let Outputs { spp, seed, dir, output, exposure } = *out;
    let (w, h) = (scene.camera.width, scene.camera.height);
    let start = Instant::now();
    let progress = Progress::default();
    let images = pool
        .install(|| render_strategy_images(scene, bdpt, MAX_DEBUG_DEPTH, spp, seed, &progress))
        .context("the strategy render was cancelled")?;
    let scale = 1.0 / spp as f64;
    let mut total = vec![Rgb::ZERO; (w * h) as usize];
    let mut dropped = 0;
    for im in &images {
        for (kind, film) in [("weighted", &im.weighted), ("unweighted", &im.unweighted)] {
            let px = film.image(scale, scale);
            let name = if (im.s, im.t) == (0, 0) { "manifold".to_string() } else { format!("s{}_t{}", im.s, im.t) };
            let path = dir.join(format!("{name}_{kind}.exr"));
            write_exr(&path, w, h, &px)?;
            write_png(&path.with_extension("png"), w, h, &px, exposure)?;
            if kind == "weighted" {
                for (t, p) in total.iter_mut().zip(&px) {
                    *t += *p;
                }
            }
            dropped += film.dropped();
        }
    }
    write_exr(output, w, h, &total)?;
    write_png(&output.with_extension("png"), w, h, &total, exposure)?;
    eprintln!(
        "wrote {} strategy images (depth <= {}, weighted and unweighted) to {} in {:.2} s; their sum to {}",
        images.len() * 2,
        bdpt.bdpt.settings.max_depth.min(MAX_DEBUG_DEPTH),
        dir.display(),
        start.elapsed().as_secs_f64(),
        output.display()
    );
    eprintln!("  dropped non-finite samples: {dropped}");
    Ok(())
}
