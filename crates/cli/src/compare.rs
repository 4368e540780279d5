//! `caustic compare A.exr B.exr`: how far image A is from reference B.
//!
//! A pixel with a non-finite channel (NaN or infinite) in either image is left out of every figure;
//! their count is printed with the figures, and the command then fails (exit code 1), so that a
//! script never takes a comparison against a broken image for a good one.

use anyhow::{bail, Result};
use clap::Args;
use pathspace::color::Rgb;
use pathspace::film::{metrics, read_exr};
use std::path::PathBuf;

/// Arguments of `caustic compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The image to judge.
    pub image: PathBuf,
    /// The reference.
    pub reference: PathBuf,
}

/// The pixel pairs whose channels are all finite in both images, and how many pixels of each image
/// were not.
pub fn finite_pairs(a: &[Rgb], b: &[Rgb]) -> (Vec<Rgb>, Vec<Rgb>, usize, usize) {
    let ok = |p: &Rgb| p.is_finite();
    let (bad_a, bad_b) = (a.iter().filter(|p| !ok(p)).count(), b.iter().filter(|p| !ok(p)).count());
    let (fa, fb) = a.iter().zip(b).filter(|(x, y)| ok(x) && ok(y)).map(|(x, y)| (*x, *y)).unzip();
    (fa, fb, bad_a, bad_b)
}

/// Prints relative MSE, RMSE and the mean luminance of both images over their finite pixels; fails
/// after printing them when some pixel was not finite.
pub fn run(a: &CompareArgs) -> Result<()> {
    let (wa, ha, pa) = read_exr(&a.image).map_err(anyhow::Error::msg)?;
    let (wb, hb, pb) = read_exr(&a.reference).map_err(anyhow::Error::msg)?;
    if (wa, ha) != (wb, hb) {
        bail!("{} is {wa}x{ha} but {} is {wb}x{hb}", a.image.display(), a.reference.display());
    }
    let (fa, fb, bad_a, bad_b) = finite_pairs(&pa, &pb);
    if fa.is_empty() {
        bail!("no pixel is finite in both {} and {}", a.image.display(), a.reference.display());
    }
    let m = metrics::compare(&fa, &fb);
    println!("relative MSE     {:.6e}", m.rel_mse);
    println!("RMSE             {:.6e}", m.rmse);
    println!("mean luminance   {:.6e}  ({})", m.mean_lum_a, a.image.display());
    println!("mean luminance   {:.6e}  ({})", m.mean_lum_b, a.reference.display());
    println!("luminance ratio  {:.6}", m.mean_lum_a / m.mean_lum_b);
    let dropped = pa.len() - fa.len();
    if dropped > 0 {
        println!(
            "non-finite       {dropped} of {} pixels left out ({bad_a} in the image, {bad_b} in the reference)",
            pa.len()
        );
        bail!(
            "{dropped} pixels are not finite ({bad_a} in {}, {bad_b} in {}); the figures above leave them out",
            a.image.display(),
            a.reference.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use pathspace::film::write_exr;

    #[test]
    fn non_finite_pixels_are_left_out_counted_and_fail_the_command() {
        let d = std::env::temp_dir().join(format!("caustic-compare-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let (img, reference) = (d.join("a.exr"), d.join("b.exr"));
        let mut a = vec![Rgb::splat(0.5); 4];
        let mut b = vec![Rgb::splat(0.5); 4];
        write_exr(&img, 2, 2, &a).unwrap();
        write_exr(&reference, 2, 2, &b).unwrap();
        let args = CompareArgs { image: img.clone(), reference: reference.clone() };
        assert!(run(&args).is_ok());
        b[1] = Rgb::new(f32::INFINITY, 0.5, 0.5);
        a[2] = Rgb::new(0.5, f32::NAN, 0.5);
        write_exr(&img, 2, 2, &a).unwrap();
        write_exr(&reference, 2, 2, &b).unwrap();
        let e = run(&args).unwrap_err().to_string();
        assert!(e.contains("2 pixels are not finite (1 in") && e.contains(", 1 in"), "{e}");
        let (fa, fb, bad_a, bad_b) = finite_pairs(&a, &b);
        assert_eq!((fa.len(), fb.len(), bad_a, bad_b), (2, 2, 1, 1));
        let m = metrics::compare(&fa, &fb);
        assert!(m.rel_mse == 0.0 && m.mean_lum_a.is_finite());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
