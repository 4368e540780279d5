//! Light sampling against closed forms: emitted rays carry the light's power, and next-event samples
//! agree with their densities.

use super::*;
use crate::color::luminance;
use crate::geometry::{Primitive, Sphere, Triangle};
use crate::sampling::{IndependentSampler, Sampler};

fn quad_geometry() -> Geometry {
    let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 2.0, 0.0), Vec3::new(0.0, 2.0, 0.0)];
    Geometry::new(vec![
        Primitive::Triangle(Triangle::new([p[0], p[1], p[2]], 0)),
        Primitive::Triangle(Triangle::new([p[0], p[2], p[3]], 0)),
        Primitive::Sphere(Sphere { center: Vec3::new(0.0, 0.0, 5.0), radius: 0.5, shape: 1 }),
    ])
}

/// Mean of `f` over n samples, with its standard error.
fn mc(n: usize, seed: u64, mut f: impl FnMut(&mut IndependentSampler) -> f64) -> (f64, f64) {
    let mut s = IndependentSampler::new(seed);
    let (mut s1, mut s2) = (0.0, 0.0);
    for _ in 0..n {
        let v = f(&mut s);
        s1 += v;
        s2 += v * v;
    }
    let m = s1 / n as f64;
    (m, ((s2 / n as f64 - m * m) / n as f64).sqrt())
}

/// E[Le cos / (pdf_pos pdf_dir)] over emitted rays is the emitted power (5 standard errors).
#[test]
fn emitted_rays_carry_the_power() {
    let g = quad_geometry();
    let lights = [
        Light::Area(AreaLight::new(0, Rgb::new(1.0, 2.0, 3.0), false, vec![0, 1], &g)),
        Light::Area(AreaLight::new(0, Rgb::new(1.0, 2.0, 3.0), true, vec![0, 1], &g)),
        Light::Area(AreaLight::new(1, Rgb::splat(0.7), false, vec![2], &g)),
        Light::Point(PointLight { position: Vec3::ONE, intensity: Rgb::splat(3.0) }),
        Light::Spot(SpotLight {
            position: Vec3::ZERO,
            direction: Vec3::Y,
            cos_end: 0.8,
            cos_start: 0.9,
            intensity: Rgb::splat(5.0),
        }),
    ];
    for (k, light) in lights.iter().enumerate() {
        let (m, se) = mc(200_000, k as u64, |s| {
            let (uc, up, ud) = (s.next_1d(), s.next_2d(), s.next_2d());
            let Some(e) = light.sample_le(&g, uc, up, ud) else { return 0.0 };
            let cos = if light.is_delta() { 1.0 } else { e.n.dot(e.dir).abs() };
            (luminance(e.le) * cos / (e.pdf_pos.0 * e.pdf_dir.0)) as f64
        });
        let power = light.power(&g) as f64;
        assert!((m - power).abs() < 5.0 * se.max(1e-6 * power), "light {k}: {m} vs {power} (se {se})");
    }
}

/// Next-event samples of an area light, weighted by 1/pdf, integrate the light's solid angle.
#[test]
fn area_light_samples_integrate_its_solid_angle() {
    let g = quad_geometry();
    let light = AreaLight::new(0, Rgb::ONE, true, vec![0, 1], &g);
    let p_ref = Vec3::new(0.5, 1.0, 1.0);
    // Solid angle of the 1 x 2 rectangle seen from 1 above its centre (closed form for a rectangle
    // centred below the point): 4 asin(ab / sqrt((a² + d²)(b² + d²))) with half sides a, b.
    let (a, b, d) = (0.5f64, 1.0f64, 1.0f64);
    let exact = 4.0 * (a * b / ((a * a + d * d) * (b * b + d * d)).sqrt()).asin();
    let (m, se) = mc(200_000, 3, |s| {
        let (uc, u) = (s.next_1d(), s.next_2d());
        match light.sample_li(&g, p_ref, uc, u) {
            Some(ls) => {
                let back = light.pdf_li(p_ref, ls.p, ls.n);
                assert!((back.0 - ls.pdf.0).abs() <= 1e-4 * ls.pdf.0);
                1.0 / ls.pdf.0 as f64
            }
            None => 0.0,
        }
    });
    assert!((m - exact).abs() < 5.0 * se, "{m} vs {exact} (se {se})");
}
