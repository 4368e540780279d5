//! Tests of every material: analytic values, chi-square tests of sampling against the pdf, eval/pdf
//! consistency, reciprocity, energy conservation and finiteness. Tolerances come from the statistics
//! (standard errors, chi-square significance with a Šidák correction, see [`crate::stats`]) or, for
//! deterministic comparisons, from the f32 rounding of the quantities compared.

mod analytic;
mod beckmann;
mod conductors;
mod interfaces;
mod physics;
mod plastic;
mod sampling;

use super::*;
use crate::sampling::{IndependentSampler, Sampler};
use glam::{Vec2, Vec3};

/// Incident polar angles (degrees) tested, including near-grazing.
const ANGLES: [f32; 4] = [5.0, 45.0, 80.0, 89.99];
/// Roughness values tested for the microfacet materials.
const ROUGHNESS: [f32; 3] = [0.05, 0.3, 1.0];
/// Both transport modes.
const MODES: [TransportMode; 2] = [TransportMode::Radiance, TransportMode::Importance];

/// Direction at polar angle `theta` (radians) and azimuth `phi`, flipped below the surface if `below`.
fn dir(theta: f64, phi: f64, below: bool) -> Vec3 {
    let (s, c) = theta.sin_cos();
    let z = if below { -c } else { c };
    Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, z as f32)
}

/// The outgoing directions tested: every angle of [`ANGLES`] on both sides, at an arbitrary azimuth.
fn outgoing() -> Vec<Vec3> {
    let mut v = Vec::new();
    for below in [false, true] {
        for a in ANGLES {
            v.push(dir((a as f64).to_radians(), 0.7, below));
        }
    }
    v
}

/// A rough metal (copper) with distribution `kind`.
fn rough_metal(kind: MicrofacetKind, alpha: f32, two_sided: bool) -> Material {
    let (eta, k) = MetalName::Copper.ior();
    let (eta, k) = (crate::scene::desc::rgb(eta), crate::scene::desc::rgb(k));
    Material::RoughMetal(RoughMetal { distribution: Microfacet::of(kind, alpha), eta, k, two_sided })
}

/// A rough plastic with distribution `kind`.
fn rough_plastic(kind: MicrofacetKind, alpha: f32, albedo: Vec3) -> Material {
    Material::RoughPlastic(RoughPlastic::new(Microfacet::of(kind, alpha), albedo, 1.5, true))
}

/// Every non-delta material under test, with a name. Plastic has a delta lobe beside its diffuse
/// one: the tests of sampling against `pdf` look at its non-delta samples only.
fn rough_materials() -> Vec<(String, Material)> {
    let mut v = vec![("diffuse".to_string(), Material::Diffuse(Diffuse { albedo: Vec3::new(0.8, 0.5, 0.2) }))];
    for r in ROUGHNESS {
        v.push((format!("conductor a={r}"), Material::rough_conductor(r, Vec3::new(0.95, 0.6, 0.3))));
        v.push((format!("glass a={r}"), Material::rough_glass(r, 1.5)));
        let beckmann = Microfacet::of(MicrofacetKind::Beckmann, r);
        let m = RoughConductor { distribution: beckmann, reflectance: Vec3::new(0.95, 0.6, 0.3) };
        v.push((format!("conductor beckmann a={r}"), Material::RoughConductor(m)));
        v.push((
            format!("glass beckmann a={r}"),
            Material::RoughGlass(RoughGlass { distribution: beckmann, ior: 1.5 }),
        ));
        v.push((format!("metal beckmann a={r}"), rough_metal(MicrofacetKind::Beckmann, r, true)));
        v.push((format!("plastic a={r}"), rough_plastic(MicrofacetKind::Ggx, r, Vec3::new(0.8, 0.5, 0.2))));
    }
    v.push(("metal ggx a=0.3".into(), rough_metal(MicrofacetKind::Ggx, 0.3, true)));
    v.push(("plastic beckmann a=0.3".into(), rough_plastic(MicrofacetKind::Beckmann, 0.3, Vec3::new(0.8, 0.5, 0.2))));
    v.push(("plastic smooth".into(), Material::Plastic(Plastic::new(Vec3::new(0.8, 0.5, 0.2), 1.5, true))));
    v
}

/// Every delta material under test, including rough ones below the smoothness threshold.
fn delta_materials() -> Vec<(String, Material)> {
    let mut v = vec![
        ("mirror".to_string(), Material::Mirror(Mirror { reflectance: Vec3::new(0.9, 0.8, 0.7) })),
        ("glass".to_string(), Material::Glass(Glass { ior: 1.5, tint: Vec3::ONE })),
    ];
    for r in [0.0, 1e-4] {
        v.push((format!("conductor a={r}"), Material::rough_conductor(r, Vec3::new(0.95, 0.6, 0.3))));
        v.push((format!("glass a={r}"), Material::rough_glass(r, 1.5)));
        v.push((format!("metal a={r}"), rough_metal(MicrofacetKind::Beckmann, r, true)));
    }
    let (eta, k) = MetalName::Gold.ior();
    let gold = Metal { eta: crate::scene::desc::rgb(eta), k: crate::scene::desc::rgb(k), two_sided: true };
    v.push(("metal gold".into(), Material::Metal(gold)));
    v
}

/// Draws (uc, u) for one BSDF sample.
fn draw(s: &mut IndependentSampler) -> (f32, Vec2) {
    let uc = s.next_1d();
    (uc, s.next_2d())
}
