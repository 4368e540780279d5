//! Every OBJ stress file either loads (degenerate faces dropped) or fails with an error naming the
//! file. None may panic. The files live read-only in `../shared/scenes-data/obj-stress` beside the
//! repository; the test is skipped, with a note, when that folder is absent.

use super::{minimal, repo_root};
use crate::scene::{load_scene_str, SceneError};
use std::path::{Path, PathBuf};

fn objs(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else { return };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            objs(&p, out);
        } else if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("obj")) {
            out.push(p);
        }
    }
}

fn try_load(obj: &Path, own_material: bool) -> std::thread::Result<Result<crate::scene::Scene, SceneError>> {
    // Named relative to its folder, the scene's base: absolute mesh paths are refused by default.
    let rel = obj.file_name().unwrap().to_string_lossy().to_string();
    let shape = if own_material {
        format!("Mesh(path: {rel:?}, material: \"m\", smooth_normals: true)")
    } else {
        format!("Mesh(path: {rel:?})")
    };
    let text = minimal(&format!("materials: {{ \"m\": Diffuse(albedo: (0.5, 0.5, 0.5)) }}, shapes: [{shape}]"));
    let base = obj.parent().unwrap().to_path_buf();
    std::panic::catch_unwind(move || load_scene_str(&text, &base, "stress.ron"))
}

#[test]
fn scene_obj_stress_files_never_panic() {
    let dir = repo_root().join("../shared/scenes-data/obj-stress");
    if !dir.is_dir() {
        println!("note: {} is absent; OBJ stress test skipped", dir.display());
        return;
    }
    let mut files = Vec::new();
    objs(&dir, &mut files);
    assert!(files.len() >= 40, "expected the stress set, found {} files", files.len());
    let (mut ok, mut failed) = (0, 0);
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        for own in [true, false] {
            match try_load(f, own) {
                Err(_) => panic!("{} panicked (own material: {own})", f.display()),
                Ok(Ok(scene)) => {
                    ok += 1;
                    for p in scene.geometry.primitives() {
                        if let crate::geometry::Primitive::Triangle(t) = p {
                            assert!(!t.is_degenerate(), "{name}: a degenerate triangle survived");
                        }
                    }
                    println!(
                        "ok    {name} (own material: {own}): {} triangles, {} dropped",
                        scene.geometry.primitives().len(),
                        scene.dropped_triangles
                    );
                }
                Ok(Err(e)) => {
                    failed += 1;
                    let msg = e.to_string();
                    assert!(msg.contains(&name), "error must name {name}: {msg}");
                    assert!(matches!(e, SceneError::MeshParse { .. } | SceneError::Mtl { .. }), "{e:?}");
                    println!("error {msg}");
                }
            }
        }
    }
    assert!(ok > 0 && failed > 0, "some load, some fail: ok {ok}, failed {failed}");
    // What TOBJ-CHECK.txt records as tobj failures must come out as parse errors.
    for bad in [
        "tobj/invalid_index.obj",
        "tinyobjloader/test-nan.obj",
        "assimp/box_UTF16BE.obj",
        "tinyobjloader/issue-140-zero-face-idx.obj",
    ] {
        let r = try_load(&dir.join(bad), true).expect("no panic");
        assert!(matches!(r, Err(SceneError::MeshParse { .. })), "{bad}: {:?}", r.err());
    }
}

#[test]
fn scene_degenerate_and_nan_triangles_dropped() {
    let dir = std::env::temp_dir().join(format!("caustic-scene-{}-degenerate", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj = dir.join("degenerate.obj");
    // A good triangle, a collinear one, one with a repeated vertex, and one with a NaN vertex.
    std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv NaN 0 0\nf 1 2 3\nf 1 2 4\nf 1 1 2\nf 1 2 5\n")
        .unwrap();
    match try_load(&obj, true).expect("no panic") {
        Ok(s) => {
            assert_eq!(s.geometry.primitives().len(), 1);
            assert_eq!(s.dropped_triangles, 3);
        }
        Err(e) => panic!("{e}"),
    }
}
