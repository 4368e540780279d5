//! Dielectric interfaces between two media (`exterior_ior`): Fresnel at the relative index, Snell's
//! law with both indices, total internal reflection on the side of the denser medium, and the
//! default exterior leaving the index as it was.

use super::*;
use crate::scene::desc::{parse_part, MaterialDesc};

fn glass(text: &str) -> Glass {
    match parse_part::<MaterialDesc>(text).unwrap() {
        MaterialDesc::Glass(g) => g.build(),
        other => panic!("{other:?}"),
    }
}

#[test]
fn default_exterior_keeps_the_index() {
    assert_eq!(glass("Glass(ior: 1.5)").ior, 1.5f32);
    assert_eq!(glass("Glass(ior: 1.33, exterior_ior: 1.0)").ior, 1.33f32);
    let MaterialDesc::RoughGlass(r) = parse_part("RoughGlass(roughness: 0.2, ior: 1.7)").unwrap() else { panic!() };
    assert_eq!(r.build().ior, 1.7f32);
    let MaterialDesc::RoughGlass(r) = parse_part("RoughGlass(roughness: 0.2, exterior_ior: 1.33)").unwrap() else {
        panic!()
    };
    assert_eq!(r.build().ior, (1.5f64 / 1.33) as f32);
}

/// Glass in water: reflection probability is the Fresnel reflectance of the ratio of indices.
#[test]
fn glass_in_water_reflects_by_the_relative_index() {
    let (n_in, n_out) = (1.5f32, 1.33f32);
    let g = glass("Glass(ior: 1.5, exterior_ior: 1.33)");
    let rel = n_in / n_out;
    // Normal incidence, closed form.
    let r0 = ((n_in - n_out) / (n_in + n_out)).powi(2);
    let b = g.sample(Vec3::Z, 0.0, TransportMode::Radiance).unwrap();
    assert!((b.pdf.0 - r0).abs() < 1e-6, "{} vs {r0}", b.pdf.0);
    for wo in outgoing() {
        let r = g.sample(wo, 0.0, TransportMode::Importance).unwrap();
        assert!((r.pdf.0 - fresnel_dielectric(wo.z, rel)).abs() < 1e-6);
        let Some(t) = g.sample(wo, 1.0 - 1e-7, TransportMode::Importance) else { continue };
        if t.wi.z * wo.z >= 0.0 {
            continue; // total internal reflection
        }
        // Snell with both indices: n_o sin θo = n_t sin θt.
        let (n_o, n_t) = if wo.z > 0.0 { (n_out, n_in) } else { (n_in, n_out) };
        let (so, st) = (wo.truncate().length(), t.wi.truncate().length());
        assert!((n_o * so - n_t * st).abs() < 1e-5, "wo {wo}: {} vs {}", n_o * so, n_t * st);
    }
}

/// Seen from the denser side, light beyond the critical angle asin(n_rare / n_dense) is all reflected.
#[test]
fn total_internal_reflection_at_the_relative_critical_angle() {
    for (text, dense_inside, ratio) in [
        ("Glass(ior: 1.5, exterior_ior: 1.33)", true, 1.33f32 / 1.5),
        ("Glass(ior: 1.0, exterior_ior: 1.33)", false, 1.0 / 1.33),
    ] {
        let g = glass(text);
        let crit = ratio.asin();
        for (dt, tir) in [(0.01f32, true), (-0.01, false)] {
            let th = crit + dt;
            let z = if dense_inside { -th.cos() } else { th.cos() };
            let wo = Vec3::new(th.sin(), 0.0, z);
            let r = g.sample(wo, 0.0, TransportMode::Radiance).unwrap();
            assert_eq!(r.pdf.0 == 1.0, tir, "{text} at {th} rad: reflectance {}", r.pdf.0);
        }
        // From the rarer side, even at grazing incidence, something is transmitted.
        let th = 89.0f32.to_radians();
        let z = if dense_inside { th.cos() } else { -th.cos() };
        assert!(g.sample(Vec3::new(th.sin(), 0.0, z), 0.0, TransportMode::Radiance).unwrap().pdf.0 < 1.0);
    }
}
