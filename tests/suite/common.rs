//! Shared helpers of the cross-crate tests: scenes built in code, per-pixel statistics and the
//! statistical comparisons the tests assert with.

use glam::{DVec3, Mat3, Mat4, Vec3};
use pathspace::camera::Camera;
use pathspace::color::Rgb;
use pathspace::integrators::{PixelEstimator, SampleOutput};
use pathspace::lights::{Light, PointLight};
use pathspace::materials::{Diffuse, Material};
use pathspace::sampling::{pixel_seed, IndependentSampler, SeedDomain};
use pathspace::scene::{RenderSettings, Scene, SceneBuilder};
use rayon::prelude::*;

mod estimators;
mod mlt;
mod shared;
pub use estimators::{assert_estimator_matches_pt, caustic_box, diffuse_box, glass_box};
pub use mlt::{mlt_chains_image, mlt_run_stats, mlt_session};
pub use shared::{shared_batch_stats, shared_pixel_stats};

/// Two triangles of the unit square [-1, 1]² in z = 0 (facing +z) under `m`.
pub fn rect(m: Mat4) -> Vec<([Vec3; 3], Option<[Vec3; 3]>)> {
    let c = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(x, y)| m.transform_point3(Vec3::new(x, y, 0.0)));
    vec![([c[0], c[1], c[2]], None), ([c[0], c[2], c[3]], None)]
}

/// A camera at `pos` looking at `target`.
pub fn camera(pos: Vec3, target: Vec3, fov_deg: f32, w: u32, h: u32) -> Camera {
    Camera {
        position: pos,
        rotation: Camera::look_at_rotation(pos, target, Vec3::Y).unwrap_or(Mat3::IDENTITY),
        tan_half_fov: (fov_deg.to_radians() * 0.5).tan(),
        width: w,
        height: h,
        lens_radius: 0.0,
        focus_distance: 1.0,
        filter: Default::default(),
    }
}

/// Extra objects of the code-built Cornell box.
#[derive(Clone, Copy, Debug, Default)]
pub struct CornellExtras {
    /// A sphere of this material in the middle of the floor.
    pub sphere: Option<Material>,
    /// Half the side of the square light; 0 means the default 0.25 (a light a sixteenth of the
    /// ceiling).
    pub light_half_size: f32,
}

/// The walls of the Cornell box, a cube [-1, 1]³ open towards +z, mapped by `world`.
pub fn cornell_walls(world: Mat4) -> SceneBuilder {
    let mut b = SceneBuilder::new();
    let white = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(0.73) }));
    let red = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::new(0.63, 0.065, 0.05) }));
    let green = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::new(0.14, 0.45, 0.091) }));
    let black = Rgb::ZERO;
    let t = |m: Mat4| world * m;
    use std::f32::consts::FRAC_PI_2;
    // Floor (faces +y), ceiling (faces -y), back (faces +z), left red (faces +x), right green (faces -x).
    b.add_triangles(
        rect(t(Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)) * Mat4::from_rotation_x(-FRAC_PI_2))),
        white,
        black,
        false,
    );
    b.add_triangles(
        rect(t(Mat4::from_translation(Vec3::new(0.0, 1.0, 0.0)) * Mat4::from_rotation_x(FRAC_PI_2))),
        white,
        black,
        false,
    );
    b.add_triangles(rect(t(Mat4::from_translation(Vec3::new(0.0, 0.0, -1.0)))), white, black, false);
    b.add_triangles(
        rect(t(Mat4::from_translation(Vec3::new(-1.0, 0.0, 0.0)) * Mat4::from_rotation_y(FRAC_PI_2))),
        red,
        black,
        false,
    );
    b.add_triangles(
        rect(t(Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0)) * Mat4::from_rotation_y(-FRAC_PI_2))),
        green,
        black,
        false,
    );
    b
}

/// The camera of the Cornell box, in front of its opening, mapped by `world`.
pub fn cornell_camera(world: Mat4, w: u32, h: u32) -> Camera {
    camera(world.transform_point3(Vec3::new(0.0, 0.0, 3.4)), world.transform_point3(Vec3::ZERO), 40.0, w, h)
}

/// A square light of half side `half` at height `y` under the Cornell box's ceiling, facing down.
pub fn cornell_light(b: &mut SceneBuilder, world: Mat4, y: f32, half: f32, emission: Rgb) {
    use std::f32::consts::FRAC_PI_2;
    let white = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(0.73) }));
    let light_m = Mat4::from_translation(Vec3::new(0.0, y, 0.0))
        * Mat4::from_rotation_x(FRAC_PI_2)
        * Mat4::from_scale(Vec3::new(half, half, 1.0));
    b.add_triangles(rect(world * light_m), white, emission, false);
}

/// The Cornell box ([`cornell_walls`]) with a small area light under the ceiling, mapped by `world`
/// (scale and offset) together with its camera.
pub fn cornell(world: Mat4, extras: CornellExtras, w: u32, h: u32) -> Scene {
    let mut b = cornell_walls(world);
    // Light: a 0.5 x 0.5 square just below the ceiling, facing down.
    let half = if extras.light_half_size > 0.0 { extras.light_half_size } else { 0.25 };
    cornell_light(&mut b, world, 0.99, half, Rgb::new(17.0, 12.0, 4.0));
    if let Some(m) = extras.sphere {
        let mat = b.add_material(m);
        let c = world.transform_point3(Vec3::new(0.0, -0.55, 0.0));
        let r = world.transform_vector3(Vec3::new(0.45, 0.0, 0.0)).length();
        b.add_sphere(c, r, mat, Rgb::ZERO, false);
    }
    b.build(cornell_camera(world, w, h), RenderSettings::default())
}

/// A diffuse plane z = 0 (size 2·half) under a point light, seen from above.
pub fn plane_under_point_light(albedo: f32, light_pos: Vec3, intensity: f32, w: u32, h: u32) -> Scene {
    let mut b = SceneBuilder::new();
    let m = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(albedo) }));
    b.add_triangles(rect(Mat4::from_scale(Vec3::splat(10.0))), m, Rgb::ZERO, false);
    b.add_light(Light::Point(PointLight { position: light_pos, intensity: Rgb::splat(intensity) }));
    let cam = camera(Vec3::new(0.3, -0.2, 4.0), Vec3::ZERO, 60.0, w, h);
    b.build(cam, RenderSettings::default())
}

/// Per-pixel sample mean and variance of the mean, from `n` independent samples of each pixel.
#[derive(Clone, Debug)]
pub struct PixelStats {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Mean of each pixel.
    pub mean: Vec<DVec3>,
    /// Estimated variance of each mean (sample variance / n).
    pub var: Vec<DVec3>,
    /// When the variance comes from this many batch images rather than from many samples.
    pub batches: Option<u32>,
}

/// Per-pixel statistics from `batches` independent renders of `spp` samples per pixel each (through
/// the orchestrator, so light-tracing splats count). The variance comes from the spread of the batch
/// images, so each pixel's z-score follows Student's t with `batches - 1` degrees of freedom; the
/// chi-square assertions correct for that.
pub fn batch_stats(scene: &Scene, est: &dyn PixelEstimator, spp: u32, batches: u32, seed: u64) -> PixelStats {
    use pathspace::film::Film;
    use pathspace::integrators::{render_pass, Progress};
    let (w, h) = (scene.camera.width, scene.camera.height);
    let n = (w * h) as usize;
    let (mut s1, mut s2) = (vec![DVec3::ZERO; n], vec![DVec3::ZERO; n]);
    for b in 0..batches {
        let mut film = Film::new(w, h);
        render_pass(
            scene,
            est,
            seed.wrapping_mul(1_000_003).wrapping_add(b as u64),
            0,
            spp,
            &mut film,
            &Progress::default(),
        )
        .unwrap();
        assert_eq!(film.dropped(), 0, "non-finite samples were dropped");
        let img = film.image(1.0 / spp as f64, 1.0 / spp as f64);
        for (i, v) in img.iter().enumerate() {
            let v = v.as_dvec3();
            s1[i] += v;
            s2[i] += v * v;
        }
    }
    let bf = batches as f64;
    let mean: Vec<DVec3> = s1.iter().map(|v| *v / bf).collect();
    let var =
        s2.iter().zip(&mean).map(|(q, m)| ((*q / bf - *m * *m) * bf / (bf - 1.0)).max(DVec3::ZERO) / bf).collect();
    PixelStats { width: w, height: h, mean, var, batches: Some(batches) }
}

/// Runs `n` samples per pixel with seeds derived from `seed`, keeping per-pixel statistics.
pub fn pixel_stats(scene: &Scene, est: &dyn PixelEstimator, n: u32, seed: u64) -> PixelStats {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let (mean, var): (Vec<DVec3>, Vec<DVec3>) = (0..w * h)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let (mut s1, mut s2) = (DVec3::ZERO, DVec3::ZERO);
            let mut out = SampleOutput::default();
            for k in 0..n {
                let mut sampler = IndependentSampler::new(pixel_seed(seed, SeedDomain::PixelSample, i as u64, k));
                out.value = Rgb::ZERO;
                est.estimate(scene, x, y, &mut sampler, &mut out);
                let v = out.value.as_dvec3();
                assert!(v.is_finite(), "non-finite sample at pixel ({x}, {y})");
                s1 += v;
                s2 += v * v;
            }
            let nf = n as f64;
            let m = s1 / nf;
            let var = ((s2 / nf - m * m) * nf / (nf - 1.0)).max(DVec3::ZERO) / nf;
            (m, var)
        })
        .unzip();
    PixelStats { width: w, height: h, mean, var, batches: None }
}

impl PixelStats {
    /// Means of k x k blocks of pixels, with their variances. Estimators with heavy tails (a rare path
    /// that finds a light through glass) have skewed per-pixel means; block means gather more of the
    /// rare events, so the normal approximation behind the chi-square test holds.
    pub fn blocks(&self, k: u32) -> PixelStats {
        let (bw, bh) = (self.width / k, self.height / k);
        let mut mean = vec![DVec3::ZERO; (bw * bh) as usize];
        let mut var = vec![DVec3::ZERO; (bw * bh) as usize];
        let kk = (k * k) as f64;
        for y in 0..bh * k {
            for x in 0..bw * k {
                let i = (y * self.width + x) as usize;
                let j = ((y / k) * bw + x / k) as usize;
                mean[j] += self.mean[i] / kk;
                var[j] += self.var[i] / (kk * kk);
            }
        }
        PixelStats { width: bw, height: bh, mean, var, batches: self.batches }
    }
}

/// One-sided upper critical value of the standard normal at significance `alpha` (Acklam's rational
/// approximation of the inverse normal cdf, relative error below 1e-9).
#[allow(clippy::excessive_precision)] // the published coefficients, as printed
pub fn normal_quantile_upper(alpha: f64) -> f64 {
    let p = 1.0 - alpha;
    let a = [
        -3.969683028665376e+01,
        2.209460984245205e+02,
        -2.759285104469687e+02,
        1.383577518672690e+02,
        -3.066479806614716e+01,
        2.506628274631000e+00,
    ];
    let b = [
        -5.447609879822406e+01,
        1.615858368580409e+02,
        -1.556989798598866e+02,
        6.680131188771972e+01,
        -1.328068155288572e+01,
    ];
    let c = [
        -7.784894002430293e-03,
        -3.223964580411365e-01,
        -2.400758277161838e+00,
        -2.549732539343734e+00,
        4.374664141464968e+00,
        2.938163982698783e+00,
    ];
    let d = [7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00];
    let plow = 0.02425;
    if p > 1.0 - plow {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5])
            / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0)
    } else if p >= plow {
        let q = p - 0.5;
        let r = q * q;
        (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q
            / (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0)
    } else {
        let q = (-2.0 * p.ln()).sqrt();
        (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5])
            / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0)
    }
}

/// Chi-square statistic of per-pixel agreement between two independent estimates in colour channel
/// `c`, summed over the pixels whose combined variance is positive: (statistic, degrees of freedom).
/// Pixels are independent; the channels of one pixel are not, so each channel is tested on its own.
pub fn chi2_between(a: &PixelStats, b: &PixelStats, c: usize) -> (f64, usize) {
    let mut chi2 = 0.0;
    let mut dof = 0;
    for i in 0..a.mean.len() {
        {
            let v = a.var[i][c] + b.var[i][c];
            let d = a.mean[i][c] - b.mean[i][c];
            if v > 0.0 {
                chi2 += d * d / v;
                dof += 1;
            } else {
                assert!(
                    d.abs() < 1e-9,
                    "pixel {i} channel {c}: zero variance but means {} vs {}",
                    a.mean[i][c],
                    b.mean[i][c]
                );
            }
        }
    }
    (chi2, dof)
}

/// Chi-square statistic of an estimate against exact per-pixel values in colour channel `c`.
pub fn chi2_against(a: &PixelStats, c: usize, exact: impl Fn(usize) -> DVec3) -> (f64, usize) {
    let mut chi2 = 0.0;
    let mut dof = 0;
    for i in 0..a.mean.len() {
        let e = exact(i);
        {
            let d = a.mean[i][c] - e[c];
            if a.var[i][c] > 0.0 {
                chi2 += d * d / a.var[i][c];
                dof += 1;
            } else {
                assert!(
                    d.abs() <= 1e-6 * e[c].abs().max(1e-6),
                    "pixel {i} channel {c}: {} vs exact {}",
                    a.mean[i][c],
                    e[c]
                );
            }
        }
    }
    (chi2, dof)
}

/// Asserts that two estimates agree in every channel, each channel at significance `alpha`.
pub fn assert_agree(what: &str, a: &PixelStats, b: &PixelStats, alpha: f64) {
    for c in 0..3 {
        let (chi2, dof) = chi2_between(a, b, c);
        assert_chi2(&format!("{what} (channel {c})"), (chi2 / t_inflation(a, b), dof), alpha);
    }
}

/// Expected value of a squared z-score whose variance was estimated from few batches: Student's t with
/// nu degrees of freedom has E[t²] = nu / (nu - 2). With two independent estimates the smaller batch
/// count is the conservative choice of nu.
pub fn t_inflation(a: &PixelStats, b: &PixelStats) -> f64 {
    match a.batches.into_iter().chain(b.batches).min() {
        Some(n) => {
            let nu = n as f64 - 1.0;
            nu / (nu - 2.0)
        }
        None => 1.0,
    }
}

/// Image mean of channel-weighted luminance with its standard error (pixels are independent; the
/// channels of one pixel are bounded as fully correlated).
pub fn mean_luminance(a: &PixelStats) -> (f64, f64) {
    let wts = pathspace::color::LUMINANCE_WEIGHTS;
    let n = a.mean.len() as f64;
    let m = a.mean.iter().map(|v| v.dot(wts)).sum::<f64>() / n;
    let var = a
        .var
        .iter()
        .map(|v| {
            let s = v.x.sqrt() * wts.x + v.y.sqrt() * wts.y + v.z.sqrt() * wts.z;
            s * s
        })
        .sum::<f64>()
        / (n * n);
    (m, var.sqrt())
}

/// Asserts a chi-square statistic is consistent with its degrees of freedom at significance `alpha`
/// (Wilson–Hilferty normal approximation, accurate for the hundreds of degrees of freedom used here).
pub fn assert_chi2(what: &str, (chi2, dof): (f64, usize), alpha: f64) {
    assert!(dof > 0, "{what}: no degrees of freedom");
    let k = dof as f64;
    let z = ((chi2 / k).cbrt() - (1.0 - 2.0 / (9.0 * k))) / (2.0 / (9.0 * k)).sqrt();
    let crit = normal_quantile_upper(alpha);
    println!("{what}: chi2 = {chi2:.1} over {dof} dof (z = {z:.2}, critical {crit:.2} at alpha = {alpha})");
    assert!(z < crit, "{what}: chi2 = {chi2:.1} over {dof} dof is too large (z = {z:.2} >= {crit:.2})");
}

/// Twelve triangles of the closed cube [-1, 1]³ under `m`, facing outwards, built from eight shared
/// corners so that neighbouring faces meet along bit-identical edges.
pub fn cube(m: Mat4) -> Vec<([Vec3; 3], Option<[Vec3; 3]>)> {
    let v = |i: usize| {
        let s = |b: usize| if i & b != 0 { 1.0 } else { -1.0 };
        m.transform_point3(Vec3::new(s(1), s(2), s(4)))
    };
    // Corners of each face as bit indices (x = 1, y = 2, z = 4), in cyclic order.
    let faces = [[0, 2, 6, 4], [1, 5, 7, 3], [0, 4, 5, 1], [2, 3, 7, 6], [0, 1, 3, 2], [4, 6, 7, 5]];
    faces.iter().flat_map(|f| [([v(f[0]), v(f[2]), v(f[1])], None), ([v(f[0]), v(f[3]), v(f[2])], None)]).collect()
}

/// A closed white cube [-1, 1]³ under `world` holding an area light under its top and a point
/// light, seen from outside: no light can reach the camera, so every pixel must be exactly black.
pub fn closed_box(world: Mat4, w: u32, h: u32) -> Scene {
    let mut b = SceneBuilder::new();
    let white = b.add_material(Material::Diffuse(Diffuse { albedo: Rgb::splat(0.8) }));
    b.add_triangles(cube(world), white, Rgb::ZERO, false);
    let light = world
        * Mat4::from_translation(Vec3::new(0.0, 0.9, 0.0))
        * Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2)
        * Mat4::from_scale(Vec3::splat(0.3));
    b.add_triangles(rect(light), white, Rgb::splat(20.0), false);
    let intensity = world.transform_vector3(Vec3::X).length_squared();
    b.add_light(Light::Point(PointLight {
        position: world.transform_point3(Vec3::new(0.3, -0.2, 0.1)),
        intensity: Rgb::splat(5.0 * intensity),
    }));
    let cam = camera(world.transform_point3(Vec3::new(3.0, 2.5, 4.0)), world.transform_point3(Vec3::ZERO), 45.0, w, h);
    b.build(cam, RenderSettings::default())
}

/// Per-pixel statistics of independent images of a `w` x `h` raster (one per seed): the mean image
/// and the variance of that mean from the images' spread.
pub fn run_stats(images: &[Vec<Rgb>], w: u32, h: u32) -> PixelStats {
    let n = images[0].len();
    let rf = images.len() as f64;
    let mean: Vec<DVec3> = (0..n).map(|i| images.iter().map(|im| im[i].as_dvec3()).sum::<DVec3>() / rf).collect();
    let var = (0..n)
        .map(|i| images.iter().map(|im| (im[i].as_dvec3() - mean[i]).powf(2.0)).sum::<DVec3>() / (rf - 1.0) / rf)
        .collect();
    PixelStats { width: w, height: h, mean, var, batches: Some(images.len() as u32) }
}

/// Asserts two image mean luminances with standard errors agree (two-sided z-test at `alpha`).
pub fn assert_same_mean(what: &str, (a, sa): (f64, f64), (b, sb): (f64, f64), alpha: f64) {
    let se = (sa * sa + sb * sb).sqrt();
    let z = (a - b) / se;
    println!("{what}: {a:.6e} +- {sa:.1e} vs {b:.6e} +- {sb:.1e} ({:+.3}%, z = {z:.2})", 100.0 * (a / b - 1.0));
    assert!(a.is_finite() && se.is_finite() && se > 0.0, "{what}: mean {a}, standard error {se}");
    assert!(z.abs() < normal_quantile_upper(alpha / 2.0), "{what}: means differ significantly (z = {z:.2})");
}

/// Independent renders against `reference` in 2 x 2 blocks, for estimators whose chains deposit
/// along their walks (neighbouring pixels of one render are correlated): the blocks' variance comes
/// from the renders' block means, not from the pixels' variances.
pub fn assert_blocks_agree(what: &str, images: &[Vec<Rgb>], (w, h): (u32, u32), reference: &PixelStats, alpha: f64) {
    let blocks: Vec<Vec<Rgb>> = images.iter().map(|im| block_means(im, w, 2)).collect();
    let stats = run_stats(&blocks, w / 2, h / 2);
    assert_agree(what, &stats, &reference.blocks(2), alpha);
}

/// The means of the k x k blocks of a `w`-wide image.
pub fn block_means(image: &[Rgb], w: u32, k: u32) -> Vec<Rgb> {
    let (w, k) = (w as usize, k as usize);
    let (bw, bh) = (w / k, image.len() / w / k);
    let mut out = vec![Rgb::ZERO; bw * bh];
    for (i, p) in image.iter().enumerate() {
        let (x, y) = (i % w, i / w);
        if x < bw * k && y < bh * k {
            out[(y / k) * bw + x / k] += *p / (k * k) as f32;
        }
    }
    out
}
