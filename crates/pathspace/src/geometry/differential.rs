//! Differential geometry of a surface point in f64, for solvers that move points along surfaces
//! (specular manifold sampling): the position, its derivatives along two surface coordinates, the
//! unit shading normal and its derivatives.
//!
//! These are separate functions from the intersection code, which they leave untouched. Triangles use
//! their barycentrics (b1, b2) as coordinates and interpolate vertex normals as
//! [`Triangle::surface_hit`](super::Triangle) does; spheres use a chart tangent at the point, so that
//! a step (du, dv) moves the point by `du dp_du + dv dp_dv` to first order.

use super::{Sphere, Triangle};
use glam::{DVec3, Vec3};

/// A surface point with first derivatives along the coordinates (u, v).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceDiff {
    /// The point.
    pub p: DVec3,
    /// dp/du.
    pub dp_du: DVec3,
    /// dp/dv.
    pub dp_dv: DVec3,
    /// Unit shading normal, on the side of `ng`.
    pub n: DVec3,
    /// dn/du of the unit shading normal.
    pub dn_du: DVec3,
    /// dn/dv of the unit shading normal.
    pub dn_dv: DVec3,
    /// Unit geometric normal on the front side.
    pub ng: DVec3,
}

/// An orthonormal tangent pair (s, t) around the unit normal `n`, with s × t = n (Duff et al. 2017 in
/// f64).
pub fn tangent_frame(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1.0f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let s = DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let t = DVec3::new(b, sign + n.y * n.y * a, -n.y);
    (s, t)
}

/// d(N/|N|) along dN, for the unnormalised vector `big` with unit `n`.
#[inline]
fn normalized_derivative(n: DVec3, len: f64, d: DVec3) -> DVec3 {
    (d - n * n.dot(d)) / len
}

impl Triangle {
    /// Barycentrics (b1, b2) of the point of the triangle's plane nearest `p`.
    pub fn barycentrics_of(&self, p: DVec3) -> (f64, f64) {
        let [p0, p1, p2] = self.positions().map(|v| v.as_dvec3());
        let (e1, e2, d) = (p1 - p0, p2 - p0, p - p0);
        let (a, b, c) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (d1, d2) = (d.dot(e1), d.dot(e2));
        let det = a * c - b * b;
        ((c * d1 - b * d2) / det, (a * d2 - b * d1) / det)
    }

    /// Point where the line `o + t d` crosses the triangle's plane, as (t, b1, b2), or None when the
    /// line is parallel to it.
    pub fn plane_crossing(&self, o: DVec3, d: DVec3) -> Option<(f64, f64, f64)> {
        let [p0, p1, p2] = self.positions().map(|v| v.as_dvec3());
        let ng = (p1 - p0).cross(p2 - p0);
        let den = ng.dot(d);
        if den == 0.0 || !den.is_finite() {
            return None;
        }
        let t = ng.dot(p0 - o) / den;
        let (b1, b2) = self.barycentrics_of(o + t * d);
        Some((t, b1, b2))
    }

    /// The differential geometry at barycentrics (b1, b2), coordinates (u, v) = (b1, b2), with the
    /// triangle's per-vertex shading `normals` when it has them.
    pub fn differential(&self, b1: f64, b2: f64, normals: Option<&[Vec3; 3]>) -> SurfaceDiff {
        let [p0, p1, p2] = self.positions().map(|v| v.as_dvec3());
        let b0 = 1.0 - b1 - b2;
        let p = b0 * p0 + b1 * p1 + b2 * p2;
        let (dp_du, dp_dv) = (p1 - p0, p2 - p0);
        let ng = dp_du.cross(dp_dv).normalize();
        let flat = SurfaceDiff { p, dp_du, dp_dv, n: ng, dn_du: DVec3::ZERO, dn_dv: DVec3::ZERO, ng };
        let Some(vn) = normals else { return flat };
        let [n0, n1, n2] = vn.map(|v| v.as_dvec3());
        let big = b0 * n0 + b1 * n1 + b2 * n2;
        let len = big.length();
        if !(len > 0.0) || !len.is_finite() {
            return flat;
        }
        // The same side rule as the surface record: the shading normal lies in ng's hemisphere.
        let sign = if big.dot(ng) < 0.0 { -1.0 } else { 1.0 };
        let n = sign * big / len;
        let dn_du = normalized_derivative(n, len, sign * (n1 - n0));
        let dn_dv = normalized_derivative(n, len, sign * (n2 - n0));
        SurfaceDiff { p, dp_du, dp_dv, n, dn_du, dn_dv, ng }
    }
}

impl Sphere {
    /// The point of the sphere nearest `p` (radial projection).
    pub fn project(&self, p: DVec3) -> DVec3 {
        let c = self.center.as_dvec3();
        let l = p - c;
        let len = l.length();
        let dir = if len > 0.0 { l / len } else { DVec3::Z };
        c + dir * self.radius as f64
    }

    /// The differential geometry at the sphere point nearest `p`, in the chart
    /// `c + r normalize(p - c + u s + v t)` tangent at the point: dp/du = s, dp/dv = t, dn = dp / r.
    pub fn differential(&self, p: DVec3) -> SurfaceDiff {
        let c = self.center.as_dvec3();
        let r = self.radius as f64;
        let p = self.project(p);
        let n = (p - c) / r;
        let (s, t) = tangent_frame(n);
        SurfaceDiff { p, dp_du: s, dp_dv: t, n, dn_du: s / r, dn_dv: t / r, ng: n }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::VertexAttributes;

    fn tri(attrs: &mut VertexAttributes) -> Triangle {
        let p = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.1, 0.0), Vec3::new(0.2, 1.0, 0.3)];
        let n = [
            Vec3::new(0.1, 0.0, 1.0).normalize(),
            Vec3::new(-0.3, 0.2, 1.0).normalize(),
            Vec3::new(0.2, -0.4, 1.0).normalize(),
        ];
        attrs.triangle(p, 0, Some(n), None)
    }

    /// Central differences of the position and shading normal against the analytic derivatives.
    fn check(f: impl Fn(f64, f64) -> (DVec3, DVec3), d: &SurfaceDiff, what: &str) {
        let h = 1e-6;
        let dp_du = (f(h, 0.0).0 - f(-h, 0.0).0) / (2.0 * h);
        let dp_dv = (f(0.0, h).0 - f(0.0, -h).0) / (2.0 * h);
        let dn_du = (f(h, 0.0).1 - f(-h, 0.0).1) / (2.0 * h);
        let dn_dv = (f(0.0, h).1 - f(0.0, -h).1) / (2.0 * h);
        for (a, b, name) in
            [(dp_du, d.dp_du, "dp_du"), (dp_dv, d.dp_dv, "dp_dv"), (dn_du, d.dn_du, "dn_du"), (dn_dv, d.dn_dv, "dn_dv")]
        {
            assert!((a - b).length() < 1e-7, "{what} {name}: finite difference {a} vs analytic {b}");
        }
        assert!((d.n.length() - 1.0).abs() < 1e-12 && d.n.dot(d.ng) > 0.0);
    }

    #[test]
    fn triangle_derivatives_match_finite_differences() {
        let mut attrs = VertexAttributes::default();
        let t = tri(&mut attrs);
        let (b1, b2) = (0.3, 0.25);
        let d = t.differential(b1, b2, attrs.normals(&t));
        check(
            |du, dv| {
                let e = t.differential(b1 + du, b2 + dv, attrs.normals(&t));
                (e.p, e.n)
            },
            &d,
            "triangle",
        );
        // The shading normal is the one the surface record uses.
        let hit = t.surface_hit_at(1.0, b1 as f32, b2 as f32, 0, &attrs);
        assert!((hit.ns.as_dvec3() - d.n).length() < 1e-6);
        let (c1, c2) = t.barycentrics_of(d.p);
        assert!((c1 - b1).abs() < 1e-12 && (c2 - b2).abs() < 1e-12);
    }

    #[test]
    fn sphere_derivatives_match_finite_differences() {
        let s = Sphere { center: Vec3::new(0.5, -1.0, 2.0), radius: 0.7, shape: 0 };
        let p = s.project(DVec3::new(1.0, -0.5, 2.6));
        let d = s.differential(p);
        let c = s.center.as_dvec3();
        check(
            |du, dv| {
                let q = s.project(d.p + du * d.dp_du + dv * d.dp_dv);
                (q, (q - c) / 0.7)
            },
            &d,
            "sphere",
        );
    }
}
