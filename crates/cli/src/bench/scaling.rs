//! How cost scales: `caustic bench scaling` renders one fixed scene at 1k, 10k, 100k, 1M and 10M
//! triangles and reports per size the build time (wall, and CPU on a rebuild), the path tracer's
//! nanoseconds per ray, the peak and resident memory per triangle, what each part of the geometry
//! holds and a hash of the BVH (equal at every `--threads` when the build is deterministic), then
//! plots ns/ray against triangles (log x axis) with its least-squares fit a + b log2(n); and [`mlt_threads`],
//! the Metropolis chains' rate on one and two threads for `caustic bench`.
//!
//! The scene is generated in memory: a sphere of radius 1 with sum-of-sines displacement (the
//! benchmark's displaced sphere, tessellated more finely for each size) in a diffuse box open towards
//! the camera, lit by a small two-sided quad under the ceiling. Camera, image, samples, depth and
//! seed are the same at every size, so only the tessellation changes.
//!
//! Times are CPU times of the process's threads (see [`CpuClock`](super::cpu_time::CpuClock)), so other work on a shared
//! machine inflates them only through the caches and memory it shares, not through waiting; the
//! BVH build is also given in wall-clock time, as the scene reports it.
//!
//! Memory is measured, not estimated: before each size the process's peak resident set (VmHWM) is
//! reset through `/proc/self/clear_refs`, and the growth of VmRSS from before the triangles are
//! generated to after the scene (primitive records, BVH, lights) is built, divided by the triangle
//! count, is the resident cost per triangle; the peak's growth over the same baseline includes
//! the build's temporaries (the builder's lists, PLOC's buffers, the BVH2 before its conversion).

use super::cpu_time::CpuClock;
use super::{memory_mib, pool};
use crate::integrator::Integrator;
use glam::{Mat3, Vec3};
use metropolis::render::Budget;
use pathspace::camera::Camera;
use pathspace::color::Rgb;
use pathspace::geometry::Geometry;
use pathspace::integrators::manifold::ManifoldMode;
use pathspace::integrators::{PassBudget, PassPlan, PassSize};
use pathspace::materials::{Diffuse, Material};
use pathspace::scene::{RenderSettings, Scene, SceneBuilder};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Options of `caustic bench scaling`.
#[derive(clap::Args, Debug, Clone)]
pub struct ScalingArgs {
    /// Largest triangle count measured (of 1k, 10k, 100k, 1M and 10M).
    #[arg(long, default_value_t = 10_000_000)]
    pub max_triangles: u64,
    /// Image width.
    #[arg(long, default_value_t = 128)]
    pub width: u32,
    /// Image height.
    #[arg(long, default_value_t = 128)]
    pub height: u32,
    /// Samples per pixel of each render.
    #[arg(long, default_value_t = 4)]
    pub spp: u32,
    /// Longest path, in bounces.
    #[arg(long, default_value_t = 5)]
    pub max_depth: u32,
    /// Threads of the build and the render (one gives the steadiest ns/ray on a shared machine).
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
    /// Renders per size; the fastest is reported.
    #[arg(long, default_value_t = 2)]
    pub repeats: u32,
    /// The SVG plot of ns/ray against triangles.
    #[arg(long, default_value = "out/bench-scaling.svg")]
    pub plot: PathBuf,
}

/// The measurements of one size.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    /// Triangles of the scene (sphere, box and light).
    pub triangles: usize,
    /// Wall-clock seconds of the BVH build alone.
    pub bvh_seconds: f64,
    /// CPU seconds (all threads) of the BVH build alone, timed on a second build of the same
    /// primitives once the scene is dropped.
    pub bvh_cpu_seconds: f64,
    /// CPU seconds (all threads) from the first generated triangle to the built scene.
    pub scene_cpu_seconds: f64,
    /// CPU nanoseconds (all threads) per ray, extension and shadow, of the cheapest render.
    pub ns_per_ray: f64,
    /// Rays per sample.
    pub rays_per_sample: f64,
    /// Growth of VmRSS over the scene's build, per triangle.
    pub resident_per_tri: f64,
    /// Growth of VmHWM over the same baseline (build and render), per triangle.
    pub peak_per_tri: f64,
    /// The geometry's parts in bytes per triangle: primitive records (with any out-of-line shading
    /// data), leaf triangles, leaf-slot ids, nodes.
    pub parts_per_tri: [f64; 4],
    /// [`Geometry::bvh_fingerprint`](pathspace::geometry::Geometry::bvh_fingerprint) of the BVH: equal
    /// at every thread count when the build is deterministic.
    pub bvh_fingerprint: u64,
}

/// Triangle counts measured (each rounded to the sphere's tessellation, plus the box's 12).
pub const SIZES: [u64; 5] = [1_000, 10_000, 100_000, 1_000_000, 10_000_000];

/// Runs the sizes up to `--max-triangles`, prints a line per size and the fit, and writes the plot.
pub fn run(args: &ScalingArgs) -> anyhow::Result<Vec<Row>> {
    anyhow::ensure!(args.width > 0 && args.height > 0 && args.spp > 0, "the image and spp must not be empty");
    let sizes: Vec<u64> = SIZES.into_iter().filter(|&n| n <= args.max_triangles).collect();
    anyhow::ensure!(!sizes.is_empty(), "--max-triangles {} is below the smallest size, 1000", args.max_triangles);
    let reset = reset_peak();
    println!(
        "caustic bench scaling: {}x{} at {} spp, max depth {}, path tracer, {} thread{}, best of {} render{}",
        args.width,
        args.height,
        args.spp,
        args.max_depth,
        args.threads,
        if args.threads == 1 { "" } else { "s" },
        args.repeats.max(1),
        if args.repeats > 1 { "s" } else { "" },
    );
    if !reset {
        println!("  (VmHWM could not be reset: the peak is the process's, not each size's)");
    }
    println!(
        "  {:>10} {:>9} {:>9} {:>9} {:>8} {:>9} {:>9} {:>9}   parts B/tri: prims leaf ids nodes   tree hash",
        "triangles", "bvh ms", "bvh cpu", "cpu ms", "ns/ray", "rays/spl", "RSS B/tri", "peak B/tri"
    );
    let pool = pool(args.threads.max(1))?;
    let mut rows = Vec::new();
    for n in sizes {
        let row = pool.install(|| measure(n, args))?;
        let p = row.parts_per_tri;
        println!(
            "  {:>10} {:>9.1} {:>9.1} {:>9.1} {:>8.1} {:>9.2} {:>9.1} {:>9.1}   {:>5.1} {:>5.1} {:>4.1} {:>5.1}   {:016x}",
            row.triangles,
            row.bvh_seconds * 1e3,
            row.bvh_cpu_seconds * 1e3,
            row.scene_cpu_seconds * 1e3,
            row.ns_per_ray,
            row.rays_per_sample,
            row.resident_per_tri,
            row.peak_per_tri,
            p[0],
            p[1],
            p[2],
            p[3],
            row.bvh_fingerprint
        );
        rows.push(row);
    }
    // Logarithmic growth adds the same cost for each tenfold of triangles.
    let steps: Vec<String> = rows.windows(2).map(|w| format!("{:+.0}", w[1].ns_per_ray - w[0].ns_per_ray)).collect();
    if !steps.is_empty() {
        println!("  ns/ray added per tenfold of triangles: {}", steps.join(", "));
    }
    let fit = log2_fit(&rows);
    if let Some((a, b)) = fit {
        println!("  fit: ns/ray = {a:.1} + {b:.2} log2(n)");
        for r in &rows {
            let f = a + b * (r.triangles as f64).log2();
            println!("    {:>10}: measured / fit x{:.3}", r.triangles, r.ns_per_ray / f);
        }
    }
    plot(&args.plot, &rows, fit, args)?;
    println!("  plot written to {}", args.plot.display());
    Ok(rows)
}

/// Builds and renders the scene of about `n` triangles.
fn measure(n: u64, args: &ScalingArgs) -> anyhow::Result<Row> {
    reset_peak();
    let (_, rss0) = memory_mib();
    let t = CpuClock::start();
    let scene = scene(rings_for(n), args);
    let scene_cpu_seconds = t.seconds();
    let (_, rss1) = memory_mib();
    let triangles = scene.geometry.primitives().len();
    let plan = PassPlan { pass: PassSize::Fixed(args.spp), ..PassPlan::new(PassBudget::Samples(args.spp), 7) };
    let mut best = f64::INFINITY;
    let mut rays = 0;
    for _ in 0..args.repeats.max(1) {
        let t = CpuClock::start();
        let r = Integrator::Pt.render_pixels(&scene, plan.clone())?.rays;
        best = best.min(t.seconds());
        rays = r.extension + r.shadow;
    }
    let (peak, _) = memory_mib();
    let m = scene.geometry.memory();
    let per = |bytes: usize| bytes as f64 / triangles as f64;
    let mib = |v: f64| v * 1024.0 * 1024.0 / triangles as f64;
    let samples = args.width as f64 * args.height as f64 * args.spp as f64;
    let bvh_seconds = scene.geometry.bvh_stats().build_time.as_secs_f64();
    let bvh_fingerprint = scene.geometry.bvh_fingerprint();
    let prims = scene.geometry.primitives().to_vec();
    drop(scene);
    let t = CpuClock::start();
    let rebuilt = Geometry::new(prims);
    let bvh_cpu_seconds = t.seconds();
    drop(rebuilt);
    Ok(Row {
        triangles,
        bvh_seconds,
        bvh_cpu_seconds,
        scene_cpu_seconds,
        ns_per_ray: best * 1e9 / rays.max(1) as f64,
        rays_per_sample: rays as f64 / samples,
        resident_per_tri: mib(rss1 - rss0),
        peak_per_tri: mib(peak - rss0),
        parts_per_tri: [per(m.primitives + m.attributes), per(m.leaf_triangles), per(m.ids), per(m.nodes)],
        bvh_fingerprint,
    })
}

/// Resets VmHWM to the current resident set; false where the kernel refuses.
fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// Rings of the displaced sphere closest to `n` triangles (4 r² - 4 r of them).
fn rings_for(n: u64) -> u32 {
    ((1.0 + (1.0 + n as f64).sqrt()) / 2.0).round().max(2.0) as u32
}

/// The displaced sphere of `rings` rings (2 rings segments), triangle by triangle, so no list of
/// them is held besides the scene's own.
fn displaced_sphere(rings: u32) -> impl Iterator<Item = [Vec3; 3]> {
    let segments = 2 * rings;
    let at = move |i: u32, j: u32| {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        let phi = std::f32::consts::TAU * (j % segments) as f32 / segments as f32;
        let d = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
        let bump = 0.08 * ((9.0 * d.x).sin() * (7.0 * d.y).sin() * (11.0 * d.z).sin())
            + 0.02 * (40.0 * d.x + 33.0 * d.y).sin();
        (1.0 + bump) * d
    };
    (0..rings).flat_map(move |i| {
        (0..segments).flat_map(move |j| {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            let top = (i > 0).then_some([a, b, d]);
            let bottom = (i + 1 < rings).then_some([b, c, d]);
            top.into_iter().chain(bottom)
        })
    })
}

fn quad(o: Vec3, u: Vec3, v: Vec3) -> [([Vec3; 3], Option<[Vec3; 3]>); 2] {
    [([o, o + u, o + u + v], None), ([o, o + u + v, o + v], None)]
}

/// The scene: the displaced sphere of `rings` rings in a 4 × 4 × 4 box, a quad light, the camera.
fn scene(rings: u32, args: &ScalingArgs) -> Scene {
    let mut b = SceneBuilder::new();
    let grey = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(0.6) }));
    let red = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::new(0.6, 0.1, 0.1) }));
    b.add_triangles(displaced_sphere(rings).map(|p| (p, None)), grey, Rgb::ZERO, false);
    let (x, y, z) = (4.0 * Vec3::X, 4.0 * Vec3::Y, 4.0 * Vec3::Z);
    let lo = Vec3::splat(-2.0);
    let walls = [quad(lo, z, x), quad(lo + y, x, z), quad(lo, x, y), quad(lo + x, y, z)];
    b.add_triangles(walls.into_iter().flatten(), grey, Rgb::ZERO, false);
    b.add_triangles(quad(lo, y, z), red, Rgb::ZERO, false);
    let light = quad(Vec3::new(-0.5, 1.99, -0.5), Vec3::X, Vec3::Z);
    b.add_triangles(light, grey, Rgb::splat(12.0), true);
    let position = Vec3::new(0.0, 0.3, 7.0);
    let camera = Camera {
        position,
        rotation: Camera::look_at_rotation(position, Vec3::ZERO, Vec3::Y).unwrap_or(Mat3::IDENTITY),
        tan_half_fov: 20f32.to_radians().tan(),
        width: args.width,
        height: args.height,
        lens_radius: 0.0,
        focus_distance: 1.0,
        filter: Default::default(),
    };
    let settings = RenderSettings { max_depth: args.max_depth, spp: args.spp, seed: 7, manifold: ManifoldMode::Off };
    b.build(camera, settings)
}

/// Least-squares a, b of ns/ray = a + b log2(n); None for fewer than two sizes.
pub fn log2_fit(rows: &[Row]) -> Option<(f64, f64)> {
    if rows.len() < 2 {
        return None;
    }
    let k = rows.len() as f64;
    let xs: Vec<f64> = rows.iter().map(|r| (r.triangles as f64).log2()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / k, rows.iter().map(|r| r.ns_per_ray).sum::<f64>() / k);
    let sxy: f64 = xs.iter().zip(rows).map(|(x, r)| (x - mx) * (r.ns_per_ray - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let b = sxy / sxx;
    Some((my - b * mx, b))
}

fn plot(path: &Path, rows: &[Row], fit: Option<(f64, f64)>, args: &ScalingArgs) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let err = |e: DrawingAreaErrorKind<std::io::Error>| anyhow::anyhow!("plotting {}: {e}", path.display());
    let (n0, n1) = (rows[0].triangles as f64, rows[rows.len() - 1].triangles as f64);
    let y1 = rows.iter().map(|r| r.ns_per_ray).fold(0.0, f64::max) * 1.25;
    let root = SVGBackend::new(path, (640, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("path tracer, {}x{} {} spp: cost per ray vs triangles", args.width, args.height, args.spp),
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((n0 / 2.0..n1 * 2.0).log_scale(), 0.0..y1.max(1.0))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("triangles")
        .y_desc(format!("CPU ns per ray ({} thread{})", args.threads, if args.threads == 1 { "" } else { "s" }))
        .x_label_formatter(&|v| format!("{v:.0e}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(err)?;
    let blue = RGBColor(40, 90, 200);
    let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.triangles as f64, r.ns_per_ray)).collect();
    chart
        .draw_series(LineSeries::new(pts.clone(), blue.stroke_width(2)))
        .map_err(err)?
        .label("measured")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(2)));
    chart.draw_series(pts.iter().map(|p| Circle::new(*p, 4, blue.filled()))).map_err(err)?;
    if let Some((a, b)) = fit {
        let grey = RGBColor(120, 120, 120);
        let line: Vec<(f64, f64)> = (0..=40)
            .map(|i| (n0 / 2.0) * (4.0 * n1 / n0).powf(i as f64 / 40.0))
            .map(|n| (n, a + b * n.log2()))
            .collect();
        chart
            .draw_series(DashedLineSeries::new(line, 6, 4, grey.stroke_width(1)))
            .map_err(err)?
            .label(format!("fit {a:.0} + {b:.1} log2(n)"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(1)));
    }
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.8)).draw().map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The Metropolis chains on one and two threads: `mutations_per_pixel` mutations per pixel of
/// `scene` with the default settings. The rate is the mutations over the wall time of the rounds,
/// which hold the chains' mutations and the direct pass (it runs beside them); the bootstrap and
/// the chains' start are timed apart and left out. Each run's time profile says how much of the
/// CPU work was serial and how well the tasks filled the threads, in CPU time (independent of
/// other load on the machine). The last line puts them together: the two-thread run's task costs
/// scheduled greedily on two threads, over the growth of its CPU work from the one-thread run's, is
/// the ratio two uncontended cores would give.
pub fn mlt_threads(scene: &Scene, mutations_per_pixel: u64) -> anyhow::Result<()> {
    let pixels = scene.camera.width as u64 * scene.camera.height as u64;
    println!("\nmlt: {mutations_per_pixel} mutations per pixel, default settings (direct pass included)");
    let (mut rates, mut work, mut last) = ([0.0f64; 2], [0u64; 2], None);
    for (i, threads) in [1, 2].into_iter().enumerate() {
        let settings = metropolis::MltSettings { seed: scene.settings.seed, mutations_per_pixel, ..Default::default() };
        let total = settings.total_mutations(pixels);
        let run = pool(threads)?.install(|| {
            super::mlt_for(scene, Budget::Mutations(total), metropolis::MltTarget::Multiplexed, settings)
        })?;
        rates[i] = run.mutations as f64 / run.rounds_seconds.max(1e-9);
        work[i] = run.profile.work();
        let p = &run.profile;
        last = Some(p.clone());
        println!(
            "  {threads} thread{}: {:>8.3} M mutations/s over {:.2} s of rounds (bootstrap {:.2} s and chain start {:.3} s apart); process CPU in the rounds {:.2} s, {:.2} s of it in the profile's work",
            if threads == 1 { " " } else { "s" },
            rates[i] / 1e6,
            run.rounds_seconds,
            run.bootstrap_seconds,
            run.start_seconds,
            run.rounds_cpu_seconds,
            p.work() as f64 * 1e-9
        );
        println!("    profile: {}", p.summary());
    }
    println!("  2-thread / 1-thread: x{:.2}", rates[1] / rates[0]);
    if let (true, Some(p)) = (work[0] > 0, &last) {
        let growth = work[1] as f64 / work[0] as f64;
        println!(
            "  from CPU time: x{:.2} on two uncontended cores (the two-thread run's schedule x{:.3}, its work x{growth:.3} the one-thread run's CPU)",
            p.predicted_speedup() / growth,
            p.predicted_speedup()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(triangles: usize, ns_per_ray: f64) -> Row {
        Row {
            triangles,
            bvh_seconds: 0.0,
            bvh_cpu_seconds: 0.0,
            scene_cpu_seconds: 0.0,
            ns_per_ray,
            rays_per_sample: 1.0,
            resident_per_tri: 0.0,
            peak_per_tri: 0.0,
            parts_per_tri: [0.0; 4],
            bvh_fingerprint: 0,
        }
    }

    #[test]
    fn the_fit_recovers_an_exact_logarithm_and_needs_two_sizes() {
        let rows: Vec<Row> = [1usize << 10, 1 << 14, 1 << 20].map(|n| row(n, 100.0 + 5.0 * (n as f64).log2())).into();
        let (a, b) = log2_fit(&rows).unwrap();
        assert!((a - 100.0).abs() < 1e-9 && (b - 5.0).abs() < 1e-9, "{a} {b}");
        assert!(log2_fit(&rows[..1]).is_none());
    }

    #[test]
    fn the_sphere_has_the_triangles_its_rings_give() {
        for n in SIZES {
            let r = rings_for(n);
            let count = if n <= 100_000 { displaced_sphere(r).count() as u64 } else { 4 * r as u64 * (r as u64 - 1) };
            assert_eq!(count, 4 * r as u64 * (r as u64 - 1));
            assert!((count as f64 / n as f64 - 1.0).abs() < 0.05, "{n}: {count}");
        }
    }
}
