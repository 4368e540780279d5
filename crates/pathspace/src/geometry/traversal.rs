//! Closest-hit and any-hit traversal of obvhs's compressed wide BVH (CWBVH) with Caustic's own
//! ray–node test.
//!
//! obvhs's node test clamps the entry distance of every child box to `t >= 1e-4`
//! (`cwbvh::node::EPSILON`), so it misses everything closer than 1e-4 ray units: whole scenes modelled
//! at millimetre scale and, for shadow rays (unnormalised direction, t in (0, 1)), every occluder in the
//! first 1e-4 of the segment at any scale. Its inverse direction also clamps components under
//! `f32::EPSILON`, which shrinks the slabs of near-axis-aligned short rays. The test here clamps the
//! entry distance to zero, takes the exact reciprocal of the direction (an exactly zero component
//! becomes ±1e30, with the sign that matches the octant obvhs uses to order children), and widens each
//! box's exit distance by a few ulps so rounding never culls a box that a ray grazes. It is written with
//! glam's 4-wide vectors, so it needs no `unsafe`.
//!
//! The traversal loop itself is obvhs's `traverse!` macro over our own state, whose stack is sized
//! from the BVH's depth (obvhs's built-in 32-entry stack silently overwrites its top when full).

use glam::{UVec2, Vec3A, Vec4};
use obvhs::cwbvh::node::{extract_byte64, CwBvhNode};
use obvhs::cwbvh::CwBvh;
use obvhs::faststack::FastStack;

/// Relative widening of each box's exit distance: 2 γ(3) of PBRT's robust slab test, rounded up.
const EXIT_WIDEN: f32 = 1.0 + 4.0 * f32::EPSILON;

/// Reciprocal used for an exactly zero (or subnormal-small) direction component. Large enough that the
/// slab of a parallel ray spans every distance in a scene of size up to 1e7, small enough that the
/// products with node extents and origins stay finite.
const HUGE_INV: f32 = 1e30;

/// A ray prepared for box tests.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxRay {
    pub(crate) origin: Vec3A,
    pub(crate) dir: Vec3A,
    inv_dir: Vec3A,
    negative: [bool; 3],
    oct_inv4: u32,
}

impl BoxRay {
    pub(crate) fn new(origin: Vec3A, dir: Vec3A) -> Self {
        let negative = [dir.x < 0.0, dir.y < 0.0, dir.z < 0.0];
        let inv = |d: f32, neg: bool| {
            if d.abs() > 1.0 / HUGE_INV {
                1.0 / d
            } else if neg {
                -HUGE_INV
            } else {
                HUGE_INV
            }
        };
        let inv_dir = Vec3A::new(inv(dir.x, negative[0]), inv(dir.y, negative[1]), inv(dir.z, negative[2]));
        // Same encoding as obvhs's private `ray_get_octant_inv4`.
        let oct_inv4 = (if negative[0] { 0 } else { 0x0404_0404 })
            | (if negative[1] { 0 } else { 0x0202_0202 })
            | (if negative[2] { 0 } else { 0x0101_0101 });
        Self { origin, dir, inv_dir, negative, oct_inv4 }
    }
}

/// Traversal state in the shape obvhs's `traverse!` macro expects.
pub(crate) struct State<S> {
    pub(crate) stack: S,
    pub(crate) current_group: UVec2,
    pub(crate) primitive_group: UVec2,
    pub(crate) oct_inv4: u32,
    pub(crate) primitive_id: u32,
    pub(crate) hitmask: u32,
}

impl<S: FastStack<UVec2>> State<S> {
    fn new(stack: S, ray: &BoxRay) -> Self {
        Self {
            stack,
            current_group: UVec2::new(0, 0x8000_0000),
            primitive_group: UVec2::ZERO,
            oct_inv4: ray.oct_inv4,
            primitive_id: 0,
            hitmask: 0,
        }
    }
}

#[inline(always)]
fn quads(v: &[u8; 8]) -> [Vec4; 2] {
    [
        Vec4::new(v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32),
        Vec4::new(v[4] as f32, v[5] as f32, v[6] as f32, v[7] as f32),
    ]
}

/// Hit mask of the children of `node` whose boxes the ray overlaps within [0, t_max], in the encoding
/// of obvhs's `CwBvhNode::intersect_ray` (inner children in the top byte, leaf primitives below).
#[inline(always)]
pub(crate) fn intersect_node(node: &CwBvhNode, ray: &BoxRay, t_max: f32) -> u32 {
    let adj_inv = node.compute_extent() * ray.inv_dir;
    let adj_origin = (Vec3A::from(node.p) - ray.origin) * ray.inv_dir;
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(ray.oct_inv4);
    let axis =
        |lo: &[u8; 8], hi: &[u8; 8], neg: bool| if neg { (quads(hi), quads(lo)) } else { (quads(lo), quads(hi)) };
    let (near_x, far_x) = axis(&node.child_min_x, &node.child_max_x, ray.negative[0]);
    let (near_y, far_y) = axis(&node.child_min_y, &node.child_max_y, ray.negative[1]);
    let (near_z, far_z) = axis(&node.child_min_z, &node.child_max_z, ray.negative[2]);
    let (ix, iy, iz) = (Vec4::splat(adj_inv.x), Vec4::splat(adj_inv.y), Vec4::splat(adj_inv.z));
    let (ox, oy, oz) = (Vec4::splat(adj_origin.x), Vec4::splat(adj_origin.y), Vec4::splat(adj_origin.z));
    let mut hit_mask = 0u32;
    for i in 0..2 {
        let t_near_x = near_x[i] * ix + ox;
        let t_far_x = far_x[i] * ix + ox;
        let t_near_y = near_y[i] * iy + oy;
        let t_far_y = far_y[i] * iy + oy;
        let t_near_z = near_z[i] * iz + oz;
        let t_far_z = far_z[i] * iz + oz;
        let t_enter = t_near_x.max(t_near_y).max(t_near_z).max(Vec4::ZERO);
        let t_exit = (t_far_x.min(t_far_y).min(t_far_z) * EXIT_WIDEN).min(Vec4::splat(t_max));
        let mask = t_enter.cmple(t_exit).bitmask();
        for j in 0..4 {
            if mask & (1 << j) != 0 {
                let offset = i * 4 + j;
                hit_mask |= extract_byte64(child_bits8, offset) << extract_byte64(bit_index8, offset);
            }
        }
    }
    hit_mask
}

/// Closest hit: calls `hit_prim(slot, t_max)` for every leaf slot whose box the ray reaches before the
/// closest hit so far; it returns the slot's hit parameter (infinity for a miss). Returns the closest
/// (slot, t) with t < `t_max`.
#[inline(always)]
pub(crate) fn closest<S: FastStack<UVec2>>(
    bvh: &CwBvh,
    stack: S,
    ray: &BoxRay,
    t_max: f32,
    mut hit_prim: impl FnMut(usize, f32) -> f32,
) -> Option<(usize, f32)> {
    if bvh.nodes.is_empty() {
        return None;
    }
    let mut best_t = t_max;
    let mut best = usize::MAX;
    let mut state = State::new(stack, ray);
    let mut node;
    obvhs::traverse!(bvh, node, state, intersect_node(node, ray, best_t), {
        let slot = state.primitive_id as usize;
        let t = hit_prim(slot, best_t);
        if t < best_t {
            best_t = t;
            best = slot;
        }
    });
    (best != usize::MAX).then_some((best, best_t))
}

/// Any hit: true as soon as `hit_prim(slot)` reports a hit for a slot whose box the ray reaches.
#[inline(always)]
pub(crate) fn any<S: FastStack<UVec2>>(
    bvh: &CwBvh,
    stack: S,
    ray: &BoxRay,
    t_max: f32,
    mut hit_prim: impl FnMut(usize) -> bool,
) -> bool {
    if bvh.nodes.is_empty() {
        return false;
    }
    let mut state = State::new(stack, ray);
    let mut node;
    let mut hit = false;
    'traversal: {
        obvhs::traverse!(bvh, node, state, intersect_node(node, ray, t_max), {
            if hit_prim(state.primitive_id as usize) {
                hit = true;
                break 'traversal;
            }
        });
    }
    hit
}
