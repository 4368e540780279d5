//! Meshes too large for the loader's limits are refused before they are parsed, naming the file:
//! by file size (checked before reading) and by triangle count (counted from the face lines before
//! tobj allocates anything), over one mesh and over all meshes of a scene.

use pathspace::scene::{load_scene_with, LoadOptions, SceneError};

fn scene(meshes: &[&str]) -> String {
    let shapes: String = meshes.iter().map(|m| format!("Mesh(path: \"{m}\", material: \"w\"),\n")).collect();
    format!(
        r#"Scene(
    camera: (position: (0, 1, 3), look_at: (0, 0, 0), resolution: (8, 8)),
    materials: {{ "w": Diffuse(albedo: (0.5, 0.5, 0.5)) }},
    shapes: [ {shapes} ],
)"#
    )
}

fn grid_obj(quads: usize) -> String {
    let mut s = String::new();
    for i in 0..=quads {
        s += &format!("v {i} 0 0\nv {i} 0 1\n");
    }
    for i in 0..quads {
        let a = 2 * i + 1;
        s += &format!("f {} {} {} {}\n", a, a + 2, a + 3, a + 1);
    }
    s
}

#[test]
fn too_large_meshes_are_refused_with_the_file_named() {
    let d = std::env::temp_dir().join(format!("caustic-hostile-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("grid.obj"), grid_obj(50)).unwrap(); // 100 triangles
    let path = d.join("s.ron");
    std::fs::write(&path, scene(&["grid.obj"])).unwrap();

    let ok = load_scene_with(&path, &LoadOptions::default()).unwrap();
    assert_eq!(ok.geometry.bvh_stats().primitives, 100);

    let bytes = std::fs::metadata(d.join("grid.obj")).unwrap().len();
    let e = load_scene_with(&path, &LoadOptions { max_mesh_bytes: bytes - 1, ..LoadOptions::default() }).unwrap_err();
    assert!(matches!(e, SceneError::MeshTooLarge { .. }), "{e}");
    let m = e.to_string();
    assert!(m.contains("grid.obj") && m.contains(&format!("{bytes} bytes")), "{m}");

    let e = load_scene_with(&path, &LoadOptions { max_triangles: 99, ..LoadOptions::default() }).unwrap_err();
    let m = e.to_string();
    assert!(
        matches!(e, SceneError::MeshTooLarge { .. }) && m.contains("grid.obj") && m.contains("100 triangles"),
        "{m}"
    );

    // The allowance is for the whole scene: two meshes of 100 triangles against 150.
    std::fs::write(&path, scene(&["grid.obj", "grid.obj"])).unwrap();
    assert!(load_scene_with(&path, &LoadOptions { max_triangles: 200, ..LoadOptions::default() }).is_ok());
    let e = load_scene_with(&path, &LoadOptions { max_triangles: 150, ..LoadOptions::default() }).unwrap_err();
    let m = e.to_string();
    assert!(m.contains("shapes[1].path") && m.contains("100 already loaded"), "{m}");
}

#[test]
fn triangle_count_of_face_lines() {
    use pathspace::scene::mesh::count_triangles;
    assert_eq!(
        count_triangles(b"f 1 2 3\nf 1 2 3 4\n  f 1/1 2/2 3/3 4/4 5/5\nfo 1 2 3\n# f 1 2 3\nf\tl 2 3\n"),
        1 + 2 + 3 + 1
    );
    assert_eq!(count_triangles(b"f 1 2\n"), 0);
}
