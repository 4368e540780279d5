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

const SHUT_IN: &str = r#"Scene(
    camera: (position: (0, 0, 0.5), look_at: (0, 0, -1), resolution: (8, 6)),
    materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)), "lamp": Diffuse(albedo: (0, 0, 0)) },
    shapes: [
        Cuboid(transform: [Scale(1.5)], material: "white"),
        // Outside: a lit floor the camera would see through any gap.
        Rect(transform: [Scale(20), RotateX(-90), Translate((0, -3, 0))], material: "white"),
        Sphere(center: (0, 4, 0), radius: 0.5, material: "lamp", emission: (50, 50, 50)),
    ],
    lights: [ Point(position: (3, 0, 0), intensity: (100, 100, 100)) ],
)"#;

/// Renders `SHUT_IN` with each integrator and checks the image is black.
fn shut_in(integrators: &[&str]) {
    let d = std::env::temp_dir().join(format!("caustic-shut-in-{}-{}", std::process::id(), integrators.join("-")));
    std::fs::create_dir_all(&d).unwrap();
    let scene = d.join("shut-in.ron");
    std::fs::write(&scene, SHUT_IN).unwrap();
    for &integrator in integrators {
        let out = d.join(format!("{integrator}.exr"));
        let mut args =
            vec!["render", scene.to_str().unwrap(), "--integrator", integrator, "-o", out.to_str().unwrap(), "--quiet"];
        if integrator == "mlt" {
            args.extend(["--mutations-per-pixel", "4", "--bootstrap", "5000", "--chains", "8"]);
        } else {
            args.extend(["--spp", "16"]);
        }
        let o = Command::new(env!("CARGO_BIN_EXE_caustic")).args(&args).output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{integrator}: {e}");
        if integrator == "mlt" {
            assert!(e.contains("no light reaches the camera"), "{integrator}: {e}");
        } else {
            assert!(e.contains("dropped non-finite samples: 0"), "{integrator}: {e}");
        }
        let (_, _, px) = pathspace::film::read_exr(&out).unwrap();
        assert!(px.iter().all(|p| *p == glam::Vec3::ZERO), "{integrator}: light got into the box");
    }
}

#[test]
fn a_camera_shut_in_a_closed_box_sees_black_with_every_integrator() {
    // BDPT once let light in here: shadow rays ignored the last 1e-4 of their length, where a wall
    // a fraction of a millimetre from the camera path's vertex stood between it and the light.
    shut_in(&["pt", "bdpt", "mlt"]);
}
