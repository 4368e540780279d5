//! The `caustic` binary renders every shipped scene (`scenes/*.ron`) with the path tracer, BDPT and
//! MLT at tiny budgets with nothing non-finite counted (dropped samples, invalid bootstrap states and
//! proposals, dropped splats) and a finite image; and it reports the degenerate triangles it drops.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-all-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `caustic render` and returns its standard error, asserting success and a finite image.
fn render(scene: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    let o = Command::new(env!("CARGO_BIN_EXE_caustic")).args(&args).output().expect("run caustic");
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{} {extra:?}: {e}", scene.display());
    let (_, _, px) = pathspace::film::read_exr(out).unwrap();
    assert!(px.iter().all(|p| p.is_finite()), "{} {extra:?}: non-finite pixels", scene.display());
    e
}

#[test]
fn every_scene_renders_with_every_integrator_without_non_finite_values() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 6, "{scenes:?}");
    let out = scratch("scenes");
    for scene in &scenes {
        let name = scene.file_stem().unwrap().to_string_lossy().into_owned();
        for integrator in ["pt", "bdpt"] {
            let args = ["--integrator", integrator, "--spp", "1", "--max-depth", "6"];
            let e = render(scene, &out.join(format!("{name}-{integrator}.exr")), &args);
            assert!(e.contains("dropped non-finite samples: 0"), "{name} ({integrator}): {e}");
        }
        let mlt = [
            "--integrator",
            "mlt",
            "--mutations-per-pixel",
            "1",
            "--bootstrap",
            "2000",
            "--chains",
            "64",
            "--max-depth",
            "6",
        ];
        let e = render(scene, &out.join(format!("{name}-mlt.exr")), &mlt);
        for want in ["(0 invalid)", "rejected invalid 0 proposals", "dropped splats   0"] {
            assert!(e.contains(want), "{name} (mlt): no \"{want}\" in\n{e}");
        }
    }
}

#[test]
fn degenerate_triangles_dropped_at_load_are_reported() {
    let d = scratch("degenerate");
    // One good triangle; collinear, repeated-point and repeated-index ones.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 2 0 0\nv 0.5 0 0.5\n\
               f 1 3 2\nf 1 2 4\nf 5 5 5\nf 1 1 3\n";
    std::fs::write(d.join("bad.obj"), obj).unwrap();
    let scene = r#"Scene(
    camera: (position: (0.3, 1, 2), look_at: (0.3, 0, 0.3), resolution: (8, 8)),
    materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)) },
    shapes: [
        Mesh(path: "bad.obj", material: "white"),
        Rect(transform: [Scale(0.2), RotateX(90), Translate((0.3, 1, 0.3))], material: "white", emission: (5, 5, 5)),
    ],
)"#;
    std::fs::write(d.join("bad.ron"), scene).unwrap();
    for integrator in ["pt", "bdpt"] {
        let e = render(&d.join("bad.ron"), &d.join("bad.exr"), &["--integrator", integrator, "--spp", "2"]);
        assert!(e.contains("3 degenerate triangles dropped"), "{integrator}: {e}");
        assert!(e.contains("dropped non-finite samples: 0"), "{integrator}: {e}");
    }
    let mlt = ["--integrator", "mlt", "--mutations-per-pixel", "2", "--bootstrap", "1000", "--chains", "8"];
    let e = render(&d.join("bad.ron"), &d.join("bad.exr"), &mlt);
    assert!(e.contains("3 degenerate triangles dropped"), "mlt: {e}");
}
