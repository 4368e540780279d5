//! Reading a texturable parameter ([`ColorParam`], [`ScalarParam`]): a constant, or a
//! [`TextureDesc`] (`Texture((...))`, `Checker((...))`).
//!
//! The constant and the texture are told apart by shape (serde's untagged representation, which
//! RON's parser feeds from a buffered copy of the value), but a texture that does not parse (an
//! unknown field such as `fiel: "x.png"`, a missing `file`, an unknown variant `Textur(...)`) is
//! reported with the texture's own error, naming the field and the expected ones, at the value's
//! line and column; only a value of neither shape gets the general "expected ..." message.
//!
//! ```ron materials
//! "tiles": Diffuse(albedo: Texture((file: "textures/tiles.png", wrap: Repeat))),
//! ```

use super::{ColorParam, ScalarParam, TextureDesc};
use crate::scene::desc::V3;
use serde::{Deserialize, Deserializer};

/// A value whose own deserialization error is kept rather than returned, so that an untagged enum
/// holding it reports that error instead of "did not match any variant".
struct Kept<T>(Result<T, String>);

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Kept<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(Kept(T::deserialize(d).map_err(|e| e.to_string())))
    }
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ColorRepr {
    Rgb(V3),
    Texture(Kept<TextureDesc>),
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ScalarRepr {
    Value(f64),
    Texture(Kept<TextureDesc>),
}

/// The texture, or its error: an error about a field of the texture as it is, any other (a wrong
/// variant, a constant of the wrong shape) followed by what the parameter may be, `expecting`.
fn texture<E: serde::de::Error>(kept: Kept<TextureDesc>, expecting: &str) -> Result<TextureDesc, E> {
    kept.0.map_err(|e| {
        if e.contains("field") {
            E::custom(format!("in a texture: {e}"))
        } else {
            E::custom(format!("{e}; expected {expecting}"))
        }
    })
}

impl<'de> Deserialize<'de> for ColorParam {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match ColorRepr::deserialize(d)? {
            ColorRepr::Rgb(v) => Ok(ColorParam::Rgb(v)),
            ColorRepr::Texture(k) => {
                texture(k, "an RGB triple (r, g, b), Texture((file: \"...\", ...)) or Checker((...))")
                    .map(ColorParam::Texture)
            }
        }
    }
}

impl<'de> Deserialize<'de> for ScalarParam {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match ScalarRepr::deserialize(d)? {
            ScalarRepr::Value(v) => Ok(ScalarParam::Value(v)),
            ScalarRepr::Texture(k) => {
                texture(k, "a number, Texture((file: \"...\", ...)) or Checker((...))").map(ScalarParam::Texture)
            }
        }
    }
}
