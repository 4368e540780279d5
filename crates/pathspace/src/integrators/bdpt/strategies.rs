//! Debug images: the light each strategy (s, t) carries, MIS-weighted and unweighted, so anyone can
//! see which strategy renders which effect. The weighted images of all strategies sum to the
//! bidirectional image of the same depths, sample for sample (the same seeds are used). With
//! manifold sampling on ([`ManifoldBdpt`]), BDPT's strategies leave out the manifold class and one
//! more image, s = t = 0, holds the manifold estimate; the sum is then the image of `bdpt` with
//! manifold sampling.

use super::{Bdpt, ManifoldBdpt, StrategyRecord};
use crate::color::{is_finite, Rgb};
use crate::film::Film;
use crate::integrators::{run_bands, Progress, SampleOutput};
use crate::sampling::{pixel_seed, IndependentSampler, SeedDomain};
use crate::scene::Scene;
use glam::{DVec3, Vec2};

/// The images of one strategy.
#[derive(Clone, Debug)]
pub struct StrategyImages {
    /// Light vertices.
    pub s: usize,
    /// Camera vertices.
    pub t: usize,
    /// MIS-weighted contribution (what the strategy adds to the bidirectional image).
    pub weighted: Film,
    /// Unweighted contribution (the strategy on its own, an unbiased image of its depth where it can
    /// sample the light).
    pub unweighted: Film,
}

/// Every strategy (s, t) with t >= 1 and depth s + t - 2 <= `max_depth`, except (1, 1).
pub fn strategy_list(max_depth: u32) -> Vec<(usize, usize)> {
    let mut v = Vec::new();
    for d in 0..=max_depth as usize {
        for s in 0..=d + 1 {
            let t = d + 2 - s;
            if t >= 1 && !(s == 1 && t == 1) {
                v.push((s, t));
            }
        }
    }
    v
}

struct BandOut {
    sums: Vec<Vec<[DVec3; 2]>>,
    splats: Vec<(usize, usize, Vec2, Rgb)>,
    dropped: Vec<u64>,
}

/// Renders `spp` samples per pixel of `bdpt` (a [`Bdpt`], or a [`ManifoldBdpt`] whose manifold
/// estimate gets the image s = t = 0; depth limited to `max_depth`) into one weighted and one
/// unweighted film per strategy; the films hold sums over the samples (scale by 1/spp for the
/// image) and count the non-finite values they dropped. None when cancelled.
pub fn render_strategy_images(
    scene: &Scene,
    bdpt: impl Into<ManifoldBdpt>,
    max_depth: u32,
    spp: u32,
    seed: u64,
    progress: &Progress,
) -> Option<Vec<StrategyImages>> {
    let ManifoldBdpt { bdpt, manifold } = bdpt.into();
    let bdpt = Bdpt { settings: super::BdptSettings { max_depth: bdpt.settings.max_depth.min(max_depth) } };
    let mut list = strategy_list(bdpt.settings.max_depth);
    if manifold.enabled && !scene.casters.is_empty() {
        list.push((0, 0));
    }
    let index = |s: usize, t: usize| list.iter().position(|&st| st == (s, t));
    let (w, h) = (scene.camera.width, scene.camera.height);
    let bands = run_bands(w, h, spp, progress, |y0, y1| {
        let n = ((y1 - y0) * w) as usize;
        let mut out = BandOut {
            sums: vec![vec![[DVec3::ZERO; 2]; n]; list.len()],
            splats: Vec::new(),
            dropped: vec![0; list.len()],
        };
        let mut scratch = SampleOutput::default();
        for y in y0..y1 {
            for x in 0..w {
                let pixel = y as u64 * w as u64 + x as u64;
                let local = ((y - y0) * w + x) as usize;
                for k in 0..spp {
                    let mut sampler = IndependentSampler::new(pixel_seed(seed, SeedDomain::PixelSample, pixel, k));
                    scratch.splats.clear();
                    let record = &mut |r: StrategyRecord| {
                        let Some(i) = index(r.s, r.t) else { return };
                        let (wv, uv) = (r.l * r.weight, r.l);
                        if !(is_finite(wv) && is_finite(uv)) {
                            out.dropped[i] += 1;
                        } else if r.t == 1 {
                            out.splats.push((i, 0, r.raster, wv));
                            out.splats.push((i, 1, r.raster, uv));
                        } else {
                            out.sums[i][local][0] += wv.as_dvec3();
                            out.sums[i][local][1] += uv.as_dvec3();
                        }
                    };
                    bdpt.estimate_recorded_partitioned(scene, (x, y), &mut sampler, &mut scratch, (manifold, record));
                }
            }
        }
        out
    })?;
    let mut films: Vec<[Film; 2]> = list.iter().map(|_| [Film::new(w, h), Film::new(w, h)]).collect();
    for (b, band) in bands.into_iter().enumerate() {
        let y0 = b as u32 * crate::integrators::BAND_HEIGHT;
        for (i, sums) in band.sums.iter().enumerate() {
            for kind in 0..2 {
                let row: Vec<DVec3> = sums.iter().map(|p| p[kind]).collect();
                films[i][kind].add_row_sums(y0, &row);
            }
        }
        for (i, kind, p, v) in band.splats {
            films[i][kind].add_splat_filtered(&scene.camera.filter, p, v);
        }
        for (i, &d) in band.dropped.iter().enumerate() {
            films[i][0].add_dropped(d);
        }
    }
    Some(
        list.iter()
            .zip(films)
            .map(|(&(s, t), [weighted, unweighted])| StrategyImages { s, t, weighted, unweighted })
            .collect(),
    )
}
