//! A scene with no light renders black with a clear message, for every integrator, and exits 0.

use std::process::Command;

const DARK: &str = r#"Scene(
    camera: (position: (0, 1, 3), look_at: (0, 0, 0), resolution: (8, 6)),
    materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)) },
    shapes: [ Rect(transform: [RotateX(-90)], material: "white") ],
)"#;

#[test]
fn a_scene_without_light_renders_black_and_says_why() {
    let d = std::env::temp_dir().join(format!("caustic-dark-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let scene = d.join("dark.ron");
    std::fs::write(&scene, DARK).unwrap();
    for (integrator, message) in [
        ("pt", "the scene has no light; the image will be black"),
        ("bdpt", "the scene has no light; the image will be black"),
        ("mlt", "no light reaches the camera"),
    ] {
        let out = d.join(format!("{integrator}.exr"));
        let mut args =
            vec!["render", scene.to_str().unwrap(), "--integrator", integrator, "-o", out.to_str().unwrap(), "--quiet"];
        if integrator != "mlt" {
            args.extend(["--spp", "2"]);
        }
        let o = Command::new(env!("CARGO_BIN_EXE_caustic")).args(&args).output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{integrator}: {e}");
        assert!(e.contains(message), "{integrator}: {e}");
        let (_, _, px) = pathspace::film::read_exr(&out).unwrap();
        assert!(px.iter().all(|p| *p == glam::Vec3::ZERO), "{integrator}: the image is not black");
    }
}
