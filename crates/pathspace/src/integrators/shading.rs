//! A surface point ready to scatter: the material in its shading frame, with the guards that keep
//! shading normals from leaking light.
//!
//! A direction counts only when the shading normal and the geometric normal agree on which side of the
//! surface it lies; otherwise the light would pass through the surface (or appear from behind it), so
//! its contribution is zero.
//!
//! [`ShadingPoint`] owns its hit and material; [`Scatter`] is the same evaluation over a frame and a
//! material borrowed from wherever they were looked up once (a subpath's vertex), so that evaluating
//! a direction copies and looks up nothing.

use crate::color::Rgb;
use crate::geometry::{Frame, SurfaceHit};
use crate::materials::{BsdfSample, Material, TransportMode};
use crate::measure::PdfSolidAngle;
use glam::{Vec2, Vec3};

/// A hit with its material (textures already looked up) and outgoing direction.
#[derive(Clone, Copy, Debug)]
pub struct ShadingPoint {
    /// The surface hit.
    pub hit: SurfaceHit,
    /// Shading frame (z = shading normal).
    pub frame: Frame,
    /// Outgoing direction, world space, unit.
    pub wo: Vec3,
    /// Outgoing direction in the shading frame.
    pub wo_local: Vec3,
    /// The material at the hit.
    pub material: Material,
    /// Which quantity the path carries.
    pub mode: TransportMode,
}

/// Scattering at a surface point with its frame and material borrowed: the evaluation behind
/// [`ShadingPoint`].
#[derive(Clone, Copy, Debug)]
pub struct Scatter<'a> {
    /// Geometric normal.
    pub ng: Vec3,
    /// Shading frame (z = shading normal).
    pub frame: &'a Frame,
    /// The material at the point (textures already looked up).
    pub material: &'a Material,
    /// Outgoing direction, world space, unit.
    pub wo: Vec3,
    /// Outgoing direction in the shading frame.
    pub wo_local: Vec3,
    /// Which quantity the path carries.
    pub mode: TransportMode,
}

#[inline]
fn sides_agree(w: Vec3, ng: Vec3, w_local: Vec3) -> bool {
    let g = w.dot(ng);
    g * w_local.z > 0.0
}

impl ShadingPoint {
    /// Prepares to scatter at `hit`, with `wo` pointing away from the surface.
    pub fn new(hit: SurfaceHit, wo: Vec3, material: Material, mode: TransportMode) -> Self {
        let frame = Frame::from_normal(hit.ns);
        Self { hit, frame, wo, wo_local: frame.to_local(wo), material, mode }
    }

    /// The evaluation over this point's frame and material.
    #[inline]
    pub fn scatter(&self) -> Scatter<'_> {
        Scatter {
            ng: self.hit.ng,
            frame: &self.frame,
            material: &self.material,
            wo: self.wo,
            wo_local: self.wo_local,
            mode: self.mode,
        }
    }

    /// True when `wo` lies on a consistent side of the surface.
    pub fn valid(&self) -> bool {
        self.scatter().valid()
    }

    /// f(wo, wi) · |cos(wi, ns)| and the density of sampling `wi` ([`Scatter::eval`]).
    #[inline]
    pub fn eval(&self, wi: Vec3) -> (Rgb, PdfSolidAngle) {
        self.scatter().eval(wi)
    }

    /// Density of sampling `wo` had the walk arrived from `wi` instead ([`Scatter::pdf_reverse`]).
    #[inline]
    pub fn pdf_reverse(&self, wi: Vec3) -> PdfSolidAngle {
        self.scatter().pdf_reverse(wi)
    }

    /// Samples an incident direction ([`Scatter::sample`]).
    #[inline]
    pub fn sample(&self, uc: f32, u: Vec2) -> Option<(Vec3, BsdfSample)> {
        self.scatter().sample(uc, u)
    }
}

impl<'a> Scatter<'a> {
    /// Scattering with geometric normal `ng`, shading frame `frame` and `material`, with `wo`
    /// pointing away from the surface.
    #[inline]
    pub fn new(ng: Vec3, frame: &'a Frame, material: &'a Material, wo: Vec3, mode: TransportMode) -> Self {
        Self { ng, frame, material, wo, wo_local: frame.to_local(wo), mode }
    }

    /// True when `wo` lies on a consistent side of the surface.
    #[inline]
    pub fn valid(&self) -> bool {
        sides_agree(self.wo, self.ng, self.wo_local)
    }

    /// f(wo, wi) · |cos(wi, ns)| and the density of sampling `wi`, for a world direction `wi`. On paths
    /// that carry importance the value includes the adjoint correction for shading normals.
    #[inline]
    pub fn eval(&self, wi: Vec3) -> (Rgb, PdfSolidAngle) {
        let wi_local = self.frame.to_local(wi);
        if !self.valid() || !sides_agree(wi, self.ng, wi_local) {
            return (Rgb::ZERO, PdfSolidAngle(0.0));
        }
        let f = self.material.eval(self.wo_local, wi_local, self.mode)
            * wi_local.z.abs()
            * self.shading_correction(wi, wi_local);
        (f, self.material.pdf(self.wo_local, wi_local, self.mode))
    }

    /// f(wo, wi) · |cos(wi, ns)| alone (the first half of [`Self::eval`], the same value bit for bit),
    /// for connections that read the density elsewhere.
    #[inline]
    pub fn f(&self, wi: Vec3) -> Rgb {
        let wi_local = self.frame.to_local(wi);
        self.f_local(wi, wi_local)
    }

    /// [`Self::f`] with `wi_local`, `wi` in the shading frame, already known.
    #[inline]
    pub fn f_local(&self, wi: Vec3, wi_local: Vec3) -> Rgb {
        if !self.valid() || !sides_agree(wi, self.ng, wi_local) {
            return Rgb::ZERO;
        }
        self.material.eval(self.wo_local, wi_local, self.mode)
            * wi_local.z.abs()
            * self.shading_correction(wi, wi_local)
    }

    /// The density of sampling `wi` alone (the second half of [`Self::eval`]).
    #[inline]
    pub fn pdf(&self, wi: Vec3) -> PdfSolidAngle {
        let wi_local = self.frame.to_local(wi);
        if !self.valid() || !sides_agree(wi, self.ng, wi_local) {
            return PdfSolidAngle(0.0);
        }
        self.material.pdf(self.wo_local, wi_local, self.mode)
    }

    /// Density of sampling `wo` had the walk arrived from `wi` instead (the reverse density).
    #[inline]
    pub fn pdf_reverse(&self, wi: Vec3) -> PdfSolidAngle {
        let wi_local = self.frame.to_local(wi);
        if !self.valid() || !sides_agree(wi, self.ng, wi_local) {
            return PdfSolidAngle(0.0);
        }
        self.material.pdf(wi_local, self.wo_local, self.mode)
    }

    /// Veach's correction that keeps shading normals from breaking the symmetry of light transport
    /// when importance is carried: |wo·ns| |wi·ng| / (|wo·ng| |wi·ns|); 1 for radiance.
    #[inline]
    fn shading_correction(&self, wi: Vec3, wi_local: Vec3) -> f32 {
        if self.mode == TransportMode::Radiance {
            return 1.0;
        }
        let num = self.wo_local.z.abs() * wi.dot(self.ng).abs();
        let den = self.wo.dot(self.ng).abs() * wi_local.z.abs();
        if den > 0.0 {
            num / den
        } else {
            0.0
        }
    }

    /// Samples an incident direction: (world direction, the sample record). The weight f |cos| / pdf is
    /// the sample's throughput. None when the material absorbs or the direction is inconsistent.
    #[inline]
    pub fn sample(&self, uc: f32, u: Vec2) -> Option<(Vec3, BsdfSample)> {
        if !self.valid() {
            return None;
        }
        let s = self.material.sample(self.wo_local, uc, u, self.mode)?;
        if !(s.pdf.0 > 0.0) {
            return None;
        }
        let wi = self.frame.to_world(s.wi);
        if !sides_agree(wi, self.ng, s.wi) {
            return None;
        }
        let mut s = s;
        s.f *= self.shading_correction(wi, s.wi);
        Some((wi, s))
    }
}
