//! Every shipped scene (`scenes/*.ron`) loads and renders one sample per pixel at its own resolution
//! with the path tracer and with BDPT, with no non-finite sample dropped and a non-black image.

use pathspace::film::Film;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, PixelEstimator, Progress};
use std::path::Path;

fn shipped_scenes() -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut v: Vec<_> = std::fs::read_dir(&dir)
        .expect("read scenes/")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    v.sort();
    v
}

#[test]
fn the_suite_scenes_are_shipped() {
    let names: Vec<String> =
        shipped_scenes().iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    for want in ["pool", "door", "ring", "glossy-caustics", "cornell-caustics", "point-caustic"] {
        assert!(names.iter().any(|n| n == want), "scenes/{want}.ron missing; found {names:?}");
    }
}

#[test]
fn every_scene_renders_one_spp_without_dropped_samples() {
    for path in shipped_scenes() {
        let scene = pathspace::scene::load_scene(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
        let (w, h) = (scene.camera.width, scene.camera.height);
        let depth = scene.settings.max_depth;
        let pt = PathTracer { settings: PtSettings { max_depth: depth, ..PtSettings::default() } };
        let bdpt = Bdpt { settings: BdptSettings { max_depth: depth } };
        for (label, est) in [("pt", &pt as &dyn PixelEstimator), ("bdpt", &bdpt)] {
            let mut film = Film::new(w, h);
            render_pass(&scene, est, scene.settings.seed, 0, 1, &mut film, &Progress::default())
                .expect("not cancelled");
            assert_eq!(film.dropped(), 0, "{} ({label}): dropped non-finite samples", path.display());
            let image = film.image(1.0, 1.0);
            assert_eq!(image.len(), (w * h) as usize);
            let sum: f64 = image.iter().map(|p| (p[0] + p[1] + p[2]) as f64).sum();
            assert!(sum.is_finite() && sum > 0.0, "{} ({label}): black or non-finite image, sum {sum}", path.display());
        }
    }
}
