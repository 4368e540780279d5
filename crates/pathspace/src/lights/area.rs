//! Area lights: any shape with non-black `emission` emits that constant radiance from its front side
//! (the triangle winding's side, a sphere's outside, a rect's +z side), or from both sides with
//! `two_sided_emission: true`. Points are sampled uniformly by area over the shape's primitives, and
//! emitted directions by the cosine about the emitting side's normal.
//!
//! Parameters: an area light has no description of its own; they are fields of the shape
//! ([`ShapeDesc`](crate::scene::desc::ShapeDesc)): `emission` (RGB radiance, >= 0, default black: no
//! light; for a `Mesh` without `material`, default the MTL's `Ke`) and `two_sided_emission` (default
//! `false`).
//!
//! ```ron shapes
//! Rect(transform: [Translate((0, 1.98, 0)), RotateX(90), Scale((0.5, 0.5, 1))], material: "white",
//!      emission: (17, 12, 4)),
//! Sphere(center: (0, 1, 0), radius: 0.1, material: "white", emission: (5, 5, 5), two_sided_emission: true),
//! ```

use super::LightSample;
use crate::color::{luminance, Rgb};
use crate::geometry::{Geometry, Primitive};
use crate::measure::{PdfArea, PdfSolidAngle};
use crate::sampling::{warp, Distribution1d};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// An emissive shape.
#[derive(Clone, Debug)]
pub struct AreaLight {
    /// Shape index.
    pub shape: u32,
    /// Emitted radiance.
    pub emission: Rgb,
    /// Whether the back side emits too.
    pub two_sided: bool,
    /// The shape's primitives (indices into the geometry).
    pub prims: Vec<u32>,
    /// Primitive choice in proportion to area.
    pub prim_dist: Distribution1d,
    /// Total area.
    pub area: f32,
    /// Unit geometric normal of each triangle of `prims` (zero for spheres), computed once here
    /// rather than for every sampled point.
    normals: Vec<Vec3>,
}

impl AreaLight {
    /// Builds the light over `prims` of `geometry`.
    pub fn new(shape: u32, emission: Rgb, two_sided: bool, prims: Vec<u32>, geometry: &Geometry) -> Self {
        let areas: Vec<f32> = prims.iter().map(|&i| geometry.primitives()[i as usize].area()).collect();
        let area = areas.iter().map(|&a| a as f64).sum::<f64>() as f32;
        let normals = prims
            .iter()
            .map(|&i| match &geometry.primitives()[i as usize] {
                Primitive::Triangle(t) => t.geometric_normal(),
                Primitive::Sphere(_) => Vec3::ZERO,
            })
            .collect();
        Self { shape, emission, two_sided, prims, prim_dist: Distribution1d::new(&areas), area, normals }
    }

    /// Radiance leaving the light at a point with geometric normal `n` in direction `w`.
    #[inline]
    pub fn le(&self, n: Vec3, w: Vec3) -> Rgb {
        if self.two_sided || n.dot(w) > 0.0 {
            self.emission
        } else {
            Rgb::ZERO
        }
    }

    /// Luminance of the emitted power: pi · area · L, doubled when both sides emit.
    pub fn power(&self, _geometry: &Geometry) -> f32 {
        let sides = if self.two_sided { 2.0 } else { 1.0 };
        sides * PI * self.area * luminance(self.emission)
    }

    /// Density (per unit area) of the point sampler.
    pub fn pdf_area(&self) -> PdfArea {
        PdfArea(if self.area > 0.0 { 1.0 / self.area } else { 0.0 })
    }

    /// A point uniformly distributed by area: (position, error bound, normal).
    pub fn sample_point(&self, geometry: &Geometry, uc: f32, u: Vec2) -> Option<(Vec3, Vec3, Vec3)> {
        let (k, _, _) = self.prim_dist.sample(uc)?;
        match geometry.primitives()[self.prims[k] as usize] {
            Primitive::Triangle(t) => {
                let b = warp::sample_uniform_triangle(u);
                let b0 = 1.0 - b.x - b.y;
                let [p0, p1, p2] = *t.positions();
                let p = b0 * p0 + b.x * p1 + b.y * p2;
                let err = crate::geometry::gamma(6) * ((b0 * p0).abs() + (b.x * p1).abs() + (b.y * p2).abs());
                Some((p, err, self.normals[k]))
            }
            Primitive::Sphere(s) => {
                let n = warp::sample_uniform_sphere(u);
                let local = n * s.radius;
                let p = s.center + local;
                let err =
                    crate::geometry::gamma(5) * local.abs() + crate::geometry::gamma(2) * (s.center.abs() + p.abs());
                Some((p, err, n))
            }
        }
    }

    /// Samples a point on the light as seen from `p_ref`.
    pub fn sample_li(&self, geometry: &Geometry, p_ref: Vec3, uc: f32, u: Vec2) -> Option<LightSample> {
        let (p, p_error, n) = self.sample_point(geometry, uc, u)?;
        let d = p - p_ref;
        let dist2 = d.length_squared();
        if !(dist2 > 0.0) || !dist2.is_finite() {
            return None;
        }
        let wi = d / dist2.sqrt();
        let li = self.le(n, -wi);
        let pdf = self.pdf_area().to_solid_angle(dist2, n.dot(wi));
        if pdf.0 <= 0.0 || !pdf.0.is_finite() {
            return None;
        }
        Some(LightSample { p, p_error, n, li, wi, pdf, delta: false })
    }

    /// An emitted ray: a point uniform by area and a cosine-weighted direction about the front normal
    /// (or, for two-sided emitters, about a side chosen with probability one half, reusing `uc`).
    pub fn sample_le(&self, geometry: &Geometry, uc: f32, u_pos: Vec2, u_dir: Vec2) -> Option<super::EmissionSample> {
        let (p, p_error, n) = self.sample_point(geometry, uc, u_pos)?;
        let local = warp::sample_cosine_hemisphere(u_dir);
        let mut pdf_dir = warp::pdf_cosine_hemisphere(local);
        let mut side_n = n;
        if self.two_sided {
            pdf_dir *= 0.5;
            // The primitive choice used uc's high part; its remapped value decides the side.
            let (_, _, rest) = self.prim_dist.sample(uc)?;
            if rest >= 0.5 {
                side_n = -n;
            }
        }
        let dir = crate::geometry::Frame::from_normal(side_n).to_world(local);
        if pdf_dir <= 0.0 {
            return None;
        }
        Some(super::EmissionSample {
            p,
            p_error,
            n,
            dir,
            le: self.le(n, dir),
            pdf_pos: self.pdf_emission_position(),
            pdf_dir: PdfSolidAngle(pdf_dir),
        })
    }

    /// Density per unit area of the emitted ray's origin under [`AreaLight::sample_le`].
    pub fn pdf_emission_position(&self) -> PdfArea {
        self.pdf_area()
    }

    /// Density per solid angle of [`AreaLight::sample_le`] choosing direction `dir` at a point with
    /// normal `n`.
    pub fn pdf_emission_direction(&self, n: Vec3, dir: Vec3) -> PdfSolidAngle {
        let c = n.dot(dir);
        let p = if self.two_sided { 0.5 * c.abs() / PI } else { c.max(0.0) / PI };
        PdfSolidAngle(p)
    }

    /// Density per solid angle, at `p_ref`, of having sampled the light point `p` with normal `n`.
    pub fn pdf_li(&self, p_ref: Vec3, p: Vec3, n: Vec3) -> PdfSolidAngle {
        let d = p - p_ref;
        let dist2 = d.length_squared();
        if !(dist2 > 0.0) {
            return PdfSolidAngle(0.0);
        }
        self.pdf_area().to_solid_angle(dist2, n.dot(d / dist2.sqrt()))
    }
}
