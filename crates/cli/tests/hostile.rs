//! Hostile input refused before rendering, each with its own message: mesh paths that leave the
//! scene's folder, and renders whose buffers would not fit the memory budget.

use std::path::PathBuf;
use std::process::{Command, Output};

fn caustic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caustic")).args(args).output().expect("run caustic")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const TRIANGLE: &str = "v -1 0 -1\nv 1 0 -1\nv 0 0 1\nf 1 2 3\n";

fn scene_with_mesh(path: &str, resolution: (u32, u32)) -> String {
    format!(
        r#"Scene(
    camera: (position: (0, 1, 3), look_at: (0, 0, 0), resolution: ({}, {})),
    materials: {{ "white": Diffuse(albedo: (0.5, 0.5, 0.5)) }},
    shapes: [
        Mesh(path: "{path}", material: "white"),
        Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 2, 0))], material: "white", emission: (5, 5, 5)),
    ],
)"#,
        resolution.0, resolution.1
    )
}

#[test]
fn mesh_paths_outside_the_scene_folder_are_refused_unless_allowed() {
    let d = scratch("outside");
    let inner = d.join("scene");
    std::fs::create_dir_all(inner.join("meshes")).unwrap();
    std::fs::write(d.join("outside.obj"), TRIANGLE).unwrap();
    std::fs::write(inner.join("meshes/inside.obj"), TRIANGLE).unwrap();
    let out = d.join("o.exr");
    let outside = d.join("outside.obj");
    let cases = [
        ("../outside.obj", "climbs out"),
        ("meshes/../../outside.obj", "climbs out"),
        (outside.to_str().unwrap(), "absolute"),
        ("../../../../../../../../etc/passwd", "climbs out"),
    ];
    for (i, (path, why)) in cases.iter().enumerate() {
        let scene = inner.join(format!("s{i}.ron"));
        std::fs::write(&scene, scene_with_mesh(path, (8, 8))).unwrap();
        let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "1", "--quiet"]);
        let e = stderr(&o);
        assert!(!o.status.success(), "{path}: {e}");
        assert!(e.contains("shapes[0].path") && e.contains(why) && e.contains("--allow-outside-paths"), "{path}: {e}");
        assert!(!out.exists(), "{path}: rendered anyway");
    }
    // Allowed: the two real files outside render.
    for path in ["../outside.obj", outside.to_str().unwrap()] {
        let scene = inner.join("allowed.ron");
        std::fs::write(&scene, scene_with_mesh(path, (8, 8))).unwrap();
        let o = caustic(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--spp",
            "1",
            "--quiet",
            "--allow-outside-paths",
        ]);
        assert!(o.status.success(), "{path}: {}", stderr(&o));
    }
    // Inside, through `..` that stays inside: fine without the flag.
    let scene = inner.join("inside.ron");
    std::fs::write(&scene, scene_with_mesh("meshes/../meshes/inside.obj", (8, 8))).unwrap();
    let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "1", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_out_of_the_scene_folder_is_refused() {
    let d = scratch("symlink");
    let inner = d.join("scene");
    std::fs::create_dir_all(&inner).unwrap();
    std::fs::write(d.join("outside.obj"), TRIANGLE).unwrap();
    std::os::unix::fs::symlink(d.join("outside.obj"), inner.join("link.obj")).unwrap();
    let scene = inner.join("s.ron");
    std::fs::write(&scene, scene_with_mesh("link.obj", (8, 8))).unwrap();
    let o =
        caustic(&["render", scene.to_str().unwrap(), "-o", d.join("o.exr").to_str().unwrap(), "--spp", "1", "--quiet"]);
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("symbolic link"), "{e}");
}

#[test]
fn renders_over_the_memory_budget_are_refused_before_they_start() {
    let d = scratch("memory");
    std::fs::write(d.join("m.obj"), TRIANGLE).unwrap();
    let scene = d.join("big.ron");
    std::fs::write(&scene, scene_with_mesh("m.obj", (4096, 4096))).unwrap();
    let out = d.join("o.exr");
    let s = scene.to_str().unwrap();
    // 4096 x 4096 x 320 bytes = 5 GiB of film buffers against a 100 MiB budget.
    let o = caustic(&["render", s, "-o", out.to_str().unwrap(), "--spp", "1", "--quiet", "--max-memory-mib", "100"]);
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("4096x4096") && e.contains("memory budget of 100 MiB"), "{e}");
    // Metropolis: a billion chains exceed any machine's default budget.
    let small = d.join("small.ron");
    std::fs::write(&small, scene_with_mesh("m.obj", (8, 8))).unwrap();
    let o = caustic(&[
        "render",
        small.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--integrator",
        "mlt",
        "--chains",
        "1000000000",
        "--quiet",
    ]);
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("1000000000 chains") && e.contains("memory budget"), "{e}");
    // Unlimited depth with the multiplexed target would make one target per depth: refused.
    let o = caustic(&[
        "render",
        small.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--integrator",
        "mlt",
        "--max-depth",
        "4294967295",
        "--quiet",
    ]);
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("bootstrap samples x 4294967295 targets"), "{e}");
    assert!(!out.exists());
    let o = caustic(&["render", s, "-o", out.to_str().unwrap(), "--spp", "1", "--max-memory-mib", "0"]);
    assert!(!o.status.success() && stderr(&o).contains("--max-memory-mib must be at least 1"));
}
