//! Memory limits checked before a render starts, so a resolution, chain count or bootstrap size that
//! cannot fit fails at once with a clear message instead of exhausting the machine part-way.
//!
//! The budget is `--max-memory-mib`, or by default half the machine's memory (`MemTotal` in
//! `/proc/meminfo`), or 8 GiB where that cannot be read. The estimates are upper bounds of the
//! buffers that grow with the image, the chains and the bootstrap:
//! - path tracing and BDPT: [`FILM_BYTES_PER_PIXEL`] per pixel (the exact fixed-point sums of
//!   samples and splats, a pass's f64 film and band sums, the image and the PNG);
//! - Metropolis: the session's own estimate ([`SessionConfig::memory`]): per pixel its splat-sum
//!   layers and images ([`metropolis::render::bytes_per_pixel`]), a bound per chain and 8 bytes per
//!   bootstrap sample and target (plus the targets).

use anyhow::{bail, Result};
use metropolis::render::SessionConfig;
use pathspace::scene::Scene;

/// Bytes per pixel of a path-tracing or BDPT render (upper bound).
pub const FILM_BYTES_PER_PIXEL: u64 = 320;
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

/// Refuses a Metropolis render whose image buffers, chains or bootstrap (the session's own estimate,
/// [`SessionConfig::memory`]) exceed `budget` bytes.
pub fn check_mlt(scene: &Scene, config: &SessionConfig, budget: u64) -> Result<()> {
    let m = config.memory(pixels(scene));
    let need = m.total();
    if need > budget {
        bail!(
            "this Metropolis render needs about {} MiB ({} MiB for the {}x{} image at {} bytes per pixel, {} MiB for {} chains, {} MiB for {} bootstrap samples x {} targets), over the memory budget of {} MiB; lower the resolution, --chains, --bootstrap or --max-depth, or raise --max-memory-mib",
            mib(need),
            mib(m.image),
            scene.camera.width,
            scene.camera.height,
            m.bytes_per_pixel,
            mib(m.chains),
            config.settings.chains,
            mib(m.bootstrap),
            config.settings.bootstrap,
            m.targets,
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
}
