//! Textures: values that vary over a surface, looked up by the hit's texture coordinates.
//!
//! A material parameter that may be textured is written either as before (an RGB triple, or a
//! number for a roughness) or as a texture:
//!
//! - `Texture((file: "floor.png"))`: an image ([`ImageTexture`], PNG or OpenEXR, chosen by the
//!   extension `.png` or `.exr`), path relative to the scene file's folder; bilinear lookup.
//! - `Checker((even: (0.8, 0.8, 0.8), odd: (0.1, 0.1, 0.1), squares: 8))`: a procedural checkerboard
//!   ([`Checker`]).
//!
//! Both take `uv_scale: (su, sv)` (default `(1, 1)`) and `uv_offset: (ou, ov)` (default `(0, 0)`):
//! the lookup is at (u su + ou, v sv + ov). Images take `wrap: Repeat | Clamp | Mirror` (default
//! `Repeat`) for coordinates outside [0, 1].
//!
//! Textured parameters: the `albedo` of Diffuse, Plastic and RoughPlastic, the `reflectance` of
//! RoughConductor, and the `roughness` of RoughConductor, RoughGlass and RoughMetal. Mirror's
//! reflectance and Glass's tint stay constant (specular manifold sampling reads them per shape), and
//! so does RoughPlastic's roughness (its coat's reflectance is tabulated per roughness when built).
//!
//! Colour textures: 8- and 16-bit PNG values are sRGB-encoded and decoded to linear (grey PNGs
//! give grey, alpha is ignored); EXR values are linear as they are. Roughness textures read the
//! first channel, linear in both formats (an 8-bit value k is k / 255). Reflectances must lie in
//! [0, 1] and roughnesses in [0, 1]: an EXR texel outside is an error naming the file.
//!
//! The materials look textures up once per hit and build their usual constant-parameter BSDF from
//! the values found (see [`MaterialTextures`]), so the integrators' scattering code is that of
//! untextured materials.
//!
//! ```ron materials
//! "floor": Diffuse(albedo: Checker((even: (0.8, 0.8, 0.8), odd: (0.1, 0.1, 0.1), squares: 8))),
//! "tiles": Diffuse(albedo: Texture((file: "textures/tiles.png", uv_scale: (4, 4)))),
//! "brushed": RoughConductor(roughness: Checker((even: 0.05, odd: 0.4)), reflectance: (0.9, 0.9, 0.9)),
//! ```

#[cfg(test)]
mod budget_tests;
mod bind;
mod checker;
mod image;
pub mod parse;
#[cfg(test)]
mod tests;

pub use bind::{build_texture, ImageCache, MaterialTextures, TextureOrigin, TextureSlot};
pub use checker::{Checker, CheckerDesc};
pub use image::{decode_png, read_exr_image, srgb_decode, ImageTexture, TexelEncoding, MAX_TEXELS};

use crate::color::Rgb;
use crate::scene::check::{Check, Checked};
use crate::scene::desc::V3;
use glam::Vec2;
use serde::Deserialize;

/// A texture ready for lookups.
#[derive(Clone, Debug)]
pub enum Texture {
    /// An image, bilinear.
    Image(ImageTexture),
    /// A checkerboard.
    Checker(Checker),
}

impl Texture {
    /// The colour at `uv`.
    pub fn rgb(&self, uv: Vec2) -> Rgb {
        match self {
            Texture::Image(t) => t.lookup(uv),
            Texture::Checker(t) => t.lookup(uv),
        }
    }

    /// A scalar at `uv`: the first channel.
    pub fn scalar(&self, uv: Vec2) -> f32 {
        self.rgb(uv).x
    }
}

/// How coordinates outside [0, 1] map into an image.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
pub enum Wrap {
    /// Tile the image (the default).
    #[default]
    Repeat,
    /// Repeat the edge texels.
    Clamp,
    /// Tile with every other copy mirrored.
    Mirror,
}

impl Wrap {
    /// The texel index `i` (any integer) maps to among `n` texels.
    pub fn index(self, i: i64, n: usize) -> usize {
        let n = n as i64;
        let k = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::Clamp => i.clamp(0, n - 1),
            Wrap::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m < n {
                    m
                } else {
                    2 * n - 1 - m
                }
            }
        };
        k as usize
    }
}

/// The affine map from a hit's uv to the texture's: (u su + ou, v sv + ov).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvMap {
    /// Scale (su, sv).
    pub scale: Vec2,
    /// Offset (ou, ov).
    pub offset: Vec2,
}

impl UvMap {
    /// The identity.
    pub const IDENTITY: UvMap = UvMap { scale: Vec2::ONE, offset: Vec2::ZERO };

    /// The texture's coordinates of `uv`.
    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        uv * self.scale + self.offset
    }
}

/// A texture in the scene format: `Texture((file: ...))` or `Checker((...))`.
#[derive(Clone, Debug, Deserialize)]
pub enum TextureDesc {
    /// An image file ([`ImageDesc`]).
    Texture(ImageDesc),
    /// A checkerboard ([`CheckerDesc`]).
    Checker(CheckerDesc),
}

/// The scene format's image texture: `(file: "floor.png", wrap: Repeat, uv_scale: (1, 1))`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImageDesc {
    /// PNG or EXR file, relative to the scene file's folder. Required.
    pub file: String,
    /// Wrap mode. Default `Repeat`.
    #[serde(default)]
    pub wrap: Wrap,
    /// Scale of the coordinates. Default (1, 1).
    #[serde(default = "one2")]
    pub uv_scale: (f64, f64),
    /// Offset of the coordinates. Default (0, 0).
    #[serde(default)]
    pub uv_offset: (f64, f64),
}

pub(crate) fn one2() -> (f64, f64) {
    (1.0, 1.0)
}

/// Checks a uv scale and offset.
pub(crate) fn check_uv(c: &Check, field: &str, scale: (f64, f64), offset: (f64, f64)) -> Checked {
    c.num(&format!("{field}.uv_scale"), scale.0)?;
    c.num(&format!("{field}.uv_scale"), scale.1)?;
    c.num(&format!("{field}.uv_offset"), offset.0)?;
    c.num(&format!("{field}.uv_offset"), offset.1)
}

pub(crate) fn uv_map(scale: (f64, f64), offset: (f64, f64)) -> UvMap {
    UvMap { scale: Vec2::new(scale.0 as f32, scale.1 as f32), offset: Vec2::new(offset.0 as f32, offset.1 as f32) }
}

impl TextureDesc {
    /// Checks the fields (not the file, read when the scene is built); `kind` gives the range of
    /// values.
    pub fn validate(&self, c: &Check, field: &str, kind: TextureSlot) -> Checked {
        match self {
            TextureDesc::Texture(t) => {
                if t.file.is_empty() {
                    return c.err(&format!("{field}.file"), "must name a .png or .exr file".into());
                }
                check_uv(c, field, t.uv_scale, t.uv_offset)
            }
            TextureDesc::Checker(t) => t.validate(c, field, kind),
        }
    }
}

/// A colour parameter: an RGB triple `(r, g, b)` or a [`TextureDesc`] (read as [`parse`] says).
#[derive(Clone, Debug)]
pub enum ColorParam {
    /// A constant.
    Rgb(V3),
    /// A texture.
    Texture(TextureDesc),
}

impl From<V3> for ColorParam {
    fn from(v: V3) -> Self {
        ColorParam::Rgb(v)
    }
}

/// A scalar parameter (a roughness): a number or a [`TextureDesc`] (its first channel).
#[derive(Clone, Debug)]
pub enum ScalarParam {
    /// A constant.
    Value(f64),
    /// A texture.
    Texture(TextureDesc),
}

impl From<f64> for ScalarParam {
    fn from(v: f64) -> Self {
        ScalarParam::Value(v)
    }
}

/// Grey of the constant a textured colour's material is built with before its lookups replace it.
pub const PLACEHOLDER: f64 = 0.5;

impl ColorParam {
    /// Checks a reflectance: a constant in [0, 1] per channel, or a texture's fields.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        match self {
            ColorParam::Rgb(v) => c.reflectance(field, *v),
            ColorParam::Texture(t) => t.validate(c, field, TextureSlot::Color),
        }
    }

    /// The constant, or [`PLACEHOLDER`] grey for a texture.
    pub fn base(&self) -> V3 {
        match self {
            ColorParam::Rgb(v) => *v,
            ColorParam::Texture(_) => [PLACEHOLDER; 3],
        }
    }

    /// The texture, if textured.
    pub fn texture(&self) -> Option<&TextureDesc> {
        match self {
            ColorParam::Rgb(_) => None,
            ColorParam::Texture(t) => Some(t),
        }
    }
}

impl ScalarParam {
    /// Checks a roughness: a constant in [0, 1], or a texture's fields.
    pub fn validate(&self, c: &Check, field: &str) -> Checked {
        match self {
            ScalarParam::Value(v) => c.unit(field, *v),
            ScalarParam::Texture(t) => t.validate(c, field, TextureSlot::Roughness),
        }
    }

    /// The constant, or [`PLACEHOLDER`] for a texture.
    pub fn base(&self) -> f64 {
        match self {
            ScalarParam::Value(v) => *v,
            ScalarParam::Texture(_) => PLACEHOLDER,
        }
    }

    /// The texture, if textured.
    pub fn texture(&self) -> Option<&TextureDesc> {
        match self {
            ScalarParam::Value(_) => None,
            ScalarParam::Texture(t) => Some(t),
        }
    }
}
