//! Rays spawned from hit points with the robust offset, traced through the BVH: they never re-hit the
//! surface they leave, never tunnel through thin walls and never leave a closed box, at any scale.

use super::test_scenes::*;
use super::{spawn_ray_between, Geometry, Primitive, Ray, Sphere, SurfaceHit};
use crate::sampling::{IndependentSampler, Sampler};
use glam::Vec3;

const PLACES: [(f32, Vec3); 5] =
    [(1e-4, Vec3::ZERO), (1.0, Vec3::ZERO), (1e5, Vec3::ZERO), (1e6, Vec3::ZERO), (1.0, Vec3::new(1e5, 1e5, -1e5))];

/// A direction in the hemisphere around `n`.
fn towards(s: &mut IndependentSampler, n: Vec3) -> Vec3 {
    let d = direction(s);
    if d.dot(n) < 0.0 {
        -d
    } else {
        d
    }
}

/// Hits on a convex closed surface (tessellated or analytic sphere): leaving outwards hits nothing,
/// leaving inwards hits a different primitive, and segments between two surface points through the
/// inside or to a point outside are never blocked.
fn convex_surface_is_left_cleanly(g: &Geometry, center: Vec3, radius: f32, seed: u64) {
    let mut s = IndependentSampler::new(seed);
    let mut prev: Option<SurfaceHit> = None;
    for _ in 0..3000 {
        let eye = center + 3.0 * radius * direction(&mut s);
        let aim = center + 0.5 * radius * (point_in(&mut s, Vec3::ZERO, Vec3::ONE) - 0.5);
        let Some(hit) = g.intersect(&Ray::new(eye, aim - eye)) else { panic!("missed the sphere") };
        let out = if hit.ng.dot(hit.p - center) > 0.0 { hit.ng } else { -hit.ng };
        let away = hit.spawn_ray(towards(&mut s, out));
        assert!(g.intersect(&away).is_none(), "outward ray re-hit the surface: {away:?}");
        let inward = hit.spawn_ray(towards(&mut s, -out));
        let back = g.intersect(&inward).expect("inward ray escaped the closed surface");
        assert_ne!(back.prim, hit.prim, "inward ray re-hit its own primitive at t = {}", back.t);
        // Clearly outside: at 1e5 from the origin the rounding of a unit-scale point tilts the segment by 1e-2.
        let outside = hit.p + radius * (towards(&mut s, out) + 0.2 * out).normalize();
        let seg = hit.spawn_ray_to(outside, Vec3::ZERO, Vec3::Z);
        assert!(!g.occluded(&seg), "segment to outside point blocked: {hit:?} {seg:?} {:?}", g.intersect(&seg));
        // Chords are tested only where they clearly run inside: further from the surface than the points'
        // error bounds (at 1e5 from the origin, f32 cannot tell a short chord of a unit sphere from its arc).
        if let Some(p) =
            prev.filter(|p| (p.p - hit.p).dot(out) < -8.0 * (hit.p_error.max_element() + p.p_error.max_element()))
        {
            let seg = spawn_ray_between(hit.p, hit.p_error, hit.ng, p.p, p.p_error, p.ng);
            assert!(!g.occluded(&seg), "chord between two surface points blocked: {seg:?}");
        }
        prev = Some(hit);
    }
}

#[test]
fn tessellated_sphere_never_self_intersects() {
    for (i, (scale, offset)) in PLACES.into_iter().enumerate() {
        let g = Geometry::new(tessellated_sphere(offset, scale, 48, 96, 0));
        convex_surface_is_left_cleanly(&g, offset, scale, i as u64);
    }
}

#[test]
fn analytic_sphere_never_self_intersects() {
    for (i, (scale, offset)) in PLACES.into_iter().enumerate() {
        let g = Geometry::new(vec![Primitive::Sphere(Sphere { center: offset, radius: scale, shape: 0 })]);
        let mut s = IndependentSampler::new(100 + i as u64);
        for _ in 0..3000 {
            let eye = offset + 3.0 * scale * direction(&mut s);
            let hit = g.intersect(&Ray::new(eye, offset - eye)).expect("missed");
            assert!(g.intersect(&hit.spawn_ray(towards(&mut s, hit.ng))).is_none(), "outward ray re-hit the sphere");
            let inward = hit.spawn_ray(towards(&mut s, -hit.ng));
            let t = g.intersect(&inward).expect("inward ray escaped").t;
            assert!(t * inward.dir.length() > 1e-3 * scale, "inward ray re-hit at its start (t = {t})");
        }
    }
}

/// A double-sided wall: two quads `thickness` apart, facing away from each other. Rays spawned from
/// either face hit nothing on their own side and the other face, never themselves, on the far side.
#[test]
fn thin_double_sided_walls_are_not_tunnelled() {
    for (i, (scale, offset)) in PLACES.into_iter().enumerate() {
        // Walls thinner than the error bound of their points are coincident in f32 and tested as zero-thickness.
        let resolution = 4.0 * super::gamma(7) * (offset.abs().max_element() + scale);
        for thickness in [1e-3 * scale, 1e-5 * scale, 0.0].into_iter().filter(|&t| t == 0.0 || t > resolution) {
            let (u, v) = (Vec3::X * 2.0 * scale, Vec3::Y * 2.0 * scale);
            let corner = offset - Vec3::new(scale, scale, 0.0);
            let mut prims = quad(corner, u, v, 0).to_vec(); // z = 0, facing +z: prims 0, 1
            prims.extend(quad(corner - Vec3::Z * thickness, v, u, 1)); // facing -z: prims 2, 3
            let g = Geometry::new(prims);
            let mut s = IndependentSampler::new(200 + i as u64);
            for _ in 0..2000 {
                let side = if s.next_1d() < 0.5 { 1.0 } else { -1.0 };
                let eye = offset
                    + Vec3::new(0.0, 0.0, side * scale)
                    + 0.5 * scale * (point_in(&mut s, Vec3::ZERO, Vec3::ONE) - 0.5);
                let aim =
                    offset + 0.5 * scale * (point_in(&mut s, Vec3::ZERO, Vec3::ONE) - 0.5) * Vec3::new(1.0, 1.0, 0.0);
                let hit = g.intersect(&Ray::new(eye, aim - eye)).expect("missed the wall");
                let expected_shape = if side > 0.0 { 0 } else { 1 };
                if thickness > 0.0 {
                    assert_eq!(hit.shape, expected_shape, "ray hit the far face first (thickness {thickness})");
                }
                let facing = Vec3::Z * side;
                let back = hit.spawn_ray(towards(&mut s, facing));
                assert!(
                    g.intersect(&back).is_none(),
                    "reflected ray re-hit the wall at scale {scale}, thickness {thickness}"
                );
                let through = hit.spawn_ray(towards(&mut s, -facing));
                if let Some(h2) = g.intersect(&through) {
                    assert!(thickness > 0.0, "transmitted ray re-hit a zero-thickness wall");
                    assert_ne!(h2.shape, hit.shape, "transmitted ray re-hit the face it left at t = {}", h2.t);
                } else {
                    // Only a ray leaving through the wall's rim may miss the far face.
                    assert!(
                        thickness == 0.0
                            || (through.at(2.0 * thickness / through.dir.z.abs().max(1e-30)) - offset)
                                .abs()
                                .max_element()
                                > 0.9 * scale
                    );
                }
                assert!(
                    !g.occluded(&hit.spawn_ray_to(hit.p + facing * scale, Vec3::ZERO, Vec3::Z)),
                    "shadow ray blocked by its own wall"
                );
            }
        }
    }
}

/// Random walks inside a closed box (with a sphere inside): every bounce hits a wall or the sphere,
/// never the surface it leaves at t ≈ 0, and never ends outside the box.
#[test]
fn rays_never_leave_a_closed_box() {
    for (i, (scale, offset)) in PLACES.into_iter().enumerate() {
        let (lo, hi) = (offset - Vec3::splat(scale), offset + Vec3::splat(scale));
        let mut prims = closed_box(lo, hi, 0);
        prims.extend(tessellated_sphere(offset + Vec3::splat(0.4 * scale), 0.3 * scale, 12, 24, 1));
        prims.push(Primitive::Sphere(Sphere {
            center: offset - Vec3::splat(0.4 * scale),
            radius: 0.3 * scale,
            shape: 2,
        }));
        let g = Geometry::new(prims);
        let mut s = IndependentSampler::new(300 + i as u64);
        let slack = Vec3::splat(1e-5 * scale) + 1e-6 * offset.abs();
        let mut edge_escapes = 0;
        for _ in 0..200 {
            let mut ray = Ray::new(offset, direction(&mut s));
            for _ in 0..50 {
                let hit = g.intersect(&ray).unwrap_or_else(|| panic!("ray escaped the box at scale {scale}: {ray:?}"));
                assert!(
                    hit.p.cmpge(lo - slack).all() && hit.p.cmple(hi + slack).all(),
                    "hit outside the box: {:?}",
                    hit.p
                );
                // Leave on the side the ray came from (reflection).
                let n = if hit.ng.dot(ray.dir) < 0.0 { hit.ng } else { -hit.ng };
                ray = hit.spawn_ray(towards(&mut s, n));
                if g.intersect(&ray).is_none() {
                    // The offset moves a point off its own primitive only; a hit within its error bound of
                    // an edge of the box may start on the other wall's plane and leave through it. That
                    // takes coordinates far larger than the box (1e5 from the origin for a unit box).
                    let near_walls = ((hit.p - lo).abs().cmple(2.0 * hit.p_error).bitmask()
                        | (hit.p - hi).abs().cmple(2.0 * hit.p_error).bitmask())
                    .count_ones();
                    assert!(near_walls >= 2 && offset != Vec3::ZERO, "ray spawned at {hit:?} escaped: {ray:?}");
                    edge_escapes += 1;
                    ray = Ray::new(offset, direction(&mut s));
                }
            }
        }
        assert!(
            edge_escapes <= 100,
            "{edge_escapes} of 10000 rays escaped through edges at scale {scale}, offset {offset}"
        );
    }
}
