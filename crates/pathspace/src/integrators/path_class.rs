//! A partition of path space by how the camera sees the light: through a chain of specular
//! surfaces or not.
//!
//! A path x0 (lens), x1 ... x(k-1) (scattering vertices), xk (emitter) has a *specular prefix*
//! when every scattering vertex but the last, x1 ... x(k-2), lies on a specular surface: a material
//! whose every lobe is a Dirac delta (mirrors, glass, and microfacet materials smooth enough to be
//! treated as such).
//! Emitters seen directly (k = 1), direct lighting (k = 2), emitters seen in mirrors and through
//! glass, and direct lighting seen in them are such paths; a caustic on a diffuse floor is not (its
//! diffuse vertex is not the last).
//!
//! Specular-prefix paths are what a per-pixel path tracer renders best (each is found by following
//! the camera ray through the specular chain and sampling the light at its end) and what Markov
//! chains render worst: their contribution is large over a tiny region of primary sample space,
//! where a chain that enters stays for thousands of steps. Metropolis renders them in its direct
//! pass ([`PathClass::SpecularPrefix`] with the path tracer) and everything else in its chains
//! ([`PathClass::Remainder`] with the chain targets); the two classes are disjoint and together
//! hold every path, so the sum of the two images is the whole image.

use crate::materials::Material;
use serde::Deserialize;

/// Which paths an estimator counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum PathClass {
    /// Every path (the default).
    #[default]
    All,
    /// Only paths with a specular prefix.
    SpecularPrefix,
    /// Only paths without a specular prefix.
    Remainder,
}

impl PathClass {
    /// True when a path is counted, given whether it has a specular prefix.
    #[inline]
    pub fn counts(&self, specular_prefix: bool) -> bool {
        match self {
            PathClass::All => true,
            PathClass::SpecularPrefix => specular_prefix,
            PathClass::Remainder => !specular_prefix,
        }
    }

    /// True when no path of this class extends a prefix that is no longer specular (so a walk may
    /// stop there).
    #[inline]
    pub fn needs_specular_prefix(&self) -> bool {
        matches!(self, PathClass::SpecularPrefix)
    }
}

/// True when a vertex on `material` keeps a prefix specular.
#[inline]
pub fn is_specular(material: &Material) -> bool {
    material.is_delta()
}

/// Whether a path of `n` scattering vertices has a specular prefix, from whether each vertex (in
/// order from the camera) is specular; the last vertex is not looked at.
pub fn has_specular_prefix(n: usize, specular: impl Iterator<Item = bool>) -> bool {
    specular.take(n.saturating_sub(1)).all(|s| s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::Rgb;
    use crate::materials::{Diffuse, Mirror};

    #[test]
    fn prefix_ignores_the_last_vertex() {
        let prefix = |v: &[bool]| has_specular_prefix(v.len(), v.iter().copied());
        assert!(prefix(&[]));
        assert!(prefix(&[false]));
        assert!(prefix(&[true, true, false]));
        assert!(prefix(&[true, true, true]));
        assert!(!prefix(&[false, true]));
        assert!(!prefix(&[true, false, true]));
    }

    #[test]
    fn classes_are_complementary() {
        let (spec, rest) = (PathClass::SpecularPrefix, PathClass::Remainder);
        for p in [false, true] {
            assert!(spec.counts(p) != rest.counts(p));
            assert!(PathClass::All.counts(p));
        }
        let mirror = Material::Mirror(Mirror { reflectance: Rgb::ONE });
        let diffuse = Material::Diffuse(Diffuse { albedo: Rgb::splat(0.5) });
        assert!(is_specular(&mirror) && !is_specular(&diffuse));
    }
}
