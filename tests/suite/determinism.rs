//! The same seed gives the same image, bit for bit, at any thread count.

use crate::common::{cornell, CornellExtras};
use glam::Mat4;
use pathspace::color::Rgb;
use pathspace::film::Film;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, Progress};
use pathspace::materials::{Glass, Material};

fn render(threads: usize, seed: u64) -> Film {
    let scene = cornell(
        Mat4::IDENTITY,
        CornellExtras { sphere: Some(Material::Glass(Glass { ior: 1.5, tint: Rgb::ONE })), ..CornellExtras::default() },
        24,
        24,
    );
    let pt = PathTracer { settings: PtSettings::default() };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let mut film = Film::new(24, 24);
    pool.install(|| {
        // Two passes, as a progressive render does.
        render_pass(&scene, &pt, seed, 0, 3, &mut film, &Progress::default()).unwrap();
        render_pass(&scene, &pt, seed, 3, 5, &mut film, &Progress::default()).unwrap();
    });
    film
}

#[test]
fn same_seed_same_image_at_one_and_two_threads() {
    let a = render(1, 42);
    let b = render(2, 42);
    let c = render(3, 42);
    assert_eq!(a.sample_sums(), b.sample_sums());
    assert_eq!(a.sample_sums(), c.sample_sums());
    assert_eq!(a.splat_sums(), b.splat_sums());
    let d = render(2, 43);
    assert_ne!(a.sample_sums(), d.sample_sums(), "a different seed must give a different image");
}
