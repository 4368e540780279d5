//! Lights at infinity against closed forms: the environment map's direction density integrates to
//! one, matches its samples (chi-square) and inverts them; emitted rays from the scene's disk carry
//! each light's power.

use super::*;
use crate::color::luminance;
use crate::sampling::{warp, IndependentSampler, Sampler};
use crate::stats::chi2_test;
use glam::Mat3;
use std::f32::consts::PI;

/// A 32 x 16 map with a smooth sky, a bright spot and a black band (never sampled), rotated.
fn map() -> EnvironmentLight {
    let (w, h) = (32usize, 16usize);
    let mut t = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let base = Rgb::new(0.2 + 0.05 * x as f32 / w as f32, 0.4, 0.9 - 0.04 * y as f32);
            let v = if (10..12).contains(&y) {
                Rgb::ZERO
            } else if (5..7).contains(&x) && (3..5).contains(&y) {
                Rgb::splat(60.0)
            } else {
                base
            };
            t.push(v);
        }
    }
    let rot = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
    let mut l = EnvironmentLight::new(t, w, h, rot);
    l.sphere = SceneSphere { center: Vec3::new(0.5, -1.0, 2.0), radius: 3.0 };
    l
}

#[test]
fn environment_pdf_integrates_to_one() {
    let env = map();
    let mut s = IndependentSampler::new(11);
    let n = 400_000;
    let (mut s1, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let w = warp::sample_uniform_sphere(s.next_2d());
        let v = (env.pdf_direction(w).0 / warp::pdf_uniform_sphere()) as f64;
        s1 += v;
        s2 += v * v;
    }
    let m = s1 / n as f64;
    let se = ((s2 / n as f64 - m * m) / n as f64).sqrt();
    // Two-sided z-test at significance 1e-4 (critical 3.89).
    assert!(((m - 1.0) / se).abs() < 3.89, "integral {m} +- {se}");
}

#[test]
fn environment_samples_follow_the_pdf() {
    let env = map();
    // Bins uniform in solid angle: (cos theta, phi) about world +z, 16 x 32 of them.
    let (bz, bp, n) = (16usize, 32usize, 300_000usize);
    let bin = |w: Vec3| {
        let z = (((w.z + 1.0) * 0.5 * bz as f32) as usize).min(bz - 1);
        let phi = w.y.atan2(w.x).rem_euclid(2.0 * PI);
        z * bp + ((phi / (2.0 * PI) * bp as f32) as usize).min(bp - 1)
    };
    let mut obs = vec![0.0; bz * bp];
    let mut s = IndependentSampler::new(5);
    for _ in 0..n {
        let (wi, le, pdf) = env.sample_direction(s.next_2d()).expect("the map is not black");
        // Radiance may be zero at a sample: the piecewise-constant density covers the bilinear
        // blend's whole footprint (half a texel into the black band around it).
        assert!(pdf.0 > 0.0 && le.min_element() >= 0.0);
        assert!((pdf.0 - env.pdf_direction(wi).0).abs() <= 2e-3 * pdf.0, "{} vs {}", pdf.0, env.pdf_direction(wi).0);
        obs[bin(wi)] += 1.0;
    }
    // Expected counts: the pdf integrated over each bin by a 48 x 48 midpoint rule (dω = dz dphi).
    let k = 48usize;
    let exp: Vec<f64> = (0..bz * bp)
        .map(|b| {
            let (zi, pi) = (b / bp, b % bp);
            let (dz, dp) = (2.0 / (bz * k) as f32, 2.0 * PI / (bp * k) as f32);
            let mut sum = 0.0f64;
            for a in 0..k {
                for c in 0..k {
                    let z = -1.0 + (zi * k + a) as f32 * dz + 0.5 * dz;
                    let phi = (pi * k + c) as f32 * dp + 0.5 * dp;
                    let r = (1.0 - z * z).max(0.0).sqrt();
                    let w = Vec3::new(r * phi.cos(), r * phi.sin(), z);
                    sum += (env.pdf_direction(w).0 * dz * dp) as f64;
                }
            }
            sum * n as f64
        })
        .collect();
    let r = chi2_test(&obs, &exp, 5.0);
    assert!(r.passes(1e-4), "{r:?}");
}

#[test]
fn environment_sample_and_inverse_round_trip() {
    let env = map();
    let mut s = IndependentSampler::new(8);
    for _ in 0..5000 {
        let u = s.next_2d();
        let (wi, _, _) = env.sample_direction(u).unwrap();
        let back = env.invert_direction(wi);
        let (wi2, _, _) = env.sample_direction(back).unwrap();
        assert!((wi - wi2).length() < 1e-3, "{u} -> {wi} -> {back} -> {wi2}");
        assert!((back - u).abs().max_element() < 1e-2, "{u} -> {back}");
    }
}

/// E[Le / (pdf_pos pdf_dir)] over emitted rays (whose direction is the disk's normal) is the power.
#[test]
fn infinite_lights_emit_their_power() {
    let sphere = SceneSphere { center: Vec3::new(0.5, -1.0, 2.0), radius: 3.0 };
    let lights = [
        Light::Environment(Box::new(map())),
        Light::Constant(ConstantLight { radiance: Rgb::new(0.5, 1.0, 2.0), sphere }),
        Light::Directional(DirectionalLight {
            direction: Vec3::new(0.0, -0.6, 0.8),
            irradiance: Rgb::splat(3.0),
            sphere,
        }),
    ];
    let g = crate::geometry::Geometry::new(Vec::new());
    for (k, light) in lights.iter().enumerate() {
        let mut s = IndependentSampler::new(40 + k as u64);
        let n = 200_000;
        let (mut s1, mut s2) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let (uc, up, ud) = (s.next_1d(), s.next_2d(), s.next_2d());
            let e = light.sample_le(&g, uc, up, ud).unwrap();
            assert!((e.pdf_pos.0 - light.pdf_emission_position().0).abs() < 1e-9);
            if !light.is_delta() {
                let p = light.pdf_emission_direction(Vec3::ZERO, e.dir).0;
                assert!((p - e.pdf_dir.0).abs() <= 2e-3 * p, "{p} vs {}", e.pdf_dir.0);
            }
            // The origin lies on the disk a radius before the centre.
            assert!(((e.p - sphere.center).dot(e.dir) + sphere.radius).abs() < 1e-3);
            let v = (luminance(e.le) / (e.pdf_pos.0 * e.pdf_dir.0)) as f64;
            s1 += v;
            s2 += v * v;
        }
        let m = s1 / n as f64;
        let se = ((s2 / n as f64 - m * m) / n as f64).sqrt();
        let power = light.power(&g) as f64;
        assert!((m - power).abs() <= 3.89 * se.max(1e-6 * power), "light {k}: {m} +- {se} vs {power}");
    }
}

#[test]
fn escaped_radiance_and_next_event_agree() {
    // Next-event samples weighted by 1/pdf integrate the radiance over the sphere: 4 pi L for the
    // constant light, and for the map the same integral by uniform directions.
    let env = map();
    let mut s = IndependentSampler::new(2);
    let n = 200_000;
    let (mut a, mut b) = (crate::stats::Running::default(), crate::stats::Running::default());
    for _ in 0..n {
        let ls = env.sample_li(Vec3::ZERO, s.next_2d()).unwrap();
        assert!((ls.p - env.sphere.center).length() > env.sphere.radius);
        a.push((luminance(ls.li) / ls.pdf.0) as f64);
        let w = warp::sample_uniform_sphere(s.next_2d());
        b.push((luminance(env.radiance(w)) / warp::pdf_uniform_sphere()) as f64);
    }
    let z = (a.mean() - b.mean()) / (a.std_error().powi(2) + b.std_error().powi(2)).sqrt();
    assert!(z.abs() < 3.89, "{} +- {} vs {} +- {}", a.mean(), a.std_error(), b.mean(), b.std_error());
    let exact = env.power() as f64 / env.sphere.disk_area() as f64;
    let z = (b.mean() - exact) / b.std_error();
    assert!(z.abs() < 3.89, "{} vs exact {exact}", b.mean());
}

#[test]
fn environment_lookup_is_bilinear_and_sampled_wherever_it_is_positive() {
    // One bright texel in a black 8 x 4 map: the lookup spreads it over the texels around, which the
    // sampling density must cover.
    let (w, h) = (8usize, 4usize);
    let mut t = vec![Rgb::ZERO; w * h];
    t[w + 7] = Rgb::new(4.0, 2.0, 1.0);
    t[3 * w] = Rgb::splat(1.0);
    let env = EnvironmentLight::new(t.clone(), w, h, Mat3::IDENTITY);
    let dir = |u: f32, v: f32| crate::lights::infinite::uv_to_direction(Vec2::new(u, v)).0;
    // A texel's centre has its value; halfway between two centres (across the phi seam) their mean.
    let centre = |x: usize, y: usize| dir((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
    assert!((env.radiance(centre(7, 1)) - t[w + 7]).abs().max_element() < 1e-4);
    let seam = env.radiance(dir(1.0 - 1e-7, 1.5 / h as f32));
    assert!((seam - t[w + 7] * 0.5).abs().max_element() < 1e-3, "{seam:?}");
    let mut s = IndependentSampler::new(5);
    let (mut lit, mut n) = (0, 0);
    for _ in 0..20_000 {
        let d = warp::sample_uniform_sphere(s.next_2d());
        n += 1;
        if luminance(env.radiance(d)) > 0.0 {
            lit += 1;
            assert!(env.pdf_direction(d).0 > 0.0, "lit direction {d} has pdf 0");
        }
    }
    assert!(lit > n / 20 && lit < n / 2, "{lit} of {n}");
    // Every sample's radiance is the lookup at its direction and its density the pdf.
    for _ in 0..2000 {
        let (wi, le, pdf) = env.sample_direction(s.next_2d()).unwrap();
        assert!((le - env.radiance(wi)).abs().max_element() < 1e-3 * (1.0 + le.max_element()));
        assert!((pdf.0 - env.pdf_direction(wi).0).abs() <= 1e-3 * pdf.0);
    }
}
