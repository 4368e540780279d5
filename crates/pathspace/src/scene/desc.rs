//! The RON scene format as serde types: what a scene file may say, with every default.
//!
//! The file format is documented field by field in `scenes/README.md`. Every struct denies unknown
//! fields, so a typo is an error with its line and column rather than a silently ignored setting.
//! Numbers are read as f64 and checked (finite, in range) by `validate` before anything is built.

use super::check::{Check, Checked};
use super::normals::NormalsDesc;
use super::variants::described_enum;
pub use super::fov_axis::FovAxis;
use super::RenderSettings;
use crate::color::Rgb;
use crate::lights::{ConstantDesc, DirectionalDesc, EnvironmentDesc, Light, LightBuild, PointDesc, SpotDesc};
use crate::materials::{
    DiffuseDesc, GlassDesc, Material, MetalDesc, MirrorDesc, PlasticDesc, RoughConductorDesc, RoughGlassDesc,
    RoughMetalDesc, RoughPlasticDesc,
};
use crate::textures::{TextureDesc, TextureSlot};
use serde::de::DeserializeOwned;
use serde::Deserialize;
use std::collections::BTreeMap;

/// An RGB triple or a point or vector, `(x, y, z)` in the file.
pub type V3 = [f64; 3];

/// A 4x4 matrix written row by row: `((m00, m01, m02, m03), (m10, ...), ..., (0, 0, 0, 1))`.
pub type Rows4 = [[f64; 4]; 4];

/// A whole scene file: `Scene(camera: ..., materials: {...}, shapes: [...], lights: [...], render: (...))`.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Scene", deny_unknown_fields)]
pub struct SceneDesc {
    /// The camera (required).
    pub camera: CameraDesc,
    /// Materials by name; shapes refer to them by name. Default: none.
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialDesc>,
    /// Shapes. Default: none.
    #[serde(default)]
    pub shapes: Vec<ShapeDesc>,
    /// Point, spot, environment and directional lights (emissive shapes are lights too). Default:
    /// none.
    #[serde(default)]
    pub lights: Vec<LightDesc>,
    /// Render settings. Default: `(max_depth: 16, spp: 64, seed: 0)`.
    #[serde(default)]
    pub render: RenderDesc,
}

/// A pinhole or thin-lens camera, placed either by `position`/`look_at`/`up` or by `to_world`, with
/// its field of view along `fov_axis` and its pixel `filter` ([`crate::filters`]).
///
/// ```ron camera
/// (position: (0, 1, 3.6), look_at: (0, 1, 0), fov: 40, resolution: (320, 240), aperture_radius: 0.02)
/// ```
///
/// A horizontal field of view (as Mitsuba's default `fov_axis` x) and a tent filter:
///
/// ```ron camera
/// (position: (0, 1, 3.6), look_at: (0, 1, 0), fov: 50, fov_axis: X, filter: Tent((radius: 1.5)))
/// ```
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Camera", deny_unknown_fields)]
pub struct CameraDesc {
    /// Lens centre (with `look_at`; not with `to_world`).
    pub position: Option<V3>,
    /// Point seen at the image centre (with `position`).
    pub look_at: Option<V3>,
    /// Up hint (with `position`). Default (0, 1, 0).
    pub up: Option<V3>,
    /// Camera-to-world matrix, row-major; camera space looks down -z with +y up. Instead of
    /// position/look_at/up. Only its position and orientation are used (scale is ignored).
    pub to_world: Option<Rows4>,
    /// Field of view in degrees along `fov_axis`, in (0, 180). Default 40.
    #[serde(default = "default_fov")]
    pub fov: f64,
    /// The image extent `fov` spans: `X` (width), `Y` (height), `Diagonal`, `Smaller` or `Larger` (of
    /// width and height). Default `Y`.
    #[serde(default)]
    pub fov_axis: FovAxis,
    /// Pixel filter. Default `Box((radius: 0.5))`, the pixel itself.
    #[serde(default)]
    pub filter: crate::filters::FilterDesc,
    /// Image size (width, height) in pixels. Default (256, 256).
    #[serde(default = "default_resolution")]
    pub resolution: (u32, u32),
    /// Thin-lens radius in scene units; 0 (the default) is a pinhole.
    #[serde(default)]
    pub aperture_radius: f64,
    /// Distance of the plane in focus. Default: distance from position to look_at.
    pub focus_distance: Option<f64>,
}

/// Default field of view, degrees.
pub const DEFAULT_FOV: f64 = 40.0;

fn default_fov() -> f64 {
    DEFAULT_FOV
}

fn default_resolution() -> (u32, u32) {
    (256, 256)
}

described_enum! {
    /// A named material: `Diffuse(albedo: (0.73, 0.73, 0.73))`. Each variant's fields, their defaults and
    /// their checks are those of its description type, in the model's own file.
    pub enum MaterialDesc as "Material" {
        /// Lambertian ([`DiffuseDesc`]).
        Diffuse(DiffuseDesc),
        /// Perfect mirror ([`MirrorDesc`]).
        Mirror(MirrorDesc),
        /// Smooth dielectric ([`GlassDesc`]).
        Glass(GlassDesc),
        /// GGX conductor ([`RoughConductorDesc`]).
        RoughConductor(RoughConductorDesc),
        /// GGX dielectric ([`RoughGlassDesc`]).
        RoughGlass(RoughGlassDesc),
        /// Smooth conductor with a complex index ([`MetalDesc`]).
        Metal(MetalDesc),
        /// Microfacet conductor with a complex index ([`RoughMetalDesc`]).
        RoughMetal(RoughMetalDesc),
        /// Diffuse base under a smooth coat ([`PlasticDesc`]).
        Plastic(PlasticDesc),
        /// Diffuse base under a rough coat ([`RoughPlasticDesc`]).
        RoughPlastic(RoughPlasticDesc),
    }
}

impl MaterialDesc {
    /// Checks every field; `field` names the material, e.g. `materials["glass"]`.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        match self {
            Self::Diffuse(m) => m.validate(c, field),
            Self::Mirror(m) => m.validate(c, field),
            Self::Glass(m) => m.validate(c, field),
            Self::RoughConductor(m) => m.validate(c, field),
            Self::RoughGlass(m) => m.validate(c, field),
            Self::Metal(m) => m.validate(c, field),
            Self::RoughMetal(m) => m.validate(c, field),
            Self::Plastic(m) => m.validate(c, field),
            Self::RoughPlastic(m) => m.validate(c, field),
        }
    }

    /// The textured parameters: (field name, kind, texture). See [`crate::textures`].
    pub fn texture_params(&self) -> Vec<(&'static str, TextureSlot, &TextureDesc)> {
        let (color, roughness) = match self {
            Self::Diffuse(m) => (Some(("albedo", &m.albedo)), None),
            Self::RoughConductor(m) => (Some(("reflectance", &m.reflectance)), Some(&m.roughness)),
            Self::RoughGlass(m) => (None, Some(&m.roughness)),
            Self::RoughMetal(m) => (None, Some(&m.roughness)),
            Self::Plastic(m) => (Some(("albedo", &m.albedo)), None),
            Self::RoughPlastic(m) => (Some(("albedo", &m.albedo)), None),
            Self::Mirror(_) | Self::Glass(_) | Self::Metal(_) => (None, None),
        };
        let mut out = Vec::new();
        if let Some((name, t)) = color.and_then(|(n, c)| c.texture().map(|t| (n, t))) {
            out.push((name, TextureSlot::Color, t));
        }
        if let Some(t) = roughness.and_then(|r| r.texture()) {
            out.push(("roughness", TextureSlot::Roughness, t));
        }
        out
    }

    /// The material a validated description describes.
    pub fn build(&self) -> Material {
        match self {
            Self::Diffuse(m) => Material::Diffuse(m.build()),
            Self::Mirror(m) => Material::Mirror(m.build()),
            Self::Glass(m) => Material::Glass(m.build()),
            Self::RoughConductor(m) => Material::RoughConductor(m.build()),
            Self::RoughGlass(m) => Material::RoughGlass(m.build()),
            Self::Metal(m) => Material::Metal(m.build()),
            Self::RoughMetal(m) => Material::RoughMetal(m.build()),
            Self::Plastic(m) => Material::Plastic(m.build()),
            Self::RoughPlastic(m) => m.build(),
        }
    }
}

/// One step of a transform. A transform is a list of steps applied to the shape in the order written:
/// `[Scale(2), RotateY(30), Translate((0, 1, 0))]` scales first, then rotates, then translates.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Step {
    /// Move by (x, y, z).
    Translate(V3),
    /// Rotate by `degrees` about `axis` (right-handed: counter-clockwise looking down the axis).
    Rotate {
        /// Rotation axis (need not be unit length, must not be zero).
        axis: V3,
        /// Angle in degrees.
        degrees: f64,
    },
    /// Rotate about +x by this many degrees.
    RotateX(f64),
    /// Rotate about +y by this many degrees.
    RotateY(f64),
    /// Rotate about +z by this many degrees.
    RotateZ(f64),
    /// Scale by (x, y, z), or uniformly by one number: `Scale(2)`.
    Scale(ScaleBy),
    /// A full 4x4 affine matrix, row-major (last row (0, 0, 0, 1)).
    Matrix(Rows4),
}

/// The argument of `Scale`: one number or a triple.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScaleBy(pub V3);

impl<'de> Deserialize<'de> for ScaleBy {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> serde::de::Visitor<'de> for Visit {
            type Value = ScaleBy;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or a triple (x, y, z)")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<ScaleBy, E> {
                Ok(ScaleBy([v; 3]))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<ScaleBy, E> {
                Ok(ScaleBy([v as f64; 3]))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<ScaleBy, E> {
                Ok(ScaleBy([v as f64; 3]))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<ScaleBy, A::Error> {
                let mut v = [0.0; 3];
                for (i, c) in v.iter_mut().enumerate() {
                    *c = seq.next_element()?.ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                if seq.next_element::<f64>()?.is_some() {
                    return Err(serde::de::Error::invalid_length(4, &self));
                }
                Ok(ScaleBy(v))
            }
        }
        d.deserialize_any(Visit)
    }
}

/// A shape. Emission defaults to black; only the front side emits unless `two_sided_emission: true`.
///
/// ```ron shapes
/// Sphere(center: (0.5, 0.35, 0.2), radius: 0.35, material: "glass"),
/// Rect(transform: [Scale(3), RotateX(-90)], material: "white"),
/// Cuboid(transform: [Scale((0.3, 0.6, 0.3)), RotateY(20), Translate((-0.5, 0.6, -0.3))], material: "gold"),
/// Mesh(path: "meshes/CornellBox-Original.obj", transform: [Translate((0, 0, -3))], smooth_normals: true),
/// Mesh(path: "meshes/bunny.ply", material: "white", normals: Smooth(60)),
/// ```
#[derive(Clone, Debug, Deserialize)]
#[serde(rename = "Shape", deny_unknown_fields)]
pub enum ShapeDesc {
    /// A triangle mesh from an OBJ or PLY file (by its extension, `.ply` for PLY; path relative to
    /// the scene file's folder), with its normals and texture coordinates when it has them.
    Mesh {
        /// OBJ or PLY file.
        path: String,
        /// Object-to-world steps. Default: identity.
        #[serde(default)]
        transform: Vec<Step>,
        /// Material name. Default: the OBJ's MTL materials (a PLY mesh needs one).
        material: Option<String>,
        /// Emitted radiance for the whole mesh. Default: the MTL's `Ke`, or black with `material`.
        emission: Option<V3>,
        /// Both sides emit. Default false.
        #[serde(default)]
        two_sided_emission: bool,
        /// Recompute area-weighted smooth vertex normals. Default false: the file's normals if any.
        /// The older form of `normals: Smooth(180)`; not with `normals`.
        #[serde(default)]
        smooth_normals: bool,
        /// Shading normals: `File` (default), `Face` or `Smooth(crease_angle_degrees)` (see
        /// `scene::normals`).
        normals: Option<NormalsDesc>,
    },
    /// An analytic sphere.
    Sphere {
        /// Centre.
        center: V3,
        /// Radius, > 0.
        radius: f64,
        /// Material name.
        material: String,
        /// Emitted radiance (outside). Default black.
        #[serde(default)]
        emission: V3,
        /// Inside emits too. Default false.
        #[serde(default)]
        two_sided_emission: bool,
    },
    /// The square [-1, 1]² in the z = 0 plane, front side +z, under `transform`.
    Rect {
        /// Object-to-world steps. Default: identity.
        #[serde(default)]
        transform: Vec<Step>,
        /// Material name.
        material: String,
        /// Emitted radiance (front side). Default black.
        #[serde(default)]
        emission: V3,
        /// Back side emits too. Default false.
        #[serde(default)]
        two_sided_emission: bool,
    },
    /// The cube [-1, 1]³, faces pointing outward, under `transform`.
    Cuboid {
        /// Object-to-world steps. Default: identity.
        #[serde(default)]
        transform: Vec<Step>,
        /// Material name.
        material: String,
        /// Emitted radiance (outside). Default black.
        #[serde(default)]
        emission: V3,
        /// Inside emits too. Default false.
        #[serde(default)]
        two_sided_emission: bool,
    },
}

described_enum! {
    /// A light that is not a shape: `Point(position: (0, 1.9, 0), intensity: (5, 5, 5))`. Each variant's
    /// fields, defaults and checks are those of its description type, in the light's own file.
    /// (Emissive shapes are lights too: see [`ShapeDesc`]'s `emission`.)
    pub enum LightDesc as "Light" {
        /// Isotropic point light ([`PointDesc`]).
        Point(PointDesc),
        /// Spot light ([`SpotDesc`]).
        Spot(SpotDesc),
        /// HDR environment map ([`EnvironmentDesc`]).
        Environment(EnvironmentDesc),
        /// Constant environment ([`ConstantDesc`]).
        Constant(ConstantDesc),
        /// Directional (sun) light ([`DirectionalDesc`]).
        Directional(DirectionalDesc),
    }
}

impl LightDesc {
    /// Checks every field; `field` names the light, e.g. `lights[0]`.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        match self {
            Self::Point(l) => l.validate(c, field),
            Self::Spot(l) => l.validate(c, field),
            Self::Environment(l) => l.validate(c, field),
            Self::Constant(l) => l.validate(c, field),
            Self::Directional(l) => l.validate(c, field),
        }
    }

    /// The light a validated description describes, under `at`'s world transform; its `s2` (the
    /// square of the world's scale) multiplies intensities so that irradiance is unchanged. Errors
    /// when a file the light reads (an environment map) is missing, unreadable or outside the folder.
    pub fn build(&self, at: &LightBuild) -> Result<Light, super::SceneError> {
        Ok(match self {
            Self::Point(l) => Light::Point(l.build(at.world, at.s2)),
            Self::Spot(l) => Light::Spot(l.build(at.world, at.s2)),
            Self::Environment(l) => Light::Environment(Box::new(l.build(at)?)),
            Self::Constant(l) => Light::Constant(l.build()),
            Self::Directional(l) => Light::Directional(l.build(at.world)),
        })
    }
}

/// Render settings; the command line overrides them.
///
/// ```ron render
/// (max_depth: 8, spp: 256, seed: 3, manifold: On)
/// ```
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(rename = "Render", deny_unknown_fields, default)]
pub struct RenderDesc {
    /// Longest path in bounces, >= 1. Default 16. A path of depth D scatters D times and has D + 1
    /// segments: 1 is direct light only (light seen directly, depth 0, is always counted). Mitsuba's
    /// `max_depth` and Tungsten's `max_bounces` count segments: their N is `max_depth` N - 1 here.
    pub max_depth: u32,
    /// Samples per pixel, >= 1. Default 64.
    pub spp: u32,
    /// Random seed. Default 0.
    pub seed: u64,
    /// Where the path tracer and BDPT sample caustics through mirrors and glass by specular manifold
    /// sampling: `Auto` (the default: every point and spot light, and each area light that is small
    /// seen from the casters; see `integrators::manifold::auto`), `On` (every light with a position)
    /// or `Off`; `true` and `false` are read as On and Off. The command line's `--manifold` (On) and
    /// `--no-manifold` (Off) override it.
    pub manifold: crate::integrators::manifold::ManifoldMode,
}

impl Default for RenderDesc {
    fn default() -> Self {
        let s = RenderSettings::default();
        Self { max_depth: s.max_depth, spp: s.spp, seed: s.seed, manifold: s.manifold }
    }
}

impl From<RenderDesc> for RenderSettings {
    fn from(r: RenderDesc) -> Self {
        RenderSettings { max_depth: r.max_depth, spp: r.spp, seed: r.seed, manifold: r.manifold }
    }
}

/// A colour or vector of the file as the f32 triple the renderer uses.
pub fn rgb(v: V3) -> Rgb {
    glam::DVec3::from(v).as_vec3()
}

/// Parses a scene description. Errors carry ron's line and column. Optional fields are written
/// plainly (`up: (0, 0, 1)`; `Some(...)` is accepted too).
pub fn parse(text: &str) -> Result<SceneDesc, ron::error::SpannedError> {
    parse_part(text)
}

/// Parses any part of a scene description (a [`MaterialDesc`], a list of [`ShapeDesc`], ...) with
/// the options of [`parse`].
pub fn parse_part<T: DeserializeOwned>(text: &str) -> Result<T, ron::error::SpannedError> {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME).from_str(text)
}
