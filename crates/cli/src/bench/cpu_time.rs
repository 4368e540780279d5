//! CPU time of the benchmark's own process, read from Linux's per-thread schedstat, so that a
//! shared machine's other work does not count in the figures (its cache and memory traffic still
//! does).

use std::time::Instant;

/// CPU time of the process: the sum over its threads of `/proc/self/task/*/schedstat`'s time on a
/// CPU, so a shared machine's other work does not count (its cache and memory traffic still does).
/// Where that is unreadable, or for spans under [`CPU_CLOCK_FLOOR_NS`] (the kernel advances it by
/// scheduler ticks of a few milliseconds), wall-clock time times the rayon pool's threads.
pub(super) struct CpuClock {
    wall: Instant,
    cpu_ns: Option<u64>,
}

impl CpuClock {
    pub(super) fn start() -> Self {
        Self { wall: Instant::now(), cpu_ns: cpu_ns() }
    }

    pub(super) fn seconds(&self) -> f64 {
        match (self.cpu_ns, cpu_ns()) {
            (Some(a), Some(b)) if b >= a + CPU_CLOCK_FLOOR_NS => (b - a) as f64 * 1e-9,
            _ => self.wall.elapsed().as_secs_f64() * rayon::current_num_threads() as f64,
        }
    }
}

/// The shortest span [`CpuClock`] measures in CPU time: five ticks of a 250 Hz scheduler.
const CPU_CLOCK_FLOOR_NS: u64 = 20_000_000;

/// Nanoseconds on a CPU of the process's live threads (the rayon pools' threads live as long as
/// their pool), or None.
pub(super) fn cpu_ns() -> Option<u64> {
    let mut total = 0;
    for entry in std::fs::read_dir("/proc/self/task").ok()? {
        let stat = std::fs::read_to_string(entry.ok()?.path().join("schedstat")).ok()?;
        total += stat.split_whitespace().next()?.parse::<u64>().ok()?;
    }
    Some(total)
}
