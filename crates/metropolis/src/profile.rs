//! Where a Metropolis session's time goes across threads, measured in CPU time so that the figures
//! do not depend on what else the machine runs (its cache and memory traffic aside).
//!
//! Every parallel task of a session's rounds (a chain's part of a round, a band of rows of the
//! direct pass, a group's bookkeeping after its chains, a group's chain starts) is timed by the
//! CPU clock of the thread that runs it ([`RegionLog::task`]); the work the calling thread does
//! between parallel regions is timed the same way ([`RunProfile::serial`]). A region ends in one
//! barrier; for each region the profile keeps
//!
//! - the busiest thread's CPU time: with `P` threads the region cannot take less, so
//!   [`efficiency`](RunProfile::efficiency) = work / (P x (serial + sum of those)) is the parallel
//!   efficiency the schedule allowed on this run, leaving out time the threads waited for a core;
//! - the greedy two-thread schedule of its tasks in the order they finished (each to the less
//!   loaded thread): [`predicted_speedup`](RunProfile::predicted_speedup) = work / (serial + sum of
//!   those) is what two uncontended threads would give, from the tasks' costs alone (Graham's list
//!   scheduling, within one task of the best split).
//!
//! The clock is the thread's CPU clock (`CLOCK_THREAD_CPUTIME_ID`), read twice per task; where it
//! is missing every figure is zero. Nothing here touches what is computed: the image is the same
//! with or without anyone reading the profile.

use std::sync::Mutex;
use std::time::Instant;

/// CPU time of the calling thread in nanoseconds (0 where the clock is missing).
#[cfg(unix)]
pub fn thread_cpu_ns() -> u64 {
    use nix::time::{clock_gettime, ClockId};
    clock_gettime(ClockId::CLOCK_THREAD_CPUTIME_ID)
        .map_or(0, |t| t.tv_sec() as u64 * 1_000_000_000 + t.tv_nsec() as u64)
}

/// CPU time of the calling thread in nanoseconds (0 where the clock is missing).
#[cfg(not(unix))]
pub fn thread_cpu_ns() -> u64 {
    0
}

/// What a parallel task does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Work {
    /// Chains started from the bootstrap (or restored).
    Start = 0,
    /// A chain's mutations of a round.
    Chains = 1,
    /// Rows of the direct pass.
    Direct = 2,
    /// A group's bookkeeping after its chains' round (its round statistics, the merge of its sums).
    Bookkeeping = 3,
}

/// The tasks of one parallel region: (thread index, what, CPU nanoseconds), in the order they
/// finished.
#[derive(Debug)]
pub struct RegionLog {
    started: Instant,
    tasks: Mutex<Vec<(usize, Work, u64)>>,
}

impl Default for RegionLog {
    fn default() -> Self {
        Self::new()
    }
}

impl RegionLog {
    /// An empty log; the region's wall time runs from here to [`RunProfile::add_region`].
    pub fn new() -> Self {
        Self { started: Instant::now(), tasks: Mutex::new(Vec::new()) }
    }

    /// Runs `f` as one task of kind `work`, timed by this thread's CPU clock. `f` must not wait for
    /// other tasks (no nested parallelism), or their time would count twice.
    pub fn task<R>(&self, work: Work, f: impl FnOnce() -> R) -> R {
        let c0 = thread_cpu_ns();
        let r = f();
        let dt = thread_cpu_ns().saturating_sub(c0);
        let thread = rayon::current_thread_index().unwrap_or(usize::MAX);
        if let Ok(mut t) = self.tasks.lock() {
            t.push((thread, work, dt));
        }
        r
    }
}

/// A session's time profile; see the module documentation. Times are nanoseconds.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunProfile {
    /// Threads of the pool the session ran in.
    pub threads: usize,
    /// Rounds run.
    pub rounds: u64,
    /// Parallel regions (each ends in a barrier), chain starts included.
    pub regions: u64,
    /// Tasks over every region.
    pub tasks: u64,
    /// CPU time of the tasks, by [`Work`].
    pub work_ns: [u64; 4],
    /// CPU time of the calling thread outside parallel regions.
    pub serial_ns: u64,
    /// Wall time of the parallel regions.
    pub region_wall_ns: u64,
    /// Sum over regions of the busiest thread's CPU time.
    pub critical_ns: u64,
    /// Sum over regions of the greedy two-thread schedule of its tasks.
    pub two_thread_ns: u64,
    /// The longest task.
    pub longest_task_ns: u64,
}

impl RunProfile {
    /// An empty profile of a session in the current rayon pool.
    pub fn new() -> Self {
        Self { threads: rayon::current_num_threads(), ..Self::default() }
    }

    /// Runs `f` on the calling thread as serial work (it must not start parallel work).
    pub fn serial<R>(&mut self, f: impl FnOnce() -> R) -> R {
        let c0 = thread_cpu_ns();
        let r = f();
        self.serial_ns += thread_cpu_ns().saturating_sub(c0);
        r
    }

    /// Adds the region `log` timed, which has just ended.
    pub fn add_region(&mut self, log: RegionLog) {
        self.region_wall_ns += log.started.elapsed().as_nanos() as u64;
        let tasks = log.tasks.into_inner().unwrap_or_default();
        self.regions += 1;
        self.tasks += tasks.len() as u64;
        let mut per_thread: Vec<(usize, u64)> = Vec::new();
        let mut two = [0u64; 2];
        for &(thread, work, ns) in &tasks {
            self.work_ns[work as usize] += ns;
            self.longest_task_ns = self.longest_task_ns.max(ns);
            match per_thread.iter_mut().find(|(t, _)| *t == thread) {
                Some((_, busy)) => *busy += ns,
                None => per_thread.push((thread, ns)),
            }
            let less = usize::from(two[1] < two[0]);
            two[less] += ns;
        }
        self.critical_ns += per_thread.iter().map(|p| p.1).max().unwrap_or(0);
        self.two_thread_ns += two[0].max(two[1]);
    }

    /// All the CPU work: the tasks' and the serial.
    pub fn work(&self) -> u64 {
        self.work_ns.iter().sum::<u64>() + self.serial_ns
    }

    /// Share of the work done serially (outside parallel regions).
    pub fn serial_share(&self) -> f64 {
        ratio(self.serial_ns, self.work())
    }

    /// Parallel efficiency the run's schedule allowed: work / (threads x (serial + busiest thread of
    /// each region)).
    pub fn efficiency(&self) -> f64 {
        ratio(self.work(), self.threads.max(1) as u64 * (self.serial_ns + self.critical_ns))
    }

    /// Two uncontended threads over one, from the tasks' costs: work / (serial + greedy two-thread
    /// schedule of each region).
    pub fn predicted_speedup(&self) -> f64 {
        ratio(self.work(), self.serial_ns + self.two_thread_ns)
    }

    /// A one-line summary.
    pub fn summary(&self) -> String {
        let ms = |ns: u64| ns as f64 * 1e-6;
        format!(
            "{} rounds, {} regions, {} tasks (longest {:.2} ms); CPU ms: chains {:.0}, direct {:.0}, bookkeeping {:.0}, start {:.0}, serial {:.1} ({:.2}% of the work); efficiency on {} thread{} {:.1}%; two threads from the task costs x{:.3}",
            self.rounds,
            self.regions,
            self.tasks,
            ms(self.longest_task_ns),
            ms(self.work_ns[Work::Chains as usize]),
            ms(self.work_ns[Work::Direct as usize]),
            ms(self.work_ns[Work::Bookkeeping as usize]),
            ms(self.work_ns[Work::Start as usize]),
            ms(self.serial_ns),
            100.0 * self.serial_share(),
            self.threads,
            if self.threads == 1 { "" } else { "s" },
            100.0 * self.efficiency(),
            self.predicted_speedup()
        )
    }
}

fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regions_give_the_critical_path_and_the_two_thread_schedule() {
        let mut p = RunProfile { threads: 2, ..RunProfile::default() };
        let log = RegionLog::new();
        log.tasks.lock().unwrap().extend([(0, Work::Chains, 4), (1, Work::Chains, 1), (0, Work::Direct, 3)]);
        p.add_region(log);
        p.serial_ns = 2;
        assert_eq!((p.regions, p.tasks, p.work_ns, p.critical_ns, p.longest_task_ns), (1, 3, [0, 5, 3, 0], 7, 4));
        // Greedy: 4 to thread 0, 1 to thread 1, 3 to thread 1: makespan 4.
        assert_eq!(p.two_thread_ns, 4);
        assert_eq!(p.work(), 10);
        assert!((p.efficiency() - 10.0 / 18.0).abs() < 1e-12);
        assert!((p.predicted_speedup() - 10.0 / 6.0).abs() < 1e-12);
        assert!((p.serial_share() - 0.2).abs() < 1e-12);
        let t = RegionLog::new().task(Work::Start, || (0..1000u64).sum::<u64>());
        assert_eq!(t, 499_500);
    }
}
