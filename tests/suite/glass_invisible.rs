//! A glass sphere of index 1 bends nothing and reflects nothing: the image equals the scene without it.

use crate::common::{assert_agree, cornell, pixel_stats, CornellExtras};
use crate::ALPHA;
use glam::Mat4;
use pathspace::color::Rgb;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::materials::{Glass, Material};

#[test]
fn glass_of_index_one_is_invisible() {
    // Crossing the sphere's surface counts as a bounce, so only Russian roulette may end paths here:
    // a depth limit would cut the paths through the sphere shorter than the ones beside it.
    let pt = PathTracer { settings: PtSettings { max_depth: u32::MAX, rr_depth: 3, ..PtSettings::default() } };
    let with = cornell(
        Mat4::IDENTITY,
        CornellExtras { sphere: Some(Material::Glass(Glass { ior: 1.0, tint: Rgb::ONE })), ..CornellExtras::default() },
        16,
        16,
    );
    let without = cornell(Mat4::IDENTITY, CornellExtras::default(), 16, 16);
    // Paths that reach the light through the sphere (its shadow rays are blocked) are rare and
    // bright, so per-pixel means are skewed; 4 x 4 blocks of pixels are compared instead.
    let a = pixel_stats(&with, &pt, 4000, 1).blocks(4);
    let b = pixel_stats(&without, &pt, 4000, 2).blocks(4);
    assert_agree("ior 1 sphere vs no sphere", &a, &b, ALPHA);
}

#[test]
fn glass_of_index_one_and_a_half_is_not_invisible() {
    // The same comparison must detect a real glass sphere, or the test above proves nothing.
    let pt = PathTracer { settings: PtSettings { max_depth: 8, rr_depth: 3, ..PtSettings::default() } };
    let with = cornell(
        Mat4::IDENTITY,
        CornellExtras { sphere: Some(Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE })), ..CornellExtras::default() },
        16,
        16,
    );
    let without = cornell(Mat4::IDENTITY, CornellExtras::default(), 16, 16);
    let a = pixel_stats(&with, &pt, 300, 1);
    let b = pixel_stats(&without, &pt, 300, 2);
    let (chi2, dof) = crate::common::chi2_between(&a, &b, 1);
    assert!(chi2 > 10.0 * dof as f64, "chi2 {chi2} over {dof}: the comparison cannot tell glass from air");
}
