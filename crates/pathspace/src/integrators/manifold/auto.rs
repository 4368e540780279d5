//! Which lights [`ManifoldMode::Auto`](super::ManifoldMode::Auto) gives to specular manifold
//! sampling: where it pays at equal work, as measured.
//!
//! - Point and spot lights (a delta position): always. No strategy of the path tracer or of BDPT
//!   samples a path camera, specular, diffuse, specular, light to them, so without manifold sampling
//!   that light is missing from the image.
//! - Area lights: when small seen from the casters, that is when the diagonal of the light's
//!   bounding box is below [`MAX_SIZE_RATIO`] times the distance from the box's centre to the
//!   nearest caster surface (a light inside a glass shade measures to the shade). Large lights are
//!   found by BDPT's (and the path tracer's) own strategies hitting them through the casters, more
//!   cheaply than by solving chains.
//! - Lights at infinity: never (manifold sampling solves no chain to them).
//!
//! The ratio comes from the shrinking-light ladder on `water-tank` (`scenes/tools/shrink_light.py`:
//! the 4 cm light made 400, 200, 100, 40 and 4 mm across at the same power), comparing relative MSE
//! times user time at equal sample counts for pt with manifold sampling, BDPT and pt: manifold
//! sampling won by 5x and more at ratios 0.10 and below, was even at 0.20 and lost 3-5x at 0.40
//! (the figures are in the module documentation of [`manifold`](super)).

use super::Casters;
use crate::geometry::{Bounds, Geometry, Primitive, Triangle};
use crate::lights::Light;
use glam::Vec3;

/// An area light is small, and Auto gives it to manifold sampling, when the diagonal of its
/// bounding box is below this fraction of its distance to the nearest caster surface.
pub const MAX_SIZE_RATIO: f32 = 0.15;

/// Per light of `lights`, whether Auto gives it to manifold sampling in a scene with these casters
/// (all false when there are none).
pub fn auto_lights(lights: &[Light], geometry: &Geometry, casters: &Casters) -> Vec<bool> {
    lights
        .iter()
        .map(|l| {
            !casters.is_empty()
                && match l {
                    Light::Point(_) | Light::Spot(_) => true,
                    Light::Area(_) => size_ratio(l, geometry, casters).is_some_and(|r| r < MAX_SIZE_RATIO),
                    _ => false,
                }
        })
        .collect()
}

/// For an area light, the diagonal of its bounding box over the distance from the box's centre to
/// the nearest caster surface (infinite when it touches one, or there is none); None for the other
/// lights.
pub fn size_ratio(light: &Light, geometry: &Geometry, casters: &Casters) -> Option<f32> {
    let Light::Area(a) = light else { return None };
    let b = a.prims.iter().fold(Bounds::EMPTY, |b, &p| b.union(geometry.primitives()[p as usize].bounds()));
    let d = caster_distance(geometry, casters, b.center());
    Some(if d > 0.0 { b.diagonal() / d } else { f32::INFINITY })
}

/// Distance from `p` to the nearest point of any caster primitive.
pub fn caster_distance(geometry: &Geometry, casters: &Casters, p: Vec3) -> f32 {
    casters
        .primitives()
        .iter()
        .map(|&i| match &geometry.primitives()[i as usize] {
            Primitive::Sphere(s) => ((p - s.center).length() - s.radius).abs(),
            Primitive::Triangle(t) => (closest_on_triangle(t, p) - p).length(),
        })
        .fold(f32::INFINITY, f32::min)
}

/// The point of triangle `t` nearest `p` (by the Voronoi regions of its vertices, edges and face).
fn closest_on_triangle(t: &Triangle, p: Vec3) -> Vec3 {
    let [a, b, c] = *t.positions();
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: Vec3, b: Vec3, c: Vec3) -> Triangle {
        Triangle::new([a, b, c], 0)
    }

    #[test]
    fn nearest_points_of_a_triangle_by_region() {
        let t = tri(Vec3::ZERO, Vec3::X, Vec3::Y);
        let near = |p: Vec3| closest_on_triangle(&t, p);
        assert_eq!(near(Vec3::new(0.25, 0.25, 2.0)), Vec3::new(0.25, 0.25, 0.0));
        assert_eq!(near(Vec3::new(-1.0, -1.0, 0.0)), Vec3::ZERO);
        assert_eq!(near(Vec3::new(2.0, -0.5, 1.0)), Vec3::X);
        assert_eq!(near(Vec3::new(0.5, -3.0, 0.0)), Vec3::new(0.5, 0.0, 0.0));
        assert_eq!(near(Vec3::new(-2.0, 0.5, 0.0)), Vec3::new(0.0, 0.5, 0.0));
        let on_hypotenuse = near(Vec3::new(1.0, 1.0, 0.0));
        assert!((on_hypotenuse - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-6);
    }

    #[test]
    fn a_square_light_over_a_glass_sphere_is_small_when_far_enough() {
        // A 0.2 x 0.2 light (diagonal 0.283) facing a glass sphere whose top is 1.5 below it: ratio
        // 0.189; 3.5 below: 0.081.
        let scene = |height: f32| {
            let text = format!(
                "Scene(camera: (position: (0, 1, 4), look_at: (0, 0.5, 0), fov: 40, resolution: (4, 4)),
                 materials: {{ \"d\": Diffuse(albedo: (0.5, 0.5, 0.5)), \"g\": Glass(ior: 1.5) }},
                 shapes: [
                     Sphere(center: (0, 0.5, 0), radius: 0.5, material: \"g\"),
                     Rect(transform: [Scale(0.1), RotateX(90), Translate((0, {height}, 0))], material: \"d\",
                          emission: (1, 1, 1)),
                 ])"
            );
            crate::scene::load_scene_str(&text, std::path::Path::new("."), "test").unwrap()
        };
        for (height, ratio) in [(2.5f32, 0.2f32.hypot(0.2) / 1.5), (4.5, 0.2f32.hypot(0.2) / 3.5)] {
            let s = scene(height);
            let r = size_ratio(&s.lights[0], &s.geometry, &s.casters).unwrap();
            assert!((r - ratio).abs() < 1e-4, "{r} vs {ratio}");
            assert_eq!(s.casters.auto_light(0), ratio < MAX_SIZE_RATIO);
        }
    }
}
