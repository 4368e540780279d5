//! What several command-line tests share: a small scene, a scratch folder holding it, and running
//! the binary.

pub mod textured;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A small glass-sphere box: diffuse walls, one red, a glass sphere and an area light; 32x24 (passes
/// of 64 samples per pixel), max depth 5, seed 3, so each render takes a second or two.
pub const SCENE: &str = r#"Scene(
    camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), fov: 40, resolution: (32, 24)),
    materials: {
        "white": Diffuse(albedo: (0.7, 0.7, 0.7)),
        "red": Diffuse(albedo: (0.6, 0.1, 0.1)),
        "glass": Glass(ior: 1.5),
    },
    shapes: [
        Rect(transform: [RotateX(-90)], material: "white"),
        Rect(transform: [Translate((0, 1, -1))], material: "white"),
        Rect(transform: [RotateY(90), Translate((-1, 1, 0))], material: "red"),
        Sphere(center: (0.2, 0.4, 0), radius: 0.35, material: "glass"),
        Rect(transform: [Scale(0.3), RotateX(90), Translate((0, 1.95, 0))], material: "white", emission: (12, 12, 12)),
    ],
    render: (max_depth: 5, seed: 3),
)"#;

/// A fresh folder `caustic-<name>-<pid>` in the temporary directory, holding [`SCENE`] as `box.ron`.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("box.ron"), SCENE).unwrap();
    d
}

/// A path as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs the binary.
pub fn caustic<A: AsRef<std::ffi::OsStr>>(args: &[A]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caustic")).args(args).output().expect("run caustic")
}

/// Runs the binary expecting success; returns its standard error.
pub fn ok<A: AsRef<std::ffi::OsStr> + std::fmt::Debug>(args: &[A]) -> String {
    let o = caustic(args);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "caustic {args:?} failed:\n{e}");
    e
}

/// Runs the binary expecting a clean refusal (exit code 1, no panic); returns its message.
pub fn refused(args: &[&str]) -> String {
    let o = caustic(args);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "caustic {args:?} was not refused:\n{e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

/// A file's bytes.
pub fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}
