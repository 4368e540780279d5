//! The specular constraint of a chain and its derivatives, in f64.
//!
//! A chain x0 (the shading point), x1 ... xk (specular vertices), y (the light point) is physical
//! when, at every xi, the generalized half-vector h = normalize(eta_o wo + eta_i wi) is parallel to
//! the shading normal, where wo and wi are the unit directions from xi towards x(i-1) and x(i+1) and
//! eta_o, eta_i the indices of the media on their sides (both 1 for a reflection). The constraint
//! C_i = (h · s, h · t), with (s, t) a tangent frame of the shading normal, is zero exactly there
//! (Snell's law: the tangential parts of eta_o wo and eta_i wi cancel; for a reflection, those of wo and
//! wi). Each vertex moves in its surface coordinates (u, v), so C is a map from R^2k to R^2k, and its
//! Jacobian is block tridiagonal: C_i depends on x(i-1), xi and x(i+1) only.
//!
//! The tangent frame rotates with the normal by the least rotation (ds = -n (s · dn)); at a solution,
//! where h = ±n, the Jacobian does not depend on that choice, so the generalized geometry term derived
//! from it is exact.

use crate::geometry::{tangent_frame, SurfaceDiff};
use glam::{DMat3, DVec3};

/// Largest chain the solver handles.
pub const MAX_CHAIN: usize = 2;
/// Largest system: two coordinates per vertex.
pub const MAX_DIM: usize = 2 * MAX_CHAIN;

/// What light does at a specular vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Event {
    /// Reflection about the shading normal.
    Reflect,
    /// Refraction through a dielectric interface.
    Refract,
}

/// One specular vertex of a chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainVertex {
    /// The primitive it lies on (index into the scene's geometry).
    pub prim: u32,
    /// Reflection or refraction.
    pub event: Event,
    /// Index of refraction inside over outside (the side `ng` points to is outside); 1 for mirrors.
    pub ior: f64,
    /// Its position, normals and their derivatives.
    pub diff: SurfaceDiff,
}

impl ChainVertex {
    /// Indices of the media on the sides of the unit directions `wo` and `wi` (1 outside, `ior`
    /// inside); both 1 for a reflection.
    pub fn etas(&self, wo: DVec3, wi: DVec3) -> (f64, f64) {
        match self.event {
            Event::Reflect => (1.0, 1.0),
            Event::Refract => {
                let side = |w: DVec3| if w.dot(self.diff.ng) >= 0.0 { 1.0 } else { self.ior };
                (side(wo), side(wi))
            }
        }
    }
}

/// A small dense matrix, row-major, of up to [`MAX_DIM`] rows.
pub type Rows<const C: usize> = [[f64; C]; MAX_DIM];

/// The constraint and its derivatives at a chain.
#[derive(Clone, Copy, Debug)]
pub struct Linearized {
    /// Number of unknowns (2 k).
    pub dim: usize,
    /// The constraint values.
    pub c: [f64; MAX_DIM],
    /// dC/d(u1, v1, ..., uk, vk).
    pub j: Rows<MAX_DIM>,
    /// dC/dy, y moving freely in space (only the last vertex's rows are non-zero).
    pub dc_dy: Rows<3>,
}

/// I - w wᵀ.
fn projector(w: DVec3) -> DMat3 {
    DMat3::IDENTITY - DMat3::from_cols(w * w.x, w * w.y, w * w.z)
}

/// Unit vector and length of `d`, or None for a zero or non-finite length.
pub fn unit(d: DVec3) -> Option<(DVec3, f64)> {
    let l = d.length();
    (l > 0.0 && l.is_finite()).then(|| (d / l, l))
}

/// C and its derivatives for the chain from `x0` through `chain` to `y`. None when two consecutive
/// points coincide or the half-vector vanishes.
pub fn linearize(x0: DVec3, chain: &[ChainVertex], y: DVec3) -> Option<Linearized> {
    let k = chain.len();
    debug_assert!((1..=MAX_CHAIN).contains(&k));
    let mut out =
        Linearized { dim: 2 * k, c: [0.0; MAX_DIM], j: [[0.0; MAX_DIM]; MAX_DIM], dc_dy: [[0.0; 3]; MAX_DIM] };
    for (i, v) in chain.iter().enumerate() {
        let prev = if i == 0 { x0 } else { chain[i - 1].diff.p };
        let next = if i + 1 == k { y } else { chain[i + 1].diff.p };
        let d = &v.diff;
        let (wo, lo) = unit(prev - d.p)?;
        let (wi, li) = unit(next - d.p)?;
        let (eta_o, eta_i) = v.etas(wo, wi);
        let (h, hl) = unit(eta_o * wo + eta_i * wi)?;
        let ph = projector(h) * (1.0 / hl);
        // dh/dx for x = the previous point, the next point; the vertex itself takes minus their sum.
        let a_prev = ph * (projector(wo) * (eta_o / lo));
        let a_next = ph * (projector(wi) * (eta_i / li));
        let a_self = -(a_prev + a_next);
        let (s, t) = tangent_frame(d.n);
        for (r, axis) in [s, t].into_iter().enumerate() {
            let row = 2 * i + r;
            out.c[row] = h.dot(axis);
            let g_prev = a_prev.transpose() * axis;
            let g_next = a_next.transpose() * axis;
            let g_self = a_self.transpose() * axis;
            if i > 0 {
                let pd = &chain[i - 1].diff;
                out.j[row][2 * i - 2] = g_prev.dot(pd.dp_du);
                out.j[row][2 * i - 1] = g_prev.dot(pd.dp_dv);
            }
            if i + 1 < k {
                let nd = &chain[i + 1].diff;
                out.j[row][2 * i + 2] = g_next.dot(nd.dp_du);
                out.j[row][2 * i + 3] = g_next.dot(nd.dp_dv);
            } else {
                out.dc_dy[row] = g_next.to_array();
            }
            // The frame turns with the normal: h · d(axis) = -(h · n)(axis · dn).
            let hn = h.dot(d.n);
            out.j[row][2 * i] = g_self.dot(d.dp_du) - hn * axis.dot(d.dn_du);
            out.j[row][2 * i + 1] = g_self.dot(d.dp_dv) - hn * axis.dot(d.dn_dv);
        }
    }
    Some(out)
}

impl Linearized {
    /// Largest |C_i|.
    pub fn residual(&self) -> f64 {
        self.c[..self.dim].iter().fold(0.0f64, |m, c| m.max(c.abs()))
    }
}

/// Solves the `n`-by-`n` system `a x = b` (columns of `b` solved together) by Gaussian elimination
/// with partial pivoting. None when the matrix is singular or a value is not finite.
pub fn solve<const C: usize>(n: usize, a: &Rows<MAX_DIM>, b: &Rows<C>) -> Option<Rows<C>> {
    let (mut a, mut b) = (*a, *b);
    for col in 0..n {
        let piv = (col..n).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if !(a[piv][col].abs() > 1e-300) || !a[piv][col].is_finite() {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        let (pa, pb) = (a[col], b[col]);
        for row in col + 1..n {
            let f = a[row][col] / pa[col];
            for (x, p) in a[row][col..n].iter_mut().zip(&pa[col..n]) {
                *x -= f * p;
            }
            for (x, p) in b[row].iter_mut().zip(&pb) {
                *x -= f * p;
            }
        }
    }
    for row in (0..n).rev() {
        let mut s = b[row];
        for k in row + 1..n {
            let (f, bk) = (a[row][k], b[k]);
            for (x, p) in s.iter_mut().zip(&bk) {
                *x -= f * p;
            }
        }
        b[row] = s.map(|x| x / a[row][row]);
    }
    b[..n].iter().flatten().all(|v| v.is_finite()).then_some(b)
}
