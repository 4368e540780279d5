//! Spot light: a point light restricted to a cone, with a smooth falloff at its edge.
//!
//! Parameters: `position`, `direction` (the cone axis; the light points from position along it),
//! `cone_angle` (half-angle in degrees where the light ends, default 30), `falloff_start` (half-angle in
//! degrees where the falloff begins, default 25), `intensity` (RGB W/sr on the axis). Between the two
//! angles the intensity follows a smoothstep in the cosine.
//!
//! ```ron
//! Spot(position: (0, 1.9, 0), direction: (0, -1, 0), cone_angle: 20, falloff_start: 15,
//!      intensity: (50, 50, 50)),
//! ```

use super::point::delta_sample;
use super::LightSample;
use crate::color::{luminance, Rgb};
use glam::Vec3;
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
            pdf_pos: crate::measure::PdfArea(1.0),
            pdf_dir: crate::measure::PdfSolidAngle(crate::sampling::warp::pdf_uniform_cone(local, self.cos_end)),
        })
    }

    /// The light as seen from `p_ref`.
    pub fn sample_li(&self, p_ref: Vec3) -> Option<LightSample> {
        let s = delta_sample(self.position, p_ref, |w| self.intensity_towards(w))?;
        (s.li != Rgb::ZERO).then_some(s)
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
