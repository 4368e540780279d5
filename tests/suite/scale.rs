//! The Cornell box with glass and mirror renders the same image at every scale: robust ray offsets
//! leave no acne and no leaks whether the scene measures 1e-4 or 1e5 units.

use crate::common::{assert_agree, cornell, pixel_stats, CornellExtras};
use crate::ALPHA;
use glam::{Mat4, Vec3};
use pathspace::color::Rgb;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Glass, Material, Mirror};

fn check(material: Material, world: Mat4, what: &str) {
    let pt = PathTracer { settings: PtSettings { max_depth: 8, rr_depth: 3, ..PtSettings::default() } };
    // Caustic paths (light found only by BSDF sampling through the sphere) make per-pixel means
    // skewed; 2 x 2 blocks gather enough of them for the normal approximation.
    let reference = pixel_stats(
        &cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(material), ..CornellExtras::default() }, 32, 32),
        &pt,
        1000,
        1,
    )
    .blocks(2);
    let scaled = pixel_stats(
        &cornell(world, CornellExtras { sphere: Some(material), ..CornellExtras::default() }, 32, 32),
        &pt,
        1000,
        2,
    )
    .blocks(2);
    assert_agree(what, &scaled, &reference, ALPHA);
}

const GLASS: Material = Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE });
const MIRROR: Material = Material::Mirror(Mirror { reflectance: Rgb::new(0.9, 0.9, 0.9) });

#[test]
fn tiny_scale_matches_unit_scale() {
    check(GLASS, Mat4::from_scale(Vec3::splat(1e-4)), "glass, scale 1e-4");
    check(MIRROR, Mat4::from_scale(Vec3::splat(1e-4)), "mirror, scale 1e-4");
}

#[test]
fn huge_scale_matches_unit_scale() {
    check(GLASS, Mat4::from_scale(Vec3::splat(1e5)), "glass, scale 1e5");
    check(MIRROR, Mat4::from_scale(Vec3::splat(1e5)), "mirror, scale 1e5");
}
