//! The acceleration structure over the scene's primitives: one eight-wide compressed BVH (obvhs's
//! CWBVH node layout) over triangles and analytic spheres together. obvhs builds the binary BVH
//! (PLOC with reinsertion, serial: its `parallel` feature builds a different, if thread-count
//! independent, tree, which would change images); [`super::wide`] converts it to eight-wide nodes in
//! parallel, node for node as obvhs's own serial `bvh2_to_cwbvh` would.
//!
//! Triangles are copied into leaf order as [`LeafTriangle`]s (64 bytes, one cache line each), so a leaf's
//! primitives sit next to each other in memory; spheres keep their slot but are intersected exactly by
//! [`super::Sphere::intersect_t`] on the scene's own primitive. Hits report the primitive's index in the
//! order given to [`Bvh::build`]. Traversal is in [`super::traversal`], whose box test is exact at any
//! scale (obvhs's own clamps ray distances below 1e-4).

use super::leaf::LeafTriangle;
use super::traversal::{self, BoxRay};
use super::wide;
use super::{Primitive, Ray};
use glam::UVec2;
use obvhs::aabb::Aabb;
use obvhs::cwbvh::CwBvh;
use obvhs::faststack::{HeapStack, StackStack};
use obvhs::BvhBuildParams;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Build statistics.
#[derive(Clone, Copy, Debug, Default)]
pub struct BvhStats {
    /// Wall-clock build time (bounds, BVH, leaf-order copy).
    pub build_time: Duration,
    /// Number of primitives in the BVH (non-finite ones, which no ray can hit, are left out).
    pub primitives: usize,
    /// Number of (eight-wide) nodes.
    pub nodes: usize,
    /// Depth of the deepest node (the root alone: 1).
    pub depth: usize,
}

/// Bytes used by the parts of a [`Geometry`](super::Geometry): element count times element size
/// (spare capacity, which stays untouched and so not resident, and the allocator's bookkeeping are
/// not counted).
#[derive(Clone, Copy, Debug, Default)]
pub struct MemoryUse {
    /// The scene's primitive records ([`Primitive`]).
    pub primitives: usize,
    /// The triangles' out-of-line shading normals and texture coordinates.
    pub attributes: usize,
    /// The triangles copied into leaf order (64 bytes per leaf slot).
    pub leaf_triangles: usize,
    /// The primitive index of each leaf slot (obvhs's own leaf-slot indices, which hold the same
    /// order, are freed once these are made).
    pub ids: usize,
    /// The eight-wide nodes.
    pub nodes: usize,
}

impl MemoryUse {
    /// All parts together.
    pub fn total(&self) -> usize {
        self.primitives + self.attributes + self.leaf_triangles + self.ids + self.nodes
    }
}

/// Runs `$f` with a traversal stack just deep enough for a BVH of depth `$depth` (at most one entry per
/// level is pushed): a small stack on the machine stack (each is zeroed per ray, so size matters), a
/// heap stack for freakishly deep BVHs.
macro_rules! with_stack {
    ($depth:expr, |$stack:ident| $f:expr) => {
        match $depth {
            0..16 => {
                let $stack = StackStack::<UVec2, 16>::default();
                $f
            }
            16..32 => {
                let $stack = StackStack::<UVec2, 32>::default();
                $f
            }
            32..64 => {
                let $stack = StackStack::<UVec2, 64>::default();
                $f
            }
            d => {
                let $stack = HeapStack::<UVec2>::new_with_capacity(d + 1);
                $f
            }
        }
    };
}

/// Marks a leaf slot that holds a sphere rather than a triangle.
const SPHERE: u32 = 1 << 31;

/// A closest hit: primitive index, ray parameter, and a triangle's barycentrics (b1, b2).
pub(crate) type ClosestHit = (u32, f32, Option<(f32, f32)>);

/// Acceleration structure.
#[derive(Debug)]
pub struct Bvh {
    cwbvh: CwBvh,
    /// Triangles in leaf-slot order (zeroed, never hit, at sphere slots).
    tris: Vec<LeafTriangle>,
    /// Original primitive index per leaf slot, `| SPHERE` for spheres.
    ids: Vec<u32>,
    stats: BvhStats,
}

/// Build settings: PLOC's medium preset up to 2^18 primitives, then the fast preset (a million
/// triangles build in about 0.8 s instead of 1.1 s on one thread, of which the wide-BVH conversion
/// was about half); up to three primitives per wide-BVH leaf.
pub(super) fn build_params(n: usize) -> BvhBuildParams {
    let mut p = if n <= 1 << 18 { BvhBuildParams::medium_build() } else { BvhBuildParams::fast_build() };
    p.max_prims_per_leaf = 3;
    p
}

pub(super) fn aabb(p: &Primitive) -> Option<Aabb> {
    let b = p.bounds();
    (b.min.is_finite() && b.max.is_finite() && b.min.cmple(b.max).all()).then(|| Aabb::new(b.min.into(), b.max.into()))
}

/// PLOC reads each box once, straight from the scene's records, so no list of boxes is held while
/// it builds (only called when every primitive's box is finite).
impl obvhs::Boundable for Primitive {
    fn aabb(&self) -> Aabb {
        let b = self.bounds();
        Aabb::new(b.min.into(), b.max.into())
    }
}

impl Bvh {
    /// Builds over `prims` (on rayon's current pool).
    pub fn build(prims: &[Primitive]) -> Self {
        let start = Instant::now();
        // Checks, conversion and leaf copy run on the pool; rayon keeps every list in input order.
        // Where some primitive is not finite, the others' boxes are listed with their indices.
        let listed: Option<(Vec<Aabb>, Vec<u32>)> = (!prims.par_iter().all(|p| aabb(p).is_some()))
            .then(|| prims.par_iter().enumerate().filter_map(|(i, p)| Some((aabb(p)?, i as u32))).unzip());
        let params = build_params(listed.as_ref().map_or(prims.len(), |(aabbs, _)| aabbs.len()));
        let (bvh2, indices) = match listed {
            None => (bvh2(prims, &params), None),
            Some((aabbs, indices)) => (bvh2(&aabbs, &params), Some(indices)),
        };
        let mut cwbvh = match bvh2 {
            None => CwBvh::default(),
            Some(bvh2) => wide::convert(&bvh2, params.max_prims_per_leaf),
        };
        let (tris, ids): (Vec<LeafTriangle>, Vec<u32>) = cwbvh
            .primitive_indices
            .par_iter()
            .map(|&pos| {
                let i = indices.as_ref().map_or(pos, |ix| ix[pos as usize]);
                match &prims[i as usize] {
                    Primitive::Triangle(t) => (LeafTriangle::new(t.positions()), i),
                    Primitive::Sphere(_) => (LeafTriangle::default(), i | SPHERE),
                }
            })
            .unzip();
        // The ids hold the leaf order from here on; traversal reads only the nodes.
        cwbvh.primitive_indices = Vec::new();
        let stats = BvhStats {
            build_time: Duration::ZERO,
            primitives: ids.len(),
            nodes: cwbvh.nodes.len(),
            depth: depth(&cwbvh),
        };
        let mut bvh = Self { cwbvh, tris, ids, stats };
        bvh.stats.build_time = start.elapsed();
        bvh
    }

    /// Build statistics.
    pub fn stats(&self) -> BvhStats {
        self.stats
    }

    /// Bytes of the BVH's parts ([`MemoryUse::primitives`] and [`MemoryUse::attributes`] left at zero).
    pub fn memory(&self) -> MemoryUse {
        fn bytes<T>(v: &[T]) -> usize {
            std::mem::size_of_val(v)
        }
        MemoryUse {
            primitives: 0,
            attributes: 0,
            leaf_triangles: bytes(&self.tris),
            ids: bytes(&self.ids),
            nodes: bytes(&self.cwbvh.nodes),
        }
    }

    /// A hash of the tree: every node's bytes and the primitive of each leaf slot. Equal
    /// trees give equal fingerprints, so builds can be checked for determinism.
    pub fn fingerprint(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for n in &self.cwbvh.nodes {
            n.p.to_array().map(f32::to_bits).hash(&mut h);
            (n.e, n.imask, n.child_base_idx, n.primitive_base_idx, n.child_meta).hash(&mut h);
            (n.child_min_x, n.child_max_x, n.child_min_y, n.child_max_y, n.child_min_z, n.child_max_z).hash(&mut h);
        }
        self.ids.hash(&mut h);
        h.finish()
    }

    /// Closest primitive hit in (0, t_max): (primitive index, t).
    #[inline]
    pub fn closest(&self, ray: &Ray, prims: &[Primitive]) -> Option<(u32, f32)> {
        self.closest_with_barycentrics(ray, prims).map(|(prim, t, _)| (prim, t))
    }

    /// Closest hit with the barycentrics (b1, b2) of a triangle hit, exactly as
    /// [`super::Triangle::intersect_bary`] computes them (None for a sphere).
    #[inline]
    pub(crate) fn closest_with_barycentrics(&self, ray: &Ray, prims: &[Primitive]) -> Option<ClosestHit> {
        let box_ray = BoxRay::new(ray.origin.into(), ray.dir.into());
        let mut bary = None;
        let hit_prim = |slot: usize, t_max: f32| {
            let id = self.ids[slot];
            if id & SPHERE == 0 {
                // Only a hit closer than the best so far is returned, so it becomes the best.
                self.tris[slot].intersect(box_ray.origin, box_ray.dir, t_max).map_or(f32::INFINITY, |(b1, b2, t)| {
                    bary = Some((b1, b2));
                    t
                })
            } else {
                let t = sphere_t(&prims[(id & !SPHERE) as usize], &Ray { t_max, ..*ray });
                if t < t_max {
                    bary = None;
                }
                t
            }
        };
        let hit = with_stack!(self.stats.depth, |stack| traversal::closest(
            &self.cwbvh,
            stack,
            &box_ray,
            ray.t_max,
            hit_prim
        ));
        hit.map(|(slot, t)| (self.ids[slot] & !SPHERE, t, bary))
    }

    /// True when any primitive is hit in (0, t_max).
    #[inline]
    pub fn any(&self, ray: &Ray, prims: &[Primitive]) -> bool {
        let box_ray = BoxRay::new(ray.origin.into(), ray.dir.into());
        let hit_prim = |slot: usize| {
            let id = self.ids[slot];
            if id & SPHERE == 0 {
                self.tris[slot].intersect(box_ray.origin, box_ray.dir, ray.t_max).is_some()
            } else {
                sphere_t(&prims[(id & !SPHERE) as usize], ray) < ray.t_max
            }
        };
        with_stack!(self.stats.depth, |stack| traversal::any(&self.cwbvh, stack, &box_ray, ray.t_max, hit_prim))
    }
}

/// The hit parameter of a sphere's slot, kept out of line so that the traversal's inner loop, which
/// mostly tests triangles, stays small enough to have the triangle test inlined.
#[inline(never)]
fn sphere_t(prim: &Primitive, ray: &Ray) -> f32 {
    prim.intersect_t(ray)
}

/// The binary BVH over `boxes` (PLOC, then reinsertion), or None for no boxes. PLOC's buffers are
/// the peak of the build; the wide-BVH conversion that follows holds 8 bytes per binary node.
pub(super) fn bvh2<T: obvhs::Boundable>(boxes: &[T], params: &BvhBuildParams) -> Option<obvhs::bvh2::Bvh2> {
    if boxes.is_empty() {
        return None;
    }
    // PLOC stores the given indices in its leaves and the wide-BVH converter then looks them up in
    // those same indices again, so they must be the identity; the caller's `indices` maps back.
    let mut bvh2 = obvhs::ploc::PlocBuilder::with_capacity(boxes.len()).build(
        params.ploc_search_distance,
        boxes,
        (0..boxes.len() as u32).collect(),
        params.sort_precision,
        params.search_depth_threshold,
    );
    obvhs::bvh2::reinsertion::ReinsertionOptimizer::default().run(&mut bvh2, params.reinsertion_batch_ratio, None);
    Some(bvh2)
}

/// Depth of the deepest node (the root alone has depth 1; zero for an empty BVH).
fn depth(bvh: &CwBvh) -> usize {
    if bvh.nodes.is_empty() {
        return 0;
    }
    let mut deepest = 0;
    let mut todo = vec![(0u32, 1usize)];
    while let Some((i, d)) = todo.pop() {
        deepest = deepest.max(d);
        let node = &bvh.nodes[i as usize];
        for ch in 0..8 {
            if !node.is_child_empty(ch) && !node.is_leaf(ch) {
                todo.push((node.child_node_index(ch), d + 1));
            }
        }
    }
    deepest
}
