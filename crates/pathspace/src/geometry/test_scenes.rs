//! Small generated scenes and brute-force references for the geometry tests.

use super::{Geometry, Primitive, Ray, Sphere, Triangle};
use crate::sampling::{warp, IndependentSampler, Sampler};
use glam::{Vec2, Vec3};

/// A uniform point in the box [lo, hi].
pub fn point_in(s: &mut IndependentSampler, lo: Vec3, hi: Vec3) -> Vec3 {
    lo + (hi - lo) * Vec3::new(s.next_1d(), s.next_1d(), s.next_1d())
}

/// A uniform unit direction.
pub fn direction(s: &mut IndependentSampler) -> Vec3 {
    warp::sample_uniform_sphere(Vec2::new(s.next_1d(), s.next_1d()))
}

pub fn tri(a: Vec3, b: Vec3, c: Vec3, shape: u32) -> Primitive {
    Primitive::Triangle(Triangle::new([a, b, c], shape))
}

/// Two triangles spanning the parallelogram o, o + u, o + u + v, o + v (front side along u × v).
pub fn quad(o: Vec3, u: Vec3, v: Vec3, shape: u32) -> [Primitive; 2] {
    [tri(o, o + u, o + u + v, shape), tri(o, o + u + v, o + v, shape)]
}

/// The twelve triangles of the box [lo, hi], front sides facing inwards.
pub fn closed_box(lo: Vec3, hi: Vec3, shape: u32) -> Vec<Primitive> {
    let d = hi - lo;
    let (x, y, z) = (Vec3::X * d.x, Vec3::Y * d.y, Vec3::Z * d.z);
    let mut v = Vec::new();
    v.extend(quad(lo, y, x, shape)); // z = lo, facing +z
    v.extend(quad(lo + z, x, y, shape)); // z = hi, facing -z
    v.extend(quad(lo, x, z, shape)); // y = lo, facing +y
    v.extend(quad(lo + y, z, x, shape)); // y = hi
    v.extend(quad(lo, z, y, shape)); // x = lo, facing +x
    v.extend(quad(lo + x, y, z, shape)); // x = hi
    v
}

/// A closed UV sphere of `rings` × `segments` triangles (outward front sides).
pub fn tessellated_sphere(center: Vec3, radius: f32, rings: u32, segments: u32, shape: u32) -> Vec<Primitive> {
    let at = |i: u32, j: u32| {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        let phi = 2.0 * std::f32::consts::PI * (j % segments) as f32 / segments as f32;
        center + radius * Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
    };
    let mut v = Vec::new();
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if i > 0 {
                v.push(tri(a, b, d, shape));
            }
            if i + 1 < rings {
                v.push(tri(b, c, d, shape));
            }
        }
    }
    v
}

/// `n` random triangles of size about `size` and a few spheres inside the box [lo, hi].
pub fn soup(s: &mut IndependentSampler, lo: Vec3, hi: Vec3, n: usize) -> Vec<Primitive> {
    let size = (hi - lo).max_element() * 0.08;
    let mut v = Vec::new();
    for i in 0..n {
        let a = point_in(s, lo, hi);
        if i % 25 == 0 {
            v.push(Primitive::Sphere(Sphere { center: a, radius: size * (0.1 + s.next_1d()), shape: 1 }));
        } else {
            v.push(tri(a, a + size * direction(s), a + size * direction(s), 0));
        }
    }
    v
}

/// Closest hit over all primitives by linear scan: (primitive index, t).
pub fn brute_closest(prims: &[Primitive], ray: &Ray) -> Option<(u32, f32)> {
    let mut best = None;
    let mut r = *ray;
    for (i, p) in prims.iter().enumerate() {
        let t = p.intersect_t(&r);
        if t < r.t_max {
            r.t_max = t;
            best = Some((i as u32, t));
        }
    }
    best
}

/// Asserts that the BVH's closest hit and occlusion agree with the linear scan for `ray`; returns
/// whether the ray hit anything.
pub fn check_against_brute(g: &Geometry, ray: &Ray) -> bool {
    let expect = brute_closest(g.primitives(), ray);
    let got = g.intersect(ray).map(|h| (h.prim, h.t));
    match (expect, got) {
        (None, None) => {}
        (Some((pe, te)), Some((pg, tg))) => {
            assert_eq!(te, tg, "closest t differs for {ray:?} (brute prim {pe}, bvh prim {pg})");
            if pe != pg {
                // A tie between two primitives at exactly the same distance.
                assert_eq!(g.primitives()[pg as usize].intersect_t(ray), te, "prim {pg} is not hit at t for {ray:?}");
            }
        }
        _ => panic!("bvh {got:?} vs brute force {expect:?} for {ray:?}"),
    }
    assert_eq!(g.occluded(ray), expect.is_some(), "occluded disagrees for {ray:?}");
    expect.is_some()
}
