//! HDR environment map: radiance arriving from infinity, read from a latitude-longitude EXR.
//!
//! Parameters ([`EnvironmentDesc`]): `file` (required; an RGB EXR, relative to the scene file's folder
//! and kept inside it like meshes), `scale` (multiplies every texel, >= 0, default 1), and either
//! `rotation` (transform steps that must compose to a pure rotation, default none) or `to_world` (a
//! row-major 4x4 whose upper 3x3 is a rotation; its translation is ignored, the map being at
//! infinity). The scene's world transform rotates the map with the scene. The map must fit the
//! image budget ([`crate::textures::MAX_TEXELS`], checked from its header before it is decoded).
//!
//! Mapping: in the map's own frame, texel column x covers phi = atan2(z, x) in [2 pi x / W, 2 pi
//! (x + 1) / W) and row y covers theta (the angle from +y) in [pi y / H, pi (y + 1) / H): the top row
//! is straight up (+y), column 0 starts at +x and phi grows towards +z. Radiance is bilinear between
//! texel centres, times `scale`: at x = u W - 1/2, y = v H - 1/2 it blends the four texels around
//! (x, y), columns wrapping around in phi and rows clamped at the poles, so a texel's centre has its
//! own value.
//!
//! Sampling: a texel by [`Distribution2d`], uniform inside it in (u, v), with weight the largest
//! luminance among the 3 x 3 texels around it (every texel the lookup blends inside it) times
//! sin(theta) at the row's centre: piecewise constant like the texels, and positive wherever the
//! bilinear radiance is (a map black everywhere emits nothing and is never sampled). Every density
//! returned, to next-event estimation, MIS, BDPT and the chains, is this sampling density, p(u, v) /
//! (2 pi² sin theta) per solid angle, and the radiance with a sample is the bilinear lookup there.
//! Emitted rays start on the disk of [`super::infinite`]. Power: pi R² times the integral of the
//! bilinear map's luminance over the sphere, exact.
//!
//! ```ron lights
//! Environment(file: "sky.exr", scale: 1.5, rotation: [RotateY(90)]),
//! ```

use super::infinite::{direction_to_uv, uv_to_direction, SceneSphere};
use super::{EmissionSample, LightBuild, LightSample};
use crate::color::{luminance, Rgb};
use crate::measure::{PdfArea, PdfSolidAngle};
use crate::sampling::Distribution2d;
use crate::scene::check::{Check, Checked};
use crate::scene::desc::{Rows4, Step};
use crate::scene::transform;
use glam::{DMat3, Mat3, Vec2, Vec3};
use serde::Deserialize;
use std::f32::consts::PI;

/// An environment map.
#[derive(Clone, Debug)]
pub struct EnvironmentLight {
    /// Texels (radiance, scale applied), row-major, row 0 straight up.
    texels: Vec<Rgb>,
    width: usize,
    height: usize,
    /// Map frame to world.
    to_world: Mat3,
    /// World to map frame.
    to_local: Mat3,
    /// Texel choice.
    dist: Distribution2d,
    /// Integral of luminance over the sphere of directions.
    luminance_integral: f32,
    /// The sphere emitted rays cross.
    pub sphere: SceneSphere,
}

impl EnvironmentLight {
    /// A map of `width` x `height` radiance texels (row 0 straight up) rotated into the world by
    /// `to_world` (a rotation).
    pub fn new(texels: Vec<Rgb>, width: usize, height: usize, to_world: Mat3) -> Self {
        assert_eq!(texels.len(), width * height);
        let lum: Vec<f32> = texels.iter().map(|&t| luminance(t).max(0.0)).collect();
        let mut weights = Vec::with_capacity(texels.len());
        let mut integral = 0.0f64;
        for y in 0..height {
            let sin_c = (PI * (y as f32 + 0.5) / height as f32).sin();
            let row_weight = 2.0 * std::f64::consts::PI / width as f64 * row_solid_angle(y, height);
            for x in 0..width {
                weights.push(footprint_max(&lum, width, height, x, y) * sin_c);
                integral += lum[y * width + x] as f64 * row_weight;
            }
        }
        Self {
            dist: Distribution2d::new(&weights, width, height),
            texels,
            width,
            height,
            to_world,
            to_local: to_world.transpose(),
            luminance_integral: integral as f32,
            sphere: SceneSphere::default(),
        }
    }

    /// The bilinear radiance at map coordinates `uv` (columns wrap, rows clamp).
    fn texel(&self, uv: Vec2) -> Rgb {
        let (w, h) = (self.width as i64, self.height as i64);
        let uv = if uv.is_finite() { uv.clamp(Vec2::ZERO, Vec2::ONE) } else { Vec2::ZERO };
        let x = uv.x as f64 * w as f64 - 0.5;
        let y = uv.y as f64 * h as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let at = |i: i64, j: i64| self.texels[(j.clamp(0, h - 1) * w + i.rem_euclid(w)) as usize];
        // As lerps, so that equal texels blend to exactly their value.
        let lerp = |a: Rgb, b: Rgb, t: f32| a + (b - a) * t;
        lerp(lerp(at(x0, y0), at(x0 + 1, y0), fx), lerp(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx), fy)
    }

    /// Radiance arriving from unit world direction `wi`.
    pub fn radiance(&self, wi: Vec3) -> Rgb {
        self.texel(direction_to_uv(self.to_local * wi))
    }

    /// Density per solid angle of [`EnvironmentLight::sample_direction`] giving `wi`.
    pub fn pdf_direction(&self, wi: Vec3) -> PdfSolidAngle {
        let local = self.to_local * wi;
        // From x and z rather than 1 - y², which loses precision near the poles.
        let sin_theta = (local.x * local.x + local.z * local.z).sqrt();
        if !(sin_theta > 0.0) {
            return PdfSolidAngle(0.0);
        }
        PdfSolidAngle(self.dist.pdf(direction_to_uv(local)) / (2.0 * PI * PI * sin_theta))
    }

    /// A direction towards the map from two uniform numbers: (wi, radiance, density per solid angle).
    pub fn sample_direction(&self, u: Vec2) -> Option<(Vec3, Rgb, PdfSolidAngle)> {
        let (uv, p) = self.dist.sample(u)?;
        let (local, sin_theta) = uv_to_direction(uv);
        if !(sin_theta > 0.0) || !(p > 0.0) {
            return None;
        }
        let wi = (self.to_world * local).normalize();
        Some((wi, self.texel(uv), PdfSolidAngle(p / (2.0 * PI * PI * sin_theta))))
    }

    /// The uniform numbers [`EnvironmentLight::sample_direction`] maps to `wi`.
    pub fn invert_direction(&self, wi: Vec3) -> Vec2 {
        self.dist.inverse(direction_to_uv(self.to_local * wi))
    }

    /// Light arriving at `p_ref` from a sampled direction.
    pub fn sample_li(&self, p_ref: Vec3, u: Vec2) -> Option<LightSample> {
        let (wi, li, pdf) = self.sample_direction(u)?;
        let p = self.sphere.far_point(p_ref, wi);
        Some(LightSample { p, p_error: Vec3::ZERO, n: -wi, li, wi, pdf, delta: false })
    }

    /// An emitted ray: a direction from the map, an origin on the scene's disk.
    pub fn sample_le(&self, u_pos: Vec2, u_dir: Vec2) -> Option<EmissionSample> {
        let (wi, le, pdf_dir) = self.sample_direction(u_dir)?;
        let dir = -wi;
        let p = self.sphere.disk_point(dir, u_pos);
        Some(EmissionSample { p, p_error: Vec3::ZERO, n: dir, dir, le, pdf_pos: self.sphere.pdf_disk(), pdf_dir })
    }

    /// Density of an emitted ray's origin: uniform on the disk.
    pub fn pdf_emission_position(&self) -> PdfArea {
        self.sphere.pdf_disk()
    }

    /// Luminance of the power crossing the scene's disk: pi R² times the integral of luminance.
    pub fn power(&self) -> f32 {
        self.sphere.disk_area() * self.luminance_integral
    }
}

/// The integral over theta of row `y`'s bilinear weight times sin(theta): the hat from the previous
/// row's centre to the next one's (constant from the centre to a pole in the first and last rows).
/// Times 2 pi / W per texel (the columns' blend integrates exactly over phi), it makes the integral of
/// the bilinear map.
fn row_solid_angle(y: usize, height: usize) -> f64 {
    use std::f64::consts::PI;
    let centre = |j: usize| PI * (j as f64 + 0.5) / height as f64;
    // The integral of (theta - a) / (b - a) sin(theta) over [a, b]: the rising half of a hat.
    let rising = |a: f64, b: f64| (-(b - a) * b.cos() + b.sin() - a.sin()) / (b - a);
    let c = centre(y);
    let left = if y == 0 { 1.0 - c.cos() } else { rising(centre(y - 1), c) };
    let right = if y + 1 == height {
        c.cos() + 1.0
    } else {
        let b = centre(y + 1);
        (c.cos() - b.cos()) - rising(c, b)
    };
    left + right
}

/// The largest of `lum` over the 3 x 3 texels around texel (x, y) (columns wrapping, rows clamped):
/// every texel the bilinear lookup blends at a point of texel (x, y).
fn footprint_max(lum: &[f32], width: usize, height: usize, x: usize, y: usize) -> f32 {
    let mut m = 0.0f32;
    for j in y.saturating_sub(1)..(y + 2).min(height) {
        for i in [x + width - 1, x, x + 1] {
            m = m.max(lum[j * width + i % width]);
        }
    }
    m
}

/// The scene format's `Environment(file: "sky.exr", scale: 1, rotation: [...])`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Environment", deny_unknown_fields)]
pub struct EnvironmentDesc {
    /// Latitude-longitude RGB EXR, relative to the scene file's folder. Required.
    pub file: String,
    /// Multiplies every texel, >= 0. Default 1.
    #[serde(default = "EnvironmentDesc::default_scale")]
    pub scale: f64,
    /// Steps composing to a rotation of the map. Default: none.
    #[serde(default)]
    pub rotation: Vec<Step>,
    /// Map-to-world matrix, row-major, instead of `rotation`; its linear part must be a rotation.
    pub to_world: Option<Rows4>,
}

impl EnvironmentDesc {
    fn default_scale() -> f64 {
        1.0
    }

    /// The map's rotation as written (steps or matrix).
    fn rotation_matrix(&self) -> DMat3 {
        match &self.to_world {
            Some(rows) => transform::linear(&transform::from_rows(rows)),
            None => transform::linear(&transform::compose(&self.rotation)),
        }
    }

    /// Checks the fields of the light named by `field` (the file is read when the scene is built).
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        if self.file.is_empty() {
            return c.err(&format!("{field}.file"), "must name an EXR file, got \"\"".into());
        }
        let sf = format!("{field}.scale");
        c.num(&sf, self.scale)?;
        if self.scale < 0.0 {
            return c.err(&sf, format!("must be >= 0, got {:?}", self.scale));
        }
        if self.to_world.is_some() && !self.rotation.is_empty() {
            return c.err(&format!("{field}.to_world"), "and rotation: give one or the other".into());
        }
        let which = if self.to_world.is_some() { "to_world" } else { "rotation" };
        let m = self.rotation_matrix();
        let ortho = (m.transpose() * m - DMat3::IDENTITY).to_cols_array().iter().all(|x| x.abs() < 1e-6);
        if !(ortho && (m.determinant() - 1.0).abs() < 1e-6) {
            return c.err(&format!("{field}.{which}"), "must be a rotation (no scale, shear or mirror)".into());
        }
        Ok(())
    }

    /// Reads the map and builds the light under `at`'s world transform.
    pub fn build(&self, at: &LightBuild) -> Result<EnvironmentLight, crate::scene::SceneError> {
        let path = at.file_path(&self.file, "file")?;
        let invalid = |m: String| crate::scene::SceneError::invalid(at.file, format!("{}.file", at.field), m);
        let (w, h, px) = crate::textures::read_exr_image(&path)
            .map_err(|e| invalid(format!("cannot read environment map {}: {e}", path.display())))?;
        if let Some(i) = px.iter().position(|p| !(p.is_finite() && p.min_element() >= 0.0)) {
            let (x, y) = (i % w, i / w);
            let m = format!("environment map {} has a negative or non-finite texel at ({x}, {y})", path.display());
            return Err(invalid(m));
        }
        let s = self.scale as f32;
        let texels = px.into_iter().map(|p| p * s).collect();
        let world = orthonormal(transform::linear(&at.world.m) * self.rotation_matrix());
        Ok(EnvironmentLight::new(texels, w, h, world.as_mat3()))
    }
}

/// The rotation nearest in spirit to `m` (Gram-Schmidt on its columns): the world transform's
/// rotation, its scale removed (radiance at infinity does not change with units).
fn orthonormal(m: DMat3) -> DMat3 {
    let x = m.x_axis.normalize();
    let y = (m.y_axis - x * x.dot(m.y_axis)).normalize();
    let z = x.cross(y);
    let z = if z.dot(m.z_axis) < 0.0 { -z } else { z };
    DMat3::from_cols(x, y, z)
}
