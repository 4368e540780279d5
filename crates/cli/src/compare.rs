//! `caustic compare A.exr B.exr`: how far image A is from reference B.

use anyhow::{bail, Result};
use clap::Args;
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

/// Prints relative MSE, RMSE and the mean luminance of both images.
pub fn run(a: &CompareArgs) -> Result<()> {
    let (wa, ha, pa) = read_exr(&a.image).map_err(anyhow::Error::msg)?;
    let (wb, hb, pb) = read_exr(&a.reference).map_err(anyhow::Error::msg)?;
    if (wa, ha) != (wb, hb) {
        bail!("{} is {wa}x{ha} but {} is {wb}x{hb}", a.image.display(), a.reference.display());
    }
    let m = metrics::compare(&pa, &pb);
    println!("relative MSE     {:.6e}", m.rel_mse);
    println!("RMSE             {:.6e}", m.rmse);
    println!("mean luminance   {:.6e}  ({})", m.mean_lum_a, a.image.display());
    println!("mean luminance   {:.6e}  ({})", m.mean_lum_b, a.reference.display());
    println!("luminance ratio  {:.6}", m.mean_lum_a / m.mean_lum_b);
    Ok(())
}
