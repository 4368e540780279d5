//! Where an image's error lies: per-pixel relative error maps side by side, and the share of the
//! relative MSE carried by the dark, middle and bright thirds of the reference's pixels.
//!
//! Both use the per-pixel term of `pathspace::film::metrics::compare`'s relative MSE,
//! (x - r)² / (r² + 0.01) averaged over the channels, so the shares add up to that figure.

use pathspace::color::{luminance, Rgb};
use std::path::Path;

/// The per-pixel relative squared error of `image` against `reference`.
pub fn relative_error_map(image: &[Rgb], reference: &[Rgb]) -> Vec<f64> {
    image
        .iter()
        .zip(reference)
        .map(|(x, r)| {
            (0..3).map(|c| (x[c] as f64 - r[c] as f64).powi(2) / ((r[c] as f64).powi(2) + 0.01)).sum::<f64>() / 3.0
        })
        .collect()
}

/// Shares of the relative MSE in the darkest, middle and brightest thirds of the reference's pixels
/// (by luminance; ties broken by pixel index). They sum to 1 unless the error is 0 (then all 0).
pub fn error_by_brightness(image: &[Rgb], reference: &[Rgb]) -> [f64; 3] {
    let e = relative_error_map(image, reference);
    let total: f64 = e.iter().sum();
    let mut order: Vec<usize> = (0..reference.len()).collect();
    order.sort_by(|&a, &b| luminance(reference[a]).total_cmp(&luminance(reference[b])).then(a.cmp(&b)));
    let mut out = [0.0; 3];
    let n = order.len().max(1);
    for (rank, &i) in order.iter().enumerate() {
        out[(rank * 3 / n).min(2)] += e[i];
    }
    if total > 0.0 {
        out.map(|v| v / total)
    } else {
        [0.0; 3]
    }
}

/// Writes a PNG of two rows: the reference and each image on top, and below each image the square
/// root of its per-pixel relative squared error as grey, all through the renderer's tone map. The
/// error maps share one scale, set so that the largest root-mean-square error among them shows as
/// 0.5 before the tone map: the panels compare with each other, not across scenes.
pub fn write_side_by_side(path: &Path, w: u32, h: u32, reference: &[Rgb], images: &[&[Rgb]]) -> anyhow::Result<()> {
    let cols = images.len() as u32 + 1;
    let (tw, th) = (w * cols, h * 2);
    let mut px = vec![Rgb::ZERO; (tw * th) as usize];
    let mut put = |col: u32, row: u32, img: &[Rgb]| {
        for y in 0..h {
            for x in 0..w {
                px[((row * h + y) * tw + col * w + x) as usize] = img[(y * w + x) as usize];
            }
        }
    };
    put(0, 0, reference);
    let maps: Vec<Vec<f64>> = images.iter().map(|img| relative_error_map(img, reference)).collect();
    let rms = maps.iter().map(|m| (m.iter().sum::<f64>() / m.len().max(1) as f64).sqrt()).fold(0.0, f64::max);
    let scale = if rms > 0.0 { 0.5 / rms } else { 1.0 };
    for (k, (img, map)) in images.iter().zip(&maps).enumerate() {
        put(k as u32 + 1, 0, img);
        let grey: Vec<Rgb> = map.iter().map(|e| Rgb::splat((e.sqrt() * scale) as f32)).collect();
        put(k as u32 + 1, 1, &grey);
    }
    pathspace::film::write_png(path, tw, th, &px, 0.0)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_shares_follow_the_reference_brightness() {
        // Six pixels, reference luminance rising; error only in the two brightest.
        let reference: Vec<Rgb> = (0..6).map(|i| Rgb::splat(i as f32)).collect();
        let mut image = reference.clone();
        image[4] = Rgb::splat(5.0);
        image[5] = Rgb::splat(4.0);
        assert_eq!(error_by_brightness(&image, &reference), [0.0, 0.0, 1.0]);
        // The map's mean is compare()'s relative MSE.
        let m = pathspace::film::metrics::compare(&image, &reference).rel_mse;
        let map = relative_error_map(&image, &reference);
        assert!((map.iter().sum::<f64>() / 6.0 - m).abs() < 1e-12);
        // Error in the darkest pixel only.
        let mut dark = reference.clone();
        dark[0] = Rgb::splat(1.0);
        assert_eq!(error_by_brightness(&dark, &reference), [1.0, 0.0, 0.0]);
        assert_eq!(error_by_brightness(&reference, &reference), [0.0; 3]);
    }

    #[test]
    fn side_by_side_has_two_rows_and_a_column_per_image() {
        let dir = std::env::temp_dir().join(format!("caustic-errors-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("s.png");
        let r = vec![Rgb::splat(0.5); 6];
        write_side_by_side(&p, 3, 2, &r, &[&r, &r]).unwrap();
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&p).unwrap()));
        let info = decoder.read_info().unwrap().info().clone();
        assert_eq!((info.width, info.height), (9, 4));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
