//! Analytic direct light: a diffuse plane under a point light has radiance (a / pi) I cos(theta) / r²
//! at every point; through each pixel centre the path tracer must return exactly that.

use crate::common::plane_under_point_light;
use glam::{Vec2, Vec3};
use pathspace::geometry::Ray;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::RayStats;
use pathspace::sampling::IndependentSampler;
use std::f32::consts::PI;

#[test]
fn plane_under_point_light_matches_irradiance_per_pixel() {
    let (albedo, light, intensity) = (0.6, Vec3::new(0.4, 0.2, 1.5), 3.0);
    let scene = plane_under_point_light(albedo, light, intensity, 24, 16);
    for depth in [1, 8] {
        let pt = PathTracer { settings: PtSettings { max_depth: depth, rr_depth: 3, ..PtSettings::default() } };
        let mut checked = 0;
        for y in 0..scene.camera.height {
            for x in 0..scene.camera.width {
                let ray: Ray = scene.camera.generate_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5), Vec2::ZERO);
                let Some(hit) = scene.intersect(&ray) else { continue };
                let d = light - hit.p;
                let r2 = d.length_squared();
                let cos = d.normalize().z.abs();
                let exact = albedo / PI * intensity * cos / r2;
                let mut sampler = IndependentSampler::new((y * 100 + x) as u64);
                let l = pt.radiance(&scene, ray, &mut sampler, &mut RayStats::default());
                // Deterministic: the only light is a delta light, sampled with certainty, and nothing
                // else is reflected; the tolerance is float rounding only.
                for c in 0..3 {
                    assert!(
                        (l[c] - exact).abs() <= 1e-5 * exact,
                        "pixel ({x}, {y}) depth {depth}: {} vs {exact}",
                        l[c]
                    );
                }
                checked += 1;
            }
        }
        assert!(checked > 300, "the plane must fill most of the image");
    }
}
