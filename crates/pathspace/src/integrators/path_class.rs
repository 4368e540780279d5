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
//!
//! Bidirectional estimators split the remainder once more, by strategy: a *specular hit* is the
//! strategy that reaches the emitter by continuing the camera subpath through a specular vertex
//! (s = 0 with x(k-1) specular) on a path without a specular prefix, such as the floor seen
//! directly or in a mirror, lit by the light seen through a glass sphere. On paths whose every edge
//! touches a specular vertex it is the only strategy (its MIS weight is 1); where light tracing also
//! reaches the path (a dim caustic on a diffuse surface seen directly), its weight is still near 1
//! wherever light tracing's density is low. Either way its value is large on a thin region of
//! primary sample space that small steps leave at once, so in Metropolis chains one such state
//! holds up to half of its depth's normalisation and the chains started on it stay in one pixel;
//! a per-pixel estimator renders them with ordinary noise. [`PathClass::SpecularHits`] counts only
//! those strategies' MIS-weighted values and [`PathClass::RemainderLessSpecularHits`] every other
//! strategy of the remainder, so the two add up to the remainder, strategy by strategy. The path
//! tracer does not split by strategy: to it, no path is a specular hit.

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
    /// Bidirectional estimators: only the specular hits (see the module documentation).
    SpecularHits,
    /// Bidirectional estimators: paths without a specular prefix, less their specular hits.
    RemainderLessSpecularHits,
}

impl PathClass {
    /// True when a path is counted, given whether it has a specular prefix (for the path tracer,
    /// to which no path is a specular hit).
    #[inline]
    pub fn counts(&self, specular_prefix: bool) -> bool {
        self.counts_strategy(specular_prefix, false)
    }

    /// True when a strategy's value is counted, given whether its path has a specular prefix and
    /// whether the strategy is a specular hit.
    #[inline]
    pub fn counts_strategy(&self, specular_prefix: bool, specular_hit: bool) -> bool {
        match self {
            PathClass::All => true,
            PathClass::SpecularPrefix => specular_prefix,
            PathClass::Remainder => !specular_prefix,
            PathClass::SpecularHits => !specular_prefix && specular_hit,
            PathClass::RemainderLessSpecularHits => !specular_prefix && !specular_hit,
        }
    }

    /// True when the class holds specular hits alone, whose strategies use no light subpath.
    #[inline]
    pub fn camera_only(&self) -> bool {
        matches!(self, PathClass::SpecularHits)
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
    fn specular_hits_split_the_remainder() {
        let (hits, less, rest) =
            (PathClass::SpecularHits, PathClass::RemainderLessSpecularHits, PathClass::Remainder);
        for p in [false, true] {
            for h in [false, true] {
                let parts = [PathClass::SpecularPrefix, hits, less].map(|c| c.counts_strategy(p, h) as u32);
                assert_eq!(parts.iter().sum::<u32>(), 1, "prefix {p}, hit {h}");
                assert_eq!(rest.counts_strategy(p, h), hits.counts_strategy(p, h) || less.counts_strategy(p, h));
            }
            assert!(!hits.counts(p) && less.counts(p) == rest.counts(p));
        }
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
