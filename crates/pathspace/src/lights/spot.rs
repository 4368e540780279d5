//! Spot light: a point light restricted to a cone, with a smooth falloff at its edge.
//!
//! Parameters ([`SpotDesc`]): `position` (required); the cone axis, from `direction` (the light points
//! from position along it, default `(0, -1, 0)`) or from `look_at` (a point on the axis), not both;
//! `cone_angle` (half-angle in degrees where the light ends, in (0, 180], default 30); `falloff_start`
//! (half-angle in degrees where the falloff begins, in [0, cone_angle], default 25, or `cone_angle`
//! when that is smaller); `intensity` (RGB W/sr on the axis, >= 0, required). Between the two angles
//! the intensity follows a smoothstep in the cosine. Emitted rays are uniform in the cone.
//!
//! ```ron lights
//! Spot(position: (0, 1.9, 0), direction: (0, -1, 0), cone_angle: 20, falloff_start: 15,
//!      intensity: (50, 50, 50)),
//! Spot(position: (2, 3, 2), look_at: (0, 0, 0), intensity: (30, 30, 30)),
//! ```

use super::point::delta_sample;
use super::LightSample;
use crate::color::{luminance, Rgb};
use crate::measure::{PdfArea, PdfSolidAngle};
use crate::scene::check::{Check, Checked};
use crate::scene::desc::{rgb, V3};
use crate::scene::transform::Xf;
use glam::{DVec3, Vec3};
use serde::Deserialize;
use std::f32::consts::PI;

/// Spot light.
#[derive(Clone, Copy, Debug)]
pub struct SpotLight {
    /// Position.
    pub position: Vec3,
    /// Unit cone axis.
    pub direction: Vec3,
    /// Cosine of the angle where the light ends.
    pub cos_end: f32,
    /// Cosine of the angle where the falloff starts (>= cos_end).
    pub cos_start: f32,
    /// Intensity on the axis.
    pub intensity: Rgb,
}

impl SpotLight {
    /// Intensity leaving in unit direction `w`.
    pub fn intensity_towards(&self, w: Vec3) -> Rgb {
        self.intensity * self.falloff(w.dot(self.direction))
    }

    fn falloff(&self, cos: f32) -> f32 {
        if cos >= self.cos_start {
            1.0
        } else if cos <= self.cos_end {
            0.0
        } else {
            let x = (cos - self.cos_end) / (self.cos_start - self.cos_end);
            x * x * (3.0 - 2.0 * x)
        }
    }

    /// Luminance of the emitted power: I times the solid angle of the cone, with the falloff region
    /// counted at half weight (exact for the smoothstep in the cosine).
    pub fn power(&self) -> f32 {
        luminance(self.intensity) * 2.0 * PI * (1.0 - 0.5 * (self.cos_start + self.cos_end))
    }

    /// An emitted ray, uniform in the cone where the light is non-zero.
    pub fn sample_le(&self, u_dir: glam::Vec2) -> Option<super::EmissionSample> {
        let local = crate::sampling::warp::sample_uniform_cone(u_dir, self.cos_end);
        let dir = crate::geometry::Frame::from_normal(self.direction).to_world(local);
        Some(super::EmissionSample {
            p: self.position,
            p_error: Vec3::ZERO,
            n: dir,
            dir,
            le: self.intensity_towards(dir),
            pdf_pos: self.pdf_emission_position(),
            pdf_dir: PdfSolidAngle(crate::sampling::warp::pdf_uniform_cone(local, self.cos_end)),
        })
    }

    /// Density of the emitted ray's origin: 1, the position being a delta.
    pub fn pdf_emission_position(&self) -> PdfArea {
        PdfArea(1.0)
    }

    /// Density per solid angle of [`SpotLight::sample_le`] choosing the unit direction `dir`: uniform in
    /// the cone, zero outside it.
    pub fn pdf_emission_direction(&self, dir: Vec3) -> PdfSolidAngle {
        let local = crate::geometry::Frame::from_normal(self.direction).to_local(dir);
        PdfSolidAngle(crate::sampling::warp::pdf_uniform_cone(local, self.cos_end))
    }

    /// The light as seen from `p_ref`.
    pub fn sample_li(&self, p_ref: Vec3) -> Option<LightSample> {
        let s = delta_sample(self.position, p_ref, |w| self.intensity_towards(w))?;
        (s.li != Rgb::ZERO).then_some(s)
    }
}

fn default_cone_angle() -> f64 {
    SpotDesc::DEFAULT_CONE_ANGLE
}

/// The scene format's `Spot(position, direction | look_at, cone_angle, falloff_start, intensity)`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Spot", deny_unknown_fields)]
pub struct SpotDesc {
    /// Position. Required.
    pub position: V3,
    /// Cone axis. Default (0, -1, 0) unless `look_at` is given; not both.
    pub direction: Option<V3>,
    /// Point on the cone axis, instead of `direction`.
    pub look_at: Option<V3>,
    /// Half-angle in degrees where the light ends, in (0, 180]. Default [`SpotDesc::DEFAULT_CONE_ANGLE`].
    #[serde(default = "default_cone_angle")]
    pub cone_angle: f64,
    /// Half-angle in degrees where the falloff begins, in [0, cone_angle]. Default
    /// [`SpotDesc::DEFAULT_FALLOFF_START`] (or cone_angle when that is smaller).
    pub falloff_start: Option<f64>,
    /// Intensity on the axis (RGB, W/sr), >= 0. Required.
    pub intensity: V3,
}

impl SpotDesc {
    /// Default [`SpotDesc::cone_angle`], degrees.
    pub const DEFAULT_CONE_ANGLE: f64 = 30.0;
    /// Default [`SpotDesc::falloff_start`], degrees (or the cone angle when that is smaller).
    pub const DEFAULT_FALLOFF_START: f64 = 25.0;

    /// Checks the fields of the light named by `field`.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        let (position, cone_angle) = (self.position, self.cone_angle);
        c.v3(&format!("{field}.position"), position)?;
        c.emission(&format!("{field}.intensity"), self.intensity)?;
        let axis = match (self.direction, self.look_at) {
            (Some(_), Some(_)) => {
                return c.err(&format!("{field}.look_at"), "replaces direction: give one or the other".into())
            }
            (Some(d), None) => {
                c.v3(&format!("{field}.direction"), d)?;
                DVec3::from(d)
            }
            (None, Some(t)) => {
                c.v3(&format!("{field}.look_at"), t)?;
                DVec3::from(t) - DVec3::from(position)
            }
            (None, None) => DVec3::NEG_Y,
        };
        if axis.length_squared() == 0.0 {
            return c.err(&format!("{field}.direction"), "must not be zero (or look_at equals position)".into());
        }
        let cf = format!("{field}.cone_angle");
        c.num(&cf, cone_angle)?;
        if !(cone_angle > 0.0 && cone_angle <= 180.0) {
            return c.err(&cf, format!("must be in (0, 180] degrees, got {cone_angle:?}"));
        }
        if let Some(f) = self.falloff_start {
            let ff = format!("{field}.falloff_start");
            c.num(&ff, f)?;
            if !(f >= 0.0 && f <= cone_angle) {
                return c.err(&ff, format!("must be in [0, cone_angle = {cone_angle:?}] degrees, got {f:?}"));
            }
        }
        Ok(())
    }

    /// The light under the world transform `world`, its intensity multiplied by `s2` (the square of
    /// the world's scale, so irradiance is unchanged).
    pub fn build(&self, world: &Xf, s2: f32) -> SpotLight {
        let p = DVec3::from(self.position);
        let axis = match (self.direction, self.look_at) {
            (_, Some(t)) => world.point(t.into()) - world.point(p),
            (Some(dir), None) => world.vector(dir.into()),
            (None, None) => world.vector(DVec3::NEG_Y),
        };
        let start = self.falloff_start.unwrap_or(Self::DEFAULT_FALLOFF_START.min(self.cone_angle));
        SpotLight {
            position: world.point(p).as_vec3(),
            direction: axis.normalize().as_vec3(),
            cos_end: self.cone_angle.to_radians().cos() as f32,
            cos_start: start.to_radians().cos() as f32,
            intensity: rgb(self.intensity) * s2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::{warp, IndependentSampler, Sampler};

    /// The closed-form power equals the intensity integrated over the sphere of directions
    /// (Monte Carlo with uniform directions; 5 standard errors).
    #[test]
    fn power_is_the_integral_of_intensity() {
        let spot = SpotLight {
            position: Vec3::ZERO,
            direction: Vec3::Z,
            cos_end: 30f32.to_radians().cos(),
            cos_start: 20f32.to_radians().cos(),
            intensity: Rgb::splat(2.0),
        };
        let mut s = IndependentSampler::new(4);
        let n = 400_000;
        let (mut sum, mut sum2) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let w = warp::sample_uniform_sphere(s.next_2d());
            let v = (luminance(spot.intensity_towards(w)) / warp::pdf_uniform_sphere()) as f64;
            sum += v;
            sum2 += v * v;
        }
        let mean = sum / n as f64;
        let se = ((sum2 / n as f64 - mean * mean) / n as f64).sqrt();
        assert!((mean - spot.power() as f64).abs() < 5.0 * se, "{mean} vs {}", spot.power());
        assert_eq!(spot.intensity_towards(-Vec3::Z), Rgb::ZERO);
        assert_eq!(spot.intensity_towards(Vec3::Z), Rgb::splat(2.0));
    }
}
