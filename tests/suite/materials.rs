//! `scenes/metals.ron` (a named smooth metal, a Beckmann rough metal, rough and smooth plastic): the
//! path tracer and BDPT agree per pixel, as on the Cornell box with the older materials.

use crate::common::{assert_agree, batch_stats, pixel_stats};
use crate::ALPHA;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::scene::{load_scene, Scene};
use std::path::Path;

fn scene(res: u32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/metals.ron");
    let mut s = load_scene(&path).expect("metals.ron loads");
    s.camera.width = res;
    s.camera.height = res;
    s
}

#[test]
fn bdpt_matches_the_path_tracer_on_metals_and_plastics() {
    let scene = scene(32);
    let bdpt = Bdpt { settings: BdptSettings { max_depth: 5 } };
    let pt = PathTracer { settings: PtSettings { max_depth: 5, min_depth: 0, ..PtSettings::default() } };
    let a = batch_stats(&scene, &bdpt, 16, 40, 31);
    let b = pixel_stats(&scene, &pt, 3000, 32);
    // 4 x 4 blocks: the smooth metals' caustics on the floor are rare, bright paths for the path
    // tracer, whose per-pixel means are then far from normal. Measured on two seed pairs, chi²/dof
    // per pixel was 1.27 to 1.67, per 2 x 2 block 1.09 to 1.35 and per 4 x 4 block 0.90 to 1.19:
    // falling with the block size, as heavy tails make it (a bias would make it grow).
    assert_agree("bdpt vs pt, metals.ron", &a.blocks(4), &b.blocks(4), ALPHA);
}
