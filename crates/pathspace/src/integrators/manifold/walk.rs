//! Moving a point across a triangle mesh: the neighbour of every caster triangle across each of its
//! edges, and the walk that carries a Newton step over edges onto the neighbouring triangles.
//!
//! Two triangles are neighbours when they share an edge with the same end positions and the same
//! vertex normals at both ends, so the interpolated shading normal is continuous across it (a crease
//! whose two sides carry different normals, like the rim of a water surface meeting its flat sides,
//! is a boundary: a chain does not slide over it). A step that leaves the triangle continues into
//! the neighbour across the edge it crosses, unfolded about that edge (the part along the edge is
//! kept, the part across it turns into the neighbour's plane), until it ends inside a triangle; a
//! step that reaches a boundary edge fails, and the solver retries it shorter.

use crate::geometry::{Geometry, Primitive, Triangle};
use glam::DVec3;
use std::collections::HashMap;

/// No neighbour.
const NONE: u32 = u32::MAX;
/// Most edges one step crosses.
const MAX_CROSSINGS: usize = 256;

/// Per primitive, the neighbour across the edge opposite each vertex (only caster triangles).
#[derive(Clone, Debug, Default)]
pub struct Adjacency {
    across: Vec<[u32; 3]>,
}

/// Geometry with the adjacency of its caster triangles: what the Newton solver moves points on.
#[derive(Clone, Copy, Debug)]
pub struct Surfaces<'a> {
    /// The scene's primitives.
    pub geometry: &'a Geometry,
    /// Their neighbours.
    pub adjacency: &'a Adjacency,
}

type Corner = [u32; 6];

fn corner(geometry: &Geometry, t: &Triangle, i: usize) -> Corner {
    let p = t.positions()[i].to_array().map(f32::to_bits);
    let n = geometry.normals(t).map_or([0; 3], |n| n[i].to_array().map(f32::to_bits));
    [p[0], p[1], p[2], n[0], n[1], n[2]]
}

impl Adjacency {
    /// The adjacency of the triangles whose shape `keep` accepts.
    pub fn new(geometry: &Geometry, keep: impl Fn(u32) -> bool) -> Self {
        let prims = geometry.primitives();
        let mut across = vec![[NONE; 3]; prims.len()];
        let mut open: HashMap<(u32, Corner, Corner), (u32, usize)> = HashMap::new();
        for (i, p) in prims.iter().enumerate() {
            let Primitive::Triangle(t) = p else { continue };
            if !keep(t.shape()) {
                continue;
            }
            for opp in 0..3 {
                let (a, b) = (corner(geometry, t, (opp + 1) % 3), corner(geometry, t, (opp + 2) % 3));
                let key = (t.shape(), a.min(b), a.max(b));
                match open.remove(&key) {
                    Some((j, e)) => {
                        across[i][opp] = j;
                        across[j as usize][e] = i as u32;
                    }
                    None => {
                        open.insert(key, (i as u32, opp));
                    }
                }
            }
        }
        Self { across }
    }

    /// The adjacency of every triangle of `geometry`.
    pub fn all(geometry: &Geometry) -> Self {
        Self::new(geometry, |_| true)
    }

    fn neighbour(&self, prim: u32, opp: usize) -> Option<u32> {
        self.across.get(prim as usize).map(|a| a[opp]).filter(|&n| n != NONE)
    }
}

fn barycentric3(t: &Triangle, p: DVec3) -> [f64; 3] {
    let (b1, b2) = t.barycentrics_of(p);
    [1.0 - b1 - b2, b1, b2]
}

/// The triangle and barycentrics (b1, b2) where the step `d` from `p` on triangle `prim` ends,
/// walking over the edges it crosses; None when it reaches a boundary edge.
pub fn walk(s: &Surfaces, mut prim: u32, mut p: DVec3, mut d: DVec3) -> Option<(u32, f64, f64)> {
    let prims = s.geometry.primitives();
    let mut entered: Option<usize> = None;
    for _ in 0..MAX_CROSSINGS {
        let Primitive::Triangle(t) = &prims[prim as usize] else { return None };
        let b = barycentric3(t, p).map(|x| x.max(0.0));
        let e = barycentric3(t, p + d);
        if e.iter().all(|&x| x >= 0.0) {
            return Some((prim, e[1], e[2]));
        }
        // The first edge the segment crosses (not the one it came in through).
        let mut exit: Option<(f64, usize)> = None;
        for i in (0..3).filter(|&i| Some(i) != entered && e[i] < 0.0) {
            let t_i = b[i] / (b[i] - e[i]);
            if exit.is_none_or(|(t, _)| t_i < t) {
                exit = Some((t_i, i));
            }
        }
        let (t_exit, opp) = exit?;
        let next = s.adjacency.neighbour(prim, opp)?;
        let Primitive::Triangle(nt) = &prims[next as usize] else { return None };
        let (tp, np) = (t.positions(), nt.positions());
        let (pa, pb) = (tp[(opp + 1) % 3].as_dvec3(), tp[(opp + 2) % 3].as_dvec3());
        let q = p + t_exit * d;
        let r = (1.0 - t_exit) * d;
        let u = (pb - pa).normalize();
        let along = u * u.dot(r);
        let m = (r - along).length();
        // Across the edge, in the neighbour's plane, towards its vertex off the edge.
        let [n0, n1, n2] = np.map(|v| v.as_dvec3());
        let mut across = (n1 - n0).cross(n2 - n0).cross(u).normalize();
        let k = (0..3).find(|&j| np[j] != tp[(opp + 1) % 3] && np[j] != tp[(opp + 2) % 3])?;
        if across.dot(np[k].as_dvec3() - pa) < 0.0 {
            across = -across;
        }
        if !across.is_finite() {
            return None;
        }
        p = q;
        d = along + m * across;
        entered = Some(k);
        prim = next;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    use crate::geometry::VertexAttributes;

    fn tri(attrs: &mut VertexAttributes, p: [Vec3; 3], n: Option<[Vec3; 3]>) -> Primitive {
        Primitive::Triangle(attrs.triangle(p, 0, n, None))
    }

    /// A unit square in the plane z = 0 as two triangles, and a third triangle folded up along x = 1
    /// sharing the square's edge, with the same or different vertex normals there.
    fn strip(crease: bool) -> Geometry {
        let v = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let up = Vec3::Z;
        let fold = if crease { Vec3::new(-1.0, 0.0, 1.0).normalize() } else { up };
        let mut attrs = VertexAttributes::default();
        let prims = vec![
            tri(&mut attrs, [v[0], v[1], v[2]], Some([up; 3])),
            tri(&mut attrs, [v[0], v[2], v[3]], Some([up; 3])),
            tri(&mut attrs, [v[1], Vec3::new(2.0, 0.0, 1.0), v[2]], Some([fold, fold, fold])),
        ];
        Geometry::with_attributes(prims, attrs)
    }

    #[test]
    fn a_step_walks_over_a_shared_edge_and_unfolds_over_a_fold() {
        let g = strip(false);
        let adjacency = Adjacency::all(&g);
        let s = Surfaces { geometry: &g, adjacency: &adjacency };
        // Across the diagonal of the flat square: the straight step.
        let (prim, b1, b2) = walk(&s, 0, DVec3::new(0.8, 0.1, 0.0), DVec3::new(-0.6, 0.6, 0.0)).unwrap();
        assert_eq!(prim, 1);
        let Primitive::Triangle(t) = &g.primitives()[1] else { unreachable!() };
        assert!((t.differential(b1, b2, g.normals(t)).p - DVec3::new(0.2, 0.7, 0.0)).length() < 1e-12);
        // Over the fold at x = 1 (45 degrees up): 0.2 to the edge, 0.3 on along the folded face.
        let (prim, b1, b2) = walk(&s, 0, DVec3::new(0.8, 0.3, 0.0), DVec3::new(0.5, 0.0, 0.0)).unwrap();
        assert_eq!(prim, 2);
        let Primitive::Triangle(t) = &g.primitives()[2] else { unreachable!() };
        let r = 0.3 / 2f64.sqrt();
        assert!((t.differential(b1, b2, g.normals(t)).p - DVec3::new(1.0 + r, 0.3, r)).length() < 1e-12);
        // Out of the mesh: a boundary.
        assert!(walk(&s, 0, DVec3::new(0.8, 0.1, 0.0), DVec3::new(0.0, -0.5, 0.0)).is_none());
    }

    #[test]
    fn a_crease_with_other_normals_is_a_boundary() {
        let g = strip(true);
        let adjacency = Adjacency::all(&g);
        let s = Surfaces { geometry: &g, adjacency: &adjacency };
        assert!(walk(&s, 0, DVec3::new(0.8, 0.3, 0.0), DVec3::new(0.5, 0.0, 0.0)).is_none());
        assert!(walk(&s, 0, DVec3::new(0.8, 0.1, 0.0), DVec3::new(-0.6, 0.6, 0.0)).is_some());
    }
}
