//! `caustic bench` and `caustic trade` render Metropolis through the same session and calibration as
//! `caustic render`: a suite scene rendered by their function ([`caustic::bench::mlt_for`]) at a
//! mutation count and by `caustic render --integrator mlt --mutations-per-pixel M` with the same seed
//! and settings gives the same EXR, byte for byte.

use metropolis::render::Budget;
use metropolis::{MltSettings, MltTarget};
use std::path::Path;
use std::process::Command;

#[test]
fn the_bench_path_and_caustic_render_give_the_same_exr() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scene_path = root.join("scenes/glossy-caustics.ron");
    let dir = std::env::temp_dir().join(format!("caustic-bench-path-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (mpp, chains, bootstrap, seed) = (4u64, 256usize, 20_000usize, 11u64);

    let rendered = dir.join("render.exr");
    let o = Command::new(env!("CARGO_BIN_EXE_caustic"))
        .arg("render")
        .arg(&scene_path)
        .arg("-o")
        .arg(&rendered)
        .args(["--integrator", "mlt", "--quiet", "--threads", "2"])
        .args(["--mutations-per-pixel", &mpp.to_string(), "--chains", &chains.to_string()])
        .args(["--bootstrap", &bootstrap.to_string(), "--seed", &seed.to_string()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let scene = pathspace::scene::load_scene(&scene_path).unwrap();
    let settings = MltSettings { mutations_per_pixel: mpp, chains, bootstrap, seed, ..MltSettings::default() };
    let total = settings.total_mutations(scene.camera.width as u64 * scene.camera.height as u64);
    let run = caustic::bench::mlt_for(&scene, Budget::Mutations(total), MltTarget::Multiplexed, settings).unwrap();
    assert_eq!(run.mutations, total);
    let benched = dir.join("bench.exr");
    pathspace::film::write_exr(&benched, scene.camera.width, scene.camera.height, &run.image).unwrap();

    let (a, b) = (std::fs::read(&rendered).unwrap(), std::fs::read(&benched).unwrap());
    assert!(a == b, "the bench's image differs from caustic render's");
    assert!(run.image.iter().any(|p| p.max_element() > 0.0));
    let _ = std::fs::remove_dir_all(&dir);
}
