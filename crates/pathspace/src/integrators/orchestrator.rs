//! Runs a pixel estimator over the image on rayon's threads.
//!
//! The image is cut into bands of rows. Each band is rendered on its own (every sample's sampler is
//! seeded by the render seed, the pixel index and the sample index), and the bands' sums and splats are
//! merged into the film in band order after the pass, so neither the thread count nor the scheduling
//! changes a single bit of the result.

use super::{PixelEstimator, RayStats, SampleOutput};
use crate::color::Rgb;
use crate::film::Film;
use crate::sampling::{pixel_seed, IndependentSampler};
use crate::scene::Scene;
use glam::{DVec3, Vec2};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Rows per band of work.
const BAND_ROWS: u32 = 2;

/// Shared progress counters and the cancel flag of a running render.
#[derive(Debug, Default)]
pub struct Progress {
    /// Pixel samples finished.
    pub samples: AtomicU64,
    /// Set to ask the render to stop; the pass under way is abandoned.
    pub cancel: AtomicBool,
}

struct Band {
    sums: Vec<DVec3>,
    splats: Vec<(Vec2, Rgb)>,
    dropped: u64,
    rays: RayStats,
}

/// Adds samples `first..first + count` of every pixel to `film`. Returns the rays traced, or None when
/// cancelled (the film is then left as it was).
pub fn render_pass(
    scene: &Scene,
    estimator: &dyn PixelEstimator,
    seed: u64,
    first: u32,
    count: u32,
    film: &mut Film,
    progress: &Progress,
) -> Option<RayStats> {
    let (w, h) = (film.width, film.height);
    let bands: Vec<u32> = (0..h.div_ceil(BAND_ROWS)).collect();
    let results: Vec<Option<Band>> = bands
        .par_iter()
        .map(|&b| {
            if progress.cancel.load(Ordering::Relaxed) {
                return None;
            }
            let y0 = b * BAND_ROWS;
            let y1 = (y0 + BAND_ROWS).min(h);
            let mut band = Band { sums: vec![DVec3::ZERO; ((y1 - y0) * w) as usize], splats: Vec::new(), dropped: 0, rays: RayStats::default() };
            let mut out = SampleOutput::default();
            for y in y0..y1 {
                for x in 0..w {
                    let pixel = y as u64 * w as u64 + x as u64;
                    let mut sum = DVec3::ZERO;
                    for s in first..first + count {
                        let mut sampler = IndependentSampler::new(pixel_seed(seed, pixel, s as u64));
                        out.value = Rgb::ZERO;
                        out.rays = RayStats::default();
                        estimator.estimate(scene, x, y, &mut sampler, &mut out);
                        band.rays += out.rays;
                        if crate::color::is_finite(out.value) {
                            sum += out.value.as_dvec3();
                        } else {
                            band.dropped += 1;
                        }
                        band.splats.append(&mut out.splats);
                    }
                    band.sums[((y - y0) * w + x) as usize] = sum;
                }
                progress.samples.fetch_add(w as u64 * count as u64, Ordering::Relaxed);
            }
            Some(band)
        })
        .collect();
    if results.iter().any(|r| r.is_none()) {
        return None;
    }
    let mut rays = RayStats::default();
    for (b, band) in results.into_iter().flatten().enumerate() {
        film.add_row_sums(b as u32 * BAND_ROWS, &band.sums);
        for (p, v) in band.splats {
            film.add_splat(p, v);
        }
        film.add_dropped(band.dropped);
        rays += band.rays;
    }
    Some(rays)
}
