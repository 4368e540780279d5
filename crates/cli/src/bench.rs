//! `caustic bench`: BVH build time, incoherent closest-hit and shadow-ray throughput on one and two
//! threads, peak memory, and path-tracer samples and rays per second.
//!
//! Geometry is generated in code (see `bench/scenes.rs`): a ~20k-triangle Cornell box with a tessellated
//! sphere, a ~1M-triangle displaced sphere and a ~1M-triangle noisy terrain. Rays have origins uniform in the scene's bounding box
//! and uniform directions, drawn from `IndependentSampler` with a fixed seed and generated before
//! timing. Each measurement is run `--repeats` times and the fastest run is reported, which filters
//! some (not all) of the noise of a shared machine.

mod cpu_time;
mod errors;
mod manifold;
mod mlt;
pub mod peers;
mod plot;
pub mod refs;
mod resummarize;
pub mod scaling;
mod scenes;
mod spread;
mod summary;
pub mod trade;
mod variant;

use crate::integrator::Integrator;
pub use mlt::{mlt_for, MltRun};

use anyhow::Context;
use glam::{Vec2, Vec3};
use pathspace::geometry::{Bounds, Geometry, Primitive, Ray, Triangle};
use pathspace::integrators::{PassBudget, PassPlan, PassSize};
use pathspace::sampling::{warp, IndependentSampler, Sampler};
use pathspace::scene::Scene;
use rayon::prelude::*;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Options of `caustic bench`.
#[derive(clap::Args, Debug, Clone)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BenchArgs {
    /// Another comparison instead of the default measurements.
    #[command(subcommand)]
    pub action: Option<BenchAction>,
    /// Scene whose rendering is measured (path tracer and BDPT throughput, equal-time error).
    #[arg(long, default_value = "scenes/cornell-caustics.ron")]
    pub scene: PathBuf,
    /// Incoherent rays per measurement.
    #[arg(long, default_value_t = 1_000_000)]
    pub rays: usize,
    /// Timed runs per measurement; the fastest is reported.
    #[arg(long, default_value_t = 3)]
    pub repeats: u32,
    /// Rings of the displaced sphere (500 gives 998,000 triangles; 0 skips it).
    #[arg(long, default_value_t = 500)]
    pub mesh_rings: u32,
    /// Vertices per side of the noisy terrain (708 gives 999,698 triangles; 0 skips it).
    #[arg(long, default_value_t = 708)]
    pub terrain_size: u32,
    /// Also time obvhs's own CWBVH and BVH2 traversal (stock node test, triangles only) for comparison.
    #[arg(long)]
    pub compare_obvhs: bool,
    /// Samples per pixel of the path-tracer measurement (BDPT runs a quarter of it; 0 skips both).
    #[arg(long, default_value_t = 8)]
    pub spp: u32,
    /// Seconds each integrator renders the scene for the equal-time error comparison (0 skips it).
    #[arg(long, default_value_t = 10.0)]
    pub equal_time: f64,
    /// Seconds of the BDPT reference of the equal-time comparison.
    #[arg(long, default_value_t = 300.0)]
    pub reference_time: f64,
    /// Folder of the equal-time references (`<scene name>.exr`): read when present, else rendered
    /// and written there.
    #[arg(long, default_value = "out/bench-refs")]
    pub reference_dir: PathBuf,
    /// Scenes of the equal-time comparison.
    #[arg(long, num_args = 1.., default_values = ["scenes/cornell-caustics.ron", "scenes/point-caustic.ron"])]
    pub equal_scenes: Vec<PathBuf>,
    /// Skip the geometry measurements (20k and 1M triangles).
    #[arg(long)]
    pub no_geometry: bool,
}

/// What `caustic bench` runs besides its default measurements.
#[derive(clap::Subcommand, Debug, Clone)]
pub enum BenchAction {
    /// Caustic's integrators beside Mitsuba 3 and LuxCore on the shared peer box
    /// (`side-by-side.sh`), with the spread over repeated runs and the target ratios.
    Peers(peers::PeersArgs),
    /// One scene at 1k to 10M triangles: build time, ns per ray, memory per triangle, and the plot.
    Scaling(scaling::ScalingArgs),
    /// What specular manifold sampling costs the path tracer: Auto against Off at equal samples.
    Manifold(manifold::ManifoldArgs),
}

/// Runs the benchmark and prints its figures.
pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    match &args.action {
        Some(BenchAction::Peers(p)) => return peers::run(p),
        Some(BenchAction::Scaling(s)) => return scaling::run(s).map(drop),
        Some(BenchAction::Manifold(m)) => return manifold::run(m),
        None => {}
    }
    // Load the scene first, so a bad path fails before minutes of measurements.
    let t = Instant::now();
    let scene = pathspace::scene::load_scene(&args.scene)?;
    let load_time = t.elapsed();
    println!("caustic bench: {} rays per measurement, best of {} runs", args.rays, args.repeats.max(1));
    if !args.no_geometry {
        bench_geometry(args)?;
    }
    if args.spp > 0 {
        let bvh = scene.geometry.bvh_stats();
        println!(
            "\n{}: loaded in {:.1} ms, {} primitives, BVH built in {:.2} ms ({} nodes, depth {})",
            args.scene.display(),
            load_time.as_secs_f64() * 1e3,
            bvh.primitives,
            bvh.build_time.as_secs_f64() * 1e3,
            bvh.nodes,
            bvh.depth
        );
        bench_scene(&scene, args.spp)?;
    }
    if args.equal_time > 0.0 {
        for path in &args.equal_scenes {
            let scene = pathspace::scene::load_scene(path)?;
            let name = path.file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned());
            let reference = args.reference_dir.join(format!("{name}.exr"));
            bench_equal_time(&scene, &name, args.equal_time, args.reference_time, Some(&reference))?;
        }
    }
    Ok(())
}

fn bench_geometry(args: &BenchArgs) -> anyhow::Result<()> {
    bench_triangles("cornell box + sphere", &scenes::cornell_20k(), args)?;
    if args.mesh_rings > 0 {
        bench_triangles("displaced sphere", &scenes::displaced_sphere(args.mesh_rings), args)?;
    }
    if args.terrain_size > 1 {
        bench_triangles("noisy terrain", &scenes::terrain(args.terrain_size), args)?;
    }
    Ok(())
}

fn pool(threads: usize) -> anyhow::Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().context("building a rayon pool")
}

/// Fastest of `repeats` runs of `f`, which returns a count that is kept so the work is not elided.
fn best_of(repeats: u32, mut f: impl FnMut() -> usize) -> (Duration, usize) {
    (0..repeats.max(1))
        .map(|_| {
            let t = Instant::now();
            let n = f();
            (t.elapsed(), n)
        })
        .min()
        .unwrap_or_default()
}

/// `count` rays with origins uniform in `b` and uniform directions.
fn incoherent_rays(b: Bounds, count: usize, seed: u64) -> Vec<Ray> {
    let mut s = IndependentSampler::new(seed);
    (0..count)
        .map(|_| {
            let o = b.min + (b.max - b.min) * Vec3::new(s.next_1d(), s.next_1d(), s.next_1d());
            Ray::new(o, warp::sample_uniform_sphere(Vec2::new(s.next_1d(), s.next_1d())))
        })
        .collect()
}

/// Peak and current resident memory of the process, in MiB, from /proc/self/status.
fn memory_mib() -> (f64, f64) {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let field = |name: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
            .map_or(f64::NAN, |kb| kb / 1024.0)
    };
    (field("VmHWM:"), field("VmRSS:"))
}

fn mrays(rays: usize, d: Duration) -> f64 {
    rays as f64 / d.as_secs_f64() / 1e6
}

/// Prints the 1- and 2-thread rates of one kind of query, and their ratio.
fn report_rates(what: &str, rays: usize, repeats: u32, run: impl Fn() -> usize + Send + Sync) -> anyhow::Result<()> {
    let mut rates = [0.0; 2];
    let mut hits = 0;
    for (i, threads) in [1, 2].into_iter().enumerate() {
        let (d, n) = pool(threads)?.install(|| best_of(repeats, &run));
        rates[i] = mrays(rays, d);
        hits = n;
    }
    println!(
        "  {what:<34} {:>7.2} Mrays/s (1 thread) {:>7.2} (2 threads)  x{:.2}   [{:.1}% hit]",
        rates[0],
        rates[1],
        rates[1] / rates[0],
        100.0 * hits as f64 / rays as f64
    );
    Ok(())
}

fn bench_triangles(name: &str, tris: &[[Vec3; 3]], args: &BenchArgs) -> anyhow::Result<()> {
    let prims: Vec<Primitive> = tris.iter().map(|&p| Primitive::Triangle(Triangle::new(p, 0))).collect();
    println!("\n{name}: {} triangles", prims.len());
    let mut geometry: Option<Geometry> = None;
    for threads in [1, 2] {
        drop(geometry.take()); // at most one BVH alive, so the peak memory is that of one build
        let input = prims.clone();
        let t = Instant::now();
        let g = pool(threads)?.install(|| Geometry::new(input));
        let wall = t.elapsed();
        let s = g.bvh_stats();
        println!(
            "  build ({threads} thread{}): {:>8.1} ms (Geometry::new {:.1} ms), {} nodes, depth {}",
            if threads == 1 { "" } else { "s" },
            s.build_time.as_secs_f64() * 1e3,
            wall.as_secs_f64() * 1e3,
            s.nodes,
            s.depth
        );
        geometry = Some(g);
    }
    let g = geometry.context("no geometry built")?;
    let (peak, rss) = memory_mib();
    println!("  memory after build: peak {peak:.0} MiB, resident {rss:.0} MiB");
    let rays = incoherent_rays(g.bounds(), args.rays, 0x5eed);
    let chunk = 1024;
    report_rates("closest hit (Geometry::intersect)", rays.len(), args.repeats, || {
        rays.par_chunks(chunk).map(|c| c.iter().filter(|r| g.intersect(r).is_some()).count()).sum()
    })?;
    let shadow: Vec<Ray> = rays.iter().map(|r| Ray { t_max: 0.25 * g.bounds().diagonal(), ..*r }).collect();
    report_rates("shadow, t_max = diag/4 (occluded)", rays.len(), args.repeats, || {
        shadow.par_chunks(chunk).map(|c| c.iter().filter(|r| g.occluded(r)).count()).sum()
    })?;
    if args.compare_obvhs {
        stock::compare(tris, &rays, args.repeats)?;
    }
    let (peak, rss) = memory_mib();
    println!("  memory after tracing: peak {peak:.0} MiB, resident {rss:.0} MiB");
    Ok(())
}

/// Integrator throughput on a scene: samples and rays (extension + shadow) per second on one and two
/// threads, `spp` samples per pixel at the camera's resolution, for the path tracer and BDPT.
pub fn bench_scene(scene: &Scene, spp: u32) -> anyhow::Result<()> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let depth = scene.settings.max_depth;
    let integrators = [(Integrator::Pt, "path tracer", spp), (Integrator::Bdpt, "bdpt", spp.div_ceil(4).max(1))];
    for (kind, name, spp) in integrators {
        println!("\n{name}: {w}x{h}, {spp} spp, max depth {depth}, {} primitives", scene.geometry.primitives().len());
        let mut rates = [0.0f64; 2];
        for (i, threads) in [1, 2].into_iter().enumerate() {
            // One pass of the whole count.
            let plan =
                PassPlan { pass: PassSize::Fixed(spp), ..PassPlan::new(PassBudget::Samples(spp), scene.settings.seed) };
            let t = Instant::now();
            let rays = pool(threads)?.install(|| kind.render_pixels(scene, plan))?.rays;
            let secs = t.elapsed().as_secs_f64();
            let samples = w as f64 * h as f64 * spp as f64;
            let traced = (rays.extension + rays.shadow) as f64;
            rates[i] = samples / secs;
            println!(
                "  {threads} thread{}: {:>8.3} Msamples/s, {:>6.2} Mrays/s ({:.2} rays per sample: {} extension, {} shadow)",
                if threads == 1 { " " } else { "s" },
                samples / secs / 1e6,
                traced / secs / 1e6,
                traced / samples,
                rays.extension,
                rays.shadow
            );
        }
        println!("  2-thread / 1-thread: x{:.2}", rates[1] / rates[0]);
    }
    scaling::mlt_threads(scene, spp as u64)?;
    let (peak, rss) = memory_mib();
    println!("  memory after rendering: peak {peak:.0} MiB, resident {rss:.0} MiB");
    Ok(())
}

/// Relative MSE of the path tracer, BDPT and MLT after `seconds` each (all threads), against a BDPT
/// reference rendered for `reference_seconds` with another seed (or read from `reference`).
pub fn bench_equal_time(
    scene: &Scene,
    name: &str,
    seconds: f64,
    reference_seconds: f64,
    reference: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    use pathspace::film::{metrics, read_exr, write_exr};
    let (w, h) = (scene.camera.width, scene.camera.height);
    let run = |kind: Integrator, seed: u64, secs: f64| -> anyhow::Result<_> {
        let plan = PassPlan::new(PassBudget::Time(Duration::from_secs_f64(secs)), seed);
        let state = kind.render_pixels(scene, plan)?.state;
        Ok((state.image(), state.done, state.sums.dropped()))
    };
    let reference_image = match reference {
        Some(p) if p.exists() => {
            let (rw, rh, px) = read_exr(p).map_err(anyhow::Error::msg)?;
            anyhow::ensure!((rw, rh) == (w, h), "{} is {rw}x{rh}, the scene renders {w}x{h}", p.display());
            println!("\nequal time on {name}: reference read from {}", p.display());
            px
        }
        _ => {
            let t = Instant::now();
            let (px, done, dropped) = run(
                Integrator::Bdpt,
                pathspace::sampling::derive_seed(scene.settings.seed, pathspace::sampling::SeedDomain::Reference, 0),
                reference_seconds,
            )?;
            println!(
                "\nequal time on {name}: BDPT reference, {done} spp in {:.1} s ({dropped} dropped)",
                t.elapsed().as_secs_f64()
            );
            if let Some(p) = reference {
                if let Some(dir) = p.parent() {
                    std::fs::create_dir_all(dir)?;
                }
                write_exr(p, w, h, &px)?;
                println!("  reference written to {}", p.display());
            }
            px
        }
    };
    let mut errors = Vec::new();
    for (label, kind) in [("path tracer", Integrator::Pt), ("bdpt", Integrator::Bdpt)] {
        let (px, done, dropped) = run(kind, scene.settings.seed, seconds)?;
        let m = metrics::compare(&px, &reference_image);
        println!(
            "  {label:<12} {seconds:.0} s: {done:>7} spp, relative MSE {:.4e}, mean luminance {:.5} (reference {:.5}), {dropped} dropped",
            m.rel_mse, m.mean_lum_a, m.mean_lum_b
        );
        errors.push(m.rel_mse);
    }
    let MltRun { image: px, mutations, stats, bootstrap_seconds: boot, .. } = pool(rayon::current_num_threads())?
        .install(|| {
            let settings = metropolis::MltSettings { seed: scene.settings.seed, ..Default::default() };
            let budget = metropolis::render::Budget::Time(Duration::from_secs_f64(seconds));
            mlt_for(scene, budget, metropolis::MltTarget::Multiplexed, settings)
        })?;
    let m = metrics::compare(&px, &reference_image);
    let rate = |a: u64, p: u64| if p > 0 { a as f64 / p as f64 } else { 0.0 };
    println!(
        "  {:<12} {seconds:.0} s: {:>7.1} mutations/pixel ({:.3} M/s after {boot:.2} s of bootstrap), relative MSE {:.4e}, mean luminance {:.5}",
        "mlt",
        mutations as f64 / (w as f64 * h as f64),
        mutations as f64 / (seconds - boot).max(1e-3) / 1e6,
        m.rel_mse,
        m.mean_lum_a
    );
    println!(
        "  mlt acceptance: {:.3} overall, {:.3} small steps, {:.3} large steps, {} invalid proposals",
        rate(stats.accepted(), stats.proposed()),
        rate(stats.small_accepted, stats.small_proposed),
        rate(stats.large_accepted, stats.large_proposed),
        stats.invalid
    );
    errors.push(m.rel_mse);
    println!(
        "  relative MSE at equal time: path tracer / bdpt x{:.2}, path tracer / mlt x{:.2}, bdpt / mlt x{:.2}",
        errors[0] / errors[1],
        errors[0] / errors[2],
        errors[1] / errors[2]
    );
    Ok(())
}

/// obvhs's own traversal (stock node test with its 1e-4 clamp) over obvhs `RtTriangle`s in BVH order:
/// the reference for what our traversal costs, and the CWBVH-versus-BVH2 comparison.
mod stock {
    use super::{report_rates, Ray};
    use glam::Vec3;
    use obvhs::ray::{Ray as ORay, RayHit};
    use obvhs::rt_triangle::RtTriangle;
    use obvhs::triangle::Triangle as OTri;
    use obvhs::BvhBuildParams;
    use rayon::prelude::*;
    use std::time::{Duration, Instant};

    pub fn compare(tris: &[[Vec3; 3]], rays: &[Ray], repeats: u32) -> anyhow::Result<()> {
        let tris: Vec<OTri> = tris.iter().map(|p| OTri { v0: p[0].into(), v1: p[1].into(), v2: p[2].into() }).collect();
        let mut params =
            if tris.len() <= 1 << 20 { BvhBuildParams::medium_build() } else { BvhBuildParams::fast_build() };
        params.max_prims_per_leaf = 3;
        let rays: Vec<ORay> = rays.iter().map(|r| ORay::new_inf(r.origin.into(), r.dir.into())).collect();

        let t = Instant::now();
        let cw = obvhs::cwbvh::builder::build_cwbvh_from_tris(&tris, params, &mut Duration::default());
        let cw_build = t.elapsed();
        let cw_tris: Vec<RtTriangle> =
            cw.primitive_indices.iter().map(|&i| RtTriangle::from(&tris[i as usize])).collect();
        println!("  obvhs stock CWBVH build (rayon pool of the caller): {:.1} ms", cw_build.as_secs_f64() * 1e3);
        report_rates("obvhs stock CWBVH closest hit", rays.len(), repeats, || {
            rays.par_chunks(1024)
                .map(|c| {
                    c.iter()
                        .filter(|r| cw.ray_traverse(**r, &mut RayHit::none(), |r, i| cw_tris[i].intersect(r)))
                        .count()
                })
                .sum()
        })?;

        let mut p2 = params;
        p2.max_prims_per_leaf = 8;
        let t = Instant::now();
        let b2 = obvhs::bvh2::builder::build_bvh2_from_tris(&tris, p2, &mut Duration::default());
        let b2_build = t.elapsed();
        let b2_tris: Vec<RtTriangle> =
            b2.primitive_indices.iter().map(|&i| RtTriangle::from(&tris[i as usize])).collect();
        println!("  obvhs stock BVH2 build: {:.1} ms", b2_build.as_secs_f64() * 1e3);
        report_rates("obvhs stock BVH2 closest hit", rays.len(), repeats, || {
            rays.par_chunks(1024)
                .map(|c| {
                    c.iter()
                        .filter(|r| b2.ray_traverse(**r, &mut RayHit::none(), |r, i| b2_tris[i].intersect(r)))
                        .count()
                })
                .sum()
        })?;
        Ok(())
    }
}
