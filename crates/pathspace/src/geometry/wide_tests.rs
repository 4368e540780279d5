//! The project's wide-BVH conversion against obvhs's own (`bvh2_to_cwbvh`): node for node the same
//! tree, so rays find the same closest hits, at every leaf size and for degenerate inputs.

use super::bvh::{aabb, build_params, bvh2};
use super::test_scenes::*;
use super::traversal::{self, BoxRay};
use super::{wide, Primitive, Ray};
use crate::sampling::IndependentSampler;
use glam::{UVec2, Vec3};
use obvhs::cwbvh::CwBvh;
use obvhs::faststack::HeapStack;

/// The binary BVH of `prims` and both conversions of it.
fn both(prims: &[Primitive], max_leaf: u32) -> (CwBvh, CwBvh) {
    let aabbs: Vec<_> = prims.iter().map(|p| aabb(p).expect("finite test primitive")).collect();
    let b2 = bvh2(&aabbs, &build_params(prims.len())).expect("non-empty");
    (wide::convert(&b2, max_leaf), obvhs::cwbvh::bvh2_to_cwbvh::bvh2_to_cwbvh(&b2, max_leaf, true, false))
}

fn assert_same(ours: &CwBvh, theirs: &CwBvh, what: &str) {
    assert_eq!(ours.nodes.len(), theirs.nodes.len(), "{what}: node count");
    for (i, (a, b)) in ours.nodes.iter().zip(&theirs.nodes).enumerate() {
        assert!(a == b, "{what}: node {i} differs");
    }
    assert_eq!(ours.primitive_indices, theirs.primitive_indices, "{what}: leaf order");
    assert_eq!(ours.total_aabb, theirs.total_aabb, "{what}: bounds");
}

/// Closest (primitive, t) through `bvh`, whose leaf slots index `prims` through its primitive indices.
fn closest(bvh: &CwBvh, prims: &[Primitive], ray: &Ray) -> Option<(u32, f32)> {
    let box_ray = BoxRay::new(ray.origin.into(), ray.dir.into());
    let stack = HeapStack::<UVec2>::new_with_capacity(64);
    let hit = |slot: usize, t_max: f32| prims[bvh.primitive_indices[slot] as usize].intersect_t(&Ray { t_max, ..*ray });
    traversal::closest(bvh, stack, &box_ray, ray.t_max, hit).map(|(slot, t)| (bvh.primitive_indices[slot], t))
}

#[test]
fn same_tree_as_obvhs_at_every_leaf_size() {
    let mut s = IndependentSampler::new(8);
    for n in [1, 2, 3, 4, 9, 200, 5000] {
        let prims = soup(&mut s, Vec3::ZERO, Vec3::ONE, n);
        for max_leaf in 1..=3 {
            let (ours, theirs) = both(&prims, max_leaf);
            assert_same(&ours, &theirs, &format!("{n} primitives, leaves of {max_leaf}"));
        }
    }
}

/// Coincident and zero-size boxes (a flat, thin and repeated mesh) keep the trees equal.
#[test]
fn same_tree_as_obvhs_for_degenerate_boxes() {
    let mut prims = Vec::new();
    for i in 0..300 {
        let x = (i / 3) as f32 * 1e-3;
        prims.push(tri(Vec3::new(x, 0.0, 0.0), Vec3::new(x + 1e-3, 0.0, 0.0), Vec3::new(x, 1e-3, 0.0), 0));
        prims.push(tri(Vec3::new(x, 0.0, 0.0), Vec3::new(x, 0.0, 0.0), Vec3::new(x, 0.0, 0.0), 0));
    }
    let (ours, theirs) = both(&prims, 3);
    assert_same(&ours, &theirs, "flat mesh with repeats and points");
}

/// Random rays over a random mesh find the same closest primitive and t through both trees.
#[test]
fn rays_find_the_same_closest_hits_as_obvhs_conversion() {
    let mut s = IndependentSampler::new(9);
    let (lo, hi) = (Vec3::splat(-1.0), Vec3::ONE);
    let prims = soup(&mut s, lo, hi, 20_000);
    let (ours, theirs) = both(&prims, 3);
    let mut hits = 0;
    for _ in 0..20_000 {
        let ray = Ray::new(point_in(&mut s, lo, hi), direction(&mut s));
        let got = closest(&ours, &prims, &ray);
        assert_eq!(got, closest(&theirs, &prims, &ray), "for {ray:?}");
        hits += got.is_some() as u32;
    }
    assert!(hits > 10_000, "too few hits ({hits}) to test anything");
}
