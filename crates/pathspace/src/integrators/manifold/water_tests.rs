//! Manifold sampling on `water-tank`: the floor under the wavy water, lit through its surface by
//! the 4 cm light, against light tracing of the same one-refraction paths; and (ignored, printed)
//! the solver's counters at floor points under, in front of and behind the tank.

use super::{next_event, ManifoldSettings};
use crate::geometry::{tangent_frame, Ray};
use crate::integrators::{RayStats, ShadingPoint};
use crate::materials::{fresnel_dielectric, refract, TransportMode};
use crate::sampling::{IndependentSampler, Sampler};
use crate::scene::{load_scene, Scene};
use glam::Vec3;

fn water_tank() -> Scene {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes/water-tank.ron");
    load_scene(&path).unwrap()
}

/// Under the water, away from its sides.
const LO: Vec3 = Vec3::new(-0.7, 0.0, -0.4);
const HI: Vec3 = Vec3::new(0.7, 0.0, 0.4);

/// Mean and standard error of the manifold estimate (red channel) through chains of `k` vertices
/// at `n` floor points drawn uniformly in the box `lo`..`hi`.
fn manifold_mean(scene: &Scene, k: usize, lo: Vec3, hi: Vec3, n: u32, rays: &mut RayStats) -> (f64, f64) {
    let settings = ManifoldSettings::on();
    let mut s = IndependentSampler::new(5);
    let (mut s1, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let u = s.next_2d();
        let x = lo + (hi - lo) * Vec3::new(u.x, 0.0, u.y);
        let hit = scene.intersect(&Ray::new(x + Vec3::Y * 0.3, -Vec3::Y)).unwrap();
        let sp = ShadingPoint::new(hit, Vec3::Y, scene.material(&hit), TransportMode::Radiance);
        let v = next_event(scene, &settings, &sp, k, &mut s, rays).x as f64;
        s1 += v;
        s2 += v * v;
    }
    let m = s1 / n as f64;
    (m, ((s2 / n as f64 - m * m) / n as f64).sqrt())
}

/// Power (red) landing in the box LO..HI on the floor after exactly one refraction at the water, by
/// light tracing from the 4 cm light (radiance 4000, facing down), with its standard error.
fn photons_under_water(scene: &Scene, photons: u64) -> (f64, f64) {
    let (centre, half, radiance) = (Vec3::new(-0.15, 2.0, -0.1), 0.02f32, 4000.0f64);
    let power = radiance * std::f64::consts::PI * (2.0 * half as f64).powi(2);
    let (fs, ft) = tangent_frame(-glam::DVec3::Y);
    let mut s = IndependentSampler::new(9);
    let (mut t1, mut t2) = (0.0f64, 0.0f64);
    for _ in 0..photons {
        let (a, b) = (s.next_2d(), s.next_2d());
        let o = centre + Vec3::new(half * (2.0 * a.x - 1.0), 0.0, half * (2.0 * a.y - 1.0));
        let w = crate::sampling::warp::sample_cosine_hemisphere(b).as_dvec3();
        let d = (fs * w.x + ft * w.y - glam::DVec3::Y * w.z).as_vec3();
        let Some(h) = scene.intersect(&Ray::new(o, d)) else { continue };
        if scene.casters.kind(h.shape).is_none() {
            continue;
        }
        let cos = (-d).dot(h.ns);
        let Some(d1) = refract(-d, if cos > 0.0 { h.ns } else { -h.ns }, if cos > 0.0 { 1.33 } else { 1.0 / 1.33 })
        else {
            continue;
        };
        let Some(f) = scene.intersect(&h.spawn_ray(d1)) else { continue };
        let inside = f.p.x > LO.x && f.p.x < HI.x && f.p.z > LO.z && f.p.z < HI.z && f.p.y.abs() < 1e-3;
        if inside && scene.casters.kind(f.shape).is_none() {
            let t = 1.0 - fresnel_dielectric(cos, 1.33) as f64;
            t1 += t;
            t2 += t * t;
        }
    }
    let scale = power / photons as f64;
    (t1 * scale, (t2 - t1 * t1 / photons as f64).max(0.0).sqrt() * scale)
}

#[test]
fn floor_under_the_water_matches_light_tracing() {
    let scene = water_tank();
    let mut rays = RayStats::default();
    let (m, se) = manifold_mean(&scene, 1, LO, HI, 40_000, &mut rays);
    // Power = mean irradiance (radiance * pi / albedo 0.8) times the box's area.
    let area = ((HI.x - LO.x) * (HI.z - LO.z)) as f64;
    let k = std::f64::consts::PI / 0.8 * area;
    let (p_sms, se_sms) = (m * k, se * k);
    let (p_lt, se_lt) = photons_under_water(&scene, 2_000_000);
    let z = (p_sms - p_lt) / (se_sms * se_sms + se_lt * se_lt).sqrt();
    println!("{:?}", rays.manifold);
    println!(
        "under the water: manifold {p_sms:.4} (se {se_sms:.4}), light tracing {p_lt:.4} (se {se_lt:.4}), z = {z:.2}"
    );
    assert_eq!(rays.manifold.capped, 0);
    // Two-sided at 1e-4.
    assert!(z.abs() < 3.89, "z = {z}");
}

#[test]
#[ignore]
fn water_tank_counters() {
    let scene = water_tank();
    for (name, lo, hi) in [
        ("under", LO, HI),
        ("front", Vec3::new(-1.5, 0.0, 0.55), Vec3::new(1.5, 0.0, 1.5)),
        ("behind", Vec3::new(-1.5, 0.0, -1.4), Vec3::new(1.5, 0.0, -0.55)),
    ] {
        for k in 1..=2 {
            let mut rays = RayStats::default();
            let (m, se) = manifold_mean(&scene, k, lo, hi, 20_000, &mut rays);
            println!("{name} k={k}: mean {m:.4} se {se:.4} {:?}", rays.manifold);
        }
    }
}

/// Power (red) landing in the box `lo`..`hi` on the floor after exactly two events at the water
/// (reflection with the Fresnel reflectance, always under total internal reflection, refraction
/// otherwise), by light tracing from the 4 cm light, with its standard error.
fn photons_after_two_events(scene: &Scene, lo: Vec3, hi: Vec3, photons: u64) -> (f64, f64) {
    let (centre, half, radiance) = (Vec3::new(-0.15, 2.0, -0.1), 0.02f32, 4000.0f64);
    let power = radiance * std::f64::consts::PI * (2.0 * half as f64).powi(2);
    let (fs, ft) = tangent_frame(-glam::DVec3::Y);
    let mut s = IndependentSampler::new(19);
    let mut count = 0u64;
    'photon: for _ in 0..photons {
        let (a, b) = (s.next_2d(), s.next_2d());
        let o = centre + Vec3::new(half * (2.0 * a.x - 1.0), 0.0, half * (2.0 * a.y - 1.0));
        let w = crate::sampling::warp::sample_cosine_hemisphere(b).as_dvec3();
        let mut ray = Ray::new(o, (fs * w.x + ft * w.y - glam::DVec3::Y * w.z).as_vec3());
        for _ in 0..2 {
            let u = s.next_1d();
            let Some(h) = scene.intersect(&ray) else { continue 'photon };
            if scene.casters.kind(h.shape).is_none() {
                continue 'photon;
            }
            let wo = -ray.dir.normalize();
            let cos = wo.dot(h.ns);
            let (n, eta) = if cos > 0.0 { (h.ns, 1.33) } else { (-h.ns, 1.0 / 1.33) };
            let dir = match refract(wo, n, eta) {
                Some(t) if u >= fresnel_dielectric(cos, 1.33) => t,
                _ => 2.0 * wo.dot(h.ns) * h.ns - wo,
            };
            ray = h.spawn_ray(dir);
        }
        let Some(f) = scene.intersect(&ray) else { continue };
        let inside = f.p.x > lo.x && f.p.x < hi.x && f.p.z > lo.z && f.p.z < hi.z && f.p.y.abs() < 1e-3;
        count += (inside && scene.casters.kind(f.shape).is_none()) as u64;
    }
    let scale = power / photons as f64;
    let c = count as f64;
    (c * scale, (c * (1.0 - c / photons as f64)).sqrt() * scale)
}

/// By the tank's +x side the floor is also lit through two-vertex chains: off the side wall (total
/// internal reflection) and out through the wavy surface. Their power equals light tracing's.
#[test]
fn floor_by_the_side_wall_through_two_vertex_chains_matches_light_tracing() {
    let scene = water_tank();
    let (lo, hi) = (Vec3::new(0.5, 0.0, -0.4), Vec3::new(0.79, 0.0, 0.4));
    let mut rays = RayStats::default();
    let (m, se) = manifold_mean(&scene, 2, lo, hi, 40_000, &mut rays);
    let k = std::f64::consts::PI / 0.8 * ((hi.x - lo.x) * (hi.z - lo.z)) as f64;
    let (p_sms, se_sms) = (m * k, se * k);
    let (p_lt, se_lt) = photons_after_two_events(&scene, lo, hi, 4_000_000);
    let z = (p_sms - p_lt) / (se_sms * se_sms + se_lt * se_lt).sqrt();
    println!("{:?}", rays.manifold);
    println!("by the +x side, two vertices: manifold {p_sms:.4} (se {se_sms:.4}), light tracing {p_lt:.4} (se {se_lt:.4}), z = {z:.2}");
    assert_eq!(rays.manifold.capped, 0);
    // Two-sided at 1e-4.
    assert!(z.abs() < 3.89, "z = {z}");
}

/// The chain that reflects off the +x side wall and refracts out through the surface, from a floor
/// point 1 cm from that wall to a point of the light: found by at least one seed in a hundred (2.5e-2
/// measured; 2.3e-3 with the straight and traced seeds alone, whose geometric trial counts of mean
/// 1/p made the heavy tail of `water-tank`'s images).
#[test]
fn the_side_wall_chain_is_found_by_one_seed_in_a_hundred() {
    use super::constraint::Event;
    use super::seed::Seeder;
    use super::solver::{is_physical, newton, NewtonSettings};
    let scene = water_tank();
    let hit = scene.intersect(&Ray::new(Vec3::new(0.7895, 0.3, -0.19), -Vec3::Y)).unwrap();
    let (x0, y) = (hit.p.as_dvec3(), Vec3::new(-0.1343, 2.0, -0.1116));
    let seeder = Seeder::new(&scene, &hit, y, 2);
    let surfaces = scene.casters.surfaces(&scene.geometry);
    let settings = NewtonSettings { max_iterations: 20, tolerance: 1e-9 };
    let mut s = IndependentSampler::new(23);
    let n = 20_000;
    let found = (0..n)
        .filter(|_| {
            let Some((mut chain, len)) = seeder.seed(&scene, &hit, y, &mut s) else { return false };
            let ok = newton(&surfaces, x0, y.as_dvec3(), &mut chain[..len], &settings).converged
                && is_physical(x0, &chain[..len], y.as_dvec3());
            let wall = (chain[0].diff.p.x - 0.8).abs() < 1e-6;
            ok && wall && chain[0].event == Event::Reflect && chain[1].event == Event::Refract
        })
        .count();
    println!("side wall chain: {found} of {n} seeds");
    // At p = 0.01 the count is 200 (sd 14); the old seeds gave about 46.
    assert!(found >= 200, "{found} of {n}");
}
