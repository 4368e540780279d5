//! The `caustic` binary end to end: renders write both images, bad input fails before rendering with
//! a message naming the file, and nothing panics.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn caustic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caustic")).args(args).output().expect("run caustic")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const TINY: &str = r#"Scene(
    camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), resolution: (16, 12)),
    materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)) },
    shapes: [
        Rect(transform: [RotateX(-90)], material: "white"),
        Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 1.9, 0))], material: "white", emission: (10, 10, 10)),
    ],
)"#;

#[test]
fn render_writes_exr_and_png_and_compare_reads_them() {
    let d = scratch("render");
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let out = d.join("nested/tiny.exr");
    let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "4", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.exists() && out.with_extension("png").exists());
    let e = stderr(&o);
    assert!(e.contains("dropped non-finite samples: 0"), "{e}");
    assert!(e.contains("samples/s") && e.contains("rays/s"), "{e}");
    let o = caustic(&["compare", out.to_str().unwrap(), out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("relative MSE     0.000000e0"));
}

#[test]
fn time_budget_renders_at_least_one_pass() {
    let d = scratch("time");
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let out = d.join("t.exr");
    let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--time", "0.3", "--threads", "1", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.exists());
}

#[test]
fn bad_input_fails_early_with_a_clear_message() {
    let d = scratch("bad");
    let broken = d.join("broken.ron");
    std::fs::write(&broken, "Scene(\n  camera: (position: (0, 1, 3), look_at: (0, 1, 0),\n  oops\n").unwrap();
    let o = caustic(&["render", broken.to_str().unwrap(), "-o", d.join("x.exr").to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("broken.ron") && e.contains("3:"), "message must name the file and line: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(!d.join("x.exr").exists());

    // An output that cannot be written is refused before rendering.
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let blocker = d.join("file");
    std::fs::write(&blocker, "").unwrap();
    let o = caustic(&["render", scene.to_str().unwrap(), "-o", blocker.join("x.exr").to_str().unwrap(), "--spp", "1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));

    let y = d.join("y.exr");
    for args in [vec!["--spp", "0"], vec!["--threads", "0"], vec!["--time", "-1"]] {
        let mut a = vec!["render", scene.to_str().unwrap(), "-o", y.to_str().unwrap()];
        a.extend(args.iter().copied());
        let o = caustic(&a);
        assert!(!o.status.success(), "{args:?} must be refused");
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    }
    let o = caustic(&["render", d.join("missing.ron").to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("missing.ron"), "{}", stderr(&o));
}

#[test]
fn shipped_scenes_render() {
    let d = scratch("shipped");
    for name in ["cornell-diffuse", "cornell-caustics"] {
        let scene = repo().join("scenes").join(format!("{name}.ron"));
        let out = d.join(format!("{name}.exr"));
        let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "1", "--quiet"]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains("dropped non-finite samples: 0"), "{}", stderr(&o));
    }
}

#[test]
fn strategies_mode_writes_every_strategy() {
    let d = scratch("strategies");
    let scene = repo().join("scenes/point-caustic.ron");
    let dir = d.join("st");
    let o = caustic(&["render", scene.to_str().unwrap(), "--integrator", "bdpt", "--strategies", dir.to_str().unwrap(), "--spp", "1", "-o", d.join("sum.exr").to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Depth 0: (0, 2); depth d >= 1: d + 2 strategies; up to depth 5: 1 + 3 + 4 + 5 + 6 + 7 = 26.
    let exrs = std::fs::read_dir(&dir).unwrap().filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "exr")).count();
    assert_eq!(exrs, 26 * 2);
    assert!(dir.join("s4_t1_weighted.exr").exists() && dir.join("s0_t2_unweighted.png").exists());
    let o = caustic(&["render", scene.to_str().unwrap(), "--strategies", dir.to_str().unwrap(), "--spp", "1", "-o", d.join("x.exr").to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("--integrator bdpt"), "{}", stderr(&o));
}

#[test]
fn the_readme_scene_example_loads() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let start = readme.find("```ron\n").expect("README has a RON example") + 7;
    let end = start + readme[start..].find("```").unwrap();
    let d = scratch("readme");
    // The example's mesh path is relative to scenes/, where it is meant to live.
    let path = repo().join("scenes").join(format!(".readme-example-{}.ron", std::process::id()));
    std::fs::write(&path, &readme[start..end]).unwrap();
    let o = caustic(&["render", path.to_str().unwrap(), "--spp", "1", "-o", d.join("r.exr").to_str().unwrap(), "--quiet"]);
    let _ = std::fs::remove_file(&path);
    assert!(o.status.success(), "{}", stderr(&o));
}
