//! The BVH against brute force: random rays at every scale Caustic supports, hits closer than obvhs's
//! 1e-4 box-test clamp, shadow segments, empty and one-primitive scenes.

use super::test_scenes::*;
use super::{Geometry, Primitive, Ray, Sphere};
use crate::sampling::IndependentSampler;
use glam::Vec3;

/// Random soup of triangles and spheres in a cube of side `scale` at `offset`, probed by rays with
/// origins in the cube and uniform directions, and by shadow segments between random points.
fn random_rays_match_brute_force(scale: f32, offset: Vec3) {
    let mut s = IndependentSampler::new(scale.to_bits() as u64 ^ offset.x.to_bits() as u64);
    let (lo, hi) = (offset, offset + Vec3::splat(scale));
    let g = Geometry::new(soup(&mut s, lo, hi, 600));
    assert!(g.bvh_stats().nodes > 8, "the test needs a BVH with inner nodes");
    let mut hits = 0;
    for _ in 0..4000 {
        let o = point_in(&mut s, lo, hi);
        hits += check_against_brute(&g, &Ray::new(o, direction(&mut s))) as u32;
        // Unnormalised shadow segment, t in (0, 1 - 1e-4), as the integrators trace them.
        let target = point_in(&mut s, lo, hi);
        check_against_brute(&g, &Ray { origin: o, dir: target - o, t_max: 1.0 - 1e-4 });
    }
    assert!(hits > 1000, "too few hits ({hits}) to test anything");
}

#[test]
fn random_rays_scale_1e_minus_4() {
    random_rays_match_brute_force(1e-4, Vec3::ZERO);
}

#[test]
fn random_rays_scale_1() {
    random_rays_match_brute_force(1.0, Vec3::splat(-0.5));
}

#[test]
fn random_rays_scale_1e5() {
    random_rays_match_brute_force(1e5, Vec3::ZERO);
}

#[test]
fn random_rays_scale_1e6_centred() {
    random_rays_match_brute_force(1e6, Vec3::splat(-5e5));
}

#[test]
fn random_rays_translated_1e5_from_origin() {
    random_rays_match_brute_force(1.0, Vec3::new(1e5, -1e5, 1e5));
}

/// A box of side 1e-4 with a sphere and a triangle inside, seen from its centre: every hit lies at
/// t < 1e-4, which obvhs's own node test (entry clamped to t >= 1e-4) misses.
#[test]
fn tiny_box_hits_closer_than_1e_minus_4() {
    let side = 1e-4f32;
    let mut prims = closed_box(Vec3::ZERO, Vec3::splat(side), 0);
    prims.push(Primitive::Sphere(Sphere { center: Vec3::new(0.7, 0.5, 0.5) * side, radius: 0.1 * side, shape: 1 }));
    prims.push(tri(
        Vec3::new(0.2, 0.2, 0.3) * side,
        Vec3::new(0.4, 0.3, 0.3) * side,
        Vec3::new(0.3, 0.5, 0.6) * side,
        2,
    ));
    let g = Geometry::new(prims);
    let mut s = IndependentSampler::new(7);
    let centre = Vec3::splat(0.5 * side);
    let mut shapes_seen = [false; 3];
    for _ in 0..5000 {
        let o = centre + 0.3 * side * (point_in(&mut s, Vec3::ZERO, Vec3::ONE) - 0.5);
        let ray = Ray::new(o, direction(&mut s));
        assert!(check_against_brute(&g, &ray), "a ray from inside the box escaped: {ray:?}");
        let hit = g.intersect(&ray).unwrap();
        assert!(hit.t < side * 3f32.sqrt());
        shapes_seen[hit.shape as usize] = true;
    }
    assert_eq!(shapes_seen, [true; 3]);
}

/// A shadow segment blocked in its first 1e-4 fraction, at scales 1e-4 to 1e6: obvhs's clamp misses
/// such occluders at every scale, because shadow rays run over t in (0, 1).
#[test]
fn shadow_ray_blocked_near_its_start() {
    for scale in [1e-4f32, 1.0, 1e3, 1e6] {
        let blocker = quad(Vec3::new(-1.0, -1.0, 5e-5) * scale, Vec3::X * 2.0 * scale, Vec3::Y * 2.0 * scale, 0);
        let mut prims = blocker.to_vec();
        prims.push(Primitive::Sphere(Sphere {
            center: Vec3::new(3.0, 0.0, 0.5) * scale,
            radius: 0.1 * scale,
            shape: 1,
        }));
        let g = Geometry::new(prims);
        let ray =
            Ray { origin: Vec3::new(0.1, 0.2, 0.0) * scale, dir: Vec3::new(0.0, 0.0, 1.0) * scale, t_max: 1.0 - 1e-4 };
        assert!(g.occluded(&ray), "scale {scale}: blocker at t = 5e-5 missed");
        let hit = g.intersect(&ray).expect("blocker hit");
        assert!((hit.t - 5e-5).abs() < 1e-9, "scale {scale}: t = {}", hit.t);
    }
}

/// Rays exactly parallel to an axis (zero direction components) through a grid of boxes.
#[test]
fn axis_aligned_rays_match_brute_force() {
    let mut s = IndependentSampler::new(3);
    for scale in [1e-4f32, 1.0, 1e5] {
        let g = Geometry::new(soup(&mut s, Vec3::ZERO, Vec3::splat(scale), 400));
        for _ in 0..1000 {
            let o = point_in(&mut s, Vec3::ZERO, Vec3::splat(scale));
            for d in [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z] {
                check_against_brute(&g, &Ray::new(o, d));
                check_against_brute(&g, &Ray { origin: o, dir: d * 1e-3 * scale, t_max: 1.0 - 1e-4 });
            }
        }
    }
}

#[test]
fn empty_and_single_primitive_scenes() {
    let empty = Geometry::new(Vec::new());
    let ray = Ray::new(Vec3::ZERO, Vec3::Z);
    assert!(empty.intersect(&ray).is_none() && !empty.occluded(&ray));
    let one =
        Geometry::new(vec![tri(Vec3::new(-1.0, -1.0, 1.0), Vec3::new(1.0, -1.0, 1.0), Vec3::new(0.0, 1.0, 1.0), 0)]);
    let hit = one.intersect(&ray).expect("hit");
    assert_eq!((hit.prim, hit.t), (0, 1.0));
    assert!(one.occluded(&ray));
    assert_eq!(one.bvh_stats().primitives, 1);
    let sphere =
        Geometry::new(vec![Primitive::Sphere(Sphere { center: Vec3::new(0.0, 0.0, 3.0), radius: 1.0, shape: 0 })]);
    assert_eq!(sphere.intersect(&ray).map(|h| h.t), Some(2.0));
}

/// Non-finite primitives are left out of the BVH; hits keep reporting indices of the original order.
#[test]
fn hit_indices_refer_to_the_original_order() {
    let mut s = IndependentSampler::new(11);
    let mut prims = soup(&mut s, Vec3::ZERO, Vec3::ONE, 300);
    prims.insert(17, Primitive::Sphere(Sphere { center: Vec3::NAN, radius: 1.0, shape: 0 }));
    let g = Geometry::new(prims);
    assert_eq!(g.bvh_stats().primitives, 300);
    for _ in 0..2000 {
        let ray = Ray::new(point_in(&mut s, Vec3::ZERO, Vec3::ONE), direction(&mut s));
        if let Some(h) = g.intersect(&ray) {
            assert_eq!(g.primitives()[h.prim as usize].intersect_t(&ray), h.t);
            assert_eq!(g.primitives()[h.prim as usize].shape(), h.shape);
            assert!((ray.at(h.t) - h.p).length() < 1e-4, "hit point off the ray");
        }
        check_against_brute(&g, &ray);
    }
}

/// The build is the same tree run to run and on one or two threads (obvhs's parallel PLOC, sort and
/// reinsertion), so a seed gives the same image at any thread count. Enough triangles that PLOC's
/// neighbour search runs in parallel chunks; every tenth triangle is repeated, so equal Morton codes
/// test the sort's order of ties.
#[test]
fn build_is_deterministic_across_thread_counts() {
    let mut s = IndependentSampler::new(14);
    let mut prims = soup(&mut s, Vec3::ZERO, Vec3::ONE, BUILD_DETERMINISM_PRIMS);
    let repeats: Vec<Primitive> = prims.iter().step_by(10).copied().collect();
    prims.extend(repeats);
    let build = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("rayon pool");
        pool.install(|| Geometry::new(prims.clone()).bvh_fingerprint())
    };
    let one = build(1);
    assert_eq!(build(2), one, "two threads built another tree than one");
    assert_eq!(build(2), one, "two runs on two threads built different trees");
}

/// Primitives of [`build_is_deterministic_across_thread_counts`] before the repeats.
const BUILD_DETERMINISM_PRIMS: usize = 40_000;
