//! `caustic bench manifold`: what specular manifold sampling costs the path tracer. Each scene
//! renders at `--width` pixels wide with `render.manifold: Auto` and with it Off, the same samples
//! per pixel and seed, alternately `--repeats` times per thread count; the fastest of each is kept.
//!
//! The manifold estimate's share of the render time is measured from the two times, not from a
//! clock inside the render (which would slow the estimate down and could not be read without
//! changing the renderer): share = (T_auto - T_off) / T_auto, and the cost of one estimate is
//! (T_auto - T_off) over the estimates the Auto render counted (`ManifoldCounters::estimates`: one
//! per chain length, 1 and 2, at each diffuse or rough vertex; so about two per shading point).
//! Both renders follow paths of the same distribution; they differ in the manifold estimates and
//! in the partition check at light hits through casters (a lookup), which the difference counts too.
//! Times are CPU seconds of the process (the sum over its threads of
//! `/proc/self/task/*/schedstat`, so time spent waiting for a shared core is left out) where Linux
//! gives them, wall seconds times threads otherwise; the wall times are printed beside them.
//!
//! A scene without casters (`cornell-diffuse`) resolves Auto to off: the two renders are the same
//! estimator, and their ratio shows what Auto costs there (nothing but the timing noise).

use super::cpu_time::cpu_ns;
use super::trade::{load_at_width, scene_name};
use anyhow::Context;
use pathspace::integrators::manifold::{ManifoldCounters, ManifoldMode, ManifoldSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_passes, PassBudget, PassPlan, PassSize, Progress};
use pathspace::scene::Scene;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Options of `caustic bench manifold`.
#[derive(clap::Args, Debug, Clone)]
pub struct ManifoldArgs {
    /// Scenes measured (the last, without specular casters, shows what Auto costs where it is off).
    #[arg(default_values = ["scenes/point-caustic.ron", "scenes/pool.ron", "scenes/water-tank.ron", "scenes/cornell-diffuse.ron"])]
    pub scenes: Vec<PathBuf>,
    /// Image width in pixels (the height keeps the scene's aspect), as `caustic trade run --width`.
    #[arg(long, default_value_t = 128)]
    pub width: u32,
    /// Seconds one render with Auto should take on one thread: its samples per pixel come from a
    /// one-sample calibration render (at least 1); the render with manifold sampling off runs as
    /// many.
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
    /// Thread counts, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Timed runs of each setting (Auto and off alternate); the fastest of each is reported.
    #[arg(long, default_value_t = 3)]
    pub repeats: u32,
}

/// The time of one render: CPU seconds (or wall seconds times threads) and wall seconds.
#[derive(Clone, Copy, Debug)]
struct Timing {
    cpu: f64,
    wall: f64,
}

/// The measurement of one scene at one thread count.
struct Measured {
    auto: Timing,
    off: Timing,
    /// Samples per pixel of each render.
    spp: u32,
    /// Camera samples of each render (pixels times spp).
    samples: f64,
    /// What the Auto render's manifold estimates did.
    counters: ManifoldCounters,
}

/// Renders `scene` with the path tracer and `manifold` at `spp` (one pass) on `pool`: its timing
/// and the manifold counters.
fn render(
    scene: &Scene,
    manifold: ManifoldSettings,
    spp: u32,
    pool: &rayon::ThreadPool,
) -> anyhow::Result<(Timing, ManifoldCounters)> {
    let pt =
        PathTracer { settings: PtSettings { max_depth: scene.settings.max_depth, manifold, ..PtSettings::default() } };
    let plan = PassPlan { pass: PassSize::Fixed(spp), ..PassPlan::new(PassBudget::Samples(spp), scene.settings.seed) };
    let (c0, t) = (cpu_ns(), Instant::now());
    let out = pool.install(|| render_passes(scene, &pt, plan, &Progress::default(), &mut |_| {}))?;
    let wall = t.elapsed().as_secs_f64();
    let cpu = match (c0, cpu_ns()) {
        (Some(a), Some(b)) if b > a => (b - a) as f64 * 1e-9,
        _ => wall * pool.current_num_threads() as f64,
    };
    Ok((Timing { cpu, wall }, out.rays.manifold))
}

/// The fastest of two timings, CPU and wall each.
fn fastest(a: Option<Timing>, b: Timing) -> Timing {
    a.map_or(b, |a| Timing { cpu: a.cpu.min(b.cpu), wall: a.wall.min(b.wall) })
}

/// Measures one scene at one thread count: `repeats` alternating renders with `auto` and off.
fn measure(scene: &Scene, auto: ManifoldSettings, spp: u32, threads: usize, repeats: u32) -> anyhow::Result<Measured> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().context("building a rayon pool")?;
    let (mut with, mut without, mut counters) = (None, None, ManifoldCounters::default());
    for _ in 0..repeats.max(1) {
        let (t, c) = render(scene, auto, spp, &pool)?;
        with = Some(fastest(with, t));
        counters = c;
        let (t, _) = render(scene, ManifoldSettings::off(), spp, &pool)?;
        without = Some(fastest(without, t));
    }
    let samples = scene.camera.width as f64 * scene.camera.height as f64 * spp as f64;
    let (auto, off) = (with.context("no run")?, without.context("no run")?);
    Ok(Measured { auto, off, spp, samples, counters })
}

/// Which lights Auto gives to manifold sampling, in words.
fn coverage(scene: &Scene, auto: &ManifoldSettings) -> String {
    if scene.casters.is_empty() {
        return "off (no casters)".into();
    }
    let covered = (0..scene.lights.len()).filter(|&i| auto.covers(scene, i)).count();
    if covered == 0 {
        format!("off (no light of {} picked)", scene.lights.len())
    } else {
        format!("on for {covered} of {} lights", scene.lights.len())
    }
}

/// The Markdown table's header.
const HEADER: &str = "| scene | Auto | threads | spp | Auto (s) | off (s) | Auto / off | estimates per sample | ns per estimate | M estimates/s | manifold share of the time |\n|---|---|---|---|---|---|---|---|---|---|---|\n";

/// One line of the table.
fn row(name: &str, cover: &str, threads: usize, m: &Measured) -> String {
    let extra = m.auto.cpu - m.off.cpu;
    let n = m.counters.estimates;
    let per = |v: f64| if n > 0 { format!("{v:.0}") } else { "-".into() };
    format!(
        "| {name} | {cover} | {threads} | {} | {:.3} (wall {:.3}) | {:.3} (wall {:.3}) | x{:.3} | {:.2} | {} | {} | {:.1}% |\n",
        m.spp,
        m.auto.cpu,
        m.auto.wall,
        m.off.cpu,
        m.off.wall,
        m.auto.cpu / m.off.cpu,
        n as f64 / m.samples,
        per(extra / n as f64 * 1e9),
        if n > 0 { format!("{:.3}", n as f64 / m.auto.wall / 1e6) } else { "-".into() },
        100.0 * extra / m.auto.cpu
    )
}

/// Runs `caustic bench manifold` and prints its table.
pub fn run(a: &ManifoldArgs) -> anyhow::Result<()> {
    anyhow::ensure!(a.seconds > 0.0, "--seconds must be > 0, got {}", a.seconds);
    anyhow::ensure!(!a.threads.is_empty() && a.threads.iter().all(|&t| t >= 1), "--threads must be at least 1");
    let scenes: Vec<(String, Scene)> =
        a.scenes.iter().map(|p| Ok((scene_name(p), load_at_width(p, a.width)?))).collect::<anyhow::Result<_>>()?;
    let cpu = if cpu_ns().is_some() { "CPU seconds (wall beside)" } else { "wall seconds x threads" };
    println!(
        "caustic bench manifold: path tracer, render.manifold Auto against Off at equal samples, {} px wide, best of {}; times in {cpu}",
        a.width,
        a.repeats.max(1)
    );
    let mut table = String::from(HEADER);
    for (name, scene) in &scenes {
        let auto = ManifoldSettings::resolve(ManifoldMode::Auto, scene);
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
        let (t1, _) = render(scene, auto, 1, &one)?;
        let spp = ((a.seconds / t1.cpu.max(1e-6)).ceil() as u32).max(1);
        let cover = coverage(scene, &auto);
        for &threads in &a.threads {
            let m = measure(scene, auto, spp, threads, a.repeats)?;
            let c = &m.counters;
            println!(
                "  {name} ({}x{}, Auto {cover}), {threads} thread(s), {spp} spp: Auto {:.3} s, off {:.3} s; {} estimates, {} solves ({:.1} Newton steps each), {} solutions, {:.1} trials per solution, {} capped",
                scene.camera.width,
                scene.camera.height,
                m.auto.cpu,
                m.off.cpu,
                c.estimates,
                c.solves,
                c.iterations_per_solve(),
                c.solutions,
                c.trials_per_solution(),
                c.capped
            );
            let _ = write!(table, "{}", row(name, &cover, threads, &m));
        }
    }
    println!("\n{table}");
    Ok(())
}
