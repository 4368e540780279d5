//! Memory limits checked before a render starts, so a resolution, chain count or bootstrap size that
//! cannot fit fails at once with a clear message instead of exhausting the machine part-way.
//!
//! The budget is `--max-memory-mib`, or by default half the machine's memory (`MemTotal` in
//! `/proc/meminfo`), or 8 GiB where that cannot be read. The estimates are upper bounds of the
//! buffers that grow with the image, the chains and the bootstrap:
//! - path tracing and BDPT: [`FILM_BYTES_PER_PIXEL`] per pixel (film sums and splats in f64, a pass's
//!   band sums, the image and the PNG);
//! - Metropolis: [`MLT_BYTES_PER_PIXEL`] per pixel (fixed-point splat sums of every chain group and
//!   their merge, the group images, error and direct-pass images), plus [`chain_bytes`] per chain and
//!   8 bytes per bootstrap sample and target (plus the targets themselves).

use anyhow::{bail, Result};
use pathspace::scene::Scene;

/// Bytes per pixel of a path-tracing or BDPT render (upper bound).
pub const FILM_BYTES_PER_PIXEL: u64 = 128;
/// Bytes per pixel of a Metropolis render (upper bound).
pub const MLT_BYTES_PER_PIXEL: u64 = 768;
/// Budget when the machine's memory cannot be read: 8 GiB.
pub const FALLBACK_BUDGET: u64 = 8 << 30;

const MIB: u64 = 1 << 20;

/// The memory budget in bytes: `mib` MiB when given, else half the machine's memory.
pub fn memory_budget(mib: Option<u64>) -> Result<u64> {
    match mib {
        Some(0) => bail!("--max-memory-mib must be at least 1"),
        Some(m) => Ok(m.saturating_mul(MIB)),
        None => Ok(machine_memory().map_or(FALLBACK_BUDGET, |m| m / 2)),
    }
}

/// `MemTotal` of `/proc/meminfo`, in bytes.
fn machine_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}

fn mib(bytes: u64) -> u64 {
    bytes.div_ceil(MIB)
}

fn pixels(scene: &Scene) -> u64 {
    scene.camera.width as u64 * scene.camera.height as u64
}

/// Refuses a path-tracing or BDPT render whose buffers exceed `budget` bytes.
pub fn check_film(scene: &Scene, budget: u64) -> Result<()> {
    let need = pixels(scene).saturating_mul(FILM_BYTES_PER_PIXEL);
    if need > budget {
        bail!(
            "a {}x{} image needs about {} MiB of buffers ({FILM_BYTES_PER_PIXEL} bytes per pixel), over the memory budget of {} MiB; lower the resolution or raise --max-memory-mib",
            scene.camera.width,
            scene.camera.height,
            mib(need),
            mib(budget)
        );
    }
    Ok(())
}

/// Upper bound of one Markov chain's state (primary sample coordinates and their backup) at
/// `max_depth` bounces; depths past 64 are as rare as Russian roulette makes them and grow on demand.
pub fn chain_bytes(max_depth: u32) -> u64 {
    512 + 2 * 32 * 16 * (max_depth.min(64) as u64 + 2)
}

/// Refuses a Metropolis render whose image buffers, chains or bootstrap exceed `budget` bytes.
pub fn check_mlt(scene: &Scene, a: &crate::mlt::MltArgs, max_depth: u32, budget: u64) -> Result<()> {
    let image = pixels(scene).saturating_mul(MLT_BYTES_PER_PIXEL);
    let chains = (a.chains as u64).saturating_mul(chain_bytes(max_depth));
    let targets = if a.mlt_target == crate::mlt::TargetArg::Multiplexed { max_depth as u64 } else { 1 };
    let bootstrap =
        (a.bootstrap as u64).saturating_mul(targets).saturating_mul(8).saturating_add(targets.saturating_mul(64));
    let need = image.saturating_add(chains).saturating_add(bootstrap);
    if need > budget {
        bail!(
            "this Metropolis render needs about {} MiB ({} MiB for the {}x{} image at {MLT_BYTES_PER_PIXEL} bytes per pixel, {} MiB for {} chains, {} MiB for {} bootstrap samples x {targets} targets), over the memory budget of {} MiB; lower the resolution, --chains, --bootstrap or --max-depth, or raise --max-memory-mib",
            mib(need),
            mib(image),
            scene.camera.width,
            scene.camera.height,
            mib(chains),
            a.chains,
            mib(bootstrap),
            a.bootstrap,
            mib(budget)
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budget_from_the_flag_and_from_the_machine() {
        assert_eq!(memory_budget(Some(3)).unwrap(), 3 * MIB);
        assert!(memory_budget(Some(0)).is_err());
        assert!(memory_budget(None).unwrap() >= MIB);
    }

    #[test]
    fn chain_state_is_bounded_for_unlimited_depth() {
        assert_eq!(chain_bytes(u32::MAX), chain_bytes(64));
        assert!(chain_bytes(1) < chain_bytes(16));
    }
}
