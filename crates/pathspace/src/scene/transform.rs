//! Affine transforms: composing the file's steps into a matrix, and applying it to points, vectors and
//! normals. Everything is computed in f64 and rounded to f32 once, so scenes far from the origin or at
//! extreme scales lose as little precision as possible.

use super::desc::{Rows4, Step};
use glam::{DMat3, DMat4, DVec3, DVec4, Mat4};

/// Matrix of a row-major 4x4 from the file.
pub fn from_rows(rows: &Rows4) -> DMat4 {
    DMat4::from_cols_array_2d(rows).transpose()
}

/// The f64 version of an f32 matrix.
pub fn from_mat4(m: &Mat4) -> DMat4 {
    m.as_dmat4()
}

/// Matrix of one step.
pub fn step_matrix(step: &Step) -> DMat4 {
    match step {
        Step::Translate(t) => DMat4::from_translation(DVec3::from(*t)),
        Step::Rotate { axis, degrees } => {
            let a = DVec3::from(*axis).normalize_or_zero();
            DMat4::from_axis_angle(a, degrees.to_radians())
        }
        Step::RotateX(d) => DMat4::from_rotation_x(d.to_radians()),
        Step::RotateY(d) => DMat4::from_rotation_y(d.to_radians()),
        Step::RotateZ(d) => DMat4::from_rotation_z(d.to_radians()),
        Step::Scale(s) => DMat4::from_scale(DVec3::from(s.0)),
        Step::Matrix(rows) => from_rows(rows),
    }
}

/// The steps composed: the first step is applied first, so the matrix is `S_n ... S_2 S_1`.
pub fn compose(steps: &[Step]) -> DMat4 {
    steps.iter().fold(DMat4::IDENTITY, |m, s| step_matrix(s) * m)
}

/// Why a matrix cannot be used as an object-to-world transform, if it cannot.
pub fn problem(m: &DMat4) -> Option<String> {
    if !m.is_finite() {
        return Some("must be finite".into());
    }
    let last = m.row(3);
    if last != DVec4::new(0.0, 0.0, 0.0, 1.0) {
        return Some(format!(
            "must be affine (last row (0, 0, 0, 1)), got ({}, {}, {}, {})",
            last.x, last.y, last.z, last.w
        ));
    }
    let l = linear(m);
    let norms = l.x_axis.length() * l.y_axis.length() * l.z_axis.length();
    // Scale-free singularity test: |det| relative to the product of the column lengths.
    let ratio = l.determinant().abs() / norms;
    if norms.is_nan() || norms <= 0.0 || ratio.is_nan() || ratio <= 1e-9 {
        return Some("is singular (degenerate: it flattens space)".into());
    }
    if !l.inverse().is_finite() {
        return Some("is singular (its inverse overflows)".into());
    }
    None
}

/// The upper-left 3x3.
pub fn linear(m: &DMat4) -> DMat3 {
    DMat3::from_mat4(*m)
}

/// The uniform scale factor when the matrix is a similarity (rotation, reflection, uniform scale and
/// translation), else None.
pub fn uniform_scale(m: &DMat4) -> Option<f64> {
    let l = linear(m);
    let (a, b, c) = (l.x_axis, l.y_axis, l.z_axis);
    let s = (a.length() + b.length() + c.length()) / 3.0;
    let tol = 1e-6 * s * s;
    let same = |v: DVec3| (v.length_squared() - s * s).abs() <= tol * 3.0;
    let ortho = a.dot(b).abs() <= tol && b.dot(c).abs() <= tol && a.dot(c).abs() <= tol;
    (same(a) && same(b) && same(c) && ortho && s > 0.0).then_some(s)
}

/// An object-to-world transform ready to apply.
#[derive(Clone, Copy, Debug)]
pub struct Xf {
    /// The matrix.
    pub m: DMat4,
    /// Inverse transpose of its linear part, for normals.
    pub n: DMat3,
    /// True when it mirrors space (negative determinant), which flips triangle winding.
    pub flips: bool,
}

impl Xf {
    /// Prepares `m` (assumed checked with [`problem`]).
    pub fn new(m: DMat4) -> Self {
        let l = linear(&m);
        Self { m, n: l.inverse().transpose(), flips: l.determinant() < 0.0 }
    }

    /// A point.
    pub fn point(&self, p: DVec3) -> DVec3 {
        self.m.transform_point3(p)
    }

    /// A direction (not normalised).
    pub fn vector(&self, v: DVec3) -> DVec3 {
        self.m.transform_vector3(v)
    }

    /// A unit normal (by the inverse transpose, normalised; zero when degenerate).
    pub fn normal(&self, n: DVec3) -> DVec3 {
        (self.n * n).normalize_or_zero()
    }
}
