//! Scene-format enums whose variants wrap description types owned by the model files, written in the
//! file as struct variants: `Diffuse(albedo: (0.5, 0.5, 0.5))`, not `Diffuse((albedo: ...))`.
//!
//! serde would read a newtype variant `Diffuse(DiffuseDesc)` as a variant holding a struct, which RON
//! writes with a second pair of parentheses (or with ron's `unwrap_variant_newtypes` extension, which
//! would also change how `Translate((0, 1, 0))` reads). `described_enum!` instead hands each
//! variant's struct to the format as a struct variant, exactly as a derived struct-variant enum does,
//! so the syntax, the field checks and every error message (line, column, wording) are those of the
//! struct variants the format always had.

use serde::de::{Deserializer, VariantAccess, Visitor};

/// Deserializes the struct inside one enum variant as that variant's fields.
#[derive(Debug)]
pub struct StructVariant<A>(pub A);

impl<'de, A: VariantAccess<'de>> Deserializer<'de> for StructVariant<A> {
    type Error = A::Error;

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        self.0.struct_variant(fields, visitor)
    }

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, A::Error> {
        self.0.struct_variant(&[], visitor)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf option unit
        unit_struct newtype_struct seq tuple tuple_struct map enum identifier ignored_any
    }
}

/// Declares an enum of the scene format, named `$file_name` in messages, whose every variant wraps
/// one struct (deriving `Deserialize`) read as a struct variant. `KINDS` lists the variant names.
macro_rules! described_enum {
    (
        $(#[$meta:meta])*
        pub enum $name:ident as $file_name:literal {
            $( $(#[$vmeta:meta])* $variant:ident($ty:ty), )+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Debug)]
        pub enum $name {
            $( $(#[$vmeta])* $variant($ty), )+
        }

        impl $name {
            /// The variant names, as a scene file writes them.
            pub const KINDS: &'static [&'static str] = &[$(stringify!($variant)),+];
        }

        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                #[derive(serde::Deserialize)]
                #[serde(variant_identifier)]
                enum Kind {
                    $( $variant, )+
                }
                struct Visit;
                impl<'de> serde::de::Visitor<'de> for Visit {
                    type Value = $name;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        write!(f, "enum {}", $file_name)
                    }
                    fn visit_enum<A: serde::de::EnumAccess<'de>>(self, data: A) -> Result<$name, A::Error> {
                        match data.variant::<Kind>()? {
                            $( (Kind::$variant, v) => {
                                <$ty as serde::Deserialize>::deserialize($crate::scene::variants::StructVariant(v))
                                    .map($name::$variant)
                            } )+
                        }
                    }
                }
                d.deserialize_enum($file_name, $name::KINDS, Visit)
            }
        }
    };
}

pub(crate) use described_enum;
