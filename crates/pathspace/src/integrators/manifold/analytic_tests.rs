//! The whole manifold next-event estimate (light choice, area density, solve, Bernoulli trials,
//! generalized geometry term, Fresnel and the radiance scale of refraction, the specular
//! reflectance, visibility) against irradiance integrated in closed form: a diffuse floor under a
//! flat glass interface lit by a small area light above it, and a floor under a flat mirror lit by
//! the mirrored light. The references integrate over the specular plane: each point q of it is
//! seen from the floor point x in the solid angle cos θ_q dA_q / |q - x|², and the ray from x
//! through q, refracted or reflected there by Snell's law, either meets the light or not. Nothing
//! of the solver enters the references.

use super::{next_event, ManifoldSettings};
use crate::geometry::Ray;
use crate::integrators::{RayStats, ShadingPoint};
use crate::materials::{fresnel_dielectric, TransportMode};
use crate::sampling::{IndependentSampler, Sampler};
use crate::scene::{load_scene_str, Scene};
use glam::{DVec3, Vec3};

const ALBEDO: f64 = 0.8;
const RADIANCE: f64 = 5.0;

/// A floor (y = 0), a specular plane at y = 1 facing `facing` made of `material`, and a square light
/// of half size `half` centred at `light` facing `light_facing` (RotateX angles of a Rect).
fn scene(material: &str, facing: i32, light: DVec3, half: f64, light_facing: i32) -> Scene {
    let text = format!(
        "Scene(camera: (position: (0, 2, 4), look_at: (0, 0, 0), fov: 40, resolution: (4, 4)),
         materials: {{ \"floor\": Diffuse(albedo: ({ALBEDO}, {ALBEDO}, {ALBEDO})), \"spec\": {material},
                       \"emit\": Diffuse(albedo: (0, 0, 0)) }},
         shapes: [
             Rect(transform: [Scale(6), RotateX(-90)], material: \"floor\"),
             Rect(transform: [Scale(6), RotateX({facing}), Translate((0, 1, 0))], material: \"spec\"),
             Rect(transform: [Scale(({half}, {half}, 1)), RotateX({light_facing}),
                              Translate(({}, {}, {}))], material: \"emit\",
                  emission: ({RADIANCE}, {RADIANCE}, {RADIANCE})),
         ])",
        light.x, light.y, light.z
    );
    load_scene_str(&text, std::path::Path::new("."), "analytic").expect("the scene loads")
}

/// Mean and standard error of the manifold estimate (chains of one vertex) at the floor point x.
fn estimate(scene: &Scene, x: Vec3, n: u32, seed: u64) -> (f64, f64, RayStats) {
    let hit = scene.intersect(&Ray::new(x + Vec3::Y * 0.5, -Vec3::Y)).unwrap();
    let sp = ShadingPoint::new(hit, Vec3::Y, scene.material(&hit), TransportMode::Radiance);
    let settings = ManifoldSettings::on();
    let mut rays = RayStats::default();
    let mut s = IndependentSampler::new(seed);
    let (mut s1, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let v = next_event(scene, &settings, &sp, 1, &mut s, &mut rays).x as f64;
        s1 += v;
        s2 += v * v;
    }
    let m = s1 / n as f64;
    (m, ((s2 / n as f64 - m * m) / n as f64).sqrt(), rays)
}

/// Radiance leaving the floor at x (albedo / pi times the irradiance) by stratified integration
/// over the square of the plane y = 1 centred at `centre` with half size `extent`; `scatter`
/// gives, for the unit direction d from x through q, the direction leaving q and its weight.
fn reference(
    x: DVec3,
    centre: DVec3,
    extent: f64,
    light: DVec3,
    half: f64,
    scatter: impl Fn(DVec3) -> Option<(DVec3, f64)>,
) -> f64 {
    let n = 1500;
    let mut s = IndependentSampler::new(99);
    let cell = 2.0 * extent / n as f64;
    let mut e = 0.0;
    for i in 0..n {
        for j in 0..n {
            let u = s.next_2d().as_dvec2();
            let q = DVec3::new(
                centre.x - extent + (i as f64 + u.x) * cell,
                1.0,
                centre.z - extent + (j as f64 + u.y) * cell,
            );
            let r = q - x;
            let d = r.normalize();
            let Some((out, w)) = scatter(d) else { continue };
            // The light plane y = light.y, met going towards it.
            let t = (light.y - q.y) / out.y;
            if !(t > 0.0) {
                continue;
            }
            let h = q + out * t;
            if (h.x - light.x).abs() < half && (h.z - light.z).abs() < half {
                e += RADIANCE * w * d.y * d.y / r.length_squared() * cell * cell;
            }
        }
    }
    ALBEDO / std::f64::consts::PI * e
}

fn check(name: &str, m: (f64, f64, RayStats), exact: f64) {
    let z = (m.0 - exact) / m.1;
    println!("{name}: manifold {:.5} (se {:.5}), closed form {exact:.5}, z = {z:.2}; {:?}", m.0, m.1, m.2.manifold);
    assert_eq!(m.2.manifold.capped, 0, "the Bernoulli cap was reached");
    // Two-sided, significance 1e-4 (the quadrature's error is far below the standard error).
    assert!(z.abs() < 3.89, "{name}: z = {z}");
}

#[test]
fn flat_interface_irradiance_equals_the_integral_through_snells_law() {
    let ior = 1.5f64;
    let (light, half) = (DVec3::new(0.4, 3.0, 0.1), 0.15);
    // The floor lies on the glass side (below the interface, which faces up).
    let scene = scene("Glass(ior: 1.5)", -90, light, half, 90);
    let x = DVec3::new(0.0, 0.0, 0.0);
    let refracted = |d: DVec3| {
        // From glass (below) into air: sin_air = ior sin_glass.
        let sin2 = ior * ior * (1.0 - d.y * d.y);
        if sin2 >= 1.0 {
            return None;
        }
        let cos_air = (1.0 - sin2).sqrt();
        let tangential = DVec3::new(d.x, 0.0, d.z) * ior;
        // Radiance in the glass is ior² times the air's, through 1 - F.
        let t = 1.0 - fresnel_dielectric(cos_air as f32, ior as f32) as f64;
        Some((tangential + DVec3::Y * cos_air, t * ior * ior))
    };
    let exact = reference(x, DVec3::new(0.15, 1.0, 0.04), 0.2, light, half, refracted);
    check("flat interface", estimate(&scene, x.as_vec3(), 200_000, 5), exact);
}

#[test]
fn flat_mirror_irradiance_equals_the_mirrored_lights() {
    let reflectance = 0.9;
    let (light, half) = (DVec3::new(1.5, 0.5, 0.2), 0.15);
    let scene = scene("Mirror(reflectance: (0.9, 0.9, 0.9))", 90, light, half, -90);
    let x = DVec3::new(0.0, 0.0, 0.0);
    let reflected = |d: DVec3| Some((DVec3::new(d.x, -d.y, d.z), reflectance));
    let exact = reference(x, DVec3::new(1.0, 1.0, 0.13), 0.2, light, half, reflected);
    check("flat mirror", estimate(&scene, x.as_vec3(), 200_000, 6), exact);
}
