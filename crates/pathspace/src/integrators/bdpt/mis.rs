//! Multiple importance sampling across the strategies (s, t) that can produce the same path.
//!
//! Caustic uses the balance heuristic. Every strategy's density differs from its neighbour's by the
//! ratio of one vertex's reverse and forward densities, so the weight of (s, t) is 1 / (1 + Σ r_i) with
//! r_i running products of those ratios along both subpaths. The balance heuristic keeps the weights of
//! one path summing to exactly one under this recursion, and it is the weight the multiplexed
//! Metropolis target multiplies back out (Hachisuka et al. 2014), so the two integrators share one
//! definition. Densities of delta vertices are zero and are remapped to one, and strategies that would
//! have to connect at a delta vertex (or start at a delta light) are left out of the sum, as in Veach's
//! thesis.

use super::Vertex;
use crate::scene::Scene;

/// The densities that the weight of one strategy reads, per vertex.
#[derive(Clone, Copy, Debug)]
struct Densities {
    fwd: f32,
    rev: f32,
    delta: bool,
}

impl Densities {
    fn of(v: &Vertex) -> Self {
        Self { fwd: v.pdf_fwd.0, rev: v.pdf_rev.0, delta: v.delta }
    }
}

#[inline]
fn remap0(x: f32) -> f32 {
    if x != 0.0 {
        x
    } else {
        1.0
    }
}

/// Balance-heuristic weight of connecting light vertex s - 1 with camera vertex t - 1. `sampled` is
/// the freshly sampled endpoint that replaces light[0] when s = 1 or camera[0] when t = 1.
pub fn mis_weight(
    scene: &Scene,
    light: &[Vertex],
    camera: &[Vertex],
    sampled: Option<&Vertex>,
    s: usize,
    t: usize,
) -> f32 {
    if s + t == 2 {
        return 1.0;
    }
    // The vertices are read in place (a vertex holds a whole surface record: copying it costs).
    let vertex_light = |i: usize| -> &Vertex {
        if s == 1 && i == 0 {
            sampled.expect("s = 1 samples its light vertex")
        } else {
            &light[i]
        }
    };
    let vertex_camera = |i: usize| -> &Vertex {
        if t == 1 && i == 0 {
            sampled.expect("t = 1 samples its camera vertex")
        } else {
            &camera[i]
        }
    };
    let qs = (s > 0).then(|| vertex_light(s - 1));
    let pt = (t > 0).then(|| vertex_camera(t - 1));
    let qs_minus = (s > 1).then(|| vertex_light(s - 2));
    let pt_minus = (t > 1).then(|| vertex_camera(t - 2));

    // Reverse densities of the connection's endpoints and their neighbours, as the other side would
    // generate them. Everything else is read from the subpaths as stored (no allocation).
    let pt_rev = pt.map(|pt| match qs {
        Some(qs) => qs.pdf(scene, qs_minus, pt).0,
        None => pt.pdf_light_origin(scene).0,
    });
    let pt_minus_rev = match (pt, pt_minus) {
        (Some(pt), Some(pm)) => Some(match qs {
            Some(qs) => pt.pdf(scene, Some(qs), pm).0,
            None => pt.pdf_light(scene, pm).0,
        }),
        _ => None,
    };
    let qs_rev = match (qs, pt) {
        (Some(qs), Some(pt)) => Some(pt.pdf(scene, pt_minus, qs).0),
        _ => None,
    };
    let qs_minus_rev = match (qs, qs_minus, pt) {
        (Some(qs), Some(qm), Some(pt)) => Some(qs.pdf(scene, Some(pt), qm).0),
        _ => None,
    };
    let cam = |i: usize| -> Densities {
        let mut d = Densities::of(vertex_camera(i));
        if i + 1 == t {
            d.delta = false;
            d.rev = pt_rev.unwrap_or(d.rev);
        } else if i + 2 == t {
            d.rev = pt_minus_rev.unwrap_or(d.rev);
        }
        d
    };
    let lig = |i: usize| -> Densities {
        let mut d = Densities::of(vertex_light(i));
        if i + 1 == s {
            d.delta = false;
            d.rev = qs_rev.unwrap_or(d.rev);
        } else if i + 2 == s {
            d.rev = qs_minus_rev.unwrap_or(d.rev);
        }
        d
    };

    let mut sum = 0.0f32;
    // Strategies with fewer light vertices: move the connection towards the camera end.
    let mut r = 1.0f32;
    let mut next = if t > 0 { Some(cam(t - 1)) } else { None };
    for i in (1..t).rev() {
        let di = next.take().expect("set for every i");
        let below = cam(i - 1);
        r *= remap0(di.rev) / remap0(di.fwd);
        if !di.delta && !below.delta {
            sum += r;
        }
        next = Some(below);
    }
    // Strategies with more light vertices: move the connection towards the light end.
    r = 1.0;
    let delta_light = s > 0 && vertex_light(0).is_delta_light(scene);
    let mut next = if s > 0 { Some(lig(s - 1)) } else { None };
    for i in (0..s).rev() {
        let di = next.take().expect("set for every i");
        let below = if i > 0 { Some(lig(i - 1)) } else { None };
        r *= remap0(di.rev) / remap0(di.fwd);
        let prev_delta = below.map_or(delta_light, |b| b.delta);
        if !di.delta && !prev_delta {
            sum += r;
        }
        next = below;
    }
    // A NaN weight (a density ratio 0/0 or inf/inf) is passed on, so the sample is dropped and
    // counted rather than silently weighted 0; an infinite sum gives the finite weight 0.
    1.0 / (1.0 + sum)
}
