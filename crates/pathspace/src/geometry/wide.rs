//! Conversion of a binary BVH (obvhs `Bvh2`, one primitive per leaf) into the eight-wide compressed
//! nodes the traversal reads (obvhs's `CwBvhNode` layout), after Ylitie, Karras and Laine, "Efficient
//! Incoherent Ray Traversal on GPUs Through Compressed Wide BVHs" (HPG 2017).
//!
//! Two passes, both parallel over subtrees with `rayon::join` and both deterministic:
//!
//! 1. Bottom-up, a dynamic program over the paper's SAH-style cost: for every binary node and every
//!    number of wide-node slots `i + 1` (i in 0..7) it may fill, the cheapest of making it one leaf (at
//!    most `max_leaf` primitives, each weighing [`PRIM_COST`] of a node visit), one wide node, or
//!    splitting the slots between its two children. The seven costs of a node live only on the
//!    recursion's stack until its parent has used them; what is kept is the decision, one byte per
//!    slot count, so the whole table is one `u64` per binary node.
//! 2. Top-down, each wide node gathers its (up to eight) children by following the decisions, puts
//!    them in the slot whose octant direction points most towards the child's centre (the greedy
//!    assignment: cheapest child and slot first, so a ray's octant orders the children front to
//!    back), quantises their boxes to 8 bits against a power-of-two grid, and appends the leaves'
//!    primitives. Nodes are laid out depth first, a node's internal children contiguous; large
//!    subtrees are emitted into lists of their own and appended in child order, so the layout is
//!    the same at any thread count.

use glam::{vec3a, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::node::CwBvhNode;
use obvhs::cwbvh::CwBvh;
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Cost of intersecting one primitive, relative to visiting a node.
const PRIM_COST: f32 = 0.3;
/// Slot counts a binary node is costed for (1 to 7 slots; the eighth is the node's own sibling's).
const SLOTS: usize = 7;
/// Binary levels below the root whose two subtrees are costed in parallel.
const COST_PARALLEL_DEPTH: u32 = 10;
/// Wide levels below the root whose internal children are emitted in parallel.
const EMIT_PARALLEL_DEPTH: u32 = 3;
/// Quantisation steps of a child box per axis.
const STEPS: f32 = 255.0;
/// Marks an empty child slot while gathering.
const NONE: u32 = u32::MAX;

/// What a binary node becomes for a given slot count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// One leaf holding all primitives of the subtree.
    Leaf = 0,
    /// One wide node.
    Internal = 1,
    /// Its slots are shared between its two children.
    Distribute = 2,
}

/// One decision: the kind and the slot counts (as indices 0..7) passed to the left and right child.
#[derive(Clone, Copy, Debug)]
struct Decision {
    kind: Kind,
    left: u8,
    right: u8,
}

impl Decision {
    const LEAF: Decision = Decision { kind: Kind::Leaf, left: 0, right: 0 };

    fn pack(self) -> u8 {
        self.kind as u8 | self.left << 2 | self.right << 5
    }

    fn unpack(b: u8) -> Decision {
        let kind = match b & 3 {
            0 => Kind::Leaf,
            1 => Kind::Internal,
            _ => Kind::Distribute,
        };
        Decision { kind, left: (b >> 2) & 7, right: b >> 5 }
    }
}

/// The converter's shared, read-only inputs and its decision table.
struct Ctx<'a> {
    bvh2: &'a Bvh2,
    max_leaf: u32,
    /// Seven packed [`Decision`]s per binary node, written once each in pass 1.
    decisions: Vec<AtomicU64>,
}

impl Ctx<'_> {
    fn decision(&self, node: u32, slots: u8) -> Decision {
        let bits = self.decisions[node as usize].load(Ordering::Relaxed);
        Decision::unpack((bits >> (8 * slots as u32)) as u8)
    }

    /// Pass 1 over the subtree at `n`: stores its decisions and returns its seven costs and its
    /// primitive count.
    fn cost(&self, n: u32, depth: u32) -> ([f32; SLOTS], u32) {
        let node = &self.bvh2.nodes[n as usize];
        let half_area = node.aabb().half_area();
        if node.is_leaf() {
            assert_eq!(node.prim_count, 1, "the wide-BVH conversion needs one primitive per binary leaf");
            let leaf = half_area * node.prim_count as f32 * PRIM_COST;
            self.decisions[n as usize].store(pack7(&[Decision::LEAF; SLOTS]), Ordering::Relaxed);
            return ([leaf; SLOTS], node.prim_count);
        }
        let (l, r) = (node.first_index, node.first_index + 1);
        let ((lc, ln), (rc, rn)) = if depth < COST_PARALLEL_DEPTH {
            rayon::join(|| self.cost(l, depth + 1), || self.cost(r, depth + 1))
        } else {
            (self.cost(l, depth + 1), self.cost(r, depth + 1))
        };
        let prims = ln + rn;
        let mut costs = [0.0; SLOTS];
        let mut dec = [Decision::LEAF; SLOTS];
        // One slot: a leaf, or a wide node whose eight slots are shared by the two children.
        let (mut split, mut left) = (f32::INFINITY, 0);
        for k in 0..SLOTS {
            let c = lc[k] + rc[SLOTS - 1 - k];
            if c < split {
                (split, left) = (c, k);
            }
        }
        let as_leaf = if prims <= self.max_leaf { prims as f32 * half_area * PRIM_COST } else { f32::INFINITY };
        let as_node = split + half_area;
        let (kind, cost) = if as_leaf < as_node { (Kind::Leaf, as_leaf) } else { (Kind::Internal, as_node) };
        costs[0] = cost;
        dec[0] = Decision { kind, left: left as u8, right: (SLOTS - 1 - left) as u8 };
        // More slots: keep the decision for one slot fewer unless sharing them is cheaper.
        for i in 1..SLOTS {
            let mut best = costs[i - 1];
            dec[i] = dec[i - 1];
            for k in 0..i {
                let c = lc[k] + rc[i - k - 1];
                if c < best {
                    best = c;
                    dec[i] = Decision { kind: Kind::Distribute, left: k as u8, right: (i - k - 1) as u8 };
                }
            }
            costs[i] = best;
        }
        self.decisions[n as usize].store(pack7(&dec), Ordering::Relaxed);
        (costs, prims)
    }

    /// The binary nodes that become the children of the wide node made from `n` with `slots`.
    fn gather(&self, n: u32, slots: u8, out: &mut Vec<u32>) {
        let node = &self.bvh2.nodes[n as usize];
        if node.is_leaf() {
            out.push(n);
            return;
        }
        let d = self.decision(n, slots);
        for (child, s) in [(node.first_index, d.left), (node.first_index + 1, d.right)] {
            if self.decision(child, s).kind == Kind::Distribute {
                self.gather(child, s, out);
            } else {
                out.push(child);
            }
        }
    }

    /// Appends the primitives of the subtree at `n`, left first; returns their count.
    fn push_primitives(&self, n: u32, prims: &mut Vec<u32>) -> u32 {
        let node = &self.bvh2.nodes[n as usize];
        if node.is_leaf() {
            prims.push(self.bvh2.primitive_indices[node.first_index as usize]);
            return 1;
        }
        self.push_primitives(node.first_index, prims) + self.push_primitives(node.first_index + 1, prims)
    }

    /// The wide node made from binary node `n`, whose leaf children's primitives are appended to
    /// `out.prims`; returns it with its internal children (binary indices) in slot order.
    /// `child_base_idx` is left for the caller.
    fn make_node(&self, n: u32, out: &mut Emitted) -> (CwBvhNode, Vec<u32>) {
        let aabb = self.bvh2.nodes[n as usize].aabb();
        let mut gathered = Vec::with_capacity(8);
        self.gather(n, 0, &mut gathered);
        let children = self.order(aabb, &gathered);
        let grid = ((aabb.max - aabb.min).max(Vec3A::splat(1e-20)) * (1.0 / STEPS)).log2().ceil().exp2();
        let inv_grid = 1.0 / grid;
        let exponent = |c: f32| (c.to_bits() >> 23) as u8;
        let mut node = CwBvhNode {
            p: aabb.min.into(),
            e: [exponent(grid.x), exponent(grid.y), exponent(grid.z)],
            primitive_base_idx: out.prims.len() as u32,
            ..Default::default()
        };
        let mut internal = Vec::with_capacity(8);
        let mut prims = 0u32;
        for (slot, &c) in children.iter().enumerate() {
            if c == NONE {
                continue;
            }
            let b = self.bvh2.nodes[c as usize].aabb();
            let lo = ((b.min - aabb.min) * inv_grid).floor().clamp(Vec3A::ZERO, Vec3A::splat(STEPS));
            let hi = ((b.max - aabb.min) * inv_grid).ceil().clamp(Vec3A::ZERO, Vec3A::splat(STEPS));
            (node.child_min_x[slot], node.child_min_y[slot], node.child_min_z[slot]) =
                (lo.x as u8, lo.y as u8, lo.z as u8);
            (node.child_max_x[slot], node.child_max_y[slot], node.child_max_z[slot]) =
                (hi.x as u8, hi.y as u8, hi.z as u8);
            if self.decision(c, 0).kind == Kind::Leaf {
                let count = self.push_primitives(c, &mut out.prims);
                assert!((1..=3).contains(&count), "a wide-BVH leaf holds 1 to 3 primitives, not {count}");
                // Offset from primitive_base_idx in the low five bits, the count in unary above.
                node.child_meta[slot] = prims as u8 | [0, 0b0010_0000, 0b0110_0000, 0b1110_0000][count as usize];
                prims += count;
            } else {
                node.imask |= 1 << slot;
                node.child_meta[slot] = (24 + slot as u8) | 0b0010_0000;
                internal.push(c);
            }
        }
        (node, internal)
    }

    /// Children in their slots (NONE for empty ones). Slot `s` stands for the octant direction with
    /// x, y, z negative where bits 2, 1, 0 of `s` are set; a child placed there costs
    /// `dir(s) · (child centre - node centre)`, and the cheapest free (child, slot) pair is taken
    /// first until every child has a slot (the paper's auction, done greedily).
    fn order(&self, aabb: &Aabb, gathered: &[u32]) -> [u32; 8] {
        let p = aabb.center();
        let dir = |s: usize| {
            let sign = |bit: usize| if s & bit != 0 { -1.0 } else { 1.0 };
            vec3a(sign(4), sign(2), sign(1))
        };
        let mut cost = [[f32::MAX; 8]; 8];
        for (c, &child) in gathered.iter().enumerate() {
            let v = self.bvh2.nodes[child as usize].aabb().center() - p;
            for (s, slot) in cost[c].iter_mut().enumerate() {
                *slot = dir(s).dot(v);
            }
        }
        let mut slot_of = [usize::MAX; 8];
        let mut taken = [false; 8];
        loop {
            let mut best = (f32::MAX, usize::MAX, usize::MAX);
            for c in (0..gathered.len()).filter(|&c| slot_of[c] == usize::MAX) {
                for s in (0..8).filter(|&s| !taken[s]) {
                    if cost[c][s] < best.0 {
                        best = (cost[c][s], c, s);
                    }
                }
            }
            let (_, c, s) = best;
            if s == usize::MAX {
                break;
            }
            taken[s] = true;
            slot_of[c] = s;
        }
        let mut slots = [NONE; 8];
        for (c, &s) in slot_of.iter().enumerate().take(gathered.len()) {
            assert!(s != usize::MAX, "a wide-BVH child got no slot (non-finite box?)");
            slots[s] = gathered[c];
        }
        slots
    }

    /// Pass 2: writes the wide node made from binary node `n` at `out.nodes[at]` and its subtree
    /// after the current end of `out`, depth first.
    fn emit(&self, n: u32, at: usize, out: &mut Emitted, depth: u32) {
        let (mut node, internal) = self.make_node(n, out);
        let base = out.nodes.len();
        node.child_base_idx = base as u32;
        out.nodes.resize(base + internal.len(), CwBvhNode::default());
        out.nodes[at] = node;
        if depth < EMIT_PARALLEL_DEPTH && internal.len() > 1 {
            let parts: Vec<Emitted> = internal
                .par_iter()
                .map(|&c| {
                    let mut part = Emitted { nodes: vec![CwBvhNode::default()], prims: Vec::new() };
                    self.emit(c, 0, &mut part, depth + 1);
                    part
                })
                .collect();
            for (j, part) in parts.into_iter().enumerate() {
                out.append(part, base + j);
            }
        } else {
            for (j, &c) in internal.iter().enumerate() {
                self.emit(c, base + j, out, depth + 1);
            }
        }
    }
}

/// Nodes and primitive indices of an emitted subtree, its root at `nodes[0]`.
struct Emitted {
    nodes: Vec<CwBvhNode>,
    prims: Vec<u32>,
}

impl Emitted {
    /// Moves `part`'s root to `nodes[at]` and the rest of it to the end, shifting its indices.
    fn append(&mut self, mut part: Emitted, at: usize) {
        // Part index j >= 1 lands at self.nodes.len() + j - 1; every child_base_idx is >= 1.
        let node_shift = self.nodes.len() as u32 - 1;
        let prim_shift = self.prims.len() as u32;
        for n in &mut part.nodes {
            n.child_base_idx += node_shift;
            n.primitive_base_idx += prim_shift;
        }
        self.nodes[at] = part.nodes[0];
        self.nodes.extend_from_slice(&part.nodes[1..]);
        self.prims.append(&mut part.prims);
    }
}

fn pack7(d: &[Decision; SLOTS]) -> u64 {
    d.iter().enumerate().fold(0, |bits, (i, d)| bits | (d.pack() as u64) << (8 * i))
}

/// The eight-wide BVH of `bvh2` (one primitive per binary leaf), leaves of at most `max_leaf`
/// (1 to 3) primitives, children ordered by octant; runs on rayon's current pool.
pub(crate) fn convert(bvh2: &Bvh2, max_leaf: u32) -> CwBvh {
    if bvh2.nodes.is_empty() {
        return CwBvh::default();
    }
    assert!((1..=3).contains(&max_leaf), "wide-BVH leaves hold 1 to 3 primitives");
    let ctx = Ctx { bvh2, max_leaf, decisions: (0..bvh2.nodes.len()).map(|_| AtomicU64::new(0)).collect() };
    ctx.cost(0, 0);
    let mut out = Emitted {
        nodes: Vec::with_capacity(bvh2.primitive_indices.len() / 4),
        prims: Vec::with_capacity(bvh2.primitive_indices.len()),
    };
    out.nodes.push(CwBvhNode::default());
    ctx.emit(0, 0, &mut out, 0);
    CwBvh {
        nodes: out.nodes,
        primitive_indices: out.prims,
        total_aabb: *bvh2.nodes[0].aabb(),
        exact_node_aabbs: None,
        uses_spatial_splits: bvh2.uses_spatial_splits,
    }
}
